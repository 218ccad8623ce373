// Rasterization: which pixel centres a triangle, line or point covers.
//
// Implements (single sample at the pixel centre, primsrast.adoc §Multisampling):
// - Triangles by exact edge functions on the snapped coordinates. For an oriented triangle
//   (setup.hpp: D > 0) edge k runs v_(k+1) -> v_(k+2), opposite vertex k, and
//     E_k(X, Y) = (x_(k+2) - x_(k+1)) (Y - y_(k+1)) - (y_(k+2) - y_(k+1)) (X - x_(k+1)),
//   with X, Y the sample position in the snapped format (`bits` fractional bits), so E_k has
//   2*bits fractional bits and is exact in int64 (|coordinates| < 2^29: |E| < 2^61).
//   E_k / D is vertex k's screen-space barycentric weight. A sample is inside when every E_k > 0;
//   a sample with E_k == 0 is inside only when edge k is inclusive under the FillRule:
//     top_left      inclusive on top edges (horizontal, interior below: dy == 0, dx > 0) and
//                   left edges (interior to the right: dy < 0) -- Direct3D's and lavapipe's rule;
//     bottom_right  the mirror image (dy > 0, or dy == 0 and dx < 0)  (fault fill-bottom-right);
//     inclusive     every edge (a shared-edge sample is covered twice)  (fault ties-both);
//     exclusive     no edge (a shared-edge sample is covered by neither).
//   With top_left (or bottom_right) a sample on an edge shared by two triangles is covered by
//   exactly one of them, as Vulkan requires. The bounding box is intersected with the pixel
//   rectangle first (scissor ∩ framebuffer ∩ viewport); each row's covered span is then solved
//   exactly by integer division per edge, so no pixel outside the span is tested.
// - Lines of width 1 (and wider: runs of round(width) fragments in the minor direction, the
//   line shifted by -(w-1)/2 first, §Bresenham Line Segment Rasterization) by a DDA that
//   reproduces Vulkan's diamond-exit rule wherever the two coincide: the major axis is the one
//   with the larger |delta| (x on ties); the columns (x-major) whose centres lie in the
//   half-open range [start, end) along the direction of travel get one fragment each, in the row
//   that contains the line's exact (rational) y at the column centre. When that y falls exactly
//   on the boundary between rows j-1 and j the endpoints' conceptual shift by -(eps, eps^2)
//   decides: row j (below) when the slope dy/dx is > 0, row j-1 (above) otherwise (y-major:
//   always the column to the left).
//   This is the seed's DDA "round the intersection with each column" with the last endpoint
//   left out, so line strips neither double nor drop their shared vertices. It differs from
//   the true diamond-exit only for endpoints that are not at pixel centres and whose diamond the
//   segment enters but does not exit (Vulkan allows this: each fragment within one unit,
//   count within +-1, one fragment per column).
//   Each fragment carries t = ((p - p_a).(p_b - p_a)) / |p_b - p_a|^2 at its centre.
// - Points as squares of side `size` pixels centred on the snapped vertex: the sample at X is
//   covered when x - size/2 <= X < x + size/2, likewise for y (left/top inclusive, the spec
//   names no tie rule), size/2 rounded to the subpixel grid.
//
// Does not implement: multisampling, conservative rasterization, smooth or stippled lines,
// rectangular (non-Bresenham) wide lines, point sprite coordinates, tiling or threads (a
// render's row bands, pipeline/bands.hpp, are rectangles passed in as `rect`).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "pipeline/setup.hpp"

namespace rasterproof::pipeline {

enum class FillRule : std::uint8_t { top_left, bottom_right, inclusive, exclusive };

// Half-open pixel rectangle [x0, x1) x [y0, y1).
struct PixelRect {
  std::int32_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty() const { return x0 >= x1 || y0 >= y1; }
};
PixelRect intersect(const PixelRect& a, const PixelRect& b);

// Floor and ceiling of n / d for d > 0.
constexpr std::int64_t floor_div(std::int64_t n, std::int64_t d) {
  const std::int64_t q = n / d;
  return (n % d != 0 && n < 0) ? q - 1 : q;
}
constexpr std::int64_t ceil_div(std::int64_t n, std::int64_t d) { return -floor_div(-n, d); }

// Whether a sample with E == 0 on edge (dx, dy) counts as inside.
constexpr bool edge_inclusive(FillRule rule, std::int64_t dx, std::int64_t dy) {
  switch (rule) {
    case FillRule::top_left: return dy < 0 || (dy == 0 && dx > 0);
    case FillRule::bottom_right: return dy > 0 || (dy == 0 && dx < 0);
    case FillRule::inclusive: return true;
    case FillRule::exclusive: return false;
  }
  return false;
}

// Edge function E(X, Y) = a X + b Y + c (2*bits fractional bits) and its tie bias: the sample
// is on the inside when E + bias >= 0 (bias 0 inclusive, -1 exclusive).
struct EdgeFunction {
  std::int64_t a = 0, b = 0, c = 0, bias = 0;
  std::int64_t at(std::int64_t X, std::int64_t Y) const { return a * X + b * Y + c; }
};

inline EdgeFunction make_edge(const ScreenVertex& from, const ScreenVertex& to, FillRule rule) {
  const std::int64_t dx = to.x - from.x, dy = to.y - from.y;
  EdgeFunction e;
  e.a = -dy;
  e.b = dx;
  e.c = dy * from.x - dx * from.y;
  e.bias = edge_inclusive(rule, dx, dy) ? 0 : -1;
  return e;
}

// Rasterizes an oriented triangle. For every row, calls
//   span(y, x_begin, x_end, e, step)
// with e[k] = E_k at pixel x_begin's centre and step[k] = E_k(x+1) - E_k(x), for the
// non-empty run of covered pixels [x_begin, x_end) of that row inside `rect`.
template <class SpanFn>
void rasterize_triangle(const TriangleSetup& t, int bits, FillRule rule, const PixelRect& rect, SpanFn&& span) {
  const std::int64_t S = std::int64_t(1) << bits, half = S >> 1;
  const EdgeFunction e[3] = {make_edge(t.v[1], t.v[2], rule), make_edge(t.v[2], t.v[0], rule),
                             make_edge(t.v[0], t.v[1], rule)};
  const std::int64_t xmin = std::min({t.v[0].x, t.v[1].x, t.v[2].x});
  const std::int64_t xmax = std::max({t.v[0].x, t.v[1].x, t.v[2].x});
  const std::int64_t ymin = std::min({t.v[0].y, t.v[1].y, t.v[2].y});
  const std::int64_t ymax = std::max({t.v[0].y, t.v[1].y, t.v[2].y});
  // Pixels whose centre i*S + half lies in [min, max].
  const std::int64_t px0 = std::max<std::int64_t>(ceil_div(xmin - half, S), rect.x0);
  const std::int64_t px1 = std::min<std::int64_t>(floor_div(xmax - half, S) + 1, rect.x1);
  const std::int64_t py0 = std::max<std::int64_t>(ceil_div(ymin - half, S), rect.y0);
  const std::int64_t py1 = std::min<std::int64_t>(floor_div(ymax - half, S) + 1, rect.y1);
  if (px0 >= px1 || py0 >= py1) return;
  std::int64_t step[3], row[3];
  const std::int64_t X0 = px0 * S + half;
  for (int k = 0; k < 3; ++k) {
    step[k] = e[k].a * S;
    row[k] = e[k].at(X0, py0 * S + half);
  }
  const std::int64_t n_max = px1 - px0;
  for (std::int64_t y = py0; y < py1; ++y) {
    // Covered n (pixel px0 + n) for edge k: row + bias + n * step >= 0.
    std::int64_t lo = 0, hi = n_max;  // [lo, hi)
    for (int k = 0; k < 3; ++k) {
      const std::int64_t v = row[k] + e[k].bias;
      if (step[k] > 0) {
        lo = std::max(lo, ceil_div(-v, step[k]));
      } else if (step[k] < 0) {
        hi = std::min(hi, floor_div(v, -step[k]) + 1);
      } else if (v < 0) {
        hi = 0;
      }
    }
    if (lo < hi) {
      const std::int64_t ev[3] = {row[0] + lo * step[0], row[1] + lo * step[1], row[2] + lo * step[2]};
      span(std::int32_t(y), std::int32_t(px0 + lo), std::int32_t(px0 + hi), ev, step);
    }
    for (int k = 0; k < 3; ++k) row[k] += e[k].b * S;
  }
}

// Rasterizes a line segment a -> b (snapped) of the given width (>= 1 fragments); calls
// frag(x, y, t) for every fragment inside `rect`.
template <class FragFn>
void rasterize_line(const ScreenVertex& a, const ScreenVertex& b, int width, int bits, const PixelRect& rect,
                    FragFn&& frag) {
  const std::int64_t S = std::int64_t(1) << bits, half = S >> 1;
  const std::int64_t dx = b.x - a.x, dy = b.y - a.y;
  if (dx == 0 && dy == 0) return;  // p_b lies in the only diamond the segment meets
  const bool x_major = (dx < 0 ? -dx : dx) >= (dy < 0 ? -dy : dy);
  // Work in (major, minor) coordinates.
  const std::int64_t ma = x_major ? a.x : a.y, mb = x_major ? b.x : b.y;
  const std::int64_t na0 = x_major ? a.y : a.x, nb = x_major ? b.y : b.x;
  const std::int64_t shift = std::int64_t(width - 1) * S / 2;  // -(w-1)/2 in the minor axis
  const std::int64_t na = na0 - shift;
  std::int64_t dm = mb - ma, dn = nb - na0;
  // Centres c = i*S + half in [ma, mb) when dm > 0, in (mb, ma] when dm < 0.
  std::int64_t i0, i1;  // [i0, i1)
  if (dm > 0) {
    i0 = ceil_div(ma - half, S);
    i1 = ceil_div(mb - half, S);
  } else {
    i0 = floor_div(mb - half, S) + 1;
    i1 = floor_div(ma - half, S) + 1;
  }
  const std::int32_t lo_m = x_major ? rect.x0 : rect.y0, hi_m = x_major ? rect.x1 : rect.y1;
  const std::int32_t lo_n = x_major ? rect.y0 : rect.x0, hi_n = x_major ? rect.y1 : rect.x1;
  i0 = std::max<std::int64_t>(i0, lo_m);
  i1 = std::min<std::int64_t>(i1, hi_m);
  // A minor coordinate exactly on a boundary between cells j-1 and j: the endpoints' shift by
  // -(eps, eps^2) moves an x-major line of slope > 0 into cell j, any other line into j-1.
  const bool keep_floor_on_tie = x_major && ((dm > 0) == (dn > 0)) && dn != 0;
  // Normalise the rational slope to a positive denominator.
  if (dm < 0) dm = -dm, dn = -dn;
  const double len2 = double(b.x - a.x) * double(b.x - a.x) + double(b.y - a.y) * double(b.y - a.y);
  for (std::int64_t i = i0; i < i1; ++i) {
    const std::int64_t c = i * S + half;
    // minor = na + (c - ma) * dn / dm, as the exact fraction num / (dm * S) in pixels
    const std::int64_t num = na * dm + (c - ma) * dn;
    const std::int64_t den = dm * S;
    std::int64_t j = floor_div(num, den);
    if (num - j * den == 0 && !keep_floor_on_tie) j -= 1;
    for (int r = 0; r < width; ++r) {
      const std::int64_t jj = j + r;
      if (jj < lo_n || jj >= hi_n) continue;
      const std::int32_t x = std::int32_t(x_major ? i : jj), y = std::int32_t(x_major ? jj : i);
      const double px = double(x) * double(S) + double(half) - double(a.x);
      const double py = double(y) * double(S) + double(half) - double(a.y);
      double t = (px * double(b.x - a.x) + py * double(b.y - a.y)) / len2;
      t = std::clamp(t, 0.0, 1.0);
      frag(x, y, t);
    }
  }
}

// Rasterizes a point of side `size` pixels at p; calls frag(x, y) for every covered pixel in
// `rect`.
template <class FragFn>
void rasterize_point(const ScreenVertex& p, double size, int bits, const PixelRect& rect, FragFn&& frag) {
  const std::int64_t S = std::int64_t(1) << bits, half = S >> 1;
  const std::int64_t h = std::llround(size * double(half));  // size/2 on the grid
  // Centres c = i*S + half with p - h <= c < p + h.
  const std::int64_t x0 = std::max<std::int64_t>(ceil_div(p.x - h - half, S), rect.x0);
  const std::int64_t x1 = std::min<std::int64_t>(ceil_div(p.x + h - half, S), rect.x1);
  const std::int64_t y0 = std::max<std::int64_t>(ceil_div(p.y - h - half, S), rect.y0);
  const std::int64_t y1 = std::min<std::int64_t>(ceil_div(p.y + h - half, S), rect.y1);
  for (std::int64_t y = y0; y < y1; ++y)
    for (std::int64_t x = x0; x < x1; ++x) frag(std::int32_t(x), std::int32_t(y));
}

}  // namespace rasterproof::pipeline
