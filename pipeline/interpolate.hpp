// Attribute and depth interpolation: from covered pixel centres to fragments.
//
// Implements, for a batch of fragments of one primitive, with screen-space weights b_k (a
// triangle's barycentrics E_k / D from raster.hpp; a line's (1-t, t, 0); a point's (1, 0, 0)):
// - depth, always linear in screen space: z = sum b_k z_k (primsrast.adoc §Basic Polygon
//   Rasterization), plus the primitive's depth bias offset, then the depth clamp range when depth
//   clamp is on; in double;
// - varyings by the draw's interpolation: perspective-correct (Vulkan's formula
//   f = sum(b_k f_k / w_k) / sum(b_k / w_k), w the clip w), noperspective (f = sum b_k f_k) or
//   flat (the provoking vertex's value); in double, stored as float, or (binary32, an option of
//   RenderOptions) every step in float: the weights rounded to float, then the products, sums and
//   the division each rounded to float, as a float shader core computes them (the spec fixes no
//   precision, docs/spec-rules.md §3: a constant may come out one float ULP off);
// - depth bias (primsrast.adoc §Depth Bias Computation) per triangle:
//   o = dbclamp(m * slope + r * constant), m = sqrt((dz/dx)^2 + (dz/dy)^2) (the spec's own
//   definition, not its max() approximation) from the snapped vertices, r = 2^-n for a UNORM
//   depth of n bits (as with depthBiasExact) and 2^(e-23) for d32f with e the largest exponent of
//   the primitive's z_f; dbclamp(x) = x (clamp 0 or NaN), min(x, clamp) (> 0), max(x, clamp)
//   (< 0). Lines and points get no bias (the spec says it *may* apply to them).
// The interpolator is chosen once per draw (select_interpolator): no per-fragment branch on the
// mode. A batch's depths, then its weights (perspective: r_k = q_k / sum q), then its varyings
// are computed in passes over the batch; with SSE2 two varyings an instruction, the same double
// operations in the same order as one at a time, so the values are the same on every machine.
//
// Does not implement: centroid or sample interpolation, derivatives, FragCoord.w, per-sample
// depth; integer varyings (all are float).
#pragma once

#include <array>
#include <cstdint>

#include "pipeline/setup.hpp"
#include "pipeline/vertex.hpp"
#include "scene/scene.hpp"

namespace rasterproof::pipeline {

// Fragments of one primitive between rasterization and the framebuffer (structure of arrays).
struct FragmentBatch {
  static constexpr int kCapacity = 64;
  int count = 0;
  std::int32_t x[kCapacity], y[kCapacity];
  double b[3][kCapacity];              // screen-space weights of the primitive's vertices
  double z[kCapacity];                 // z_f after bias and depth clamp
  float var[kCapacity][kMaxVaryings];  // interpolated varyings
  float color[kCapacity][4];           // fragment shader output (RGBA)
};

// Per-primitive constants of interpolation (vertices in the rasterizer's oriented order).
struct PrimitiveAttributes {
  double z[3] = {0, 0, 0};      // z_f at each vertex
  double inv_w[3] = {1, 1, 1};  // 1 / w_c at each vertex
  float var[3][kMaxVaryings] = {};
  float flat[kMaxVaryings] = {};  // the provoking vertex's varyings
  double depth_offset = 0;        // depth bias o, depth units
  bool front = true;              // front-facing (lines and points: always)
  // Screen-space gradients of the weights b_k per pixel step in x and y (triangles; zero for
  // lines and points), for derivatives of interpolated values (texture LOD, shader.hpp).
  double db_dx[3] = {0, 0, 0}, db_dy[3] = {0, 0, 0};
  double face_normal[3] = {0, 0, 0};  // unit world-space normal of the triangle (flat lighting)
};

struct InterpolationState {
  int varying_count = 4;
  bool depth_clamp = false;
  double clamp_lo = 0, clamp_hi = 1;  // [min(n,f), max(n,f)] of the viewport
};

using InterpolateFn = void (*)(const InterpolationState&, const PrimitiveAttributes&, FragmentBatch&);
// `binary32`: varyings in float arithmetic (above); depth stays in double either way.
InterpolateFn select_interpolator(scene::Interpolation mode, bool depth_clamp, bool binary32 = false);

// Depth bias of an oriented triangle. `r` is the minimum resolvable difference (see above).
double depth_bias_slope(const TriangleSetup& t, int bits);
double minimum_resolvable_difference(scene::DepthFormat f, double max_abs_z);
double depth_bias(const scene::DepthBias& bias, double slope, double r);

}  // namespace rasterproof::pipeline
