// Primitive set-up for the coverage oracle: from a scene's draws to the prims that
// geometry.cpp classifies, each with every admissible snapped position (docs/oracles.md
// Coverage; docs/spec-rules.md §1-§3). In the spec's order, per draw:
// - vertex positions (vertex_setup.cpp): clip draws take their floats at their exact value;
//   object draws compose projection * view * model and bound the transform's float error by
//   profile.transform_rel_error per |P||V||M||p| term; lit draws add their lighting inputs
//   (Gouraud: the lit colour), textured draws their texture input;
// - primitive assembly (drawing.adoc §Primitive Topologies);
// - clipping, exact: triangles are clipped in rationals (exact.hpp) against w > 0, near z >= 0
//   and far z <= w (off with depth clamp) and a guard band |x|,|y| <= 64 w (clipping there
//   cannot change any sample inside the viewport); each clipped vertex carries its exact
//   barycentric weights, widened by the error of a device's float clipping; lines are clipped
//   by Liang-Barsky on their centres (a MAY envelope);
// - window coordinates as intervals and the candidate box of snapped positions of every vertex
//   (vertex_setup.cpp, to_screen; counted: snap_exact where rationals decide);
// - facing from the sign of the polygon's area over every candidate (ambiguous facing: both
//   faces possible), culling, polygon mode (edges / vertices as line / point prims);
// - a clipped polygon is fanned from its first vertex (each fan triangle is a Prim; its internal
//   diagonals are shared edges like any other); a triangle whose orientation is not the same for
//   every candidate is `unstable` and never MUST.
// Pure; no pipeline code is used (the oracles are independent of the reference they judge).
#include <algorithm>
#include <bit>
#include <cmath>

#include "oracles/exact.hpp"
#include "oracles/geometry.hpp"
#include "oracles/lighting.hpp"
#include "oracles/texture_envelope.hpp"
#include "oracles/vertex_setup.hpp"

namespace rasterproof::oracles {

namespace {

using namespace setup;

using I128 = __int128;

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

void area_range(const ScreenVertex& a, const ScreenVertex& b, const ScreenVertex& c, I128& mn, I128& mx) {
  const ScreenVertex* v[3] = {&a, &b, &c};
  // x below 2^30, y below 2^29: products below 2^60, sums of three below 2^62 (else I128).
  constexpr std::int64_t kSmall = std::int64_t(1) << 30;
  bool small = true;
  for (const ScreenVertex* p : v)
    small = small && std::abs(p->xlo) < kSmall && std::abs(p->xhi) < kSmall && std::abs(p->ylo) < kSmall / 2 &&
            std::abs(p->yhi) < kSmall / 2;
  if (small)
    area_range_t<std::int64_t>(v, mn, mx);
  else
    area_range_t<I128>(v, mn, mx);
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
  if (d.indices)
    idx = *d.indices;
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

// --- The scene's frame: what every draw shares -----------------------------------------------

// The viewport and scissor, as the rectangles of pixel centres that may or must be inside them
// (viewportSubPixelBits may be 0: only integer viewport bounds are exact, limits.adoc).
struct SceneFrame {
  scene::Viewport vp;
  ViewportIv vpi;
  PixelBox base;                              // framebuffer ∩ scissor
  PixelBox vp_may, vp_must;                   // centres that may / must be inside the viewport
  double vx0 = 0, vx1 = 0, vy0 = 0, vy1 = 0;  // the viewport's bounds, pixels
  double subpixels = 1;                       // subpixels a pixel
  double lambda_err = 0;                      // a clipped vertex's weight error (relative)
};

SceneFrame scene_frame(const scene::Scene& s, const PrecisionProfile& p) {
  SceneFrame f;
  f.vp = scene::effective_viewport(s);
  f.vpi = viewport_iv(f.vp);
  const scene::Scissor sc = scene::effective_scissor(s);
  const PixelBox fb{0, 0, std::int32_t(s.framebuffer.width), std::int32_t(s.framebuffer.height)};
  const PixelBox scissor{clamp_px(sc.x), clamp_px(sc.y), clamp_px(double(sc.x) + double(sc.width)),
                         clamp_px(double(sc.y) + double(sc.height))};
  f.vx0 = f.vp.x, f.vx1 = double(f.vp.x) + double(f.vp.width);
  f.vy0 = std::min(double(f.vp.y), double(f.vp.y) + double(f.vp.height));
  f.vy1 = std::max(double(f.vp.y), double(f.vp.y) + double(f.vp.height));
  f.subpixels = std::ldexp(1.0, p.subpixel_bits);
  const double vm_x = (f.vx0 == std::floor(f.vx0) && f.vx1 == std::floor(f.vx1)) ? 0 : 0.5;
  const double vm_y = (f.vy0 == std::floor(f.vy0) && f.vy1 == std::floor(f.vy1)) ? 0 : 0.5;
  // A centre exactly on the right/bottom viewport edge: clipping at x = w may keep it.
  // A device's clip epsilon (PrecisionProfile::clip_epsilon) may draw that far beyond the border.
  const double ex = p.clip_epsilon * std::abs(double(f.vp.width)) / 2;
  const double ey = p.clip_epsilon * std::abs(double(f.vp.height)) / 2;
  centre_range(f.vx0, f.vx1, vm_x + ex, vm_x, f.vp_may.x0, f.vp_may.x1, f.vp_must.x0, f.vp_must.x1);
  centre_range(f.vy0, f.vy1, vm_y + ey, vm_y, f.vp_may.y0, f.vp_may.y1, f.vp_must.y0, f.vp_must.y1);
  f.base = fb.meet(scissor);
  f.lambda_err = p.clip_weight_error;
  return f;
}

// --- Line and point widths (primsrast.adoc §Points, §Line Segments) ---------------------------

// `extent`: the pixels a Bresenham line or a point of at least one pixel may reach; `requested`:
// the draw's lineWidth / PointSize, clamped to the modelled range.
void set_point_size(Prim& l, float ps) {
  const bool given = std::isfinite(ps) && ps > 0;
  l.extent = given ? std::clamp(double(ps), 1.0, 2048.0) : 1.0;
  l.requested = given ? std::min(double(ps), 2048.0) : 1.0;
}

void set_line_width(Prim& l, float lw) {
  l.extent = std::isfinite(lw) ? std::clamp(std::round(double(lw)), 1.0, 64.0) : 1.0;
  l.requested = std::isfinite(lw) ? std::clamp(double(lw), 0.0, 64.0) : 1.0;
}

// The faces softpipe's fragments of a wide line take (softpipe-wide-line-winding-facing, observed
// on Mesa 22.3.6: goldens/known-failures/softpipe/softpipe-wide-line-winding-facing.json): the
// back face where an x-major line runs towards +x or a y-major one towards -y (framebuffer y
// down), the front face otherwise, whatever front_face says. A direction or major axis the
// window error leaves open: both.
std::uint8_t wide_line_winding_faces(const Prim& l) {
  const Iv dx = l.v[1].wx - l.v[0].wx, dy = l.v[1].wy - l.v[0].wy;
  const Iv ax = abs(dx), ay = abs(dy);
  std::uint8_t faces = 0;
  if (ax.hi >= ay.lo) faces |= std::uint8_t((dx.hi > 0 ? 2 : 0) | (dx.lo <= 0 ? 1 : 0));  // may be x-major
  if (ay.hi >= ax.lo) faces |= std::uint8_t((dy.lo < 0 ? 2 : 0) | (dy.hi >= 0 ? 1 : 0));  // may be y-major
  return faces;
}

// Pixels a line or point may touch: its ends' window boxes grown by half its extent and 2.
PixelBox line_bbox(const Prim& l) {
  const double reach = l.extent / 2 + 2;
  return {clamp_px(std::floor(std::min(l.v[0].wx.lo, l.v[1].wx.lo) - reach)),
          clamp_px(std::floor(std::min(l.v[0].wy.lo, l.v[1].wy.lo) - reach)),
          clamp_px(std::ceil(std::max(l.v[0].wx.hi, l.v[1].wx.hi) + reach) + 1),
          clamp_px(std::ceil(std::max(l.v[0].wy.hi, l.v[1].wy.hi) + reach) + 1)};
}

// --- Clipping a triangle ------------------------------------------------------------------------

// The errors of a device's clipped vertex, from the triangle's clip positions P and their
// enclosures (object draws carry the transform's error).
struct ClipError {
  std::array<double, 4> input{};  // per coordinate: the inputs' absolute error
  double weight = 0;              // relative error of a clipped vertex's barycentric weights
  double t = 0;                   // |t' - t| on the cutting planes (INFINITY: unbounded)
};

// The clip planes' distance coefficients (d = c . P, and w - kClipMinW for plane 0), in the
// order of exact::ClippedPoint::plane: w, near (z >= 0), far (z <= w), then x >= -G w, x <= G w,
// y >= -G w, y <= G w for the clipping pass's guard band G.
using ClipPlaneCoefficients = std::array<std::array<double, 4>, 7>;
ClipPlaneCoefficients clip_plane_coefficients(double G) {
  return {{{0, 0, 0, 1}, {0, 0, 1, 0}, {0, 0, -1, 1}, {1, 0, 0, G}, {-1, 0, 0, G}, {0, 1, 0, G}, {0, -1, 0, G}}};
}

// The device's t = d_a / (d_a - d_b) on a cutting plane, from its own clip positions: each d errs
// by up to e (the inputs' absolute error through the plane's coefficients), which near a plane is
// no longer small against d (seed object_mesh-1378: a triangle nearly parallel to the far plane).
// The bound is over the planes that cut (twice the first-order bound).
double clip_t_error(const std::array<std::array<double, 4>, 3>& P, const std::array<const VertexIn*, 3>& v,
                    const exact::ClipPlanes& planes) {
  const ClipPlaneCoefficients kCoef = clip_plane_coefficients(planes.guard);
  const bool on[7] = {true, planes.near, planes.far, true, true, true, true};
  double dt = 0;
  for (int pl = 0; pl < 7; ++pl) {
    if (!on[pl]) continue;
    double dd[3], e = 0;
    bool neg = false, pos = false;
    for (int j = 0; j < 3; ++j) {
      dd[j] = pl == 0 ? P[j][3] - exact::kClipMinW : 0;
      double ej = 0;
      for (int k = 0; k < 4; ++k) {
        if (pl != 0) dd[j] += kCoef[pl][k] * P[j][k];
        ej += std::abs(kCoef[pl][k]) * v[j]->pos[k].width() / 2;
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
  return dt;
}

// The inputs' absolute error alone (ClipError::input): all a polygon that no plane cut needs
// (view_volume_clip_slack).
ClipError clip_input_error(const std::array<const VertexIn*, 3>& v) {
  ClipError ce;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 4; ++k) ce.input[k] = std::max(ce.input[k], v[i]->pos[k].width() / 2);
  return ce;
}

ClipError clip_error(const std::array<std::array<double, 4>, 3>& P, const std::array<const VertexIn*, 3>& v,
                     const exact::ClipPlanes& planes, const PrecisionProfile& p, double lambda_err) {
  ClipError ce = clip_input_error(v);
  bool inexact_input = false;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 4; ++k) inexact_input = inexact_input || v[i]->pos[k].width() > 0;
  // A clipped vertex's weights as a device computes them: lambda_err, plus (inputs known only
  // within a relative error) the same relative error carried into t = d0/(d0-d1).
  ce.weight = lambda_err + (inexact_input ? 4 * p.transform_rel_error + 0x1p-22 : 0);
  if (inexact_input) ce.t = clip_t_error(P, v, planes);
  return ce;
}

// One attribute of a clipped vertex from the three original values a[j] and the weights w:
// their combination widened by the weights' error (with inexact inputs the device's t comes from
// its own rounded clip positions: seed object_mesh-730), the error of t times the attribute's
// spread over the triangle, and one float rounding (clipped varyings are stored as float: the
// reference's clip.cpp, any device's). With t unbounded: the hull of the three.
Iv clipped_attribute(const std::array<Iv, 3>& a, const std::array<Iv, 3>& w, const ClipError& ce) {
  const Iv h = hull(hull(a[0], a[1]), a[2]);
  if (!(ce.t < INFINITY)) return h;
  Iv acc(0);
  double mag = 0;
  for (int j = 0; j < 3; ++j) {
    acc = acc + w[j] * a[j];
    mag += a[j].mag();
  }
  return widen(acc, ce.weight * mag * 4 + ce.t * h.width() + 0x1p-23 * acc.mag());
}

// Facing of a (clipped) polygon over every candidate (primsrast.adoc §Basic Polygon
// Rasterization) and what culling leaves of it.
struct Facing {
  std::uint8_t faces = 0;   // bit 0 may be front-facing, bit 1 back-facing
  std::uint8_t live = 0;    // faces not culled
  bool may_vanish = false;  // some candidate has zero area
  bool cap_may = false;     // never MUST: culled for some candidate, or zero area
  bool degenerate = false;  // zero area for every candidate
};

// --- The draw ------------------------------------------------------------------------------------

// Builds one draw's prims, primitive by primitive, in the spec's order: assembly, clipping
// (exact, with the device's error), the window transform and snapping, facing and culling,
// polygon mode, fan triangulation.
class DrawSetup {
 public:
  DrawSetup(const scene::Scene& s, const SceneFrame& f, std::size_t di, const PrecisionProfile& p, CoverageStats& st)
      : s_(s), f_(f), d_(s.draws[di]), di_(int(di)), p_(p), st_(st) {}

  DrawGeometry build();

 private:
  void prepare_vertices();
  void primitive(int pi, const Assembled& a);
  void wild(int pi, int count);

  // Lines and points.
  void line_or_point(int pi, const Assembled& a);
  bool clip_line(std::array<VertexIn, 2>& ends) const;
  bool point_visible(const std::array<Iv, 4>& q, bool& wild) const;
  void point_must(Prim& l, const std::array<VertexIn, 2>& ends) const;
  void line_must(Prim& l, const Assembled& a) const;

  // Triangles.
  void triangle(int pi, const Assembled& a);
  bool depth_ambiguous(const Assembled& a) const;
  void clip_pass(int pi, const Assembled& a, int pass, bool ambiguous_z, bool poly_inside);
  void clipped_vertex(const std::array<const VertexIn*, 3>& src, const exact::ClippedPoint& cp, const ClipError& ce,
                      VertexIn& v) const;
  bool screen_polygon(const Assembled& a, const std::array<exact::ClippedPoint, exact::kMaxClipVertices>& cp, int n,
                      const std::array<bool, exact::kMaxClipVertices>& on_far);
  Facing facing(int n) const;
  void polygon_mode_prims(int pi, const Assembled& a, int pass, int n, const Facing& fc, bool exact_ends);
  bool convex(int n) const;
  void fan_triangles(int pi, const Assembled& a, int n, const Facing& fc, bool ambiguous_z,
                     const std::array<exact::ClippedPoint, exact::kMaxClipVertices>& cp);
  void polygon_values(Prim& t, int n, bool guard_cut, double cut_shift) const;
  double cut_polygon_shift(const Assembled& a) const;
  double cut_polygon_least_w(const Assembled& a) const;
  std::int32_t cut_source(const Assembled& a);
  template <class ValueOf>
  double cut_vertex_value_error(const Assembled& a, ValueOf value_of) const;
  void border_slack(Prim& t) const;
  double view_volume_clip_slack(const Assembled& a, const ClipError& ce, int n) const;
  void view_volume_clip(Prim& t) const;
  double zmax_unclipped(const Assembled& a) const;

  const scene::Scene& s_;
  const SceneFrame& f_;
  const scene::Draw& d_;
  const int di_;
  const PrecisionProfile& p_;
  CoverageStats& st_;

  DrawGeometry g_;
  std::vector<VertexIn> vin_;
  std::vector<bool> finite_;
  bool lit_ = false, tex_extra_ = false, bump_extra_ = false;
  bool world_extra_ = false;  // extra's lighting slots carried: lit, or an environment map's reflection
  exact::ClipPlanes planes_;
  bool noperspective_ = false, fill_ = true;
  // Screen vertices of the draw's own (unclipped) vertices, computed once each (a mesh shares
  // each vertex between several triangles): 0 not yet, 1 done, 2 out of range.
  std::vector<ScreenVertex> screen_;
  std::vector<std::uint8_t> screen_state_;
  // The current clipped polygon: its clip positions' centres, clipped inputs, screen vertices.
  std::array<std::array<double, 4>, 3> P_{};
  std::array<VertexIn, exact::kMaxClipVertices> pin_;
  std::array<ScreenVertex, exact::kMaxClipVertices> sv_;
  // The current polygon's view_volume_clip_slack (subpixels an axis; 0 where not modelled).
  double clip_slack_ = 0;
  double cut_guard_ = kGuard;  // the guard band of the clipping pass that made the cut points
  // The current polygon's clip error (clip_pass) and its entry in cut_sources (-1: none yet).
  ClipError ce_;
  std::int32_t cut_source_ = -1;
};

DrawGeometry DrawSetup::build() {
  g_.point_rect = f_.base;
  g_.rect_may = f_.base.meet(f_.vp_may);
  g_.rect_must = f_.base.meet(f_.vp_must);
  g_.line_rect = g_.rect_may;
  if (!p_.strict_lines && !f_.vp_may.empty()) {
    // classify_line_point's reach (half the widest width, one unit of Bresenham deviation, the
    // snapping and clip slack) bounds how far a pixel centre of the clipped segment's fragments
    // lies from the viewport: whole pixels, rounded up, plus one for the centre. Grown from the
    // viewport's own reach, not from its part inside the scissor: a scissor wholly outside the
    // viewport still meets those fragments.
    const float lw = d_.state.line_width;
    const double width = std::isfinite(lw) ? std::clamp(std::round(double(lw)), 1.0, 64.0) : 1.0;
    const double requested = std::isfinite(lw) ? std::clamp(double(lw), 0.0, 64.0) : 1.0;
    const auto grow = std::int32_t(std::ceil(std::max(width, requested + p_.line_width_granularity / 2) / 2 + 1) + 1);
    const PixelBox& m = f_.vp_may;
    g_.line_rect = PixelBox{m.x0 - grow, m.y0 - grow, m.x1 + grow, m.y1 + grow}.meet(g_.point_rect);
  }
  prepare_vertices();
  const auto prims = assemble(d_, d_.state.provoking_vertex == scene::ProvokingVertex::first);
  g_.prims.reserve(prims.size());
  for (std::size_t pi = 0; pi < prims.size(); ++pi)
    if (prims[pi].count != 0) primitive(int(pi), prims[pi]);
  return std::move(g_);
}

void DrawSetup::prepare_vertices() {
  g_.moved = displaced_positions(s_, d_, p_);
  vin_ = clip_positions(s_, d_, p_, g_.moved, finite_);
  lit_ = d_.shading && d_.shading->model != scene::ShadingModel::unlit;
  tex_extra_ = texture_inputs_complete(d_);
  const bool reflection = tex_extra_ && scene::is_environment_map(d_.texture->projector);
  world_extra_ = lit_ || reflection;
  if (tex_extra_) add_texture_inputs(d_, g_.moved, vin_);
  bump_extra_ = bump_inputs_complete(d_);
  if (bump_extra_) add_bump_inputs(d_, p_, vin_);
  if (lit_)
    add_lighting_inputs(s_, d_, p_, g_.moved, vin_);
  else if (reflection)
    add_world_inputs(d_, p_, g_.moved, vin_);
  screen_.assign(vin_.size(), ScreenVertex{});
  screen_state_.assign(vin_.size(), 0);
  const bool depth_clamp = d_.state.depth && d_.state.depth->clamp;
  planes_.near = !depth_clamp;
  planes_.far = !depth_clamp;
  planes_.guard = kGuard;
  noperspective_ = d_.state.interpolation == scene::Interpolation::noperspective;
  fill_ = d_.state.polygon_mode == scene::PolygonMode::fill;
}

void DrawSetup::primitive(int pi, const Assembled& a) {
  bool all_finite = true;
  for (int k = 0; k < a.count; ++k) all_finite = all_finite && finite_[a.v[k]];
  if (!all_finite) return wild(pi, a.count);  // NaN/Inf positions: undefined (docs/spec-rules.md §0)
  if (a.count == 3 && fill_ && indeterminate_clip(vin_, a)) return wild(pi, a.count);
  if (a.count == 3) return triangle(pi, a);
  line_or_point(pi, a);
}

// A primitive beyond the modelled range: MAY everywhere, any colour and depth. Drawn as points (a
// point, or a polygon in polygon mode point) it may reach the whole framebuffer ∩ scissor, as a
// point spills over the viewport's edge (seed near_crossing-3010: a polygon whose w-cut vertex is
// out of range, and whose input vertex's point spills past the viewport).
void DrawSetup::wild(int pi, int count) {
  Prim w;
  const bool points = count == 1 || (count == 3 && d_.state.polygon_mode == scene::PolygonMode::point);
  w.kind = points ? PrimKind::point : PrimKind::triangle;
  w.draw = di_, w.prim = pi, w.wild = true, w.stable = false, w.faces = 3;
  w.bbox = g_.point_rect;
  for (int k = 0; k < 4; ++k) w.flat_color[k] = Iv::entire();
  for (auto& v : w.v) v.color = {Iv::entire(), Iv::entire(), Iv::entire(), Iv::entire()}, v.z = Iv(0, 1);
  g_.prims.push_back(w);
}

// --- Lines and points: a MAY envelope around the (clipped) geometry ----------------------------

void DrawSetup::line_or_point(int pi, const Assembled& a) {
  std::array<VertexIn, 2> ends{vin_[a.v[0]], vin_[a.v[a.count - 1]]};
  if (a.count == 2) {
    if (!clip_line(ends)) return;
  } else {
    bool is_wild = false;
    if (!point_visible(ends[0].pos, is_wild)) return;
    if (is_wild) return wild(pi, a.count);
  }
  std::array<ScreenVertex, 3> sv{};
  bool ok = true;
  for (int k = 0; k < a.count; ++k) ok = ok && to_screen(ends[k], f_.vpi, p_, st_, sv[k]);
  if (!ok) return wild(pi, a.count);
  Prim l;
  l.kind = a.count == 1 ? PrimKind::point : PrimKind::line;
  l.draw = di_, l.prim = pi;
  l.src = a.v, l.provoking = a.provoking;
  l.v = sv;
  if (a.count == 1) l.v[1] = sv[0];
  l.flat_color = vin_[a.provoking].color;
  if (l.kind == PrimKind::point) {
    set_point_size(l, d_.state.point_size);
    point_must(l, ends);
  } else {
    set_line_width(l, d_.state.line_width);
    if (p_.defect_wide_line_winding_facing && l.extent >= 2) l.faces = wide_line_winding_faces(l);
    line_must(l, a);
  }
  l.bbox = line_bbox(l);
  g_.prims.push_back(l);
}

// Liang-Barsky on the ends' centres (a MAY envelope tolerates the rounding) against w > 0, the
// enabled z planes and the guard band; false when nothing is left. The clipped ends carry the
// float error of the cut, and every attribute the hull of the two ends' values.
bool DrawSetup::clip_line(std::array<VertexIn, 2>& ends) const {
  double t0 = 0, t1 = 1;
  std::array<double, 4> P0, P1;
  for (int k = 0; k < 4; ++k) P0[k] = ends[0].pos[k].mid(), P1[k] = ends[1].pos[k].mid();
  const auto dist = [&](int pl, const std::array<double, 4>& q) {
    switch (pl) {
      case 0: return q[3] - exact::kClipMinW;
      case 1: return planes_.near ? q[2] : 1.0;
      case 2: return planes_.far ? q[3] - q[2] : 1.0;
      case 3: return q[0] + kGuard * q[3];
      case 4: return kGuard * q[3] - q[0];
      case 5: return q[1] + kGuard * q[3];
      default: return kGuard * q[3] - q[1];
    }
  };
  for (int pl = 0; pl < 7; ++pl) {
    const double da = dist(pl, P0), db = dist(pl, P1);
    if (da < 0 && db < 0) return false;
    if (da < 0)
      t0 = std::max(t0, da / (da - db));
    else if (db < 0)
      t1 = std::min(t1, da / (da - db));
  }
  if (t0 > t1) return false;
  VertexIn e0 = ends[0], e1 = ends[1];
  for (int k = 0; k < 4; ++k) {
    const double q0 = P0[k] + t0 * (P1[k] - P0[k]), q1 = P0[k] + t1 * (P1[k] - P0[k]);
    const double err = 1e-6 * (std::abs(P0[k]) + std::abs(P1[k])) + ends[0].pos[k].width() + ends[1].pos[k].width();
    e0.pos[k] = widen(Iv(q0), err);
    e1.pos[k] = widen(Iv(q1), err);
  }
  // A noperspective output of a line with an end behind the eye: "linear in framebuffer space"
  // has no framebuffer position to be linear from (docs/spec-rules.md §1, Clipping Shader
  // Outputs); the reference extends it projectively through the behind end's division by a
  // negative w, which leaves the end values' hull (seed 5489): undefined, any value.
  const bool behind = P0[3] <= 0 || P1[3] <= 0;
  for (int k = 0; k < 4; ++k) {
    const Iv h = noperspective_ && behind ? Iv::entire() : hull(ends[0].color[k], ends[1].color[k]);
    e0.color[k] = h, e1.color[k] = h;
  }
  ends = {e0, e1};
  return true;
}

// Whether a point's vertex may be inside the view volume (its clip test in float: a margin of
// 1e-6 of the magnitudes). pointClippingBehavior (vertexpostproc.adoc §Primitive Clipping):
// under USER_CLIP_PLANES_ONLY a point is discarded only by user clip planes (none here), so one
// whose vertex lies outside the view volume is still drawn where it projects; behind the eye
// (w <= 0) that position comes from a division by w <= 0, which this model does not follow:
// `wild` (MAY anywhere).
bool DrawSetup::point_visible(const std::array<Iv, 4>& q, bool& is_wild) const {
  const double m = 1e-6 * (q[3].mag() + q[0].mag() + q[1].mag() + q[2].mag()) + p_.clip_epsilon * q[3].mag();
  const bool inside = q[3].hi > 0 && q[0].lo <= q[3].hi + m && -q[0].hi <= q[3].hi + m && q[1].lo <= q[3].hi + m &&
                      -q[1].hi <= q[3].hi + m && (!planes_.near || q[2].hi >= -m) &&
                      (!planes_.far || q[2].lo <= q[3].hi + m);
  if (inside) return true;
  if (p_.point_clipping == PointClipping::all_clip_planes) return false;
  is_wild = !(q[3].lo > 0);
  return true;
}

// MUST needs the point drawn by every device: its vertex surely inside the view volume (else
// ALL_CLIP_PLANES discards it; under USER_CLIP_PLANES_ONLY such a point stays MAY, the
// conservative reading).
void DrawSetup::point_must(Prim& l, const std::array<VertexIn, 2>& ends) const {
  if (sure_inside(ends[0].pos, planes_) == 2) l.must_box = g_.rect_must;
}

// MUST needs both original ends surely in front of the eye and inside the enabled z planes (a cut
// there moves an end by the device's own t); an end possibly outside an x / y plane: a device may
// clip there (no guard band, docs/lavapipe-numerics.md §1), so MUST keeps width/2 + 2 pixels
// inside the viewport, where the clipped segment's ends are out of reach, and allows for its
// clipped end's float error off our line: 64 float_op_error of the clip magnitudes (a few
// operations, 16x over) through the division by w >= w_min and the viewport scale, in pixels.
void DrawSetup::line_must(Prim& l, const Assembled& a) const {
  const auto& q0 = vin_[a.v[0]].pos;
  const auto& q1 = vin_[a.v[1]].pos;
  const int in = std::min(sure_inside(q0, planes_), sure_inside(q1, planes_));
  if (in < 1) return;
  l.line_exact_ends = true;
  l.must_box = g_.rect_must;
  if (in != 1) return;
  const double wide = std::max(l.extent, l.requested + p_.line_width_granularity / 2);
  l.must_box = shrink(l.must_box, std::int32_t(std::ceil(wide / 2 + 2)));
  const double m0 = q0[0].mag() + q0[1].mag() + q0[3].mag();
  const double m1 = q1[0].mag() + q1[1].mag() + q1[3].mag();
  const double wmin = std::min(q0[3].lo, q1[3].lo);
  const ViewportIv& vpi = f_.vpi;
  // 64 operations' error, at least binary32's (the reference rounds its clipped ends to float).
  const double e = 64 * std::max(p_.float_op_error, 0x1p-24);
  l.line_slack = e * (m0 + m1) / wmin * (vpi.sx.mag() + vpi.sy.mag()) + e * (vpi.ox.mag() + vpi.oy.mag());
  if (!(l.line_slack < 1.0 / 16)) l.must_box = PixelBox{}, l.line_slack = 0, l.line_exact_ends = false;
}

// --- Triangles: clipped exactly ------------------------------------------------------------------

// In polygon mode line / point the clipped polygon's new edges and vertices are drawn, and where
// they lie depends on where a device clips: at a guard band (ours, kGuard) they are out of sight;
// at the view volume's own x/y planes (lavapipe, docs/lavapipe-numerics.md §1) they lie on the
// viewport's border, and a sliver cut there may face either way. Both are conformant
// (vertexpostproc.adoc §Primitive Clipping), so such a polygon is clipped both ways (pass 1:
// guard 1) and the edges / vertices of both are MAY prims. A vertex within its position error of
// the near or far plane (depth_ambiguous): the triangle is also taken unclipped by those planes
// (pass 2) and every piece of it is MAY.
void DrawSetup::triangle(int pi, const Assembled& a) {
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 4; ++k) P_[i][k] = vin_[a.v[i]].pos[k].mid();
  const bool ambiguous_z = depth_ambiguous(a);
  bool poly_inside = !fill_;
  for (int j = 0; j < 3 && poly_inside; ++j) poly_inside = sure_inside(vin_[a.v[j]].pos, planes_) == 2;
  for (int pass = 0; pass < 3; ++pass) {
    if ((pass == 1 && fill_) || (pass == 2 && !ambiguous_z)) continue;
    clip_pass(pi, a, pass, ambiguous_z, poly_inside);
  }
}

// A vertex within its position error of the near or far plane (an object-space triangle lying in
// the far plane, seed object_mesh-16024): the device's rounding decides which side it is on.
bool DrawSetup::depth_ambiguous(const Assembled& a) const {
  bool ambiguous = false;
  for (int j = 0; j < 3; ++j) {
    const Iv z = vin_[a.v[j]].pos[2], w = vin_[a.v[j]].pos[3];
    if (planes_.near && !is_point(z) && z.lo <= 0 && z.hi >= 0) ambiguous = true;
    const Iv dfar = w - z;
    if (planes_.far && !(is_point(z) && is_point(w)) && dfar.lo <= 0 && dfar.hi >= 0) ambiguous = true;
    // A device's clip epsilon: a vertex that near outside a z plane may be left unclipped.
    const double e = p_.clip_epsilon * w.mag();
    if (e > 0 && ((planes_.near && z.lo < 0 && z.lo >= -e) || (planes_.far && dfar.lo < 0 && dfar.lo >= -e)))
      ambiguous = true;
  }
  return ambiguous;
}

// One clipping of the triangle (pass 0: our planes; 1: the view volume's x/y planes, polygon
// modes; 2: without the z planes), then its prims.
void DrawSetup::clip_pass(int pi, const Assembled& a, int pass, bool ambiguous_z, bool poly_inside) {
  exact::ClipPlanes pl = planes_;
  if (pass == 1) {
    pl.guard = 1;
    if (exact::inside_all_planes(P_, pl)) return;  // inside the view volume: pass 0 is all
  }
  if (pass == 2) pl.near = pl.far = false;
  std::array<exact::ClippedPoint, exact::kMaxClipVertices> cp;
  int n = 0;
  if (exact::inside_all_planes(P_, pl)) {
    n = 3;
    for (int i = 0; i < 3; ++i) {
      cp[i].original = i;
      for (int k = 0; k < 3; ++k) cp[i].lambda[k] = Iv(k == i ? 1 : 0);
    }
  } else {
    bool rationals = false;
    cut_guard_ = pl.guard;
    n = exact::clip_triangle_exact(P_, pl, cp, &rationals);
    ++(rationals ? st_.clip_exact : st_.clip_filtered);
    if (n < 3) return;
  }
  const std::array<const VertexIn*, 3> v3{&vin_[a.v[0]], &vin_[a.v[1]], &vin_[a.v[2]]};
  // The planes this pass cut by: their error, before the clipped vertices that need it; a
  // polygon no plane cut needs only its inputs' error, once it is known to be drawn (a culled
  // triangle needs none).
  bool clipped = false;
  for (int i = 0; i < n; ++i) clipped = clipped || cp[i].original < 0;
  ClipError ce;
  if (clipped) ce = clip_error(P_, v3, pl, p_, f_.lambda_err);
  std::array<bool, exact::kMaxClipVertices> on_far{};
  for (int i = 0; i < n; ++i) {
    if (cp[i].original >= 0) continue;  // an input vertex: its screen vertex comes from `screen_`
    on_far[i] = is_point(cp[i].pos[2]) && is_point(cp[i].pos[3]) && cp[i].pos[2].lo == cp[i].pos[3].lo;
    clipped_vertex(v3, cp[i], ce, pin_[i]);
  }
  if (!screen_polygon(a, cp, n, on_far)) return wild(pi, a.count);
  const Facing fc = facing(n);
  if (fc.degenerate && fill_) return;
  if (fc.live == 0) return;
  if (!clipped) ce = clip_input_error(v3);
  if (!fill_) return polygon_mode_prims(pi, a, pass, n, fc, poly_inside && pass == 0 && !ambiguous_z);
  clip_slack_ = p_.border_clip_snap ? view_volume_clip_slack(a, ce, n) : 0;
  ce_ = ce, cut_source_ = -1;
  fan_triangles(pi, a, n, fc, ambiguous_z, cp);
}

// How far a point that plane `cp.plane` (w, near, far or a guard plane |x|, |y| <= guard w) cut on
// one input edge (a, b) may slide along it, per coordinate, where a device's clip positions err by
// the inputs' half-widths hw: its t = d_a / (d_a - d_b) errs by at most (e_a + e_b) / (g - e_a -
// e_b), g = |d_a - d_b|, e the plane distance's error at each end, and the point by that times
// (|P_b - P_a| + hw_a + hw_b). False where the point is not on one input edge (cut again by a
// second plane: ClipError::t bounds those).
bool edge_slide(const exact::ClippedPoint& cp, const std::array<std::array<double, 4>, 3>& P,
                const std::array<const VertexIn*, 3>& v, double guard, std::array<double, 4>& slide) {
  const ClipPlaneCoefficients kCoef = clip_plane_coefficients(guard);
  if (cp.plane < 0 || cp.plane > 6) return false;
  int a = -1, b = -1, nonzero = 0;
  for (int j = 0; j < 3; ++j)
    if (!(cp.lambda[std::size_t(j)].lo == 0 && cp.lambda[std::size_t(j)].hi == 0)) (a < 0 ? a : b) = j, ++nonzero;
  if (nonzero != 2) return false;
  double da = 0, db = 0, ea = 0, eb = 0;
  for (int k = 0; k < 4; ++k) {
    const double c = kCoef[cp.plane][k];
    da += c * P[std::size_t(a)][std::size_t(k)], db += c * P[std::size_t(b)][std::size_t(k)];
    ea += std::abs(c) * v[std::size_t(a)]->pos[std::size_t(k)].width() / 2;
    eb += std::abs(c) * v[std::size_t(b)]->pos[std::size_t(k)].width() / 2;
  }
  const double g = std::abs(da - db), e = (ea + eb) * (1 + 0x1p-40) + 0x1p-50 * (std::abs(da) + std::abs(db));
  const double dt = g > 2 * e ? e / (g - e) * (1 + 0x1p-40) : INFINITY;
  for (std::size_t k = 0; k < 4; ++k) {
    const double reach = std::abs(P[std::size_t(b)][k] - P[std::size_t(a)][k]) + v[std::size_t(a)]->pos[k].width() / 2 +
                         v[std::size_t(b)]->pos[k].width() / 2;
    slide[k] = dt > 0 && reach > 0 ? dt * reach : 0;
  }
  return true;
}

// How far a point cut by two planes may move. It lies where the first plane's cut line (the
// segment between the first plane's crossings c_a, c_b of two input edges) meets the second
// plane, whatever order a device clips in: a cut of that segment. Each crossing carries its ends'
// half-widths and its own slide (as edge_slide's); the second cut's t errs by (e_a + e_b) / (g -
// e_a - e_b) on the segment (g = |d2(c_a) - d2(c_b)|, e the second plane distance's error at each
// crossing), and the point by that times the segment's reach plus the crossings' errors. The first
// plane is the one other than cp.plane the exact point lies on. False where none or several do,
// or the first plane does not cross two edges.
bool twice_cut_slide(const exact::ClippedPoint& cp, const std::array<std::array<double, 4>, 3>& P,
                     const std::array<const VertexIn*, 3>& v, double guard, std::array<double, 4>& slide) {
  const ClipPlaneCoefficients kCoef = clip_plane_coefficients(guard);
  if (cp.plane < 0 || cp.plane > 6) return false;
  const auto dist = [&](int pl, const std::array<double, 4>& q) {
    double d = pl == 0 ? -exact::kClipMinW : 0;
    for (std::size_t k = 0; k < 4; ++k) d += kCoef[pl][k] * q[k];
    return d;
  };
  const auto err = [&](int pl, const std::array<double, 4>& hw) {
    double e = 0;
    for (std::size_t k = 0; k < 4; ++k) e += std::abs(kCoef[pl][k]) * hw[k];
    return e;
  };
  std::array<double, 4> c{};
  double scale = 0;
  for (std::size_t k = 0; k < 4; ++k) c[k] = cp.pos[k].mid(), scale += std::abs(c[k]);
  int first = -1;
  for (int pl = 0; pl < 7; ++pl)
    if (pl != cp.plane && std::abs(dist(pl, c)) <= 0x1p-30 * (scale + 1)) {
      if (first >= 0) return false;
      first = pl;
    }
  if (first < 0) return false;
  // The first plane's crossings of the input edges, each with its error half-widths.
  std::array<std::array<double, 4>, 2> x{}, xe{};
  int found = 0;
  for (std::size_t a = 0; a < 3 && found <= 2; ++a) {
    const std::size_t b = (a + 1) % 3;
    const double da = dist(first, P[a]), db = dist(first, P[b]);
    if (!((da < 0 && db > 0) || (da > 0 && db < 0))) continue;
    if (found == 2) return false;
    std::array<double, 4> hwa{}, hwb{};
    for (std::size_t k = 0; k < 4; ++k) hwa[k] = v[a]->pos[k].width() / 2, hwb[k] = v[b]->pos[k].width() / 2;
    const double e = (err(first, hwa) + err(first, hwb)) * (1 + 0x1p-40) + 0x1p-50 * (std::abs(da) + std::abs(db));
    const double g = std::abs(da - db);
    if (!(g > 2 * e)) return false;
    const double t = da / (da - db), dt = e / (g - e) * (1 + 0x1p-40);
    for (std::size_t k = 0; k < 4; ++k) {
      const double reach = std::abs(P[b][k] - P[a][k]);
      x[std::size_t(found)][k] = P[a][k] + t * (P[b][k] - P[a][k]);
      xe[std::size_t(found)][k] = (std::max(hwa[k], hwb[k]) + dt * (reach + hwa[k] + hwb[k])) * (1 + 0x1p-40) +
                                  0x1p-50 * (std::abs(P[a][k]) + std::abs(P[b][k]));
    }
    ++found;
  }
  if (found != 2) return false;
  // The second plane's cut of the segment between them.
  const double d0 = dist(cp.plane, x[0]), d1 = dist(cp.plane, x[1]);
  const double e =
      (err(cp.plane, xe[0]) + err(cp.plane, xe[1])) * (1 + 0x1p-40) + 0x1p-50 * (std::abs(d0) + std::abs(d1));
  const double g = std::abs(d0 - d1);
  if (!(g > 2 * e)) return false;
  const double dt = e / (g - e) * (1 + 0x1p-40);
  for (std::size_t k = 0; k < 4; ++k)
    slide[k] =
        (std::max(xe[0][k], xe[1][k]) + dt * (std::abs(x[1][k] - x[0][k]) + xe[0][k] + xe[1][k])) * (1 + 0x1p-40);
  return true;
}

// A vertex that clipping created: its position with the device's error and its attributes, linear
// in clip space (perspective-correct) or, noperspective, in screen space (weights lambda_j w_j / w).
void DrawSetup::clipped_vertex(const std::array<const VertexIn*, 3>& src, const exact::ClippedPoint& cp,
                               const ClipError& ce, VertexIn& v) const {
  v.exact_centre = false;
  v.guard_vertex = cp.plane == 0 || cp.plane >= 3;
  const bool near_z = is_point(cp.pos[2]) && cp.pos[2].lo == 0;
  // The device's t errs: the cut point slides along its edge (a wide input box on an edge nearly
  // parallel to the plane moves it far). On one input edge by edge_slide, cut by two planes by
  // twice_cut_slide, else by ClipError::t times the triangle's extent.
  std::array<double, 4> slide{};
  const bool on_edge =
      ce.t > 0 && (edge_slide(cp, P_, src, cut_guard_, slide) || twice_cut_slide(cp, P_, src, cut_guard_, slide));
  for (int k = 0; k < 4; ++k) {
    double mag = 0, extent = 0;
    for (int j = 0; j < 3; ++j) {
      mag += std::abs(P_[j][k]);
      extent = std::max(extent, std::abs(P_[j][k] - P_[(j + 1) % 3][k]));
    }
    if (!on_edge) slide[std::size_t(k)] = ce.t > 0 && extent > 0 ? ce.t * extent : 0;
    // On the near plane the device sets z = 0 exactly (the plane's own coordinate).
    v.pos[k] = (k == 2 && near_z) ? Iv(0) : widen(cp.pos[k], ce.weight * mag + ce.input[k] + slide[std::size_t(k)]);
  }
  // A vertex behind the eye has no framebuffer position: "linear in framebuffer space"
  // (docs/spec-rules.md §1, Clipping Shader Outputs) is undefined for it, so a noperspective
  // output of the cut is only known to be some convex combination of the three.
  const bool behind = P_[0][3] <= 0 || P_[1][3] <= 0 || P_[2][3] <= 0;
  std::array<Iv, 3> wgt = cp.lambda;
  if (noperspective_ && !behind) {
    const Iv wsum = cp.lambda[0] * Iv(P_[0][3]) + cp.lambda[1] * Iv(P_[1][3]) + cp.lambda[2] * Iv(P_[2][3]);
    for (int j = 0; j < 3; ++j) wgt[j] = cp.lambda[j] * Iv(P_[j][3]) / wsum;
  }
  const auto attribute = [&](const std::array<Iv, 3>& vals) {
    return noperspective_ && behind ? hull(hull(vals[0], vals[1]), vals[2]) : clipped_attribute(vals, wgt, ce);
  };
  for (int c = 0; c < 4; ++c) v.color[c] = attribute({src[0]->color[c], src[1]->color[c], src[2]->color[c]});
  // The lighting varyings and the texture input follow the same rules (only the slots the draw
  // uses: geometry.hpp).
  const std::size_t c0 = world_extra_ ? 0 : kTexSlot;
  const std::size_t c1 = bump_extra_ ? kExtraSlots : tex_extra_ ? kTangentSlot : kLitSlots;
  for (std::size_t c = c0; c < c1; ++c) v.extra[c] = attribute({src[0]->extra[c], src[1]->extra[c], src[2]->extra[c]});
  std::uint64_t h = 0xc11;
  for (int k = 0; k < 4; ++k) h = mix(mix(h, bits_of(cp.pos[k].lo)), bits_of(cp.pos[k].hi));
  for (int j = 0; j < 3; ++j) h = mix(h, src[j]->key);
  v.key = h;
}

// The polygon's screen vertices (an input vertex's computed once per draw); false when one is out
// of the modelled range. A clipped vertex on the far plane has z_f = 1 exactly, as a device's.
bool DrawSetup::screen_polygon(const Assembled& a, const std::array<exact::ClippedPoint, exact::kMaxClipVertices>& cp,
                               int n, const std::array<bool, exact::kMaxClipVertices>& on_far) {
  for (int i = 0; i < n; ++i) {
    bool ok;
    if (cp[i].original >= 0) {
      const std::uint32_t vi = a.v[std::size_t(cp[i].original)];
      if (screen_state_[vi] == 0) screen_state_[vi] = to_screen(vin_[vi], f_.vpi, p_, st_, screen_[vi]) ? 1 : 2;
      ok = screen_state_[vi] == 1;
      if (ok) sv_[i] = screen_[vi];
    } else {
      ok = to_screen(pin_[i], f_.vpi, p_, st_, sv_[i]);
    }
    if (!ok) return false;
    if (on_far[i]) sv_[i].z = widen(f_.vpi.sz + f_.vpi.oz, p_.window_rel_error + p_.window_abs_error);
  }
  return true;
}

// Facing from the polygon's area over every candidate. Degenerate for every candidate: filled, it
// covers nothing; in polygon mode line / point its edges / vertices are still drawn (the mode
// applies after culling, and "any triangle which is not front-facing is back-facing, including
// zero-area triangles": VkFrontFace).
Facing DrawSetup::facing(int n) const {
  I128 amin = 0, amax = 0;
  for (int k = 1; k + 1 < n; ++k) {
    I128 mn, mx;
    area_range(sv_[0], sv_[k], sv_[k + 1], mn, mx);
    amin += mn, amax += mx;
  }
  const bool ccw = d_.state.front_face == scene::FrontFace::ccw;
  Facing fc;
  fc.degenerate = amin == 0 && amax == 0;
  if (amax > 0) fc.faces |= ccw ? 1 : 2;  // a > 0: counter-clockwise on screen
  if (amin < 0) fc.faces |= ccw ? 2 : 1;
  if (amin <= 0 && amax >= 0 && !fill_) fc.faces |= 2;  // a zero-area candidate: back-facing
  if (P_[0][3] <= 0 || P_[1][3] <= 0 || P_[2][3] <= 0) fc.faces |= unclipped_faces(P_, f_.vp, ccw);
  const scene::CullMode cull = d_.state.cull;
  std::uint8_t culled = 0;
  if (cull == scene::CullMode::front || cull == scene::CullMode::front_and_back) culled |= 1;
  if (cull == scene::CullMode::back || cull == scene::CullMode::front_and_back) culled |= 2;
  fc.live = std::uint8_t(fc.faces & ~culled);
  fc.may_vanish = amin <= 0 && amax >= 0;
  fc.cap_may = (fc.faces & culled) != 0 || fc.may_vanish;
  return fc;
}

// Polygon mode line / point: the polygon's edges or vertices as line / point prims. MUST only for
// an unclipped polygon (`exact_ends`: every vertex surely inside the view volume, so both
// clippings keep it whole and its edges / vertices are the input's), not culled for any candidate,
// no zero-area candidate, and not near a z plane.
void DrawSetup::polygon_mode_prims(int pi, const Assembled& a, int pass, int n, const Facing& fc, bool exact_ends) {
  const bool as_lines = d_.state.polygon_mode == scene::PolygonMode::line;
  for (int i = 0; i < n; ++i) {
    Prim l;
    l.kind = as_lines ? PrimKind::line : PrimKind::point;
    l.draw = di_, l.prim = pi, l.piece = pass * exact::kMaxClipVertices + i;
    l.src = a.v, l.provoking = a.provoking;
    l.v[0] = sv_[i];
    l.v[1] = as_lines ? sv_[(i + 1) % n] : sv_[i];
    for (int c = 0; c < 4; ++c) {
      const Iv h = hull(l.v[0].color[c], l.v[1].color[c]);
      l.v[0].color[c] = h, l.v[1].color[c] = h;
    }
    l.flat_color = vin_[a.provoking].color;
    l.faces = fc.live;
    if (as_lines) {
      set_line_width(l, d_.state.line_width);
      if (p_.defect_wide_line_winding_facing && l.extent >= 2) l.faces = wide_line_winding_faces(l);
    } else
      set_point_size(l, d_.state.point_size);
    if (exact_ends) {
      l.line_exact_ends = as_lines;
      if (!fc.cap_may) l.must_box = g_.rect_must;
    }
    l.bbox = line_bbox(l);
    l.depth_bias = Iv(0);
    if (d_.state.depth && d_.state.depth->bias) l.depth_bias = Iv::entire();  // see envelope
    g_.prims.push_back(l);
  }
}

// Snapping may make a clipped polygon non-convex; then triangulations differ in what they cover,
// and a device's fan may start at any vertex (the reference starts at its own first vertex; seed
// 22137). Convex for every candidate: every consecutive triple turns the same way (or is
// degenerate).
bool DrawSetup::convex(int n) const {
  if (n <= 3) return true;
  bool pos = false, neg = false;
  for (int i = 0; i < n; ++i) {
    I128 mn, mx;
    area_range(sv_[(i + n - 1) % n], sv_[i], sv_[(i + 1) % n], mn, mx);
    if (mn == 0 && mx == 0) continue;
    if (mn > 0)
      pos = true;
    else if (mx < 0)
      neg = true;
    else
      return false;
  }
  return !(pos && neg);
}

// The filled polygon as fan triangles: one fan when convex for every candidate, else every fan as
// a MAY envelope and none MUST.
void DrawSetup::fan_triangles(int pi, const Assembled& a, int n, const Facing& fc, bool ambiguous_z,
                              const std::array<exact::ClippedPoint, exact::kMaxClipVertices>& cp) {
  const bool is_convex = convex(n);
  const int fans = is_convex ? 1 : n;
  bool guard_cut = false, cut = false;
  for (int i = 0; i < n; ++i) {
    guard_cut = guard_cut || cp[i].plane == 0 || cp[i].plane >= 3;
    cut = cut || cp[i].original < 0;
  }
  const double zmax = zmax_unclipped(a);
  // Once a polygon: whether its pieces take the primitive's own perspective-correct values, and
  // where any device's sample point lies then (cut_polygon_shift). Every vertex a clip makes lies
  // on the primitive, so a piece interpolated as a triangle of such vertices interpolates the
  // primitive itself: cut by the guard band or the w plane, where devices make other vertices, a
  // triangulated polygon (polygon_values); cut by the near and far planes only, where every
  // device makes these vertices, a triangle (the spec's triangle rule), or a triangulated
  // polygon. A cut vertex's position, 1/w and values slide together along its edge where a
  // device's t errs, so the piece's own vertex intervals (each slid on its own) are far wider
  // than the primitive's value (goldens/demos/pipeline-perspective's near-cut ground).
  const bool triangulated = p_.clipped_polygons == ClippedPolygonValues::triangulated;
  const bool cut_values = cut && !noperspective_ && (guard_cut ? n > 3 && triangulated : n == 3 || triangulated);
  const double cut_shift = cut_values ? cut_polygon_shift(a) : INFINITY;
  const bool take_cut_values = cut_values && cut_shift < kMaxCutPolygonShiftPixels;
  int piece = 0;
  for (int f = 0; f < fans; ++f)
    for (int k = 1; k + 1 < n; ++k) {
      const ScreenVertex& f0 = sv_[f];
      const ScreenVertex& f1 = sv_[(f + k) % n];
      const ScreenVertex& f2 = sv_[(f + k + 1) % n];
      I128 mn, mx;
      area_range(f0, f1, f2, mn, mx);
      if (mn == 0 && mx == 0) continue;
      Prim t = make_triangle({f0, f1, f2}, p_.subpixel_bits);
      t.draw = di_, t.prim = pi, t.piece = piece++;
      t.must_box = g_.rect_must;
      if (p_.border_clip_snap) border_slack(t);
      t.src = a.v, t.provoking = a.provoking;
      t.faces = fc.live;
      t.flat_color = vin_[a.provoking].color;
      t.cap_may = fc.cap_may || !is_convex || ambiguous_z;
      t.cap_cull_only = t.cap_may && !fc.may_vanish && is_convex && !ambiguous_z;
      t.guard_cut = guard_cut;
      t.zmax_unclipped = zmax;
      if (n > 3) polygon_values(t, n, guard_cut, cut_shift);
      if (take_cut_values) {
        t.cut_index = cut_source(a), t.cut_shift = cut_shift;
        if (t.guard_cut) {
          const DrawGeometry::CutSource& c = g_.cut_sources[std::size_t(t.cut_index)];
          t.poly_color_err = c.color_err, t.poly_extra_err = c.extra_err;
        }
      }
      if (clip_slack_ > 0) view_volume_clip(t);
      g_.prims.push_back(t);
    }
}

// What a piece of a clipped polygon of n > 3 vertices may take as values (primsrast.adoc §Basic
// Polygon Rasterization): the spec allows any convex combination of the polygon's vertex values,
// so the hull of them (poly_z, poly_color, poly_extra). A device that draws the polygon as
// triangles of its vertices (PrecisionProfile::clipped_polygons, `triangulated`) interpolates
// the primitive's own plane in every triangulation, since every vertex the clip makes lies on it
// (vertexpostproc.adoc §Clipping Shader Outputs): its value at a pixel is the plane's at a point
// within poly_shift (pixels) of it, off by at most one vertex's error. So the piece keeps its own
// interpolation, widened by the widest vertex error (poly_*_err) and by the gradient times
// poly_shift, within the hull (envelope.cpp, polygon_value).
// - Cut only by the near and far planes, every device makes the same vertices: poly_shift is the
//   widest vertex latitude, poly_*_err the widest vertex interval.
// - Cut by the guard band or the w plane, a device with another band makes other vertices, far
//   off: perspective-correct values only, with cut_polygon_shift's bound (`cut_shift`) and the
//   error of any device's cut vertex (the cut source's, set by fan_triangles); depth and
//   noperspective values (linear on the screen, where a far vertex's error is not damped) keep
//   the hull.
void DrawSetup::polygon_values(Prim& t, int n, bool guard_cut, double cut_shift) const {
  t.polygon = true;
  t.poly_z = sv_[0].z;
  t.poly_color = sv_[0].color;
  t.poly_extra = sv_[0].extra;
  for (int i = 1; i < n; ++i) {
    for (std::size_t c = 0; c < kExtraSlots; ++c) t.poly_extra[c] = hull(t.poly_extra[c], sv_[i].extra[c]);
    t.poly_z = hull(t.poly_z, sv_[i].z);
    for (int c = 0; c < 4; ++c) t.poly_color[c] = hull(t.poly_color[c], sv_[i].color[c]);
  }
  if (p_.clipped_polygons != ClippedPolygonValues::triangulated) return;
  if (guard_cut) {
    if (noperspective_ || !(cut_shift < kMaxCutPolygonShiftPixels)) return;
    t.poly_shift = cut_shift;
  }
  t.triangulated = true;
  const double unit = std::ldexp(1.0, -p_.subpixel_bits);
  for (int i = 0; i < n; ++i) {
    const ScreenVertex& v = sv_[i];
    const double lx = std::max(double(v.xhi) * unit, v.wx.hi) - std::min(double(v.xlo) * unit, v.wx.lo);
    const double ly = std::max(double(v.yhi) * unit, v.wy.hi) - std::min(double(v.ylo) * unit, v.wy.lo);
    if (!guard_cut) t.poly_shift = std::max({t.poly_shift, lx, ly});
    t.poly_z_err = std::max(t.poly_z_err, v.z.width());
    for (int c = 0; c < 4; ++c) t.poly_color_err[c] = std::max(t.poly_color_err[c], v.color[c].width());
    for (std::size_t c = 0; c < kExtraSlots; ++c)
      t.poly_extra_err[c] = std::max(t.poly_extra_err[c], v.extra[c].width());
  }
  // Cut by the guard band or the w plane, any device's cut vertex errs by its cut source's error
  // instead (fan_triangles takes it from DrawGeometry::CutSource).
}

// How far a device's cut vertex's value lies off the primitive's value at its point: the
// original values combined with the same t as its position (vertexpostproc.adoc §Clipping Shader
// Outputs: c = t c1 + (1 - t) c2 with the t of the cut), so a t that errs moves the vertex along
// the primitive and leaves its value the primitive's there (cut_polygon_shift holds the move);
// each stage's rounding (kClipStages of kViewVolumeClipOps operations) on top of the inputs' own
// error, and the value's storage as a float (clipped varyings are floats: the reference's
// clip.cpp computes in double and stores them so; clipped_attribute), is all its value errs by.
template <class ValueOf>
double DrawSetup::cut_vertex_value_error(const Assembled& a, ValueOf value_of) const {
  const double ops = kClipStages * kViewVolumeClipOps * p_.float_op_error;
  double sum = 0, width = 0, mag = 0;
  for (int j = 0; j < 3; ++j) {
    const Iv f = value_of(vin_[a.v[std::size_t(j)]]);
    sum += f.mag(), width = std::max(width, f.width()), mag = std::max(mag, f.mag());
  }
  return width + ops * sum + 0x1p-23 * mag;
}

// The current polygon's original vertices' edge functions and values in DrawGeometry::cut_sources,
// added once.
std::int32_t DrawSetup::cut_source(const Assembled& a) {
  if (cut_source_ >= 0) return cut_source_;
  DrawGeometry::CutSource c;
  for (std::size_t j = 0; j < 3; ++j) {
    const VertexIn& v = vin_[a.v[j]];
    c.color[j] = v.color, c.extra[j] = v.extra;
    const auto& p = vin_[a.v[(j + 1) % 3]].pos;
    const auto& q = vin_[a.v[(j + 2) % 3]].pos;
    c.edge[j] = {p[1] * q[3] - p[3] * q[1], p[3] * q[0] - p[0] * q[3], p[0] * q[1] - p[1] * q[0]};
    c.centre[j] = {v.pos[0].mid(), v.pos[1].mid(), v.pos[3].mid()};
  }
  for (std::size_t k = 0; k < 4; ++k)
    c.color_err[k] = cut_vertex_value_error(a, [&](const VertexIn& v) { return v.color[k]; });
  for (std::size_t k = 0; k < kExtraSlots; ++k)
    c.extra_err[k] = cut_vertex_value_error(a, [&](const VertexIn& v) { return v.extra[k]; });
  g_.cut_sources.push_back(c);
  return cut_source_ = std::int32_t(g_.cut_sources.size() - 1);
}

// How far (pixels, the larger axis) from a sample P the point lies whose primitive value a device
// returns at P for a clipped polygon, perspective-correct, drawn as triangles of any vertices of
// its own (any band, any plane, any triangulation); INFINITY where not bounded. Every device vertex lies on the
// primitive's clip-space triangle (clipping only cuts it), and perspective-correct interpolation is linear
// interpolation in clip space (primsrast.adoc §Basic Polygon Rasterization), so in exact arithmetic the value at P is
// the primitive's own, whichever vertices were made. With errors: device vertex i lies D_i off its exact point in clip
// space (each clipping stage's operations and the inputs' error, the viewport transform's relative error taken back
// into clip space: eps (|x| + |o / s| w)) and sigma off its snapped screen position (snapping, the transform's absolute
// error). The homogeneous point the device interpolates to projects to P and lies within a convex combination of the
// D_i of the primitive; its snapping terms weigh in by the screen barycentrics. So the device's point is within max
// sigma + |s_a| (D_a + |P_ndc a| D_w) / w_lo of P on axis a, where w_lo bounds its w at P from below
// (cut_polygon_least_w, less twice D_w) and |P_ndc| that of a pixel centre the draw may cover. |x_j| <= sum of the
// original |x|: a point of the triangle is a convex combination of its vertices.
double DrawSetup::cut_polygon_shift(const Assembled& a) const {
  double mag[4] = {};
  for (int j = 0; j < 3; ++j)
    for (int k = 0; k < 4; ++k) mag[k] += vin_[a.v[std::size_t(j)]].pos[std::size_t(k)].mag();
  const double ops = kClipStages * kViewVolumeClipOps * p_.float_op_error;
  const double rel = p_.window_rel_error + p_.coverage_rel_error;
  const ViewportIv& vp = f_.vpi;
  const double D_w = ops * mag[3] + ce_.input[3] + rel * mag[3];
  const double w_lo = cut_polygon_least_w(a) - 2 * D_w;
  if (!(w_lo > 0)) return INFINITY;
  const double snap = (p_.snap == SnapRounding::nearest_even ? 0.5 : 1) * std::ldexp(1.0, -p_.subpixel_bits);
  const double sigma = snap + p_.window_abs_error;
  const PixelBox& r = g_.rect_may;
  const Iv cx(double(r.x0) + 0.5, double(r.x1) - 0.5), cy(double(r.y0) + 0.5, double(r.y1) - 0.5);
  const double ndc[2] = {((cx - vp.ox) / vp.sx).mag(), ((cy - vp.oy) / vp.sy).mag()};
  const Iv scale[2] = {vp.sx, vp.sy}, offset[2] = {vp.ox, vp.oy};
  double shift = 0;
  for (int k = 0; k < 2; ++k) {
    const double back = rel * (mag[k] + (offset[k] / scale[k]).mag() * mag[3]);
    const double D = ops * mag[k] + ce_.input[std::size_t(k)] + back;
    shift = std::max(shift, sigma + scale[k].mag() * (D + ndc[k] * D_w) / w_lo);
  }
  shift *= 1 + 0x1p-20;
  return std::isfinite(shift) ? shift : INFINITY;
}

// The least w any device's polygon of the primitive may have at a sample it covers, less its
// rounding (a lower bound): with the near and far planes on, every device keeps only the part
// with 0 <= z <= w, whose least w lies at a vertex of that part (w is linear on the triangle);
// with them off (depth clamp), the least w of the triangle's vertices, which must all be > 0 (a
// vertex behind the eye lets a device cut at a w of its own choosing). 0 where not bounded.
double DrawSetup::cut_polygon_least_w(const Assembled& a) const {
  double scale = 0;
  for (int j = 0; j < 3; ++j)
    for (int k = 0; k < 4; ++k) scale = std::max(scale, std::abs(P_[std::size_t(j)][std::size_t(k)]));
  if (!(planes_.near && planes_.far)) {
    double w = INFINITY;
    for (int j = 0; j < 3; ++j) w = std::min(w, vin_[a.v[std::size_t(j)]].pos[3].lo);
    return w > 0 ? w * (1 - 0x1p-40) : 0;
  }
  // Sutherland-Hodgman in double against z >= 0 and w - z >= 0, the cut points' w to 2^-50 of
  // the triangle's scale.
  std::array<std::array<double, 4>, 9> poly{}, next{};
  std::size_t n = 3;
  for (std::size_t j = 0; j < 3; ++j) poly[j] = P_[j];
  for (int plane = 0; plane < 2 && n > 0; ++plane) {
    const auto d = [&](const std::array<double, 4>& q) { return plane == 0 ? q[2] : q[3] - q[2]; };
    std::size_t m = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const auto& u = poly[i];
      const auto& v = poly[(i + 1) % n];
      const double du = d(u), dv = d(v);
      if (du >= 0) next[m++] = u;
      if ((du < 0) != (dv < 0)) {
        const double t = du / (du - dv);
        for (int k = 0; k < 4; ++k)
          next[m][std::size_t(k)] = u[std::size_t(k)] + t * (v[std::size_t(k)] - u[std::size_t(k)]);
        ++m;
      }
    }
    n = m, poly = next;
  }
  if (n == 0 || !(ce_.t < INFINITY)) return 0;
  double w = INFINITY;
  for (std::size_t i = 0; i < n; ++i) w = std::min(w, poly[i][3]);
  // A device's cut on the near or far plane takes its t from its own clip positions (ClipError::t):
  // its point lies that far along the edge, whose w spans at most the vertices' spread.
  const double w_spread = std::max({P_[0][3], P_[1][3], P_[2][3]}) - std::min({P_[0][3], P_[1][3], P_[2][3]});
  w = w * (1 - 0x1p-40) - 0x1p-50 * scale - ce_.t * w_spread;
  return w > 0 ? w : 0;
}

// An edge with an end that may lie outside the viewport may be cut at its border by a device and
// the cut snapped (both ends' snapping offsets: one subpixel an axis when rounding to nearest, two
// when either neighbour may be taken), and the cut's own float error added (clip_slack_,
// view_volume_clip): the allowance exceeds the snapping offset itself (below 1/2 subpixel
// rounding to nearest, 1 either way) by 1/2 subpixel, so a clip error below that is inside it.
void DrawSetup::border_slack(Prim& t) const {
  const int snap = p_.snap == SnapRounding::nearest_even ? 1 : 2;
  const bool moved = clip_slack_ >= 0.5 && clip_slack_ + 2 < kMaxEdgeSlackSubpixels;  // beyond: wild
  const auto slack = std::uint16_t(snap + (moved ? std::ceil(clip_slack_) : 0));
  const double S = f_.subpixels;
  const auto outside = [&](const ScreenVertex& v) {
    return double(v.xlo) <= f_.vx0 * S || double(v.xhi) >= f_.vx1 * S || double(v.ylo) <= f_.vy0 * S ||
           double(v.yhi) >= f_.vy1 * S;
  };
  for (int k = 0; k < 3; ++k)
    if (outside(t.v[std::size_t((k + 1) % 3)]) || outside(t.v[std::size_t((k + 2) % 3)]))
      t.edge_slack[std::size_t(k)] = slack;
}

// A device may clip a filled polygon at the view volume's own x / y planes, or at any band of its
// own, and compute the new vertex in float as a + t (b - a) from either end
// (vertexpostproc.adoc §Primitive Clipping; each operation within about 1 part in 10^5,
// fundamentals.adoc §Floating-Point Computation): from a vertex far outside, the cancellation
// moves the new vertex by up to e_k = kViewVolumeClipOps float_op_error sum_j |P_j[k]| + input_k
// in clip coordinate k: t = d_o / (d_o - d_n) errs by four operations' error relative, and
// t (n - o), its operands and the sum by one each, on terms below |o| + |n| (|t| <= 1; the
// same for (1 - t) o + t n); input_k: the inputs' own error (ClipError). Seen in the window, a vertex on the
// plane |x| = G w' moves by sx (e_x + G e_w) / w'; the edge from it to a vertex inside the view
// volume then lies within sx (e_x + 2 e_w) / w' of ours where it crosses the viewport (for G = 1
// at the crossing itself; for a wider band the displacement shrinks with the distance by more
// than G grows), and so does the device's edge along the viewport's border. w' >= the least w
// of the polygon's vertices with w > 0 (the cut lies between two of them). In subpixels, the
// larger axis's; 0 where no vertex may lie outside an x / y plane of the view volume.
double DrawSetup::view_volume_clip_slack(const Assembled& a, const ClipError& ce, int n) const {
  const double S = f_.subpixels;
  bool outside = false;  // some vertex may lie beyond an x / y plane (on it: t is 0 or 1 exactly)
  for (int j = 0; j < 3 && !outside; ++j) {
    const auto& q = vin_[a.v[std::size_t(j)]].pos;
    outside = q[0].hi > q[3].lo || -q[0].lo > q[3].lo || q[1].hi > q[3].lo || -q[1].lo > q[3].lo;
  }
  if (!outside) return 0;
  double wmin = INFINITY;
  for (int j = 0; j < 3; ++j)
    if (P_[j][3] > 0) wmin = std::min(wmin, P_[j][3]);
  for (int i = 0; i < n; ++i) wmin = std::min(wmin, 1 / sv_[std::size_t(i)].inv_w.hi);
  double e[4];
  for (int k = 0; k < 4; ++k) {
    double mag = 0;
    for (int j = 0; j < 3; ++j) mag += std::abs(P_[j][k]);
    e[k] = kViewVolumeClipOps * p_.float_op_error * mag + ce.input[k];
  }
  const double dx = f_.vpi.sx.mag() * (e[0] + 2 * e[3]) / wmin, dy = f_.vpi.sy.mag() * (e[1] + 2 * e[3]) / wmin;
  const double slack = std::max(dx, dy) * S * (1 + 0x1p-20);
  return std::isfinite(slack) ? slack : INFINITY;
}

// A piece of a polygon a device may clip at the view volume in float (clip_slack_, subpixels):
// - its edges with an end that may lie outside the viewport move by the slack (border_slack), so
//   its pixels may lie that far beyond the candidates' box;
// - the device's edge along the viewport's border may lie inside it by the slack and the snapping
//   (2 subpixels): centres that near the border are never MUST;
// - the device interpolates from its moved vertex: the attributes' gradient times the slack
//   (Prim::clip_shift) joins their budgets;
// - beyond kMaxEdgeSlackSubpixels the piece is wild (MAY everywhere).
void DrawSetup::view_volume_clip(Prim& t) const {
  const double S = f_.subpixels;
  if (!(clip_slack_ + 2 < kMaxEdgeSlackSubpixels)) {
    t.wild = true, t.cap_may = true, t.stable = false, t.bbox = g_.point_rect;  // as DrawSetup::wild
    return;
  }
  if (clip_slack_ >= 0.5) {
    const auto grow = std::int32_t(std::ceil(clip_slack_ / S)) + 1;
    t.bbox = PixelBox{t.bbox.x0 - grow, t.bbox.y0 - grow, t.bbox.x1 + grow, t.bbox.y1 + grow}.meet(g_.point_rect);
  }
  const double d = (clip_slack_ + 2) / S * (1 + 0x1p-20);  // pixels
  const PixelBox inner{clamp_px(std::ceil(f_.vx0 + d - 0.5)), clamp_px(std::ceil(f_.vy0 + d - 0.5)),
                       clamp_px(std::floor(f_.vx1 - d - 0.5) + 1), clamp_px(std::floor(f_.vy1 - d - 0.5) + 1)};
  t.must_box = t.must_box.meet(inner);
  t.clip_shift = clip_slack_ / S;
}

// The largest |z_f| any device's polygon may have: with the near and far planes on, its vertices
// have z_f in [0, 1]; without (depth clamp), a cut lies between ours and the original vertex
// (w > 0), or anywhere on the ray towards w = 0 (w <= 0: unbounded; seed near_crossing-19532).
double DrawSetup::zmax_unclipped(const Assembled& a) const {
  if (planes_.near && planes_.far) return 1;
  double zmax = 0;
  for (int j = 0; j < 3; ++j) {
    const Iv zf = vin_[a.v[j]].pos[2] / vin_[a.v[j]].pos[3];
    const bool bounded = P_[j][3] > 0 && zf.finite();
    zmax = std::max(zmax, bounded ? zf.mag() * (1 + 0x1p-20) : INFINITY);
  }
  return zmax;
}

}  // namespace

std::vector<DrawGeometry> build_geometry(const scene::Scene& s, const PrecisionProfile& p, CoverageStats& st) {
  const SceneFrame frame = scene_frame(s, p);
  std::vector<DrawGeometry> out;
  out.reserve(s.draws.size());
  for (std::size_t di = 0; di < s.draws.size(); ++di) out.push_back(DrawSetup(s, frame, di, p, st).build());
  return out;
}

}  // namespace rasterproof::oracles
