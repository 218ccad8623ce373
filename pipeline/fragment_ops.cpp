#include "pipeline/fragment_ops.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace rasterproof::pipeline {

using scene::BlendFactor;
using scene::BlendOp;
using scene::StencilOp;

std::uint8_t stencil_op(StencilOp op, std::uint8_t s, std::uint8_t ref) {
  switch (op) {
    case StencilOp::keep: return s;
    case StencilOp::zero: return 0;
    case StencilOp::replace: return ref;
    case StencilOp::increment_and_clamp: return s == 0xff ? s : std::uint8_t(s + 1);
    case StencilOp::decrement_and_clamp: return s == 0 ? s : std::uint8_t(s - 1);
    case StencilOp::invert: return std::uint8_t(~s);
    case StencilOp::increment_and_wrap: return std::uint8_t(s + 1);
    case StencilOp::decrement_and_wrap: return std::uint8_t(s - 1);
  }
  return s;
}

std::uint8_t stencil_write(std::uint8_t old, std::uint8_t value, std::uint8_t wm) {
  return std::uint8_t((old & ~wm) | (value & wm));
}

double blend_factor(BlendFactor f, int c, const double s[4], const double d[4], const double k[4]) {
  switch (f) {
    case BlendFactor::zero: return 0;
    case BlendFactor::one: return 1;
    case BlendFactor::src_color: return s[c];
    case BlendFactor::one_minus_src_color: return 1 - s[c];
    case BlendFactor::dst_color: return d[c];
    case BlendFactor::one_minus_dst_color: return 1 - d[c];
    case BlendFactor::src_alpha: return s[3];
    case BlendFactor::one_minus_src_alpha: return 1 - s[3];
    case BlendFactor::dst_alpha: return d[3];
    case BlendFactor::one_minus_dst_alpha: return 1 - d[3];
    case BlendFactor::constant_color: return k[c];
    case BlendFactor::one_minus_constant_color: return 1 - k[c];
    case BlendFactor::constant_alpha: return k[3];
    case BlendFactor::one_minus_constant_alpha: return 1 - k[3];
    case BlendFactor::src_alpha_saturate: return c == 3 ? 1.0 : std::min(s[3], 1 - d[3]);
  }
  return 0;
}

double blend_op(BlendOp op, double s, double sf, double d, double df) {
  switch (op) {
    case BlendOp::add: return s * sf + d * df;
    case BlendOp::subtract: return s * sf - d * df;
    case BlendOp::reverse_subtract: return d * df - s * sf;
    case BlendOp::min: return std::min(s, d);
    case BlendOp::max: return std::max(s, d);
  }
  return 0;
}

void blend(const scene::Blend& b, bool unorm, const double s[4], const double d[4], double out[4]) {
  double k[4];
  for (int c = 0; c < 4; ++c) {
    k[c] = b.constant[c];
    if (unorm) k[c] = std::clamp(k[c], 0.0, 1.0);
  }
  for (int c = 0; c < 4; ++c) {
    const scene::BlendEquation& eq = c == 3 ? b.alpha : b.color;
    double sf = blend_factor(eq.src, c, s, d, k), df = blend_factor(eq.dst, c, s, d, k);
    if (unorm) sf = std::clamp(sf, 0.0, 1.0), df = std::clamp(df, 0.0, 1.0);
    out[c] = blend_op(eq.op, s[c], sf, d[c], df);
  }
}

namespace {

inline double clamp01(double v) {  // NaN -> 0
  const double lo = v > 0 ? v : 0;
  return lo < 1 ? lo : 1;
}

// Moves fragment i to slot j (compaction after a discard).
inline void move_fragment(FragmentBatch& f, int from, int to) {
  f.x[to] = f.x[from];
  f.y[to] = f.y[from];
  f.z[to] = f.z[from];
  for (int c = 0; c < 4; ++c) f.color[to][c] = f.color[from][c];
}

void shade_vertex_color(FragmentBatch& f) {
  for (int i = 0; i < f.count; ++i)
    for (int c = 0; c < 4; ++c) f.color[i][c] = f.var[i][kColorVarying + c];
}

template <bool kUnorm>
void alpha_test_stage(const FragmentState& st, const PrimitiveAttributes&, FragmentBatch& f) {
  int n = 0;
  for (int i = 0; i < f.count; ++i) {
    double a = f.color[i][3];
    if constexpr (kUnorm) a = clamp01(a);
    if (compare(st.alpha_compare, a, st.alpha_reference)) {
      if (n != i) move_fragment(f, i, n);
      ++n;
    }
  }
  f.count = n;
}

enum class DepthKind { none, unorm, floating };

// The d16/d24 codes of the batch's depths, to_unorm(z, bits, round) each; with SSE2 two an
// instruction (the same double operations, as unorm8_pixel), else one at a time.
void unorm_depth_codes(const FragmentBatch& f, int bits, double round, std::uint32_t* out) {
  int i = 0;
#if defined(__SSE2__)
  const __m128d zero = _mm_setzero_pd(), one = _mm_set1_pd(1), r = _mm_set1_pd(round);
  const __m128d scale = _mm_set1_pd(double((std::uint32_t(1) << bits) - 1));
  for (; i + 2 <= f.count; i += 2) {
    const __m128d z = _mm_min_pd(_mm_max_pd(_mm_loadu_pd(f.z + i), zero), one);
    const __m128i k = _mm_cvttpd_epi32(_mm_add_pd(_mm_mul_pd(z, scale), r));
    _mm_storel_epi64(reinterpret_cast<__m128i*>(out + i), k);
  }
#endif
  for (; i < f.count; ++i) out[i] = to_unorm(f.z[i], bits, round);
}

template <DepthKind kDepth, bool kStencil>
void depth_stencil_stage(const FragmentState& st, const PrimitiveAttributes& p, FragmentBatch& f) {
  const int bits = st.depth_format == scene::DepthFormat::d16 ? 16 : 24;
  const scene::StencilFace& face = p.front ? st.stencil_front : st.stencil_back;
  const std::uint8_t ref = std::uint8_t(face.reference), cm = std::uint8_t(face.compare_mask),
                     wm = std::uint8_t(face.write_mask);
  std::uint32_t* const depth = st.target.depth;
  std::uint8_t* const stencil = st.target.stencil;
  const std::uint8_t depth_mask = compare_mask(st.depth_compare);
  std::uint32_t codes[FragmentBatch::kCapacity];
  if constexpr (kDepth == DepthKind::unorm) unorm_depth_codes(f, bits, st.depth_round, codes);
  int n = 0;
  for (int i = 0; i < f.count; ++i) {
    const std::size_t idx = std::size_t(f.y[i]) * st.target.width + std::size_t(f.x[i]);
    std::uint8_t s = 0;
    if constexpr (kStencil) {
      s = stencil[idx];
      if (!compare(face.compare, ref & cm, s & cm)) {
        stencil[idx] = stencil_write(s, stencil_op(face.fail, s, ref), wm);
        continue;
      }
    }
    bool depth_pass = true;
    std::uint32_t stored = 0;
    if constexpr (kDepth == DepthKind::unorm) {
      stored = codes[i];
      if (st.depth_test) depth_pass = compare_u32(depth_mask, stored, depth[idx]);
    } else if constexpr (kDepth == DepthKind::floating) {
      const float zf = float(clamp01(f.z[i]));
      stored = std::bit_cast<std::uint32_t>(zf);
      if (st.depth_test) depth_pass = compare(st.depth_compare, zf, std::bit_cast<float>(depth[idx]));
    }
    if (!depth_pass) {
      if constexpr (kStencil) stencil[idx] = stencil_write(s, stencil_op(face.depth_fail, s, ref), wm);
      continue;
    }
    if constexpr (kStencil) stencil[idx] = stencil_write(s, stencil_op(face.pass, s, ref), wm);
    if constexpr (kDepth != DepthKind::none)
      if (st.depth_write) depth[idx] = stored;
    if (n != i) move_fragment(f, i, n);
    ++n;
  }
  f.count = n;
}

// The fragment's output colour: blended with the destination, or the shader's colour.
// k / 255 for every rgba8 code k (the destination of a blend), divided once at compile time.
constexpr std::array<double, 256> kUnorm8Value = [] {
  std::array<double, 256> v{};
  for (int k = 0; k < 256; ++k) v[std::size_t(k)] = k / 255.0;
  return v;
}();

template <bool kUnorm, bool kBlend>
inline void output_color(const FragmentState& st, const FragmentBatch& f, int i, std::size_t idx, double out[4]) {
  if constexpr (kBlend) {
    double s[4], d[4];
    for (int c = 0; c < 4; ++c) {
      if constexpr (kUnorm) {
        s[c] = clamp01(f.color[i][c]);
        d[c] = kUnorm8Value[st.target.color8[idx + c]];
      } else {
        s[c] = f.color[i][c];
        d[c] = st.target.color32f[idx + c];
      }
    }
    blend(st.blend_state, kUnorm, s, d, out);
  } else {
    for (int c = 0; c < 4; ++c) out[c] = f.color[i][c];
  }
}

// The four rgba8 codes of a colour, to_unorm(c, 8, round) each; with SSE2 two channels an
// instruction (the same double operations: max(c, 0) maps NaN to 0, then min(., 1), * 255, +
// round, truncation), else one at a time.
#if defined(__SSE2__)
inline void unorm8_pixel(__m128d rg, __m128d ba, double round, std::uint8_t out[4]) {
  const __m128d zero = _mm_setzero_pd(), one = _mm_set1_pd(1), scale = _mm_set1_pd(255), r = _mm_set1_pd(round);
  const auto convert = [&](__m128d d) {
    d = _mm_min_pd(_mm_max_pd(d, zero), one);
    return _mm_cvttpd_epi32(_mm_add_pd(_mm_mul_pd(d, scale), r));
  };
  const __m128i k = _mm_unpacklo_epi64(convert(rg), convert(ba));
  const std::uint32_t bytes = std::uint32_t(_mm_cvtsi128_si32(_mm_packus_epi16(_mm_packs_epi32(k, k), k)));
  std::memcpy(out, &bytes, 4);
}
inline void unorm8_pixel(const float c[4], double round, std::uint8_t out[4]) {
  const __m128 v = _mm_loadu_ps(c);
  unorm8_pixel(_mm_cvtps_pd(v), _mm_cvtps_pd(_mm_movehl_ps(v, v)), round, out);
}
inline void unorm8_pixel(const double c[4], double round, std::uint8_t out[4]) {
  unorm8_pixel(_mm_loadu_pd(c), _mm_loadu_pd(c + 2), round, out);
}
#else
template <class T>
inline void unorm8_pixel(const T c[4], double round, std::uint8_t out[4]) {
  for (int ch = 0; ch < 4; ++ch) out[ch] = std::uint8_t(to_unorm(c[ch], 8, round));
}
#endif

// rgba8 without blending: each pixel written whole, or merged through the write mask.
void unorm8_color_stage(const FragmentState& st, const PrimitiveAttributes&, FragmentBatch& f) {
  const bool mask[4] = {st.write_mask.r, st.write_mask.g, st.write_mask.b, st.write_mask.a};
  const bool all = mask[0] && mask[1] && mask[2] && mask[3];
  for (int i = 0; i < f.count; ++i) {
    std::uint8_t* const dst = st.target.color8 + (std::size_t(f.y[i]) * st.target.width + std::size_t(f.x[i])) * 4;
    std::uint8_t px[4];
    unorm8_pixel(f.color[i], st.color_round, px);
    if (!all)
      for (int c = 0; c < 4; ++c) px[c] = mask[c] ? px[c] : dst[c];
    std::memcpy(dst, px, 4);
  }
}

template <scene::ColorFormat kFormat, bool kBlend>
void color_stage(const FragmentState& st, const PrimitiveAttributes&, FragmentBatch& f) {
  constexpr bool kUnorm = kFormat == scene::ColorFormat::rgba8;
  const bool mask[4] = {st.write_mask.r, st.write_mask.g, st.write_mask.b, st.write_mask.a};
  const bool all = mask[0] && mask[1] && mask[2] && mask[3];
  for (int i = 0; i < f.count; ++i) {
    const std::size_t idx = (std::size_t(f.y[i]) * st.target.width + std::size_t(f.x[i])) * 4;
    double out[4];
    output_color<kUnorm, kBlend>(st, f, i, idx, out);
    if constexpr (kUnorm) {
      std::uint8_t px[4];
      unorm8_pixel(out, st.color_round, px);
      if (!all)
        for (int c = 0; c < 4; ++c) px[c] = mask[c] ? px[c] : st.target.color8[idx + c];
      std::memcpy(st.target.color8 + idx, px, 4);
    } else {
      for (int c = 0; c < 4; ++c) st.target.color32f[idx + c] = mask[c] ? float(out[c]) : st.target.color32f[idx + c];
    }
  }
}

}  // namespace

FragmentProgram select_fragment_program(const FragmentState& st) {
  FragmentProgram prog;
  prog.shade = shade_vertex_color;
  const bool unorm = st.color_format == scene::ColorFormat::rgba8;
  if (st.alpha_test) prog.stages[prog.stage_count++] = unorm ? alpha_test_stage<true> : alpha_test_stage<false>;
  const bool depth = st.depth_format != scene::DepthFormat::none && (st.depth_test || st.depth_write);
  const bool fdepth = st.depth_format == scene::DepthFormat::d32f;
  if (depth || st.stencil_test) {
    FragmentStage ds;
    if (!depth)
      ds = depth_stencil_stage<DepthKind::none, true>;
    else if (fdepth)
      ds = st.stencil_test ? depth_stencil_stage<DepthKind::floating, true>
                           : depth_stencil_stage<DepthKind::floating, false>;
    else
      ds = st.stencil_test ? depth_stencil_stage<DepthKind::unorm, true> : depth_stencil_stage<DepthKind::unorm, false>;
    prog.stages[prog.stage_count++] = ds;
  }
  if (unorm)
    prog.stages[prog.stage_count++] = st.blend ? color_stage<scene::ColorFormat::rgba8, true> : unorm8_color_stage;
  else
    prog.stages[prog.stage_count++] =
        st.blend ? color_stage<scene::ColorFormat::rgba32f, true> : color_stage<scene::ColorFormat::rgba32f, false>;
  return prog;
}

}  // namespace rasterproof::pipeline
