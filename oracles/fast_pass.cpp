// The fast pass (envelope.hpp, SceneOracle::fast_band; docs/oracles.md "Speed"): for a band of
// rows, in primitive order like a renderer, one admissible history per pixel where every
// fragment is a MUST of a fast-class triangle and every test is decided; the set-up of its
// per-triangle constants (fast_pass.hpp), the per-pixel step (fast_apply; Phong-lit triangles:
// fast_phong_color; the blend and conversion every mode shares: fast_write; Phong-lit and
// textured fragments as the instance's own codes where they hold the judge's hint:
// fast_phong_point, fast_tex_point, fast_instance_codes), the block kernel
// (fast_kernel.inc, compiled for the baseline and AVX2), and the pending-MAY fragments a pixel
// may end with (resolve_pending, may_alternative, fast_histories).
#include "oracles/fast_pass.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
// The AVX2 kernel: GCC on x86-64 (its target pragma; other compilers build the baseline alone).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define RP_WIDE_KERNEL 1
#include <immintrin.h>
#else
#define RP_WIDE_KERNEL 0
#endif

#include "oracles/interval_fragment_ops.hpp"
#include "oracles/lighting_point.hpp"

namespace rasterproof::oracles {

namespace {
constexpr int kTile = kEnvelopeTile;  // band height, pixels
}  // namespace

// The fast pass's constants (envelope.hpp, fast_band). The box-centre instance (vertices at
// their snapped boxes' centres, vertex values at their intervals' midpoints) is one of the
// instances every interval of evaluate() contains: barycentrics() evaluates the edge functions
// there and widens them, and the colour and depth planes are interval expressions of the same
// vertex values. Its values are computed in doubles with a rounding bound (slop) that the fast
// pass takes off the error budget, so its intervals stay inside evaluate()'s. The bounds are
// deliberately generous (2^-47 relative, about 64 double ULP, against at most a few ULP of
// rounding in these few operations); a triangle whose bound is not tiny stays out of the class.
namespace {

constexpr double kRel = 0x1p-47, kTiny = 0x1p-30;

// The colour mode of a triangle in the fast class (FastSetup::mode), 0 for one outside it: a
// triangle followed as drawn (a piece of a clipped polygon follows its own interpolation, inside
// evaluate()'s hull of the polygon's values; a triangle capped only for culling is followed as
// drawn: cap_cull_only), without a stencil test, unlit, Gouraud, flat or Phong lit, or textured
// (replace); an alpha test only on the colour modes 1, 2 and 3 (fast_apply decides it).
// A piece that takes its primitive's own values (Prim::cut_index, SceneOracle::cut_value: only
// perspective-correct ones, so modes 2-5) is followed with those (FastSetup::cut).
std::uint8_t fast_mode(const Prim& t, const scene::Draw& d, bool stencil_buffer, bool flat_lit) {
  if (t.kind != PrimKind::triangle || t.wild || !t.stable || (t.cap_may && !t.cap_cull_only)) return 0;
  const scene::State& st = d.state;
  if (stencil_buffer && st.stencil) return 0;
  // Textured: the replace function of a uv projector's (s, t), interpolated smoothly (5; the
  // sampler's kind: fast_setup).
  if (d.texture)
    return d.texture->function == scene::TextureFunction::replace &&
                   d.texture->projector.type == scene::ProjectorType::uv &&
                   st.interpolation != scene::Interpolation::flat && texture_inputs_complete(d) && !st.alpha_test
               ? 5
               : 0;
  const bool shaded =
      d.shading && d.shading->model != scene::ShadingModel::unlit && d.shading->model != scene::ShadingModel::gouraud;
  if (shaded) return flat_lit ? 3 : st.alpha_test ? 0 : 4;  // Phong: lit per sample (FastVaryings)
  if (st.interpolation == scene::Interpolation::flat) return 3;
  return st.interpolation == scene::Interpolation::perspective ? 2 : 1;
}

}  // namespace

// Barycentrics of the centre instance as planes in the pixel indices (x, y): the edge function
// e_k = ex (Y - cy_a) - ey (X - cx_a) at X = S x + S/2, Y = S y + S/2, over D = e_0 + e_1 + e_2
// (constant: twice the area), with barycentrics()' box term; false where their rounding bound
// is not tiny.
bool SceneOracle::FastSetup::set_barycentrics(const Prim& t, const BaryBox& bb, Planes& pl) {
  const double S = bb.S;
  double c[3], cm[3], D = 0, Dmag = 0;
  for (int k = 0; k < 3; ++k) {
    const int a = (k + 1) % 3, b = (k + 2) % 3;
    const double ex = bb.cx[b] - bb.cx[a], ey = bb.cy[b] - bb.cy[a];
    box_row[k] = bb.hx[a] + bb.hx[b], box_col[k] = bb.hy[a] + bb.hy[b];
    box_const[k] = std::abs(ex) * bb.hy[a] + box_row[k] * bb.hy[a] + std::abs(ey) * bb.hx[a] + box_col[k] * bb.hx[a];
    box_cx[k] = bb.cx[a], box_cy[k] = bb.cy[a];
    boxed = boxed || box_row[k] != 0 || box_col[k] != 0 || box_const[k] != 0;
    const double u = ex * (S / 2 - bb.cy[a]), w = ey * (S / 2 - bb.cx[a]);
    c[k] = u - w, cm[k] = std::abs(u) + std::abs(w);
    bary_dx[k] = -ey * S, bary_dy[k] = ex * S;
    D += c[k], Dmag += cm[k];
  }
  if (!(D > 0) || !std::isfinite(Dmag)) return false;
  pl.relD = 0x1p-50 * Dmag / D;
  if (!(pl.relD < kTiny)) return false;
  const double xm = std::max(std::abs(double(t.bbox.x0)), std::abs(double(t.bbox.x1))) + 1;
  const double ym = std::max(std::abs(double(t.bbox.y0)), std::abs(double(t.bbox.y1))) + 1;
  bool ok = true;
  // The box term over D, shrunk by its rounding (a few ULP) so that it stays below the widening
  // barycentrics() applies.
  for (int k = 0; k < 3; ++k) {
    const double sh = (1 - 0x1p-40) / D;
    box_row[k] *= sh, box_col[k] *= sh, box_const[k] *= sh;
  }
  for (int k = 0; k < 3; ++k) {
    bary0[k] = c[k] / D, bary_dx[k] /= D, bary_dy[k] /= D;
    for (int j = 0; j < 3; ++j) lin_w[k][j] = bb.W[k][j] / D * (1 - 0x1p-30);
    pl.M[k] = cm[k] / D + std::abs(bary_dx[k]) * xm + std::abs(bary_dy[k]) * ym;
    pl.delta[k] = 0x1p-49 * pl.M[k] + 2 * pl.relD * pl.M[k];
    ok = ok && std::isfinite(pl.M[k]) && pl.delta[k] < kTiny;
  }
  const double mmax = std::max({pl.M[0], pl.M[1], pl.M[2]});
  for (int k = 0; k < 3; ++k) lin_slack[k] = 0x1p-40 * (lin_w[k][0] + lin_w[k][1] + lin_w[k][2]) * (mmax + 1);
  return ok;
}

// The depth plane (depth is interpolated affinely: fragment_depth) with its rounding bound, the
// bias and the clamp range; depth_ok where all are finite.
void SceneOracle::FastSetup::set_depth_plane(const Prim& t, const scene::State& st, const scene::Scene& s,
                                             const Planes& pl) {
  const double z0 = t.v[0].z.mid(), dz1 = t.v[1].z.mid() - z0, dz2 = t.v[2].z.mid() - z0;
  depth_d1 = dz1, depth_d2 = dz2;
  depth0 = z0 + bary0[1] * dz1 + bary0[2] * dz2;
  depth_dx = bary_dx[1] * dz1 + bary_dx[2] * dz2;
  depth_dy = bary_dy[1] * dz1 + bary_dy[2] * dz2;
  // A constant plane (dz = 0) is evaluated exactly: z0 + 0 + 0 x + 0 y.
  depth_slop = dz1 == 0 && dz2 == 0 ? 0
                                    : kRel * (std::abs(z0) + pl.M[1] * std::abs(dz1) + pl.M[2] * std::abs(dz2)) +
                                          pl.delta[1] * std::abs(dz1) + pl.delta[2] * std::abs(dz2);
  depth_bias = t.depth_bias.mid();
  if (st.depth && st.depth->clamp) {
    const scene::Viewport vp = scene::effective_viewport(s);
    zclamp_lo = std::min(vp.min_depth, vp.max_depth), zclamp_hi = std::max(vp.min_depth, vp.max_depth);
  }
  depth_ok = std::isfinite(depth0) && std::isfinite(depth_dx) && std::isfinite(depth_dy) && std::isfinite(depth_slop) &&
             t.depth_bias.finite();
}

// Mode 3: the fragment colour (position-independent here) in stored units, as the fragment
// operations write it (scenarios.cpp).
void SceneOracle::FastSetup::set_constant_color(const std::array<Iv, 4>& color, bool unorm8,
                                                const PrecisionProfile& p) {
  constant = color;
  constant_f = constant;
  for (Iv& c : constant)
    c = unorm8 ? to_unorm(c, 8, p.unorm) : (c.finite() ? to_float32(c, UnormRounding::either_neighbour) : Iv::entire());
}

// Modes 1 and 2: the colour planes (affine) or the perspective weights' constants, with their
// rounding bounds; false where a bound is not tiny or a value not finite.
// The perspective weights' constants: 1/w per vertex of the instance and the weights' error
// bound (weight_error); false where it is not tiny.
bool SceneOracle::FastSetup::set_weights(const Prim& t, const Planes& pl) {
  double q[3], qmin = INFINITY, qmax = 0;
  for (int j = 0; j < 3; ++j) {
    q[j] = t.v[j].inv_w.mid();
    qmin = std::min(qmin, q[j]), qmax = std::max(qmax, q[j]);
  }
  if (!(qmin > 0) || !std::isfinite(qmax)) return false;
  // |w' - w| for w_k = b_k q_k / sum_j b_j q_j with b_j >= 0 (a MUST sample: every edge positive
  // for every candidate, so for the centre instance too, the edge functions being multilinear in
  // the vertex coordinates) and sum >= qmin.
  const double dw =
      4 *
      (pl.delta[0] * q[0] + pl.delta[1] * q[1] + pl.delta[2] * q[2] + 0x1p-50 * qmax * (pl.M[0] + pl.M[1] + pl.M[2])) /
      (qmin * (1 - 0x1p-20));
  if (!(dw < kTiny)) return false;
  for (int j = 0; j < 3; ++j) inv_w[j] = q[j];
  weight_error = dw;
  return true;
}

bool SceneOracle::FastSetup::set_color_planes(const Prim& t, std::uint8_t m, const Planes& pl) {
  if (m == 2 && !set_weights(t, pl)) return false;
  const double dw = m == 2 ? weight_error : 0;
  bool ok = true;
  for (int k = 0; k < 4 && ok; ++k) {
    const double v0 = t.v[0].color[k].mid(), d1 = t.v[1].color[k].mid() - v0, d2 = t.v[2].color[k].mid() - v0;
    persp_d1[k] = d1, persp_d2[k] = d2;
    if (m == 1) {
      color0[k] = v0 + bary0[1] * d1 + bary0[2] * d2;
      color_dx[k] = bary_dx[1] * d1 + bary_dx[2] * d2;
      color_dy[k] = bary_dy[1] * d1 + bary_dy[2] * d2;
      color_slop[k] = kRel * (std::abs(v0) + pl.M[1] * std::abs(d1) + pl.M[2] * std::abs(d2)) +
                      pl.delta[1] * std::abs(d1) + pl.delta[2] * std::abs(d2);
    } else {
      persp_color0[k] = v0;
      color_slop[k] = (std::abs(d1) + std::abs(d2)) * dw * (1 + 0x1p-20) +
                      kRel * (std::abs(v0) + (1 + dw) * (std::abs(d1) + std::abs(d2)));
    }
    if (d1 == 0 && d2 == 0) color_slop[k] = 0;  // a constant channel is exact (v0 + 0 ...)
    ok = std::isfinite(color_slop[k]) && std::isfinite(v0) && std::isfinite(d1) && std::isfinite(d2);
  }
  return ok;
}

bool SceneOracle::FastSetup::set_varyings(const Prim& t, const AttrPlane* planes, std::size_t n, bool perspective,
                                          const Planes& pl, FastVaryings& ph) {
  if (perspective && !set_weights(t, pl)) return false;
  // The weights' error: perspective weight_error, else the barycentrics' (b_k's rounding).
  const double ew = perspective ? weight_error : std::max(pl.delta[1], pl.delta[2]);
  ph.perspective = perspective;
  ph.n = n;
  for (std::size_t k = 0; k < n; ++k) {
    const AttrPlane& a = planes[k];
    const double v0 = a.v0.mid(), d1 = a.d1.mid(), d2 = a.d2.mid();
    // The weights lie in [0, 1] (a MUST sample); two products and two sums, each within 2^-53
    // of its result, and the weights' error times the differences.
    ph.v0[k] = v0, ph.d1[k] = d1, ph.d2[k] = d2;
    ph.slop[k] =
        (std::abs(d1) + std::abs(d2)) * ew * (1 + 0x1p-20) + kRel * (std::abs(v0) + std::abs(d1) + std::abs(d2));
    ph.fmax[k] = a.fmax, ph.G[k] = a.G;
    if (!std::isfinite(ph.slop[k]) || !std::isfinite(a.fmax) || !std::isfinite(a.G)) return false;
  }
  return true;
}

bool SceneOracle::FastVaryings::budget_exceeds_slop(const SceneOracle& o, const PixelBox& box) const {
  const double pos = std::max(std::abs(box.x0), std::abs(box.x1)) + std::max(std::abs(box.y0), std::abs(box.y1)) + 1;
  for (std::size_t k = 0; k < n; ++k)
    if (!(o.attribute_budget(fmax[k], G[k], pos) > slop[k])) return false;
  return true;
}

// The instance: the primitive of the original vertices' centres (DrawGeometry::CutSource), at the
// pixel's centre, through the viewport's midpoints; its exact value lies in cut_value's interval
// (every input a point of that one's), which the set-up proves bounded at every MUST pixel.
// E_k at pixel (x, y) is c_k . (qx, qy, 1) with qx = (x + 1/2 - ox) / sx (qy likewise) and
// c_k = A_{k+1} x A_{k+2}: an affine function e0 + edx x + edy y, within eps_k of the exact
// (kRel of the magnitudes of the cross products' terms and of the evaluation's). The exact sum
// S = sum_k E_k is affine, so over the hull of the piece's vertices' candidate boxes grown by
// `half` (which holds every MUST pixel's centre with cut_value's square around it) |S| is least
// at a corner of one of them: at least Slo, the errors taken off.
// - cut_weights' interval sum at a corner of any pixel's square holds the instance's S there and
//   is at most W wide (the coefficients' and qx's widths times the other factor's magnitude,
//   and its outward rounding), so where Slo > W it keeps S's strict sign: cut_value is bounded.
// - Every exact weight is at most wmax in magnitude (its largest at the corners: a ratio of
//   affine functions), so w_k = E_k / S errs by at most (1 + wmax) sum eps / Slo and its
//   division's rounding.
bool SceneOracle::FastSetup::set_cut_weights(const Prim& t, const DrawGeometry::CutSource& c,
                                             const setup::ViewportIv& vp, double S, double half) {
  const double ox = vp.ox.mid(), oy = vp.oy.mid(), sx = vp.sx.mid(), sy = vp.sy.mid();
  const double sxlo = std::min(std::abs(vp.sx.lo), std::abs(vp.sx.hi)),
               sylo = std::min(std::abs(vp.sy.lo), std::abs(vp.sy.hi));
  if (!(sxlo > 0) || !(sylo > 0) || !(vp.sx.lo > 0 || vp.sx.hi < 0) || !(vp.sy.lo > 0 || vp.sy.hi < 0)) return false;
  // The corners, in pixel indices (a centre x + 1/2).
  std::array<std::array<double, 2>, 12> at;
  const double unit = 1 / S;
  double xm = std::max(std::abs(double(t.bbox.x0)), std::abs(double(t.bbox.x1))) + 1 + half;
  double ym = std::max(std::abs(double(t.bbox.y0)), std::abs(double(t.bbox.y1))) + 1 + half;
  for (std::size_t k = 0; k < 3; ++k) {
    const ScreenVertex& v = t.v[k];
    const double x0 = std::min(double(v.xlo) * unit, v.wx.lo) - half - 0.5,
                 x1 = std::max(double(v.xhi) * unit, v.wx.hi) + half - 0.5;
    const double y0 = std::min(double(v.ylo) * unit, v.wy.lo) - half - 0.5,
                 y1 = std::max(double(v.yhi) * unit, v.wy.hi) + half - 0.5;
    at[4 * k] = {x0, y0}, at[4 * k + 1] = {x1, y0}, at[4 * k + 2] = {x0, y1}, at[4 * k + 3] = {x1, y1};
    xm = std::max({xm, std::abs(x0) + 1, std::abs(x1) + 1}), ym = std::max({ym, std::abs(y0) + 1, std::abs(y1) + 1});
  }
  const double qxm = (xm + vp.ox.mag()) / sxlo, qym = (ym + vp.oy.mag()) / sylo;
  // A corner's qx interval's width: (x - ox)'s (ox's and a rounding) over sx, and qx times sx's.
  const double qxw =
      ((vp.ox.width() + 0x1p-50 * (xm + vp.ox.mag())) / sxlo + qxm * vp.sx.width() / sxlo) * (1 + 0x1p-20) +
      0x1p-50 * qxm;
  const double qyw =
      ((vp.oy.width() + 0x1p-50 * (ym + vp.oy.mag())) / sylo + qym * vp.sy.width() / sylo) * (1 + 0x1p-20) +
      0x1p-50 * qym;
  double eps = 0, W = 0, mags = 0;
  for (std::size_t k = 0; k < 3; ++k) {
    const auto& p = c.centre[(k + 1) % 3];
    const auto& q = c.centre[(k + 2) % 3];
    const double c0 = p[1] * q[2] - p[2] * q[1], c1 = p[2] * q[0] - p[0] * q[2], c2 = p[0] * q[1] - p[1] * q[0];
    const double m0 = std::abs(p[1] * q[2]) + std::abs(p[2] * q[1]), m1 = std::abs(p[2] * q[0]) + std::abs(p[0] * q[2]),
                 m2 = std::abs(p[0] * q[1]) + std::abs(p[1] * q[0]);
    cut_edx[k] = c0 / sx, cut_edy[k] = c1 / sy;
    cut_e0[k] = c2 + cut_edx[k] * (0.5 - ox) + cut_edy[k] * (0.5 - oy);
    eps += kRel * (m0 * qxm + m1 * qym + m2);
    const auto& e = c.edge[k];
    W += e[0].width() * qxm + e[0].mag() * qxw + e[1].width() * qym + e[1].mag() * qyw + e[2].width();
    mags += e[0].mag() * qxm + e[1].mag() * qym + e[2].mag();
  }
  W = (W + 0x1p-48 * mags) * (1 + 0x1p-20);
  const auto sum_at = [&](double X, double Y) {
    double S = 0;
    for (std::size_t k = 0; k < 3; ++k) S += cut_e0[k] + cut_edx[k] * X + cut_edy[k] * Y;
    return S;
  };
  double slo = INFINITY, wmax = 0;
  const bool positive = sum_at(at[0][0], at[0][1]) > 0;
  for (const auto& q : at) {
    const double Sq = sum_at(q[0], q[1]);
    if ((Sq > 0) != positive || !std::isfinite(Sq)) return false;
    slo = std::min(slo, std::abs(Sq));
    for (std::size_t k = 1; k < 3; ++k)
      wmax = std::max(wmax, std::abs((cut_e0[k] + cut_edx[k] * q[0] + cut_edy[k] * q[1]) / Sq));
  }
  slo -= 2 * eps;
  if (!(slo > W) || !(slo > 0) || !std::isfinite(eps) || !std::isfinite(W)) return false;
  // w_k = E_k / S is a ratio of affine functions with S of one sign: over the hull of the corners
  // |w_k| is largest at one of them (1 + 2^-20 for the rounding of the ratio and of eps's share).
  wmax = wmax * (1 + 0x1p-20) + (1 + wmax) * eps / slo;
  weight_error = (1 + wmax) * eps / slo * (1 + 0x1p-20) + 0x1p-50 * (1 + wmax);
  if (!(weight_error < kTiny) || !std::isfinite(wmax)) return false;
  cut = true;
  cut_half = half, cut_wmax = wmax;
  return true;
}

// The rounding bound of v0 + w1 d1 + w2 d2 with the cut weights: their error times the
// differences, and the products' and sums' rounding with |w_k| <= cut_wmax; a constant value is
// exact (v0 + 0 ...).
double SceneOracle::FastSetup::cut_slop(double v0, double d1, double d2) const {
  if (d1 == 0 && d2 == 0) return 0;
  const double d = std::abs(d1) + std::abs(d2);
  return d * weight_error * (1 + 0x1p-20) + kRel * (std::abs(v0) + (cut_wmax + weight_error) * d);
}

// Mode 2 on a cut piece: the colour planes of the original vertices (after set_cut_weights), the
// cut vertices' error and, for a piece of a polygon, the polygon's hull (cut_channel).
bool SceneOracle::FastSetup::set_cut_colour(const Prim& t, const DrawGeometry::CutSource& c) {
  for (std::size_t k = 0; k < 4; ++k) cut_poly[k] = t.polygon ? t.poly_color[k] : Iv::entire();
  for (std::size_t k = 0; k < 4; ++k) cut_err[k] = c.color_err[k] * (1 - 0x1p-40);
  for (int k = 0; k < 4; ++k) {
    const double v0 = c.color[0][std::size_t(k)].mid(), d1 = c.color[1][std::size_t(k)].mid() - v0,
                 d2 = c.color[2][std::size_t(k)].mid() - v0;
    persp_color0[k] = v0, persp_d1[k] = d1, persp_d2[k] = d2;
    color_slop[k] = cut_slop(v0, d1, d2);
    bool finite = std::isfinite(color_slop[k]) && std::isfinite(v0);
    for (std::size_t j = 0; j < 3; ++j) finite = finite && c.color[j][std::size_t(k)].finite();
    if (!finite) return false;
  }
  return true;
}

// Radii of the vertex values (rounded down: a lower bound of evaluate()'s spread) and the
// barycentrics' error bounds; a cut piece's colour has none (cut_value).
void SceneOracle::FastSetup::set_radii(const Prim& t, const Planes& pl) {
  constexpr double kDown = 1 - 0x1p-40;
  const auto rad = [](Iv v) { return std::isfinite(v.hi - v.lo) ? 0.5 * (v.hi - v.lo) * kDown : 0.0; };
  depth_radius[0] = rad(t.v[0].z);
  depth_radius[1] = rad(t.v[1].z) + depth_radius[0], depth_radius[2] = rad(t.v[2].z) + depth_radius[0];
  for (int k = 0; k < 4; ++k) {
    color_radius0[k] = rad(t.v[0].color[k]);
    color_radius1[k] = rad(t.v[1].color[k]) + color_radius0[k],
    color_radius2[k] = rad(t.v[2].color[k]) + color_radius0[k];
  }
  for (int k = 0; k < 3; ++k) bary_error[k] = pl.delta[k];
  depth_spreads = depth_radius[1] > 0 || depth_radius[2] > 0;
  if (cut) {
    color_radius0 = color_radius1 = color_radius2 = {};
    return;
  }
  for (int k = 0; k < 4; ++k) color_spreads = color_spreads || color_radius1[k] > 0 || color_radius2[k] > 0;
}

// fast_block's case and fast_apply's constants there, computed once: the depth test and its
// budget, the write mask.
void SceneOracle::FastSetup::set_block(const scene::Framebuffer& fbd, const scene::State& st, const PrimSetup& su,
                                       const PrecisionProfile& p, bool depth_used) {
  const bool unorm_depth = fbd.depth == scene::DepthFormat::d16 || fbd.depth == scene::DepthFormat::d24;
  depth_on = depth_used;
  block = (mode == 1 || mode == 2) && !cut && fbd.color == scene::ColorFormat::rgba8 && !st.blend && !st.alpha_test &&
          (!depth_used || (unorm_depth && depth_bias == 0 && !st.depth->clamp));
  if (depth_used) {
    depth_op = st.depth->compare, depth_write = st.depth->write;
    depth_budget_rel = p.depth_ulps * 0x1p-24, depth_budget_grad = 2 * su.depth_g;
    if (unorm_depth) {
      depth_budget_lsb = p.depth_lsb_error * std::ldexp(1.0, -unorm_bits(fbd.depth));
      depth_unorm_max = double((1u << unorm_bits(fbd.depth)) - 1);
    }
  }
  mask = std::uint8_t((st.write_mask.r ? 1 : 0) | (st.write_mask.g ? 2 : 0) | (st.write_mask.b ? 4 : 0) |
                      (st.write_mask.a ? 8 : 0));
}

void SceneOracle::fast_setup() {
  fast_.assign(prims_.size(), {});
  varyings_fast_.clear();
  const scene::Framebuffer& fbd = s_.framebuffer;
  const bool has_depth = fbd.depth != scene::DepthFormat::none;
  for (std::size_t i = 0; i < prims_.size(); ++i) {
    const Prim& t = prims_[i];
    const scene::Draw& d = s_.draws[std::size_t(t.draw)];
    const scene::State& st = d.state;
    const PrimSetup& su = setup_[i];
    std::uint8_t mode = fast_mode(t, d, fbd.stencil, su.flat_lit);
    if (mode == 0) continue;
    FastSetup& f = fast_[i];
    FastSetup::Planes pl;
    if (!f.set_barycentrics(t, su.box, pl)) continue;
    // Perspective weights with one 1/w at every vertex (and exact barycentrics: no box) are the
    // barycentrics themselves: b_k q / (q sum b) = b_k.
    const bool equal_w = t.v[0].inv_w.lo == t.v[1].inv_w.lo && t.v[0].inv_w.lo == t.v[2].inv_w.lo &&
                         is_point(t.v[0].inv_w) && is_point(t.v[1].inv_w) && is_point(t.v[2].inv_w);
    if (mode == 2 && equal_w && !f.boxed && t.cut_index < 0) mode = 1;
    const bool depth_used = has_depth && st.depth && st.depth->test;
    f.set_depth_plane(t, st, s_, pl);
    if (depth_used && !f.depth_ok) continue;
    if (mode == 3) {
      f.set_constant_color(base_color(int(i), t.bbox.x0, t.bbox.y0), fbd.color == scene::ColorFormat::rgba8, p_);
    } else if (mode == 4) {
      FastVaryings ph;
      // A bump-mapped draw's normal tilts per sample with its heights, a shadow-mapped draw's
      // light counts per sample by its compare: evaluate()'s.
      if (i >= phong_planes_.size() || s_.draws[std::size_t(t.draw)].bump || s_.draws[std::size_t(t.draw)].shadow)
        continue;
      if (t.cut_index >= 0) {
        // A cut piece: the primitive's own varyings at the sample (cut_value; not with a latitude).
        const DrawGeometry::CutSource& c = geo_[std::size_t(t.draw)].cut_sources[std::size_t(t.cut_index)];
        if (latitude_ > 0 || !f.set_cut_weights(t, c, cut_viewport_, su.box.S, t.cut_shift) ||
            !f.set_cut_varyings(c, phong_planes_[i].data(), 10, ph))
          continue;
      } else if (!f.set_varyings(t, phong_planes_[i].data(), 10, st.interpolation == scene::Interpolation::perspective,
                                 pl, ph)) {
        continue;
      }
      ph.narrows = ph.budget_exceeds_slop(*this, t.bbox);
      f.varyings = int(varyings_fast_.size());
      varyings_fast_.push_back(ph);
    } else if (mode == 5) {
      // (s, t) as tex_input interpolates them; a sampling sample_point models.
      const std::optional<TextureDraw>& td = tex_[std::size_t(t.draw)];
      if (!td || !samples_at_an_instance(*td, p_)) continue;
      std::array<AttrPlane, 2> st_planes;
      for (std::size_t k = 0; k < 2; ++k) {
        const std::size_t e = kTexSlot + k;
        st_planes[k] = attr_plane(int(i), t.v[0].extra[e], t.v[1].extra[e], t.v[2].extra[e], t.poly_extra[e],
                                  t.poly_extra_err[e], int(e));
      }
      FastVaryings ph;
      if (t.cut_index >= 0) {
        // A cut piece: the primitive's own (s, t) at the sample (cut_value; not with a latitude).
        const DrawGeometry::CutSource& c = geo_[std::size_t(t.draw)].cut_sources[std::size_t(t.cut_index)];
        if (latitude_ > 0 || !f.set_cut_weights(t, c, cut_viewport_, su.box.S, t.cut_shift) ||
            !f.set_cut_varyings(c, st_planes.data(), 2, ph))
          continue;
      } else if (!f.set_varyings(t, st_planes.data(), 2, st.interpolation == scene::Interpolation::perspective, pl,
                                 ph)) {
        continue;
      }
      f.varyings = int(varyings_fast_.size());
      varyings_fast_.push_back(ph);
    } else if (mode == 2 && t.cut_index >= 0) {
      // The primitive's own colour at the sample (cut_value, bounded at every pixel of the box;
      // not taken with a latitude).
      const DrawGeometry::CutSource& c = geo_[std::size_t(t.draw)].cut_sources[std::size_t(t.cut_index)];
      if (latitude_ > 0 || !f.set_cut_weights(t, c, cut_viewport_, su.box.S, t.cut_shift) || !f.set_cut_colour(t, c))
        continue;
    } else if (!f.set_color_planes(t, mode, pl)) {
      continue;
    }
    f.mode = mode;
    f.set_radii(t, pl);
    f.set_block(fbd, st, su, p_, depth_used);
  }
}

// The fast pass's shared arithmetic (envelope.hpp, FastSetup). fast_apply and fast_block both
// use these, so the two compute the same values (and the containment argument is one).

// barycentrics()' spread of edges 1 and 2 at pixel (X, Y): the smaller of its box term and the
// linearised bound's first-order part (lin_w), both at most what barycentrics() widens by.
void SceneOracle::FastSetup::box_spread(double S, double X, double Y, double& H1, double& H2) const {
  const double XS = X * S + S / 2, YS = Y * S + S / 2;
  H1 = box_row[1] * std::abs(YS - box_cy[1]) + box_col[1] * std::abs(XS - box_cx[1]) + box_const[1];
  H2 = box_row[2] * std::abs(YS - box_cy[2]) + box_col[2] * std::abs(XS - box_cx[2]) + box_const[2];
  const double b0 = std::abs(bary0[0] + bary_dx[0] * X + bary_dy[0] * Y);
  const double b1 = std::abs(bary0[1] + bary_dx[1] * X + bary_dy[1] * Y);
  const double b2 = std::abs(bary0[2] + bary_dx[2] * X + bary_dy[2] * Y);
  H1 = std::min(H1, std::max(0.0, b0 * lin_w[1][0] + b1 * lin_w[1][1] + b2 * lin_w[1][2] - lin_slack[1]));
  H2 = std::min(H2, std::max(0.0, b0 * lin_w[2][0] + b1 * lin_w[2][1] + b2 * lin_w[2][2] - lin_slack[2]));
}

// The instance's perspective weights w_k = b_k q_k / sum_j b_j q_j (sum >= qmin > 0:
// fast_setup), and with a box their spread m_k: weights()' interval contains
// w_k(r_k + H_k) - w_k(r_k) either side of w_k (w_k is increasing and concave in r_k:
// r q / (K + r q), K the other two terms), which is K H q / ((sum + H q) sum) >=
// K H q inv^2 (1 - H q inv) (1 / (1 + e) >= 1 - e), shrunk by its rounding.
void SceneOracle::FastSetup::persp_weights(double X, double Y, double H1, double H2, double& w1, double& w2, double& m1,
                                           double& m2) const {
  const double r1 = bary0[1] + bary_dx[1] * X + bary_dy[1] * Y, r2 = bary0[2] + bary_dx[2] * X + bary_dy[2] * Y;
  const double n0 = (bary0[0] + bary_dx[0] * X + bary_dy[0] * Y) * inv_w[0];
  const double n1 = r1 * inv_w[1], n2 = r2 * inv_w[2];
  const double inv = 1 / (n0 + n1 + n2);
  w1 = n1 * inv, w2 = n2 * inv;
  m1 = H1, m2 = H2;
  if (boxed) {
    const double K1 = n0 + n2, K2 = n0 + n1, e1 = H1 * inv_w[1] * inv, e2 = H2 * inv_w[2] * inv;
    m1 = K1 * e1 * inv * (1 - e1) * (1 - 0x1p-40);
    m2 = K2 * e2 * inv * (1 - e2) * (1 - 0x1p-40);
    if (!(m1 >= 0 && m1 <= 1) || !(m2 >= 0 && m2 <= 1)) m1 = m2 = 0;  // weights lie in [0, 1]
  }
}

// A cut piece's n varyings (planes[k].slot: extra's slot, or the colour's from kCutColourSlot) for
// FastVaryings::instance: the original vertices' midpoints (one instance of cut_value's
// intervals) combined with the cut weights, each within its slop of the instance's exact value
// at the sample (set_cut_weights' weight error); the budget's terms (fmax, G) are the piece's
// planes', as interpolate() takes them.
bool SceneOracle::FastSetup::set_cut_varyings(const DrawGeometry::CutSource& c, const AttrPlane* planes, std::size_t n,
                                              FastVaryings& ph) const {
  ph.perspective = true, ph.cut = true, ph.n = n;
  for (std::size_t k = 0; k < n; ++k) {
    const int slot = planes[k].slot;
    if (slot < 0) return false;
    const auto value = [&](std::size_t j) {
      return slot >= kCutColourSlot ? c.color[j][std::size_t(slot - kCutColourSlot)] : c.extra[j][std::size_t(slot)];
    };
    const double v0 = value(0).mid(), d1 = value(1).mid() - v0, d2 = value(2).mid() - v0;
    ph.v0[k] = v0, ph.d1[k] = d1, ph.d2[k] = d2;
    ph.slop[k] = cut_slop(v0, d1, d2);
    ph.fmax[k] = planes[k].fmax, ph.G[k] = planes[k].G;
    bool finite = std::isfinite(ph.slop[k]) && std::isfinite(v0) && std::isfinite(ph.fmax[k]) && std::isfinite(ph.G[k]);
    for (std::size_t j = 0; j < 3; ++j) finite = finite && value(j).finite();
    if (!finite) return false;
  }
  return true;
}

// A cut piece's weights at pixel (X, Y).
void SceneOracle::FastSetup::cut_weights_at(double X, double Y, double& w1, double& w2) const {
  const double e0 = cut_e0[0] + cut_edx[0] * X + cut_edy[0] * Y;
  const double e1 = cut_e0[1] + cut_edx[1] * X + cut_edy[1] * Y;
  const double e2 = cut_e0[2] + cut_edx[2] * X + cut_edy[2] * Y;
  const double inv = 1 / (e0 + e1 + e2);
  w1 = e1 * inv, w2 = e2 * inv;
}

// A cut piece's weights (set_cut_weights) at the corners of pixel (X, Y)'s square.
void SceneOracle::FastSetup::cut_weights(double X, double Y, CutCorners& c) const {
  for (int i = 0; i < 4; ++i)
    cut_weights_at(X + (i & 1 ? cut_half : -cut_half), Y + (i & 2 ? cut_half : -cut_half), c.w1[i], c.w2[i]);
}

// A cut piece's channel k: the hull of the instance's values at the square's corners (each within
// slop s of an exact value of the instance in the square, whose range `own` cut_value's interval
// holds: own.lo <= vlo + s, own.hi >= vhi - s), widened by base_color's budget and the cut
// vertices' error, less the slop; for a piece of a polygon no farther out than the hull of
// [vlo + s, vhi - s] and the polygon's values, widened by the budget alone (cut_piece_value's
// intersection with the hull of own and the polygon's).
void SceneOracle::FastSetup::cut_channel(int k, const PrimSetup& su, double pos, const CutCorners& c, double& lo,
                                         double& hi) const {
  double vlo = INFINITY, vhi = -INFINITY;
  for (int i = 0; i < 4; ++i) {
    const double v = persp_color0[k] + c.w1[i] * persp_d1[k] + c.w2[i] * persp_d2[k];
    vlo = std::min(vlo, v), vhi = std::max(vhi, v);
  }
  const double budget = su.color_err0[k] + su.color_err_pos[k] * pos;
  const double s = color_slop[k];
  lo = std::max(vlo - budget - cut_err[k] + s, std::min(vlo + s, cut_poly[k].lo) - budget);
  hi = std::min(vhi + budget + cut_err[k] - s, std::max(vhi - s, cut_poly[k].hi) + budget);
}

// The vertex values' spread in evaluate()'s products r_k (v_k - v_0): over r_k in [w - m, w + m]
// and a difference d +- rho, each end of the product lies at least m |d| + rho ||w| - m| beyond
// w d (the corners whose factors' signs agree); the m |d| part is the box term of the budget,
// the rho part is this, with w's error (delta, dw) taken off, plus v_0's own radius.
double SceneOracle::FastSetup::depth_spread(double X, double Y, double H1, double H2) const {
  if (!depth_spreads) return 0;
  return depth_radius[0] +
         std::max(std::abs(std::abs(bary0[1] + bary_dx[1] * X + bary_dy[1] * Y) - H1) - bary_error[1], 0.0) *
             depth_radius[1] +
         std::max(std::abs(std::abs(bary0[2] + bary_dx[2] * X + bary_dy[2] * Y) - H2) - bary_error[2], 0.0) *
             depth_radius[2];
}
void SceneOracle::FastSetup::spread_weights(double X, double Y, double w1, double w2, double m1, double m2, double& l1,
                                            double& l2) const {
  l1 = l2 = 0;
  if (!color_spreads) return;
  if (mode == 2) {
    l1 = std::max(std::abs(std::abs(w1) - m1) - weight_error, 0.0),
    l2 = std::max(std::abs(std::abs(w2) - m2) - weight_error, 0.0);
  } else {
    l1 = std::max(std::abs(std::abs(bary0[1] + bary_dx[1] * X + bary_dy[1] * Y) - m1) - bary_error[1], 0.0);
    l2 = std::max(std::abs(std::abs(bary0[2] + bary_dx[2] * X + bary_dy[2] * Y) - m2) - bary_error[2], 0.0);
  }
}

// Channel k's value, narrowed by the budget less the rounding bound: [lo, hi].
void SceneOracle::FastSetup::channel(int k, const PrimSetup& su, double X, double Y, double pos, double w1, double w2,
                                     double m1, double m2, double l1, double l2, double& lo, double& hi) const {
  const double v =
      mode == 1 ? color0[k] + color_dx[k] * X + color_dy[k] * Y : persp_color0[k] + w1 * persp_d1[k] + w2 * persp_d2[k];
  double err = su.color_err0[k] + su.color_err_pos[k] * pos + m1 * std::abs(persp_d1[k]) + m2 * std::abs(persp_d2[k]);
  err += color_radius0[k] + l1 * color_radius1[k] + l2 * color_radius2[k];
  lo = v - err + color_slop[k], hi = v + err - color_slop[k];
}

// One fragment of a fast-class triangle (a MUST at a pixel of the draw's sure rectangle) on
// the pixel's single history; false when the history cannot be followed (an undecided depth
// test, a conversion the rounding bound leaves undecided).
//
// Why the history's intervals lie inside evaluate()'s: with v the instance's value computed here
// (|v - v_exact| <= slop) and err the budget, evaluate()'s interval contains
// [v_exact - err, v_exact + err], so it contains every value of [v - err + slop, v + err - slop]
// and, for each conversion C to stored units (monotone, each end a function of its own input:
// C([a, b]) = [L(a), U(b)]), C of evaluate()'s interval contains [L(v - err + slop),
// U(v + err - slop)] (also when err < slop: then this is the set C gives every value within
// slop of v, non-empty only where C is constant there).
bool SceneOracle::fast_apply(int pi, std::int32_t x, std::int32_t y, FastPixel& px) {
  const Prim& t = prims_[std::size_t(pi)];
  const FastSetup& f = fast_[std::size_t(pi)];
  const PrimSetup& su = setup_[std::size_t(pi)];
  const scene::Framebuffer& fbd = s_.framebuffer;
  const scene::State& st = s_.draws[std::size_t(t.draw)].state;
  const bool unorm8 = fbd.color == scene::ColorFormat::rgba8;
  const scene::DepthFormat df = fbd.depth;
  const double X = x, Y = y;
  const double pos = std::abs(x + 0.5) + std::abs(y + 0.5);
  const bool depth_on = df != scene::DepthFormat::none && st.depth && st.depth->test;
  // The barycentrics' spread over the candidate positions (box term), edges 1 and 2.
  double H1 = 0, H2 = 0;
  if (f.boxed) f.box_spread(su.box.S, X, Y, H1, H2);
  // The colour's weights (modes 1 and 2), once: for the alpha test or after the depth test.
  double w1 = 0, w2 = 0, m1 = H1, m2 = H2, l1 = 0, l2 = 0;
  FastSetup::CutCorners cc;
  bool weighed = false;
  const auto weigh = [&] {
    if (weighed || f.mode == 3) return;
    weighed = true;
    if (f.cut)
      f.cut_weights(X, Y, cc);
    else if (f.mode == 2)
      f.persp_weights(X, Y, H1, H2, w1, w2, m1, m2);
    f.spread_weights(X, Y, w1, w2, m1, m2, l1, l2);
  };
  const auto narrowed = [&](int k, double& lo, double& hi) {
    if (f.cut)
      f.cut_channel(k, su, pos, cc, lo, hi);
    else
      f.channel(k, su, X, Y, pos, w1, w2, m1, m2, l1, l2, lo, hi);
  };
  const bool reference = p_.attribute_rounds_to_float;
  // The alpha test (fragment_operations' step 2, before the depth test) on the fragment's alpha
  // (base_color's: the reference's rounded to float), decided or left to evaluate(). An outcome
  // is admissible where evaluate()'s alpha interval holds a value that takes it. That interval
  // holds [v' - err, v' + err] for the exact v' within slop of v, so it meets [lo, hi] (the
  // narrowed alpha, or where err < slop the values within slop - err of v: [hi, lo]); an outcome
  // every value of that takes is admissible.
  if (st.alpha_test) {
    Iv a = f.constant_f[3];
    if (f.mode != 3) {
      weigh();
      double lo, hi;
      narrowed(3, lo, hi);
      if (!(lo == lo && hi == hi)) return false;
      a = Iv(std::min(lo, hi), std::max(lo, hi));
      if (reference) a = to_float32(a, UnormRounding::nearest);
    }
    bool pass = true, fail = false;
    alpha_test_outcomes(*st.alpha_test, a, unorm8, pass, fail);
    if (pass && fail) return false;
    if (!pass) {
      ++envelope_stats.fast_fragments;
      return true;  // discarded: the pixel keeps its state
    }
  }
  if (depth_on) {
    const double z = f.depth0 + f.depth_dx * X + f.depth_dy * Y;
    // fragment_depth's budget with |z| of the instance (<= the interval's magnitude).
    const double zmag = std::max(std::abs(z) - f.depth_slop, 0.0);
    const bool unorm_depth = df == scene::DepthFormat::d16 || df == scene::DepthFormat::d24;
    double err = f.depth_budget_rel * (zmag + f.depth_budget_grad * pos);  // fast_setup: fragment_depth's own terms
    err += unorm_depth ? f.depth_budget_lsb : p_.depth_lsb_error * 0x1p-24 * zmag;
    // fragment_depth's bias and clamp, then step()'s conversion.
    const auto stored = [&](double l, double h) {
      Iv zz = Iv(l, h) + Iv(f.depth_bias);
      if (st.depth->clamp) zz = clamp(zz, f.zclamp_lo, f.zclamp_hi);
      return df == scene::DepthFormat::d32f ? to_float32(clamp(zz, 0, 1), p_.unorm)
                                            : to_unorm(zz, unorm_bits(df), p_.unorm);
    };
    // The depth plane over the barycentrics' spread: b_k in [b_k - H_k, b_k + H_k] (each
    // independently, as in fragment_depth's interval expression).
    err += H1 * std::abs(f.depth_d1) + H2 * std::abs(f.depth_d2);
    err += f.depth_spread(X, Y, H1, H2);
    const double lo = z - err + f.depth_slop, hi = z + err - f.depth_slop;
    Iv zs;
    if (!(unorm_depth && f.depth_bias == 0 && !st.depth->clamp &&
          quick_unorm(lo, hi, double((1u << unorm_bits(df)) - 1), false, p_.unorm, zs)))
      zs = convert_ends(stored, lo, hi);
    if (!(zs.lo <= zs.hi)) return false;
    bool pass = true, fail = false;
    compare_iv(st.depth->compare, zs, px.depth(), pass, fail);
    if (pass && fail) return false;
    ++envelope_stats.fast_fragments;
    if (!pass) return true;  // fails: the pixel keeps its state
    if (st.depth->write) px.set_depth(zs);
  } else {
    ++envelope_stats.fast_fragments;
  }
  if (f.cut) ++envelope_stats.fast_cut_fragments;
  if (f.mode == 4) {
    // The instance's own codes where they hold the target's value (the hint), else the
    // narrowed varyings lit in intervals.
    if (hint8_ && unorm8 && !st.blend && fast_phong_point(pi, x, y, st, px)) {
      ++envelope_stats.fast_lit_instances;
      return true;
    }
    std::array<Iv, 4> c;
    return fast_phong_color(pi, x, y, c) && fast_write(px, st, c);
  }
  if (f.mode == 5) {
    // Textured: the instance's own codes where they hold the target's value, else evaluate().
    if (!(hint8_ && unorm8 && !st.blend && fast_tex_point(pi, x, y, st, px))) return false;
    ++envelope_stats.fast_tex_instances;
    return true;
  }
  const bool mask[4] = {st.write_mask.r, st.write_mask.g, st.write_mask.b, st.write_mask.a};
  if (f.mode == 3 && !st.blend) {
    for (int k = 0; k < 4; ++k)
      if (mask[k]) px.set_color(k, f.constant[k]);
    return true;
  }
  weigh();
  // base_color's rounding to float (reference), then step()'s conversion.
  const auto stored = [&](double l, double h) {
    Iv c(l, h);
    if (reference) c = to_float32(c, UnormRounding::nearest);
    return unorm8 ? to_unorm(c, 8, p_.unorm) : to_float32(c, UnormRounding::either_neighbour);
  };
  std::array<Iv, 4> out;
  if (st.blend) {
    // Blending: the narrowed colour in the float domain (base_color's rounding to float under
    // the reference) over the history's stored colour, then step()'s conversion; blend_iv is
    // inclusion-isotone, so the result lies inside step()'s.
    std::array<Iv, 4> src = f.constant_f;
    for (int k = 0; k < 4 && f.mode != 3; ++k) {
      double lo, hi;
      narrowed(k, lo, hi);
      if (!(lo <= hi)) return false;
      src[k] = Iv(lo, hi);
      if (reference) src[k] = to_float32(src[k], UnormRounding::nearest);
    }
    return fast_write(px, st, src);
  }
  for (int k = 0; k < 4; ++k) {
    if (!mask[k]) continue;
    double lo, hi;
    narrowed(k, lo, hi);
    if (unorm8 && quick_unorm(lo, hi, 255, reference, p_.unorm, out[k])) {
      if (!(out[k].lo <= out[k].hi)) return false;
      continue;
    }
    out[k] = convert_ends(stored, lo, hi);
    if (!(out[k].lo <= out[k].hi)) return false;
  }
  for (int k = 0; k < 4; ++k)
    if (mask[k]) px.set_color(k, out[k]);
  return true;
}

bool SceneOracle::fast_write(FastPixel& px, const scene::State& st, const std::array<Iv, 4>& src) const {
  const bool unorm8 = s_.framebuffer.color == scene::ColorFormat::rgba8;
  const bool mask[4] = {st.write_mask.r, st.write_mask.g, st.write_mask.b, st.write_mask.a};
  std::array<Iv, 4> b = src;
  if (st.blend) {
    // blend_iv is inclusion-isotone, so the result lies inside step()'s.
    std::array<Iv, 4> dst;
    for (int k = 0; k < 4; ++k) dst[k] = px.color(k);
    b = blend_iv(*st.blend, src, dst, unorm8, p_.blend_lsb_error, p_.blend_flushes_denormals);
  }
  std::array<Iv, 4> out;
  for (int k = 0; k < 4; ++k) {
    if (!mask[k]) continue;
    out[k] = unorm8 ? to_unorm(b[k], 8, p_.unorm)
                    : (b[k].finite() ? to_float32(b[k], UnormRounding::either_neighbour) : Iv::entire());
    if (!(out[k].lo <= out[k].hi)) return false;
  }
  for (int k = 0; k < 4; ++k)
    if (mask[k]) px.set_color(k, out[k]);
  return true;
}

// FastVaryings's narrowed varyings at (x, y), lit (phong_lit) and output (lit_output): each
// varying is v_k +- (budget - slop), rounded inwards, with interpolate()'s budget computed as it
// computes it and shrunk by 2^-50 of itself for the rounding of this copy.
bool SceneOracle::FastVaryings::weights(const FastSetup& f, double X, double Y, double& w1, double& w2) const {
  if (cut) {
    f.cut_weights_at(X, Y, w1, w2);
  } else if (perspective) {
    double m1, m2;
    f.persp_weights(X, Y, 0, 0, w1, w2, m1, m2);
  } else {
    w1 = f.bary0[1] + f.bary_dx[1] * X + f.bary_dy[1] * Y;
    w2 = f.bary0[2] + f.bary_dx[2] * X + f.bary_dy[2] * Y;
  }
  return w1 >= -kTiny && w2 >= -kTiny && w1 <= 1 + kTiny && w2 <= 1 + kTiny;
}

bool SceneOracle::fast_phong_color(int pi, std::int32_t x, std::int32_t y, std::array<Iv, 4>& out) const {
  const FastSetup& f = fast_[std::size_t(pi)];
  const FastVaryings& ph = varyings_fast_[std::size_t(f.varyings)];
  const double pos = std::abs(x + 0.5) + std::abs(y + 0.5);
  double w1, w2;
  if (!ph.narrows || !ph.weights(f, x, y, w1, w2)) return false;
  std::array<Iv, 10> v;
  for (std::size_t k = 0; k < 10; ++k) {
    const double budget = attribute_budget(ph.fmax[k], ph.G[k], pos);
    const double h = budget * (1 - 0x1p-50) - ph.slop[k];
    if (!(h >= 0)) return false;
    const double c = ph.v0[k] + w1 * ph.d1[k] + w2 * ph.d2[k];
    const double lo = up(c - h), hi = down(c + h);
    if (!(lo <= hi)) return false;
    v[k] = Iv(lo, hi);
  }
  // normalize(0) differs from a wider argument's (normalize_iv): leave that to evaluate().
  if (v[3].lo == 0 && v[3].hi == 0 && v[4].lo == 0 && v[4].hi == 0 && v[5].lo == 0 && v[5].hi == 0) return false;
  out = lit_output(phong_lit(pi, v));
  for (const Iv& c : out)
    if (!(c.lo <= c.hi)) return false;
  return true;
}

bool SceneOracle::FastVaryings::instance(const FastSetup& f, double X, double Y, bool reference, Mr* out) const {
  double w1, w2;
  if (!weights(f, X, Y, w1, w2)) return false;
  for (std::size_t k = 0; k < n; ++k) {
    const double c = v0[k] + w1 * d1[k] + w2 * d2[k];
    out[k] = {c, slop[k]};
    if (reference) out[k] = mr::from_range(double(float(mr::lower(out[k]))), double(float(mr::upper(out[k]))));
  }
  return true;
}

// FastVaryings's instance at (x, y), lit as phong_lit lights it (normal, k_a / k_d, alpha) in
// doubles (shade_point), then output and converted as fast_instance_codes does.
bool SceneOracle::fast_phong_point(int pi, std::int32_t x, std::int32_t y, const scene::State& st,
                                   FastPixel& px) const {
  const FastSetup& f = fast_[std::size_t(pi)];
  std::array<Mr, 10> v;
  if (!varyings_fast_[std::size_t(f.varyings)].instance(f, x, y, p_.attribute_rounds_to_float, v.data())) return false;
  const Prim& t = prims_[std::size_t(pi)];
  const scene::Draw& d = s_.draws[std::size_t(t.draw)];
  const LightingIv& lm = lighting_[std::size_t(t.draw)];
  Mr3 N;
  if (has_vertex_normals(d)) {
    if (!normalize_point({v[3], v[4], v[5]}, N)) return false;
  } else {
    const Iv3& fn = setup_[std::size_t(pi)].face_normal;
    N = {pick_mr(fn[0]), pick_mr(fn[1]), pick_mr(fn[2])};
  }
  Mr3 ka, kd;
  Mr alpha{double(lm.material.alpha), 0};
  for (std::size_t k = 0; k < 3; ++k)
    ka[k] = {double(lm.material.ambient[k]), 0}, kd[k] = {double(lm.material.diffuse[k]), 0};
  if (d.vertices.color.size() == d.vertices.position.size()) {
    for (std::size_t k = 0; k < 3; ++k) ka[k] = kd[k] = v[6 + k];
    alpha = mr::mul(alpha, v[9]);
  }
  Mr3 I;
  if (!shade_point(lm, {v[0], v[1], v[2]}, N, ka, kd, I)) return false;
  std::array<double, 4> zl, zh;
  mr::bounds(std::array<Mr, 4>{I[0], I[1], I[2], alpha}, zl, zh);
  return fast_instance_codes(zl, zh, x, y, st, px);
}

// The instance's (s, t) at (x, y) (FastVaryings::instance; the reference's rounded to float as
// tex_varying rounds them), sampled at evaluate()'s lambda (sample_point) and replaced
// (apply_texture_function_iv), then output and converted as fast_instance_codes does.
bool SceneOracle::fast_tex_point(int pi, std::int32_t x, std::int32_t y, const scene::State& st, FastPixel& px) {
  const FastSetup& f = fast_[std::size_t(pi)];
  std::array<Mr, 2> v;
  if (!varyings_fast_[std::size_t(f.varyings)].instance(f, x, y, p_.attribute_rounds_to_float, v.data())) return false;
  PointSamples tex;
  const TextureDraw& td = *tex_[std::size_t(prims_[std::size_t(pi)].draw)];
  // evaluate()'s own lambda (memoised per quad), where the choice depends on it.
  const Iv lambda = lambda_free(td) ? Iv(0) : tex_lod(pi, x, y);
  const int n = sample_point(td, v[0], v[1], lambda, p_, tex);
  if (n == 0) return false;
  std::array<double, 4> zl, zh;
  if (tex.blend) {
    // Every value between the candidates, channel by channel: from the least to the greatest.
    zl.fill(INFINITY), zh.fill(-INFINITY);
    for (int i = 0; i < n; ++i)
      for (std::size_t k = 0; k < 4; ++k) {
        const Mr& c = tex.value[std::size_t(i)][k];
        zl[k] = std::min(zl[k], mr::upper(c)), zh[k] = std::max(zh[k], mr::lower(c));
      }
    return fast_instance_codes(zl, zh, x, y, st, px);
  }
  // Discrete texels: each a state of its own.
  for (int i = 0; i < n; ++i) {
    mr::bounds(tex.value[std::size_t(i)], zl, zh);
    if (fast_instance_codes(zl, zh, x, y, st, px)) return true;
  }
  return false;
}

// An instance's output colour, each channel admitted from its least value z_lo to its greatest
// z_hi (one value: z_lo = z_hi), known by zl >= z_lo and zh <= z_hi (v + r and v - r of the
// midpoint-radius values), converted as the shader's output (rounded to float: to nearest for
// the reference, else either neighbour: lit_output, textured_output) and stored in UNORM8
// without blending (fast_write). With C([a, b]) = [L(a), U(b)] monotone and contiguous,
// [L(zl), U(zh)] lies inside [L(z_lo), U(z_hi)], what the values convert to, so inside what
// evaluate() converts (docs/oracles.md "Speed"). Set on `px` where they hold the hint's value at
// (x, y), every written channel; false otherwise (px untouched).
bool SceneOracle::fast_instance_codes(const std::array<double, 4>& zl, const std::array<double, 4>& zh, std::int32_t x,
                                      std::int32_t y, const scene::State& st, FastPixel& px) const {
  const bool reference = p_.attribute_rounds_to_float;
  const UnormRounding rr = reference ? UnormRounding::nearest : UnormRounding::either_neighbour;
  const auto code = [&](double z) { return to_unorm(to_float32(Iv(z), rr), 8, p_.unorm); };
  const bool mask[4] = {st.write_mask.r, st.write_mask.g, st.write_mask.b, st.write_mask.a};
  const std::uint8_t* h = hint8_ + 4 * (std::size_t(y) * s_.framebuffer.width + std::size_t(x));
  std::array<Iv, 4> codes;
  for (std::size_t k = 0; k < 4; ++k) {
    if (!mask[k]) continue;
    if (!(std::isfinite(zl[k]) && std::isfinite(zh[k]))) return false;
    if (!quick_unorm(zl[k], zh[k], 255, true, p_.unorm, codes[k])) codes[k] = Iv(code(zl[k]).lo, code(zh[k]).hi);
    if (!(codes[k].lo <= double(h[k]) && double(h[k]) <= codes[k].hi)) return false;
  }
  for (std::size_t k = 0; k < 4; ++k)
    if (mask[k]) px.set_color(int(k), codes[k]);
  px.instance = true;
  return true;
}

namespace {
// The range of a double expression over a block's integer pixels. a + bx X + by Y, evaluated as
// written: each operation is monotone in each operand (IEEE rounding is monotone) and bx, by
// keep their signs, so the value is monotone in X and in Y and its extremes lie at corners.
struct Span {
  double lo, hi;
};
inline Span plane_span(double a, double bx, double by, const PixelBox& b) {
  const double X0 = b.x0, X1 = b.x1 - 1, Y0 = b.y0, Y1 = b.y1 - 1;
  const double xl = bx >= 0 ? X0 : X1, xh = bx >= 0 ? X1 : X0;
  const double yl = by >= 0 ? Y0 : Y1, yh = by >= 0 ? Y1 : Y0;
  return {a + bx * xl + by * yl, a + bx * xh + by * yh};
}
inline double abs_lo(Span s) { return s.lo > 0 ? s.lo : (s.hi < 0 ? -s.hi : 0.0); }
inline double abs_hi(Span s) { return std::max(std::abs(s.lo), std::abs(s.hi)); }
// The range of a * b for a, b >= 0 ranges.
inline Span mul_nonneg(Span a, Span b) { return {a.lo * b.lo, a.hi * b.hi}; }
// max(| |v| - m | - d, 0) over v in V, m in M (the spread weights' form): a lower bound.
inline double spread_lo(Span V, Span M, double d) {
  const Span t{abs_lo(V) - M.hi, abs_hi(V) - M.lo};
  return std::max(abs_lo(t) - d, 0.0);
}

// The narrowed conversion of [l, h] to 0..M (fast_block): [L, U] with L at or above to_unorm's
// lower end of l and U at or below its upper end of h (nearest: floor(v M + 1/2); either
// neighbour: floor(v M), ceil(v M)), both moved inwards by `margin` (units of the stored value),
// which exceeds the expressions' own rounding (and, with the reference's rounding to float
// first, that rounding's 2^-25 of [0, 1], 255 * 2^-25 < 2^-17 on the UNORM8 scale). The result
// is a subset of the conversion's image (possibly empty near a boundary: then fast_apply decides
// the pixel), so the containment argument of fast_apply carries over. False: a NaN end.
// The rounding offset and the margin are added as one constant (an exact sum), the form the
// kernel's vector lanes compute (fast_kernel.inc); M < 2^31, so 32-bit truncation suffices.
inline bool narrow_unorm(double l, double h, double M, double margin, bool nearest, double& L, double& U) {
  const double lc = std::min(std::max(l, 0.0), 1.0), hc = std::min(std::max(h, 0.0), 1.0);
  // Both in [-margin, M + 1]: truncation is floor there (towards zero above -1).
  L = double(std::int32_t(lc * M + ((nearest ? 0.5 : 0.0) + margin)));
  const double b = hc * M + (nearest ? 0.5 - margin : -margin);
  U = double(std::int32_t(b));
  if (!nearest && U < b) U += 1;  // ceil (b >= -margin)
  return (l == l) & (h == h);
}

}  // namespace

// fast_apply's budgets over a block: every term evaluated with the per-pixel expression (same
// operations, same order) on bounds of its inputs over the block, so by the monotonicity of
// each operation the result is at most the per-pixel value at every pixel of the block. A
// smaller budget narrows the history to a subset, which stays admissible (envelope.hpp).
bool SceneOracle::FastSetup::block_budget(const PrimSetup& su, const PixelBox& b, BlockBudget& out) const {
  const double S = su.box.S;
  // pos = |x + 1/2| + |y + 1/2| (exact).
  const double pmin = abs_lo({b.x0 + 0.5, b.x1 - 1 + 0.5}) + abs_lo({b.y0 + 0.5, b.y1 - 1 + 0.5});
  // box_spread's H_k = bu |YS - cy| + bw |XS - cx| + b0 (bu, bw, b0 >= 0).
  Span H[3] = {{0, 0}, {0, 0}, {0, 0}};
  // The instance's barycentrics over the block.
  Span bs[3];
  for (int j = 0; j < 3; ++j) bs[j] = plane_span(bary0[j], bary_dx[j], bary_dy[j], b);
  const Span r0 = bs[0], r1 = bs[1], r2 = bs[2];
  if (boxed) {
    const double XS0 = double(b.x0) * S + S / 2, XS1 = double(b.x1 - 1) * S + S / 2;
    const double YS0 = double(b.y0) * S + S / 2, YS1 = double(b.y1 - 1) * S + S / 2;
    for (int k = 1; k < 3; ++k) {
      const Span dy{YS0 - box_cy[k], YS1 - box_cy[k]}, dx{XS0 - box_cx[k], XS1 - box_cx[k]};
      H[k] = {box_row[k] * abs_lo(dy) + box_col[k] * abs_lo(dx) + box_const[k],
              box_row[k] * abs_hi(dy) + box_col[k] * abs_hi(dx) + box_const[k]};
      // box_spread's linearised part over the block, and the smaller of the two.
      double lo = 0, hi = 0;
      for (int j = 0; j < 3; ++j) lo += abs_lo(bs[j]) * lin_w[k][j], hi += abs_hi(bs[j]) * lin_w[k][j];
      H[k] = {std::min(H[k].lo, std::max(0.0, lo - lin_slack[k])), std::min(H[k].hi, std::max(0.0, hi - lin_slack[k]))};
    }
  }
  if (depth_on) {
    const Span z = plane_span(depth0, depth_dx, depth_dy, b);
    const double zmag = std::max(abs_lo(z) - depth_slop, 0.0);
    double err = depth_budget_rel * (zmag + depth_budget_grad * pmin);
    err += depth_budget_lsb;
    err += H[1].lo * std::abs(depth_d1) + H[2].lo * std::abs(depth_d2);
    if (depth_spreads)
      err += depth_radius[0] + spread_lo(r1, H[1], bary_error[1]) * depth_radius[1] +
             spread_lo(r2, H[2], bary_error[2]) * depth_radius[2];
    out.ez = err;
    if (!std::isfinite(err)) return false;
  }
  // The weights' spread m_k and the spread weights l_k.
  double m1 = H[1].lo, m2 = H[2].lo, l1 = 0, l2 = 0;
  if (mode == 1) {
    if (color_spreads) l1 = spread_lo(r1, H[1], bary_error[1]), l2 = spread_lo(r2, H[2], bary_error[2]);
  } else {
    // persp_weights: n_k = r_k q_k (q_k > 0), inv = 1 / (n0 + n1 + n2), w_k = n_k inv.
    const Span n0{r0.lo * inv_w[0], r0.hi * inv_w[0]}, n1{r1.lo * inv_w[1], r1.hi * inv_w[1]},
        n2{r2.lo * inv_w[2], r2.hi * inv_w[2]};
    const Span sum{n0.lo + n1.lo + n2.lo, n0.hi + n1.hi + n2.hi};
    if (!(sum.lo > 0) || !std::isfinite(sum.hi)) return false;
    const Span inv{1 / sum.hi, 1 / sum.lo};
    const auto weight = [&](Span n) {
      return Span{n.lo >= 0 ? n.lo * inv.lo : n.lo * inv.hi, n.hi >= 0 ? n.hi * inv.hi : n.hi * inv.lo};
    };
    const Span w1 = weight(n1), w2 = weight(n2);
    Span M1{0, 0}, M2{0, 0};
    if (boxed) {
      // m_k = K_k e_k inv (1 - e_k) (1 - 2^-40), e_k = H_k q_k inv, K1 = n0 + n2, K2 = n0 + n1;
      // a pixel whose m1 or m2 leaves [0, 1] takes m1 = m2 = 0.
      const Span K1{n0.lo + n2.lo, n0.hi + n2.hi}, K2{n0.lo + n1.lo, n0.hi + n1.hi};
      const Span e1 = mul_nonneg({H[1].lo * inv_w[1], H[1].hi * inv_w[1]}, inv);
      const Span e2 = mul_nonneg({H[2].lo * inv_w[2], H[2].hi * inv_w[2]}, inv);
      bool valid = K1.lo >= 0 && K2.lo >= 0 && e1.hi <= 1 && e2.hi <= 1;
      if (valid) {
        const auto m = [&](Span K, Span e) {
          const Span one_minus{1 - e.hi, 1 - e.lo};
          const Span a = mul_nonneg(mul_nonneg(mul_nonneg(K, e), inv), one_minus);
          return Span{a.lo * (1 - 0x1p-40), a.hi * (1 - 0x1p-40)};
        };
        M1 = m(K1, e1), M2 = m(K2, e2);
        valid = M1.hi <= 1 && M2.hi <= 1;
      }
      if (!valid) {
        // Zeroed at some pixels: m_k in [0, 1].
        M1 = {0, 1}, M2 = {0, 1};
      }
    }
    m1 = M1.lo, m2 = M2.lo;
    if (color_spreads) l1 = spread_lo(w1, M1, weight_error), l2 = spread_lo(w2, M2, weight_error);
  }
  for (int k = 0; k < 4; ++k) {
    double err =
        su.color_err0[k] + su.color_err_pos[k] * pmin + m1 * std::abs(persp_d1[k]) + m2 * std::abs(persp_d2[k]);
    err += color_radius0[k] + l1 * color_radius1[k] + l2 * color_radius2[k];
    out.ec[std::size_t(k)] = err;
    if (!std::isfinite(err)) return false;
  }
  return true;
}

// The kernel (fast_block), compiled twice from one source: for the x86-64 baseline (SSE2) and,
// where the compiler can target it, for AVX2 (fast_block_wide; run where the CPU has it:
// kernel_isa()). Both compute the same values (FastPath tests compare them).
#define RP_KERNEL_NAME fast_block
#define RP_KERNEL_NS kernel_baseline
#define RP_KERNEL_AVX2 0
#include "oracles/fast_kernel.inc"
#undef RP_KERNEL_NAME
#undef RP_KERNEL_NS
#undef RP_KERNEL_AVX2
#if RP_WIDE_KERNEL
#pragma GCC push_options
#pragma GCC target("avx2")
#define RP_KERNEL_NAME fast_block_wide
#define RP_KERNEL_NS kernel_avx2
#define RP_KERNEL_AVX2 1
#include "oracles/fast_kernel.inc"
#undef RP_KERNEL_NAME
#undef RP_KERNEL_NS
#undef RP_KERNEL_AVX2
#pragma GCC pop_options
#else
template <int kMode, bool kDepth>
void SceneOracle::fast_block_wide(int pi, const PixelBox& b, FastPixel* band, std::int32_t y0, bool count,
                                  std::uint16_t mask) {
  fast_block<kMode, kDepth>(pi, b, band, y0, count, mask);
}
#endif

namespace {
bool cpu_has_avx2() {
#if RP_WIDE_KERNEL
  // Called from a static initialiser: the CPU model may not be set up yet (GCC's manual).
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2");
#else
  return false;
#endif
}
std::atomic<KernelIsa> g_kernel_isa{cpu_has_avx2() ? KernelIsa::avx2 : KernelIsa::baseline};
}  // namespace

bool kernel_isa_available(KernelIsa isa) { return isa == KernelIsa::baseline || cpu_has_avx2(); }
KernelIsa kernel_isa() { return g_kernel_isa.load(std::memory_order_relaxed); }
KernelIsa set_kernel_isa(KernelIsa isa) {
  if (!kernel_isa_available(isa)) isa = KernelIsa::baseline;
  g_kernel_isa.store(isa, std::memory_order_relaxed);
  return isa;
}

// The band is written for every pixel: keep a history in 48 bytes.
static_assert(sizeof(FastPixel) == 48);

FastPixel SceneOracle::clear_history() const {
  FastPixel init;
  for (int k = 0; k < 4; ++k) init.set_color(k, clear_.color[std::size_t(k)]);
  init.set_depth(clear_.depth);
  return init;
}

// One binned primitive's visit of a band (fast_band): the tile's rectangle it may reach, its 8x8
// quarters and their 4x4 blocks, each level testing only the edges its parent left open; a
// decided block, or a 4x4 one, is visited pixel by pixel (or, for fast_block triangles, whole).
class SceneOracle::BandVisit {
 public:
  BandVisit(SceneOracle& o, int i, std::vector<FastPixel>& out, std::int32_t y0)
      : o_(o),
        i_(i),
        t_(o.prims_[std::size_t(i)]),
        g_(o.geo_[std::size_t(t_.draw)]),
        sure_(t_.kind == PrimKind::triangle ? t_.must_box : g_.rect_must),
        fs_(o.fast_[std::size_t(i)]),
        ef_(o.edges_[std::size_t(i)]),
        out_(out),
        y0_(y0),
        W_(std::int32_t(o.s_.framebuffer.width)),
        fast_(fs_.mode != 0),
        uncapped_(fast_ && t_.cap_cull_only),
        wide_(kernel_isa() == KernelIsa::avx2),
        S_(std::ldexp(1.0, o.p_.subpixel_bits)),
        Si_(std::int64_t(1) << o.p_.subpixel_bits) {}

  void run(const PixelBox& R) {
    if (t_.kind != PrimKind::triangle) return visit(R, Cover::must, 7);  // every pixel of its rectangle
    descend(R, 7, kTile);
  }

 private:
  void descend(const PixelBox& r, unsigned edges, std::int32_t size) {
    const Cover c = block_cover(r, edges);
    if (c != Cover::may || size <= 4) return visit(r, c, edges);
    const std::int32_t h = size / 2;
    for (std::int32_t y = r.y0; y < r.y1; y += h)
      for (std::int32_t x = r.x0; x < r.x1; x += h)
        descend(PixelBox{x, y, std::min(r.x1, x + h), std::min(r.y1, y + h)}, edges, h);
  }

  // The block's verdict (EdgeFilter::block, unstable_block for an unstable triangle: may where
  // the filter does not apply); `edges`: those it leaves open over b. A fast-class triangle capped only for culling
  // draws where every candidate covers (each candidate's verdict, before the cap).
  Cover block_cover(const PixelBox& b, unsigned& edges) const {
    if (ef_.unstable) return ef_.unstable_block(b, S_);
    const Cover c = ef_.block(b, S_, edges);
    return c == Cover::must && !uncapped_ && t_.cap_may ? Cover::may : c;
  }

  // A filtered verdict counted and capped as classify(_unbounded)'s.
  Cover counted(Cover f, bool exact) {
    ++(exact ? o_.coverage_stats.samples_exact : o_.coverage_stats.samples_fast);
    return f == Cover::must && !uncapped_ && t_.cap_may ? Cover::may : f;
  }

  // classify(_unbounded)'s verdict at a pixel, the filtered test first: the filter's where it
  // decides every edge, else the exact evaluation of the edges it leaves undecided
  // (EdgeFilter::sample_exact).
  Cover sample_cover(std::int32_t x, std::int32_t y, unsigned edges) {
    if (ef_.ok && t_.bbox.contains(x, y)) {
      bool exact;
      const Cover f =
          ef_.sample_exact(t_, std::int64_t(x) * Si_ + Si_ / 2, std::int64_t(y) * Si_ + Si_ / 2, o_.p_, exact, edges);
      return counted(f, exact);
    }
    if (ef_.unstable && t_.bbox.contains(x, y)) {
      bool exact;
      const Cover f =
          ef_.unstable_exact(t_, std::int64_t(x) * Si_ + Si_ / 2, std::int64_t(y) * Si_ + Si_ / 2, o_.p_, exact);
      return counted(f, exact);
    }
    return (uncapped_ ? classify_unbounded(t_, x, y, o_.p_, o_.coverage_stats, &ef_)
                      : classify(t_, x, y, o_.p_, o_.coverage_stats, &ef_))
        .cover;
  }

  // sample_cover's verdict from the pixel's filter state (EdgeFilter::block_states).
  Cover state_cover(std::uint8_t st, std::int32_t x, std::int32_t y) {
    if (st & EdgeFilter::kSurelyOut) return counted(Cover::must_not, false);
    if (st == 0) return counted(Cover::must, false);
    bool exact = false;
    const Cover f =
        EdgeFilter::exact_edges(t_, std::int64_t(x) * Si_ + Si_ / 2, std::int64_t(y) * Si_ + Si_ / 2, o_.p_, st, exact);
    return counted(f, exact);
  }

  void run_block(const PixelBox& b, bool count, std::uint16_t m) {
    FastPixel* band = out_.data();
    if (wide_) {
      if (fs_.mode == 1)
        fs_.depth_on ? o_.fast_block_wide<1, true>(i_, b, band, y0_, count, m)
                     : o_.fast_block_wide<1, false>(i_, b, band, y0_, count, m);
      else
        fs_.depth_on ? o_.fast_block_wide<2, true>(i_, b, band, y0_, count, m)
                     : o_.fast_block_wide<2, false>(i_, b, band, y0_, count, m);
    } else if (fs_.mode == 1) {
      fs_.depth_on ? o_.fast_block<1, true>(i_, b, band, y0_, count, m)
                   : o_.fast_block<1, false>(i_, b, band, y0_, count, m);
    } else {
      fs_.depth_on ? o_.fast_block<2, true>(i_, b, band, y0_, count, m)
                   : o_.fast_block<2, false>(i_, b, band, y0_, count, m);
    }
  }

  FastPixel& at(std::int32_t x, std::int32_t y) {
    return out_[std::size_t(y - y0_) * std::size_t(W_) + std::size_t(x)];
  }

  // A block with its verdict: a surely covered fast_block block inside the draw's sure rectangle
  // whole; else pixel by pixel (the MUST pixels of a block of at most 4x4 to fast_block together,
  // one budget). Pixels a primitive outside the fast class may cover go to evaluate().
  void visit(const PixelBox& b, Cover block, unsigned edges) {
    if (block == Cover::must_not) return;
    if (fast_ && fs_.block && block == Cover::must && sure_.contains(b.x0, b.y0) &&
        sure_.contains(b.x1 - 1, b.y1 - 1)) {
      run_block(b, true, 0);
      return;
    }
    const bool small = b.x1 - b.x0 <= 4 && b.y1 - b.y0 <= 4;
    std::uint16_t must = 0;
    // An undecided block's filter states, all its centres at once (EdgeFilter::block_states).
    std::uint8_t states[16];
    const bool by_states = block == Cover::may && small && ef_.ok;
    if (by_states) ef_.block_states(b, S_, edges, states);
    for (std::int32_t y = b.y0; y < b.y1; ++y)
      for (std::int32_t x = b.x0; x < b.x1; ++x) {
        FastPixel& px = at(x, y);
        if (!px.single && px.may_prim < 0) continue;
        Cover c = block;
        if (c == Cover::may) {
          c = by_states && t_.bbox.contains(x, y) ? state_cover(states[(y - b.y0) * (b.x1 - b.x0) + (x - b.x0)], x, y)
                                                  : sample_cover(x, y, edges);
        } else if (fast_) {
          ++o_.coverage_stats.samples_fast;
        }
        if (c == Cover::must_not) continue;
        if (!visit_pixel(px, x, y, c)) continue;
        if (small)
          must |= std::uint16_t(1u << ((y - b.y0) * 4 + (x - b.x0)));
        else
          run_block(PixelBox{x, y, x + 1, y + 1}, false, 0);
      }
    if (must) run_block(b, false, must);
  }

  // The fragment at one pixel with its verdict c: kept pending, applied, or the pixel left to
  // evaluate(). True: a MUST pixel for fast_block (the caller's to run).
  bool visit_pixel(FastPixel& px, std::int32_t x, std::int32_t y, Cover c) {
    const bool sure = sure_.contains(x, y);
    if (!px.single) {
      // A second MAY fragment after the pending one stays pending too (FastPixel::may_next); a
      // MUST one takes the pending ones in one chosen way and the pass goes on (resolve_pending);
      // anything else: evaluate() decides.
      if (fast_ && c == Cover::may && sure && px.may_next == 0 && i_ - px.may_prim < 32768) {
        px.may_next = std::int16_t(i_ - px.may_prim);
        return false;
      }
      if (c != Cover::must || !o_.resolve_pending(px, x, y)) {
        px.may_prim = -1;
        return false;
      }
    }
    if (fast_ && c == Cover::may && sure && !px.chosen) {
      // The sample may or may not be covered: the history so far is the pixel's without the
      // fragment; the judge computes the one with it (may_alternative).
      px.single = false;
      px.may_prim = i_;
      return false;
    }
    if (fast_ && fs_.block && c == Cover::must && sure) return true;  // counted by visit()
    if (!fast_ || c != Cover::must || !sure || !o_.fast_apply(i_, x, y, px)) px.single = false;
    return false;
  }

  SceneOracle& o_;
  const int i_;
  const Prim& t_;
  const DrawGeometry& g_;
  const PixelBox& sure_;  // where a MUST may stand: the triangle's must_box, else the draw's rect_must
  const FastSetup& fs_;
  const EdgeFilter& ef_;
  std::vector<FastPixel>& out_;
  const std::int32_t y0_, W_;
  const bool fast_, uncapped_, wide_;
  const double S_;
  const std::int64_t Si_;
};

// The rectangle of primitive i in tile (tx, band from y0) that the pass visits.
PixelBox SceneOracle::band_reach(int tx, int i, std::int32_t y0) const {
  const std::int32_t W = std::int32_t(s_.framebuffer.width), H = std::int32_t(s_.framebuffer.height);
  const Prim& t = prims_[std::size_t(i)];
  const DrawGeometry& g = geo_[std::size_t(t.draw)];
  const PixelBox tile{tx * kTile, y0, std::min(W, tx * kTile + kTile), std::min(H, y0 + kTile)};
  return tile.meet(t.bbox).meet(may_rect(g, t));
}

// The band's rows set to the clear history: every pixel, or with `reach` each row's span of
// pixels some primitive may reach (only those are filled and read).
void SceneOracle::clear_band(std::int32_t y0, std::vector<FastPixel>& out, RowSpan* reach) const {
  const std::int32_t W = std::int32_t(s_.framebuffer.width), H = std::int32_t(s_.framebuffer.height);
  const std::int32_t y1 = std::min(H, y0 + kTile);
  const int ty = y0 / kTile;
  const FastPixel init = clear_history();
  if (!reach) {
    for (std::int32_t y = y0; y < y1; ++y) std::fill_n(out.begin() + std::ptrdiff_t(y - y0) * W, W, init);
    return;
  }
  for (std::int32_t y = y0; y < y0 + kTile; ++y) reach[y - y0] = {W, W};
  for (int tx = 0; tx < tiles_x_ && y0 >= 0 && y0 < H; ++tx)
    for (int i : bin(std::size_t(ty) * std::size_t(tiles_x_) + std::size_t(tx))) {
      const PixelBox R = band_reach(tx, i, y0);
      if (R.empty()) continue;
      for (std::int32_t y = R.y0; y < R.y1; ++y) {
        RowSpan& r = reach[y - y0];
        if (r.x0 >= r.x1)
          r = {R.x0, R.x1};
        else
          r.x0 = std::min(r.x0, R.x0), r.x1 = std::max(r.x1, R.x1);
      }
    }
  for (std::int32_t y = y0; y < y1; ++y) {
    const RowSpan& r = reach[y - y0];
    if (r.x0 < r.x1)
      std::fill(out.begin() + std::ptrdiff_t(y - y0) * W + r.x0, out.begin() + std::ptrdiff_t(y - y0) * W + r.x1, init);
  }
}

void SceneOracle::fast_band(std::int32_t y0, std::vector<FastPixel>& out, RowSpan* reach) {
  const std::int32_t H = std::int32_t(s_.framebuffer.height);
  out.resize(std::size_t(s_.framebuffer.width) * kTile);
  clear_band(y0, out, reach);
  if (!(y0 >= 0 && y0 < H)) return;
  // Tile by tile, each tile's primitives in order, like a renderer.
  const int ty = y0 / kTile;
  for (int tx = 0; tx < tiles_x_; ++tx)
    for (int i : bin(std::size_t(ty) * std::size_t(tiles_x_) + std::size_t(tx))) {
      const PixelBox R = band_reach(tx, i, y0);
      if (!R.empty()) BandVisit(*this, i, out, y0).run(R);
    }
}

bool SceneOracle::resolve_pending(FastPixel& px, std::int32_t x, std::int32_t y) {
  if (px.single) return true;
  if (px.may_prim < 0) return false;
  if (px.may_next == 0) {
    px.single = true, px.may_prim = -1, px.chosen = true;  // the fragment not covering
    return true;
  }
  FastPixel first;
  if (!may_alternative(px, x, y, first, 0)) {
    px.may_prim = -1;
    return false;
  }
  px = first;  // the first alone
  px.chosen = true;
  return true;
}

int SceneOracle::fast_histories(const FastPixel& px, std::int32_t x, std::int32_t y, FastPixel (&scratch)[2],
                                const FastPixel* (&out)[2]) {
  if (px.may_prim < 0) return 0;
  int n = 0;
  // One pending fragment: the history without it and the one with it, both or neither (then
  // evaluate() decides). Two: each of them alone.
  if (px.may_next == 0) out[n++] = &px;
  for (int which = 0; which < (px.may_next > 0 ? 2 : 1); ++which)
    if (may_alternative(px, x, y, scratch[which], which)) out[n++] = &scratch[which];
  if (px.may_next == 0 && n < 2) return 0;
  return n;
}

bool SceneOracle::may_alternative(const FastPixel& before, std::int32_t x, std::int32_t y, FastPixel& out, int which) {
  if (before.may_prim < 0 || (which != 0 && (which != 1 || before.may_next <= 0))) return false;
  const std::int64_t prim = std::int64_t(before.may_prim) + (which ? before.may_next : 0);
  if (std::size_t(prim) >= prims_.size()) return false;
  out = before;
  out.single = true;
  out.may_prim = -1, out.may_next = 0;
  return fast_apply(int(prim), x, y, out);
}

}  // namespace rasterproof::oracles
