// The judge: target images + envelope -> verdict map with reasons and statistics.
//
// Implements (docs/oracles.md): every pixel is `exact` (identical to the reference render, when one
// is given), `permitted` (inside the envelope: colour channels, depth, stencil) or `violation`.
// A violation gets a reason code found by relaxing the envelope one assumption at a time
// (envelope.hpp Relax; judge_explain.cpp): the last textured fragment at the pixel, whose
// draw's texel hull explains the value and whose not covering does not ->
// texel_out_of_bounds; a primitive that MUST_NOT cover but explains the value when allowed to
// -> unexpected_coverage; one that MUST cover but explains it when allowed not to ->
// missing_coverage; depth tests left free explain it -> wrong_depth_winner; the depth value
// alone is off -> depth_value; alpha tests left free -> alpha_test; the stencil alone ->
// stencil_value; otherwise the colour: blend_out_of_bounds when the last covering draw blends,
// else shading_out_of_bounds. Each carries the responsible draw and primitive and the bound it
// broke. Statistics: pixels per class, violations per reason, fast-path decisions vs exact
// fallbacks, envelope width histogram (LSB).
//
// Does not implement: multisampled images.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "oracles/envelope.hpp"
#include "oracles/profile.hpp"
#include "scene/image.hpp"
#include "scene/scene.hpp"

namespace rasterproof::oracles {

enum class PixelClass : std::uint8_t { exact, permitted, violation };

// One X-macro list, laid out by hand:
// clang-format off
#define RP_REASONS(X)                                                                       \
  X(unexpected_coverage) X(missing_coverage) X(wrong_depth_winner) X(depth_value)           \
  X(shading_out_of_bounds) X(texel_out_of_bounds) X(blend_out_of_bounds) X(alpha_test)      \
  X(stencil_value)
// clang-format on

enum class Reason : std::uint8_t {
#define RP_X(r) r,
  RP_REASONS(RP_X)
#undef RP_X
      count_
};
inline constexpr std::size_t kReasonCount = static_cast<std::size_t>(Reason::count_);
std::string_view reason_name(Reason r);

struct Violation {
  std::int32_t x = 0, y = 0;
  Reason reason = Reason::shading_out_of_bounds;
  int draw = -1, primitive = -1;  // responsible draw and primitive index within it (-1: none)
  std::string bound;              // "channel 1: 128 not in [130, 131]" etc.
};

// Envelope width histogram buckets (widest colour channel, LSB of rgba8; rgba32f: units of
// 1/255): 0, 1, 2, 3-4, 5-8, 9-16, 17-64, 65-254, 255 or unbounded.
inline constexpr int kWidthBuckets = 9;

struct Verdict {
  std::string profile;
  std::uint32_t width = 0, height = 0;
  std::vector<PixelClass> classes;    // per pixel, row-major
  std::vector<Violation> violations;  // every violating pixel, in scan order
  std::uint64_t exact = 0, permitted = 0, violation = 0;
  std::array<std::uint64_t, kReasonCount> by_reason{};
  // Pixels whose value lies inside the fast pass's single history (SceneOracle::fast_band),
  // not evaluated in full; their width-histogram entry is that history's width (no wider
  // than the full envelope's).
  std::uint64_t fast_pixels = 0;
  std::array<std::uint64_t, kWidthBuckets> width_histogram{};
  CoverageStats coverage;
  EnvelopeStats envelope;
  std::vector<int> unmodelled_draws;      // textured draws bounded by their texel hull only
  std::vector<int> format_bounded_draws;  // anisotropic draws: bounded by the format's range
  bool clean() const { return violation == 0; }
};

// Told after each band of rows the judge finishes (rows done, rows in all); returning false
// stops the judge, which then throws JudgeStopped. Process-wide (a command sets it once): for a
// progress line on a terminal and a clean stop on SIGINT / SIGTERM. Empty: none.
using JudgeProgress = std::function<bool(std::uint32_t rows_done, std::uint32_t rows)>;
void set_judge_progress(JudgeProgress f);
struct JudgeStopped : std::runtime_error {
  JudgeStopped() : std::runtime_error("the judge was stopped") {}
};

// Judges `target` (same size and formats as the scene's framebuffer) against the envelope of
// `s` under profile `p`. `reference` (optional) decides exact vs permitted.
Verdict judge(const scene::Scene& s, const image::Framebuffer& target, const image::Framebuffer* reference,
              const PrecisionProfile& p);

// Is the target's pixel inside the envelope (colour, depth, and stencil unless skipped)?
bool inside(const PixelEnvelope& e, const image::Framebuffer& fb, std::uint32_t x, std::uint32_t y,
            bool judge_stencil = true);

nlohmann::json to_json(const Verdict& v, std::size_t max_violations = 20);

}  // namespace rasterproof::oracles
