// Small scenes addressed in window pixels, for tests: the one builder the pipeline, oracle and
// property tests share. Clip-space draws in a full viewport, so a window position (x, y) in
// pixels maps to clip (2x/W - 1, 2y/H - 1) times w.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "scene/scene.hpp"

namespace rasterproof::scene::test {

// A W x H rgba8 scene cleared to opaque black, no draws.
inline Scene blank(std::uint32_t w, std::uint32_t h, DepthFormat depth = DepthFormat::none, bool stencil = false,
                   std::string name = "test") {
  Scene s;
  s.name = std::move(name);
  s.framebuffer.width = w, s.framebuffer.height = h;
  s.framebuffer.depth = depth, s.framebuffer.stencil = stencil;
  s.framebuffer.clear.color = {0, 0, 0, 1};
  return s;
}

// The clip-space position (w = 1 unless given) of window position (x, y) pixels, window depth z.
inline Vec4 at(const Scene& s, double x, double y, double z = 0.5, double w = 1) {
  const double W = s.framebuffer.width, H = s.framebuffer.height;
  return {float((2 * x / W - 1) * w), float((2 * y / H - 1) * w), float(z * w), float(w)};
}

// A draw of the given clip-space vertices (colours optional), appended to the scene.
inline Draw& add_draw(Scene& s, Topology t, std::vector<Vec4> pos, std::vector<Vec4> color = {}) {
  Draw d;
  d.topology = t;
  d.vertices.position = std::move(pos);
  d.vertices.color = std::move(color);
  s.draws.push_back(std::move(d));
  return s.draws.back();
}

// A triangle list of window-space points, one colour, at window depth z.
inline Draw& add_triangles(Scene& s, const std::vector<std::array<double, 2>>& pts, Vec4 color, double z = 0.5) {
  std::vector<Vec4> pos, col;
  for (const auto& p : pts) pos.push_back(at(s, p[0], p[1], z)), col.push_back(color);
  return add_draw(s, Topology::triangle_list, std::move(pos), std::move(col));
}

// An axis-aligned rectangle [x0, x1] x [y0, y1] (pixels) as two triangles.
inline Draw& add_rect(Scene& s, double x0, double y0, double x1, double y1, Vec4 color, double z = 0.5) {
  return add_triangles(s, {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y0}, {x1, y1}, {x0, y1}}, color, z);
}

// A triangle covering the whole framebuffer at window depth z, colour c.
inline Draw& full(Scene& s, float z, Vec4 c) {
  return add_draw(s, Topology::triangle_list, {{-1, -1, z, 1}, {3, -1, z, 1}, {-1, 3, z, 1}}, {c, c, c});
}

}  // namespace rasterproof::scene::test
