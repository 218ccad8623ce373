// The Phong kernel (phong_kernel.hpp), included by phong_kernel.cpp once for each form, after
// pipeline/lanes.inc, inside the form's namespace. Each lane computes shade.cpp's lit_bounds
// (with specular_power_bounds) for one fragment: the same IEEE double operations in the same
// order.

struct Vec3Lanes {
  D v[3];
};

inline D dot(const Vec3Lanes& a, const Vec3Lanes& b) {
  return add(add(mul(a.v[0], b.v[0]), mul(a.v[1], b.v[1])), mul(a.v[2], b.v[2]));
}

// shade.cpp normalize: v / |v|, zero where |v| is not a positive finite number.
inline Vec3Lanes normalize(const Vec3Lanes& a) {
  const D l = sqrt(dot(a, a));
  const D ok = mask_and(less(set1(0), l), less_equal(l, set1(1.7976931348623157e308)));
  Vec3Lanes r;
  for (int k = 0; k < 3; ++k) r.v[k] = select(ok, div(a.v[k], l), set1(0));
  return r;
}

inline Vec3Lanes broadcast(const Vec3d& a) { return {{set1(a[0]), set1(a[1]), set1(a[2])}}; }

// shade.cpp clamp_lit: [0, 1], +Inf -> 1, -Inf and NaN -> 0.
inline D clamp_lit(D x) { return select(ordered(x), clamp_range(x, set1(0), set1(1)), set1(0)); }

// f(lane) for each lane of x, by the scalar function.
template <class Fn>
inline D per_lane(D x, Fn fn) {
  alignas(32) double v[kW];
  store(v, x);
  for (int j = 0; j < kW; ++j) v[j] = fn(v[j]);
  return load(v);
}

// specular_power_bounds on lanes where `active` (0 elsewhere): binary powering where x is in
// (0, 1) and n an integer in 2..1024, std::pow lane by lane otherwise.
inline void power_bounds(D x, double n, D active, D& lo, D& hi) {
  lo = hi = set1(0);
  D bracket = set1(0);
  if (n >= 2 && n <= 1024 && n == std::floor(n)) {
    bracket = mask_and(active, mask_and(less(set1(0), x), less(x, set1(1))));
    if (lanes_of(bracket)) {
      D r = set1(1), b = x;
      for (int k = int(n);; b = mul(b, b)) {
        if (k & 1) r = mul(r, b);
        if ((k >>= 1) == 0) break;
      }
      bracket = mask_and(bracket, less_equal(set1(0x1p-900), r));
      const double eps = (2 * n + 16) * 0x1p-53;
      lo = select(bracket, mul(r, set1(1 - eps)), lo);
      hi = select(bracket, mul(r, set1(1 + eps)), hi);
    }
  }
  const D exact = mask_andnot(bracket, active);
  if (lanes_of(exact)) {
    const D p = per_lane(x, [n](double v) { return std::pow(v, n); });
    lo = select(exact, p, lo);
    hi = select(exact, p, hi);
  }
}

// The colour of kW fragments at both ends of their powers' brackets (shade.cpp lit_bounds).
struct LitLanes {
  D lo[3], hi[3];
  D bracketed, monotone;
};

LitLanes lit_lanes(const LightingModel& m, const Vec3Lanes& P, const Vec3Lanes& N, const D* ka, const D* kd) {
  LitLanes r;
  for (int c = 0; c < 3; ++c) r.lo[c] = r.hi[c] = mul(ka[c], set1(m.ambient_light[c]));
  r.bracketed = set1(0);
  r.monotone = all_lanes();
  Vec3Lanes V{{set1(0), set1(0), set1(1)}};
  if (m.local_viewer) {
    Vec3Lanes e;
    for (int k = 0; k < 3; ++k) e.v[k] = sub(set1(m.eye[k]), P.v[k]);
    V = normalize(e);
  }
  const double n = m.material.shininess;
  for (const ResolvedLight& l : m.lights) {
    Vec3Lanes L = broadcast(l.to_light);
    D f = set1(1);
    if (l.type != scene::LightType::directional) {
      Vec3Lanes d;
      for (int k = 0; k < 3; ++k) d.v[k] = sub(set1(l.position[k]), P.v[k]);
      const D dist = sqrt(dot(d, d));
      L = normalize(d);
      if (l.attenuated)
        f = std_min(set1(1),
                    div(set1(1), add(add(set1(l.c1), mul(set1(l.c2), dist)), mul(mul(set1(l.c3), dist), dist))));
      if (l.type == scene::LightType::spot) {
        const D c = mul(set1(-1), dot(L, broadcast(l.spot_dir)));
        f = mul(f, per_lane(
                       c, [&l](double v) { return v >= l.cos_cutoff ? std::pow(std::max(v, 0.0), l.exponent) : 0.0; }));
      }
    }
    const D ndotl = dot(N, L);
    const D diffuse = std_max(ndotl, set1(0));
    D slo = set1(0), shi = set1(0);
    if (m.specular) {
      const D active = m.ndotl_guard ? less(set1(0), ndotl) : all_lanes();
      D x;
      if (m.reflection == scene::Reflection::phong) {
        Vec3Lanes R;
        for (int k = 0; k < 3; ++k) R.v[k] = sub(mul(mul(set1(2), N.v[k]), ndotl), L.v[k]);
        x = std_max(dot(R, V), set1(0));
      } else {
        Vec3Lanes h;
        for (int k = 0; k < 3; ++k) h.v[k] = add(L.v[k], V.v[k]);
        const Vec3Lanes H = m.normalize_h ? normalize(h) : h;
        x = std_max(dot(N, H), set1(0));
      }
      if (lanes_of(active)) power_bounds(x, n, active, slo, shi);
    }
    const D bracketed = not_equal(slo, shi);
    r.bracketed = mask_or(r.bracketed, bracketed);
    for (int c = 0; c < 3; ++c) {
      const D fi = mul(f, set1(l.color[c])), kdd = mul(kd[c], diffuse), ks = set1(m.material.specular[c]);
      const D rising = mask_and(less_equal(set1(0), fi), less_equal(set1(0), ks));
      r.monotone = mask_andnot(mask_andnot(rising, bracketed), r.monotone);
      r.lo[c] = add(r.lo[c], mul(fi, add(kdd, mul(ks, slo))));
      r.hi[c] = add(r.hi[c], mul(fi, add(kdd, mul(ks, shi))));
    }
  }
  for (int c = 0; c < 3; ++c) r.lo[c] = clamp_lit(r.lo[c]), r.hi[c] = clamp_lit(r.hi[c]);
  return r;
}

// The fragment function: kW fragments at a time (the last group's spare lanes repeat its last
// fragment and are not written).
void phong_fragments(const DrawShader& sh, const PrimitiveAttributes& p, FragmentBatch& f) {
  const LightingModel& m = sh.lighting;
  const scene::Material& mat = m.material;
  for (int i0 = 0; i0 < f.count; i0 += kW) {
    const int n = std::min(kW, f.count - i0);
    alignas(32) double in[10][kW];  // P, N, colour
    for (int j = 0; j < kW; ++j) {
      const float* v = f.var[i0 + std::min(j, n - 1)];
      for (int k = 0; k < 3; ++k) in[k][j] = v[sh.world_slot + k];
      for (int k = 0; k < 3; ++k) in[3 + k][j] = sh.normal_slot >= 0 ? double(v[sh.normal_slot + k]) : p.face_normal[k];
      for (int k = 0; k < 4; ++k) in[6 + k][j] = v[kColorVarying + k];
    }
    const Vec3Lanes P{{load(in[0]), load(in[1]), load(in[2])}};
    Vec3Lanes N{{load(in[3]), load(in[4]), load(in[5])}};
    if (sh.normal_slot >= 0) N = normalize(N);
    D ka[3], kd[3];
    for (int c = 0; c < 3; ++c) {
      ka[c] = sh.vertex_color ? load(in[6 + c]) : set1(mat.ambient[c]);
      kd[c] = sh.vertex_color ? load(in[6 + c]) : set1(mat.diffuse[c]);
    }
    const LitLanes lit = lit_lanes(m, P, N, ka, kd);
    alignas(32) double lo[3][kW], hi[3][kW];
    for (int c = 0; c < 3; ++c) store(lo[c], lit.lo[c]), store(hi[c], lit.hi[c]);
    const int bracketed = lanes_of(lit.bracketed), monotone = lanes_of(lit.monotone);
    for (int j = 0; j < n; ++j) {
      float* const out = f.color[i0 + j];
      bool decided = true;
      for (int c = 0; c < 3; ++c) {
        out[c] = float(lo[c][j]);
        if ((bracketed >> j) & 1)
          decided = decided && ((monotone >> j) & 1) && out[c] == float(hi[c][j]) && out[c] != 0;
      }
      double alpha = mat.alpha;
      if (sh.vertex_color) alpha *= in[9][j];
      out[3] = float(alpha);
      if (!decided) phong_fragment_color(sh, f.var[i0 + j], p.face_normal, out);  // the exact powers
    }
  }
}
