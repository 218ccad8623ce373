// Helpers for the pipeline tests: small clip-space scenes addressed in window pixels.
#pragma once

#include <string>

#include "pipeline/render.hpp"
#include "scene/image.hpp"
#include "scene/scene.hpp"

namespace rasterproof::pipeline::test {

// A W x H rgba8 scene (no depth) cleared to opaque black, no draws.
inline scene::Scene make_scene(std::uint32_t w, std::uint32_t h,
                               scene::DepthFormat depth = scene::DepthFormat::none,
                               bool stencil = false) {
  scene::Scene s;
  s.name = "test";
  s.framebuffer.width = w;
  s.framebuffer.height = h;
  s.framebuffer.depth = depth;
  s.framebuffer.stencil = stencil;
  s.framebuffer.clear.color = {0, 0, 0, 1};
  return s;
}

// Window position (pixels) of a w=1 clip-space vertex in a W x H full viewport.
inline scene::Vec4 at(const scene::Scene& s, double x, double y, double z = 0.5, double w = 1) {
  const double W = s.framebuffer.width, H = s.framebuffer.height;
  return {float((2 * x / W - 1) * w), float((2 * y / H - 1) * w), float(z * w), float(w)};
}

inline scene::Draw& add_draw(scene::Scene& s, scene::Topology t,
                             std::vector<scene::Vec4> pos, std::vector<scene::Vec4> color = {}) {
  scene::Draw d;
  d.topology = t;
  d.vertices.position = std::move(pos);
  d.vertices.color = std::move(color);
  s.draws.push_back(std::move(d));
  return s.draws.back();
}

inline bool lit(const image::Framebuffer& fb, std::uint32_t x, std::uint32_t y) {
  const std::size_t i = fb.index(x, y) * 4;
  return fb.color8[i] != 0 || fb.color8[i + 1] != 0 || fb.color8[i + 2] != 0;
}

inline int count_lit(const image::Framebuffer& fb) {
  int n = 0;
  for (std::uint32_t y = 0; y < fb.height; ++y)
    for (std::uint32_t x = 0; x < fb.width; ++x) n += lit(fb, x, y);
  return n;
}

inline std::array<int, 4> rgba8(const image::Framebuffer& fb, std::uint32_t x, std::uint32_t y) {
  const std::size_t i = fb.index(x, y) * 4;
  return {fb.color8[i], fb.color8[i + 1], fb.color8[i + 2], fb.color8[i + 3]};
}

// "#..\n.#.\n" picture of the lit pixels (rows top first), for readable expectations.
inline std::string picture(const image::Framebuffer& fb) {
  std::string s;
  for (std::uint32_t y = 0; y < fb.height; ++y) {
    for (std::uint32_t x = 0; x < fb.width; ++x) s += lit(fb, x, y) ? '#' : '.';
    s += '\n';
  }
  return s;
}

inline RenderOptions with_fault(Fault f) {
  RenderOptions o;
  o.faults.add(f);
  return o;
}

}  // namespace rasterproof::pipeline::test
