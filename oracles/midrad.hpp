// Midpoint-radius arithmetic (docs/oracles.md "Speed"): a value v with a radius r such that
// the exact real result of the exact operations on any inputs within their radii lies in
// [v - r, v + r]. The fast pass computes one instance of an envelope's interval expression this
// way (the lit colour: lighting_point.hpp; a texture's sample: texture_envelope.hpp
// sample_point), in doubles without rounding modes.
//
// Radii: each operation's exact error bound from its operands' radii, plus the rounding of its
// double (2^-52 of it, twice the unit roundoff: the bound's own rounding included), the whole
// times 1 + 2^-48 for the few roundings of the bound, plus 2^-1000 for an underflow. A bound that
// cannot be given (a divisor or a square root's argument whose range reaches 0) is infinite:
// callers test finite() before they use a result.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "oracles/interval.hpp"

namespace rasterproof::oracles {

// A value whose exact counterpart lies in [v - r, v + r].
struct Mr {
  double v = 0, r = 0;
};
using Mr3 = std::array<Mr, 3>;

// A point of interval `i` (its middle, inside it): an instance the interval admits. Infinite or
// empty intervals give a NaN (nothing is followed through it).
inline double pick(Iv i) {
  if (!(i.lo <= i.hi) || !i.finite()) return std::numeric_limits<double>::quiet_NaN();
  return std::clamp(i.lo + (i.hi - i.lo) / 2, i.lo, i.hi);
}
inline Mr pick_mr(Iv i) { return {pick(i), 0}; }
inline bool finite(const Mr& a) { return std::isfinite(a.v) && std::isfinite(a.r); }

namespace mr {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

// The radius of a result v whose exact error from its operands is at most e (above).
inline double grow(double e, double v) { return (e + std::abs(v) * 0x1p-52) * (1 + 0x1p-48) + 0x1p-1000; }

// The midpoint-radius form of [lo, hi] (lo <= hi): its middle and the larger half, grown.
inline Mr from_range(double lo, double hi) {
  const double v = lo + (hi - lo) / 2;
  return {v, grow(std::max(v - lo, hi - v), 0)};
}

// [v - r, v + r] outwards (exact for r = 0).
inline double lower(const Mr& a) { return a.r == 0 ? a.v : down(a.v - a.r); }
inline double upper(const Mr& a) { return a.r == 0 ? a.v : up(a.v + a.r); }

inline Mr add(Mr a, Mr b) {
  const double v = a.v + b.v;
  return {v, grow(a.r + b.r, v)};
}
inline Mr sub(Mr a, Mr b) {
  const double v = a.v - b.v;
  return {v, grow(a.r + b.r, v)};
}
inline Mr neg(Mr a) { return {-a.v, a.r}; }
inline Mr mul(Mr a, Mr b) {
  const double v = a.v * b.v;
  return {v, grow(std::abs(a.v) * b.r + a.r * std::abs(b.v) + a.r * b.r, v)};
}
// a times an exact double b.
inline Mr scale(Mr a, double b) {
  const double v = a.v * b;
  return {v, grow(a.r * std::abs(b), v)};
}
// |a / b - av / bv| <= (ar + |av / bv| br) / (|bv| - br) where |bv| > br; else unbounded.
inline Mr div(Mr a, Mr b) {
  const double v = a.v / b.v;
  const double den = std::abs(b.v) - b.r;
  if (!(den > 0)) return {v, kInf};
  return {v, grow((a.r + std::abs(v) * (1 + 0x1p-50) * b.r) / den, v)};
}
// |sqrt(x) - sqrt(xv)| = |x - xv| / (sqrt(x) + sqrt(xv)) <= xr / (sqrt(xv - xr) + sqrt(xv)).
inline Mr sqrt_mr(Mr a) {
  const double lo = a.v - a.r;
  if (!(lo > 0)) return {std::sqrt(std::max(a.v, 0.0)), kInf};
  const double v = std::sqrt(a.v);
  return {v, grow(a.r / (std::sqrt(lo) * (1 - 0x1p-50) + v * (1 - 0x1p-50)), v)};
}
// a . b in one bound: the operands' part sum_k |av_k| br_k + ar_k |bv_k| + ar_k br_k, and the
// rounding of three products and two sums, at most 3 u sum_k |av_k bv_k| (u = 2^-53; taken as
// 2^-51 of the sum).
inline Mr dot(const Mr3& a, const Mr3& b) {
  const double p0 = a[0].v * b[0].v, p1 = a[1].v * b[1].v, p2 = a[2].v * b[2].v;
  const double v = (p0 + p1) + p2;
  double e = std::abs(p0) + std::abs(p1) + std::abs(p2);
  e *= 0x1p-51;
  for (std::size_t k = 0; k < 3; ++k) e += std::abs(a[k].v) * b[k].r + a[k].r * std::abs(b[k].v) + a[k].r * b[k].r;
  return {v, e * (1 + 0x1p-48) + 0x1p-1000};
}

// max(x, 0), min(x, 1) and clamp(x, 0, 1): exact operations, 1-Lipschitz.
inline Mr max0(Mr a) {
  if (lower(a) >= 0) return a;
  if (upper(a) <= 0) return {0, 0};
  return from_range(0, upper(a));
}
inline Mr min1(Mr a) {
  if (upper(a) <= 1) return a;
  if (lower(a) >= 1) return {1, 0};
  return from_range(lower(a), 1);
}
inline Mr clamp01(Mr a) { return min1(max0(a)); }

// An upper bound of each exact value (upper) and a lower bound (lower), channel by channel.
template <std::size_t N>
inline void bounds(const std::array<Mr, N>& a, std::array<double, N>& up_bound, std::array<double, N>& lo_bound) {
  for (std::size_t k = 0; k < N; ++k) up_bound[k] = upper(a[k]), lo_bound[k] = lower(a[k]);
}
// floor of every value within the radius, where it is one integer; false otherwise.
inline bool floor_decided(const Mr& a, double& f) {
  f = std::floor(lower(a));
  return std::isfinite(f) && std::floor(upper(a)) == f;
}

}  // namespace mr
}  // namespace rasterproof::oracles
