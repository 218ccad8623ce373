// The only translation unit that includes CGAL, GMP and MPFR (see exact.hpp).
#include "oracles/exact.hpp"

#include <CGAL/Gmpq.h>
#include <gmp.h>
#include <mpfr.h>

#include <bit>
#include <cstdint>

#include <cmath>

namespace rasterproof::oracles::exact {

namespace {

using Q = CGAL::Gmpq;

// floor(q) as int64; false when out of range.
bool floor_q(const Q& q, std::int64_t& out) {
  mpz_t z;
  mpz_init(z);
  mpz_fdiv_q(z, mpq_numref(q.mpq()), mpq_denref(q.mpq()));
  const bool ok = mpz_sizeinbase(z, 2) < 62;
  if (ok) out = mpz_get_si(z);
  mpz_clear(z);
  return ok;
}

bool ceil_q(const Q& q, std::int64_t& out) {
  if (!floor_q(-q, out)) return false;
  out = -out;
  return true;
}

// Round half to even.
bool rne_q(const Q& q, std::int64_t& out) {
  std::int64_t f;
  if (!floor_q(q, f)) return false;
  const Q frac = q - Q(double(f));
  const Q half(1, 2);
  if (frac < half)
    out = f;
  else if (frac > half)
    out = f + 1;
  else
    out = (f % 2 == 0) ? f : f + 1;
  return true;
}

struct QPoint {
  std::array<Q, 4> pos;
  std::array<Q, 3> lam;
  int original = -1;
  int plane = -1;
};

// The signed distance to a clip plane (>= 0: inside), in rationals (Q) or intervals (Iv).
template <class T>
T plane_distance_of(int plane, const std::array<T, 4>& p, const T& guard) {
  switch (plane) {
    case 0: return p[3] - T(kClipMinW);
    case 1: return p[2];
    case 2: return p[3] - p[2];
    case 3: return p[0] + guard * p[3];
    case 4: return guard * p[3] - p[0];
    case 5: return p[1] + guard * p[3];
    default: return guard * p[3] - p[1];
  }
}

Q plane_distance(int plane, const QPoint& v, const Q& guard) { return plane_distance_of(plane, v.pos, guard); }

bool plane_on(int plane, const ClipPlanes& pl) {
  if (plane == 1) return pl.near;
  if (plane == 2) return pl.far;
  return true;
}

double plane_distance_d(int plane, const std::array<double, 4>& p, double g, double& err) {
  // Value and a bound on its rounding error.
  switch (plane) {
    case 0: err = 0x1p-52 * (std::abs(p[3]) + kClipMinW); return p[3] - kClipMinW;
    case 1: err = 0; return p[2];
    case 2: err = 0x1p-52 * (std::abs(p[3]) + std::abs(p[2])); return p[3] - p[2];
    case 3: err = 0x1p-51 * (std::abs(p[0]) + std::abs(g * p[3])); return p[0] + g * p[3];
    case 4: err = 0x1p-51 * (std::abs(p[0]) + std::abs(g * p[3])); return g * p[3] - p[0];
    case 5: err = 0x1p-51 * (std::abs(p[1]) + std::abs(g * p[3])); return p[1] + g * p[3];
    default: err = 0x1p-51 * (std::abs(p[1]) + std::abs(g * p[3])); return g * p[3] - p[1];
  }
}

// The same Sutherland-Hodgman clipping in outward-rounded double intervals (the filter in front
// of the rationals, like a lazy exact number): every interval encloses the exact rational value
// of the same expression. False when a side test is undecided (an enclosure of a distance
// contains 0 but is not the point 0) or an output enclosure is wider than kFilteredWidth of the
// triangle's magnitude (weights: of 1); then the rationals run.
constexpr double kFilteredWidth = 0x1p-46;  // about 64 ULP: far below every clip error budget (>= 2^-45)

struct IPoint {
  std::array<Iv, 4> pos;
  std::array<Iv, 3> lam;
  int original = -1;
  int plane = -1;
};

int clip_triangle_filtered(const std::array<std::array<double, 4>, 3>& p, const ClipPlanes& pl,
                           std::array<ClippedPoint, kMaxClipVertices>& out, bool& decided) {
  decided = false;
  std::array<IPoint, kMaxClipVertices + 1> a, b;
  std::size_t n = 3;
  double mag = 0;
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 4; ++k) {
      if (!std::isfinite(p[i][k])) return 0;
      a[std::size_t(i)].pos[std::size_t(k)] = Iv(p[i][k]);
      mag = std::max(mag, std::abs(p[i][k]));
    }
    for (int k = 0; k < 3; ++k) a[std::size_t(i)].lam[std::size_t(k)] = Iv(k == i ? 1 : 0);
    a[std::size_t(i)].original = i;
  }
  // A plane every input vertex lies strictly inside (its distance in doubles above that
  // distance's rounding bound) leaves the exact polygon as it is: the polygon stays within the
  // convex hull of the inputs, which lies inside the half-space. Such planes are skipped.
  unsigned skip = 0;
  for (int plane = 0; plane < 7; ++plane) {
    bool in = true;
    for (int i = 0; i < 3 && in; ++i) {
      double err;
      const double dd = plane_distance_d(plane, p[std::size_t(i)], pl.guard, err);
      in = dd > err;
    }
    if (in) skip |= 1u << plane;
  }
  for (int plane = 0; plane < 7; ++plane) {
    if (!plane_on(plane, pl) || (skip >> plane & 1)) continue;
    std::array<Iv, kMaxClipVertices + 1> d;
    bool any_out = false;
    for (std::size_t i = 0; i < n; ++i) {
      d[i] = plane_distance_of(plane, a[i].pos, Iv(pl.guard));
      if (d[i].lo < 0 && !(d[i].hi < 0)) return 0;  // the side is not decided
      any_out |= d[i].hi < 0;
    }
    if (!any_out) continue;
    std::size_t m = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t j = (i + 1) % n;
      const bool in_i = d[i].lo >= 0, in_j = d[j].lo >= 0;
      if (in_i) {
        if (m >= b.size()) return 0;
        b[m++] = a[i];
      }
      if (in_i != in_j) {
        if (m >= b.size()) return 0;
        const Iv t = d[i] / (d[i] - d[j]);
        IPoint& r = b[m++];
        for (std::size_t k = 0; k < 4; ++k) r.pos[k] = a[i].pos[k] + t * (a[j].pos[k] - a[i].pos[k]);
        for (std::size_t k = 0; k < 3; ++k) r.lam[k] = a[i].lam[k] + t * (a[j].lam[k] - a[i].lam[k]);
        r.original = -1;
        r.plane = plane;
      }
    }
    n = m;
    a = b;
    if (n < 3) {
      decided = true;
      return 0;
    }
  }
  if (n > out.size()) return 0;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t k = 0; k < 4; ++k)
      if (!(a[i].pos[k].width() <= kFilteredWidth * mag)) return 0;
    for (std::size_t k = 0; k < 3; ++k)
      if (!(a[i].lam[k].width() <= kFilteredWidth)) return 0;
  }
  for (std::size_t i = 0; i < n; ++i) {
    out[i].pos = a[i].pos;
    out[i].lambda = a[i].lam;
    out[i].original = a[i].original;
    out[i].plane = a[i].plane;
  }
  decided = true;
  return int(n);
}

}  // namespace

bool snap_range_exact(double num, double den, double scale, double offset, double e, int bits, SnapRounding rounding,
                      std::int64_t& lo, std::int64_t& hi) {
  if (!std::isfinite(num) || !std::isfinite(den) || den == 0 || !std::isfinite(e)) return false;
  const Q S(std::ldexp(1.0, bits));
  const Q x = Q(scale) * (Q(num) / Q(den)) + Q(offset);
  const Q a = (x - Q(e)) * S, b = (x + Q(e)) * S;
  if (rounding == SnapRounding::either) return floor_q(a, lo) && ceil_q(b, hi);
  return rne_q(a, lo) && rne_q(b, hi);
}

bool inside_all_planes(const std::array<std::array<double, 4>, 3>& p, const ClipPlanes& pl) {
  for (int plane = 0; plane < 7; ++plane) {
    if (!plane_on(plane, pl)) continue;
    for (const auto& v : p) {
      double err;
      const double d = plane_distance_d(plane, v, pl.guard, err);
      if (d - err >= 0) continue;
      if (d + err < 0) return false;
      QPoint q;
      for (int k = 0; k < 4; ++k) q.pos[k] = Q(v[k]);
      if (plane_distance(plane, q, Q(pl.guard)) < 0) return false;
    }
  }
  return true;
}

int clip_triangle_exact(const std::array<std::array<double, 4>, 3>& p, const ClipPlanes& pl,
                        std::array<ClippedPoint, kMaxClipVertices>& out, bool* rationals) {
  bool decided = false;
  const int nf = clip_triangle_filtered(p, pl, out, decided);
  if (rationals) *rationals = !decided;
  if (decided) return nf;
  std::vector<QPoint> poly(3);
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 4; ++k) poly[i].pos[k] = Q(p[i][k]);
    for (int k = 0; k < 3; ++k) poly[i].lam[k] = Q(k == i ? 1 : 0);
    poly[i].original = i;
  }
  const Q guard(pl.guard);
  for (int plane = 0; plane < 7 && !poly.empty(); ++plane) {
    if (!plane_on(plane, pl)) continue;
    const std::size_t n = poly.size();
    std::vector<Q> d(n);
    bool any_out = false;
    for (std::size_t i = 0; i < n; ++i) {
      d[i] = plane_distance(plane, poly[i], guard);
      any_out |= d[i] < 0;
    }
    if (!any_out) continue;
    std::vector<QPoint> next;
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t j = (i + 1) % n;
      const bool in_i = d[i] >= 0, in_j = d[j] >= 0;
      if (in_i) next.push_back(poly[i]);
      if (in_i != in_j) {
        const Q t = d[i] / (d[i] - d[j]);
        QPoint r;
        for (int k = 0; k < 4; ++k) r.pos[k] = poly[i].pos[k] + t * (poly[j].pos[k] - poly[i].pos[k]);
        for (int k = 0; k < 3; ++k) r.lam[k] = poly[i].lam[k] + t * (poly[j].lam[k] - poly[i].lam[k]);
        r.plane = plane;
        next.push_back(std::move(r));
      }
    }
    poly = std::move(next);
    if (poly.size() < 3) return 0;
  }
  if (poly.size() > out.size()) return 0;  // cannot happen for 7 planes and a triangle
  for (std::size_t i = 0; i < poly.size(); ++i) {
    for (int k = 0; k < 4; ++k) {
      const auto iv = CGAL::to_interval(poly[i].pos[k]);
      out[i].pos[k] = Iv(iv.first, iv.second);
    }
    for (int k = 0; k < 3; ++k) {
      const auto iv = CGAL::to_interval(poly[i].lam[k]);
      out[i].lambda[k] = Iv(iv.first, iv.second);
    }
    out[i].original = poly[i].original;
    out[i].plane = poly[i].plane;
  }
  return int(poly.size());
}

Iv cot_half_angle_deg(double deg) {
  // Every draw of a scene asks for its camera's value: the last one is kept (per thread).
  thread_local std::uint64_t last_bits = 0;
  thread_local Iv last;
  thread_local bool have = false;
  const std::uint64_t bits = std::bit_cast<std::uint64_t>(deg);
  if (have && bits == last_bits) return last;
  mpfr_t x, pi;
  mpfr_init2(x, 128);
  mpfr_init2(pi, 128);
  mpfr_const_pi(pi, MPFR_RNDN);
  mpfr_set_d(x, deg, MPFR_RNDN);
  mpfr_mul(x, x, pi, MPFR_RNDN);
  mpfr_div_ui(x, x, 360, MPFR_RNDN);
  mpfr_cot(x, x, MPFR_RNDN);
  const double v = mpfr_get_d(x, MPFR_RNDN);
  mpfr_clear(x);
  mpfr_clear(pi);
  // 128-bit evaluation: the double nearest is within half an ULP; widen by one.
  last = outward(v, v), last_bits = bits, have = true;
  return last;
}

}  // namespace rasterproof::oracles::exact
