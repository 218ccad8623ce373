#include "oracles/lighting.hpp"

#include <cmath>
#include <numbers>

namespace rasterproof::oracles {

namespace {

// One operation's result widened by its error bound (ULP of the result, plus the flush).
Iv rnd(Iv r, double ulps, const ShaderPrecision& pr) {
  if (!(r.lo <= r.hi)) return Iv::entire();
  if (!r.finite()) return r;
  return widen(r, ulps * pr.ulp * r.mag() + pr.flush);
}
Iv add(Iv a, Iv b, const ShaderPrecision& pr) { return rnd(a + b, pr.op_ulps, pr); }
Iv sub(Iv a, Iv b, const ShaderPrecision& pr) { return rnd(a - b, pr.op_ulps, pr); }
Iv mul(Iv a, Iv b, const ShaderPrecision& pr) { return rnd(a * b, pr.op_ulps, pr); }
Iv div(Iv a, Iv b, const ShaderPrecision& pr) { return rnd(a / b, pr.div_ulps, pr); }
Iv dot(const Iv3& a, const Iv3& b, const ShaderPrecision& pr) {
  return add(add(mul(a[0], b[0], pr), mul(a[1], b[1], pr), pr), mul(a[2], b[2], pr), pr);
}
Iv3 sub3(const Iv3& a, const Iv3& b, const ShaderPrecision& pr) {
  return {sub(a[0], b[0], pr), sub(a[1], b[1], pr), sub(a[2], b[2], pr)};
}
// inversesqrt: 2 ULP (spirvenv.adoc precision table).
Iv rsqrt(Iv x, const ShaderPrecision& pr) {
  if (!(x.hi > 0)) return Iv::entire();
  const double lo = x.hi == INFINITY ? 0 : 1 / std::sqrt(x.hi);
  const double hi = x.lo > 0 ? 1 / std::sqrt(x.lo) : INFINITY;
  return rnd(outward(lo, hi), pr.rsqrt_ulps + 1, pr);
}
// sqrt: inherited from 1 / inversesqrt(x).
Iv sqrt_iv(Iv x, const ShaderPrecision& pr) {
  if (x.lo <= 0 && x.hi >= 0 && x.hi < 0x1p-100) return Iv(0, 0x1p-50);
  return div(Iv(1), rsqrt(x, pr), pr);
}
// pow(x, n), x >= 0 (callers clamp), n >= 0: monotone in x. Error inherited from
// exp2(n log2 x): log2 x within 3 ULP (2^-21 absolute on [0.5, 2]), the product one ULP, exp2
// within 3 + 2|a| ULP; an error d in a is a relative error d ln 2 of the result.
Iv pow_iv(Iv x, double n, const ShaderPrecision& pr) {
  x = max(x, Iv(0));
  if (n == 0) return Iv(1);  // x^0 = 1 (pow(0, 0) is undefined in GLSL; the reference gives 1)
  const auto one = [&](double v, bool upper) {
    if (v <= 0) return upper ? (pr.fp32_pow ? pr.flush : 0.0) : 0.0;
    const double r = std::pow(v, n);
    if (!pr.fp32_pow) return upper ? up(up(r)) : down(down(r));
    const double l2 = std::log2(v);
    const double log_err = (v >= 0.5 && v <= 2) ? 0x1p-21 : 3 * pr.ulp * std::abs(l2);
    const double a = std::abs(n * l2);
    const double a_err = std::abs(n) * log_err + pr.ulp * a;
    const double rel = a_err * std::numbers::ln2 * 1.01 + (3 + 2 * a) * pr.ulp + 4 * 0x1p-52;
    return upper ? r * (1 + rel) + pr.flush : std::max(0.0, r * (1 - rel) - pr.flush);
  };
  return {one(x.lo, false), one(x.hi, true)};
}

Iv3 to_iv3(const scene::Vec3& v) { return {Iv(v[0]), Iv(v[1]), Iv(v[2])}; }

using Vec3d = std::array<double, 3>;
Vec3d dcross(const Vec3d& a, const Vec3d& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

}  // namespace

ShaderPrecision shader_precision(const PrecisionProfile& p) {
  ShaderPrecision r;
  if (p.name == "reference") {
    r.ulp = 0x1p-52;
    r.op_ulps = 0.5;  // round to nearest
    r.div_ulps = 0.5;
    r.rsqrt_ulps = 2;  // 1 / std::sqrt: two roundings
    r.flush = 0x1p-1000;
    r.constant_rel = 0x1p-50;
    r.fp32_pow = false;
    r.zero_normal_is_zero = true;
  }
  return r;
}

Iv3 normalize_iv(const Iv3& v, const ShaderPrecision& pr) {
  const bool zero = v[0].lo == 0 && v[0].hi == 0 && v[1].lo == 0 && v[1].hi == 0 && v[2].lo == 0 && v[2].hi == 0;
  if (zero) return pr.zero_normal_is_zero ? Iv3{Iv(0), Iv(0), Iv(0)} : Iv3{Iv::entire(), Iv::entire(), Iv::entire()};
  const Iv d = dot(v, v, pr);
  const Iv s = rsqrt(d, pr);
  Iv3 r{mul(v[0], s, pr), mul(v[1], s, pr), mul(v[2], s, pr)};
  // Each component of a unit vector lies in [-1, 1] (up to the rounding of the factors).
  for (Iv& c : r) c = clamp(c, -1 - 16 * pr.ulp, 1 + 16 * pr.ulp);
  // The reference returns 0 for a vector whose length is 0 or not finite.
  if (pr.zero_normal_is_zero && d.lo <= 0)
    for (Iv& c : r) c = hull(c, Iv(0));
  return r;
}

LightingIv make_lighting_iv(const scene::Scene& s, const scene::Shading& sh, const ShaderPrecision& pr) {
  LightingIv m;
  m.reflection = sh.reflection;
  if (auto it = s.materials.find(sh.material); it != s.materials.end()) m.material = it->second;
  for (const scene::Light& l : s.lights) {
    if (l.type == scene::LightType::ambient) {
      for (int c = 0; c < 3; ++c) m.ambient_light[c] = m.ambient_light[c] + Iv(l.color[c]);
      continue;
    }
    LightIv r;
    r.type = l.type;
    r.color = to_iv3(l.color);
    r.position = to_iv3(l.position);
    // The light's direction is an application constant: its normalisation is the
    // application's (double here, rounded to float: constant_rel).
    const Vec3d dir = dnormalize({l.direction[0], l.direction[1], l.direction[2]});
    for (int k = 0; k < 3; ++k) {
      r.spot_dir[k] = widen(Iv(dir[k]), pr.constant_rel * std::abs(dir[k]) + 0x1p-60);
      r.to_light[k] = -r.spot_dir[k];
    }
    if (l.attenuation && l.type != scene::LightType::directional) {
      r.attenuated = true;
      r.c1 = Iv((*l.attenuation)[0]);
      r.c2 = Iv((*l.attenuation)[1]);
      r.c3 = Iv((*l.attenuation)[2]);
    }
    if (l.type == scene::LightType::spot) {
      r.exponent = l.exponent;
      if (l.cutoff_deg >= 180) {
        r.cos_cutoff = Iv(-2);
      } else {
        const double c = std::cos(double(l.cutoff_deg) * std::numbers::pi / 180.0);
        r.cos_cutoff = widen(Iv(c), pr.constant_rel * std::abs(c) + 0x1p-50);
      }
    }
    m.lights.push_back(r);
  }
  m.specular =
      sh.reflection != scene::Reflection::lambert && m.material.specular != scene::Vec3{0, 0, 0} && !m.lights.empty();
  m.local_viewer = eye_iv(s, m.eye);
  return m;
}

bool eye_iv(const scene::Scene& s, Iv3& eye) {
  if (!s.camera) return false;
  if (const auto* la = std::get_if<scene::LookAt>(&s.camera->view)) {
    eye = to_iv3(la->eye);
    return true;
  }
  // eye = -A^-1 t for a view matrix [A t]: an application constant, in double here.
  const scene::Mat4& v = std::get<scene::Mat4>(s.camera->view);
  double a[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) a[i][j] = v[i][j];
  double c[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      c[i][j] = a[i1][j1] * a[i2][j2] - a[i1][j2] * a[i2][j1];
    }
  const double det = a[0][0] * c[0][0] + a[0][1] * c[0][1] + a[0][2] * c[0][2];
  const bool ok = std::fabs(det) > 0 && std::isfinite(det);
  for (int i = 0; i < 3; ++i) {
    double e = 0;
    for (int k = 0; k < 3; ++k) e -= (ok ? c[k][i] / det : (k == i ? 1.0 : 0.0)) * v[k][3];
    eye[i] = widen(Iv(e), 0x1p-40 * (std::abs(e) + 1));
  }
  return true;
}

Iv3 reflection_iv(const Iv3& P, const Iv3& n, bool local_viewer, const Iv3& eye, const ShaderPrecision& pr) {
  const Iv3 N = normalize_iv(n, pr);
  const Iv3 V = local_viewer ? normalize_iv(sub3(eye, P, pr), pr) : Iv3{Iv(0), Iv(0), Iv(1)};
  const Iv nv2 = mul(Iv(2), dot(N, V, pr), pr);
  return {sub(mul(nv2, N[0], pr), V[0], pr), sub(mul(nv2, N[1], pr), V[1], pr), sub(mul(nv2, N[2], pr), V[2], pr)};
}

Iv shader_add(Iv a, Iv b, const ShaderPrecision& pr) { return add(a, b, pr); }
Iv shader_sub(Iv a, Iv b, const ShaderPrecision& pr) { return sub(a, b, pr); }
Iv shader_mul(Iv a, Iv b, const ShaderPrecision& pr) { return mul(a, b, pr); }
Iv shader_div(Iv a, Iv b, const ShaderPrecision& pr) { return div(a, b, pr); }

bool has_vertex_normals(const scene::Draw& d) {
  return d.vertices.normal.size() == d.vertices.position.size() || d.shading->normals == scene::NormalSource::average;
}

Iv float_varying(Iv v, bool reference) {
  if (!v.finite()) return v;
  float lo = float(v.lo), hi = float(v.hi);
  if (!reference) lo = std::nextafter(lo, -INFINITY), hi = std::nextafter(hi, INFINITY);
  return hull(v, Iv(double(lo), double(hi)));
}

std::array<double, 3> dnormalize(const std::array<double, 3>& v) {
  const double l = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (!(l > 0) || !std::isfinite(l)) return {0, 0, 0};
  return {v[0] / l, v[1] / l, v[2] / l};
}

Iv3 bump_normal_iv(const Iv3& N, const Iv3& T, const std::array<Iv, 4>& h, double scale, const ShaderPrecision& pr) {
  // Step 1: the frame.
  const Iv3 Tn = normalize_iv(T, pr);
  const Iv3 B{sub(mul(N[1], Tn[2], pr), mul(N[2], Tn[1], pr), pr), sub(mul(N[2], Tn[0], pr), mul(N[0], Tn[2], pr), pr),
              sub(mul(N[0], Tn[1], pr), mul(N[1], Tn[0], pr), pr)};
  // Step 2: the central differences (the halving is exact but for a flush).
  const Iv hs = mul(sub(h[0], h[1], pr), Iv(0.5), pr), ht = mul(sub(h[2], h[3], pr), Iv(0.5), pr);
  // Step 3: down the gradient, renormalised.
  const Iv k{double(float(scale))};
  Iv3 n;
  for (std::size_t c = 0; c < 3; ++c) n[c] = sub(N[c], mul(k, add(mul(hs, Tn[c], pr), mul(ht, B[c], pr), pr), pr), pr);
  return normalize_iv(n, pr);
}

Iv3 shade_iv(const LightingIv& m, const Iv3& P, const Iv3& N, const Iv3& ka, const Iv3& kd, const ShaderPrecision& pr,
             Iv visibility) {
  Iv3 I;
  for (int c = 0; c < 3; ++c) I[c] = mul(ka[c], m.ambient_light[c], pr);
  const Iv3 V = m.local_viewer ? normalize_iv(sub3(m.eye, P, pr), pr) : Iv3{Iv(0), Iv(0), Iv(1)};
  const double n = m.material.shininess;
  for (const LightIv& l : m.lights) {
    Iv3 L = l.to_light;
    Iv f(1);
    if (l.type != scene::LightType::directional) {
      const Iv3 d = sub3(l.position, P, pr);
      L = normalize_iv(d, pr);
      if (l.attenuated) {
        const Iv dist = sqrt_iv(dot(d, d, pr), pr);
        const Iv den = add(add(l.c1, mul(l.c2, dist, pr), pr), mul(mul(l.c3, dist, pr), dist, pr), pr);
        f = min(Iv(1), div(Iv(1), den, pr));
      }
      if (l.type == scene::LightType::spot) {
        const Iv c = -dot(L, l.spot_dir, pr);
        const Iv inside = pow_iv(c, l.exponent, pr);
        // c >= cos_cutoff inside the cone; undecided: either.
        if (c.lo >= l.cos_cutoff.hi)
          f = mul(f, inside, pr);
        else if (c.hi < l.cos_cutoff.lo)
          f = Iv(0);
        else
          f = hull(Iv(0), mul(f, inside, pr));
      }
    }
    if (l.shadowed) f = f * visibility;  // visibility 0 or 1: the product is exact
    const Iv ndotl = dot(N, L, pr);
    const Iv diffuse = max(ndotl, Iv(0));
    Iv spec(0);
    if (m.specular && ndotl.hi > 0) {
      if (m.reflection == scene::Reflection::phong) {
        Iv3 R;
        for (int k = 0; k < 3; ++k) R[k] = sub(mul(mul(Iv(2), N[k], pr), ndotl, pr), L[k], pr);
        spec = pow_iv(max(dot(R, V, pr), Iv(0)), n, pr);
      } else {
        const Iv3 h{add(L[0], V[0], pr), add(L[1], V[1], pr), add(L[2], V[2], pr)};
        spec = pow_iv(max(dot(N, normalize_iv(h, pr), pr), Iv(0)), n, pr);
      }
      if (!(ndotl.lo > 0)) spec = hull(spec, Iv(0));  // N.L > 0 undecided: with or without
    }
    for (int c = 0; c < 3; ++c) {
      const Iv term = add(mul(kd[c], diffuse, pr), mul(Iv(m.material.specular[c]), spec, pr), pr);
      I[c] = add(I[c], mul(mul(f, l.color[c], pr), term, pr), pr);
    }
  }
  for (Iv& x : I) {
    if (!(x.lo <= x.hi)) x = Iv(0, 1);
    x = clamp(x, 0, 1);
  }
  return I;
}

std::vector<std::array<Iv, 6>> vertex_inputs(const scene::Draw& d, const PrecisionProfile& p,
                                             const ObjectPositions& moved) {
  const std::size_t n = d.vertices.position.size();
  const bool object = d.space == scene::Space::object;
  const scene::Mat4 model = d.model ? *d.model : scene::kIdentity;
  std::vector<Vec3d> world(n, Vec3d{0, 0, 0}), normal(n, Vec3d{0, 0, 0});
  std::vector<double> spread(n, 0.0);  // a displaced vertex: how far its world position may move
  for (std::size_t i = 0; i < n; ++i) {
    if (object) {
      const scene::Vec4& q = d.vertices.position[i];
      double c[4] = {q[0], q[1], q[2], q[3]}, rad[4] = {0, 0, 0, 0};
      if (i < moved.size())
        for (std::size_t k = 0; k < 4; ++k) {
          c[k] = moved[i][k].mid();
          rad[k] = moved[i][k].finite() ? std::max(moved[i][k].hi - c[k], c[k] - moved[i][k].lo) : INFINITY;
        }
      double r[4], dr[4];
      for (int k = 0; k < 4; ++k) {
        r[k] = model[k][0] * c[0] + model[k][1] * c[1] + model[k][2] * c[2] + model[k][3] * c[3];
        dr[k] = 0;
        for (int j = 0; j < 4; ++j) dr[k] += std::abs(model[k][j]) * rad[j];
      }
      const double w = r[3] != 0 ? r[3] : 1.0;
      world[i] = {r[0] / w, r[1] / w, r[2] / w};
      // (r + dr) / (w + dw) - r / w = (dr - world dw) / (w + dw): at most (|dr| + |world| |dw|) / (|w| - |dw|).
      if (i < moved.size()) {
        const double wm = std::max({std::abs(world[i][0]), std::abs(world[i][1]), std::abs(world[i][2])});
        const double drm = std::max({dr[0], dr[1], dr[2]});
        spread[i] = dr[3] < std::abs(w) ? (drm + wm * dr[3]) / (std::abs(w) - dr[3]) * (1 + 0x1p-40) : INFINITY;
      }
    } else if (d.vertices.world_position.size() == n) {
      const scene::Vec3& q = d.vertices.world_position[i];
      world[i] = {q[0], q[1], q[2]};
    }
  }
  const scene::Shading sh = d.shading ? *d.shading : scene::Shading{};
  if (sh.normals == scene::NormalSource::average) {
    // Unit face normals of the triangles (assembly order as drawing.adoc), summed per vertex.
    std::vector<std::uint32_t> idx;
    if (d.indices)
      idx = *d.indices;
    else
      for (std::size_t i = 0; i < n; ++i) idx.push_back(std::uint32_t(i));
    std::vector<std::array<std::uint32_t, 3>> tris;
    const std::size_t m = idx.size();
    using scene::Topology;
    if (d.topology == Topology::triangle_list)
      for (std::size_t i = 0; i + 2 < m; i += 3) tris.push_back({idx[i], idx[i + 1], idx[i + 2]});
    else if (d.topology == Topology::triangle_strip)
      for (std::size_t i = 0; i + 2 < m; ++i) tris.push_back({idx[i], idx[i + 1 + i % 2], idx[i + 2 - i % 2]});
    else if (d.topology == Topology::triangle_fan)
      for (std::size_t i = 0; i + 2 < m; ++i) tris.push_back({idx[i + 1], idx[i + 2], idx[0]});
    std::vector<Vec3d> sum(n, Vec3d{0, 0, 0});
    for (const auto& t : tris) {
      if (t[0] >= n || t[1] >= n || t[2] >= n) continue;
      const Vec3d& a = world[t[0]];
      const Vec3d& b = world[t[1]];
      const Vec3d& c = world[t[2]];
      const Vec3d fnorm =
          dnormalize(dcross({b[0] - a[0], b[1] - a[1], b[2] - a[2]}, {c[0] - a[0], c[1] - a[1], c[2] - a[2]}));
      for (std::uint32_t v : t)
        for (int k = 0; k < 3; ++k) sum[v][k] += fnorm[k];
    }
    for (std::size_t i = 0; i < n; ++i) normal[i] = dnormalize(sum[i]);
  } else if (d.vertices.normal.size() == n) {
    // The normal matrix: inverse transpose of model's 3x3 (identity when singular or a clip draw).
    double a[3][3], c[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) a[i][j] = model[i][j];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        const int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
        c[i][j] = a[i1][j1] * a[i2][j2] - a[i1][j2] * a[i2][j1];
      }
    const double det = a[0][0] * c[0][0] + a[0][1] * c[0][1] + a[0][2] * c[0][2];
    const bool ok = object && std::fabs(det) > 0 && std::isfinite(det);
    for (std::size_t i = 0; i < n; ++i) {
      const scene::Vec3& v = d.vertices.normal[i];
      Vec3d t{v[0], v[1], v[2]};
      if (ok)
        for (int r = 0; r < 3; ++r) t[r] = (c[r][0] * v[0] + c[r][1] * v[1] + c[r][2] * v[2]) / det;
      normal[i] = dnormalize(t);
    }
  }
  // Near-degenerate inputs (a zero-length sum, huge coordinates) are ill-conditioned: their
  // double evaluation here may differ from another's. Widen by the transform error, relative to
  // the magnitudes, and round to float as the varyings are.
  const bool reference = p.name == "reference";
  const double rel = reference ? 0x1p-40 : p.transform_rel_error;
  std::vector<std::array<Iv, 6>> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double wm = std::max({std::abs(world[i][0]), std::abs(world[i][1]), std::abs(world[i][2])});
    for (int k = 0; k < 3; ++k) {
      // The reference lights Gouraud vertices from the double values, flat and Phong
      // fragments from the float varyings: both.
      out[i][std::size_t(k)] = float_varying(widen(Iv(world[i][k]), rel * wm + spread[i]), reference);
      out[i][std::size_t(3 + k)] = float_varying(widen(Iv(normal[i][k]), rel), reference);
    }
  }
  return out;
}

}  // namespace rasterproof::oracles
