#include "oracles/lighting_point.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rasterproof::oracles {

namespace {

using namespace mr;

Mr3 sub3(const Mr3& a, const Mr3& b) { return {sub(a[0], b[0]), sub(a[1], b[1]), sub(a[2], b[2])}; }
Mr3 pick3(const Iv3& v) { return {pick_mr(v[0]), pick_mr(v[1]), pick_mr(v[2])}; }

// pow(x, n) for x >= 0 (after max0), n >= 0: increasing in x, so its range lies between its
// ends' values; pow(x, 0) = 1 (pow_iv's convention).
Mr pow_mr(Mr x, double n) {
  if (n == 0) return {1, 0};
  if (!(n > 0)) return {0, kInf};
  const double lo = std::max(lower(x), 0.0), hi = upper(x);
  const double pl = lo > 0 ? std::pow(lo, n) * (1 - 0x1p-49) : 0.0;
  const double ph = hi > 0 ? std::pow(hi, n) * (1 + 0x1p-49) + 0x1p-1000 : 0.0;
  return from_range(pl, ph);
}

// One light's factor f (attenuation, spot) and direction L at P; false where the spot cone's
// test is left open.
bool light_factor(const LightIv& l, const Mr3& P, Mr3& L, Mr& f) {
  L = pick3(l.to_light);
  f = {1, 0};
  if (l.type == scene::LightType::directional) return true;
  const Mr3 d = sub3(pick3(l.position), P);
  if (!normalize_point(d, L)) return false;
  if (l.attenuated) {
    const Mr dist = sqrt_mr(dot(d, d));
    const Mr den = add(add(pick_mr(l.c1), scale(dist, pick(l.c2))), mul(scale(dist, pick(l.c3)), dist));
    f = min1(div({1, 0}, den));
  }
  if (l.type == scene::LightType::spot) {
    const Mr c = neg(dot(L, pick3(l.spot_dir)));
    const double cut = pick(l.cos_cutoff);
    if (lower(c) >= cut)
      f = mul(f, pow_mr(max0(c), l.exponent));
    else if (upper(c) < cut)
      f = {0, 0};
    else
      return false;
  }
  return true;
}

// The specular term (Phong or Blinn-Phong) of a light with N.L surely positive.
Mr specular(const LightingIv& m, const Mr3& N, const Mr3& L, const Mr3& V, Mr ndotl) {
  const double n = m.material.shininess;
  if (m.reflection == scene::Reflection::phong) {
    Mr3 R;
    for (std::size_t k = 0; k < 3; ++k) R[k] = sub(mul(scale(N[k], 2), ndotl), L[k]);
    return pow_mr(max0(dot(R, V)), n);
  }
  Mr3 h{add(L[0], V[0]), add(L[1], V[1]), add(L[2], V[2])}, H;
  if (!normalize_point(h, H)) return {0, kInf};
  return pow_mr(max0(dot(N, H)), n);
}

}  // namespace

// s = 1 / sqrt(d) for d in [dv - dr, dv + dr] with dr <= dv / 2: |ds/dd| = d^(-3/2) / 2 <=
// (dv / 2)^(-3/2) / 2 = sqrt(2) sv^3 (sv = 1 / sqrt(dv)), so |s - sv| <= sqrt(2) sv^3 dr; the
// double sv takes two roundings (2^-52 of it).
bool normalize_point(const Mr3& v, Mr3& out) {
  const Mr d = dot(v, v);
  if (!(d.r <= d.v / 2) || !(d.v > 0) || !finite(d)) return false;
  const double sv = 1 / std::sqrt(d.v);
  const Mr s{sv, (1.4143 * sv * sv * sv * d.r + sv * 0x1p-51) * (1 + 0x1p-48) + 0x1p-1000};
  for (std::size_t k = 0; k < 3; ++k) out[k] = mul(v[k], s);
  return finite(s);
}

bool shade_point(const LightingIv& m, const Mr3& P, const Mr3& N, const Mr3& ka, const Mr3& kd, Mr3& I) {
  for (std::size_t c = 0; c < 3; ++c) I[c] = scale(ka[c], pick(m.ambient_light[c]));
  Mr3 V{Mr{0, 0}, Mr{0, 0}, Mr{1, 0}};
  if (m.local_viewer && !normalize_point(sub3(pick3(m.eye), P), V)) return false;
  for (const LightIv& l : m.lights) {
    if (l.shadowed) return false;
    Mr3 L;
    Mr f;
    if (!light_factor(l, P, L, f)) return false;
    const Mr ndotl = dot(N, L);
    const Mr diffuse = max0(ndotl);
    Mr spec{0, 0};
    if (m.specular) {
      if (lower(ndotl) > 0)
        spec = specular(m, N, L, V, ndotl);
      else if (!(upper(ndotl) <= 0))
        return false;  // N.L's sign open: with or without the highlight
    }
    for (std::size_t c = 0; c < 3; ++c) {
      const Mr term = add(mul(kd[c], diffuse), scale(spec, m.material.specular[c]));
      I[c] = add(I[c], mul(scale(f, pick(l.color[c])), term));
    }
  }
  for (Mr& x : I) {
    if (!finite(x)) return false;
    x = clamp01(x);
  }
  return true;
}

}  // namespace rasterproof::oracles
