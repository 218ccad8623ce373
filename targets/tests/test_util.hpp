// Scene builders and image comparisons shared by the target tests.
#pragma once

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "scene/image.hpp"
#include "scene/json.hpp"
#include "scene/scene.hpp"

namespace rasterproof::targets::test {

inline scene::Scene base_scene(std::uint32_t w = 16, std::uint32_t h = 16) {
  scene::Scene s;
  s.name = "test";
  s.framebuffer.width = w;
  s.framebuffer.height = h;
  return s;
}

// An axis-aligned rectangle (two triangles) in clip space from pixel edges x0..x1, y0..y1 of a
// w x h framebuffer (edges on integer pixel coordinates: no pixel centre is near an edge).
inline scene::Draw rect(const scene::Scene& s, float x0, float y0, float x1, float y1, scene::Vec4 color,
                        float z = 0.5f) {
  const float W = float(s.framebuffer.width), H = float(s.framebuffer.height);
  auto cx = [&](float x) { return 2 * x / W - 1; };
  auto cy = [&](float y) { return 2 * y / H - 1; };
  scene::Draw d;
  d.topology = scene::Topology::triangle_list;
  d.vertices.position = {{cx(x0), cy(y0), z, 1}, {cx(x0), cy(y1), z, 1}, {cx(x1), cy(y0), z, 1},
                         {cx(x1), cy(y0), z, 1}, {cx(x0), cy(y1), z, 1}, {cx(x1), cy(y1), z, 1}};
  d.vertices.color.assign(6, color);
  return d;
}

// Scene from JSON text; fails the test when it does not parse.
inline scene::Scene parse(const std::string& text) {
  auto r = scene::parse_scene(text);
  if (!r.ok()) {
    std::string all;
    for (const auto& e : r.errors) all += e.str() + "\n";
    ADD_FAILURE() << all;
    return {};
  }
  return *r.scene;
}

struct Diff {
  std::size_t pixels = 0;  // pixels that differ at all
  int max_color = 0;       // largest channel difference (rgba8 LSB)
  std::uint64_t max_depth = 0;
  std::size_t stencil = 0;
  std::string first;
};

inline Diff diff(const image::Framebuffer& a, const image::Framebuffer& b) {
  Diff d;
  if (a.width != b.width || a.height != b.height) {
    d.pixels = ~std::size_t(0);
    d.first = "sizes differ";
    return d;
  }
  for (std::uint32_t y = 0; y < a.height; ++y)
    for (std::uint32_t x = 0; x < a.width; ++x) {
      const std::size_t i = a.index(x, y);
      bool differs = false;
      int m = 0;
      if (!a.color8.empty() && !b.color8.empty()) {
        for (int k = 0; k < 4; ++k) m = std::max(m, std::abs(int(a.color8[i * 4 + k]) - int(b.color8[i * 4 + k])));
      } else if (!a.color32f.empty() && !b.color32f.empty()) {
        for (int k = 0; k < 4; ++k)
          m = std::max(m, int(std::ceil(std::fabs(a.color32f[i * 4 + k] - b.color32f[i * 4 + k]) * 255)));
      }
      differs = m > 0;
      d.max_color = std::max(d.max_color, m);
      if (!a.depth.empty() && !b.depth.empty()) {
        const std::uint64_t dd = a.depth[i] > b.depth[i] ? a.depth[i] - b.depth[i] : b.depth[i] - a.depth[i];
        d.max_depth = std::max(d.max_depth, dd);
        differs |= dd != 0;
      }
      if (!a.stencil.empty() && !b.stencil.empty() && a.stencil[i] != b.stencil[i]) {
        ++d.stencil;
        differs = true;
      }
      if (differs) {
        if (d.pixels == 0) {
          std::ostringstream o;
          o << "first difference at (" << x << "," << y << ")";
          if (!a.color8.empty() && !b.color8.empty())
            o << ": " << int(a.color8[i * 4]) << "," << int(a.color8[i * 4 + 1]) << "," << int(a.color8[i * 4 + 2])
              << "," << int(a.color8[i * 4 + 3]) << " vs " << int(b.color8[i * 4]) << "," << int(b.color8[i * 4 + 1])
              << "," << int(b.color8[i * 4 + 2]) << "," << int(b.color8[i * 4 + 3]);
          if (!a.depth.empty() && !b.depth.empty()) o << " depth " << a.depth[i] << " vs " << b.depth[i];
          if (!a.stencil.empty() && !b.stencil.empty())
            o << " stencil " << int(a.stencil[i]) << " vs " << int(b.stencil[i]);
          d.first = o.str();
        }
        ++d.pixels;
      }
    }
  return d;
}

}  // namespace rasterproof::targets::test
