// Per-fragment operations: the fragment "shader", alpha test, stencil, depth, blending, writes.
//
// Implements, in Vulkan's order (fragops.adoc §Fragment Operations; the alpha test, a GL
// feature, sits where a shader's discard would):
// - shading: the fragment colour from the draw's fragment function (ShadeFn, chosen per draw:
//   the interpolated vertex colour for unlit untextured draws, else the lighting and texturing
//   of pipeline/shader.hpp).
// - alpha test (GL semantics): the fragment survives when alpha OP reference, for all eight
//   compare ops; the reference is clamped to [0, 1] (glAlphaFunc), and so is alpha when the
//   colour attachment is UNORM.
// - stencil test and ops (fragops.adoc §Stencil Test): the back state for back-facing
//   polygons, the front state for everything else; (reference & compare_mask) OP
//   (stencil & compare_mask); fail -> `fail`, depth fail -> `depth_fail`, pass -> `pass`; all
//   eight ops on the 8-bit plane, written through write_mask.
// - depth test (fragops.adoc §Depth Comparison): z_f OP z_a for all eight ops, written when the
//   test passes and writes are on (no writes when the test is off). z_f is clamped to [0, 1]
//   and converted to the attachment's format: d16/d24 k = floor(z (2^n - 1) + 1/2) in double
//   (round to nearest; a tie cannot occur for z in double short of astronomically rare
//   values, and rounds up), d32f = the nearest float. UNORM compares are on the integers k, d32f
//   compares are float compares.
// - blending (framebuffer.adoc §Blend Factors, §Blend Operations): every factor including the
//   constant colour/alpha and src_alpha_saturate (f = min(A_s, 1 - A_d) for RGB, 1 for alpha);
//   add, subtract, reverse_subtract, min, max (min/max ignore the factors). For rgba8 the source,
//   destination (k / 255), constant and factors are clamped to [0, 1]; arithmetic is double;
//   rgba32f is not clamped.
// - colour output: the write mask per component; rgba8 k = floor(clamp(c, 0, 1) * 255 + 1/2)
//   (round to nearest, ties up; NaN -> 0), rgba32f stores the float.
// Each stage is a function picked once per draw (select_fragment_program); a disabled stage is
// not in the program at all, so no fragment branches on it. A batch is compacted as fragments
// are discarded. The d16/d24 codes of a batch are converted in one pass and compared as
// integers; an rgba8 pixel without blending is converted whole and written as 4 bytes; with SSE2
// both conversions take two values an instruction, the same double operations as to_unorm.
//
// Does not implement: depth bounds, sample masks, alpha-to-coverage, dual-source blending
// (src1 factors), logic ops, sRGB, occlusion queries, early fragment tests (all tests run after
// shading, which gives the same image).
#pragma once

#include <array>
#include <cstdint>

#include "pipeline/interpolate.hpp"
#include "scene/scene.hpp"

namespace rasterproof::pipeline {

// The planes a draw writes (pointers into an image::Framebuffer).
struct FragmentTarget {
  std::uint32_t width = 0;
  std::uint8_t* color8 = nullptr;  // rgba8
  float* color32f = nullptr;       // rgba32f
  std::uint32_t* depth = nullptr;  // d16/d24: k; d32f: the float's bits
  std::uint8_t* stencil = nullptr;
};

// Fragment state resolved once per draw (faults already applied).
struct FragmentState {
  FragmentTarget target;
  scene::ColorFormat color_format = scene::ColorFormat::rgba8;
  scene::DepthFormat depth_format = scene::DepthFormat::none;
  // alpha test
  bool alpha_test = false;
  scene::CompareOp alpha_compare = scene::CompareOp::always;
  float alpha_reference = 0;  // clamped to [0, 1]
  // depth
  bool depth_test = false, depth_write = false;
  scene::CompareOp depth_compare = scene::CompareOp::less;
  double depth_round = 0.5;  // added before flooring: 0.5 rounds to nearest, 0 truncates
  // stencil
  bool stencil_test = false;
  scene::StencilFace stencil_front, stencil_back;
  // blending and output
  bool blend = false;
  scene::Blend blend_state;
  scene::ColorWriteMask write_mask;
  double color_round = 0.5;  // rgba8: 0.5 rounds to nearest, 0 truncates
};

using ShadeFn = void (*)(FragmentBatch&);
using FragmentStage = void (*)(const FragmentState&, const PrimitiveAttributes&, FragmentBatch&);

struct FragmentProgram {
  ShadeFn shade = nullptr;
  std::array<FragmentStage, 4> stages{};
  int stage_count = 0;
  void run(const FragmentState& st, const PrimitiveAttributes& p, FragmentBatch& f) const {
    shade(f);
    for (int i = 0; i < stage_count && f.count > 0; ++i) stages[i](st, p, f);
  }
};

FragmentProgram select_fragment_program(const FragmentState& st);

// ---- the arithmetic of each operation, exposed for tests and later stages ----
// a OP b (Vulkan's "reference OP test"); unordered (NaN) operands pass only not_equal and always.
// The outcomes under which OP passes: bit 0 a < b, bit 1 a == b, bit 2 a > b, bit 3 unordered.
constexpr std::uint8_t compare_mask(scene::CompareOp op) {
  constexpr std::uint8_t kMask[8] = {0x0, 0x1, 0x2, 0x3, 0x4, 0xd, 0x6, 0xf};
  return kMask[static_cast<int>(op)];
}
inline bool compare(scene::CompareOp op, double a, double b) {
  const int ord = a < b ? 0 : a == b ? 1 : a > b ? 2 : 3;
  return (compare_mask(op) >> ord) & 1;
}
// The same for integers (never unordered), without branches.
inline bool compare_u32(std::uint8_t mask, std::uint32_t a, std::uint32_t b) {
  const unsigned outcome = unsigned(a < b) | unsigned(a == b) << 1 | unsigned(a > b) << 2;
  return (mask & outcome) != 0;
}
std::uint8_t stencil_op(scene::StencilOp op, std::uint8_t s, std::uint8_t reference);
std::uint8_t stencil_write(std::uint8_t old, std::uint8_t value, std::uint8_t write_mask);
// float -> n-bit UNORM: clamp to [0, 1] (NaN -> 0), floor(v (2^n - 1) + round).
inline std::uint32_t to_unorm(double v, int bits, double round) {
  const double maxv = double((std::uint64_t(1) << bits) - 1);
  const double lo = v > 0 ? v : 0;  // NaN -> 0
  const double c = lo < 1 ? lo : 1;
  return static_cast<std::uint32_t>(c * maxv + round);
}
// Blend factor for channel c (0..3; 3 = alpha) given source, destination and constant.
double blend_factor(scene::BlendFactor f, int c, const double s[4], const double d[4], const double k[4]);
double blend_op(scene::BlendOp op, double s, double sf, double d, double df);
// Blends source over destination (both already clamped when `unorm`); out = the blended RGBA.
void blend(const scene::Blend& b, bool unorm, const double s[4], const double d[4], double out[4]);

}  // namespace rasterproof::pipeline
