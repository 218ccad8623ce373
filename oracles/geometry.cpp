#include "oracles/geometry.hpp"

#include "oracles/texture_envelope.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <functional>

#include "oracles/exact.hpp"
#include "oracles/lighting.hpp"

namespace rasterproof::oracles {

namespace {

using I128 = __int128;

bool tie_inclusive_top_left(I128 dx, I128 dy) { return dy < 0 || (dy == 0 && dx > 0); }

// Edge states: 0 in, 1 out, 2 undecided. sign_any: bit 0 some corner strictly positive beyond
// the slack, bit 1 some strictly negative, bit 2 some within the slack or on the edge (so 1 alone:
// every corner strictly positive; 2 alone: every corner strictly negative).
// Every candidate corner of the two end points' boxes (the distinct ones: a degenerate box has
// one), in int64 where the products cannot overflow, else I128.
template <class T>
int edge_exact_t(const ScreenVertex& a, const ScreenVertex& b, T X, T Y, const PrecisionProfile& p, int slack,
                 int& sign_any) {
  bool any_in = false, any_out = false, any_tie = false;
  bool any_pos = false, any_neg = false, any_zero = false;
  const int nax = a.xhi != a.xlo ? 2 : 1, nay = a.yhi != a.ylo ? 2 : 1;
  const int nbx = b.xhi != b.xlo ? 2 : 1, nby = b.yhi != b.ylo ? 2 : 1;
  for (int i = 0; i < nax; ++i)
    for (int j = 0; j < nay; ++j)
      for (int k = 0; k < nbx; ++k)
        for (int l = 0; l < nby; ++l) {
          const T ax = i ? a.xhi : a.xlo, ay = j ? a.yhi : a.ylo;
          const T bx = k ? b.xhi : b.xlo, by = l ? b.yhi : b.ylo;
          const T dx = bx - ax, dy = by - ay;
          const T e = dx * (Y - ay) - dy * (X - ax);
          // The line may move by `slack` subpixels an axis: e by slack (|dx| + |dy|).
          const T m = slack ? T(slack) * ((dx < 0 ? -dx : dx) + (dy < 0 ? -dy : dy)) : T(0);
          if (e > m)
            any_in = true, any_pos = true;
          else if (e < -m)
            any_out = true, any_neg = true;
          else {
            any_zero = true;
            if (!slack && p.ties == TieRule::top_left)
              (tie_inclusive_top_left(I128(dx), I128(dy)) ? any_in : any_out) = true;
            else
              any_tie = true;
          }
        }
  sign_any = (any_pos ? 1 : 0) | (any_neg ? 2 : 0) | (any_zero ? 4 : 0);
  if (any_tie || (any_in && any_out)) return 2;
  return any_in ? 0 : 1;
}

int edge_exact(const ScreenVertex& a, const ScreenVertex& b, I128 X, I128 Y, const PrecisionProfile& p, int slack,
               int& sign_any) {
  // Coordinates below 2^30: differences below 2^31, products below 2^62, their difference
  // below 2^63.
  constexpr std::int64_t kSmall = std::int64_t(1) << 30;
  const auto small = [](I128 v) { return v > -kSmall && v < kSmall; };
  if (small(X) && small(Y) && small(a.xlo) && small(a.xhi) && small(a.ylo) && small(a.yhi) && small(b.xlo) &&
      small(b.xhi) && small(b.ylo) && small(b.yhi))
    return edge_exact_t<std::int64_t>(a, b, std::int64_t(X), std::int64_t(Y), p, slack, sign_any);
  return edge_exact_t<I128>(a, b, X, Y, p, slack, sign_any);
}

}  // namespace

namespace {
// The filter's constants of edge k (from vertex a = v[k+1] to b = v[k+2]), in subpixels: a's box
// centre (cx, cy) and the centres' difference (ex, ey), both boxes' half widths, and the
// constant part of the box term.
//
// A candidate a' = a + d1, b' = b + d2 (|d1x| <= h1x, ...) changes the edge function
// e = ex (Y - cy) - ey (X - cx) by
//   d2x (Y - a'y) - d2y (X - a'x) - d1x (Y - by) + d1y (X - bx)
// (expand (ex + d2x - d1x)(Y - cy - d1y) - (ey + d2y - d1y)(X - cx - d1x)), so by at most
//   h2x |u| + h2y |w| + h1x |u - ey| + h1y |w - ex| + h2x h1y + h2y h1x
// with u = Y - cy, w = X - cx: each box weighted by the sample's distance from the other end,
// which is half the old bound's (hx1 + hx2) |u| + ... mid-edge and never more than it. The
// slack term: slack (|dx| + |dy|) of the candidate's own direction, which differs from the
// centres' by up to both boxes' half widths an axis.
struct EdgeConsts {
  double ex, ey, cx, cy, h1x, h1y, h2x, h2y, b0;
};

EdgeConsts edge_consts(const Prim& t, int k) {
  // Halves of subpixel integers below 2^50: every quantity here, and u, w, u - ey, w - ex in
  // row_half and col_half, is exact.
  const ScreenVertex& a = t.v[std::size_t((k + 1) % 3)];
  const ScreenVertex& b = t.v[std::size_t((k + 2) % 3)];
  EdgeConsts c;
  c.cx = 0.5 * (double(a.xlo) + double(a.xhi)), c.h1x = 0.5 * double(a.xhi - a.xlo);
  c.cy = 0.5 * (double(a.ylo) + double(a.yhi)), c.h1y = 0.5 * double(a.yhi - a.ylo);
  const double cx2 = 0.5 * (double(b.xlo) + double(b.xhi)), cy2 = 0.5 * (double(b.ylo) + double(b.yhi));
  c.h2x = 0.5 * double(b.xhi - b.xlo), c.h2y = 0.5 * double(b.yhi - b.ylo);
  c.ex = cx2 - c.cx, c.ey = cy2 - c.cy;
  // Seven operations on non-negative terms, rounded up by far more than their rounding
  // (2^-53 each of the sum), so that B in sure_halves rounds at most eight times more.
  c.b0 = (c.h2x * c.h1y + c.h2y * c.h1x +
          double(t.edge_slack[std::size_t(k)]) * (std::abs(c.ex) + std::abs(c.ey) + c.h1x + c.h2x + c.h1y + c.h2y)) *
         (1 + 0x1p-45);
  return c;
}

// The test below in two halves: the terms in the sample's row (u = Y - cy) and in its column
// (w = X - cx), each computed once for a row or column of samples (EdgeFilter::block, block_states).
struct EdgeHalf {
  double e, B, A;  // ex u and h2x |u| + h1x |u - ey| (row); ey w and h2y |w| + h1y |w - ex| (column); |e| + B
};
inline EdgeHalf row_half(double ex, double ey, double cy, double h1x, double h2x, double Y) {
  const double u = Y - cy, e = ex * u, B = h2x * std::abs(u) + h1x * std::abs(u - ey);
  return {e, B, std::abs(e) + B};
}
inline EdgeHalf col_half(double ex, double ey, double cx, double h1y, double h2y, double X) {
  const double w = X - cx, e = ey * w, B = h2y * std::abs(w) + h1y * std::abs(w - ex);
  return {e, B, std::abs(e) + B};
}
// +1 surely positive, -1 surely negative, 0 undecided, for every candidate position: the edge
// function e = ex u - ey w against B = (B_row + B_col) + b0. e rounds at most three times and B
// eight (2^-53 of the sum of their terms' magnitudes a time), the comparisons' sums twice more:
// the allowance 2^-49 of those sums covers them all.
inline int sure_halves(const EdgeHalf& r, const EdgeHalf& c, double b0) {
  const double e = r.e - c.e;
  const double M = ((r.B + c.B) + b0) + (0x1p-49 * ((r.A + c.A) + b0) + 0x1p-1000);
  if (e + M < 0) return -1;
  if (e - M > 0) return 1;
  return 0;
}

// The halves of edge k of a filter at row Y / column X.
inline EdgeHalf row_half(const EdgeFilter& f, int k, double Y) {
  return row_half(f.ex[k], f.ey[k], f.cy[k], f.h1x[k], f.h2x[k], Y);
}
inline EdgeHalf col_half(const EdgeFilter& f, int k, double X) {
  return col_half(f.ex[k], f.ey[k], f.cx[k], f.h1y[k], f.h2y[k], X);
}

// The filtered test of edge k at subpixel point (X, Y) over every candidate (box) position.
int edge_sure(const Prim& t, int k, double X, double Y) {
  const EdgeConsts c = edge_consts(t, k);
  return sure_halves(row_half(c.ex, c.ey, c.cy, c.h1x, c.h2x, Y), col_half(c.ex, c.ey, c.cx, c.h1y, c.h2y, X), c.b0);
}
}  // namespace

bool classify_fast(const Prim& t, std::int64_t X, std::int64_t Y, const PrecisionProfile&, SampleVerdict& out) {
  if (!t.stable || t.wild || t.kind != PrimKind::triangle) return false;
  bool all_in = true;
  for (int k = 0; k < 3; ++k) {
    const int e = edge_sure(t, k, double(X), double(Y));
    if (e < 0) {
      out.cover = Cover::must_not;
      out.undecided_edges = 0;
      return true;
    }
    if (e == 0) all_in = false;
  }
  if (!all_in) return false;
  out.cover = Cover::must;
  out.undecided_edges = 0;
  return true;
}

EdgeFilter EdgeFilter::of(const Prim& t) {
  EdgeFilter f;
  bool valid = t.kind == PrimKind::triangle && !t.wild;
  for (int k = 0; k < 3 && valid; ++k) {
    const EdgeConsts c = edge_consts(t, k);
    f.ex[k] = c.ex, f.ey[k] = c.ey, f.cx[k] = c.cx, f.cy[k] = c.cy;
    f.h1x[k] = c.h1x, f.h1y[k] = c.h1y, f.h2x[k] = c.h2x, f.h2y[k] = c.h2y, f.b0[k] = c.b0;
    valid = std::isfinite(c.b0);
  }
  f.ok = valid && t.stable;
  f.unstable = valid && !t.stable;
  return f;
}

Cover EdgeFilter::unstable_block(const PixelBox& r, double S) const {
  if (r.empty() || !unstable) return Cover::may;
  const double X[2] = {double(r.x0) * S + S / 2, double(r.x1 - 1) * S + S / 2};
  const double Y[2] = {double(r.y0) * S + S / 2, double(r.y1 - 1) * S + S / 2};
  bool any_neg = false, any_pos = false;
  for (int k = 0; k < 3 && !(any_neg && any_pos); ++k) {
    const EdgeHalf rh[2] = {row_half(*this, k, Y[0]), row_half(*this, k, Y[1])};
    const EdgeHalf ch[2] = {col_half(*this, k, X[0]), col_half(*this, k, X[1])};
    bool all_neg = true, all_pos = true;
    for (int q = 0; q < 4; ++q) {
      const int e = sure_halves(rh[q >> 1], ch[q & 1], b0[k]);
      all_neg = all_neg && e < 0, all_pos = all_pos && e > 0;
    }
    any_neg |= all_neg, any_pos |= all_pos;
  }
  return any_neg && any_pos ? Cover::must_not : Cover::may;
}

// The filter's -1 / +1 on an edge mean every corner strictly beyond the slack on that side,
// which is what edge_exact's signs say then (2: negative, none positive; 1: positive, none
// negative): classify_exact's fail_pos / fail_neg of that edge.
Cover EdgeFilter::unstable_exact(const Prim& t, std::int64_t X, std::int64_t Y, const PrecisionProfile& p,
                                 bool& exact) const {
  bool fail_pos = false, fail_neg = false;
  unsigned undecided = unstable ? 0 : 7;
  for (int k = 0; k < 3 && unstable; ++k) {
    const int f = sure(k, double(X), double(Y));
    if (f < 0) fail_pos = true;
    if (f > 0) fail_neg = true;
    if (f == 0) undecided |= 1u << k;
  }
  exact = false;
  for (int k = 0; k < 3 && !(fail_pos && fail_neg); ++k) {
    if (!(undecided & (1u << k))) continue;
    exact = true;
    int sign;
    edge_exact(t.v[std::size_t((k + 1) % 3)], t.v[std::size_t((k + 2) % 3)], X, Y, p, t.edge_slack[std::size_t(k)],
               sign);
    fail_pos |= sign == 2, fail_neg |= sign == 1;
  }
  return fail_pos && fail_neg ? Cover::must_not : Cover::may;
}

// edge_sure with the constants of EdgeFilter::of.
int EdgeFilter::sure(int k, double X, double Y) const {
  return sure_halves(row_half(*this, k, Y), col_half(*this, k, X), b0[k]);
}

Cover EdgeFilter::block(const PixelBox& r, double S) const {
  unsigned edges = 7;
  return block(r, S, edges);
}

// The edges outside `edges` are surely positive over a rectangle containing r (an edge surely
// positive at its four corners is so at every pixel centre inside: the concavity above).
Cover EdgeFilter::block(const PixelBox& r, double S, unsigned& edges) const {
  if (r.empty() || !ok) return Cover::may;
  const double X[2] = {double(r.x0) * S + S / 2, double(r.x1 - 1) * S + S / 2};
  const double Y[2] = {double(r.y0) * S + S / 2, double(r.y1 - 1) * S + S / 2};
  unsigned open = 0;
  for (int k = 0; k < 3; ++k) {
    if (!(edges & (1u << k))) continue;
    // sure() at the four corners, its row and column halves once each.
    const EdgeHalf r[2] = {row_half(*this, k, Y[0]), row_half(*this, k, Y[1])};
    const EdgeHalf c[2] = {col_half(*this, k, X[0]), col_half(*this, k, X[1])};
    bool all_neg = true, all_pos = true;
    for (int q = 0; q < 4; ++q) {
      const int e = sure_halves(r[q >> 1], c[q & 1], b0[k]);
      all_neg = all_neg && e < 0, all_pos = all_pos && e > 0;
    }
    if (all_neg) return Cover::must_not;
    if (!all_pos) open |= 1u << k;
  }
  edges = open;
  return open ? Cover::may : Cover::must;
}

void EdgeFilter::block_states(const PixelBox& r, double S, unsigned edges, std::uint8_t* st) const {
  const std::int32_t nx = r.x1 - r.x0, ny = r.y1 - r.y0;
  for (std::int32_t i = 0; i < nx * ny; ++i) st[i] = 0;
  for (int k = 0; k < 3; ++k) {
    if (!(edges & (1u << k))) continue;
    EdgeHalf c[4];
    for (std::int32_t x = 0; x < nx; ++x) c[x] = col_half(*this, k, double(r.x0 + x) * S + S / 2);
    for (std::int32_t y = 0; y < ny; ++y) {
      const EdgeHalf rh = row_half(*this, k, double(r.y0 + y) * S + S / 2);
      for (std::int32_t x = 0; x < nx; ++x) {
        const int e = sure_halves(rh, c[x], b0[k]);
        st[y * nx + x] |= std::uint8_t(e < 0 ? kSurelyOut : e == 0 ? 1u << k : 0u);
      }
    }
  }
}

Cover EdgeFilter::sample(double X, double Y) const {
  if (!ok) return Cover::may;
  bool all_in = true;
  for (int k = 0; k < 3; ++k) {
    const int e = sure(k, X, Y);
    if (e < 0) return Cover::must_not;
    all_in = all_in && e > 0;
  }
  return all_in ? Cover::must : Cover::may;
}

// The filter's +1 / -1 on an edge are the exact evaluation's "in" / "out" there (the filter is
// sound: FastPath.AgreesWithExactOn100kSamples), so deciding those edges by the filter and the
// rest exactly gives classify_exact's states, hence its verdict.
Cover EdgeFilter::sample_exact(const Prim& t, std::int64_t X, std::int64_t Y, const PrecisionProfile& p, bool& exact,
                               unsigned edges) const {
  exact = false;
  if (!ok) {
    exact = true;
    return classify_exact(t, X, Y, p).cover;
  }
  int undecided = 0;
  for (int k = 0; k < 3; ++k) {
    if (!(edges & (1u << k))) continue;  // surely positive here (block)
    const int e = sure(k, double(X), double(Y));
    if (e < 0) return Cover::must_not;
    if (e == 0) undecided |= 1 << k;
  }
  return exact_edges(t, X, Y, p, unsigned(undecided), exact);
}

Cover EdgeFilter::exact_edges(const Prim& t, std::int64_t X, std::int64_t Y, const PrecisionProfile& p,
                              unsigned undecided, bool& exact) {
  bool may = false;
  for (int k = 0; k < 3; ++k) {
    if (!(undecided & (1u << k))) continue;
    exact = true;
    int sign;
    const int st = edge_exact(t.v[std::size_t((k + 1) % 3)], t.v[std::size_t((k + 2) % 3)], X, Y, p,
                              t.edge_slack[std::size_t(k)], sign);
    if (st == 1) return Cover::must_not;
    may = may || st == 2;
  }
  return may ? Cover::may : Cover::must;
}

namespace {
// A stable triangle's verdict from its edges' states (edge_exact's: 0 in, 1 out, 2 undecided).
SampleVerdict stable_verdict(const int (&state)[3]) {
  SampleVerdict r;
  bool all_in = true;
  for (int k = 0; k < 3; ++k) {
    if (state[k] == 1) {
      r.cover = Cover::must_not;
      r.undecided_edges = 0;
      return r;
    }
    if (state[k] == 2) all_in = false, r.undecided_edges |= std::uint8_t(1u << k);
  }
  r.cover = all_in ? Cover::must : Cover::may;
  return r;
}
}  // namespace

namespace {
// A triangle's verdict from `edge(k, sign)`, edge k's state (edge_exact's: 0 in, 1 out, 2
// undecided) and the signs its corners took.
template <class EdgeState>
SampleVerdict corner_verdict(const Prim& t, EdgeState&& edge) {
  SampleVerdict r;
  if (t.wild) {
    r.cover = Cover::may;
    return r;
  }
  int state[3], signs[3];
  for (int k = 0; k < 3; ++k) state[k] = edge(k, signs[k]);
  if (!t.stable) {
    // Either orientation may be the snapped one: MUST_NOT only when both fail surely.
    bool fail_pos = false, fail_neg = false;
    for (int k = 0; k < 3; ++k) {
      fail_pos |= signs[k] == 2;  // every corner strictly negative
      fail_neg |= signs[k] == 1;  // every corner strictly positive
    }
    r.cover = (fail_pos && fail_neg) ? Cover::must_not : Cover::may;
    r.undecided_edges = 7;
    return r;
  }
  return stable_verdict(state);
}
}  // namespace

SampleVerdict classify_exact(const Prim& t, std::int64_t X, std::int64_t Y, const PrecisionProfile& p) {
  return corner_verdict(t, [&](int k, int& sign) {
    return edge_exact(t.v[(k + 1) % 3], t.v[(k + 2) % 3], X, Y, p, t.edge_slack[std::size_t(k)], sign);
  });
}

SampleVerdict classify_binary64(const Prim& t, std::int64_t X, std::int64_t Y, const PrecisionProfile& p) {
  return corner_verdict(t, [&](int k, int& sign) {
    return edge_exact_t<double>(t.v[(k + 1) % 3], t.v[(k + 2) % 3], double(X), double(Y), p,
                                t.edge_slack[std::size_t(k)], sign);
  });
}

namespace {

// Precision of a rectangular line's corners and a point's square edges: the spec fixes only the
// end points' precision (lineSubPixelPrecisionBits, vertexpostproc.adoc §Controlling the
// Viewport) and gives the rest no rule, so a corner or edge computed from the snapped end point
// may land on either neighbouring subpixel grid point: < 1 subpixel per coordinate (lavapipe
// rounds the line's offset (w/2) n to the grid, and halves the snapped point size by truncation:
// <= 3/4 subpixel, docs/lavapipe-numerics.md §2; the reference rounds size/2: <= 1/2).
constexpr double kLineCornerSubpixels = 1;
constexpr double kPointEdgeSubpixels = 1;

struct Range {
  double lo, hi;
};

// The width of a rectangular line: lineWidth or the nearest supported width (primsrast.adoc
// §Line Segments), within half the granularity.
Range rect_width(const Prim& t, const PrecisionProfile& p) {
  const double g = p.line_width_granularity / 2;
  return {std::max(0.0, t.requested - g), t.requested + g};
}

// A Bresenham line's width: round(lineWidth), at least 1 (§Bresenham Line Segment Rasterization);
// x.5 may round either way.
Range bresenham_width(const Prim& t) {
  const double w = t.requested;
  double lo = std::round(w), hi = lo;
  if (w - std::floor(w) == 0.5) lo = std::floor(w), hi = std::ceil(w);
  return {std::clamp(lo, 1.0, 64.0), std::clamp(hi, 1.0, 64.0)};
}

// strictLines: is the centre (px, py) (pixels) inside the rectangle of every candidate?
// The candidate ends lie in boxes of centre c_a, c_b and Euclidean radius r_a, r_b; the width
// W' in [W.lo, W.hi]. Against the centre rectangle (c_a, c_b, W_c = mid) a candidate's corner
// a' +- (W'/2) n' moves by at most
//   R = max(r_a, r_b) + (W.hi / 2) |n' - n| + |W' - W_c| / 2,   |n' - n| <= 2 (r_a + r_b) / L
// (|d'/|d'| - d/|d|| <= 2 |d' - d| / |d|), plus the corner's own rounding (kLineCornerSubpixels
// per coordinate) and the device's clip error (line_slack). Every point of the candidate's edges
// is the same convex combination of its corners as a point of the centre rectangle's, so moves
// by <= R as well: a centre inside the centre rectangle at distance > R from its boundary keeps
// winding number 1 along the whole deformation, and the candidate quadrilateral contains it
// strictly (no tie rule is needed) as long as it is convex: its corners lie within the rounding
// and clip error Rc of its own exact rectangle, so 4 Rc < min(W', L') keeps every side turned by
// < 30 degrees.
// The double evaluation errs by < 2^-40 of the magnitudes involved (a few operations of 2^-53).
// The same bound decides MUST_NOT: a centre outside the centre rectangle at distance > R has
// winding number 0 for every candidate (`outside`), so no candidate's quadrilateral holds it.
bool rect_line_must(const Prim& t, double px, double py, const PrecisionProfile& p, bool* outside = nullptr) {
  const double inv = std::ldexp(1.0, -p.subpixel_bits);
  const auto box = [&](const ScreenVertex& v, double& cx, double& cy, double& r) {
    cx = 0.5 * (double(v.xlo) + double(v.xhi)) * inv;
    cy = 0.5 * (double(v.ylo) + double(v.yhi)) * inv;
    r = std::hypot(0.5 * double(v.xhi - v.xlo), 0.5 * double(v.yhi - v.ylo)) * inv;
  };
  double ax, ay, ra, bx, by, rb;
  box(t.v[0], ax, ay, ra);
  box(t.v[1], bx, by, rb);
  const Range W = rect_width(t, p);
  const double dx = bx - ax, dy = by - ay, L = std::hypot(dx, dy);
  if (!(L > 0) || !(W.lo > 0) || !std::isfinite(L)) return false;
  const double ux = dx / L, uy = dy / L;
  const double s = (px - ax) * ux + (py - ay) * uy;
  const double q = (py - ay) * ux - (px - ax) * uy;
  const double fp =
      0x1p-40 * (std::abs(px) + std::abs(py) + std::abs(ax) + std::abs(ay) + std::abs(bx) + std::abs(by) + W.hi + 1);
  const double Rc = std::sqrt(2.0) * kLineCornerSubpixels * inv + t.line_slack;
  const double R = std::max(ra, rb) + W.hi * (ra + rb) / L + (W.hi - W.lo) / 4 + Rc + fp;
  if (!(ra + rb < L / 2) || !(4 * Rc < std::min(W.lo, L - ra - rb))) return false;
  if (outside) *outside = s < -R || s > L + R || std::abs(q) > (W.lo + W.hi) / 4 + R;
  return s > R && s < L - R && std::abs(q) < (W.lo + W.hi) / 4 - R;
}

// Diamond-exit (profile.nonstrict_lines == diamond_exit): an x-major segment (|dx| >= |dy| for
// every candidate) produces in the column of centre c the fragment whose diamond contains the
// segment's point at x = c, i.e. the row j with y(c) in (j, j + 1) (any tie between two rows
// stays within the rows below), shifted by -(w-1)/2 and repeated over w rows
// (§Bresenham Line Segment Rasterization). MUST where, for every candidate end and width, the
// column lies at least one pixel inside both ends (away from the end fragments, where the
// profile allows deviations) and y(c) - (w-1)/2 lies in (y - w + 1, y + 1). y-major: the same
// with x and y exchanged. Interval arithmetic over the candidate boxes (outward-rounded).
bool diamond_line_must(const Prim& t, std::int32_t x, std::int32_t y, const PrecisionProfile& p) {
  const double inv = std::ldexp(1.0, -p.subpixel_bits);
  const ScreenVertex &a = t.v[0], &b = t.v[1];
  const Iv ax(double(a.xlo) * inv, double(a.xhi) * inv), ay(double(a.ylo) * inv, double(a.yhi) * inv);
  const Iv bx(double(b.xlo) * inv, double(b.xhi) * inv), by(double(b.ylo) * inv, double(b.yhi) * inv);
  const Iv dx = bx - ax, dy = by - ay;
  const auto min_abs = [](Iv v) { return v.lo > 0 ? v.lo : v.hi < 0 ? -v.hi : 0.0; };
  const bool x_major = min_abs(dx) >= dy.mag();
  const bool y_major = min_abs(dy) > dx.mag();
  if (!x_major && !y_major) return false;
  const Iv ma = x_major ? ax : ay, mb = x_major ? bx : by;
  const Iv na = x_major ? ay : ax, nb = x_major ? by : bx;
  const Iv dm = mb - ma;
  const double c = double(x_major ? x : y) + 0.5, minor = double(x_major ? y : x);
  if (dm.lo > 0) {
    if (!(c >= ma.hi + 1 && c <= mb.lo - 1)) return false;
  } else if (dm.hi < 0) {
    if (!(c >= mb.hi + 1 && c <= ma.lo - 1)) return false;
  } else {
    return false;
  }
  const Iv n = widen(na + (Iv(c) - ma) * (nb - na) / dm, 2 * t.line_slack);
  if (!n.finite()) return false;
  const Range W = bresenham_width(t);
  for (const double w : {W.lo, W.hi}) {
    const Iv shifted = n - Iv((w - 1) / 2);
    if (!(shifted.lo > minor - w + 1 && shifted.hi < minor + 1)) return false;
  }
  return true;
}

// Points: the square of side PointSize centred on the snapped vertex (primsrast.adoc §Basic
// Point Rasterization), its size within half the granularity (and at least `extent`, the one
// pixel a device may draw for smaller sizes), its edges within kPointEdgeSubpixels. In subpixel
// units, exact in double (|coordinates| < 2^50): MUST where the centre is farther than that
// inside the smallest square for every candidate vertex, MUST_NOT where it is farther outside
// the largest for every candidate; a centre on an edge is MAY (the spec names no tie rule).
Cover point_cover(const Prim& t, std::int32_t x, std::int32_t y, const PrecisionProfile& p, bool must_ok) {
  const double S = std::ldexp(1.0, p.subpixel_bits);
  const double X = double(x) * S + S / 2, Y = double(y) * S + S / 2;
  const ScreenVertex& v = t.v[0];
  const auto farthest = [](double c, double lo, double hi) { return std::max(std::abs(c - lo), std::abs(c - hi)); };
  const auto nearest = [](double c, double lo, double hi) { return c < lo ? lo - c : c > hi ? c - hi : 0.0; };
  const double g = p.point_size_granularity / 2;
  const double s_lo = std::max(0.0, t.requested - g), s_hi = std::max(t.extent, t.requested + g);
  const double reach = s_hi * S / 2 + kPointEdgeSubpixels;
  if (nearest(X, double(v.xlo), double(v.xhi)) > reach || nearest(Y, double(v.ylo), double(v.yhi)) > reach)
    return Cover::must_not;
  const double inner = s_lo * S / 2 - kPointEdgeSubpixels;
  if (must_ok && farthest(X, double(v.xlo), double(v.xhi)) < inner && farthest(Y, double(v.ylo), double(v.yhi)) < inner)
    return Cover::must;
  return Cover::may;
}

// Lines and points (docs/spec-rules.md §5).
Cover classify_line_point(const Prim& t, std::int32_t x, std::int32_t y, const PrecisionProfile& p) {
  const bool must_ok = !t.cap_may && t.must_box.contains(x, y);
  if (t.kind == PrimKind::point) return point_cover(t, x, y, p, must_ok);
  // MAY: a pixel centre within width/2 + 1 pixel of the segment (Bresenham's deviations by one
  // unit; the rectangle and the parallelogram lie inside), over every candidate end point.
  const double px = x + 0.5, py = y + 0.5;
  const double slack = std::ldexp(1.0, -p.subpixel_bits);
  const double ax = t.v[0].wx.mid(), ay = t.v[0].wy.mid();
  const double bx = t.v[1].wx.mid(), by = t.v[1].wy.mid();
  const double dx = bx - ax, dy = by - ay, l2 = dx * dx + dy * dy;
  double s = l2 > 0 ? ((px - ax) * dx + (py - ay) * dy) / l2 : 0;
  s = std::clamp(s, 0.0, 1.0);
  const double qx = ax + s * dx - px, qy = ay + s * dy - py;
  const double reach = std::max(t.extent, rect_width(t, p).hi) / 2 + 1.0 + slack + t.v[0].wx.width() +
                       t.v[1].wx.width() + t.v[0].wy.width() + t.v[1].wy.width() + t.line_slack;
  if (!(qx * qx + qy * qy <= reach * reach)) return Cover::must_not;
  if (p.strict_lines && t.line_exact_ends && t.requested < 64) {
    // The device's segment is ours (or, clipped at an x / y plane, a part of it within
    // line_slack): the rectangle's bound decides MUST_NOT too (widths from 64 px on are
    // clamped for the model: their MAY stays the reach above).
    bool outside = false;
    const bool inside = rect_line_must(t, px, py, p, &outside);
    if (outside) return Cover::must_not;
    return inside && must_ok ? Cover::must : Cover::may;
  }
  if (!must_ok) return Cover::may;
  if (p.strict_lines) return rect_line_must(t, px, py, p) ? Cover::must : Cover::may;
  if (p.nonstrict_lines == NonStrictLines::diamond_exit)
    return diamond_line_must(t, x, y, p) ? Cover::must : Cover::may;
  return Cover::may;
}

}  // namespace

namespace {
// classify_exact's verdict of an unstable triangle (EdgeFilter::unstable_exact), counted.
SampleVerdict classify_unstable(const Prim& t, std::int64_t X, std::int64_t Y, const PrecisionProfile& p,
                                CoverageStats& st, const EdgeFilter* f) {
  bool exact;
  SampleVerdict r;
  r.cover = (f ? *f : EdgeFilter::of(t)).unstable_exact(t, X, Y, p, exact);
  r.undecided_edges = 7;
  ++(exact ? st.samples_exact : st.samples_fast);
  return r;
}
}  // namespace

SampleVerdict classify(const Prim& t, std::int32_t x, std::int32_t y, const PrecisionProfile& p, CoverageStats& st,
                       const EdgeFilter* f) {
  SampleVerdict r = classify_unbounded(t, x, y, p, st, f);
  if (t.cap_may && r.cover == Cover::must) r.cover = Cover::may;
  return r;
}

SampleVerdict classify_unbounded(const Prim& t, std::int32_t x, std::int32_t y, const PrecisionProfile& p,
                                 CoverageStats& st, const EdgeFilter* f) {
  SampleVerdict r;
  if (!t.bbox.contains(x, y)) return r;
  if (t.wild) {
    r.cover = Cover::may;
    return r;
  }
  if (t.kind != PrimKind::triangle) {
    r.cover = classify_line_point(t, x, y, p);
    ++st.samples_fast;
    return r;
  }
  const std::int64_t S = std::int64_t(1) << p.subpixel_bits;
  const std::int64_t X = std::int64_t(x) * S + S / 2, Y = std::int64_t(y) * S + S / 2;
  if (!t.stable) return classify_unstable(t, X, Y, p, st, f && f->unstable ? f : nullptr);
  if (f && !f->ok) f = nullptr;
  // The filter's sample() decides as classify_fast, with the constants computed once.
  if (const Cover c = f ? f->sample(double(X), double(Y)) : Cover::may; c != Cover::may) {
    r.cover = c;
    ++st.samples_fast;
    return r;
  }
  if (!f && classify_fast(t, X, Y, p, r)) {
    ++st.samples_fast;
    return r;
  }
  ++st.samples_exact;
  // classify_exact's states with the filter deciding the edges it can (its +1 / -1 are the
  // exact "in" / "out": FastPath.AgreesWithExactOn100kSamples) and the exact evaluation the rest.
  int state[3] = {0, 0, 0};
  for (int k = 0; k < 3; ++k) {
    const int e = f ? f->sure(k, double(X), double(Y)) : edge_sure(t, k, double(X), double(Y));
    int sign;
    state[k] = e != 0 ? (e > 0 ? 0 : 1)
                      : edge_exact(t.v[std::size_t((k + 1) % 3)], t.v[std::size_t((k + 2) % 3)], X, Y, p,
                                   t.edge_slack[std::size_t(k)], sign);
    if (state[k] == 1) break;  // must_not whatever the others
  }
  return stable_verdict(state);
}

BaryBox bary_box(const Prim& t, const PrecisionProfile& p) {
  BaryBox r;
  const double S = std::ldexp(1.0, p.subpixel_bits);
  r.S = S;
  const bool widen_box = p.positions == InterpolationPositions::snapped_or_unsnapped;
  for (int i = 0; i < 3; ++i) {
    double xl = double(t.v[i].xlo), xh = double(t.v[i].xhi);
    double yl = double(t.v[i].ylo), yh = double(t.v[i].yhi);
    if (widen_box) {
      xl = std::min(xl, std::floor(t.v[i].wx.lo * S)), xh = std::max(xh, std::ceil(t.v[i].wx.hi * S));
      yl = std::min(yl, std::floor(t.v[i].wy.lo * S)), yh = std::max(yh, std::ceil(t.v[i].wy.hi * S));
    }
    r.cx[i] = 0.5 * (xl + xh), r.hx[i] = 0.5 * (xh - xl);
    r.cy[i] = 0.5 * (yl + yh), r.hy[i] = 0.5 * (yh - yl);
  }
  return r;
}

void set_linearised(BaryBox& bb) {
  const double *cx = bb.cx, *cy = bb.cy, *hx = bb.hx, *hy = bb.hy;
  bb.linearised = true;
  bb.QD = bb.LD = 0;
  for (int k = 0; k < 3; ++k) {
    const int a = (k + 1) % 3, c = (k + 2) % 3;
    const double ex = cx[c] - cx[a], ey = cy[c] - cy[a];
    bb.qk[k] = hx[a] * hy[c] + hy[a] * hx[c];
    bb.QD += bb.qk[k];
    for (int j = 0; j < 3; ++j) bb.W[k][j] = std::abs(ey) * hx[j] + std::abs(ex) * hy[j];
    // dD/dcx_k = cy_a - cy_c, dD/dcy_k = cx_c - cx_a (D = (c_1 - c_0) x (c_2 - c_0)).
    bb.LD += std::abs(ey) * hx[k] + std::abs(ex) * hy[k];
  }
}

namespace {

// b_k = E_k / D over vertices v_i = c_i + d_i, |d_ix| <= hx_i, |d_iy| <= hy_i. With edge k from
// a to b, E_k = e_k + L_k(d) + Q_k(d), L linear and Q_k = d_a x d_b; D = sum E_k likewise (L_D,
// Q_D). Then exactly
//   b_k' - b_k = (L_k - b_k L_D + Q_k - b_k Q_D) / (D + L_D + Q_D),
// where L_k - b_k L_D = sum_j b_j (ey_k d_jx - ex_k d_jy) (delta b_k = -sum_j b_j grad b_k . d_j
// to first order), whose range over the boxes is sum_j |b_j| W_kj with W_kj = |ey_k| hx_j +
// |ex_k| hy_j; |Q_k| <= hx_a hy_b + hy_a hx_b; the denominator >= D - max |L_D| - max |Q_D|.
// The per-triangle terms are set_linearised's. The products are doubles: every bound is rounded
// up by a relative 2^-40, plus the terms' magnitudes times 2^-50 (`round`) where e_k, D and the
// b_j that weight W carry it. False where the denominator's bound is not positive.
bool barycentrics_linearised(const BaryBox& bb, const double e[3], double mag, std::array<double, 3>& b,
                             std::array<double, 3>& err) {
  const double D = e[0] + e[1] + e[2];
  if (!(D > 0) || !std::isfinite(mag)) return false;
  const double round = 0x1p-50 * (mag + bb.LD + bb.QD);
  const double den = (D - (bb.LD + bb.QD) * (1 + 0x1p-40) - round) * (1 - 0x1p-40);
  if (!(den > 0)) return false;
  for (int k = 0; k < 3; ++k) b[k] = e[k] / D;
  for (int k = 0; k < 3; ++k) {
    double lin = 0, wsum = 0;
    for (int j = 0; j < 3; ++j) lin += std::abs(b[j]) * bb.W[k][j], wsum += (1 + std::abs(b[j])) * bb.W[k][j];
    const double bk = std::abs(b[k]);
    const double num = (lin + bb.qk[k] + bk * bb.QD) * (1 + 0x1p-40) + (wsum / D + 1 + bk) * round;
    // b[k] itself: e_k / D with e_k and D each within `round` of their exact values.
    err[k] = num / den + 2 * (1 + bk) * round / den;
  }
  return true;
}

}  // namespace

std::array<Iv, 3> barycentrics(const BaryBox& bb, std::int32_t x, std::int32_t y) {
  return barycentrics_scaled(bb, double(x) * bb.S + bb.S / 2, double(y) * bb.S + bb.S / 2);
}

std::array<Iv, 3> barycentrics_at(const BaryBox& bb, double px, double py) {
  return barycentrics_scaled(bb, px * bb.S, py * bb.S);
}

std::array<Iv, 3> barycentrics_scaled(const BaryBox& bb, double X, double Y) {
  const double *cx = bb.cx, *cy = bb.cy, *hx = bb.hx, *hy = bb.hy;
  std::array<Iv, 3> E;
  double ec[3], mag = 0;
  for (int k = 0; k < 3; ++k) {
    const int a = (k + 1) % 3, b = (k + 2) % 3;
    const double ex = cx[b] - cx[a], ey = cy[b] - cy[a], u = Y - cy[a], w = X - cx[a];
    const double e = ex * u - ey * w;
    ec[k] = e, mag += std::abs(ex * u) + std::abs(ey * w);
    const double B = (hx[a] + hx[b]) * std::abs(u) + std::abs(ex) * hy[a] + (hx[a] + hx[b]) * hy[a] +
                     (hy[a] + hy[b]) * std::abs(w) + std::abs(ey) * hx[a] + (hy[a] + hy[b]) * hx[a];
    const bool exact = B == 0 && std::abs(ex * u) < 0x1p52 && std::abs(ey * w) < 0x1p52;
    E[k] = exact ? Iv(e) : widen(Iv(e), B + 0x1p-50 * (std::abs(ex * u) + std::abs(ey * w) + B));
  }
  const Iv D = E[0] + E[1] + E[2];
  std::array<Iv, 3> b;
  for (int k = 0; k < 3; ++k) b[k] = clamp(E[k] / D, -1e30, 1e30);
  std::array<double, 3> c, err;
  if (bb.linearised && barycentrics_linearised(bb, ec, mag, c, err))
    for (int k = 0; k < 3; ++k) {
      const Iv t = widen(Iv(c[k]), err[k]);
      // Both bounds hold: their intersection (never empty; the plain one where it is).
      if (t.lo <= b[k].hi && t.hi >= b[k].lo) b[k] = Iv(std::max(t.lo, b[k].lo), std::min(t.hi, b[k].hi));
    }
  return b;
}

std::array<Iv, 3> barycentrics(const Prim& t, std::int32_t x, std::int32_t y, const PrecisionProfile& p) {
  return barycentrics(bary_box(t, p), x, y);
}

}  // namespace rasterproof::oracles
