#include "pipeline/interpolate.hpp"

#include <algorithm>
#include <cmath>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace rasterproof::pipeline {

namespace {

template <bool kClamp>
inline double finish_depth(const InterpolationState& st, double z) {
  if constexpr (kClamp) return std::clamp(z, st.clamp_lo, st.clamp_hi);
  return z;
}

// f.var[i][k] = float(w0 f_0k + w1 f_1k + w2 f_2k) for every fragment i and varying k < nv, with
// the fragment's weights w[.][i]; with SSE2 two varyings an instruction (the same double
// operations in the same order), else one at a time.
void weighted_varyings(const PrimitiveAttributes& p, int nv, const double (*w)[FragmentBatch::kCapacity],
                       FragmentBatch& f) {
  // The vertices' varyings, read once (the batch's stores cannot change them).
  alignas(16) double v[3][kMaxVaryings];
  for (int j = 0; j < 3; ++j)
    for (int k = 0; k < nv; ++k) v[j][k] = p.var[j][k];
  for (int i = 0; i < f.count; ++i) {
    float* const out = f.var[i];
    int k = 0;
#if defined(__SSE2__)
    const __m128d w0 = _mm_set1_pd(w[0][i]), w1 = _mm_set1_pd(w[1][i]), w2 = _mm_set1_pd(w[2][i]);
    for (; k + 2 <= nv; k += 2) {
      const __m128d a = _mm_add_pd(_mm_mul_pd(w0, _mm_load_pd(v[0] + k)), _mm_mul_pd(w1, _mm_load_pd(v[1] + k)));
      const __m128 r = _mm_cvtpd_ps(_mm_add_pd(a, _mm_mul_pd(w2, _mm_load_pd(v[2] + k))));
      _mm_storel_pi(reinterpret_cast<__m64*>(out + k), r);
    }
#endif
    for (; k < nv; ++k) out[k] = float(w[0][i] * v[0][k] + w[1][i] * v[1][k] + w[2][i] * v[2][k]);
  }
}

template <scene::Interpolation kMode, bool kClamp>
void interpolate(const InterpolationState& st, const PrimitiveAttributes& p, FragmentBatch& f) {
  const double z0 = p.z[0], z1 = p.z[1], z2 = p.z[2], offset = p.depth_offset;
  for (int i = 0; i < f.count; ++i) {
    const double b0 = f.b[0][i], b1 = f.b[1][i], b2 = f.b[2][i];
    f.z[i] = finish_depth<kClamp>(st, b0 * z0 + b1 * z1 + b2 * z2 + offset);
  }
  if constexpr (kMode == scene::Interpolation::flat) {
    for (int i = 0; i < f.count; ++i) std::copy_n(p.flat, st.varying_count, f.var[i]);
  } else if constexpr (kMode == scene::Interpolation::noperspective) {
    weighted_varyings(p, st.varying_count, f.b, f);
  } else {
    // r_k = q_k / (q0 + q1 + q2) with q_k = b_k / w_k (the weights of f = sum r_k f_k).
    double r[3][FragmentBatch::kCapacity];
    const double iw0 = p.inv_w[0], iw1 = p.inv_w[1], iw2 = p.inv_w[2];
    for (int i = 0; i < f.count; ++i) {
      const double q0 = f.b[0][i] * iw0, q1 = f.b[1][i] * iw1, q2 = f.b[2][i] * iw2;
      const double inv = 1.0 / (q0 + q1 + q2);
      r[0][i] = q0 * inv, r[1][i] = q1 * inv, r[2][i] = q2 * inv;
    }
    weighted_varyings(p, st.varying_count, r, f);
  }
}

// The same in float (binary32) for the varyings: each operation rounds to float.
template <scene::Interpolation kMode, bool kClamp>
void interpolate_binary32(const InterpolationState& st, const PrimitiveAttributes& p, FragmentBatch& f) {
  const int nv = st.varying_count;
  const float iw0 = float(p.inv_w[0]), iw1 = float(p.inv_w[1]), iw2 = float(p.inv_w[2]);
  for (int i = 0; i < f.count; ++i) {
    const double b0 = f.b[0][i], b1 = f.b[1][i], b2 = f.b[2][i];
    f.z[i] = finish_depth<kClamp>(st, b0 * p.z[0] + b1 * p.z[1] + b2 * p.z[2] + p.depth_offset);
    float w0 = float(b0), w1 = float(b1), w2 = float(b2);
    if constexpr (kMode == scene::Interpolation::perspective) {
      const float q0 = w0 * iw0, q1 = w1 * iw1, q2 = w2 * iw2;
      const float inv = 1.0f / (q0 + q1 + q2);
      w0 = q0 * inv, w1 = q1 * inv, w2 = q2 * inv;
    }
    if constexpr (kMode == scene::Interpolation::flat) {
      for (int k = 0; k < nv; ++k) f.var[i][k] = p.flat[k];
    } else {
      for (int k = 0; k < nv; ++k) {
        const float a = w0 * p.var[0][k], b = w1 * p.var[1][k], c = w2 * p.var[2][k];
        f.var[i][k] = (a + b) + c;
      }
    }
  }
}

template <bool kBinary32>
InterpolateFn pick(scene::Interpolation mode, bool clamp) {
  using scene::Interpolation;
  if constexpr (kBinary32) {
    switch (mode) {
      case Interpolation::perspective:
        return clamp ? interpolate_binary32<Interpolation::perspective, true>
                     : interpolate_binary32<Interpolation::perspective, false>;
      case Interpolation::noperspective:
        return clamp ? interpolate_binary32<Interpolation::noperspective, true>
                     : interpolate_binary32<Interpolation::noperspective, false>;
      case Interpolation::flat:
        return clamp ? interpolate_binary32<Interpolation::flat, true>
                     : interpolate_binary32<Interpolation::flat, false>;
    }
    return interpolate_binary32<Interpolation::perspective, false>;
  }
  switch (mode) {
    case Interpolation::perspective:
      return clamp ? interpolate<Interpolation::perspective, true> : interpolate<Interpolation::perspective, false>;
    case Interpolation::noperspective:
      return clamp ? interpolate<Interpolation::noperspective, true> : interpolate<Interpolation::noperspective, false>;
    case Interpolation::flat:
      return clamp ? interpolate<Interpolation::flat, true> : interpolate<Interpolation::flat, false>;
  }
  return interpolate<Interpolation::perspective, false>;
}

}  // namespace

InterpolateFn select_interpolator(scene::Interpolation mode, bool clamp, bool binary32) {
  return binary32 ? pick<true>(mode, clamp) : pick<false>(mode, clamp);
}

double depth_bias_slope(const TriangleSetup& t, int bits) {
  const double S = std::ldexp(1.0, bits);
  const double dx1 = double(t.v[1].x - t.v[0].x) / S, dy1 = double(t.v[1].y - t.v[0].y) / S;
  const double dx2 = double(t.v[2].x - t.v[0].x) / S, dy2 = double(t.v[2].y - t.v[0].y) / S;
  const double dz1 = t.v[1].z - t.v[0].z, dz2 = t.v[2].z - t.v[0].z;
  const double det = dx1 * dy2 - dx2 * dy1;
  if (det == 0) return 0;
  const double dzdx = (dz1 * dy2 - dz2 * dy1) / det;
  const double dzdy = (dx1 * dz2 - dx2 * dz1) / det;
  return std::sqrt(dzdx * dzdx + dzdy * dzdy);
}

double minimum_resolvable_difference(scene::DepthFormat f, double max_abs_z) {
  switch (f) {
    case scene::DepthFormat::d16: return std::ldexp(1.0, -16);
    case scene::DepthFormat::d24: return std::ldexp(1.0, -24);
    case scene::DepthFormat::d32f: {
      int e = -126;  // z == 0: the smallest normal exponent
      if (max_abs_z > 0 && std::isfinite(max_abs_z)) {
        std::frexp(max_abs_z, &e);
        e -= 1;  // frexp's mantissa is in [0.5, 1): IEEE exponent = e - 1
      }
      return std::ldexp(1.0, e - 23);
    }
    case scene::DepthFormat::none: return 0;
  }
  return 0;
}

double depth_bias(const scene::DepthBias& b, double slope, double r) {
  double o = slope * double(b.slope) + r * double(b.constant);
  if (!std::isfinite(o)) o = 0;  // NaN/Inf factors: no bias (documented in docs/pipeline.md)
  const double c = b.clamp;
  if (c > 0) return std::min(o, c);
  if (c < 0) return std::max(o, c);
  return o;  // 0 or NaN: no clamp
}

}  // namespace rasterproof::pipeline
