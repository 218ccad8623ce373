// Clipping in homogeneous clip space.
//
// Implements: Vulkan's view volume for z (0 <= z_c <= w_c, vertexpostproc.adoc §Primitive
// Clipping) and w_c > 0, by Sutherland-Hodgman for triangles (one plane at a time; a triangle
// leaves as a convex polygon of up to 10 vertices) and Liang-Barsky for lines; points are kept
// or discarded whole (Vulkan's ALL_CLIP_PLANES point clipping behaviour). Planes, in order:
//   w >= kMinClipW        always (a vertex at or behind the eye never reaches the division)
//   z >= 0, z <= w        the near and far planes, off when depth clamp is on (depthClampEnable
//                         turns depth clipping off) and the near one off under fault no-near-clip
//   |x| <= g_x w, |y| <= g_y w   a guard band, not the viewport's own x/y planes.
// Why a guard band for x/y: clipping at the viewport edges would move vertices of every
// triangle that crosses them (rounding the new vertices), changing coverage and interpolation
// inside the viewport for no benefit; with a guard band only huge triangles are cut, and their
// cut lies far outside the framebuffer. The rasterizer then limits fragments to the viewport
// rectangle (pixel centres in [x, x+width) x [y, y+height)), which is what clipping at
// |x|, |y| <= w would give for every pixel centre not exactly on the viewport's right or bottom
// boundary. g is chosen by the render per draw so that every window coordinate inside the band
// is far below the int64 edge-function limit (viewport.hpp, kMaxSnappedMagnitude).
// A new vertex is interpolated from the edge's end nearer the plane towards the other
// (t = d_0 / (d_0 - d_1); the inside end on ties), which depends only on the two ends, so an
// edge shared by two triangles is cut identically in both, and keeps t small when the ends are
// huge (3e38 floats) so the cut does not cancel catastrophically; its coordinate on the plane
// is then set exactly (z = 0, z = w, w = kMinClipW, x = +-g_x w, y = +-g_y w). Its varyings
// are interpolated with t in clip space (perspective-correct), or with the screen-space
// parameter s = t w_1 / ((1-t) w_0 + t w_1) for noperspective draws (§Clipping Shader
// Outputs). Arithmetic is double.
// NaN/Inf: a primitive with a non-finite clip coordinate is discarded here, whole.
//
// Does not implement: user clip or cull distances, depth clip control separate from clamp,
// the negativeOneToOne depth range, wide-line or wide-point special cases (a line's width does
// not widen its clip).
#pragma once

#include <array>
#include <cstdint>

#include "pipeline/vertex.hpp"
#include "scene/scene.hpp"

namespace rasterproof::pipeline {

// Smallest w a clipped vertex may have: the smallest normal binary32.
inline constexpr double kMinClipW = 1.1754943508222875e-38;
inline constexpr int kMaxPolygonVertices = 3 + 7;

struct ClipState {
  bool clip_near = true;
  bool clip_far = true;
  double guard_x = 1, guard_y = 1;  // the band |x| <= guard_x * w (NDC units)
  bool noperspective = false;       // varyings of new vertices use the screen-space parameter
  int varying_count = 4;
};

// A clip-space vertex in double with its varyings (output of clipping).
struct ClippedVertex {
  std::array<double, 4> position{};
  std::array<float, kMaxVaryings> varyings{};
};

ClippedVertex to_clipped(const ClipVertex& v);
bool finite_position(const scene::Vec4& p);

// Clips triangle (a, b, c) into `out` (kMaxPolygonVertices); returns the vertex count: 0
// (discarded), or >= 3, a convex polygon in the input's winding.
int clip_triangle(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c, const ClipState& st,
                  ClippedVertex* out);
// Clips segment (a, b); false when nothing is left.
bool clip_line(const ClipVertex& a, const ClipVertex& b, const ClipState& st, ClippedVertex& oa, ClippedVertex& ob);
// True when the point lies in the view volume (|x|, |y| <= w, depth planes as configured).
bool point_inside(const ClipVertex& p, const ClipState& st);

}  // namespace rasterproof::pipeline
