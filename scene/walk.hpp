// Visits every float of a scene in a fixed order (document order of scene.hpp's fields).
// Implements: visit_floats(scene, f) for const and mutable scenes, and bit_equal(a, b): the same
// structure and every float with the same bit pattern (so NaN equals NaN, -0 differs from +0).
// Used by the round-trip property and by mutators that perturb a scene's numbers.
#pragma once

#include <bit>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "scene/scene.hpp"

namespace rasterproof::scene {

namespace detail {
template <class T, class U>
using like = std::conditional_t<std::is_const_v<std::remove_reference_t<T>>, const U, U>;

template <class A, class F>
void floats_of(A& a, F& f) {
  for (auto& x : a) f(x);
}
template <class V, class F>
void floats_of_all(V& v, F& f) {
  for (auto& a : v) floats_of(a, f);
}
}  // namespace detail

template <class S, class F>
requires std::is_same_v<std::remove_const_t<S>, Scene>
void visit_floats(S& s, F&& f) {
  using detail::floats_of;
  using detail::floats_of_all;
  floats_of(s.framebuffer.clear.color, f);
  f(s.framebuffer.clear.depth);
  if (s.viewport) {
    auto& v = *s.viewport;
    f(v.x), f(v.y), f(v.width), f(v.height), f(v.min_depth), f(v.max_depth);
  }
  if (s.camera) {
    auto& c = *s.camera;
    std::visit(
        [&](auto& view) {
          if constexpr (std::is_same_v<std::remove_const_t<std::remove_reference_t<decltype(view)>>, LookAt>) {
            floats_of(view.eye, f), floats_of(view.target, f), floats_of(view.up, f);
          } else {
            floats_of_all(view, f);
          }
        },
        c.view);
    std::visit(
        [&](auto& p) {
          using P = std::remove_const_t<std::remove_reference_t<decltype(p)>>;
          if constexpr (std::is_same_v<P, Perspective>)
            f(p.fovy_deg), f(p.aspect), f(p.near), f(p.far);
          else if constexpr (std::is_same_v<P, Ortho>)
            f(p.left), f(p.right), f(p.bottom), f(p.top), f(p.near), f(p.far);
          else
            floats_of_all(p, f);
        },
        c.projection);
  }
  for (auto& l : s.lights) {
    floats_of(l.color, f), floats_of(l.position, f), floats_of(l.direction, f);
    if (l.attenuation) floats_of(*l.attenuation, f);
    f(l.exponent), f(l.cutoff_deg);
  }
  for (auto& [k, m] : s.materials) {
    floats_of(m.ambient, f), floats_of(m.diffuse, f), floats_of(m.specular, f);
    f(m.shininess), f(m.alpha);
  }
  for (auto& [k, t] : s.textures) {
    std::visit(
        [&](auto& src) {
          using T = std::remove_const_t<std::remove_reference_t<decltype(src)>>;
          if constexpr (std::is_same_v<T, Checker>)
            floats_of(src.a, f), floats_of(src.b, f);
          else if constexpr (std::is_same_v<T, Gradient>)
            floats_of(src.from, f), floats_of(src.to, f);
          else if constexpr (std::is_same_v<T, TexelData>)
            floats_of_all(src.texels, f);
        },
        t.source);
    for (auto& l : t.levels) floats_of_all(l.texels, f);
  }
  for (auto& [k, sm] : s.samplers) {
    floats_of(sm.border, f);
    f(sm.lod_bias), f(sm.min_lod), f(sm.max_lod), f(sm.anisotropy);
  }
  for (auto& d : s.draws) {
    if (d.model) floats_of_all(*d.model, f);
    floats_of_all(d.vertices.position, f);
    floats_of_all(d.vertices.color, f);
    floats_of_all(d.vertices.normal, f);
    floats_of_all(d.vertices.uv, f);
    floats_of_all(d.vertices.world_position, f);
    floats_of_all(d.vertices.tangent, f);
    if (d.displacement) f(d.displacement->scale);
    if (d.bump) f(d.bump->scale);
    auto& st = d.state;
    f(st.line_width), f(st.point_size);
    if (st.depth && st.depth->bias) f(st.depth->bias->constant), f(st.depth->bias->slope), f(st.depth->bias->clamp);
    if (st.alpha_test) f(st.alpha_test->reference);
    if (st.blend) floats_of(st.blend->constant, f);
  }
}

// Same structure, and every float bit-identical.
inline bool bit_equal(const Scene& a, const Scene& b) {
  std::vector<std::uint32_t> fa, fb;
  visit_floats(a, [&](float x) { fa.push_back(std::bit_cast<std::uint32_t>(x)); });
  visit_floats(b, [&](float x) { fb.push_back(std::bit_cast<std::uint32_t>(x)); });
  if (fa != fb) return false;
  Scene za = a, zb = b;
  visit_floats(za, [](float& x) { x = 0; });
  visit_floats(zb, [](float& x) { x = 0; });
  return za == zb;
}

}  // namespace rasterproof::scene
