// Small scenes addressed in window pixels, for the oracle tests (independent of pipeline/tests).
#pragma once

#include <vector>

#include "scene/scene.hpp"

namespace rasterproof::oracles::test {

inline scene::Scene make_scene(std::uint32_t w, std::uint32_t h,
                               scene::DepthFormat depth = scene::DepthFormat::none,
                               bool stencil = false) {
  scene::Scene s;
  s.name = "oracle-test";
  s.framebuffer.width = w, s.framebuffer.height = h;
  s.framebuffer.depth = depth, s.framebuffer.stencil = stencil;
  s.framebuffer.clear.color = {0, 0, 0, 1};
  return s;
}

// Clip-space vertex (w = 1 unless given) at window position (x, y) pixels, window depth z.
inline scene::Vec4 at(const scene::Scene& s, double x, double y, double z = 0.5, double w = 1) {
  const double W = s.framebuffer.width, H = s.framebuffer.height;
  return {float((2 * x / W - 1) * w), float((2 * y / H - 1) * w), float(z * w), float(w)};
}

inline scene::Draw& add_tri(scene::Scene& s, std::vector<scene::Vec4> pos,
                            std::vector<scene::Vec4> color = {}) {
  scene::Draw d;
  d.topology = scene::Topology::triangle_list;
  d.vertices.position = std::move(pos);
  d.vertices.color = std::move(color);
  s.draws.push_back(std::move(d));
  return s.draws.back();
}

// A triangle covering the whole framebuffer at window depth z, colour c.
inline scene::Draw& full(scene::Scene& s, float z, scene::Vec4 c) {
  return add_tri(s, {{-1, -1, z, 1}, {3, -1, z, 1}, {-1, 3, z, 1}}, {c, c, c});
}

}  // namespace rasterproof::oracles::test
