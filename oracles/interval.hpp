// Closed intervals of doubles with outward rounding: every operation's result is widened by one
// ULP on each side, so the exact result of the exact operation on any members lies inside
// (IEEE round-to-nearest errs by at most half an ULP). The "filtered" half of the oracles: a
// decision taken on an Interval is exact whenever the interval alone decides it.
// Does not implement: directed rounding modes (portable nextafter instead), transcendental
// functions other than sqrt.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

namespace rasterproof::oracles {

struct Iv {
  double lo = 0, hi = 0;
  constexpr Iv() = default;
  constexpr Iv(double v) : lo(v), hi(v) {}  // NOLINT: implicit from a point
  constexpr Iv(double l, double h) : lo(l), hi(h) {}
  static Iv entire() { return {-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()}; }
  double mid() const { return lo + (hi - lo) / 2; }
  double width() const { return hi - lo; }
  bool contains(double v) const { return lo <= v && v <= hi; }
  bool finite() const { return std::isfinite(lo) && std::isfinite(hi); }
  double mag() const { return std::max(std::abs(lo), std::abs(hi)); }
};

// The least normal binary32 value: below it a shader (spirvenv.adoc §Precision and Operation of
// SPIR-V Instructions) or a fixed-function float operation (blending: interval_fragment_ops.hpp)
// may flush a value to zero.
inline constexpr double kFloatMinNormal = 0x1p-126;

// The neighbouring doubles (std::nextafter's results, without its libm call: the judge's hot
// path widens every interval operation). IEEE binary64 bit patterns are ordered like the values
// within each sign, so the next double away from zero is the pattern + 1, towards zero - 1.
inline double up(double v) {
  if (!(v < std::numeric_limits<double>::infinity())) return v;  // +inf, NaN
  if (v == 0) return std::numeric_limits<double>::denorm_min();
  const auto b = std::bit_cast<std::uint64_t>(v);
  return std::bit_cast<double>(v > 0 ? b + 1 : b - 1);
}
inline double down(double v) { return -up(-v); }
inline Iv outward(double l, double h) {
  if (std::isnan(l) || std::isnan(h)) return Iv::entire();
  return {down(l), up(h)};
}

// Point operands whose result is exact (checked with error-free transformations) give a point:
// exact arithmetic stays exact, which keeps identical computations identical.
inline bool is_point(Iv a) { return a.lo == a.hi; }
// The rounding error a*b - p of p = fl(a*b), exactly (Dekker's product with Veltkamp's split:
// plain additions and multiplications, no libm call; the hot path of the judge). Needs
// |a|, |b| < 2^995 (the split's constant must not overflow) and no underflow of the partial
// products (callers require |p| >= 2^-969); outside that range it defers to std::fma. Relies on
// a*b + c not being contracted into an FMA (the oracles are built with -ffp-contract=off).
inline double product_error(double a, double b, double p) {
  if (!(std::abs(a) < 0x1p995 && std::abs(b) < 0x1p995)) return std::fma(a, b, -p);
  constexpr double kSplit = 0x1p27 + 1;
  const double ca = kSplit * a, ah = ca - (ca - a), al = a - ah;
  const double cb = kSplit * b, bh = cb - (cb - b), bl = b - bh;
  return ((ah * bh - p) + ah * bl + al * bh) + al * bl;
}
// Is q = fl(a / b) the exact quotient? a - q*b = (a - p) - e with p + e = q*b exactly; a - p is
// itself exact when p is within a factor 2 of a (Sterbenz), the only case where q can be exact.
inline bool quotient_exact(double a, double b, double q) {
  if (q == 0) return a == 0;
  const double p = q * b;
  if (!std::isfinite(p) || p == 0) return false;
  const double e = product_error(q, b, p);
  if (!(a / 2 <= p && p <= 2 * a) && !(2 * a <= p && p <= a / 2)) return false;
  return a - p == e;
}
inline bool exact_sum(double a, double b, double s) {
  if (!std::isfinite(s)) return false;
  const double bb = s - a;
  return (a - (s - bb)) + (b - bb) == 0;
}
inline Iv operator+(Iv a, Iv b) {
  if (is_point(a) && is_point(b)) {
    const double s = a.lo + b.lo;
    if (exact_sum(a.lo, b.lo, s)) return {s, s};
  }
  return outward(a.lo + b.lo, a.hi + b.hi);
}
inline Iv operator-(Iv a) { return {-a.hi, -a.lo}; }
inline Iv operator-(Iv a, Iv b) { return a + (-b); }
inline Iv operator*(Iv a, Iv b) {
  if (is_point(a) && is_point(b)) {
    const double p = a.lo * b.lo;
    if (std::isfinite(p) && (p == 0 ? (a.lo == 0 || b.lo == 0) : std::abs(p) >= 0x1p-969) &&
        product_error(a.lo, b.lo, p) == 0)
      return {p, p};
  }
  // Sign cases first (one product per bound); the general case takes all four.
  double l, h;
  if (a.lo >= 0 && b.lo >= 0)
    l = a.lo * b.lo, h = a.hi * b.hi;
  else if (a.lo >= 0 && b.hi <= 0)
    l = a.hi * b.lo, h = a.lo * b.hi;
  else if (a.hi <= 0 && b.lo >= 0)
    l = a.lo * b.hi, h = a.hi * b.lo;
  else if (a.hi <= 0 && b.hi <= 0)
    l = a.hi * b.hi, h = a.lo * b.lo;
  else {
    const double p[4] = {a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi};
    l = p[0], h = p[0];
    for (double v : p) {
      if (std::isnan(v)) return Iv::entire();  // 0 * inf
      l = std::min(l, v), h = std::max(h, v);
    }
  }
  if (std::isnan(l) || std::isnan(h)) return Iv::entire();  // 0 * inf, NaN bounds
  return outward(l, h);
}
inline Iv operator/(Iv a, Iv b) {
  if (b.lo <= 0 && b.hi >= 0) return Iv::entire();
  if (is_point(a) && is_point(b)) {
    const double q = a.lo / b.lo;
    if (std::isfinite(q) && (q == 0 ? a.lo == 0 : std::abs(q) >= 0x1p-969) && quotient_exact(a.lo, b.lo, q))
      return {q, q};
  }
  if (b.lo > 0 && std::isfinite(b.hi) && a.finite()) {  // the common case: two quotients
    if (a.lo >= 0) return outward(a.lo / b.hi, a.hi / b.lo);
    if (a.hi <= 0) return outward(a.lo / b.lo, a.hi / b.hi);
    return outward(a.lo / b.lo, a.hi / b.lo);
  }
  return a * outward(1 / b.hi, 1 / b.lo);
}
inline Iv hull(Iv a, Iv b) { return {std::min(a.lo, b.lo), std::max(a.hi, b.hi)}; }
inline Iv widen(Iv a, double e) { return outward(a.lo - e, a.hi + e); }
inline Iv abs(Iv a) {
  if (a.lo >= 0) return a;
  if (a.hi <= 0) return -a;
  return {0, std::max(-a.lo, a.hi)};
}
inline Iv sqrt(Iv a) { return {a.lo > 0 ? down(std::sqrt(a.lo)) : 0.0, up(std::sqrt(std::max(a.hi, 0.0)))}; }
inline Iv max(Iv a, Iv b) { return {std::max(a.lo, b.lo), std::max(a.hi, b.hi)}; }
inline Iv min(Iv a, Iv b) { return {std::min(a.lo, b.lo), std::min(a.hi, b.hi)}; }
inline Iv clamp(Iv a, double l, double h) { return {std::clamp(a.lo, l, h), std::clamp(a.hi, l, h)}; }

// w = n / (n + K) for n, K independent intervals (perspective weights: n = b_k / w_k, K the other
// two terms; sum = n + K in intervals): n / sum
// in intervals, and where n + K > 0 and K >= 0 throughout, also the exact range of the quotient,
// which is then increasing in n (dw/dn = K / (n + K)^2) and monotonic in K (dw/dK = -n / (n +
// K)^2): its bounds lie at n's ends and K's corners. Each quotient rounds twice: the sum (exact
// where it cancels, by Sterbenz's lemma, else within 2^-52 of it) and the division, at most 3
// ULP in all, so four neighbouring doubles outwards bound it. The exact range lies inside
// n / sum; where it does not apply, n / sum.
inline Iv share_of_sum(Iv n, Iv K, Iv sum) {
  if (!(sum.lo > 0) || !(K.lo >= 0) || !n.finite() || !K.finite()) return n / sum;
  const auto at = [](double nn, double kk) { return nn / (nn + kk); };
  // With n >= 0 the quotient decreases in K: the lower end at K.hi, the upper at K.lo.
  const double l = n.lo >= 0 ? at(n.lo, K.hi) : std::min(at(n.lo, K.lo), at(n.lo, K.hi));
  const double h = n.hi >= 0 ? at(n.hi, K.lo) : std::max(at(n.hi, K.lo), at(n.hi, K.hi));
  const double lo = down(down(down(down(l)))), hi = up(up(up(up(h))));
  return Iv(lo, hi);
}

}  // namespace rasterproof::oracles
