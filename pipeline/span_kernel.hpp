// Fused spans: a covered run of a triangle's row interpolated, tested and written in one pass.
//
// Implements, for draws whose fragments need nothing but the fixed stages (unlit and
// untextured, no alpha test, no stencil, depth none or d16/d24, rgba8 colour), the run [xb, xe)
// of row y in one pass per group of pixels, with no batch in between: weights b_k = E_k / D
// (each E_k the int64 value converted to double, as DrawRenderer's batches have them), depth
// z = ((b0 z0 + b1 z1) + b2 z2) + o and the depth clamp range, the d16/d24 code and its
// integer compare and write, the colour varyings by the draw's interpolation (perspective:
// r_k = q_k (1 / ((q0 + q1) + q2)), q_k = b_k / w_k; noperspective: r_k = b_k; flat: the
// provoking vertex), rounded to float, then blending (every factor and op of fragment_ops.hpp,
// rgba8 clamping) and the UNORM8 conversion through the write mask. Each value is the one the
// staged path (interpolate.hpp, then the fragment program of fragment_ops.hpp) computes: the
// same IEEE double operations in the same order, lane by lane, no fused multiply-add; a
// fragment that fails the depth test is not shaded (its colour is discarded there too).
// A lane kernel (lanes.hpp), span_kernel.inc: two pixels an SSE2 instruction, four with AVX2;
// `LaneKernels` tests (fuzz/tests/lane_kernels_test.cpp) compare both forms with the staged
// path bit for bit.
//
// Does not implement: lines and points, lit or textured draws, alpha test, stencil, d32f depth
// with the test on, rgba32f colour, binary32 attributes (all take the staged path).
#pragma once

#include <cstdint>

#include "pipeline/fragment_ops.hpp"
#include "pipeline/interpolate.hpp"
#include "pipeline/lanes.hpp"
#include "scene/scene.hpp"

namespace rasterproof::pipeline {

// One covered run: e[k] = E_k at pixel xb's centre, step[k] = E_k(x + 1) - E_k(x), inv_d = 1 / D.
struct SpanRun {
  std::int32_t y = 0, xb = 0, xe = 0;
  const std::int64_t* e = nullptr;
  const std::int64_t* step = nullptr;
  double inv_d = 0;
};

using SpanKernel = void (*)(const FragmentState&, const InterpolationState&, const PrimitiveAttributes&,
                            const SpanRun&);

// The fused kernel for a draw, or nullptr where the draw needs the staged path (see above).
// `shaded`: the draw has a fragment function (lighting or texturing, shader.hpp).
SpanKernel select_span_kernel(scene::Interpolation mode, const InterpolationState& interp, const FragmentState& frag,
                              bool shaded, bool binary32, Kernels path);

}  // namespace rasterproof::pipeline
