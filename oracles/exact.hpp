// The exact core: GMP rationals (through CGAL::Gmpq) and MPFR, behind plain-double interfaces so
// that CGAL's templates and -frounding-math stay in exact.cpp alone.
//
// Implements:
// - snap_range_exact: the admissible snapped positions of one window coordinate
//   x = scale * (num / den) + offset (every operand a double, taken at its exact value) with an
//   absolute error bound e: floor/ceil ("either" rounding) or round-half-even of x -+ e, decided
//   in rationals; the fallback of the filtered test in vertex_setup.cpp.
// - clip_triangle_exact: Sutherland-Hodgman clipping of a clip-space triangle against
//   w >= kClipMinW, the near (z >= 0) and far (z <= w) planes and a guard band |x|,|y| <= G w,
//   in rationals; every output vertex is returned as its exact barycentric weights over the
//   input triangle and its exact clip position, each enclosed in a double interval (the
//   tightest one where the rationals ran; the interval filter's, at most 2^-46 of the
//   triangle's magnitude wide, where that decided).
// - cot_half_angle_deg: cot(deg * pi / 360) enclosed by MPFR at 128 bits (perspective matrices).
// Counters of how often each ran are the caller's (primitive_setup.cpp, vertex_setup.cpp).
//
// Does not implement: exact lines clipping (lines get a sound MAY envelope), user clip planes.
#pragma once

#include <array>
#include <cstdint>

#include "oracles/interval.hpp"
#include "oracles/profile.hpp"

namespace rasterproof::oracles::exact {

inline constexpr double kClipMinW = 0x1p-60;  // smallest w kept by clipping (clip units)
inline constexpr int kMaxClipVertices = 3 + 7;

// [lo, hi] in subpixel units (2^-bits pixels); false when out of int64 range or not finite.
bool snap_range_exact(double num, double den, double scale, double offset, double e, int bits, SnapRounding rounding,
                      std::int64_t& lo, std::int64_t& hi);

struct ClippedPoint {
  std::array<Iv, 3> lambda;  // exact barycentric weights over the input triangle
  std::array<Iv, 4> pos;     // exact clip position
  int original = -1;         // index of the input vertex when unmoved, else -1
  int plane = -1;            // the plane that created it (0 w, 1 near, 2 far, 3-6 guard), or -1
};

struct ClipPlanes {
  bool near = true, far = true;
  double guard = 64;  // |x|, |y| <= guard * w
};

// Returns the vertex count (0 = nothing left, else >= 3). Filtered: the same clipping in
// outward-rounded double intervals first, which enclose the exact rationals; the rationals run
// only where an interval cannot decide a side or grows wider than 2^-46 of the triangle's
// magnitude (`rationals`, when given, says whether they ran).
int clip_triangle_exact(const std::array<std::array<double, 4>, 3>& p, const ClipPlanes& planes,
                        std::array<ClippedPoint, kMaxClipVertices>& out, bool* rationals = nullptr);

// True when the triangle lies inside every enabled plane (no clipping needed); cheap filter
// first, exact when the filter cannot decide.
bool inside_all_planes(const std::array<std::array<double, 4>, 3>& p, const ClipPlanes& planes);

Iv cot_half_angle_deg(double deg);

}  // namespace rasterproof::oracles::exact
