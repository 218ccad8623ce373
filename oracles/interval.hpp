// Closed intervals of doubles with outward rounding: every operation's result is widened by one
// ULP on each side, so the exact result of the exact operation on any members lies inside
// (IEEE round-to-nearest errs by at most half an ULP). The "filtered" half of the oracles: a
// decision taken on an Interval is exact whenever the interval alone decides it.
// Does not implement: directed rounding modes (portable nextafter instead), transcendental
// functions other than sqrt.
#pragma once

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cmath>
#include <limits>

namespace rasterproof::oracles {

struct Iv {
  double lo = 0, hi = 0;
  constexpr Iv() = default;
  constexpr Iv(double v) : lo(v), hi(v) {}  // NOLINT: implicit from a point
  constexpr Iv(double l, double h) : lo(l), hi(h) {}
  static Iv entire() {
    return {-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  }
  double mid() const { return lo + (hi - lo) / 2; }
  double width() const { return hi - lo; }
  bool contains(double v) const { return lo <= v && v <= hi; }
  bool finite() const { return std::isfinite(lo) && std::isfinite(hi); }
  double mag() const { return std::max(std::abs(lo), std::abs(hi)); }
};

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
        std::fma(a.lo, b.lo, -p) == 0)
      return {p, p};
  }
  const double p[4] = {a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi};
  double l = p[0], h = p[0];
  for (double v : p) {
    if (std::isnan(v)) return Iv::entire();  // 0 * inf
    l = std::min(l, v), h = std::max(h, v);
  }
  return outward(l, h);
}
inline Iv operator/(Iv a, Iv b) {
  if (b.lo <= 0 && b.hi >= 0) return Iv::entire();
  if (is_point(a) && is_point(b)) {
    const double q = a.lo / b.lo;
    if (std::isfinite(q) && (q == 0 ? a.lo == 0 : std::abs(q) >= 0x1p-969) &&
        std::fma(-q, b.lo, a.lo) == 0)
      return {q, q};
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
inline Iv sqrt(Iv a) {
  return {a.lo > 0 ? down(std::sqrt(a.lo)) : 0.0, up(std::sqrt(std::max(a.hi, 0.0)))};
}
inline Iv max(Iv a, Iv b) { return {std::max(a.lo, b.lo), std::max(a.hi, b.hi)}; }
inline Iv min(Iv a, Iv b) { return {std::min(a.lo, b.lo), std::min(a.hi, b.hi)}; }
inline Iv clamp(Iv a, double l, double h) {
  return {std::clamp(a.lo, l, h), std::clamp(a.hi, l, h)};
}

}  // namespace rasterproof::oracles
