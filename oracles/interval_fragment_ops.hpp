// The fragment operations on intervals (fragops.adoc, framebuffer.adoc): the compare of a
// depth, stencil or alpha test over intervals (can it pass, can it fail), the stencil ops over
// a set of stencil values, float -> UNORM and float -> binary32 conversion of an interval
// (docs/spec-rules.md §7), and blending (framebuffer.adoc §Blending) of colour intervals. Each is
// inclusion-isotone: narrower inputs give a narrower result. The envelope (envelope.cpp,
// scenarios.cpp) and the fast pass (fast_pass.cpp) share them; they are inline because the
// fast pass calls several per pixel.
#pragma once

#include <algorithm>
#include <array>
#include <bitset>
#include <cmath>
#include <cstdint>

#include "oracles/interval.hpp"
#include "oracles/profile.hpp"
#include "scene/scene.hpp"

namespace rasterproof::oracles {

inline constexpr double kFloat32Ulp = 0x1p-23;  // relative spacing of binary32 (ULP at 1)

inline int unorm_bits(scene::DepthFormat f) { return f == scene::DepthFormat::d16 ? 16 : 24; }

// Can some pair (a in [al, ah], b in [bl, bh]) pass / fail "a OP b"? (VkCompareOp, reference
// OP test.) T: double for the envelope's intervals, float for the fast pass's stored ends.
template <class T>
[[gnu::always_inline]] inline void compare_ends(scene::CompareOp op, T al, T ah, T bl, T bh, bool& can_pass,
                                                bool& can_fail) {
  const bool pt = al == ah && bl == bh && al == bl;  // both the same single value
  const bool overlap = al <= bh && bl <= ah;
  switch (op) {
    case scene::CompareOp::never: can_pass = false, can_fail = true; break;
    case scene::CompareOp::always: can_pass = true, can_fail = false; break;
    case scene::CompareOp::less: can_pass = al < bh, can_fail = ah >= bl; break;
    case scene::CompareOp::less_or_equal: can_pass = al <= bh, can_fail = ah > bl; break;
    case scene::CompareOp::greater: can_pass = ah > bl, can_fail = al <= bh; break;
    case scene::CompareOp::greater_or_equal: can_pass = ah >= bl, can_fail = al < bh; break;
    case scene::CompareOp::equal: can_pass = overlap, can_fail = !pt; break;
    case scene::CompareOp::not_equal: can_pass = !pt, can_fail = overlap; break;
  }
}
inline void compare_iv(scene::CompareOp op, Iv a, Iv b, bool& can_pass, bool& can_fail) {
  compare_ends(op, a.lo, a.hi, b.lo, b.hi, can_pass, can_fail);
}

// The alpha test's possible outcomes on a fragment alpha in `a` (GL semantics, the reference
// value clamped to [0, 1] and taken as a float; an rgba8 target's alpha clamped to [0, 1]); ties
// MAY by the intervals. evaluate() (envelope.cpp alpha_test) and the fast pass share it.
inline void alpha_test_outcomes(const scene::AlphaTest& at, Iv a, bool unorm8, bool& pass, bool& fail) {
  if (unorm8) a = clamp(a, 0, 1);
  if (!a.finite() && !(a.lo <= a.hi)) a = Iv::entire();
  const double ref = std::clamp(double(at.reference), 0.0, 1.0);
  compare_iv(at.compare, a, Iv(double(float(ref))), pass, fail);
}

inline bool compare_exact(scene::CompareOp op, unsigned a, unsigned b) {
  switch (op) {
    case scene::CompareOp::never: return false;
    case scene::CompareOp::less: return a < b;
    case scene::CompareOp::equal: return a == b;
    case scene::CompareOp::less_or_equal: return a <= b;
    case scene::CompareOp::greater: return a > b;
    case scene::CompareOp::not_equal: return a != b;
    case scene::CompareOp::greater_or_equal: return a >= b;
    case scene::CompareOp::always: return true;
  }
  return false;
}

inline unsigned stencil_op(scene::StencilOp op, unsigned s, unsigned ref) {
  switch (op) {
    case scene::StencilOp::keep: return s;
    case scene::StencilOp::zero: return 0;
    case scene::StencilOp::replace: return ref & 0xff;
    case scene::StencilOp::increment_and_clamp: return s == 0xff ? s : s + 1;
    case scene::StencilOp::decrement_and_clamp: return s == 0 ? s : s - 1;
    case scene::StencilOp::invert: return ~s & 0xff;
    case scene::StencilOp::increment_and_wrap: return (s + 1) & 0xff;
    case scene::StencilOp::decrement_and_wrap: return (s - 1) & 0xff;
  }
  return s;
}

inline std::bitset<256> apply_stencil(const std::bitset<256>& in, scene::StencilOp op, const scene::StencilFace& f) {
  if (op == scene::StencilOp::keep) return in;
  std::bitset<256> out;
  const unsigned wm = f.write_mask & 0xff;
  for (unsigned s = 0; s < 256; ++s)
    if (in.test(s)) out.set((s & ~wm & 0xff) | (stencil_op(op, s, f.reference) & wm));
  return out;
}

// Float -> stored UNORM8 / UNORMn range (docs/spec-rules.md §7).
// Fast path: a double product (or sum) whose value is more than kIntegerMargin away from every
// integer floors (ceils) like every value within a few ULP of it, so the outward-rounded interval
// below would give the same integer; only values near an integer take the interval path.
inline constexpr double kIntegerMargin = 0x1p-20;  // >> the few ULP (<= 2^-26 below 2^24) of the expressions
// floor / ceil of a value in [0, 2^52] (the arguments here: v (2^n - 1) (+ 1/2), v in [0, 1],
// n <= 24) by integer truncation: the x86-64 baseline has no rounding instruction, and libm's
// floor is a call on the judge's hottest path.
inline double floor_small(double v) {
  const double t = double(std::int64_t(v));
  return t > v ? t - 1 : t;
}
inline double ceil_small(double v) {
  const double t = double(std::int64_t(v));
  return t < v ? t + 1 : t;
}
inline bool far_from_integer(double v, double margin = kIntegerMargin) {
  const double f = v - floor_small(v);
  return f > margin && f < 1 - margin;
}

inline Iv to_unorm(Iv v, int bits, UnormRounding r) {
  const double M = double((std::uint64_t(1) << bits) - 1);
  if (!(v.lo <= v.hi)) return {0, M};  // NaN: any value (undefined)
  const double lo = std::clamp(v.lo, 0.0, 1.0), hi = std::clamp(v.hi, 0.0, 1.0);
  if (r == UnormRounding::nearest) {
    const double a = lo * M + 0.5, b = hi * M + 0.5;
    if (far_from_integer(a) && far_from_integer(b)) return {floor_small(a), floor_small(b)};
    // floor(v (2^n - 1) + 1/2), the reference's own expression, in outward-rounded intervals
    // (exact where the double arithmetic is exact, so ties land where the reference puts them).
    return {floor_small((Iv(lo) * Iv(M) + Iv(0.5)).lo), floor_small((Iv(hi) * Iv(M) + Iv(0.5)).hi)};
  }
  // Products by 2^n - 1 are exact for most values (Iv keeps exact products exact), so exact
  // integers map exactly (0 -> 0, 1 -> 2^n - 1: their products need no interval).
  const double a = lo * M, b = hi * M;
  if ((lo == 0 || lo == 1 || far_from_integer(a)) && (hi == 0 || hi == 1 || far_from_integer(b)))
    return {floor_small(a), ceil_small(b)};
  return {std::max(0.0, floor_small((Iv(lo) * Iv(M)).lo)), std::min(M, ceil_small((Iv(hi) * Iv(M)).hi))};
}

// The fast pass's UNORM conversion of [L(l), U(h)] to 0..M (fast_apply), inline, where each end
// is far from a rounding boundary: the same integers as to_unorm (UNORM8 colour after
// to_float32 under the reference profile, `float_first`: float rounding moves a value in [0, 1]
// by at most 2^-25, 255 * 2^-25 < 2^-17 on the UNORM scale, far below the 2^-14 margin used
// then). False: not decided here.
inline bool quick_unorm(double l, double h, double M, bool float_first, UnormRounding r, Iv& out) {
  const double margin = float_first ? 0x1p-14 : kIntegerMargin;
  if (std::isnan(l) || std::isnan(h)) return false;
  // Clamped to [0, 1] first (docs/spec-rules.md §7); the products below are then in [0, M + 1/2], where
  // truncation is floor. Written without branches: both ends' tests are combined at the end.
  const double lc = std::min(std::max(l, 0.0), 1.0), hc = std::min(std::max(h, 0.0), 1.0);
  const auto far = [margin](double f) { return (f > margin) & (f < 1 - margin); };
  if (r == UnormRounding::nearest) {
    // floor(v M + 1/2): 0 and 1 give 1/2 and M + 1/2 (exact), far from an integer.
    const double a = lc * M + 0.5, b = hc * M + 0.5;
    const double ta = double(std::int64_t(a)), tb = double(std::int64_t(b));
    if (!(far(a - ta) & far(b - tb))) return false;
    out = Iv(ta, tb);
    return true;
  }
  // floor(v M) and ceil(v M); 0 and 1 map exactly (0 and M).
  const double a = lc * M, b = hc * M;
  const double ta = double(std::int64_t(a)), tb = double(std::int64_t(b));
  const bool oka = (lc == 0) | (lc == 1) | far(a - ta), okb = (hc == 0) | (hc == 1) | far(b - tb);
  if (!(oka & okb)) return false;
  out = Iv(ta, b > tb ? tb + 1 : tb);
  return true;
}

// C([lo, hi]) for a conversion C to stored units whose ends are each a function of their own
// input (fast_apply): [L(lo), U(hi)], also when lo > hi (then two point conversions).
template <class Conv>
inline Iv convert_ends(const Conv& conv, double lo, double hi) {
  return lo <= hi ? conv(lo, hi) : Iv(conv(lo, lo).lo, conv(hi, hi).hi);
}

// Kept out of line: inlined into fragment_color, g++ 12 -O3 was seen to drop the float rounding
// (the interval came back unrounded); the envelope tests catch a regression.
[[gnu::noinline]] inline Iv to_float32(Iv v, UnormRounding r) {
  if (!(v.lo <= v.hi)) return Iv::entire();
  float lo = float(v.lo), hi = float(v.hi);  // round to nearest: monotone
  if (r == UnormRounding::either_neighbour) {
    lo = std::nextafter(lo, -INFINITY);
    hi = std::nextafter(hi, INFINITY);
  }
  return {double(lo), double(hi)};
}

inline Iv blend_factor(scene::BlendFactor f, int c, const std::array<Iv, 4>& s, const std::array<Iv, 4>& d,
                       const std::array<Iv, 4>& k) {
  const Iv one(1);
  switch (f) {
    case scene::BlendFactor::zero: return Iv(0);
    case scene::BlendFactor::one: return one;
    case scene::BlendFactor::src_color: return s[c];
    case scene::BlendFactor::one_minus_src_color: return one - s[c];
    case scene::BlendFactor::dst_color: return d[c];
    case scene::BlendFactor::one_minus_dst_color: return one - d[c];
    case scene::BlendFactor::src_alpha: return s[3];
    case scene::BlendFactor::one_minus_src_alpha: return one - s[3];
    case scene::BlendFactor::dst_alpha: return d[3];
    case scene::BlendFactor::one_minus_dst_alpha: return one - d[3];
    case scene::BlendFactor::constant_color: return k[c];
    case scene::BlendFactor::one_minus_constant_color: return one - k[c];
    case scene::BlendFactor::constant_alpha: return k[3];
    case scene::BlendFactor::one_minus_constant_alpha: return one - k[3];
    case scene::BlendFactor::src_alpha_saturate: return c == 3 ? one : min(s[3], one - d[3]);
  }
  return Iv(0);
}

// A value times a blend factor; a factor of exactly one or zero (ONE, ZERO, and factors that
// are 1 or 0 throughout) gives the value or zero exactly (no rounding to widen for).
inline Iv blend_term(Iv v, Iv f) {
  if (is_point(f) && v.lo <= v.hi && v.finite()) {
    if (f.lo == 1) return v;
    if (f.lo == 0) return Iv(0);
  }
  return v * f;
}
inline Iv blend_op(scene::BlendOp op, Iv s, Iv sf, Iv d, Iv df) {
  switch (op) {
    case scene::BlendOp::add: return blend_term(s, sf) + blend_term(d, df);
    case scene::BlendOp::subtract: return blend_term(s, sf) - blend_term(d, df);
    case scene::BlendOp::reverse_subtract: return blend_term(d, df) - blend_term(s, sf);
    case scene::BlendOp::min: return min(s, d);
    case scene::BlendOp::max: return max(s, d);
  }
  return Iv(0);
}

// A float value that may lie below the least normal binary32 in magnitude may also be read as
// 0 (a denormal flushed).
inline Iv may_flush(Iv v) { return v.lo < kFloatMinNormal && v.hi > -kFloatMinNormal ? hull(v, Iv(0)) : v; }

// Blending of a fragment's colour (float domain) over the stored colour `dst` (stored units):
// every factor and op in intervals, UNORM clamps, the profile's blend error
// (framebuffer.adoc §Blending); with `flush`, a float destination's denormals flushed.
// Inclusion-isotone: narrower inputs give a narrower result.
inline std::array<Iv, 4> blend_iv(const scene::Blend& b, const std::array<Iv, 4>& color, const std::array<Iv, 4>& dst,
                                  bool unorm8, double blend_lsb_error, bool flush) {
  std::array<Iv, 4> sv = color, dv, kv, out;
  for (int c = 0; c < 4; ++c) {
    dv[c] = unorm8 ? Iv(dst[c].lo / 255, dst[c].hi / 255) * Iv(1) : dst[c];
    kv[c] = Iv(b.constant[c]);
    if (unorm8) sv[c] = clamp(sv[c], 0, 1), dv[c] = clamp(dv[c], 0, 1), kv[c] = clamp(kv[c], 0, 1);
    // Float blending is fixed-function arithmetic, bound only by fundamentals.adoc §Floating-Point
    // Computation (about 1 part in 10^5, a range of at least 2^32, nothing below the normal
    // range): its inputs and results may flush denormals to zero (softpipe does; a destination
    // alpha squared by dst_color blends reaches 2.9e-39).
    if (!unorm8 && flush) sv[c] = may_flush(sv[c]), dv[c] = may_flush(dv[c]), kv[c] = may_flush(kv[c]);
    if (!(sv[c].lo <= sv[c].hi)) sv[c] = unorm8 ? Iv(0, 1) : Iv::entire();
  }
  for (int c = 0; c < 4; ++c) {
    const scene::BlendEquation& eq = c == 3 ? b.alpha : b.color;
    Iv fs = blend_factor(eq.src, c, sv, dv, kv), fd = blend_factor(eq.dst, c, sv, dv, kv);
    if (unorm8) fs = clamp(fs, 0, 1), fd = clamp(fd, 0, 1);
    Iv r = blend_op(eq.op, sv[c], fs, dv[c], fd);
    if (unorm8) {
      r = widen(r, blend_lsb_error / 255);
    } else {
      // Float destinations: blending is carried out in floating point of at least the
      // destination's precision (framebuffer.adoc §Blending), so each operation may round by an
      // ULP of its own result: a factor (1 - a) and its product (2 ULP of each term s fs, d fd)
      // and the sum (1 ULP of r). Relative to r alone, a subtraction that cancels would get
      // far less than its operands' rounding (lavapipe, seed 44 of the differential).
      const bool sum = eq.op == scene::BlendOp::add || eq.op == scene::BlendOp::subtract ||
                       eq.op == scene::BlendOp::reverse_subtract;
      const double terms = sum ? 2 * ((sv[c] * fs).mag() + (dv[c] * fd).mag()) : 0;
      // A product or the result flushed: within the least normal value of its exact value each.
      r = widen(r, blend_lsb_error * kFloat32Ulp * (terms + r.mag()) + (flush && sum ? 3 * kFloatMinNormal : 0));
    }
    out[c] = r;
  }
  return out;
}

}  // namespace rasterproof::oracles
