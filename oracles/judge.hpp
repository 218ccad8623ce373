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
// fallbacks, envelope width histogram (LSB), and the envelope's tightness: covered pixels and
// those whose width is at most the format's quantisation + 1 LSB (docs/oracles.md, "Envelope
// width"), with the scene's feature family.
//
// Multisampled scenes: judge_multisample.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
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

// The envelope's latitude above a format's own quantisation that still counts as tight, in LSB
// (rgba32f: units of 1/255).
inline constexpr double kTightSlackLsb = 1;

// The width a single exact value takes in the stored format after the profile's conversion, in
// LSB: rgba8 under UnormRounding::either_neighbour 1 (a non-integer value admits its two
// neighbours), under nearest 0; rgba32f 0 (no UNORM conversion; a float's rounding is far below
// 1/255).
double quantisation_lsb(const PrecisionProfile& p, scene::ColorFormat f);

// The widths the histogram and the tightness count. `recorded`: a pixel the fast pass decides
// counts its history's width (no wider than the envelope's; the judge's own, no extra work);
// `full`: every pixel's envelope is evaluated in full for its width (as slow as judging every
// pixel without the fast pass; the verdict is the same).
enum class EnvelopeWidths : std::uint8_t { recorded, full };

// The feature family a scene's pixels are counted under: textured (some draw is textured), else
// lit (some draw is lit), else unlit. Per scene: the fast pass does not record which draw
// covers a pixel.
enum class Family : std::uint8_t { unlit, lit, textured };
Family family_of(const scene::Scene& s);
std::string_view family_name(Family f);

struct Verdict {
  std::string profile;
  std::uint32_t width = 0, height = 0;
  std::vector<PixelClass> classes;    // per pixel, row-major
  std::vector<Violation> violations;  // every violating pixel, in scan order
  std::uint64_t exact = 0, permitted = 0, violation = 0;
  std::array<std::uint64_t, kReasonCount> by_reason{};
  // Pixels whose value lies inside the fast pass's single history (SceneOracle::fast_band),
  // not evaluated in full; their width-histogram entry is that history's width (no wider
  // than the full envelope's), under EnvelopeWidths::full the envelope's.
  std::uint64_t fast_pixels = 0;
  std::array<std::uint64_t, kWidthBuckets> width_histogram{};
  // Covered pixels: those whose fast-pass history or envelope is not the clear state alone;
  // tight: those among them whose width (as in the histogram) is at most quantisation + 1 LSB.
  std::uint64_t covered = 0, tight = 0;
  // Pixels the fast pass decided from an instance's own codes (FastPixel::instance) under
  // EnvelopeWidths::recorded: their width is not recorded (neither in the histogram nor among
  // the covered pixels); EnvelopeWidths::full measures them.
  std::uint64_t unmeasured = 0;
  double quantisation = 0;  // quantisation_lsb of the profile and colour format, LSB
  EnvelopeWidths widths = EnvelopeWidths::recorded;
  Family family = Family::unlit;
  double tight_share() const { return covered ? double(tight) / double(covered) : 0.0; }  // 0: none covered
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
              const PrecisionProfile& p, EnvelopeWidths widths = EnvelopeWidths::recorded);

// A multisampled scene's judge (judge_multisample.cpp; judge() calls it for samples > 1): the
// resolved image against the resolve of its samples' envelopes, every pixel in full.
Verdict judge_multisample(const scene::Scene& s, const image::Framebuffer& target, const image::Framebuffer* reference,
                          const PrecisionProfile& p);

// Is the target's pixel inside the envelope (colour, depth, and stencil unless skipped)?
bool inside(const PixelEnvelope& e, const image::Framebuffer& fb, std::uint32_t x, std::uint32_t y,
            bool judge_stencil = true);

nlohmann::json to_json(const Verdict& v, std::size_t max_violations = 20);

}  // namespace rasterproof::oracles
