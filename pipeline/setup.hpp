// Triangle setup: facing, culling, orientation, degenerate elimination.
//
// Implements, from the snapped vertices only (so facing agrees with coverage):
// - signed area with Vulkan's formula a = -1/2 sum(x_i y_(i+1) - x_(i+1) y_i) over the clipped
//   polygon (primsrast.adoc §Basic Polygon Rasterization), computed exactly: `twice_area`
//   returns 2a in the snapped format squared (2*bits fractional bits), int64 for a triangle,
//   __int128 for a polygon of up to kMaxPolygonVertices vertices.
//   Framebuffer y points down, so a > 0 means counter-clockwise on screen; front_face ccw makes
//   a > 0 front-facing, cw makes a < 0 front-facing.
// - culling none / front / back / front_and_back; a zero-area polygon is discarded (it covers no
//   sample; Vulkan would call it back-facing).
// - orientation for the rasterizer: each fan triangle (0, k, k+1) of the polygon is reordered
//   (v1 <-> v2) so that its edge functions are >= 0 inside; a fan triangle whose snapped area is
//   zero or of the opposite sign to the polygon's (a sliver folded over by snapping) is skipped,
//   so the fan never covers a sample twice.
//
// Does not implement: conservative rasterization, polygon mode (render.cpp turns line/point
// mode polygons into the line and point rasterizers), depth bias (interpolate.hpp).
#pragma once

#include <array>
#include <cstdint>

#include "pipeline/viewport.hpp"
#include "scene/scene.hpp"

namespace rasterproof::pipeline {

// 2a of triangle (a, b, c) (Vulkan's a; > 0: counter-clockwise on screen).
std::int64_t twice_area(const ScreenVertex& a, const ScreenVertex& b, const ScreenVertex& c);
__int128 twice_area(const ScreenVertex* v, int n);

bool is_front_facing(bool area_positive, scene::FrontFace ff);
bool is_culled(bool front, scene::CullMode cull);

// A triangle ready for edge functions: v[0..2] ordered so that D > 0, where
// D = (x1-x0)(y2-y0) - (x2-x0)(y1-y0) = -2a (2*bits fractional bits); source[i] is the fan
// triangle corner (0, 1, 2) that v[i] came from.
struct TriangleSetup {
  std::array<ScreenVertex, 3> v;
  std::array<std::uint8_t, 3> source{0, 1, 2};
  std::int64_t D = 0;
};

// Orients triangle (a, b, c) whose polygon has area sign `polygon_positive`; false when its own
// area is zero or of the other sign.
bool orient_triangle(const ScreenVertex& a, const ScreenVertex& b, const ScreenVertex& c, bool polygon_positive,
                     TriangleSetup& out);

}  // namespace rasterproof::pipeline
