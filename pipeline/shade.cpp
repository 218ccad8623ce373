#include "pipeline/shade.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace rasterproof::pipeline {

double dot(const Vec3d& a, const Vec3d& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

Vec3d cross(const Vec3d& a, const Vec3d& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

Vec3d normalize(const Vec3d& v) {
  const double l = std::sqrt(dot(v, v));
  if (!(l > 0) || !std::isfinite(l)) return {0, 0, 0};
  return {v[0] / l, v[1] / l, v[2] / l};
}

namespace {
Vec3d to3(const scene::Vec3& v) { return {v[0], v[1], v[2]}; }
Vec3d sub(const Vec3d& a, const Vec3d& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3d add(const Vec3d& a, const Vec3d& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
}  // namespace

Mat3d upper3x3(const scene::Mat4& m) {
  Mat3d r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[i][j] = m[i][j];
  return r;
}

Mat3d normal_matrix(const scene::Mat4& model) {
  const Mat3d a = upper3x3(model);
  // inverse transpose = cofactor matrix / det.
  Mat3d c{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      c[i][j] = a[i1][j1] * a[i2][j2] - a[i1][j2] * a[i2][j1];
    }
  const double det = a[0][0] * c[0][0] + a[0][1] * c[0][1] + a[0][2] * c[0][2];
  if (!(std::fabs(det) > 0) || !std::isfinite(det)) return {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  for (auto& row : c)
    for (double& x : row) x /= det;
  return c;
}

Vec3d transform(const Mat3d& m, const Vec3d& v) {
  return {m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2], m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
          m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2]};
}

bool scene_eye(const scene::Scene& s, Vec3d& eye) {
  if (!s.camera) return false;
  if (const auto* la = std::get_if<scene::LookAt>(&s.camera->view)) {
    eye = to3(la->eye);
  } else {
    // The eye is the point the view matrix [A t] sends to the origin: eye = -A^-1 t, with
    // A^-1 the transpose of A's inverse transpose.
    const scene::Mat4& v = std::get<scene::Mat4>(s.camera->view);
    const Mat3d it = normal_matrix(v);
    const Vec3d t{v[0][3], v[1][3], v[2][3]};
    for (int i = 0; i < 3; ++i) eye[i] = -(it[0][i] * t[0] + it[1][i] * t[1] + it[2][i] * t[2]);
  }
  return true;
}

LightingModel make_lighting_model(const scene::Scene& s, const scene::Shading& sh, const LightingFaults& faults) {
  LightingModel m;
  m.reflection = sh.reflection;
  if (auto it = s.materials.find(sh.material); it != s.materials.end()) m.material = it->second;
  for (const scene::Light& l : s.lights) {
    if (l.type == scene::LightType::ambient) {
      for (int c = 0; c < 3; ++c) m.ambient_light[c] += l.color[c];
      continue;
    }
    ResolvedLight r;
    r.type = l.type;
    r.color = to3(l.color);
    r.position = to3(l.position);
    const Vec3d dir = normalize(to3(l.direction));
    r.to_light = {-dir[0], -dir[1], -dir[2]};
    r.spot_dir = dir;
    if (l.attenuation && l.type != scene::LightType::directional && !faults.attenuation_ignored) {
      r.attenuated = true;
      r.c1 = (*l.attenuation)[0];
      r.c2 = (*l.attenuation)[1];
      r.c3 = (*l.attenuation)[2];
    }
    if (l.type == scene::LightType::spot) {
      r.exponent = faults.spot_exponent_ignored ? 0.0 : double(l.exponent);
      r.cos_cutoff = l.cutoff_deg >= 180 ? -2.0 : std::cos(double(l.cutoff_deg) * std::numbers::pi / 180.0);
    }
    m.lights.push_back(r);
  }
  m.specular =
      sh.reflection != scene::Reflection::lambert && m.material.specular != scene::Vec3{0, 0, 0} && !m.lights.empty();
  m.local_viewer = scene_eye(s, m.eye);
  m.normalize_h = !faults.blinn_unnormalized_h;
  m.ndotl_guard = !faults.specular_no_ndotl_guard;
  return m;
}

namespace {
inline PowerBounds exact_power(double x, double n) {
  const double p = std::pow(x, n);
  return {p, p};
}

}  // namespace

// x^n for an integer n in [2, kMaxBracketedPower] and x in (0, 1) by binary powering in double:
// each product rounds once and the errors compound to a relative error below (n - 1) 2^-53
// (1 + 2^-40), so with std::pow within 4 ULP (8 2^-53 relative; glibc's is below 1 ULP) and
// the two bound products rounding once each, [r (1 - eps), r (1 + eps)] with
// eps = (2n + 16) 2^-53 holds std::pow(x, n). Anything else (x = 0 or 1, x > 1, n fractional or
// large, a result near the subnormal range, where relative bounds fail): std::pow itself.
constexpr int kMaxBracketedPower = 1024;
PowerBounds specular_power_bounds(double x, double n) {
  if (!(x > 0 && x < 1) || !(n >= 2 && n <= kMaxBracketedPower) || n != std::floor(n)) return exact_power(x, n);
  double r = 1, b = x;
  for (int k = int(n);; b *= b) {
    if (k & 1) r *= b;
    if ((k >>= 1) == 0) break;
  }
  if (!(r >= 0x1p-900)) return exact_power(x, n);
  const double eps = (2 * n + 16) * 0x1p-53;
  return {r * (1 - eps), r * (1 + eps)};
}

namespace {

template <bool kBracketed>
inline PowerBounds power(double x, double n) {
  if constexpr (kBracketed)
    return specular_power_bounds(x, n);
  else
    return exact_power(x, n);
}

// The clamp of the lit colour: [0, 1], +Inf -> 1, -Inf and NaN -> 0.
double clamp_lit(double x) { return std::isfinite(x) ? std::clamp(x, 0.0, 1.0) : (x > 0 ? 1.0 : 0.0); }

// The lighting equations (shade.hpp) with every specular power taken from `power`: `lo` and
// `hi` are the clamped colour with each power at its lower and upper bound (the same colour,
// computed twice, where no bound is an interval: `bracketed` false). `monotone` stays true
// where the colour cannot decrease as a bracketed power grows (f_att I_p >= 0 and k_s >= 0 for
// every channel): from the power to the clamped colour every IEEE operation is then
// non-decreasing in it, and every value finite (a bracketed power is below 1 + 2^-40; f_att, I_p,
// k_d, k_s are finite), so the colour of any power inside the bounds lies between `lo` and `hi`.
struct LitBounds {
  std::array<double, 3> lo, hi;
  bool bracketed = false, monotone = true;
};

template <bool kBracketed>
LitBounds lit_bounds(const LightingModel& m, const Vec3d& P, const Vec3d& N, const Vec3d& base_ambient,
                     const Vec3d& base_diffuse, double visibility) {
  std::array<double, 3> lo, hi;
  bool bracketed = false, monotone = true;
  for (int c = 0; c < 3; ++c) lo[c] = hi[c] = base_ambient[c] * m.ambient_light[c];
  const Vec3d V = m.local_viewer ? normalize(sub(m.eye, P)) : Vec3d{0, 0, 1};
  const double n = m.material.shininess;
  for (const ResolvedLight& l : m.lights) {
    Vec3d L = l.to_light;
    double f = 1;
    if (l.type != scene::LightType::directional) {
      const Vec3d d = sub(l.position, P);
      const double dist = std::sqrt(dot(d, d));
      L = normalize(d);
      if (l.attenuated) f = std::min(1.0, 1.0 / (l.c1 + l.c2 * dist + l.c3 * dist * dist));
      if (l.type == scene::LightType::spot) {
        const double c = -dot(L, l.spot_dir);
        f *= c >= l.cos_cutoff ? std::pow(std::max(c, 0.0), l.exponent) : 0.0;
      }
    }
    if (l.shadowed) f *= visibility;
    const double ndotl = dot(N, L);
    const double diffuse = std::max(ndotl, 0.0);
    PowerBounds spec;
    if (m.specular && (ndotl > 0 || !m.ndotl_guard)) {
      if (m.reflection == scene::Reflection::phong) {
        const Vec3d R{2 * N[0] * ndotl - L[0], 2 * N[1] * ndotl - L[1], 2 * N[2] * ndotl - L[2]};
        spec = power<kBracketed>(std::max(dot(R, V), 0.0), n);
      } else {
        const Vec3d h = add(L, V);
        const Vec3d H = m.normalize_h ? normalize(h) : h;
        spec = power<kBracketed>(std::max(dot(N, H), 0.0), n);
      }
    }
    if (spec.lo != spec.hi) bracketed = true;
    for (int c = 0; c < 3; ++c) {
      const double fi = f * l.color[c], kd = base_diffuse[c] * diffuse, ks = m.material.specular[c];
      if (spec.lo != spec.hi && !(fi >= 0 && ks >= 0)) monotone = false;
      lo[c] += fi * (kd + ks * spec.lo);
      hi[c] += fi * (kd + ks * spec.hi);
    }
  }
  for (int c = 0; c < 3; ++c) lo[c] = clamp_lit(lo[c]), hi[c] = clamp_lit(hi[c]);
  return {lo, hi, bracketed, monotone};
}

}  // namespace

std::array<double, 3> shade(const LightingModel& m, const Vec3d& P, const Vec3d& N, const Vec3d& base_ambient,
                            const Vec3d& base_diffuse, double visibility) {
  return lit_bounds<false>(m, P, N, base_ambient, base_diffuse, visibility).lo;
}

std::array<float, 3> shade_float(const LightingModel& m, const Vec3d& P, const Vec3d& N, const Vec3d& base_ambient,
                                 const Vec3d& base_diffuse, double visibility) {
  const LitBounds b = lit_bounds<true>(m, P, N, base_ambient, base_diffuse, visibility);
  const std::array<float, 3> f{float(b.lo[0]), float(b.lo[1]), float(b.lo[2])};
  if (!b.bracketed) return f;  // every power was std::pow's: lo is shade()'s colour
  // Decided: the bounds round to one non-zero float per channel, which the colour between them
  // (a float's rounding is monotone) rounds to as well; a zero, whose sign the order does not
  // fix, is left to the exact powers.
  bool decided = b.monotone;
  for (int c = 0; c < 3; ++c) decided = decided && f[c] == float(b.hi[c]) && f[c] != 0;
  if (decided) return f;
  const std::array<double, 3> I = shade(m, P, N, base_ambient, base_diffuse, visibility);
  return {float(I[0]), float(I[1]), float(I[2])};
}

std::vector<Vec3d> average_normals(const std::vector<Vec3d>& positions,
                                   const std::vector<std::array<std::uint32_t, 3>>& triangles) {
  std::vector<Vec3d> sum(positions.size(), Vec3d{0, 0, 0});
  for (const auto& t : triangles) {
    const Vec3d n = normalize(cross(sub(positions[t[1]], positions[t[0]]), sub(positions[t[2]], positions[t[0]])));
    for (std::uint32_t v : t) sum[v] = add(sum[v], n);
  }
  for (Vec3d& v : sum) v = normalize(v);
  return sum;
}

}  // namespace rasterproof::pipeline
