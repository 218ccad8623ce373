// The per-vertex part of the coverage oracle's set-up (vertex_setup.hpp): object draws' clip
// positions through projection * view * model with a bound of the transform's float error (cot
// of the half field of view by MPFR), the lighting and texture inputs at the vertices, and the
// window transform: window coordinates as intervals, then the candidate box of snapped
// positions (for `either` rounding floor(lo * 2^bits) .. ceil(hi * 2^bits), for nearest-even
// the round of both ends; where the double enclosure cannot decide a bound, rationals do).
#include "oracles/vertex_setup.hpp"

#include "oracles/bump.hpp"
#include "oracles/exact.hpp"
#include "oracles/lighting.hpp"
#include "oracles/texture_envelope.hpp"

namespace rasterproof::oracles::setup {

namespace {

using M4 = std::array<std::array<double, 4>, 4>;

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
V3 cross(V3 a, V3 b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }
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
    if (auto* p = std::get_if<scene::Perspective>(&c.projection))
      proj = perspective(*p);
    else if (auto* o = std::get_if<scene::Ortho>(&c.projection))
      proj = ortho(*o);
    else
      proj = from_scene(std::get<scene::Mat4>(c.projection));
  }
  const M4 model = d.model ? from_scene(*d.model) : identity();
  t.m = mul(mul(proj, view), model);
  t.abs_m = mul(mul(absm(proj), absm(view)), absm(model));
  return t;
}

double rne(double v) { return std::nearbyint(v); }

// Snapped candidate range of one window coordinate: `lower_end` / `upper_end` enclose the exact
// window coordinate minus / plus the device's error.
bool snap_coord(Iv lower_end, Iv upper_end, const PrecisionProfile& p, std::int64_t& lo, std::int64_t& hi,
                bool& decided, SnapRounding rounding) {
  const double S = std::ldexp(1.0, p.subpixel_bits);
  const double a0 = lower_end.lo * S, a1 = lower_end.hi * S;
  const double b0 = upper_end.lo * S, b1 = upper_end.hi * S;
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

}  // namespace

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

bool to_screen(const VertexIn& in, const ViewportIv& vp, const PrecisionProfile& p, CoverageStats& st,
               ScreenVertex& out) {
  const Iv W = in.pos[3];
  if (!(W.lo > 0)) return false;
  const Iv xd = in.pos[0] / W, yd = in.pos[1] / W, zd = in.pos[2] / W;
  const Iv cx = vp.sx * xd + vp.ox, cy = vp.sy * yd + vp.oy;
  if (!cx.finite() || !cy.finite()) return false;
  // The window transform's error, and a float rasterizer's coverage error (coverage_rel_error)
  // as a displacement of the vertex.
  const double win = (vp.sx * xd).mag() + vp.ox.mag() + (vp.sy * yd).mag() + vp.oy.mag();
  double ex = p.window_rel_error * ((vp.sx * xd).mag() + vp.ox.mag()) + p.window_abs_error + p.coverage_rel_error * win;
  double ey = p.window_rel_error * ((vp.sy * yd).mag() + vp.oy.mag()) + p.window_abs_error + p.coverage_rel_error * win;
  const SnapRounding rounding = in.guard_vertex ? SnapRounding::either : p.snap;
  out.wx = widen(cx, ex);
  out.wy = widen(cy, ey);
  const Iv z = vp.sz * zd + vp.oz;
  out.z = widen(z, p.window_rel_error * ((vp.sz * zd).mag() + vp.oz.mag()) + p.window_abs_error);
  out.inv_w = Iv(1) / W;
  out.color = in.color;
  out.extra = in.extra;
  // The same input position is the same window position only through the same viewport.
  out.key = in.key;
  for (const Iv* c : {&vp.sx, &vp.sy, &vp.sz, &vp.ox, &vp.oy, &vp.oz}) out.key = mix(out.key, bits_of(c->lo));
  bool dx = false, dy = false;
  const double g = in.guard_vertex ? std::ldexp(kGuardVertexSnapSubpixels, -p.subpixel_bits) : 0;
  if (!snap_coord(cx - Iv(ex + g), cx + Iv(ex + g), p, out.xlo, out.xhi, dx, rounding)) return false;
  if (!snap_coord(cy - Iv(ey + g), cy + Iv(ey + g), p, out.ylo, out.yhi, dy, rounding)) return false;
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
                                axis == 0 ? vp.ox.lo : vp.oy.lo, e, p.subpixel_bits, p.snap, l2, h2)) {
      lo = std::max(lo, l2);
      hi = std::min(hi, h2);
      if (lo > hi) std::swap(lo, hi);  // cannot happen; keep the box well-formed
    }
  };
  exact_fix(0, dx, out.xlo, out.xhi);
  exact_fix(1, dy, out.ylo, out.yhi);
  return true;
}

// The clip position of each vertex with its error (vertexpostproc.adoc): clip draws take their
// floats at their exact value; object draws compose projection * view * model and carry the
// profile's transform error, the double evaluation here, and (reference) the final rounding of
// the clip position to float. `finite[i]`: the position is finite.
std::vector<VertexIn> clip_positions(const scene::Scene& s, const scene::Draw& d, const PrecisionProfile& p,
                                     const ObjectPositions& moved, std::vector<bool>& finite) {
  const bool object = d.space == scene::Space::object;
  const Transform tf = object ? draw_transform(s, d) : Transform{};
  const std::size_t nv = d.vertices.position.size();
  const bool has_color = d.vertices.color.size() == nv;
  std::vector<VertexIn> vin(nv);
  finite.assign(nv, true);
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
      // A displaced vertex: the box's centre, its half-width carried through the matrix.
      std::array<double, 4> c{pos[0], pos[1], pos[2], pos[3]}, rad{0, 0, 0, 0};
      if (i < moved.size())
        for (std::size_t k = 0; k < 4; ++k) {
          c[k] = moved[i][k].mid();
          rad[k] = std::max(moved[i][k].hi - c[k], c[k] - moved[i][k].lo);
          finite[i] = finite[i] && moved[i][k].finite();
        }
      for (int r = 0; r < 4; ++r) {
        double acc = 0, mag = 0, am = 0, spread = 0;
        for (std::size_t k = 0; k < 4; ++k) {
          acc += tf.m[r][k] * c[k];
          mag += tf.abs_m[r][k] * (std::abs(c[k]) + rad[k]);
          am += std::abs(tf.m[r][k] * c[k]);
          spread += std::abs(tf.m[r][k]) * rad[k];
        }
        double e = p.transform_rel_error * mag + 0x1p-50 * am + spread * (1 + 0x1p-50);
        if (p.name == "reference") e += 0x1p-24 * std::abs(acc) * (1 + 0x1p-20) + 0x1p-149;
        v.pos[r] = widen(Iv(acc), e);
        finite[i] = finite[i] && std::isfinite(acc);
      }
    }
    std::uint64_t h = 0x12345;
    for (int k = 0; k < 4; ++k) h = mix(mix(h, bits_of(v.pos[k].lo)), bits_of(v.pos[k].hi));
    v.key = h;
  }
  return vin;
}

// Textured draws (lit or not) carry the texture input in extra[kTexSlot..kTexSlot + 2]: (s, t, 0)
// of the uv projector, another projector's input (texture_envelope.hpp).
void add_texture_inputs(const scene::Draw& d, const ObjectPositions& moved, std::vector<VertexIn>& vin) {
  for (std::size_t i = 0; i < vin.size(); ++i) {
    std::array<Iv, 3> in;
    texture_input(d, i, in, moved);
    for (std::size_t k = 0; k < 3; ++k) vin[i].extra[kTexSlot + k] = in[k];
  }
}

bool bump_inputs_complete(const scene::Draw& d) {
  const std::size_t n = d.vertices.position.size();
  return d.bump && d.vertices.tangent.size() == n && d.vertices.uv.size() == n &&
         (!d.texture || d.texture->projector.type == scene::ProjectorType::uv);
}

void add_bump_inputs(const scene::Draw& d, const PrecisionProfile& p, std::vector<VertexIn>& vin) {
  const std::vector<Iv3> tangent = tangent_inputs(d, p);
  for (std::size_t i = 0; i < vin.size(); ++i) {
    for (std::size_t k = 0; k < 3; ++k) vin[i].extra[kTangentSlot + k] = tangent[i][k];
    if (!d.texture)
      for (std::size_t k = 0; k < 2; ++k) vin[i].extra[kTexSlot + k] = Iv(double(d.vertices.uv[i][k]));
  }
}

void add_world_inputs(const scene::Draw& d, const PrecisionProfile& p, const ObjectPositions& moved,
                      std::vector<VertexIn>& vin) {
  const auto inputs = vertex_inputs(d, p, moved);
  for (std::size_t i = 0; i < vin.size(); ++i) std::copy(inputs[i].begin(), inputs[i].end(), vin[i].extra.begin());
}

// Lighting inputs (lighting.hpp): world position and normal per vertex in extra[0..5]; Gouraud
// lights every vertex here, so clipping and interpolation carry the lit colour (stored as float
// varyings).
void add_lighting_inputs(const scene::Scene& s, const scene::Draw& d, const PrecisionProfile& p,
                         const ObjectPositions& moved, std::vector<VertexIn>& vin) {
  add_world_inputs(d, p, moved, vin);
  if (d.shading->model != scene::ShadingModel::gouraud) return;
  const bool has_color = d.vertices.color.size() == vin.size();
  const ShaderPrecision pr = shader_precision(p);
  const LightingIv lm = make_lighting_iv(s, *d.shading, pr);
  for (std::size_t i = 0; i < vin.size(); ++i) {
    const Extra& in = vin[i].extra;
    const Iv3 P{in[0], in[1], in[2]};
    const Iv3 N{in[3], in[4], in[5]};
    Iv3 ka, kd;
    Iv alpha(lm.material.alpha);
    for (int k = 0; k < 3; ++k) ka[k] = Iv(lm.material.ambient[k]), kd[k] = Iv(lm.material.diffuse[k]);
    if (has_color) {
      for (int k = 0; k < 3; ++k) ka[k] = kd[k] = vin[i].color[k];
      alpha = alpha * vin[i].color[3];
    }
    const Iv3 I = shade_iv(lm, P, N, ka, kd, pr);
    for (int k = 0; k < 3; ++k) vin[i].color[k] = widen(I[k], 0x1p-24 * I[k].mag());
    vin[i].color[3] = widen(alpha, 0x1p-24 * alpha.mag());
  }
}

}  // namespace rasterproof::oracles::setup

namespace rasterproof::oracles {

using namespace setup;

ScreenVertex screen_vertex(double x, double y, double z, const PrecisionProfile& p, CoverageStats& st) {
  // A clip-space vertex at w = 1 in a viewport whose transform is the identity on pixels is not
  // expressible; build the screen vertex directly from the exact window position.
  ScreenVertex v;
  const double ex = p.window_rel_error * std::abs(x) + p.window_abs_error;
  const double ey = p.window_rel_error * std::abs(y) + p.window_abs_error;
  v.wx = widen(Iv(x), ex);
  v.wy = widen(Iv(y), ey);
  v.z = Iv(z);
  v.inv_w = Iv(1);
  v.color = {Iv(1), Iv(1), Iv(1), Iv(1)};
  v.key = mix(bits_of(x), bits_of(y));
  bool d = false;
  snap_coord(Iv(x) - Iv(ex), Iv(x) + Iv(ex), p, v.xlo, v.xhi, d, p.snap);
  snap_coord(Iv(y) - Iv(ey), Iv(y) + Iv(ey), p, v.ylo, v.yhi, d, p.snap);
  ++st.snap_fast;
  return v;
}

}  // namespace rasterproof::oracles
