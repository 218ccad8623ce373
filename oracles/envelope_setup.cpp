// The SceneOracle's set-up (envelope.hpp), in named steps: the scene's primitives from the
// coverage oracle's set-up (primitive_setup.cpp), which textured draws are bounded how, the
// depth bias of each primitive, the interpolation constants of each triangle, flat lighting,
// the clear state, the binning of primitives into tiles, the fast pass's constants
// (fast_pass.cpp) and the filtered edge tests.
#include <algorithm>
#include <cmath>
#include <vector>

#include "oracles/envelope.hpp"
#include "oracles/fast_pass.hpp"
#include "oracles/interval_fragment_ops.hpp"
#include "oracles/lighting.hpp"
#include "oracles/texture_envelope.hpp"
#include "scene/passes.hpp"

namespace rasterproof::oracles {

namespace {

constexpr int kTile = kEnvelopeTile;  // binning tile, pixels

// The depth slope m of one triangle over every candidate position (primsrast.adoc §Depth Bias
// Computation): sqrt((dz/dx)^2 + (dz/dy)^2), or with a device's latitude also max(|dz/dx|,
// |dz/dy|). `proper` false when the triangle has zero area for every candidate. `unsnapped`:
// the window positions are candidates too (InterpolationPositions::snapped_or_unsnapped).
Iv bias_slope(const ScreenVertex& a, const ScreenVertex& b, const ScreenVertex& c, const PrecisionProfile& p,
              bool& proper) {
  const double S = std::ldexp(1.0, p.subpixel_bits);
  const bool unsnapped = p.positions == InterpolationPositions::snapped_or_unsnapped;
  const ScreenVertex* v[3] = {&a, &b, &c};
  std::array<Iv, 3> X, Y;
  for (int i = 0; i < 3; ++i) {
    X[i] = Iv(double(v[i]->xlo) / S, double(v[i]->xhi) / S);
    Y[i] = Iv(double(v[i]->ylo) / S, double(v[i]->yhi) / S);
    if (unsnapped) X[i] = hull(X[i], v[i]->wx), Y[i] = hull(Y[i], v[i]->wy);
  }
  const Iv dx1 = X[1] - X[0], dy1 = Y[1] - Y[0], dx2 = X[2] - X[0], dy2 = Y[2] - Y[0];
  const Iv dz1 = v[1]->z - v[0]->z, dz2 = v[2]->z - v[0]->z;
  const Iv det = dx1 * dy2 - dx2 * dy1;
  proper = !(det.lo == 0 && det.hi == 0);
  const Iv dzdx = (dz1 * dy2 - dz2 * dy1) / det, dzdy = (dx1 * dz2 - dx2 * dz1) / det;
  const Iv m_exact = sqrt(dzdx * dzdx + dzdy * dzdy);
  return p.depth_bias_slope_exact ? m_exact : hull(m_exact, max(abs(dzdx), abs(dzdy)));
}

// The polygon's distinct vertices over its pieces prims[i0, i1) (a piece has the fan's first
// vertex and two neighbours).
std::vector<const ScreenVertex*> polygon_vertices(const std::vector<Prim>& prims, std::size_t i0, std::size_t i1) {
  std::vector<const ScreenVertex*> pv;
  for (std::size_t i = i0; i < i1; ++i)
    for (const ScreenVertex& v : prims[i].v) {
      bool seen = false;
      for (const ScreenVertex* q : pv)
        seen = seen || (q->xlo == v.xlo && q->xhi == v.xhi && q->ylo == v.ylo && q->yhi == v.yhi && q->z.lo == v.z.lo &&
                        q->z.hi == v.z.hi);
      if (!seen) pv.push_back(&v);
    }
  return pv;
}

// The minimum resolvable difference r of a d32f attachment: 2^(e - 23) for the largest exponent
// e of the polygon's z_f (primsrast.adoc §Depth Bias Computation), over every candidate.
Iv d32f_bias_unit(const std::vector<Prim>& prims, std::size_t i0, std::size_t i1,
                  const std::vector<const ScreenVertex*>& pv) {
  double zmax_lo = 0, zmax_hi = 0;
  for (const ScreenVertex* v : pv) {
    const double lo = v->z.lo > 0 ? v->z.lo : (v->z.hi < 0 ? -v->z.hi : 0);
    zmax_lo = std::max(zmax_lo, lo), zmax_hi = std::max(zmax_hi, v->z.mag());
  }
  // Cut at the guard band or w plane: a device's own cut lies anywhere from the viewport's planes
  // to the original vertex (seed mixture-1277: the reference does not clip there and takes e from
  // the original vertex's z).
  for (std::size_t i = i0; i < i1; ++i)
    if (prims[i].guard_cut) zmax_lo = 0, zmax_hi = std::max(zmax_hi, prims[i].zmax_unclipped);
  const auto expo = [](double z) {
    int e = -126;
    if (!(z < INFINITY)) return 127;  // unbounded: the largest exponent
    if (z > 0) std::frexp(z, &e), e -= 1;
    return std::max(e, -126);
  };
  return Iv(std::ldexp(1.0, expo(zmax_lo) - 23), std::ldexp(1.0, expo(zmax_hi) - 23));
}

// The lighting's light that is the scene's light `light` (the lights less the ambient ones)
// marked as the shadow map's.
void mark_shadowed_light(const scene::Scene& s, std::uint32_t light, LightingIv& lm) {
  const std::size_t k = scene::non_ambient_index(s, light);
  if (k < lm.lights.size()) lm.lights[k].shadowed = true;
}

// A depth envelope in stored units as the depth texture's texel: d16/d24 float(k / (2^n - 1)) of
// each end (the conversion is monotone), d32f the float.
Iv depth_texel(Iv k, scene::DepthFormat f) {
  if (f == scene::DepthFormat::d32f || !k.finite()) return k;
  const double scale = double((std::uint64_t(1) << unorm_bits(f)) - 1);
  return Iv(double(float(k.lo / scale)), double(float(k.hi / scale)));
}

}  // namespace

SceneOracle::SceneOracle(const scene::Scene& s, const PrecisionProfile& p, const PassTexels* passes, double latitude)
    : s_(s), p_(p) {
  latitude_ = latitude;
  passes_ = passes;
  if (!passes_ && !s.passes.empty()) {
    own_passes_ = pass_envelopes(s, p);
    passes_ = &own_passes_;
  }
  shader_flush_ = shader_precision(p).flush >= kFloatMinNormal;
  cut_viewport_ = setup::viewport_iv(scene::effective_viewport(s_));
  collect_prims();
  classify_textured_draws();
  set_depth_bias();
  interpolation_setup();
  lighting_setup();
  set_clear_state();
  bin_prims();
  fast_setup();
  edges_.resize(prims_.size());
  for (std::size_t i = 0; i < prims_.size(); ++i) edges_[i] = EdgeFilter::of(prims_[i]);
}

SceneOracle::~SceneOracle() = default;

PassTexels pass_envelopes(const scene::Scene& s, const PrecisionProfile& p) {
  PassTexels out;
  for (std::size_t i = 0; i < s.passes.size(); ++i) {
    const scene::Scene st = scene::stage(s, i);
    SceneOracle o(st, p, &out);
    const scene::Framebuffer& fb = st.framebuffer;
    const bool unorm8 = fb.color == scene::ColorFormat::rgba8;
    PassImage img;
    img.color.resize(std::size_t(fb.width) * fb.height);
    if (fb.depth != scene::DepthFormat::none) img.depth.resize(img.color.size());
    for (std::uint32_t y = 0; y < fb.height; ++y)
      for (std::uint32_t x = 0; x < fb.width; ++x) {
        const PixelEnvelope e = o.evaluate(std::int32_t(x), std::int32_t(y));
        const std::size_t i = std::size_t(y) * fb.width + x;
        for (std::size_t k = 0; k < 4; ++k) {
          const Iv c = e.color[k];
          img.color[i][k] = unorm8 ? outward(c.lo / 255, c.hi / 255) : c;
        }
        if (!img.depth.empty()) img.depth[i] = {depth_texel(e.depth, fb.depth), Iv(0), Iv(0), Iv(1)};
      }
    out[s.passes[i].name] = std::move(img);
  }
  return out;
}

// The coverage oracle's primitives of every draw, in draw order, as one list. Moved: the per-draw
// lists are not used again (only the draws' rectangles are); the first non-empty one as a whole
// (a Prim is large: no copy of a one-draw scene's list).
void SceneOracle::collect_prims() {
  geo_ = build_geometry(s_, p_, coverage_stats);
  std::size_t nprims = 0;
  for (const DrawGeometry& g : geo_) nprims += g.prims.size();
  prim_draw_.reserve(nprims);
  for (std::size_t d = 0; d < geo_.size(); ++d) {
    prim_draw_.insert(prim_draw_.end(), geo_[d].prims.size(), int(d));
    if (prims_.empty()) {
      prims_ = std::move(geo_[d].prims);
      prims_.reserve(nprims);
    } else {
      for (Prim& t : geo_[d].prims) prims_.push_back(std::move(t));
    }
    geo_[d].prims = {};
  }
}

// Texturing is bounded per sample (texture_envelope.hpp) for triangles (lit or not, any
// interpolation) and points, without anisotropy; with anisotropy by the format's range
// (implementation-dependent, texture_envelope.cpp). Lines (unmodelled_draws) per sample along the
// segment with any lambda, else by the draw's texel hull, as incomplete texture inputs.
void SceneOracle::classify_textured_draws() {
  tex_.assign(s_.draws.size(), std::nullopt);
  bump_.assign(s_.draws.size(), std::nullopt);
  shadow_.assign(s_.draws.size(), std::nullopt);
  for (std::size_t d = 0; d < s_.draws.size(); ++d) {
    const scene::Draw& dr = s_.draws[d];
    // A shadow map's depth (shadow.hpp): a pass's depth envelope, or the texture's texels.
    if (dr.shadow && dr.shading && dr.shading->model == scene::ShadingModel::phong)
      if (auto td = prepare_texture(s_, scene::shadow_binding(*dr.shadow), passes_))
        shadow_[d] = ShadowDraw{std::move(*td), scene::shadow_matrix_of(s_, *dr.shadow), dr.shadow->bias};
    // A bump map's heights (bump.hpp): Phong-lit draws with complete inputs; else (none) the
    // normal is any unit vector (bumped_normal).
    if (dr.bump && dr.shading && dr.shading->model == scene::ShadingModel::phong && setup::bump_inputs_complete(dr))
      if (auto td = prepare_texture(s_, scene::height_map_binding(*dr.bump)))
        bump_[d] = BumpDraw{std::move(*td), scene::texel_step(s_.textures.at(dr.bump->texture)), dr.bump->scale};
    if (!dr.texture) continue;
    const bool point = dr.topology == scene::Topology::point_list;
    const bool lines =
        !point && (dr.topology == scene::Topology::line_list || dr.topology == scene::Topology::line_strip ||
                   dr.state.polygon_mode == scene::PolygonMode::line);
    const auto& sm = s_.samplers.find(dr.texture->sampler);
    if (sm != s_.samplers.end() && sm->second.anisotropy > 1)
      format_bounded_.push_back(int(d));
    else if (!texture_inputs_complete(dr) || lines || sm == s_.samplers.end())
      unmodelled_.push_back(int(d));
    tex_[d] = prepare_texture(s_, *dr.texture, passes_);
  }
}

// Depth bias per primitive (primsrast.adoc §Depth Bias Computation; docs/spec-rules.md §4):
// o = m slope + r constant, clamped. For a piece of a clipped polygon the device takes m from
// the polygon's plane, which snapping makes non-planar: any triangle of the polygon's vertices
// may be the one it uses (the reference: the first proper triangle of its own fan, which starts
// at another vertex than ours; seed 15484), so m is the hull over every triangle of them.
void SceneOracle::set_depth_bias() {
  const scene::DepthFormat df = s_.framebuffer.depth;
  for (std::size_t i0 = 0; i0 < prims_.size();) {
    // The pieces of one primitive are contiguous.
    std::size_t i1 = i0 + 1;
    while (i1 < prims_.size() && prims_[i1].draw == prims_[i0].draw && prims_[i1].prim == prims_[i0].prim) ++i1;
    const Prim& t0 = prims_[i0];
    const scene::Draw& dr = s_.draws[std::size_t(t0.draw)];
    if (df == scene::DepthFormat::none || !dr.state.depth || !dr.state.depth->bias || t0.kind != PrimKind::triangle ||
        t0.wild) {
      i0 = i1;
      continue;
    }
    const scene::DepthBias& b = *dr.state.depth->bias;
    const std::vector<const ScreenVertex*> pv = polygon_vertices(prims_, i0, i1);
    Iv m;
    bool any = false;
    if (!t0.polygon) {
      bool proper = true;
      m = bias_slope(t0.v[0], t0.v[1], t0.v[2], p_, proper);
    } else {
      for (std::size_t a = 0; a < pv.size(); ++a)
        for (std::size_t bb = a + 1; bb < pv.size(); ++bb)
          for (std::size_t c = bb + 1; c < pv.size(); ++c) {
            bool proper = true;
            const Iv mi = bias_slope(*pv[a], *pv[bb], *pv[c], p_, proper);
            if (!proper) continue;
            m = any ? hull(m, mi) : mi;
            any = true;
          }
      if (!any) m = Iv(0);  // no proper triangle: no slope (the reference: m = 0)
    }
    Iv r;
    if (df == scene::DepthFormat::d32f) {
      r = d32f_bias_unit(prims_, i0, i1, pv);
    } else {
      const double lsb = std::ldexp(1.0, -unorm_bits(df));
      r = p_.depth_bias_exact ? Iv(lsb) : Iv(lsb, 2 * lsb);  // r <= 2 * 2^-n (docs/spec-rules.md §4)
    }
    Iv o = m * Iv(b.slope) + r * Iv(b.constant);
    // Not finite over the candidates (a polygon triangle whose area may be 0): any offset; the
    // device computes its own m (seed huge-7388: the reference finds a proper triangle, m finite).
    if (!o.finite()) o = Iv::entire();
    if (b.clamp > 0)
      o = min(o, Iv(b.clamp));
    else if (b.clamp < 0)
      o = max(o, Iv(b.clamp));
    for (std::size_t i = i0; i < i1; ++i) prims_[i].depth_bias = o;
    i0 = i1;
  }
}

// Interpolation constants per triangle (docs/tolerances.md: the plane-equation terms): the
// barycentrics' box, |grad b_k|_1 per pixel, the perspective terms, and the attribute error
// budgets err = err0 + err_pos (|x| + |y|) of colour and depth.
void SceneOracle::interpolation_setup() {
  const double S = std::ldexp(1.0, p_.subpixel_bits);
  setup_.resize(prims_.size());
  for (std::size_t i = 0; i < prims_.size(); ++i) {
    const Prim& t = prims_[i];
    if (t.kind != PrimKind::triangle || t.wild) continue;
    PrimSetup& su = setup_[i];
    su.box = bary_box(t, p_);
    set_linearised(su.box);
    const scene::Draw& d = s_.draws[std::size_t(t.draw)];
    const double Dlo = std::max(t.D.lo, 1.0);
    // Edge k's extent over the candidates, subpixels: |grad b_k|_1 per pixel is S extent / D.
    const auto extent = [&](int k) {
      const auto& a = t.v[std::size_t((k + 1) % 3)];
      const auto& bb = t.v[std::size_t((k + 2) % 3)];
      return std::abs(double(bb.xhi) - double(a.xlo)) + std::abs(double(bb.yhi) - double(a.ylo)) + 2 * S;
    };
    double grad[3];
    for (int k = 0; k < 3; ++k) grad[k] = S * extent(k) / Dlo;
    double wratio = 1, wgrad = 0;
    if (d.state.interpolation == scene::Interpolation::perspective) {
      double wmin = 1e300, wmax = 0;
      for (const auto& v : t.v) wmin = std::min(wmin, v.inv_w.lo), wmax = std::max(wmax, v.inv_w.hi);
      wratio = wmin > 0 ? wmax / wmin : 1e30;
      // The 1/w plane's own terms relative to 1/w (docs/tolerances.md, perspective): a device
      // interpolates a/w and 1/w as two float planes and divides, so even a constant attribute
      // carries their evaluation error (|grad (1/w)|_1 (|x|+|y|) / (1/w)).
      for (int k = 1; k < 3; ++k) wgrad += (t.v[k].inv_w - t.v[0].inv_w).mag() * grad[k];
      wgrad = wmin > 0 ? wgrad / wmin : 1e30;
    }
    for (int k = 0; k < 4; ++k) {
      const Iv c0 = t.v[0].color[k];
      double g = 0, fmax = 0;
      for (int j = 0; j < 3; ++j) {
        g += (t.v[j].color[k] - c0).mag() * grad[j];
        fmax = std::max(fmax, t.v[j].color[k].mag());
      }
      su.color_err0[k] = p_.attribute_ulps * 0x1p-24 * fmax + p_.attribute_abs_error;
      su.color_err_pos[k] = p_.attribute_ulps * 0x1p-24 * 2 * (g * wratio + 2 * fmax * wgrad);
      su.color_g[k] = g * wratio;
      su.color_grad[k] = g * wratio + 2 * fmax * wgrad;
    }
    double g = 0;
    for (int k = 1; k < 3; ++k) g += (t.v[k].z - t.v[0].z).mag() * S * extent(k) / Dlo;
    su.depth_g = g;
    for (int k = 0; k < 4; ++k)
      su.dcolor1[k] = t.v[1].color[k] - t.v[0].color[k], su.dcolor2[k] = t.v[2].color[k] - t.v[0].color[k];
    su.dz1 = t.v[1].z - t.v[0].z, su.dz2 = t.v[2].z - t.v[0].z;
    for (int k = 0; k < 3; ++k) su.grad[k] = grad[k];
    su.wratio = wratio, su.wgrad = wgrad;
    sliver_setup(i, su);
  }
}

namespace {

// A vertex of the polygon a device draws where it clips a triangle at the view volume's x / y
// planes (the viewport's edges in window space): the centre of its latitude box, and the box's
// half sides (pixels).
struct ClipVertex {
  double x = 0, y = 0, mx = 0, my = 0;
  double margin() const { return std::max(mx, my); }
};

// The convex polygon of triangle `v` inside the rectangle [x0, x1] x [y0, y1] (Sutherland-Hodgman
// on the vertices' window boxes wx, wy, each vertex inside or outside a side as its box's centre
// is): the polygon a device that clips at the view volume's x / y planes draws, each vertex with
// the box its device's counterpart lies in. A crossing of an edge with a side is computed in
// interval arithmetic from the end nearer the side, t = (X - a_x) / (b_x - a_x) in [0, 1],
// y = a_y + t (b_y - a_y) within the ends, over every position of the ends (a shallow edge slides
// its crossing far along the side); the device computes it in float, so `shift`
// (Prim::clip_shift) joins its box, and every vertex's box takes a snap of 2^-8 px. A polygon of
// other vertices (an end within its box of a side, an edge within its latitude of a corner) is
// not followed.
std::vector<ClipVertex> clip_to_rect(const std::array<ScreenVertex, 3>& v, double x0, double x1, double y0, double y1,
                                     double shift) {
  constexpr double kSnap = 0x1p-8;
  std::vector<ClipVertex> poly;
  for (const ScreenVertex& p : v) poly.push_back({p.wx.mid(), p.wy.mid(), p.wx.width() / 2, p.wy.width() / 2});
  const auto cut = [&](int axis, double bound, bool keep_below) {
    const auto coord = [axis](const ClipVertex& c, bool along) { return (axis == 0) != along ? c.x : c.y; };
    const auto box = [&](const ClipVertex& c, bool along) {
      return widen(Iv(coord(c, along)), (axis == 0) != along ? c.mx : c.my);
    };
    std::vector<ClipVertex> out;
    const std::size_t n = poly.size();
    for (std::size_t i = 0; i < n; ++i) {
      const ClipVertex& a = poly[i];
      const ClipVertex& b = poly[(i + 1) % n];
      const double da = keep_below ? bound - coord(a, false) : coord(a, false) - bound;
      const double db = keep_below ? bound - coord(b, false) : coord(b, false) - bound;
      if (da >= 0) out.push_back(a);
      // A new vertex where the edge crosses strictly (an end on the line is kept as it is), at
      // the centres' crossing, its box from the ends' boxes.
      if (!((da > 0 && db < 0) || (da < 0 && db > 0))) continue;
      const double t = da / (da - db);
      const double centre = coord(a, true) + t * (coord(b, true) - coord(a, true));
      const ClipVertex& n0 = std::abs(da) <= std::abs(db) ? a : b;  // the nearer end
      const ClipVertex& n1 = &n0 == &a ? b : a;
      Iv c = hull(box(a, true), box(b, true));
      const Iv du = box(n1, false) - box(n0, false);
      if (du.lo > 0 || du.hi < 0) {
        const Iv ti = (Iv(bound) - box(n0, false)) / du;
        const Iv tc(std::max(ti.lo, 0.0), std::min(ti.hi, 1.0));
        if (tc.lo <= tc.hi) {
          const Iv w = box(n0, true) + tc * (box(n1, true) - box(n0, true));
          c = Iv(std::max(c.lo, w.lo), std::min(c.hi, w.hi));
        }
      }
      const double m = std::max({std::abs(c.hi - centre), std::abs(centre - c.lo), 0.0}) + shift;
      out.push_back(axis == 0 ? ClipVertex{bound, centre, shift, m} : ClipVertex{centre, bound, m, shift});
    }
    poly = std::move(out);
  };
  cut(0, x0, false), cut(0, x1, true), cut(1, y0, false), cut(1, y1, true);
  // The device snaps each vertex it rasterizes.
  for (ClipVertex& c : poly) c.mx += kSnap, c.my += kSnap;
  return poly;
}

// One possible piece of sliver_setup (`sl`: a PrimSetup::Sliver), with its vertices' latitude,
// gradient bound and reach; false where it makes no piece or its bound does not exceed the
// triangle's own (`own`).
template <class Sliver>
bool sliver_piece(const std::array<ClipVertex, 3>& v, double own, Sliver& sl) {
  const double det = (v[1].x - v[0].x) * (v[2].y - v[0].y) - (v[2].x - v[0].x) * (v[1].y - v[0].y);
  // Three vertices on one line (an end on a viewport edge, a polygon edge through a corner: to
  // the double arithmetic, 2^-30 of the squared size) make no piece: a device culls a triangle
  // of no area.
  const double size =
      std::abs(v[1].x - v[0].x) + std::abs(v[1].y - v[0].y) + std::abs(v[2].x - v[0].x) + std::abs(v[2].y - v[0].y);
  if (!(std::abs(det) > 0x1p-30 * size * size)) return false;
  const double margin = std::max({v[0].margin(), v[1].margin(), v[2].margin()});
  // |grad b_k|_1 = (|dx| + |dy|) of the opposite edge / |det|; moving a vertex by up to
  // `margin` (each coordinate) moves det by at most sqrt(2) margin times the opposite edge's
  // length, and the three moves together by their sum plus 3 (2 margin)^2.
  double edges = 0, perimeter = 0, reach = 0;
  for (std::size_t k = 0; k < 3; ++k) {
    const ClipVertex& e0 = v[(k + 1) % 3];
    const ClipVertex& e1 = v[(k + 2) % 3];
    edges += std::abs(e1.x - e0.x) + std::abs(e1.y - e0.y) + 4 * margin;
    perimeter += std::hypot(e1.x - e0.x, e1.y - e0.y);
    reach = std::max(reach, std::abs(v[k].x) + std::abs(v[k].y) + 2 * margin);
  }
  const double det_lo = std::abs(det) - std::sqrt(2.0) * margin * perimeter - 12 * margin * margin;
  const double g = det_lo > 0 ? edges / det_lo : INFINITY;
  if (!(g > own)) return false;
  for (std::size_t k = 0; k < 3; ++k) sl.xy[2 * k] = v[k].x, sl.xy[2 * k + 1] = v[k].y;
  sl.margin = margin, sl.grad = g, sl.reach = reach;
  return true;
}

}  // namespace

// A triangle that leaves the viewport, under a profile whose devices may clip at the view
// volume (PrecisionProfile::border_clip_snap), whole (not a piece of our own clipping): every
// triangle of three vertices of its polygon inside the viewport (clip_to_rect) may be a piece a
// device draws (any triangulation of the clipped polygon). Those whose sum_k |grad b_k|_1 exceeds
// the triangle's own are kept, with their vertices' latitude (the largest box of the three)
// taken out of |det| and into the edges: a piece whose |det| may be 0 has no bound; three
// vertices on one line make none.
void SceneOracle::sliver_setup(std::size_t i, PrimSetup& su) {
  const Prim& t = prims_[i];
  // A piece that takes its primitive's values (Prim::cut_index) keeps its slivers for the values
  // it interpolates itself (depth).
  if (!p_.border_clip_snap || t.polygon || t.guard_cut) return;
  const scene::Viewport vp = scene::effective_viewport(s_);
  const double x0 = std::min(vp.x, vp.x + vp.width), x1 = std::max(vp.x, vp.x + vp.width);
  const double y0 = std::min(vp.y, vp.y + vp.height), y1 = std::max(vp.y, vp.y + vp.height);
  bool inside = true;
  for (const ScreenVertex& p : t.v) {
    const double x = p.wx.mid(), y = p.wy.mid();
    if (!std::isfinite(x) || !std::isfinite(y)) return;
    inside = inside && x >= x0 && x <= x1 && y >= y0 && y <= y1;
  }
  if (inside) return;
  const std::vector<ClipVertex> q = clip_to_rect(t.v, x0, x1, y0, y1, t.clip_shift);
  for (const ClipVertex& c : q)
    if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(c.margin())) return;
  const double own = su.grad[0] + su.grad[1] + su.grad[2];
  const std::size_t n = q.size();
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b)
      for (std::size_t c = b + 1; c < n; ++c) {
        PrimSetup::Sliver sl;
        if (sliver_piece({q[a], q[b], q[c]}, own, sl)) su.slivers.push_back(sl);
      }
  if (su.slivers.empty()) return;
  // The values' ranges over the vertices that sliver_budget takes.
  for (int k = 0; k < 4; ++k) {
    double lo = 1e300, hi = -1e300;
    for (const auto& v : t.v)
      lo = std::min(lo, v.color[std::size_t(k)].lo), hi = std::max(hi, v.color[std::size_t(k)].hi);
    su.color_range[std::size_t(k)] = hi - lo;
  }
  double wlo = 1e300, whi = 0, zlo = 1e300, zhi = -1e300;
  for (const auto& v : t.v)
    wlo = std::min(wlo, v.inv_w.lo), whi = std::max(whi, v.inv_w.hi), zlo = std::min(zlo, v.z.lo),
    zhi = std::max(zhi, v.z.hi);
  su.inv_w_range = whi - wlo, su.inv_w_min = wlo, su.z_range = zhi - zlo;
}

namespace {

// The unit normal of a triangle's world positions (its source vertices' inputs).
Iv3 face_normal(const Prim& t, const std::vector<std::array<Iv, 6>>& inputs, const ShaderPrecision& pr) {
  const auto& a = inputs[t.src[0]];
  const auto& b = inputs[t.src[1]];
  const auto& c = inputs[t.src[2]];
  const Iv3 e1{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, e2{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  return normalize_iv({e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]},
                      pr);
}

// The normal a flat-lit primitive is lit with (lighting.hpp): the provoking vertex's, or the face
// normal of its world positions; lines and points without normals have no face (the reference:
// zero, a profile may leave it undefined).
Iv3 flat_normal(const scene::Draw& d, const Prim& t, const std::vector<std::array<Iv, 6>>& inputs,
                const ShaderPrecision& pr) {
  const auto& in = inputs[t.provoking];
  if (has_vertex_normals(d)) return normalize_iv({in[3], in[4], in[5]}, pr);
  if (t.kind == PrimKind::triangle) return face_normal(t, inputs, pr);
  if (!pr.zero_normal_is_zero) return {Iv::entire(), Iv::entire(), Iv::entire()};
  return {Iv(0), Iv(0), Iv(0)};
}

}  // namespace

// Lighting (lighting.hpp): each lit draw's lights and material, once a draw (lighting_); flat
// lighting (and Phong with flat interpolation) lit once per primitive at the provoking vertex,
// with the material or the vertex colour; Phong triangles without vertex normals: their face
// normal, once a primitive (phong_color lights every sample with it).
void SceneOracle::lighting_setup() {
  shader_pr_ = shader_precision(p_);
  local_viewer_ = eye_iv(s_, eye_);
  const ShaderPrecision& pr = shader_pr_;
  lighting_.assign(s_.draws.size(), LightingIv{});
  for (std::size_t di = 0; di < s_.draws.size(); ++di)
    if (s_.draws[di].shading) {
      lighting_[di] = make_lighting_iv(s_, *s_.draws[di].shading, pr);
      if (const auto& sm = s_.draws[di].shadow) mark_shadowed_light(s_, sm->light, lighting_[di]);
    }
  std::vector<std::array<Iv, 6>> inputs;
  int cur_draw = -1;
  for (std::size_t i = 0; i < prims_.size(); ++i) {
    const Prim& t = prims_[i];
    const scene::Draw& d = s_.draws[std::size_t(t.draw)];
    if (!d.shading || t.wild) continue;
    const scene::ShadingModel model = d.shading->model;
    const bool flat = model == scene::ShadingModel::flat ||
                      (model == scene::ShadingModel::phong && d.state.interpolation == scene::Interpolation::flat);
    const bool phong =
        model != scene::ShadingModel::unlit && model != scene::ShadingModel::gouraud && t.kind == PrimKind::triangle;
    const bool face = phong && !has_vertex_normals(d);
    if (phong) phong_setup(int(i));
    if (!flat && !face) continue;
    if (t.draw != cur_draw) {
      inputs = vertex_inputs(d, p_, geo_[std::size_t(t.draw)].moved);
      cur_draw = t.draw;
    }
    PrimSetup& su = setup_[i];
    if (face) su.face_normal = face_normal(t, inputs, pr);
    if (!flat) continue;
    if (t.provoking >= inputs.size()) continue;
    const LightingIv& lm = lighting_[std::size_t(t.draw)];
    su.flat_lit = true;
    const auto& in = inputs[t.provoking];
    const Iv3 P{in[0], in[1], in[2]};
    const Iv3 N = flat_normal(d, t, inputs, pr);
    Iv3 ka, kd;
    Iv alpha(lm.material.alpha);
    for (int k = 0; k < 3; ++k) ka[k] = Iv(lm.material.ambient[k]), kd[k] = Iv(lm.material.diffuse[k]);
    if (d.vertices.color.size() == d.vertices.position.size()) {
      const scene::Vec4& vc = d.vertices.color[t.provoking];
      for (int k = 0; k < 3; ++k) ka[k] = kd[k] = Iv(vc[k]);
      alpha = alpha * Iv(vc[3]);
    }
    const Iv vis = d.shadow ? shadow_visibility(t.draw, P) : Iv(1);
    const Iv3 I = shade_iv(lm, P, N, ka, kd, pr, vis);
    for (int k = 0; k < 3; ++k) su.lit[k] = I[k];
    su.lit[3] = alpha;
  }
}

// A Phong triangle's attribute planes (phong_planes_): world position and normal (extra's lit
// slots), then the vertex colour, each with the polygon's values for clipped pieces.
void SceneOracle::phong_setup(int i) {
  if (phong_planes_.empty()) phong_planes_.resize(prims_.size());
  const Prim& t = prims_[std::size_t(i)];
  std::array<AttrPlane, 10>& planes = phong_planes_[std::size_t(i)];
  for (std::size_t k = 0; k < kLitSlots; ++k)
    planes[k] =
        attr_plane(i, t.v[0].extra[k], t.v[1].extra[k], t.v[2].extra[k], t.poly_extra[k], t.poly_extra_err[k], int(k));
  for (std::size_t k = 0; k < 4; ++k)
    planes[6 + k] = attr_plane(i, t.v[0].color[k], t.v[1].color[k], t.v[2].color[k], t.poly_color[k],
                               t.poly_color_err[k], kCutColourSlot + int(k));
}

// The clear state in stored units (the clear converts like a write).
void SceneOracle::set_clear_state() {
  const scene::Framebuffer& fbd = s_.framebuffer;
  const bool unorm8 = fbd.color == scene::ColorFormat::rgba8;
  for (int c = 0; c < 4; ++c)
    clear_.color[c] = unorm8 ? to_unorm(Iv(fbd.clear.color[c]), 8, p_.unorm) : Iv(fbd.clear.color[c]);
  if (fbd.depth == scene::DepthFormat::d32f)
    clear_.depth = Iv(double(fbd.clear.depth));
  else if (fbd.depth != scene::DepthFormat::none)
    clear_.depth = to_unorm(Iv(fbd.clear.depth), unorm_bits(fbd.depth), p_.unorm);
  clear_.stencil.set(fbd.clear.stencil & 0xff);
}

// The primitives whose boxes meet each tile, in order: one flat list (bin_prims_), each tile's
// run of it from bin_start_ (two passes: count, fill).
void SceneOracle::bin_prims() {
  tiles_x_ = int((s_.framebuffer.width + kTile - 1) / kTile);
  tiles_y_ = int((s_.framebuffer.height + kTile - 1) / kTile);
  const std::size_t tiles = std::size_t(tiles_x_) * std::size_t(tiles_y_);
  bin_start_.assign(tiles + 1, 0);
  const auto each_tile = [&](std::size_t i, auto&& fn) {
    const PixelBox& b = prims_[i].bbox;
    if (b.x1 <= 0 || b.y1 <= 0) return;
    const int tx0 = std::max(0, b.x0 / kTile), ty0 = std::max(0, b.y0 / kTile);
    const int tx1 = std::min(tiles_x_ - 1, (b.x1 - 1) / kTile);
    const int ty1 = std::min(tiles_y_ - 1, (b.y1 - 1) / kTile);
    for (int ty = ty0; ty <= ty1; ++ty)
      for (int tx = tx0; tx <= tx1; ++tx) fn(std::size_t(ty) * std::size_t(tiles_x_) + std::size_t(tx));
  };
  for (std::size_t i = 0; i < prims_.size(); ++i) each_tile(i, [&](std::size_t t) { ++bin_start_[t + 1]; });
  for (std::size_t t = 0; t < tiles; ++t) bin_start_[t + 1] += bin_start_[t];
  bin_prims_.resize(bin_start_[tiles]);
  std::vector<std::uint32_t> next(bin_start_.begin(), bin_start_.end() - 1);
  for (std::size_t i = 0; i < prims_.size(); ++i) each_tile(i, [&](std::size_t t) { bin_prims_[next[t]++] = int(i); });
}

}  // namespace rasterproof::oracles
