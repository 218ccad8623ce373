// The judge's per-pixel rule (judge.cpp) and what its loops share: whether a target's value lies
// inside a state or a fast-pass history, whether it equals the reference's (same_as_reference),
// the envelope width buckets, and PixelJudge, which judges one pixel in full. Internal to the
// judge: judge.cpp, judge_rgba8.cpp, judge_explain.cpp.
#pragma once

#include <algorithm>
#include <array>
#include <bitset>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "oracles/envelope.hpp"
#include "oracles/judge.hpp"
#include "scene/image.hpp"

namespace rasterproof::oracles {

// v within [lo, hi]; a NaN only within an unbounded interval (the envelope's "anything").
inline bool value_inside(double lo, double hi, double v) {
  if (std::isnan(v)) return std::isinf(lo) && std::isinf(hi);
  return lo <= v && v <= hi;
}

inline bool has_depth(const image::Framebuffer& fb) {
  return fb.depth_format != scene::DepthFormat::none && !fb.depth.empty();
}

inline bool color_inside(const PixelState& e, const image::Framebuffer& fb, std::size_t i, int c) {
  return value_inside(e.color[c].lo, e.color[c].hi, image::stored_color(fb, i, c));
}

inline bool color_inside_all(const PixelState& e, const image::Framebuffer& fb, std::size_t i) {
  for (int c = 0; c < 4; ++c)
    if (!color_inside(e, fb, i, c)) return false;
  return true;
}

inline bool depth_inside(const PixelState& e, const image::Framebuffer& fb, std::size_t i) {
  return !has_depth(fb) || value_inside(e.depth.lo, e.depth.hi, image::stored_depth(fb, i));
}

inline bool stencil_inside(const std::bitset<256>& set, const image::Framebuffer& fb, std::size_t i) {
  return !fb.has_stencil || fb.stencil.empty() || set.test(fb.stencil[i]);
}

inline bool stencil_inside(const PixelState& e, const image::Framebuffer& fb, std::size_t i) {
  return stencil_inside(e.stencil, fb, i);
}

// Is the target's pixel i inside a fast-pass history (envelope.hpp: stored units as floats)?
// The same tests as a PixelState's, without building one (the clear stencil set stays shared).
inline bool fast_inside_state(const FastPixel& f, const std::bitset<256>& stencil, const image::Framebuffer& fb,
                              std::size_t i) {
  for (int c = 0; c < 4; ++c)
    if (!value_inside(f.clo[std::size_t(c)], f.chi[std::size_t(c)], image::stored_color(fb, i, c))) return false;
  if (has_depth(fb) && !value_inside(f.zlo, f.zhi, image::stored_depth(fb, i))) return false;
  return stencil_inside(stencil, fb, i);
}

// A permitted pixel is `exact` where every plane the target has holds the reference's value bit
// for bit: colour (`color_bytes` of it), depth and stencil (null: the target has no such plane).
// same_as_reference gives it a framebuffer's pixel; the rgba8 loop its row pointers.
inline bool same_planes(const void* tc, const void* rc, std::size_t color_bytes, const std::uint32_t* tz,
                        const std::uint32_t* rz, const std::uint8_t* ts, const std::uint8_t* rs) {
  bool same = std::memcmp(tc, rc, color_bytes) == 0;
  if (tz) same &= *tz == *rz;
  if (ts) same &= *ts == *rs;
  return same;
}

inline bool same_as_reference(const image::Framebuffer& t, const image::Framebuffer& r, std::size_t i) {
  const bool u8 = t.color_format == scene::ColorFormat::rgba8;
  const bool z = !t.depth.empty(), st = !t.stencil.empty();
  return same_planes(u8 ? static_cast<const void*>(t.color8.data() + i * 4) : t.color32f.data() + i * 4,
                     u8 ? static_cast<const void*>(r.color8.data() + i * 4) : r.color32f.data() + i * 4,
                     u8 ? 4 : 4 * sizeof(float), z ? t.depth.data() + i : nullptr, z ? r.depth.data() + i : nullptr,
                     st ? t.stencil.data() + i : nullptr, st ? r.stencil.data() + i : nullptr);
}

// Upper ends of the width buckets 0..7 (LSB); wider: bucket 8 (judge.hpp).
inline constexpr double kWidthEdges[] = {0, 1, 2, 4, 8, 16, 64, 254};

constexpr int width_bucket_finite(double w) {
  for (int b = 0; b < 8; ++b)
    if (w <= kWidthEdges[b]) return b;
  return 8;
}

inline int width_bucket_of(double w) {
  if (!std::isfinite(w) || w >= 255) return 8;
  return width_bucket_finite(w);
}

// The same history: the same ends, bit for bit, in every channel and in depth (the clear
// history's test: a pixel whose history it is counts as background in the tightness statistic,
// judge.hpp).
inline bool same_history(const FastPixel& a, const FastPixel& b) {
  return std::memcmp(a.clo.data(), b.clo.data(), sizeof a.clo) == 0 &&
         std::memcmp(a.chi.data(), b.chi.data(), sizeof a.chi) == 0 && std::memcmp(&a.zlo, &b.zlo, sizeof a.zlo) == 0 &&
         std::memcmp(&a.zhi, &b.zhi, sizeof a.zhi) == 0;
}

// An envelope that is the state `s` alone: its hull is s in colour, depth and stencil.
inline bool envelope_is(const PixelEnvelope& e, const PixelState& s) {
  for (std::size_t k = 0; k < 4; ++k)
    if (e.color[k].lo != s.color[k].lo || e.color[k].hi != s.color[k].hi) return false;
  return e.depth.lo == s.depth.lo && e.depth.hi == s.depth.hi && e.stencil == s.stencil;
}

// Explains a violating pixel: its reason, responsible primitive and broken bound (judge_explain.cpp).
Violation explain(SceneOracle& o, const image::Framebuffer& fb, std::int32_t x, std::int32_t y,
                  const PixelEnvelope& full);

// One pixel judged in full, recorded in the verdict: inside its fast-pass history
// (`fast_inside`), else inside one the pass left pending (SceneOracle::fast_histories), else
// inside the envelope evaluate() finds; a violation is explained. Then exact or permitted. Its
// width bucket is counted, and for a covered pixel (history or envelope not the clear state
// alone) whether that bucket is tight (at most tight_bucket()); under EnvelopeWidths::full from
// the envelope, whatever decided the pixel.
class PixelJudge {
 public:
  PixelJudge(Verdict& v, SceneOracle& o, const image::Framebuffer& target, const image::Framebuffer* reference)
      : v_(v),
        o_(o),
        target_(target),
        reference_(reference),
        unorm8_(o.scene().framebuffer.color == scene::ColorFormat::rgba8),
        clear_stencil_(o.clear_state().stencil),
        clear_history_(o.clear_history()),
        tight_bucket_(width_bucket_of(v.quantisation + kTightSlackLsb)),
        clear_tight_(history_bucket(clear_history_) <= tight_bucket_),
        full_widths_(v.widths == EnvelopeWidths::full) {}

  [[gnu::noinline]] void judge(std::uint32_t x, std::uint32_t y, const FastPixel& fp, bool fast_inside);
  // The generic row: every pixel of row y from its history `row`.
  void judge_row(std::uint32_t y, const FastPixel* row);

  Verdict& verdict() { return v_; }
  const image::Framebuffer& target() const { return target_; }
  const image::Framebuffer* reference() const { return reference_; }
  const FastPixel& clear_history() const { return clear_history_; }
  // The widest tight bucket: quantisation + kTightSlackLsb (0, 1 or 2 LSB) is a bucket's upper
  // end, so a width is at most it exactly when its bucket is at most this one.
  int tight_bucket() const { return tight_bucket_; }
  bool clear_tight() const { return clear_tight_; }  // the clear history's bucket is tight

 private:
  // The pixel's envelope evaluated (into e_), its width and coverage counted.
  void count_envelope(std::uint32_t x, std::uint32_t y);
  // The width bucket of a history's widest colour channel.
  int history_bucket(const FastPixel& f) const {
    float w = 0;
    for (std::size_t k = 0; k < 4; ++k) w = std::max(w, f.chi[k] - f.clo[k]);
    return width_bucket_of(unorm8_ ? w : w * 255.0);
  }
  void count_width(int bucket, bool covered) {
    ++v_.width_histogram[std::size_t(bucket)];
    v_.covered += covered;
    v_.tight += covered && bucket <= tight_bucket_;
  }

  Verdict& v_;
  SceneOracle& o_;
  const image::Framebuffer& target_;
  const image::Framebuffer* reference_;
  const bool unorm8_;
  const std::bitset<256>& clear_stencil_;
  const FastPixel clear_history_;
  const int tight_bucket_;
  const bool clear_tight_;
  const bool full_widths_;  // EnvelopeWidths::full: every pixel's width from its envelope
  PixelEnvelope e_;         // scratch of evaluate()
  FastPixel alt_[2];        // scratch of fast_histories()
};

// The judge's loop for rgba8 targets with UNORM depth or none and no stencil plane, row y of the
// band `row` (judge_rgba8.cpp): the pixels inside their fast-pass histories (and, with
// `clear_point`, those out of every primitive's reach that hold the clear value) are counted in
// tight loops on the stored integers; every other pixel goes to PixelJudge::judge.
struct ClearValue {
  bool point = false;             // the clear state is one value (rgba8, UNORM depth)
  std::uint32_t rgba = 0, z = 0;  // its bytes r, g, b, a (little-endian) and depth
};
ClearValue clear_value(const FastPixel& clear, bool depth_u);
void judge_row_rgba8(PixelJudge& pj, std::uint32_t y, const FastPixel* row, const ClearValue& clear,
                     const SceneOracle::RowSpan* reach);

}  // namespace rasterproof::oracles
