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
using M4 = std::array<std::array<double, 4>, 4>;

constexpr double kGuard = 64;                  // guard band factor, NDC units (exact.hpp)
constexpr double kMaxWindowSubpixels = 0x1p50; // beyond: the primitive is `wild` (MAY)
// A filled triangle each of whose vertices has w below this fraction of its own largest
// coordinate (indeterminate_clip): every vertex lies outside the view volume (|x|, |y| or
// |z| > w), and a device clipping it in binary32 (each
// operation within about 1 part in 10^5, fundamentals.adoc, Floating-Point Computation) moves
// the new vertex, which has |x| or |y| = w' <= the largest w, by about 10^-5 of the coordinates:
// at least ten times its own w, so ten times the view volume in normalized device coordinates.
// Whether such a triangle covers any given pixel depends on the device's arithmetic and on
// any w threshold of its own (the reference pipeline keeps w >= FLT_MIN, the exact clipper here
// 2^-60): it is `wild` (MAY everywhere). A ratio, dimensionless.
constexpr double kIndeterminateClipW = 0x1p-20;
// Relative error (unitless) of the barycentric weight of a clipped vertex as a device computes
// it in float (t = d0 / (d0 - d1), a few float ops), spec profile; docs/tolerances.md.
constexpr double kClipLambdaErrorSpec = 0x1p-19;
constexpr double kClipLambdaErrorReference = 0x1p-45;  // the reference clips in double
// A vertex that clipping creates on the guard band (or the w plane) is the device's own choice
// of a point on the edge's line: a device clipping at a wider band (the reference: 2^19 px at 8
// bits) puts it farther along the same ray from the edge's inside end and snaps it there, which
// turns the edge by at most (half a subpixel) / (its distance); seen from our vertex at the
// 64 w band that is a point within half a subpixel of ours on each axis. So such a vertex's
// candidate box is every grid point within kGuardVertexSnapSubpixels of the exact position
// (either rounding): a sample exactly on such an edge is then undecided (seed 805: a sample on
// the ray from a vertex in front of the eye towards one behind it). Sound for devices whose
// band is at least ours (64 w); a device clipping at the viewport's own planes turns the edge
// more (docs/tolerances.md, known looseness).
constexpr double kGuardVertexSnapSubpixels = 0.5;

M4 identity() {
  M4 r{};
  for (int i = 0; i < 4; ++i) r[i][i] = 1;
  return r;
}
M4 mul(const M4& a, const M4& b) {
  M4 r{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) r[i][j] += a[i][k] * b[k][j];
  return r;
}
M4 absm(const M4& a) {
  M4 r{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) r[i][j] = std::abs(a[i][j]);
  return r;
}
M4 from_scene(const scene::Mat4& m) {
  M4 r{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) r[i][j] = m[i][j];
  return r;
}

using V3 = std::array<double, 3>;
V3 sub(V3 a, V3 b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
V3 cross(V3 a, V3 b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(V3 a, V3 b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
V3 normalize(V3 a) {
  const double l = std::sqrt(dot(a, a));
  return l > 0 ? V3{a[0] / l, a[1] / l, a[2] / l} : a;
}

// The camera conventions of docs/scene-format.md (right-handed look-at; Vulkan clip space: y down,
// z in [0, w]); written from the definitions, not taken from the pipeline.
M4 look_at(const scene::LookAt& l) {
  const V3 eye{l.eye[0], l.eye[1], l.eye[2]};
  const V3 f = normalize(sub({l.target[0], l.target[1], l.target[2]}, eye));
  const V3 s = normalize(cross(f, {l.up[0], l.up[1], l.up[2]}));
  const V3 u = cross(s, f);
  M4 r = identity();
  for (int j = 0; j < 3; ++j) r[0][j] = s[j], r[1][j] = u[j], r[2][j] = -f[j];
  r[0][3] = -dot(s, eye);
  r[1][3] = -dot(u, eye);
  r[2][3] = dot(f, eye);
  return r;
}
M4 perspective(const scene::Perspective& p) {
  const double f = exact::cot_half_angle_deg(p.fovy_deg).mid();
  const double n = p.near, fa = p.far;
  M4 r{};
  r[0][0] = f / double(p.aspect);
  r[1][1] = -f;
  r[2][2] = fa / (n - fa);
  r[2][3] = n * fa / (n - fa);
  r[3][2] = -1;
  return r;
}
M4 ortho(const scene::Ortho& o) {
  const double l = o.left, rt = o.right, b = o.bottom, t = o.top, n = o.near, f = o.far;
  M4 r{};
  r[0][0] = 2 / (rt - l);
  r[0][3] = -(rt + l) / (rt - l);
  r[1][1] = -2 / (t - b);
  r[1][3] = (t + b) / (t - b);
  r[2][2] = -1 / (f - n);
  r[2][3] = -n / (f - n);
  r[3][3] = 1;
  return r;
}

struct Transform {
  M4 m = identity(), abs_m = identity();
};

Transform draw_transform(const scene::Scene& s, const scene::Draw& d) {
  Transform t;
  M4 view = identity(), proj = identity();
  if (s.camera) {
    const auto& c = *s.camera;
    view = std::holds_alternative<scene::LookAt>(c.view) ? look_at(std::get<scene::LookAt>(c.view))
                                                         : from_scene(std::get<scene::Mat4>(c.view));
    if (auto* p = std::get_if<scene::Perspective>(&c.projection)) proj = perspective(*p);
    else if (auto* o = std::get_if<scene::Ortho>(&c.projection)) proj = ortho(*o);
    else proj = from_scene(std::get<scene::Mat4>(c.projection));
  }
  const M4 model = d.model ? from_scene(*d.model) : identity();
  t.m = mul(mul(proj, view), model);
  t.abs_m = mul(mul(absm(proj), absm(view)), absm(model));
  return t;
}

std::uint64_t mix(std::uint64_t h, std::uint64_t v) {
  h ^= v + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
  return h;
}
std::uint64_t bits_of(double v) { return std::bit_cast<std::uint64_t>(v); }

std::int32_t clamp_px(double v) {
  if (!(v > -1e9)) return -1000000000;
  if (!(v < 1e9)) return 1000000000;
  return std::int32_t(v);
}

PixelBox intersect(PixelBox a, PixelBox b) {
  return {std::max(a.x0, b.x0), std::max(a.y0, b.y0), std::min(a.x1, b.x1), std::min(a.y1, b.y1)};
}

// Pixels whose centre c satisfies lo <= c < hi, for "may" (lo - m <= c <= hi + m) and "must"
// (lo + m <= c < hi - m); m is the viewport's own float error (pixels).
void centre_range(double lo, double hi, double m, std::int32_t& may0, std::int32_t& may1,
                  std::int32_t& must0, std::int32_t& must1) {
  may0 = clamp_px(std::ceil(lo - m - 0.5));
  may1 = clamp_px(std::floor(hi + m - 0.5) + 1);
  must0 = clamp_px(std::ceil(lo + m - 0.5));
  must1 = clamp_px(std::ceil(hi - m - 0.5));
}

struct ViewportIv {
  Iv sx, sy, sz, ox, oy, oz;
  bool ox_exact = false, oy_exact = false;
};

ViewportIv viewport_iv(const scene::Viewport& vp) {
  ViewportIv v;
  v.sx = Iv(vp.width) * Iv(0.5);
  v.sy = Iv(vp.height) * Iv(0.5);
  v.sz = Iv(vp.max_depth) - Iv(vp.min_depth);
  v.ox = Iv(vp.x) + v.sx;
  v.oy = Iv(vp.y) + v.sy;
  v.oz = Iv(vp.min_depth);
  v.ox_exact = is_point(v.ox);
  v.oy_exact = is_point(v.oy);
  return v;
}

double rne(double v) { return std::nearbyint(v); }

// Snapped candidate range of one window coordinate. `w` is the window interval with the
// device's error, `centre_minus_e`/`centre_plus_e` enclose the exact x -+ e.
bool snap_coord(Iv w, Iv lower_end, Iv upper_end, const PrecisionProfile& p, std::int64_t& lo,
                std::int64_t& hi, bool& decided, SnapRounding rounding) {
  const double S = std::ldexp(1.0, p.subpixel_bits);
  const double a0 = lower_end.lo * S, a1 = lower_end.hi * S;
  const double b0 = upper_end.lo * S, b1 = upper_end.hi * S;
  (void)w;
  if (!(std::abs(a0) < kMaxWindowSubpixels) || !(std::abs(b1) < kMaxWindowSubpixels)) return false;
  double la, lb, ha, hb;
  if (rounding == SnapRounding::either) {
    la = std::floor(a0), lb = std::floor(a1), ha = std::ceil(b0), hb = std::ceil(b1);
  } else {
    la = rne(a0), lb = rne(a1), ha = rne(b0), hb = rne(b1);
  }
  decided = la == lb && ha == hb;
  lo = std::int64_t(la);
  hi = std::int64_t(hb);
  return true;
}

struct VertexIn {
  std::array<Iv, 4> pos;        // clip position enclosure (with transform error)
  bool exact_centre = false;    // pos is a point: the exact input (clip draws)
  bool guard_vertex = false;    // created by clipping at the guard band or w plane
  Extra extra{};                // lighting inputs, texture input (geometry.hpp)
  std::array<Iv, 4> color;
  std::uint64_t key = 0;
};

// Every vertex of the triangle has w below kIndeterminateClipW times its own largest coordinate,
// and some vertex has w > 0 (w <= 0 everywhere: the exact clipper culls it, as every device
// must). Then for any two vertices the larger w is below 2^-20 of the larger coordinate, which
// is what kIndeterminateClipW's argument needs of a clipped edge.
template <class Assembled>
bool indeterminate_clip(const std::vector<VertexIn>& vin, const Assembled& a) {
  bool some_positive = false;
  for (int k = 0; k < 3; ++k) {
    const VertexIn& v = vin[a.v[std::size_t(k)]];
    double cmax = 0;
    for (int c = 0; c < 3; ++c) cmax = std::max(cmax, v.pos[std::size_t(c)].mag());
    if (!(v.pos[3].hi < kIndeterminateClipW * cmax)) return false;
    some_positive = some_positive || v.pos[3].hi > 0;
  }
  return some_positive;
}

// Clip -> screen vertex. False when out of the modelled range (the primitive becomes wild).
bool to_screen(const VertexIn& in, const ViewportIv& vp, const PrecisionProfile& p,
               CoverageStats& st, ScreenVertex& out) {
  const Iv W = in.pos[3];
  if (!(W.lo > 0)) return false;
  const Iv xd = in.pos[0] / W, yd = in.pos[1] / W, zd = in.pos[2] / W;
  const Iv cx = vp.sx * xd + vp.ox, cy = vp.sy * yd + vp.oy;
  if (!cx.finite() || !cy.finite()) return false;
  double ex = p.window_rel_error * ((vp.sx * xd).mag() + vp.ox.mag()) + p.window_abs_error;
  double ey = p.window_rel_error * ((vp.sy * yd).mag() + vp.oy.mag()) + p.window_abs_error;
  const SnapRounding rounding = in.guard_vertex ? SnapRounding::either : p.snap;
  out.wx = widen(cx, ex);
  out.wy = widen(cy, ey);
  const Iv z = vp.sz * zd + vp.oz;
  out.z = widen(z, p.window_rel_error * ((vp.sz * zd).mag() + vp.oz.mag()) + p.window_abs_error);
  out.inv_w = Iv(1) / W;
  out.color = in.color;
  out.extra = in.extra;
  out.key = in.key;
  bool dx = false, dy = false;
  const double g = in.guard_vertex ? std::ldexp(kGuardVertexSnapSubpixels, -p.subpixel_bits) : 0;
  if (!snap_coord(out.wx, cx - Iv(ex + g), cx + Iv(ex + g), p, out.xlo, out.xhi, dx, rounding)) return false;
  if (!snap_coord(out.wy, cy - Iv(ey + g), cy + Iv(ey + g), p, out.ylo, out.yhi, dy, rounding)) return false;
  // The enclosure's ends are outward-rounded: where they straddle a rounding boundary, decide in
  // rationals from the exact input (clip draws; the error bound is then an exact double).
  const auto exact_fix = [&](int axis, bool& decided, std::int64_t& lo, std::int64_t& hi) {
    if (decided) {
      ++st.snap_fast;
      return;
    }
    const bool ok_off = axis == 0 ? vp.ox_exact : vp.oy_exact;
    if (!in.exact_centre || !ok_off || !is_point(axis == 0 ? vp.sx : vp.sy)) {
      ++st.snap_fast;  // no exact input: the wider range stands (sound)
      return;
    }
    ++st.snap_exact;
    // The error bound: the device's, plus the enclosure's own width (which bounds how far a
    // double evaluation of the same expression, like the reference's, can land from exact).
    const double e = up(up(axis == 0 ? ex + cx.width() : ey + cy.width()));
    std::int64_t l2, h2;
    if (exact::snap_range_exact(in.pos[axis].lo, in.pos[3].lo, axis == 0 ? vp.sx.lo : vp.sy.lo,
                                axis == 0 ? vp.ox.lo : vp.oy.lo, e, p.subpixel_bits, p.snap, l2,
                                h2)) {
      lo = std::max(lo, l2);
      hi = std::min(hi, h2);
      if (lo > hi) std::swap(lo, hi);  // cannot happen; keep the box well-formed
    }
  };
  exact_fix(0, dx, out.xlo, out.xhi);
  exact_fix(1, dy, out.ylo, out.yhi);
  return true;
}

// The faces (bit 0 front, bit 1 back) a triangle with a vertex behind the eye may take from its
// unclipped area: facing is "based on the sign of the (clipped or unclipped) polygon's area
// computed in framebuffer coordinates" (primsrast.adoc §Basic Polygon Rasterization), and
// dividing by a negative w can flip that sign. A w of 0 (no framebuffer position) or an area too
// small to sign in double: both faces.
std::uint8_t unclipped_faces(const std::array<std::array<double, 4>, 3>& P, const scene::Viewport& vp, bool ccw) {
  double x[3], y[3];
  for (int i = 0; i < 3; ++i) {
    if (!(P[i][3] != 0) || !std::isfinite(P[i][3])) return 3;
    x[i] = P[i][0] / P[i][3] * double(vp.width), y[i] = P[i][1] / P[i][3] * double(vp.height);
  }
  const double A = (x[2] - x[0]) * (y[1] - y[0]) - (x[1] - x[0]) * (y[2] - y[0]);  // twice_area
  const double mag = (std::abs(x[2] - x[0]) + std::abs(x[1] - x[0])) * (std::abs(y[1] - y[0]) + std::abs(y[2] - y[0]));
  if (!(std::abs(A) > 0x1p-40 * mag)) return 3;
  return A > 0 ? (ccw ? 1 : 2) : (ccw ? 2 : 1);
}

// twice_area(a, b, c) = (c.x-a.x)(b.y-a.y) - (b.x-a.x)(c.y-a.y) (> 0: counter-clockwise on
// screen, Vulkan's a > 0), min and max over every candidate corner.
namespace {
// twice_area = ax (cy - by) + bx (ay - cy) + cx (by - ay): for fixed y coordinates it is linear in
// each x, so its extremes over the x boxes are sums of per-vertex extremes; the y corners are
// enumerated (only those of non-degenerate boxes).
template <class T>
void area_range_t(const ScreenVertex* v[3], I128& mn, I128& mx) {
  bool first = true;
  T lo = 0, hi = 0;
  for (int m = 0; m < 8; ++m) {
    T y[3];
    bool skip = false;
    for (int k = 0; k < 3; ++k) {
      const bool up = (m >> k) & 1;
      if (up && v[k]->yhi == v[k]->ylo) skip = true;
      y[k] = T(up ? v[k]->yhi : v[k]->ylo);
    }
    if (skip) continue;
    const T coef[3] = {y[2] - y[1], y[0] - y[2], y[1] - y[0]};
    T l = 0, h = 0;
    for (int k = 0; k < 3; ++k) {
      const T p = T(v[k]->xlo) * coef[k], q = T(v[k]->xhi) * coef[k];
      l += p < q ? p : q;
      h += p < q ? q : p;
    }
    if (first || l < lo) lo = l;
    if (first || h > hi) hi = h;
    first = false;
  }
  mn = I128(lo), mx = I128(hi);
}
}  // namespace

void area_range(const ScreenVertex& a, const ScreenVertex& b, const ScreenVertex& c, I128& mn,
                I128& mx) {
  const ScreenVertex* v[3] = {&a, &b, &c};
  // x below 2^30, y below 2^29: products below 2^60, sums of three below 2^62 (else I128).
  constexpr std::int64_t kSmall = std::int64_t(1) << 30;
  bool small = true;
  for (const ScreenVertex* p : v)
    small = small && std::abs(p->xlo) < kSmall && std::abs(p->xhi) < kSmall && std::abs(p->ylo) < kSmall / 2 &&
            std::abs(p->yhi) < kSmall / 2;
  if (small) area_range_t<std::int64_t>(v, mn, mx);
  else area_range_t<I128>(v, mn, mx);
}

PixelBox bbox_of(const std::array<ScreenVertex, 3>& v, int n, int bits) {
  const double S = std::ldexp(1.0, bits);
  std::int64_t x0 = v[0].xlo, x1 = v[0].xhi, y0 = v[0].ylo, y1 = v[0].yhi;
  for (int i = 1; i < n; ++i) {
    x0 = std::min(x0, v[i].xlo), x1 = std::max(x1, v[i].xhi);
    y0 = std::min(y0, v[i].ylo), y1 = std::max(y1, v[i].yhi);
  }
  // Pixel centres i + 1/2 within [x0, x1] / S.
  return {clamp_px(std::ceil(double(x0) / S - 0.5)), clamp_px(std::ceil(double(y0) / S - 0.5)),
          clamp_px(std::floor(double(x1) / S - 0.5) + 1), clamp_px(std::floor(double(y1) / S - 0.5) + 1)};
}

struct Assembled {
  std::array<std::uint32_t, 3> v{};
  std::uint32_t provoking = 0;
  int count = 3;
};

// Primitive assembly (drawing.adoc §Triangle Lists/Strips/Fans; docs/spec-rules.md §3).
std::vector<Assembled> assemble(const scene::Draw& d, bool provoking_first) {
  std::vector<std::uint32_t> idx;
  const std::size_t nv = d.vertices.position.size();
  if (d.indices) idx = *d.indices;
  else
    for (std::size_t i = 0; i < nv; ++i) idx.push_back(std::uint32_t(i));
  std::vector<Assembled> out;
  const std::size_t n = idx.size();
  const auto ok = [&](std::initializer_list<std::uint32_t> vs) {
    for (auto v : vs)
      if (v >= nv) return false;
    return true;
  };
  using scene::Topology;
  switch (d.topology) {
    case Topology::point_list:
      for (std::size_t i = 0; i < n; ++i) {
        Assembled a;
        a.v = {idx[i], 0, 0}, a.provoking = idx[i], a.count = 1;
        out.push_back(ok({idx[i]}) ? a : Assembled{{}, 0, 0});
      }
      break;
    case Topology::line_list:
    case Topology::line_strip: {
      const bool strip = d.topology == Topology::line_strip;
      const std::size_t cnt = strip ? (n >= 2 ? n - 1 : 0) : n / 2;
      for (std::size_t i = 0; i < cnt; ++i) {
        const std::size_t b = strip ? i : 2 * i;
        Assembled a;
        a.v = {idx[b], idx[b + 1], 0}, a.count = 2;
        a.provoking = provoking_first ? idx[b] : idx[b + 1];
        out.push_back(ok({idx[b], idx[b + 1]}) ? a : Assembled{{}, 0, 0});
      }
      break;
    }
    case Topology::triangle_list:
    case Topology::triangle_strip:
    case Topology::triangle_fan: {
      const std::size_t cnt = d.topology == Topology::triangle_list ? n / 3 : (n >= 3 ? n - 2 : 0);
      for (std::size_t i = 0; i < cnt; ++i) {
        Assembled a;
        if (d.topology == Topology::triangle_list) {
          a.v = {idx[3 * i], idx[3 * i + 1], idx[3 * i + 2]};
          a.provoking = provoking_first ? a.v[0] : a.v[2];
        } else if (d.topology == Topology::triangle_strip) {
          a.v = {idx[i], idx[i + 1 + i % 2], idx[i + 2 - i % 2]};
          a.provoking = provoking_first ? idx[i] : idx[i + 2];
        } else {
          a.v = {idx[i + 1], idx[i + 2], idx[0]};
          a.provoking = provoking_first ? idx[i + 1] : idx[i + 2];
        }
        out.push_back(ok({a.v[0], a.v[1], a.v[2]}) ? a : Assembled{{}, 0, 0});
      }
      break;
    }
  }
  return out;
}

bool finite4(const scene::Vec4& p) {
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]) && std::isfinite(p[3]);
}

bool tie_inclusive_top_left(I128 dx, I128 dy) { return dy < 0 || (dy == 0 && dx > 0); }

// Edge states: 0 in, 1 out, 2 undecided.
// Every candidate corner of the two end points' boxes (the distinct ones: a degenerate box has
// one), in int64 where the products cannot overflow, else I128.
template <class T>
int edge_exact_t(const ScreenVertex& a, const ScreenVertex& b, T X, T Y, const PrecisionProfile& p,
                 int slack, int& sign_any) {
  bool any_in = false, any_out = false, any_tie = false;
  bool any_pos = false, any_neg = false;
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
          if (e > m) any_in = true, any_pos = true;
          else if (e < -m) any_out = true, any_neg = true;
          else if (slack) {
            any_tie = true;
          } else if (p.ties == TieRule::top_left) {
            (tie_inclusive_top_left(I128(dx), I128(dy)) ? any_in : any_out) = true;
          } else {
            any_tie = true;
          }
        }
  sign_any = (any_pos ? 1 : 0) | (any_neg ? 2 : 0);
  if (any_tie || (any_in && any_out)) return 2;
  return any_in ? 0 : 1;
}

int edge_exact(const ScreenVertex& a, const ScreenVertex& b, I128 X, I128 Y,
               const PrecisionProfile& p, int slack, int& sign_any) {
  // Coordinates below 2^30: differences below 2^31, products below 2^62, their difference
  // below 2^63.
  constexpr std::int64_t kSmall = std::int64_t(1) << 30;
  const auto small = [](I128 v) { return v > -kSmall && v < kSmall; };
  if (small(X) && small(Y) && small(a.xlo) && small(a.xhi) && small(a.ylo) && small(a.yhi) &&
      small(b.xlo) && small(b.xhi) && small(b.ylo) && small(b.yhi))
    return edge_exact_t<std::int64_t>(a, b, std::int64_t(X), std::int64_t(Y), p, slack, sign_any);
  return edge_exact_t<I128>(a, b, X, Y, p, slack, sign_any);
}

}  // namespace

Prim make_triangle(const std::array<ScreenVertex, 3>& v, int bits) {
  Prim t;
  t.kind = PrimKind::triangle;
  t.v = v;
  I128 mn = 0, mx = 0;
  area_range(v[0], v[1], v[2], mn, mx);
  if (mx < 0) {
    t.stable = true;  // twice_area < 0: D = -2a > 0 in this order
  } else if (mn > 0) {
    t.stable = true;
    std::swap(t.v[1], t.v[2]);
  } else {
    t.stable = false;
  }
  t.faces = mn > 0 ? 1 : mx < 0 ? 2 : 3;  // ccw convention: area > 0 front
  const I128 amax = std::max(mx < 0 ? -mx : mx, mn < 0 ? -mn : mn);
  const I128 amin = t.stable ? std::min(mx < 0 ? -mx : mx, mn < 0 ? -mn : mn) : -amax;
  t.D = Iv(down(double(amin)), up(double(amax)));
  t.bbox = bbox_of(t.v, 3, bits);
  return t;
}

ScreenVertex screen_vertex(double x, double y, double z, const PrecisionProfile& p,
                           CoverageStats& st) {
  // A clip-space vertex at w = 1 in a viewport whose transform is the identity on pixels is not
  // expressible; build the screen vertex directly from the exact window position.
  ScreenVertex v;
  const double S = std::ldexp(1.0, p.subpixel_bits);
  const double ex = p.window_rel_error * std::abs(x) + p.window_abs_error;
  const double ey = p.window_rel_error * std::abs(y) + p.window_abs_error;
  v.wx = widen(Iv(x), ex);
  v.wy = widen(Iv(y), ey);
  v.z = Iv(z);
  v.inv_w = Iv(1);
  v.color = {Iv(1), Iv(1), Iv(1), Iv(1)};
  v.key = mix(bits_of(x), bits_of(y));
  bool d = false;
  snap_coord(v.wx, Iv(x) - Iv(ex), Iv(x) + Iv(ex), p, v.xlo, v.xhi, d, p.snap);
  snap_coord(v.wy, Iv(y) - Iv(ey), Iv(y) + Iv(ey), p, v.ylo, v.yhi, d, p.snap);
  ++st.snap_fast;
  (void)S;
  return v;
}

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

bool classify_fast(const Prim& t, std::int64_t X, std::int64_t Y, const PrecisionProfile&,
                   SampleVerdict& out) {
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
  f.ok = t.kind == PrimKind::triangle && t.stable && !t.wild;
  for (int k = 0; k < 3 && f.ok; ++k) {
    const EdgeConsts c = edge_consts(t, k);
    f.ex[k] = c.ex, f.ey[k] = c.ey, f.cx[k] = c.cx, f.cy[k] = c.cy;
    f.h1x[k] = c.h1x, f.h1y[k] = c.h1y, f.h2x[k] = c.h2x, f.h2y[k] = c.h2y, f.b0[k] = c.b0;
    f.ok = std::isfinite(c.b0);
  }
  return f;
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
    for (std::int32_t x = 0; x < nx; ++x)
      c[x] = col_half(*this, k, double(r.x0 + x) * S + S / 2);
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
Cover EdgeFilter::sample_exact(const Prim& t, std::int64_t X, std::int64_t Y, const PrecisionProfile& p,
                               bool& exact, unsigned edges) const {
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

SampleVerdict classify_exact(const Prim& t, std::int64_t X, std::int64_t Y,
                             const PrecisionProfile& p) {
  SampleVerdict r;
  if (t.wild) {
    r.cover = Cover::may;
    return r;
  }
  int state[3], signs[3];
  for (int k = 0; k < 3; ++k)
    state[k] = edge_exact(t.v[(k + 1) % 3], t.v[(k + 2) % 3], X, Y, p, t.edge_slack[std::size_t(k)], signs[k]);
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
bool rect_line_must(const Prim& t, double px, double py, const PrecisionProfile& p,
                    bool* outside = nullptr) {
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
  const double fp = 0x1p-40 * (std::abs(px) + std::abs(py) + std::abs(ax) + std::abs(ay) +
                               std::abs(bx) + std::abs(by) + W.hi + 1);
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
Cover point_cover(const Prim& t, std::int32_t x, std::int32_t y, const PrecisionProfile& p,
                  bool must_ok) {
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
  if (must_ok && farthest(X, double(v.xlo), double(v.xhi)) < inner &&
      farthest(Y, double(v.ylo), double(v.yhi)) < inner)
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
  const double reach = std::max(t.extent, rect_width(t, p).hi) / 2 + 1.0 + slack +
                       t.v[0].wx.width() + t.v[1].wx.width() + t.v[0].wy.width() +
                       t.v[1].wy.width() + t.line_slack;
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

SampleVerdict classify(const Prim& t, std::int32_t x, std::int32_t y, const PrecisionProfile& p,
                       CoverageStats& st) {
  SampleVerdict r = classify_unbounded(t, x, y, p, st);
  if (t.cap_may && r.cover == Cover::must) r.cover = Cover::may;
  return r;
}

SampleVerdict classify_unbounded(const Prim& t, std::int32_t x, std::int32_t y,
                                 const PrecisionProfile& p, CoverageStats& st) {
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
  if (classify_fast(t, X, Y, p, r)) {
    ++st.samples_fast;
    return r;
  }
  ++st.samples_exact;
  if (!t.stable) return classify_exact(t, X, Y, p);
  // classify_exact's states with the filter deciding the edges it can (its +1 / -1 are the
  // exact "in" / "out": FastPath.AgreesWithExactOn100kSamples) and the exact evaluation the rest.
  int state[3] = {0, 0, 0};
  for (int k = 0; k < 3; ++k) {
    const int f = edge_sure(t, k, double(X), double(Y));
    int sign;
    state[k] = f != 0 ? (f > 0 ? 0 : 1)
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

std::array<Iv, 3> barycentrics(const BaryBox& bb, std::int32_t x, std::int32_t y) {
  const double S = bb.S;
  const double X = double(x) * S + S / 2, Y = double(y) * S + S / 2;
  const double *cx = bb.cx, *cy = bb.cy, *hx = bb.hx, *hy = bb.hy;
  std::array<Iv, 3> E;
  for (int k = 0; k < 3; ++k) {
    const int a = (k + 1) % 3, b = (k + 2) % 3;
    const double ex = cx[b] - cx[a], ey = cy[b] - cy[a], u = Y - cy[a], w = X - cx[a];
    const double e = ex * u - ey * w;
    const double B = (hx[a] + hx[b]) * std::abs(u) + std::abs(ex) * hy[a] + (hx[a] + hx[b]) * hy[a] +
                     (hy[a] + hy[b]) * std::abs(w) + std::abs(ey) * hx[a] + (hy[a] + hy[b]) * hx[a];
    const bool exact = B == 0 && std::abs(ex * u) < 0x1p52 && std::abs(ey * w) < 0x1p52;
    E[k] = exact ? Iv(e) : widen(Iv(e), B + 0x1p-50 * (std::abs(ex * u) + std::abs(ey * w) + B));
  }
  const Iv D = E[0] + E[1] + E[2];
  std::array<Iv, 3> b;
  for (int k = 0; k < 3; ++k) b[k] = clamp(E[k] / D, -1e30, 1e30);
  return b;
}

std::array<Iv, 3> barycentrics(const Prim& t, std::int32_t x, std::int32_t y,
                               const PrecisionProfile& p) {
  return barycentrics(bary_box(t, p), x, y);
}

namespace {
// Where a clip position lies for every position of its enclosure, against the view volume a
// device clips to (its clip test in float: a margin of 1e-6 of the magnitudes): 0 possibly
// behind the eye or outside an enabled z plane, 1 surely inside those but possibly outside an
// x / y plane, 2 surely inside the view volume.
int sure_inside(const std::array<Iv, 4>& q, const exact::ClipPlanes& planes) {
  const double m = 1e-6 * (q[3].mag() + q[0].mag() + q[1].mag() + q[2].mag()) + exact::kClipMinW;
  if (!(q[3].lo > m)) return 0;
  if (planes.near && !(q[2].lo > m)) return 0;
  if (planes.far && !(q[2].hi < q[3].lo - m)) return 0;
  const double w = q[3].lo - m;
  return q[0].hi < w && -q[0].lo < w && q[1].hi < w && -q[1].lo < w ? 2 : 1;
}

PixelBox shrink(PixelBox b, std::int32_t k) { return {b.x0 + k, b.y0 + k, b.x1 - k, b.y1 - k}; }
}  // namespace

std::vector<DrawGeometry> build_geometry(const scene::Scene& s, const PrecisionProfile& p,
                                         CoverageStats& st) {
  std::vector<DrawGeometry> out;
  const scene::Viewport vp = scene::effective_viewport(s);
  const ViewportIv vpi = viewport_iv(vp);
  const scene::Scissor sc = scene::effective_scissor(s);
  const PixelBox fb{0, 0, std::int32_t(s.framebuffer.width), std::int32_t(s.framebuffer.height)};
  const PixelBox scissor{clamp_px(sc.x), clamp_px(sc.y), clamp_px(double(sc.x) + double(sc.width)),
                         clamp_px(double(sc.y) + double(sc.height))};
  const double vx0 = vp.x, vx1 = double(vp.x) + double(vp.width);
  const double S_sub = std::ldexp(1.0, p.subpixel_bits);  // subpixels a pixel
  const double vy0 = std::min(double(vp.y), double(vp.y) + double(vp.height));
  const double vy1 = std::max(double(vp.y), double(vp.y) + double(vp.height));
  // viewportSubPixelBits may be 0: only integer bounds are exact (limits.adoc).
  const double vm_x = (vx0 == std::floor(vx0) && vx1 == std::floor(vx1)) ? 0 : 0.5;
  const double vm_y = (vy0 == std::floor(vy0) && vy1 == std::floor(vy1)) ? 0 : 0.5;
  PixelBox vp_may, vp_must;
  centre_range(vx0, vx1, vm_x, vp_may.x0, vp_may.x1, vp_must.x0, vp_must.x1);
  centre_range(vy0, vy1, vm_y, vp_may.y0, vp_may.y1, vp_must.y0, vp_must.y1);
  // A centre exactly on the right/bottom viewport edge: clipping at x = w may keep it.
  const PixelBox base = intersect(fb, scissor);
  const double lambda_err =
      p.name == "reference" ? kClipLambdaErrorReference : kClipLambdaErrorSpec;

  for (std::size_t di = 0; di < s.draws.size(); ++di) {
    const scene::Draw& d = s.draws[di];
    DrawGeometry g;
    g.point_rect = base;
    g.rect_may = intersect(base, vp_may);
    g.rect_must = intersect(base, vp_must);
    const bool object = d.space == scene::Space::object;
    const Transform tf = object ? draw_transform(s, d) : Transform{};
    const std::size_t nv = d.vertices.position.size();
    const bool has_color = d.vertices.color.size() == nv;
    // Vertex clip positions.
    std::vector<VertexIn> vin(nv);
    std::vector<bool> finite(nv, true);
    for (std::size_t i = 0; i < nv; ++i) {
      const scene::Vec4& pos = d.vertices.position[i];
      VertexIn& v = vin[i];
      finite[i] = finite4(pos);
      const scene::Vec4 c = has_color ? d.vertices.color[i] : scene::Vec4{1, 1, 1, 1};
      for (int k = 0; k < 4; ++k) v.color[k] = Iv(c[k]);
      if (!object) {
        for (int k = 0; k < 4; ++k) v.pos[k] = Iv(pos[k]);
        v.exact_centre = true;
      } else {
        for (int r = 0; r < 4; ++r) {
          double acc = 0, mag = 0, am = 0;
          for (int k = 0; k < 4; ++k) {
            acc += tf.m[r][k] * double(pos[k]);
            mag += tf.abs_m[r][k] * std::abs(double(pos[k]));
            am += std::abs(tf.m[r][k] * double(pos[k]));
          }
          // The profile's transform error, the double evaluation here, and (reference) the
          // final rounding of the clip position to float.
          double e = p.transform_rel_error * mag + 0x1p-50 * am;
          if (p.name == "reference") e += 0x1p-24 * std::abs(acc) * (1 + 0x1p-20) + 0x1p-149;
          v.pos[r] = widen(Iv(acc), e);
          finite[i] = finite[i] && std::isfinite(acc);
        }
      }
      std::uint64_t h = 0x12345;
      for (int k = 0; k < 4; ++k) h = mix(mix(h, bits_of(v.pos[k].lo)), bits_of(v.pos[k].hi));
      v.key = h;
    }
    // Lighting inputs (lighting.hpp): world position and normal per vertex; Gouraud lights
    // every vertex here, so clipping and interpolation carry the lit colour.
    const bool lit = d.shading && d.shading->model != scene::ShadingModel::unlit;
    // Textured draws (lit or not) carry the texture input in extra[kTexSlot..kTexSlot + 2]:
    // (s, t, 0) of the uv projector, another projector's input (texture_envelope.hpp).
    const bool tex_extra = texture_inputs_complete(d);
    for (std::size_t i = 0; i < nv && tex_extra; ++i) {
      std::array<Iv, 3> in;
      texture_input(d, i, in);
      for (std::size_t k = 0; k < 3; ++k) vin[i].extra[kTexSlot + k] = in[k];
    }
    if (lit) {
      const auto inputs = vertex_inputs(s, d, p);
      const ShaderPrecision pr = shader_precision(p);
      const LightingIv lm = make_lighting_iv(s, *d.shading, pr);
      for (std::size_t i = 0; i < nv; ++i) {
        std::copy(inputs[i].begin(), inputs[i].end(), vin[i].extra.begin());
        if (d.shading->model != scene::ShadingModel::gouraud) continue;
        const Iv3 P{inputs[i][0], inputs[i][1], inputs[i][2]};
        const Iv3 N{inputs[i][3], inputs[i][4], inputs[i][5]};
        Iv3 ka, kd;
        Iv alpha(lm.material.alpha);
        for (int k = 0; k < 3; ++k) ka[k] = Iv(lm.material.ambient[k]), kd[k] = Iv(lm.material.diffuse[k]);
        if (has_color) {
          for (int k = 0; k < 3; ++k) ka[k] = kd[k] = vin[i].color[k];
          alpha = alpha * vin[i].color[3];
        }
        const Iv3 I = shade_iv(lm, P, N, ka, kd, pr);
        // Stored as float varyings.
        for (int k = 0; k < 3; ++k) vin[i].color[k] = widen(I[k], 0x1p-24 * I[k].mag());
        vin[i].color[3] = widen(alpha, 0x1p-24 * alpha.mag());
      }
    }
    const auto prims = assemble(d, d.state.provoking_vertex == scene::ProvokingVertex::first);
    g.prims.reserve(prims.size());
    // Screen vertices of the draw's own (unclipped) vertices, computed once each (a mesh
    // shares each vertex between several triangles): 0 not yet, 1 done, 2 out of range.
    std::vector<ScreenVertex> screen(nv);
    std::vector<std::uint8_t> screen_state(nv, 0);
    std::array<VertexIn, exact::kMaxClipVertices> pin;
    std::array<ScreenVertex, exact::kMaxClipVertices> sv;
    const bool depth_clamp = d.state.depth && d.state.depth->clamp;
    exact::ClipPlanes planes;
    planes.near = !depth_clamp;
    planes.far = !depth_clamp;
    planes.guard = kGuard;
    const bool noperspective = d.state.interpolation == scene::Interpolation::noperspective;
    const scene::CullMode cull = d.state.cull;
    const bool ccw = d.state.front_face == scene::FrontFace::ccw;

    const auto wild_prim = [&](int pi, PrimKind kind) {
      Prim w;
      w.kind = PrimKind::triangle;
      (void)kind;
      w.draw = int(di), w.prim = pi, w.wild = true, w.stable = false, w.faces = 3;
      w.bbox = g.point_rect;
      for (int k = 0; k < 4; ++k) w.flat_color[k] = Iv::entire();
      for (auto& v : w.v) v.color = {Iv::entire(), Iv::entire(), Iv::entire(), Iv::entire()}, v.z = Iv(0, 1);
      g.prims.push_back(w);
    };

    for (std::size_t pi = 0; pi < prims.size(); ++pi) {
      const Assembled& a = prims[pi];
      if (a.count == 0) continue;
      bool all_finite = true;
      for (int k = 0; k < a.count; ++k) all_finite = all_finite && finite[a.v[k]];
      if (!all_finite) {  // NaN/Inf positions: undefined (docs/spec-rules.md §0) -> MAY everywhere
        wild_prim(int(pi), PrimKind::triangle);
        continue;
      }
      if (a.count == 3 && d.state.polygon_mode == scene::PolygonMode::fill && indeterminate_clip(vin, a)) {
        wild_prim(int(pi), PrimKind::triangle);
        continue;
      }
      const VertexIn& pv = vin[a.provoking];
      if (a.count == 1 || a.count == 2) {
        // Lines and points: MAY envelope around the (clipped) geometry.
        std::array<ScreenVertex, 3> sv{};
        bool ok = true, inside = true;
        std::array<VertexIn, 2> ends{vin[a.v[0]], vin[a.v[a.count - 1]]};
        if (a.count == 2) {
          // Liang-Barsky on the centres (a MAY envelope tolerates the rounding).
          double t0 = 0, t1 = 1;
          std::array<double, 4> P0, P1;
          for (int k = 0; k < 4; ++k) P0[k] = ends[0].pos[k].mid(), P1[k] = ends[1].pos[k].mid();
          const auto dist = [&](int pl, const std::array<double, 4>& q) {
            switch (pl) {
              case 0: return q[3] - exact::kClipMinW;
              case 1: return planes.near ? q[2] : 1.0;
              case 2: return planes.far ? q[3] - q[2] : 1.0;
              case 3: return q[0] + kGuard * q[3];
              case 4: return kGuard * q[3] - q[0];
              case 5: return q[1] + kGuard * q[3];
              default: return kGuard * q[3] - q[1];
            }
          };
          for (int pl = 0; pl < 7 && inside; ++pl) {
            const double da = dist(pl, P0), db = dist(pl, P1);
            if (da < 0 && db < 0) inside = false;
            else if (da < 0) t0 = std::max(t0, da / (da - db));
            else if (db < 0) t1 = std::min(t1, da / (da - db));
          }
          if (inside && t0 > t1) inside = false;
          if (inside) {
            VertexIn e0 = ends[0], e1 = ends[1];
            for (int k = 0; k < 4; ++k) {
              const double q0 = P0[k] + t0 * (P1[k] - P0[k]), q1 = P0[k] + t1 * (P1[k] - P0[k]);
              const double err = 1e-6 * (std::abs(P0[k]) + std::abs(P1[k])) + ends[0].pos[k].width() +
                                 ends[1].pos[k].width();
              e0.pos[k] = widen(Iv(q0), err);
              e1.pos[k] = widen(Iv(q1), err);
            }
            // A noperspective output of a line with an end behind the eye: "linear in
            // framebuffer space" has no framebuffer position to be linear from (docs/spec-rules.md §1,
            // Clipping Shader Outputs); the reference extends it projectively through the
            // behind end's division by a negative w, which leaves the end values' hull (seed
            // 5489): undefined, any value.
            const bool behind = P0[3] <= 0 || P1[3] <= 0;
            for (int k = 0; k < 4; ++k) {
              const Iv h = noperspective && behind ? Iv::entire() : hull(ends[0].color[k], ends[1].color[k]);
              e0.color[k] = h, e1.color[k] = h;
            }
            ends = {e0, e1};
          }
        } else {
          const auto& q = ends[0].pos;
          const double m = 1e-6 * (q[3].mag() + q[0].mag() + q[1].mag() + q[2].mag());
          inside = q[3].hi > 0 && q[0].lo <= q[3].hi + m && -q[0].hi <= q[3].hi + m &&
                   q[1].lo <= q[3].hi + m && -q[1].hi <= q[3].hi + m &&
                   (!planes.near || q[2].hi >= -m) && (!planes.far || q[2].lo <= q[3].hi + m);
          // pointClippingBehavior (vertexpostproc.adoc §Primitive Clipping): under
          // USER_CLIP_PLANES_ONLY a point is discarded only by user clip planes (none here), so
          // one whose vertex lies outside the view volume is still drawn where it projects;
          // behind the eye (w <= 0) that position comes from a division by w <= 0, which this
          // model does not follow: anywhere (MAY).
          if (!inside && p.point_clipping != PointClipping::all_clip_planes) {
            if (!(q[3].lo > 0)) {
              wild_prim(int(pi), PrimKind::point);
              continue;
            }
            inside = true;
          }
        }
        if (!inside) continue;
        for (int k = 0; k < a.count; ++k) ok = ok && to_screen(ends[k], vpi, p, st, sv[k]);
        if (!ok) {
          wild_prim(int(pi), PrimKind::line);
          continue;
        }
        Prim l;
        l.kind = a.count == 1 ? PrimKind::point : PrimKind::line;
        l.draw = int(di), l.prim = int(pi);
        l.src = a.v, l.provoking = a.provoking;
        l.v = sv;
        if (a.count == 1) l.v[1] = sv[0];
        l.flat_color = pv.color;
        const double S = std::ldexp(1.0, p.subpixel_bits);
        if (l.kind == PrimKind::point) {
          const float ps = d.state.point_size;
          l.extent = std::isfinite(ps) && ps > 0 ? std::clamp(double(ps), 1.0, 2048.0) : 1.0;
          if (std::isfinite(ps) && ps > 0 && ps < 1) l.extent = 1;
          l.requested = std::isfinite(ps) && ps > 0 ? std::min(double(ps), 2048.0) : 1.0;
          // MUST needs the point drawn by every device: its vertex surely inside the view
          // volume (else ALL_CLIP_PLANES discards it; under USER_CLIP_PLANES_ONLY such a point
          // stays MAY, the conservative reading).
          if (sure_inside(ends[0].pos, planes) == 2) l.must_box = g.rect_must;
        } else {
          const float lw = d.state.line_width;
          l.extent = std::isfinite(lw) ? std::clamp(std::round(double(lw)), 1.0, 64.0) : 1.0;
          l.requested = std::isfinite(lw) ? std::clamp(double(lw), 0.0, 64.0) : 1.0;
          // MUST needs both original ends surely in front of the eye and inside the enabled z
          // planes (a cut there moves an end by the device's own t); an end possibly outside an
          // x / y plane: a device may clip there (no guard band, docs/lavapipe-numerics.md §1), so MUST
          // keeps width/2 + 2 pixels inside the viewport, where the clipped segment's ends are
          // out of reach, and allows for its clipped end's float error off our line: 2^-18 of
          // the clip magnitudes (a few float operations of 2^-24 each, 16x over) through the
          // division by w >= w_min and the viewport scale, in pixels.
          const auto& q0 = vin[a.v[0]].pos;
          const auto& q1 = vin[a.v[1]].pos;
          const int in = std::min(sure_inside(q0, planes), sure_inside(q1, planes));
          if (in >= 1) {
            l.line_exact_ends = true;
            l.must_box = g.rect_must;
            if (in == 1) {
              const double wide = std::max(l.extent, l.requested + p.line_width_granularity / 2);
              l.must_box = shrink(l.must_box, std::int32_t(std::ceil(wide / 2 + 2)));
              const double m0 = q0[0].mag() + q0[1].mag() + q0[3].mag();
              const double m1 = q1[0].mag() + q1[1].mag() + q1[3].mag();
              const double wmin = std::min(q0[3].lo, q1[3].lo);
              l.line_slack = 0x1p-18 * (m0 + m1) / wmin * (vpi.sx.mag() + vpi.sy.mag()) +
                             0x1p-18 * (vpi.ox.mag() + vpi.oy.mag());
              if (!(l.line_slack < 1.0 / 16)) l.must_box = PixelBox{}, l.line_slack = 0, l.line_exact_ends = false;
            }
          }
        }
        const double reach = l.extent / 2 + 2;
        double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
        for (int k = 0; k < 2; ++k) {
          x0 = std::min(x0, l.v[k].wx.lo), x1 = std::max(x1, l.v[k].wx.hi);
          y0 = std::min(y0, l.v[k].wy.lo), y1 = std::max(y1, l.v[k].wy.hi);
        }
        (void)S;
        l.bbox = {clamp_px(std::floor(x0 - reach)), clamp_px(std::floor(y0 - reach)),
                  clamp_px(std::ceil(x1 + reach) + 1), clamp_px(std::ceil(y1 + reach) + 1)};
        g.prims.push_back(l);
        continue;
      }

      // Triangles: clip exactly.
      std::array<std::array<double, 4>, 3> P;
      for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 4; ++k) P[i][k] = vin[a.v[i]].pos[k].mid();
      // In polygon mode line / point the clipped polygon's new edges and vertices are drawn, and
      // where they lie depends on where a device clips: at a guard band (ours, kGuard) they are
      // out of sight; at the view volume's own x/y planes (lavapipe, docs/lavapipe-numerics.md §1) they lie
      // on the viewport's border, and a sliver cut there may face either way. Both are
      // conformant (vertexpostproc.adoc §Primitive Clipping), so such a polygon is clipped both
      // ways (pass 1: guard 1) and the edges / vertices of both are MAY prims.
      // A vertex within its position error of the near or far plane (an object-space triangle
      // lying in the far plane, seed object_mesh-16024): the device's rounding decides which
      // side it is on, so the triangle is also taken unclipped by those planes (pass 2) and
      // every piece of it is MAY.
      bool depth_ambiguous = false;
      for (int j = 0; j < 3; ++j) {
        const Iv z = vin[a.v[j]].pos[2], w = vin[a.v[j]].pos[3];
        if (planes.near && !is_point(z) && z.lo <= 0 && z.hi >= 0) depth_ambiguous = true;
        const Iv dfar = w - z;
        if (planes.far && !(is_point(z) && is_point(w)) && dfar.lo <= 0 && dfar.hi >= 0) depth_ambiguous = true;
      }
      const bool unfilled = d.state.polygon_mode != scene::PolygonMode::fill;
      bool poly_inside = unfilled;
      for (int j = 0; j < 3 && poly_inside; ++j) poly_inside = sure_inside(vin[a.v[j]].pos, planes) == 2;
      for (int pass = 0; pass < 3; ++pass) {
      if ((pass == 1 && !unfilled) || (pass == 2 && !depth_ambiguous)) continue;
      exact::ClipPlanes pl = planes;
      if (pass == 1) {
        pl.guard = 1;
        if (exact::inside_all_planes(P, pl)) continue;  // inside the view volume: pass 0 is all
      }
      if (pass == 2) pl.near = pl.far = false;
      std::array<exact::ClippedPoint, exact::kMaxClipVertices> cp;
      int n = 0;
      const bool exact_in = vin[a.v[0]].exact_centre;
      if (exact::inside_all_planes(P, pl)) {
        n = 3;
        for (int i = 0; i < 3; ++i) {
          cp[i].original = i;
          for (int k = 0; k < 3; ++k) cp[i].lambda[k] = Iv(k == i ? 1 : 0);
        }
      } else {
        bool rationals = false;
        n = exact::clip_triangle_exact(P, pl, cp, &rationals);
        ++(rationals ? st.clip_exact : st.clip_filtered);
        if (n < 3) continue;
      }
      std::array<bool, exact::kMaxClipVertices> on_far{};
      // Per-coordinate error of the inputs (object draws: the transform's).
      std::array<double, 4> in_err{};
      bool inexact_input = false;
      for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 4; ++k) {
          in_err[k] = std::max(in_err[k], vin[a.v[i]].pos[k].width() / 2);
          inexact_input = inexact_input || vin[a.v[i]].pos[k].width() > 0;
        }
      // A clipped vertex's weights as a device computes them: lambda_err, plus (inputs known
      // only within a relative error) the same relative error carried into t = d0/(d0-d1).
      const double dl = lambda_err + (inexact_input ? 4 * p.transform_rel_error + 0x1p-22 : 0);
      // The device's t = d_a / (d_a - d_b) on a cutting plane, from its own clip positions: each
      // d errs by up to e (the inputs' absolute error through the plane's coefficients), which
      // near a plane is no longer small against d (seed object_mesh-1378: a triangle nearly
      // parallel to the far plane). dt bounds |t' - t| over the planes that cut (twice the
      // first-order bound; undefined -> attributes are only known to lie in the vertices' hull).
      double dt = 0;
      if (inexact_input) {
        static constexpr double kCoef[7][4] = {{0, 0, 0, 1},       {0, 0, 1, 0},       {0, 0, -1, 1},
                                               {1, 0, 0, kGuard},  {-1, 0, 0, kGuard}, {0, 1, 0, kGuard},
                                               {0, -1, 0, kGuard}};
        const bool on[7] = {true, planes.near, planes.far, true, true, true, true};
        for (int pl = 0; pl < 7; ++pl) {
          if (!on[pl]) continue;
          double dd[3], e = 0;
          bool neg = false, pos = false;
          for (int j = 0; j < 3; ++j) {
            dd[j] = pl == 0 ? P[j][3] - exact::kClipMinW : 0;
            double ej = 0;
            for (int k = 0; k < 4; ++k) {
              if (pl != 0) dd[j] += kCoef[pl][k] * P[j][k];
              ej += std::abs(kCoef[pl][k]) * vin[a.v[j]].pos[k].width() / 2;
            }
            e = std::max(e, ej + 0x1p-50 * (std::abs(dd[j]) + 1));
            neg = neg || dd[j] < 0, pos = pos || dd[j] > 0;
          }
          if (!(neg && pos)) continue;
          double gap = INFINITY;
          for (int j = 0; j < 3; ++j)
            for (int k = j + 1; k < 3; ++k)
              if ((dd[j] < 0) != (dd[k] < 0)) gap = std::min(gap, std::abs(dd[j] - dd[k]));
          dt += gap > 4 * e ? 2 * (2 * e) / (gap - 2 * e) : INFINITY;
        }
      }
      // Spread of each attribute over the triangle's vertices (the error of a cut is dt times it).
      const auto spread = [&](auto get) {
        Iv h = get(vin[a.v[0]]);
        for (int j = 1; j < 3; ++j) h = hull(h, get(vin[a.v[j]]));
        return h.width();
      };
      for (int i = 0; i < n; ++i) {
        if (cp[i].original >= 0) {
          continue;  // an input vertex: its screen vertex comes from `screen`
        }
        VertexIn& v = pin[i];
        v.exact_centre = false;
        v.guard_vertex = cp[i].plane == 0 || cp[i].plane >= 3;
        const bool near_z = is_point(cp[i].pos[2]) && cp[i].pos[2].lo == 0;
        on_far[i] = is_point(cp[i].pos[2]) && is_point(cp[i].pos[3]) && cp[i].pos[2].lo == cp[i].pos[3].lo;
        for (int k = 0; k < 4; ++k) {
          double mag = 0;
          for (int j = 0; j < 3; ++j) mag += std::abs(P[j][k]);
          // On the near plane the device sets z = 0 exactly (the plane's own coordinate).
          v.pos[k] = (k == 2 && near_z) ? Iv(0) : widen(cp[i].pos[k], dl * mag + in_err[k]);
        }
        // Attributes: linear in clip space (perspective-correct); noperspective ones are
        // linear in screen space: weights lambda_j w_j / w.
        std::array<Iv, 3> wgt = cp[i].lambda;
        // A vertex behind the eye has no framebuffer position: "linear in framebuffer space"
        // (docs/spec-rules.md §1, Clipping Shader Outputs) is undefined for it, so a noperspective
        // output of the cut is only known to be some convex combination of the three.
        const bool behind = P[0][3] <= 0 || P[1][3] <= 0 || P[2][3] <= 0;
        if (noperspective && behind) {
          for (int c = 0; c < 4; ++c)
            v.color[c] = hull(hull(vin[a.v[0]].color[c], vin[a.v[1]].color[c]), vin[a.v[2]].color[c]);
        } else if (noperspective) {
          const Iv wsum = cp[i].lambda[0] * Iv(P[0][3]) + cp[i].lambda[1] * Iv(P[1][3]) +
                          cp[i].lambda[2] * Iv(P[2][3]);
          for (int j = 0; j < 3; ++j) wgt[j] = cp[i].lambda[j] * Iv(P[j][3]) / wsum;
        }
        for (int c = 0; c < 4 && !(noperspective && behind); ++c) {
          Iv acc(0);
          double mag = 0;
          for (int j = 0; j < 3; ++j) {
            acc = acc + wgt[j] * vin[a.v[j]].color[c];
            mag += vin[a.v[j]].color[c].mag();
          }
          // The weights' error dl (with inexact inputs the device's t comes from its own
          // rounded clip positions: seed object_mesh-730) and dt, plus one float rounding:
          // clipped varyings are stored as float (the reference's clip.cpp, any device's).
          const double sp = spread([&](const VertexIn& q) { return q.color[c]; });
          v.color[c] = dt < INFINITY
                           ? widen(acc, dl * mag * 4 + dt * sp + 0x1p-23 * acc.mag())
                           : hull(hull(vin[a.v[0]].color[c], vin[a.v[1]].color[c]), vin[a.v[2]].color[c]);
        }
        // The lighting varyings and the texture input follow the same rules (only the slots
        // the draw uses: geometry.hpp).
        const std::size_t c0 = lit ? 0 : kTexSlot, c1 = tex_extra ? kExtraSlots : kLitSlots;
        for (std::size_t c = c0; c < c1; ++c) {
          if (noperspective && behind) {
            v.extra[c] = hull(hull(vin[a.v[0]].extra[c], vin[a.v[1]].extra[c]), vin[a.v[2]].extra[c]);
            continue;
          }
          Iv acc(0);
          double mag = 0;
          for (int j = 0; j < 3; ++j) {
            acc = acc + wgt[j] * vin[a.v[j]].extra[c];
            mag += vin[a.v[j]].extra[c].mag();
          }
          const double sp = spread([&](const VertexIn& q) { return q.extra[c]; });
          v.extra[c] = dt < INFINITY
                           ? widen(acc, dl * mag * 4 + dt * sp + 0x1p-23 * acc.mag())
                           : hull(hull(vin[a.v[0]].extra[c], vin[a.v[1]].extra[c]), vin[a.v[2]].extra[c]);
        }
        std::uint64_t h = 0xc11;
        for (int k = 0; k < 4; ++k) h = mix(mix(h, bits_of(cp[i].pos[k].lo)), bits_of(cp[i].pos[k].hi));
        for (int j = 0; j < 3; ++j) h = mix(h, vin[a.v[j]].key);
        v.key = h;
      }
      (void)exact_in;
      bool ok = true;
      for (int i = 0; i < n && ok; ++i) {
        if (cp[i].original >= 0) {
          const std::uint32_t vi = a.v[std::size_t(cp[i].original)];
          if (screen_state[vi] == 0)
            screen_state[vi] = to_screen(vin[vi], vpi, p, st, screen[vi]) ? 1 : 2;
          ok = screen_state[vi] == 1;
          if (ok) sv[i] = screen[vi];
        } else {
          ok = to_screen(pin[i], vpi, p, st, sv[i]);
        }
        if (ok && on_far[i]) sv[i].z = widen(vpi.sz + vpi.oz, p.window_rel_error + p.window_abs_error);
      }
      if (!ok) {
        wild_prim(int(pi), PrimKind::triangle);
        continue;
      }
      // Facing from the polygon's area over every candidate.
      I128 amin = 0, amax = 0;
      for (int k = 1; k + 1 < n; ++k) {
        I128 mn, mx;
        area_range(sv[0], sv[k], sv[k + 1], mn, mx);
        amin += mn, amax += mx;
      }
      // Degenerate for every candidate: filled, it covers nothing; in polygon mode line / point
      // its edges / vertices are still drawn (the mode applies after culling, and "any triangle
      // which is not front-facing is back-facing, including zero-area triangles": VkFrontFace).
      const bool fill = d.state.polygon_mode == scene::PolygonMode::fill;
      if (amin == 0 && amax == 0 && fill) continue;
      std::uint8_t faces = 0;
      if (amax > 0) faces |= ccw ? 1 : 2;  // a > 0: counter-clockwise on screen
      if (amin < 0) faces |= ccw ? 2 : 1;
      if (amin <= 0 && amax >= 0 && !fill) faces |= 2;  // a zero-area candidate: back-facing
      if (P[0][3] <= 0 || P[1][3] <= 0 || P[2][3] <= 0) faces |= unclipped_faces(P, vp, ccw);
      std::uint8_t culled = 0;
      if (cull == scene::CullMode::front || cull == scene::CullMode::front_and_back) culled |= 1;
      if (cull == scene::CullMode::back || cull == scene::CullMode::front_and_back) culled |= 2;
      const std::uint8_t live = std::uint8_t(faces & ~culled);
      if (live == 0) continue;
      const bool may_vanish = amin <= 0 && amax >= 0;
      const bool cap_may = (faces & culled) != 0 || may_vanish;

      if (d.state.polygon_mode != scene::PolygonMode::fill) {
        const bool as_lines = d.state.polygon_mode == scene::PolygonMode::line;
        for (int i = 0; i < n; ++i) {
          Prim l;
          l.kind = as_lines ? PrimKind::line : PrimKind::point;
          l.draw = int(di), l.prim = int(pi), l.piece = pass * exact::kMaxClipVertices + i;
          l.src = a.v, l.provoking = a.provoking;
          l.v[0] = sv[i];
          l.v[1] = as_lines ? sv[(i + 1) % n] : sv[i];
          for (int c = 0; c < 4; ++c) {
            const Iv h = hull(l.v[0].color[c], l.v[1].color[c]);
            l.v[0].color[c] = h, l.v[1].color[c] = h;
          }
          l.flat_color = pv.color;
          l.faces = live;
          l.extent = as_lines ? (std::isfinite(d.state.line_width)
                                     ? std::clamp(std::round(double(d.state.line_width)), 1.0, 64.0)
                                     : 1.0)
                              : (std::isfinite(d.state.point_size) && d.state.point_size > 0
                                     ? std::clamp(double(d.state.point_size), 1.0, 2048.0)
                                     : 1.0);
          l.requested = as_lines ? (std::isfinite(d.state.line_width)
                                        ? std::clamp(double(d.state.line_width), 0.0, 64.0)
                                        : 1.0)
                                 : (std::isfinite(d.state.point_size) && d.state.point_size > 0
                                        ? std::min(double(d.state.point_size), 2048.0)
                                        : 1.0);
          // MUST only for an unclipped polygon (every vertex surely inside the view volume:
          // both clippings keep it whole, its edges / vertices are the input's), not culled for
          // any candidate, no zero-area candidate, and not near a z plane.
          if (poly_inside && pass == 0 && !depth_ambiguous) {
            l.line_exact_ends = as_lines;
            if (!cap_may) l.must_box = g.rect_must;
          }
          const double reach = l.extent / 2 + 2;
          l.bbox = {clamp_px(std::floor(std::min(l.v[0].wx.lo, l.v[1].wx.lo) - reach)),
                    clamp_px(std::floor(std::min(l.v[0].wy.lo, l.v[1].wy.lo) - reach)),
                    clamp_px(std::ceil(std::max(l.v[0].wx.hi, l.v[1].wx.hi) + reach) + 1),
                    clamp_px(std::ceil(std::max(l.v[0].wy.hi, l.v[1].wy.hi) + reach) + 1)};
          l.depth_bias = Iv(0);
          if (d.state.depth && d.state.depth->bias) l.depth_bias = Iv::entire();  // see envelope
          g.prims.push_back(l);
        }
        continue;
      }
      // Snapping may make a clipped polygon non-convex; then triangulations differ in what
      // they cover, and a device's fan may start at any vertex (the reference starts at its
      // own first vertex; seed 22137). Convex for every candidate: every consecutive triple
      // turns the same way (or is degenerate). Else every fan is a MAY envelope and none MUST.
      bool convex = true;
      if (n > 3) {
        bool pos = false, neg = false;
        for (int i = 0; i < n && convex; ++i) {
          I128 mn, mx;
          area_range(sv[(i + n - 1) % n], sv[i], sv[(i + 1) % n], mn, mx);
          if (mn == 0 && mx == 0) continue;
          if (mn > 0) pos = true;
          else if (mx < 0) neg = true;
          else convex = false;
        }
        convex = convex && !(pos && neg);
      }
      const int fans = convex ? 1 : n;
      int piece = 0;
      for (int f = 0; f < fans; ++f)
      for (int k = 1; k + 1 < n; ++k) {
        const ScreenVertex& f0 = sv[f];
        const ScreenVertex& f1 = sv[(f + k) % n];
        const ScreenVertex& f2 = sv[(f + k + 1) % n];
        I128 mn, mx;
        area_range(f0, f1, f2, mn, mx);
        if (mn == 0 && mx == 0) continue;
        Prim t = make_triangle({f0, f1, f2}, p.subpixel_bits);
        t.draw = int(di), t.prim = int(pi), t.piece = piece++;
        if (p.border_clip_snap) {
          // An edge with an end that may lie outside the viewport may be cut at its border by a
          // device and the cut snapped (both ends' snapping offsets: one subpixel an axis when
          // rounding to nearest, two when either neighbour may be taken).
          const std::uint8_t slack = p.snap == SnapRounding::nearest_even ? 1 : 2;
          const auto outside = [&](const ScreenVertex& v) {
            return double(v.xlo) <= vx0 * S_sub || double(v.xhi) >= vx1 * S_sub || double(v.ylo) <= vy0 * S_sub ||
                   double(v.yhi) >= vy1 * S_sub;
          };
          for (int k = 0; k < 3; ++k)
            if (outside(t.v[std::size_t((k + 1) % 3)]) || outside(t.v[std::size_t((k + 2) % 3)]))
              t.edge_slack[std::size_t(k)] = slack;
        }
        t.src = a.v, t.provoking = a.provoking;
        t.faces = live;
        t.flat_color = pv.color;
        t.cap_may = cap_may || !convex || depth_ambiguous;
        t.cap_cull_only = t.cap_may && !may_vanish && convex && !depth_ambiguous;
        for (int i = 0; i < n; ++i) t.guard_cut = t.guard_cut || cp[i].plane == 0 || cp[i].plane >= 3;
        // The largest |z_f| any device's polygon may have: with the near and far planes on, its
        // vertices have z_f in [0, 1]; without (depth clamp), a cut lies between ours and the
        // original vertex (w > 0), or anywhere on the ray towards w = 0 (w <= 0: unbounded;
        // seed near_crossing-19532).
        if (planes.near && planes.far) {
          t.zmax_unclipped = 1;
        } else {
          for (int j = 0; j < 3; ++j) {
            const Iv zf = vin[a.v[j]].pos[2] / vin[a.v[j]].pos[3];
            const bool bounded = P[j][3] > 0 && zf.finite();
            t.zmax_unclipped = std::max(t.zmax_unclipped, bounded ? zf.mag() * (1 + 0x1p-20) : INFINITY);
          }
        }
        if (n > 3) {
          t.polygon = true;
          t.poly_z = sv[0].z;
          t.poly_color = sv[0].color;
          t.poly_extra = sv[0].extra;
          for (int i = 1; i < n; ++i) {
            for (std::size_t c = 0; c < kExtraSlots; ++c) t.poly_extra[c] = hull(t.poly_extra[c], sv[i].extra[c]);
            t.poly_z = hull(t.poly_z, sv[i].z);
            for (int c = 0; c < 4; ++c) t.poly_color[c] = hull(t.poly_color[c], sv[i].color[c]);
          }
        }
        g.prims.push_back(t);
      }
      }  // pass
    }
    out.push_back(std::move(g));
  }
  return out;
}

}  // namespace rasterproof::oracles
