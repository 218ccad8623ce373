// The per-pixel envelope (envelope.hpp): a pixel's fragments, each fragment's colour and depth
// intervals (interpolation, lighting, texturing, depth bias), and evaluate(): the fragments in
// draw order through the fragment operations on the pixel's scenarios (scenarios.hpp), the
// envelope their hull. The constructor's set-up is envelope_setup.cpp; the fast pass is
// fast_pass.cpp.
#include "oracles/envelope.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "oracles/bump.hpp"
#include "oracles/interval_fragment_ops.hpp"
#include "oracles/lighting.hpp"
#include "oracles/scenarios.hpp"
#include "oracles/texture_envelope.hpp"
#include "oracles/vertex_setup.hpp"

namespace rasterproof::oracles {

namespace {

bool tex_varying(Iv& f, const PrecisionProfile& p, bool quad);

constexpr int kMaxUnorderedGroup = 4;  // polygon-mode pieces of one primitive at one pixel

// A line end's window position over every candidate: the unsnapped interval and the snapped box.
void line_end(const ScreenVertex& v, double S, Iv& X, Iv& Y) {
  X = hull(v.wx, Iv(double(v.xlo) / S, double(v.xhi) / S));
  Y = hull(v.wy, Iv(double(v.ylo) / S, double(v.yhi) / S));
}

// How far (pixels, along the minor axis) a line's fragment may lie from the fragment whose data
// it takes. Under Bresenham rules (a non-strict line, `parallelogram_or_bresenham`) a line of
// width w (lineWidth rounded to the nearest integer; x.5 either way: the larger) is the width-1
// rasterization of the segment offset by -(w - 1) / 2 along the minor axis, each of its
// fragments replicated into a run of w fragments along the minor axis (OpenGL 4.6 core §Wide
// Lines: "replicating fragments in the minor direction", "instead of a single fragment, a column
// of fragments of height w ... is produced"; primsrast.adoc §Bresenham Line Segment
// Rasterization likewise). A fragment is the grid square with its associated data (OpenGL 4.6
// core §Rasterization), so a replica may carry its source's data, whose t is the projection
// of the source's centre onto the offset segment: the replica's own centre moved by s along the
// minor axis, |s| <= (w - 1) / 2. A replica may also take t at its own centre (s = 0): both are
// admitted. 0 for strict lines, the parallelogram alone and diamond_exit (the reference takes
// each fragment's own centre).
double replica_reach(const Prim& t, const PrecisionProfile& p) {
  if (p.strict_lines || p.nonstrict_lines != NonStrictLines::parallelogram_or_bresenham) return 0;
  const double w = std::max(1.0, std::floor(t.requested + 0.5));
  return (w - 1) / 2;
}

// t = ((p_r - p_a).(p_b - p_a)) / |p_b - p_a|^2 at the centre p_r of pixel (x, y) over every
// candidate end (primsrast.adoc, OpenGL 4.6 core §Basic Line Segment Rasterization), and at
// every point p_r + s e_minor, |s| <= `reach` (replica_reach): t moves by s (e_minor . d) / |d|^2,
// and |e_minor . d| = min(|dx|, |dy|) for every candidate (the minor axis is the one of the
// smaller difference), so by at most reach min(|dx|, |dy|) / |d|^2. Under the profile's
// emulation of llvmpipe-line-t-major-axis (PrecisionProfile::defect_line_t_major_axis) also t
// along either axis whose difference may be the larger: (x_f - x_a) / dx or (y_f - y_a) / dy.
Iv line_parameter(const Prim& t, std::int32_t x, std::int32_t y, const PrecisionProfile& p) {
  const double S = std::ldexp(1.0, p.subpixel_bits);
  const double reach = replica_reach(t, p);
  Iv ax, ay, bx, by;
  line_end(t.v[0], S, ax, ay);
  line_end(t.v[1], S, bx, by);
  const Iv dx = bx - ax, dy = by - ay;
  const Iv l2 = dx * dx + dy * dy;
  if (!(l2.lo > 0)) return Iv::entire();
  Iv tt = ((Iv(x + 0.5) - ax) * dx + (Iv(y + 0.5) - ay) * dy) / l2;
  if (reach > 0) {
    const Iv shift = Iv(reach) * Iv(std::min(dx.mag(), dy.mag())) / l2;
    tt = hull(tt - shift, tt + shift);
  }
  if (p.defect_line_t_major_axis) {
    const Iv adx = abs(dx), ady = abs(dy);
    if (adx.hi >= ady.lo) tt = dx.lo > 0 || dx.hi < 0 ? hull(tt, (Iv(x + 0.5) - ax) / dx) : Iv::entire();
    if (ady.hi >= adx.lo) tt = dy.lo > 0 || dy.hi < 0 ? hull(tt, (Iv(y + 0.5) - ay) / dy) : Iv::entire();
  }
  return tt;
}

// A fragment's depth in the attachment's stored units: d32f the float value, UNORM the integer
// k. Outside [0, 1] (no depth clamp) the stored value is undefined on UNORM formats
// (docs/spec-rules.md §4) and, unless the profile clamps, on d32f.
Iv stored_depth(Iv z, scene::DepthFormat df, const PrecisionProfile& p) {
  const bool out_of_range = !(z.lo >= 0 && z.hi <= 1);
  if (df == scene::DepthFormat::d32f) {
    if (out_of_range && !p.depth_clamps_out_of_range) return Iv::entire();
    return to_float32(clamp(z, 0, 1), p.unorm);
  }
  const int n = unorm_bits(df);
  // Under the emulation of softpipe-depth-unorm-unclamped the test compares the unclamped value's
  // wrapped code as a 32-bit integer, which may lie beyond the format's range either way.
  if (out_of_range && p.defect_depth_unorm_unclamped) return Iv(-1, double(1u << n));
  if (out_of_range && !p.depth_clamps_out_of_range) return Iv(0, double((1u << n) - 1));
  return to_unorm(z, n, p.unorm);
}

// The alpha test's possible outcomes (GL semantics, reference clamped to [0, 1]); ties MAY by
// the intervals.
void alpha_test(const scene::AlphaTest& at, Iv a, bool unorm8, const Relax& relax, bool& pass, bool& fail) {
  alpha_test_outcomes(at, a, unorm8, pass, fail);
  if (relax.alpha_may) pass = fail = true;
}

}  // namespace

// A fragment's undecided edges by their end points' keys (the input position through the
// viewport: one vertex, snapped to one grid point by every primitive that uses it).
void SceneOracle::edge_keys(const Prim& t, std::uint8_t undecided, EdgeKey& k) {
  for (int e = 0; e < 3; ++e) {
    if (!(undecided & (1u << e))) continue;
    k.from[std::size_t(k.edges)] = t.v[std::size_t((e + 1) % 3)].key;
    k.to[std::size_t(k.edges)] = t.v[std::size_t((e + 2) % 3)].key;
    ++k.edges;
  }
  k.pairable = k.edges > 0;
}

// Shared-edge pairs (primsrast.adoc §Basic Polygon Rasterization: of two polygons on either side
// of a common edge with identical end points, exactly one covers a sample on it): two MAY
// fragments of stable triangles that leave the same edge undecided in opposite directions. The
// two lie on either side of that edge for every snapping of its end points, so never both cover
// the sample. Exactly one does where the shared edge is the only undecided edge of both (the
// sample is then inside their union): those pairs first, then the others as at most one.
void SceneOracle::pair_fragments(std::vector<PixelFragment>& out, const std::vector<EdgeKey>& keys) {
  int next = 0;
  for (const bool single : {true, false})
    for (std::size_t j = 0; j < out.size(); ++j)
      for (std::size_t i = j + 1; i < out.size() && out[j].pair < 0; ++i) {
        const EdgeKey &a = keys[j], &b = keys[i];
        if (!a.pairable || !b.pairable || out[i].pair >= 0 || (single && (a.edges != 1 || b.edges != 1))) continue;
        bool shared = false;
        for (int x = 0; x < a.edges && !shared; ++x)
          for (int y = 0; y < b.edges && !shared; ++y)
            shared = a.from[std::size_t(x)] == b.to[std::size_t(y)] && a.to[std::size_t(x)] == b.from[std::size_t(y)];
        if (!shared) continue;
        if (next >= 32) return;  // pair ids are bits of a scenario's decisions
        out[j].pair = out[i].pair = next++;
        out[j].role = 0, out[i].role = 1;
        out[j].at_most_one = out[i].at_most_one = !single;
        ++envelope_stats.pairs;
      }
}

void SceneOracle::fragments(std::int32_t x, std::int32_t y, const Relax& relax, std::vector<PixelFragment>& out) {
  out.clear();
  if (x < 0 || y < 0 || x >= std::int32_t(s_.framebuffer.width) || y >= std::int32_t(s_.framebuffer.height)) return;
  const std::span<const int> bin =
      this->bin(std::size_t(y / kEnvelopeTile) * std::size_t(tiles_x_) + std::size_t(x / kEnvelopeTile));
  std::vector<EdgeKey>& keys = keys_;
  keys.clear();
  for (int i : bin) {
    const Prim& t = prims_[std::size_t(i)];
    const DrawGeometry& g = geo_[std::size_t(t.draw)];
    const PixelBox& rect = may_rect(g, t);
    const bool relaxed = relax.all_coverage_may || relax.coverage_may_prim == i;
    SampleVerdict v;
    bool capped = false;
    if (!rect.contains(x, y)) {
      if (!relaxed) continue;
      v.cover = Cover::may;
      capped = true;
    } else {
      v = classify(t, x, y, p_, coverage_stats, &edges_[std::size_t(i)]);
      // Outside the surely-inside rectangle (viewport bounds the device may round, scissor) a
      // device may drop the sample whatever the edges say: never MUST, and never one of a
      // shared-edge pair (both sides may lose it; seed huge-188: fractional viewport edge).
      if (t.kind == PrimKind::triangle && !t.must_box.contains(x, y) && v.cover != Cover::must_not)
        v.cover = Cover::may, capped = true;
    }
    if (relaxed) {
      if (!t.bbox.contains(x, y) && !relaxed) continue;
      v.cover = Cover::may;
      capped = true;
    }
    if (v.cover == Cover::must_not) continue;
    PixelFragment f;
    f.prim = i;
    f.cover = v.cover;
    EdgeKey k{};
    k.pairable = false;
    if (v.cover == Cover::may && !capped && t.kind == PrimKind::triangle && t.stable && !t.wild && !t.cap_may)
      edge_keys(t, v.undecided_edges, k);
    out.push_back(f);
    keys.push_back(k);
  }
  pair_fragments(out, keys);
  envelope_stats.fragments += out.size();
}

const std::array<Iv, 3>& SceneOracle::bary(int prim, std::int32_t x, std::int32_t y) {
  if (prim != memo_prim_ || x != memo_x_ || y != memo_y_) {
    memo_b_ = barycentrics(setup_[std::size_t(prim)].box, x, y);
    memo_prim_ = prim, memo_x_ = x, memo_y_ = y;
  }
  return memo_b_;
}

const std::array<Iv, 3>& SceneOracle::weights(int prim, std::int32_t x, std::int32_t y) {
  if (prim != memo_w_prim_ || x != memo_w_x_ || y != memo_w_y_) {
    const Prim& t = prims_[std::size_t(prim)];
    const bool perspective = s_.draws[std::size_t(t.draw)].state.interpolation == scene::Interpolation::perspective;
    memo_w_ = latitude_ > 0 ? weights_over_square(prim, x, y, perspective)
                            : interpolation_weights(t, bary(prim, x, y), perspective, nullptr);
    memo_w_prim_ = prim, memo_w_x_ = x, memo_w_y_ = y;
  }
  return memo_w_;
}

// The interpolation weights of barycentrics b: b itself (noperspective), or b_k / w_k over their
// sum (perspective; `sum`, where given, receives the sum).
std::array<Iv, 3> SceneOracle::interpolation_weights(const Prim& t, const std::array<Iv, 3>& b, bool perspective,
                                                     Iv* sum_out) const {
  if (!perspective) return b;
  const Iv q0 = b[0] * t.v[0].inv_w, q1 = b[1] * t.v[1].inv_w, q2 = b[2] * t.v[2].inv_w;
  const Iv sum = q0 + q1 + q2;
  if (sum_out) *sum_out = sum;
  return {share_of_sum(q0, q1 + q2, sum), share_of_sum(q1, q0 + q2, sum), share_of_sum(q2, q0 + q1, sum)};
}

// The weights anywhere in the square of half side latitude_ around the sample (a multisampled
// scene's inputs may be interpolated anywhere within the pixel): each is affine (noperspective)
// or a ratio of affine functions (perspective) of the position, so over the square it ranges
// between its values at the corners, where the perspective sum keeps one strict sign at all four
// (it is affine: no zero, no pole, inside); else any weight.
std::array<Iv, 3> SceneOracle::weights_over_square(int prim, std::int32_t x, std::int32_t y, bool perspective) const {
  const Prim& t = prims_[std::size_t(prim)];
  const BaryBox& box = setup_[std::size_t(prim)].box;
  std::array<Iv, 3> out;
  bool positive = true;
  for (int corner = 0; corner < 4; ++corner) {
    const double px = x + 0.5 + (corner & 1 ? latitude_ : -latitude_);
    const double py = y + 0.5 + (corner & 2 ? latitude_ : -latitude_);
    Iv sum(1);
    const std::array<Iv, 3> w = interpolation_weights(t, barycentrics_at(box, px, py), perspective, &sum);
    if (corner == 0) positive = sum.lo > 0;
    if (!(positive ? sum.lo > 0 : sum.hi < 0)) return {Iv::entire(), Iv::entire(), Iv::entire()};
    for (std::size_t k = 0; k < 3; ++k) out[k] = corner == 0 ? w[k] : hull(out[k], w[k]);
  }
  return out;
}

namespace {

// A piece of a clipped polygon: its own interpolated value f with the polygon's hull (widened by
// the budget): the spec's convex combination. A triangulated piece (Prim::triangulated) is also
// within the polygon's widest vertex error of the value plus its gradient bound `grad` (twice:
// the shifted point may lie just outside the piece) times the widest vertex latitude
// (primitive_setup.cpp, DrawSetup::polygon_values) of f; both bounds hold, so the value lies in
// their intersection (which holds f, and is never wider than the hull alone). A value linear on
// the screen (`screen_linear`: depth) of a piece cut by the guard band or the w plane keeps the
// hull (DrawSetup::polygon_values).
Iv polygon_value(const Prim& t, Iv f, Iv poly_widened, double vertex_err, double grad, bool screen_linear = false) {
  const Iv h = hull(f, poly_widened);
  if (!t.triangulated || (screen_linear && t.guard_cut)) return h;
  const Iv w = widen(f, vertex_err + 2 * grad * t.poly_shift);
  return Iv(std::max(w.lo, h.lo), std::min(w.hi, h.hi));
}

// A piece with Prim::cut_index: its primitive's own value `own` (SceneOracle::cut_value) widened
// by the budget and by `err`, how far a device's cut vertex's value may lie off the primitive's
// (DrawGeometry::CutSource); a piece of a polygon also within the polygon's hull (widened by the
// budget): both bounds hold, so the value lies in their intersection.
Iv cut_piece_value(const Prim& t, Iv own, Iv poly, double budget, double err) {
  const Iv w = widen(own, budget + err);
  if (!t.polygon) return w;
  const Iv h = hull(widen(own, budget), widen(poly, budget));
  return Iv(std::max(w.lo, h.lo), std::min(w.hi, h.hi));
}

}  // namespace

// One attribute of triangle `pi` at weights r: the interpolation envelope (docs/tolerances.md:
// attribute_ulps of the largest value and of the position-scaled gradient, the absolute error),
// the vertices' hull where the orientation is unstable, the polygon's values for clipped pieces
// (the hull, or for a triangulated piece the piece's own widened: Prim::triangulated).
Iv SceneOracle::interpolate(int pi, std::int32_t x, std::int32_t y, const std::array<Iv, 3>& r, Iv v0, Iv v1, Iv v2,
                            Iv poly, double poly_err, int slot) const {
  return interpolate(pi, attr_plane(pi, v0, v1, v2, poly, poly_err, slot), r, x, y);
}

SceneOracle::AttrPlane SceneOracle::attr_plane(int pi, Iv v0, Iv v1, Iv v2, Iv poly, double poly_err, int slot) const {
  const PrimSetup& su = setup_[std::size_t(pi)];
  const Prim& t = prims_[std::size_t(pi)];
  AttrPlane a;
  a.v0 = v0, a.d1 = v1 - v0, a.d2 = v2 - v0, a.hull = hull(hull(v0, v1), v2), a.poly = poly;
  const double g = a.d1.mag() * su.grad[1] + a.d2.mag() * su.grad[2];
  a.fmax = std::max({v0.mag(), v1.mag(), v2.mag()});
  a.G = g * su.wratio + 2 * a.fmax * su.wgrad;
  a.tail = g * su.wratio * t.clip_shift;
  a.poly_err = poly_err;
  a.slot = slot;
  return a;
}

double SceneOracle::sliver_grad(int pi, std::int32_t x, std::int32_t y, double& reach) const {
  double g = 0;
  reach = 0;
  const double px = x + 0.5, py = y + 0.5;
  for (const PrimSetup::Sliver& sl : setup_[std::size_t(pi)].slivers) {
    if (!(sl.grad > g)) continue;
    // The centre within sl.margin of the piece: each edge's signed distance, oriented inwards.
    const double det = (sl.xy[2] - sl.xy[0]) * (sl.xy[5] - sl.xy[1]) - (sl.xy[4] - sl.xy[0]) * (sl.xy[3] - sl.xy[1]);
    const double sign = det < 0 ? -1 : 1;
    bool in = true;
    for (std::size_t k = 0; k < 3 && in; ++k) {
      const double ax = sl.xy[2 * k], ay = sl.xy[2 * k + 1];
      const double bx = sl.xy[2 * ((k + 1) % 3)], by = sl.xy[2 * ((k + 1) % 3) + 1];
      const double e = sign * ((bx - ax) * (py - ay) - (by - ay) * (px - ax));
      in = e >= -sl.margin * (std::hypot(bx - ax, by - ay) + 1e-300) - 1e-9;
    }
    if (in) g = sl.grad, reach = sl.reach;
  }
  return g;
}

// The plane-fit term of a sliver that may hold the sample (sliver_grad), as a budget of
// attribute_ulps (or `ulps`) ULP of its terms: range sum_k |grad b_k|_1 over the farther of the
// sample's |x| + |y| and the piece's reach, twice (two products a term), relative to 1/w for a
// perspective value (the a/w plane's range, fmax wratio, and the 1/w plane's, fmax times its
// range over its least value).
double SceneOracle::sliver_budget(int pi, std::int32_t x, std::int32_t y, double range, double fmax, bool perspective,
                                  double ulps) const {
  const PrimSetup& su = setup_[std::size_t(pi)];
  if (su.slivers.empty()) return 0;
  // Equal vertex values (and, perspective, equal 1/w) fit planes of zero gradient on any piece of
  // non-zero area: exactly.
  if (range == 0 && (!perspective || su.inv_w_range == 0)) return 0;
  double terms = range;
  if (perspective)
    terms = fmax * su.wratio + range * su.wratio + fmax * (su.inv_w_min > 0 ? su.inv_w_range / su.inv_w_min : INFINITY);
  double reach = 0;
  const double g = sliver_grad(pi, x, y, reach);
  if (g == 0) return 0;
  if (!std::isfinite(g)) return INFINITY;
  const double pos = std::max(std::abs(x + 0.5) + std::abs(y + 0.5), reach);
  return ulps * 0x1p-24 * 2 * 2 * terms * g * pos;
}

// A piece with Prim::cut_index takes its primitive's own value at the sample (cut_value) in place
// of its interpolation over its own vertices, whose far boxes it need not carry, nor the float
// clipping's move (clip_shift): cut_polygon_shift holds both.
Iv SceneOracle::interpolate(int pi, const AttrPlane& a, const std::array<Iv, 3>& r, std::int32_t x,
                            std::int32_t y) const {
  const Prim& t = prims_[std::size_t(pi)];
  const double pos = std::abs(x + 0.5) + std::abs(y + 0.5);
  const double budget = attribute_budget(a.fmax, a.G, pos);
  Iv f;
  double cut_err = 0;
  if (a.slot >= 0 && t.cut_index >= 0 && cut_value(pi, a.slot, x, y, f, cut_err))
    return cut_piece_value(t, f, a.poly, budget, cut_err);
  f = a.v0 + r[1] * a.d1 + r[2] * a.d2;
  if (!t.stable) f = hull(f, a.hull);
  const bool persp = s_.draws[std::size_t(t.draw)].state.interpolation == scene::Interpolation::perspective;
  const double err = budget + a.tail + sliver_budget(pi, x, y, a.hull.width(), a.fmax, persp, p_.attribute_ulps);
  f = widen(f, err);
  if (t.polygon) f = polygon_value(t, f, widen(a.poly, err), a.poly_err, a.G);
  return f;
}

// The value's range over the square of half side cut_shift around the pixel's centre P (where a
// device's sample point lies: DrawSetup::cut_polygon_shift), and in `err` how far a device's cut
// vertex's value may lie off the primitive's (DrawGeometry::CutSource); not taken where inputs
// may be interpolated anywhere within the pixel (a multisampled scene's latitude_).
// E_j(Q) = (A_{j+1} x A_{j+2}) . Q, the homogeneous edge functions of the original vertices' (x, y, w) at Q = (x_ndc,
// y_ndc, 1), are proportional to the clip-space weights of the point of the primitive on Q's ray (defined for vertices
// behind the eye too), so the value is sum E_j f_j / sum E_j: a ratio of affine functions of Q, whose range over the
// square lies at its corners (its level sets are lines), each evaluated as f_0 + sum_j E_j / sum E (f_j - f_0) (the
// weights once a pixel: cut_weights). False where sum E may be 0 in the square.
bool SceneOracle::cut_value(int pi, int slot, std::int32_t x, std::int32_t y, Iv& out, double& err) const {
  // With inputs interpolated anywhere within the pixel (latitude_), a device's point may lie
  // outside its triangle, as a helper's does (cut_slot): the piece's own interpolation.
  if (latitude_ > 0) return false;
  const Prim& t = prims_[std::size_t(pi)];
  const DrawGeometry::CutSource& c = geo_[std::size_t(t.draw)].cut_sources[std::size_t(t.cut_index)];
  CutWeights& m = cut_memo_;
  if (m.prim != pi || m.x != x || m.y != y) {
    m.prim = pi, m.x = x, m.y = y;
    m.ok = cut_weights(t, c, x, y, m.w);
  }
  if (!m.ok) return false;
  const auto value = [&](std::size_t j) {
    return slot >= kCutColourSlot ? c.color[j][std::size_t(slot - kCutColourSlot)] : c.extra[j][std::size_t(slot)];
  };
  err = slot >= kCutColourSlot ? c.color_err[std::size_t(slot - kCutColourSlot)] : c.extra_err[std::size_t(slot)];
  const Iv f0 = value(0), d1 = value(1) - f0, d2 = value(2) - f0;
  for (std::size_t corner = 0; corner < 4; ++corner) {
    const Iv f = f0 + m.w[corner][0] * d1 + m.w[corner][1] * d2;
    out = corner == 0 ? f : hull(out, f);
  }
  return out.finite();
}

// cut_value's weights E_1 / sum E and E_2 / sum E at the square's four corners; false where sum E
// may be 0 in the square (sum E is affine in Q: one strict sign at the corners, none of its zeros
// — the primitive's horizon, where the ratio has its pole — inside).
bool SceneOracle::cut_weights(const Prim& t, const DrawGeometry::CutSource& c, std::int32_t x, std::int32_t y,
                              std::array<std::array<Iv, 2>, 4>& w) const {
  const setup::ViewportIv& vp = cut_viewport_;
  const auto& edge = c.edge;
  std::array<std::array<Iv, 3>, 4> e;
  std::array<Iv, 4> sum;
  for (std::size_t corner = 0; corner < 4; ++corner) {
    // The device's sample point.
    const double half = t.cut_shift;
    const double sx = corner & 1 ? half : -half, sy = corner & 2 ? half : -half;
    const Iv qx = (Iv(double(x) + 0.5 + sx) - vp.ox) / vp.sx, qy = (Iv(double(y) + 0.5 + sy) - vp.oy) / vp.sy;
    for (std::size_t j = 0; j < 3; ++j) e[corner][j] = edge[j][0] * qx + edge[j][1] * qy + edge[j][2];
    sum[corner] = e[corner][0] + e[corner][1] + e[corner][2];
  }
  const bool positive = sum[0].lo > 0;
  for (const Iv& v : sum)
    if (!(positive ? v.lo > 0 : v.hi < 0)) return false;
  for (std::size_t corner = 0; corner < 4; ++corner)
    w[corner] = {e[corner][1] / sum[corner], e[corner][2] / sum[corner]};
  return true;
}

// Phong: world position, normal and colour interpolated at the sample (the draw's
// interpolation, the attribute budget of docs/tolerances.md), then lit (phong_lit).
std::array<Iv, 4> SceneOracle::phong_color(int pi, std::int32_t x, std::int32_t y) {
  const std::array<Iv, 3> r = weights(pi, x, y);
  // Pieces of clipped polygons: the polygon's values (interpolate, Prim::triangulated).
  const std::array<AttrPlane, 10>& planes = phong_planes_[std::size_t(pi)];
  std::array<Iv, 10> v;
  for (std::size_t k = 0; k < 10; ++k) v[k] = interpolate(pi, planes[k], r, x, y);
  const Prim& t = prims_[std::size_t(pi)];
  if (s_.draws[std::size_t(t.draw)].bump && !bump_.empty()) {
    // A bump map's uv and tangent, interpolated as the texture input is (tex_input).
    constexpr std::array<std::size_t, 5> slots{kTexSlot, kTexSlot + 1, kTangentSlot, kTangentSlot + 1,
                                               kTangentSlot + 2};
    std::array<Iv, 5> b;
    for (std::size_t k = 0; k < 5; ++k) {
      const std::size_t e = slots[k];
      b[k] = interpolate(pi, x, y, r, t.v[0].extra[e], t.v[1].extra[e], t.v[2].extra[e], t.poly_extra[e],
                         t.poly_extra_err[e], int(e));
    }
    return phong_lit(pi, v, &b);
  }
  return phong_lit(pi, v);
}

// The ten interpolated varyings (world position, normal, colour) of a Phong fragment lit: the
// normal renormalised, the lights applied (shade_iv), alpha the material's times the colour's.
// Every step is an interval function that is inclusion-isotone, so narrower varyings give a
// colour inside this one's (the fast pass's Phong histories, fast_pass.cpp).
std::array<Iv, 4> SceneOracle::phong_lit(int pi, std::array<Iv, 10> v, const std::array<Iv, 5>* bump) const {
  const Prim& t = prims_[std::size_t(pi)];
  const scene::Draw& d = s_.draws[std::size_t(t.draw)];
  // The reference's interpolated varyings are floats (FragmentBatch::var).
  if (p_.attribute_rounds_to_float)
    for (Iv& e : v)
      if (e.finite()) e = to_float32(e, UnormRounding::nearest);
  const ShaderPrecision& pr = shader_pr_;
  const LightingIv& lm = lighting_[std::size_t(t.draw)];
  const Iv3 P{v[0], v[1], v[2]};
  // No normals: the face normal of the primitive's world positions (lighting_setup).
  Iv3 N = has_vertex_normals(d) ? normalize_iv({v[3], v[4], v[5]}, pr) : setup_[std::size_t(pi)].face_normal;
  if (bump) N = bumped_normal(t.draw, N, *bump);
  Iv3 ka, kd;
  Iv alpha(lm.material.alpha);
  for (int k = 0; k < 3; ++k) ka[k] = Iv(lm.material.ambient[k]), kd[k] = Iv(lm.material.diffuse[k]);
  if (d.vertices.color.size() == d.vertices.position.size()) {
    for (int k = 0; k < 3; ++k) ka[k] = kd[k] = v[6 + std::size_t(k)];
    alpha = alpha * v[9];
  }
  const Iv vis = d.shadow ? shadow_visibility(t.draw, P) : Iv(1);
  const Iv3 I = shade_iv(lm, P, N, ka, kd, pr, vis);
  return {I[0], I[1], I[2], alpha};
}

// A bump map's tilt of the unit normal N (bump.hpp, lighting.hpp bump_normal_iv) at the
// interpolated uv and tangent `b` (s, t, T; the reference's rounded to float like its varyings).
// Inputs not bounded (infinite, or a texture that cannot be built): any unit vector.
Iv3 SceneOracle::bumped_normal(int draw, const Iv3& N, std::array<Iv, 5> b) const {
  const std::optional<BumpDraw>& bd = bump_[std::size_t(draw)];
  bool ok = bd.has_value();
  for (Iv& e : b) ok = ok && tex_varying(e, p_, false);
  if (!ok) return {Iv(-1, 1), Iv(-1, 1), Iv(-1, 1)};
  const std::array<Iv, 4> h = bump_heights(bd->heights, b[0], b[1], bd->step, p_, shader_pr_);
  return bump_normal_iv(N, {b[2], b[3], b[4]}, h, bd->scale, shader_pr_);
}

// A shadow map's visibility at world position P (shadow.hpp; the reference's position rounded to
// float like its varyings, phong_lit); no depth texture prepared: either.
Iv SceneOracle::shadow_visibility(int draw, const Iv3& P) const {
  const std::optional<ShadowDraw>& sd = shadow_[std::size_t(draw)];
  if (!sd) return Iv(0, 1);
  return shadow_visibility_iv(*sd, P, p_, shader_pr_);
}

// A lit colour as the fragment shader outputs it: each finite channel rounded to float (to
// nearest for the reference, else either neighbour).
std::array<Iv, 4> SceneOracle::lit_output(std::array<Iv, 4> c) const {
  const UnormRounding r = p_.attribute_rounds_to_float ? UnormRounding::nearest : UnormRounding::either_neighbour;
  for (Iv& v : c)
    if (v.finite()) v = to_float32(v, r);
  return c;
}

// Textured draws: the texture function of the sampler's envelope at the sample (per sample
// where tex_coords bounds (s, t), with the LOD interval of tex_lod; else the draw's texel hull,
// texture_envelope.hpp) and the untextured (lit or vertex) colour, rounded to float like the
// shader's output.
std::array<Iv, 4> SceneOracle::fragment_color(int pi, std::int32_t x, std::int32_t y) {
  std::array<std::array<Iv, 4>, TexelCandidates::kMax> c;
  const int n = fragment_colors(pi, x, y, c);
  for (int i = 1; i < n; ++i)
    for (std::size_t k = 0; k < 4; ++k) c[0][k] = hull(c[0][k], c[std::size_t(i)][k]);
  return c[0];
}

// fragment_color's colours, one per discrete texel value where the texture's sample has them
// (TexelCandidates: nearest filters, no level blend), else the one colour of the texture's hull.
int SceneOracle::fragment_colors(int pi, std::int32_t x, std::int32_t y,
                                 std::array<std::array<Iv, 4>, TexelCandidates::kMax>& out) {
  const Prim& t = prims_[std::size_t(pi)];
  const scene::Draw& d = s_.draws[std::size_t(t.draw)];
  if (!d.texture || t.wild) {
    out[0] = base_color(pi, x, y);
    return 1;
  }
  const auto& th = tex_[std::size_t(t.draw)];
  if (!th) {
    out[0].fill(Iv::entire());
    return 1;
  }
  std::array<Iv, 4> tex = th->hull;
  TexelCandidates cands;
  cands.discrete = false;
  std::array<TexCoordBox, 6> boxes;
  if (const int n = texture_hull_ ? 0 : tex_coords(pi, x, y, false, boxes); n > 0) {
    const Iv lambda = tex_lod(pi, x, y);
    cands.discrete = true;
    bool any = false;
    for (int i = 0; i < n; ++i) {
      const auto e = sample_envelope(*th, boxes[std::size_t(i)].s, boxes[std::size_t(i)].t, p_, lambda, &cands);
      for (std::size_t k = 0; k < 4; ++k) tex[k] = any ? hull(tex[k], e[k]) : e[k];
      any = true;
    }
  }
  const std::array<Iv, 4> f = base_color(pi, x, y);
  if (!cands.discrete || cands.n < 2) {
    out[0] = textured_output(d, tex, f);
    return 1;
  }
  // Each texel value as the filter gives it (kFilterSlack: sample_envelope's nearest widening).
  for (int i = 0; i < cands.n; ++i) {
    std::array<Iv, 4> v = cands.value[std::size_t(i)];
    for (Iv& c : v) c = widen(c, kFilterSlack);
    out[std::size_t(i)] = textured_output(d, v, f);
  }
  return cands.n;
}

// The texture function of a texture value `tex` and the untextured colour `f`, with the shader's
// float arithmetic, rounded to float like the shader's output.
std::array<Iv, 4> SceneOracle::textured_output(const scene::Draw& d, const std::array<Iv, 4>& tex,
                                               std::array<Iv, 4> f) const {
  const bool fin = std::all_of(f.begin(), f.end(), [](Iv v) { return v.finite(); });
  if (!fin && d.texture->function != scene::TextureFunction::replace) {
    // A channel the fragment colour leaves unbounded stays unbounded.
    for (Iv& v : f)
      if (!v.finite()) v = Iv::entire();
  }
  std::array<Iv, 4> c = apply_texture_function_iv(d.texture->function, tex, f);
  const bool reference = p_.attribute_rounds_to_float;
  for (int k = 0; k < 4; ++k) {
    Iv& v = c[std::size_t(k)];
    const bool depends = d.texture->function != scene::TextureFunction::replace;
    if (!v.finite() || !(v.lo <= v.hi) || (depends && !f[std::size_t(k)].finite())) {
      v = Iv::entire();
      continue;
    }
    // The shader's float arithmetic (a few operations): a few float ulps of the magnitude.
    v = widen(v, 0x1p-20 * (v.mag() + 1));
    v = to_float32(v, reference ? UnormRounding::nearest : UnormRounding::either_neighbour);
  }
  return c;
}

namespace {

// An interpolated texture input component as the device's varying: the reference rounds the
// fragment's own input to float, not a quad neighbour's (pipeline/shader.cpp evaluates those in
// double): `quad` admits both. False when not usable.
bool tex_varying(Iv& f, const PrecisionProfile& p, bool quad) {
  if (p.attribute_rounds_to_float && f.finite()) {
    const Iv rounded = to_float32(f, UnormRounding::nearest);
    f = quad ? hull(f, rounded) : rounded;
  }
  return f.finite() && f.lo <= f.hi;
}

// Whether a line's ends are the unclipped segment's: no z / w plane may cut it
// (Prim::line_exact_ends) and both ends lie within half the guard band (kGuard = 64 w) on x and y,
// so primitive_setup.cpp's clip_line left them where they were.
bool line_uncut(const Prim& t, const scene::Viewport& vp) {
  if (!t.line_exact_ends) return false;
  const double hw = std::abs(double(vp.width)) / 2, hh = std::abs(double(vp.height)) / 2;
  const double cx = double(vp.x) + double(vp.width) / 2, cy = double(vp.y) + double(vp.height) / 2;
  const double band = 32;
  for (const ScreenVertex& v : {t.v[0], t.v[1]})
    if (!(v.wx.mag() < INFINITY && std::abs(v.wx.lo - cx) < band * hw && std::abs(v.wx.hi - cx) < band * hw &&
          std::abs(v.wy.lo - cy) < band * hh && std::abs(v.wy.hi - cy) < band * hh))
      return false;
  return true;
}

// The attribute budget of interpolate() with a line's terms (docs/tolerances.md, line
// attributes): a device interpolates along the line (a wide line's rectangle included) with
// float planes, so even within the ends' hull a value carries it. The line's terms are set once
// a fragment: per-pixel gradient |b - a| / L, and perspective the ends' 1/w ratio and gradient
// (the 1/w plane's terms); budget() takes a value's ends a and b at pos = |x| + |y|.
struct LineBudget {
  LineBudget(const Prim& t, const PrecisionProfile& p, bool persp) : p_(p) {
    const double S = std::ldexp(1.0, p.subpixel_bits);
    Iv ax, ay, bx, by;
    line_end(t.v[0], S, ax, ay);
    line_end(t.v[1], S, bx, by);
    L_ = sqrt((bx - ax) * (bx - ax) + (by - ay) * (by - ay)).lo;
    if (!persp || !(L_ > 0)) return;
    const Iv q0 = t.v[0].inv_w, q1 = t.v[1].inv_w;
    const double qmin = std::min(q0.lo, q1.lo), qmax = std::max(q0.hi, q1.hi);
    unbounded_ = !(qmin > 0);  // an end at or behind the eye: no 1/w plane bounds it
    wratio_ = qmax / qmin, wgrad_ = (q1 - q0).mag() / L_ / qmin;
  }
  double budget(Iv a, Iv b, double pos) const {
    const double fmax = std::max(a.mag(), b.mag());
    if (!(L_ > 0)) return p_.attribute_ulps * 0x1p-24 * fmax + p_.attribute_abs_error;
    if (unbounded_) return INFINITY;
    const double g = (b - a).mag() / L_;
    const double e =
        p_.attribute_ulps * 0x1p-24 * (fmax + 2 * (g * wratio_ + 2 * fmax * wgrad_) * pos) + p_.attribute_abs_error;
    return std::isfinite(e) ? e : INFINITY;
  }

 private:
  const PrecisionProfile& p_;
  double L_ = 0, wratio_ = 1, wgrad_ = 0;
  bool unbounded_ = false;
};

// One texture input component of a line at parameter tt in [0, 1] (primsrast.adoc §Basic Line
// Segment Rasterization: perspective-correct with the ends' 1/w, or linear in t), within the ends'
// hull, widened by the line's budget `lb`.
Iv line_component(const Prim& t, const LineBudget& lb, bool persp, Iv tt, Iv a, Iv b, double pos) {
  Iv f = a + tt * (b - a);
  if (persp) {
    const Iv qa = (Iv(1) - tt) * t.v[0].inv_w, qb = tt * t.v[1].inv_w;
    f = (qa * a + qb * b) / (qa + qb);
  }
  // For t in [0, 1] the value is a convex combination of the ends'.
  const Iv h = hull(a, b);
  return widen(f.finite() ? clamp(f, h.lo, h.hi) : h, lb.budget(a, b, pos));
}

// The texture input of a line's or point's fragment at (x, y): a point's fragments take its
// vertex's (primsrast.adoc §Basic Point Rasterization), widened by the attribute budget of a
// point's colour; a line's the value at the parameter t of the centre's projection (§Basic Line
// Segment Rasterization, line_component; a wide Bresenham line's replicas also their sources':
// line_parameter) where its ends are the unclipped segment's
// (line_uncut). False (the draw's texel hull) beyond a line's ends (t extrapolates) and where a
// clip may have moved them.
bool line_point_input(const Prim& t, const scene::Draw& d, const scene::Viewport& vp, const PrecisionProfile& p,
                      std::size_t n, std::int32_t x, std::int32_t y, bool quad, std::array<Iv, 3>& in) {
  Iv tt(0);
  if (t.kind == PrimKind::line) {
    tt = line_parameter(t, x, y, p);
    if (!(tt.lo >= 0 && tt.hi <= 1) || !line_uncut(t, vp)) return false;
  }
  const bool persp = d.state.interpolation == scene::Interpolation::perspective;
  const double pos = std::abs(x + 0.5) + std::abs(y + 0.5);
  const std::optional<LineBudget> lb =
      t.kind == PrimKind::line ? std::optional<LineBudget>(std::in_place, t, p, persp) : std::nullopt;
  in = {Iv(0), Iv(0), Iv(0)};
  for (std::size_t k = 0; k < n; ++k) {
    const Iv a = t.v[0].extra[kTexSlot + k], b = t.v[1].extra[kTexSlot + k];
    if (!a.finite() || !b.finite()) return false;
    Iv f = lb ? line_component(t, *lb, persp, tt, a, b, pos)
              : widen(a, p.attribute_ulps * 0x1p-24 * a.mag() + p.attribute_abs_error);
    if (!tex_varying(f, p, quad)) return false;
    in[k] = f;
  }
  return true;
}

}  // namespace

// The texture input (uv: (s, t, 0); another projector: its object position or normal) of a
// fragment at pixel (x, y), which may lie outside its primitive (a helper invocation of the
// quad: a triangle's interpolation extrapolates). Flat interpolation: the provoking vertex's
// input exactly (any draw). Smooth interpolation (lit or unlit draws): a triangle's texture
// slots of extra (kTexSlot, geometry.hpp) with the interpolation envelope of phong_color; lines
// and points line_point_input. False where not bounded (the caller keeps the draw's texel hull).
bool SceneOracle::tex_input(int pi, std::int32_t x, std::int32_t y, bool quad, std::array<Iv, 3>& in) {
  const Prim& t = prims_[std::size_t(pi)];
  const scene::Draw& d = s_.draws[std::size_t(t.draw)];
  if (t.wild || !d.texture || !texture_inputs_complete(d)) return false;
  if (scene::is_environment_map(d.texture->projector)) return reflection_input(pi, x, y, quad, in);
  if (d.state.interpolation == scene::Interpolation::flat) {
    if (t.provoking >= d.vertices.position.size()) return false;
    texture_input(d, t.provoking, in, geo_[std::size_t(t.draw)].moved);
    return true;
  }
  const std::size_t n = d.texture->projector.type == scene::ProjectorType::uv ? 2 : 3;
  if (t.kind != PrimKind::triangle) return line_point_input(t, d, scene::effective_viewport(s_), p_, n, x, y, quad, in);
  const std::array<Iv, 3> r = weights(pi, x, y);
  in = {Iv(0), Iv(0), Iv(0)};
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t e = kTexSlot + k;
    Iv f = interpolate(pi, x, y, r, t.v[0].extra[e], t.v[1].extra[e], t.v[2].extra[e], t.poly_extra[e],
                       t.poly_extra_err[e], cut_slot(quad, int(e)));
    if (!tex_varying(f, p_, quad)) return false;
    in[k] = f;
  }
  return true;
}

// An environment map's input at (x, y): the reflection vector (lighting.hpp, reflection_iv) of the
// world position and normal interpolated as tex_input interpolates (the lighting slots of extra,
// kLitSlots), the reference's rounded to float like its varyings. Triangles with smooth
// interpolation only; false elsewhere (the draw's texel hull).
bool SceneOracle::reflection_input(int pi, std::int32_t x, std::int32_t y, bool quad, std::array<Iv, 3>& in) {
  const Prim& t = prims_[std::size_t(pi)];
  const scene::Draw& d = s_.draws[std::size_t(t.draw)];
  if (t.kind != PrimKind::triangle || d.state.interpolation == scene::Interpolation::flat) return false;
  const std::array<Iv, 3> r = weights(pi, x, y);
  std::array<Iv, kLitSlots> v;
  for (std::size_t e = 0; e < kLitSlots; ++e) {
    v[e] = interpolate(pi, x, y, r, t.v[0].extra[e], t.v[1].extra[e], t.v[2].extra[e], t.poly_extra[e],
                       t.poly_extra_err[e], cut_slot(quad, int(e)));
    if (!tex_varying(v[e], p_, quad)) return false;
  }
  in = reflection_iv({v[0], v[1], v[2]}, {v[3], v[4], v[5]}, local_viewer_, eye_, shader_pr_);
  for (const Iv& c : in)
    if (!c.finite() || !(c.lo <= c.hi)) return false;
  return true;
}

int SceneOracle::tex_coords(int pi, std::int32_t x, std::int32_t y, bool quad, std::array<TexCoordBox, 6>& out) {
  std::array<Iv, 3> in;
  if (!tex_input(pi, x, y, quad, in)) return 0;
  const scene::Projector& pr = s_.draws[std::size_t(prims_[std::size_t(pi)].draw)].texture->projector;
  return project_iv(pr.type, pr.axis, in, p_, out);
}

// lambda at a fragment: its 2x2 quad (pixels (2i, 2j) .. (2i+1, 2j+1)) gives the implicit
// derivatives, fine (per row / column) or coarse (one pair for the quad), so every difference
// across it is admitted: ds/dx in the hull of s(x0 + 1, y') - s(x0, y') over both rows y',
// ds/dy likewise over both columns, each from the (s, t) boxes at the quad's pixels (outside
// the triangle too: helper invocations extrapolate), widened by the device's float subtraction
// (shaders.adoc §Derivative Operations, textures.adoc §Scale Factor Operation). Flat inputs are
// the same in every invocation: zero derivatives. A point's quad shares its vertex's input
// (differences within the attribute budget's width, line_point_input); a line's derivatives are
// not bounded (a device may take them along the line or, as the reference, as 0): any lambda.
// One lambda serves the whole quad (memoised).
Iv SceneOracle::tex_lod(int pi, std::int32_t x, std::int32_t y) {
  const Prim& t = prims_[std::size_t(pi)];
  const scene::Draw& d = s_.draws[std::size_t(t.draw)];
  const TextureDraw& td = *tex_[std::size_t(t.draw)];
  if (d.state.interpolation == scene::Interpolation::flat) return lod_interval(td, {Iv(0), Iv(0), Iv(0), Iv(0)}, p_);
  if (t.kind == PrimKind::line) return Iv::entire();
  const std::int32_t x0 = x - (x & 1), y0 = y - (y & 1);
  if (lod_memo_.empty()) lod_memo_.resize(4096);
  const std::size_t slot = ((std::size_t(pi) * 0x9E3779B1u) ^ (std::size_t(std::uint32_t(y0)) * 0x85EBCA77u)) +
                           std::size_t(std::uint32_t(x0) >> 1);
  LodMemo& m = lod_memo_[slot & (lod_memo_.size() - 1)];
  if (m.prim == pi && m.qx == x0 && m.qy == y0) return m.lambda;
  TexCoordBox q[2][2];
  bool ok = true;
  for (int i = 0; i < 2 && ok; ++i)
    for (int j = 0; j < 2 && ok; ++j) {
      std::array<TexCoordBox, 6> b;
      const int n = tex_coords(pi, x0 + i, y0 + j, true, b);
      ok = n > 0;
      for (int k = 1; k < n; ++k)
        b[0].s = hull(b[0].s, b[std::size_t(k)].s), b[0].t = hull(b[0].t, b[std::size_t(k)].t);
      q[i][j] = b[0];
    }
  Iv lambda = Iv::entire();
  if (ok) {
    const double ulp = p_.attribute_rounds_to_float ? 0x1p-52 : 0x1p-23;  // the difference's rounding
    const auto diff = [&](Iv a, Iv b, Iv c, Iv e) {
      const Iv r = hull(a - b, c - e);
      return widen(r, ulp * r.mag() + 0x1p-126);
    };
    TexDerivatives D;
    D.dsdx = diff(q[1][0].s, q[0][0].s, q[1][1].s, q[0][1].s);
    D.dtdx = diff(q[1][0].t, q[0][0].t, q[1][1].t, q[0][1].t);
    D.dsdy = diff(q[0][1].s, q[0][0].s, q[1][1].s, q[1][0].s);
    D.dtdy = diff(q[0][1].t, q[0][0].t, q[1][1].t, q[1][0].t);
    lambda = lod_interval(td, D, p_);
  }
  m.prim = pi, m.qx = x0, m.qy = y0, m.lambda = lambda;
  return lambda;
}

std::array<Iv, 4> SceneOracle::base_color(int pi, std::int32_t x, std::int32_t y) {
  const Prim& t = prims_[std::size_t(pi)];
  const scene::Draw& d = s_.draws[std::size_t(t.draw)];
  std::array<Iv, 4> c;
  if (t.wild) {
    c.fill(Iv::entire());
    return c;
  }
  const bool reference = p_.attribute_rounds_to_float;
  if (d.shading && d.shading->model != scene::ShadingModel::unlit && d.shading->model != scene::ShadingModel::gouraud) {
    const PrimSetup& su = setup_[std::size_t(pi)];
    if (su.flat_lit)
      c = su.lit;
    else if (t.kind == PrimKind::triangle)
      c = phong_color(pi, x, y);
    else {
      // Phong on lines and points: not modelled; lit RGB is in [0, 1], alpha (material alpha
      // times the interpolated vertex alpha, which a line may extrapolate) unbounded.
      c = {Iv(0, 1), Iv(0, 1), Iv(0, 1), Iv::entire()};
    }
    return lit_output(c);  // stored as float (the fragment's output)
  }
  if (d.state.interpolation == scene::Interpolation::flat) {
    c = t.flat_color;
  } else if (t.kind == PrimKind::point) {
    // The vertex's values (primsrast.adoc §Basic Point Rasterization), delivered to the fragment
    // with the precision of any varying: the attribute budget (docs/tolerances.md; lavapipe
    // interpolates a point's outputs like a triangle's, about one ULP off).
    for (int k = 0; k < 4; ++k) {
      const Iv v0 = t.v[0].color[k];
      c[k] = v0.finite() ? widen(v0, p_.attribute_ulps * 0x1p-24 * v0.mag() + p_.attribute_abs_error) : v0;
      if (reference && c[k].finite()) c[k] = to_float32(c[k], UnormRounding::nearest);
    }
  } else if (t.kind == PrimKind::line) {
    // t = ((p_r - p_a).(p_b - p_a)) / |p_b - p_a|^2 at the fragment centre (or, for a wide
    // Bresenham line, at its replicas' sources: replica_reach), not clamped (primsrast.adoc
    // §Basic Line Segment Rasterization): a fragment beyond an end point extrapolates. Inside
    // [0, 1] the hull of the end values bounds every interpolation in exact arithmetic; every
    // value carries the line's budget (LineBudget).
    const Iv tt = line_parameter(t, x, y, p_);
    const bool persp = d.state.interpolation == scene::Interpolation::perspective;
    const LineBudget lb(t, p_, persp);
    const double pos = std::abs(x + 0.5) + std::abs(y + 0.5);
    for (int k = 0; k < 4; ++k) {
      const Iv h = hull(t.v[0].color[k], t.v[1].color[k]);
      Iv f = h;
      if (!(tt.lo >= 0 && tt.hi <= 1)) {
        if (persp) {
          const Iv qa = (Iv(1) - tt) * t.v[0].inv_w, qb = tt * t.v[1].inv_w;
          f = hull(h, (qa * t.v[0].color[k] + qb * t.v[1].color[k]) / (qa + qb));
        } else {
          f = hull(h, t.v[0].color[k] + tt * (t.v[1].color[k] - t.v[0].color[k]));
        }
        if (!f.finite())
          f = Iv::entire();
        else
          f = widen(f, p_.attribute_ulps * 0x1p-24 * f.mag());
      }
      c[k] = f.finite() ? widen(f, lb.budget(t.v[0].color[k], t.v[1].color[k], pos)) : f;
      if (reference && c[k].finite()) c[k] = to_float32(c[k], UnormRounding::nearest);
    }
  } else {
    const std::array<Iv, 3>& r = weights(pi, x, y);
    const PrimSetup& su = setup_[std::size_t(pi)];
    const double pos = std::abs(x + 0.5) + std::abs(y + 0.5);
    for (int k = 0; k < 4; ++k) {
      const Iv c0 = t.v[0].color[k];
      Iv f = c0 + r[1] * su.dcolor1[k] + r[2] * su.dcolor2[k];
      if (!t.stable) f = hull(f, hull(hull(t.v[0].color[k], t.v[1].color[k]), t.v[2].color[k]));
      const double err =
          su.color_err0[k] + su.color_err_pos[k] * pos + su.color_g[k] * t.clip_shift +
          sliver_budget(pi, x, y, su.color_range[std::size_t(k)], c0.mag() + su.color_range[std::size_t(k)],
                        d.state.interpolation == scene::Interpolation::perspective, p_.attribute_ulps);
      f = widen(f, err);
      Iv own;
      double cut_err = 0;
      if (t.cut_index >= 0 && cut_value(pi, kCutColourSlot + k, x, y, own, cut_err)) {
        // The primitive's own value (interpolate): the budget without the piece's clip move.
        const double budget = su.color_err0[k] + su.color_err_pos[k] * pos;
        f = cut_piece_value(t, own, t.poly_color[k], budget, cut_err);
      } else if (t.polygon) {
        f = polygon_value(t, f, widen(t.poly_color[k], err), t.poly_color_err[k], su.color_grad[k]);
      }
      if (reference && f.finite()) f = to_float32(f, UnormRounding::nearest);
      c[k] = f;
    }
  }
  return c;
}

Iv SceneOracle::fragment_depth(int pi, std::int32_t x, std::int32_t y) {
  const Prim& t = prims_[std::size_t(pi)];
  const scene::Draw& d = s_.draws[std::size_t(t.draw)];
  const scene::DepthFormat df = s_.framebuffer.depth;
  if (t.wild) return Iv(0, 1);
  Iv z;
  if (t.kind == PrimKind::point) {
    z = t.v[0].z;
    if (d.state.depth && d.state.depth->bias) return Iv::entire();  // *may* apply (docs/spec-rules.md §4)
  } else if (t.kind == PrimKind::line) {
    z = hull(t.v[0].z, t.v[1].z);
    if (d.state.depth && d.state.depth->bias) return Iv::entire();
    // z is linear in t (primsrast.adoc §Basic Line Segment Rasterization), t unclamped (and
    // widened for a wide Bresenham line's replicas: line_parameter).
    const Iv tt = line_parameter(t, x, y, p_);
    if (!(tt.lo >= 0 && tt.hi <= 1)) {
      z = hull(z, t.v[0].z + tt * (t.v[1].z - t.v[0].z));
      z = z.finite() ? widen(z, p_.depth_ulps * 0x1p-24 * z.mag()) : Iv::entire();
    }
  } else {
    const std::array<Iv, 3>& b = bary(pi, x, y);
    const PrimSetup& su = setup_[std::size_t(pi)];
    z = t.v[0].z + b[1] * su.dz1 + b[2] * su.dz2;
    if (!t.stable) z = hull(z, hull(hull(t.v[0].z, t.v[1].z), t.v[2].z));
    // Error budget: float plane equation anchored anywhere in the framebuffer (lavapipe: pixel
    // (0,0)): depth_ulps ULP of |z| + |dz/dx x| + |dz/dy y|, plus depth_lsb_error LSB.
    const double g = su.depth_g;
    const double pos = std::abs(x + 0.5) + std::abs(y + 0.5);
    double err = p_.depth_ulps * 0x1p-24 * (z.mag() + 2 * g * pos) + g * t.clip_shift +
                 sliver_budget(pi, x, y, su.z_range, 0, false, p_.depth_ulps);
    if (df == scene::DepthFormat::d16 || df == scene::DepthFormat::d24)
      err += p_.depth_lsb_error * std::ldexp(1.0, -unorm_bits(df));
    else
      err += p_.depth_lsb_error * 0x1p-24 * z.mag();
    z = widen(z, err);
    // Pieces of clipped polygons: any triangulation (snapped differently) may be the device's:
    // the piece's own plane widened (Prim::triangulated), or the polygon's hull.
    if (t.polygon) z = polygon_value(t, z, widen(t.poly_z, err + 0x1p-12 * t.poly_z.width()), t.poly_z_err, g, true);
    if (p_.defect_bias_any_fraction) {
      // softpipe-depth-bias-vertex-clamp: sum_k b_k clamp01(z_k + o) over the device's vertices,
      // within the hull of the clamped vertex sums (any vertex of the polygon's is a convex
      // combination of ours, clamp01 monotonic) and, where no clamp bites, between the unbiased
      // and the biased plane.
      Iv v = clamp(t.v[0].z + t.depth_bias, 0, 1);
      for (int k = 1; k < 3; ++k) v = hull(v, clamp(t.v[std::size_t(k)].z + t.depth_bias, 0, 1));
      if (t.polygon) v = hull(v, clamp(t.poly_z + t.depth_bias, 0, 1));
      z = hull(z + hull(t.depth_bias, Iv(0)), v);
    } else {
      z = z + t.depth_bias;
    }
  }
  if (d.state.depth && d.state.depth->clamp && !p_.defect_depth_clamp_skipped) {
    const scene::Viewport vp = scene::effective_viewport(s_);
    z = clamp(z, std::min(vp.min_depth, vp.max_depth), std::max(vp.min_depth, vp.max_depth));
  }
  return z;
}

PixelEnvelope SceneOracle::evaluate(std::int32_t x, std::int32_t y, const Relax& relax) {
  PixelEnvelope env;
  evaluate(x, y, relax, env);
  return env;
}

FragmentInput SceneOracle::fragment_input(const PixelFragment& f, std::int32_t x, std::int32_t y, const Relax& relax) {
  const Prim& t = prims_[std::size_t(f.prim)];
  const scene::State& st = s_.draws[std::size_t(t.draw)].state;
  const scene::Framebuffer& fbd = s_.framebuffer;
  FragmentInput in;
  in.prim = &t, in.state = &st;
  in.colors = fragment_colors(f.prim, x, y, in.color_candidates);
  // A shader may flush a denormal input or result to zero unless it declares DenormPreserve,
  // which no target's shader does (spirvenv.adoc §Precision and Operation of SPIR-V
  // Instructions; docs/spec-rules.md §9). So a channel that may hold a
  // non-zero value below the least normal float in magnitude may also be 0 (lavapipe flushes:
  // goldens/hard/alpha-denormal-flat-rgba32f.json). Lit and interpolated colours carry this in
  // their own budgets already; a flat colour is otherwise exact.
  if (shader_flush_)
    for (int i = 0; i < in.colors; ++i)
      for (Iv& c : in.color_candidates[std::size_t(i)])
        if (c.lo < kFloatMinNormal && c.hi > -kFloatMinNormal) c = hull(c, Iv(0));
  in.depth_on = fbd.depth != scene::DepthFormat::none && st.depth && st.depth->test;
  in.depth_write = in.depth_on && st.depth->write;
  if (in.depth_on || in.depth_write) {
    const Iv z = fragment_depth(f.prim, x, y);
    in.depth = stored_depth(z, fbd.depth, p_);
    in.depth_write_any_stencil = p_.defect_depth_unorm_unclamped && fbd.depth == scene::DepthFormat::d24 &&
                                 fbd.stencil && !(z.lo >= 0 && z.hi <= 1);
  }
  in.stencil_on = fbd.stencil && st.stencil.has_value();
  take_candidate(in, 0, fbd.color == scene::ColorFormat::rgba8, relax);
  return in;
}

// Candidate colour i as the fragment's colour, with its alpha test's outcomes.
void SceneOracle::take_candidate(FragmentInput& in, int i, bool unorm8, const Relax& relax) {
  in.color = in.color_candidates[std::size_t(i)];
  if (in.state->alpha_test) alpha_test(*in.state->alpha_test, in.color[3], unorm8, relax, in.alpha_pass, in.alpha_fail);
}

// The fragment's operations on every scenario, once a candidate colour where its texture sample
// is one of a few discrete texel values (fragment_colors): each candidate is its own scenario,
// its alpha test taken on its own alpha.
void SceneOracle::apply_fragment(const PixelFragment& f, std::int32_t x, std::int32_t y, const Relax& relax,
                                 std::vector<Scenario>& cur) {
  FragmentInput in = fragment_input(f, x, y, relax);
  const bool unorm8 = s_.framebuffer.color == scene::ColorFormat::rgba8;
  static thread_local std::vector<Scenario> next;  // scratch (apply_fragment is not re-entered)
  next.clear();
  for (int i = 0; i < in.colors; ++i) {
    if (i > 0) take_candidate(in, i, unorm8, relax);
    for (const Scenario& sc : cur) fragment_operations(in, f, relax, unorm8, p_, sc, next);
  }
  cur.clear();
  for (const Scenario& s : next) add_distinct(cur, s);
  cap_scenarios(cur, envelope_stats);
}

// The edges (vertices) of one polygon drawn in polygon mode line (point) are one primitive: the
// order in which a device rasterizes them, and so blends their fragments at a shared pixel, is
// not specified (primsrast.adoc §Polygon Mode names no order; seed 3718: the reference starts
// the clipped polygon's edge loop at another vertex). The end of the group that starts at
// frags_[i] (one past it for a triangle's fragment).
std::size_t SceneOracle::unordered_group_end(std::size_t i) const {
  const Prim& t = prims_[std::size_t(frags_[i].prim)];
  std::size_t j = i + 1;
  if (t.kind == PrimKind::triangle) return j;
  while (j < frags_.size()) {
    const Prim& u = prims_[std::size_t(frags_[j].prim)];
    if (u.draw != t.draw || u.prim != t.prim || u.kind == PrimKind::triangle) break;
    ++j;
  }
  return j;
}

// Every order of the group frags_[i, j) is a scenario; more than kMaxUnorderedGroup fragments:
// anything (sound).
void SceneOracle::apply_unordered(std::size_t i, std::size_t j, std::int32_t x, std::int32_t y, const Relax& relax,
                                  std::vector<Scenario>& cur) {
  if (j - i > std::size_t(kMaxUnorderedGroup)) {
    Scenario any;
    any.color.fill(Iv::entire());
    any.depth = Iv::entire();
    any.stencil.set();
    cur = {any};
    return;
  }
  std::vector<std::size_t> order(j - i);
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = i + k;
  std::vector<Scenario> all;
  do {
    std::vector<Scenario> run = cur;
    for (std::size_t k : order) apply_fragment(frags_[k], x, y, relax, run);
    all.insert(all.end(), run.begin(), run.end());
  } while (std::next_permutation(order.begin(), order.end()));
  cur.clear();
  for (const Scenario& sc : all) add_distinct(cur, sc);
  cap_scenarios(cur, envelope_stats);
}

void SceneOracle::evaluate(std::int32_t x, std::int32_t y, const Relax& relax, PixelEnvelope& env) {
  env.states.clear();
  fragments(x, y, relax, frags_);
  texture_hull_ = relax.texture_hull;
  // No fragment: the clear state (the clear converts like a write: envelope_setup.cpp).
  if (frags_.empty()) {
    env.color = clear_.color, env.depth = clear_.depth, env.stencil = clear_.stencil;
    env.states.push_back(clear_);
    texture_hull_ = false;
    return;
  }
  // The fragments in draw order through the fragment operations, from the clear state.
  static thread_local std::vector<Scenario> cur;  // scratch, reused from pixel to pixel
  Scenario init;
  init.color = clear_.color, init.depth = clear_.depth, init.stencil = clear_.stencil;
  cur.assign(1, init);
  for (std::size_t i = 0; i < frags_.size();) {
    const std::size_t j = unordered_group_end(i);
    if (j - i == 1)
      apply_fragment(frags_[i], x, y, relax, cur);
    else
      apply_unordered(i, j, x, y, relax, cur);
    i = j;
  }
  texture_hull_ = false;
  // The envelope: the final scenarios and their hull.
  for (const Scenario& c : cur) env.states.push_back({c.color, c.depth, c.stencil});
  env.color = cur[0].color;
  env.depth = cur[0].depth;
  env.stencil = cur[0].stencil;
  for (std::size_t i = 1; i < cur.size(); ++i) {
    for (int c = 0; c < 4; ++c) env.color[c] = hull(env.color[c], cur[i].color[c]);
    env.depth = hull(env.depth, cur[i].depth);
    env.stencil |= cur[i].stencil;
  }
}

}  // namespace rasterproof::oracles
