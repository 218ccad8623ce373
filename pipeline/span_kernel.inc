// The fused span kernel (span_kernel.hpp), included by span_kernel.cpp once for each form, after
// pipeline/lanes.inc, inside the form's namespace. Every form computes, lane by lane, the IEEE
// double operations of the staged path in the same order.

// E_k of successive groups of kW pixels as doubles, each the int64 value converted: stepped in
// double where every value of the run is an integer below 2^53 (exact), else in int64.
class EdgeLanes {
 public:
  EdgeLanes(std::int64_t e, std::int64_t step, std::int64_t n) : e_(e), step_(step) {
    // The last group reads lanes past the run's end: every value lies between E at the run's
    // start and E kW pixels past its end (E is linear), which the bound below keeps under 2^52
    // (the margin covers the rounding of `end` itself).
    constexpr double kBound = 4503599627370496.0;  // 2^52
    const double end = double(e) + double(n + kW) * double(step);
    exact_ = std::abs(double(e)) < kBound && std::abs(double(step)) < kBound / kW && std::abs(end) < kBound;
    if (exact_) {
      lanes_ = add(set1(double(e)), mul(iota(), set1(double(step))));
      group_step_ = set1(double(step * kW));
    }
  }
  D next() {
    if (exact_) {
      const D r = lanes_;
      lanes_ = add(lanes_, group_step_);
      return r;
    }
    alignas(32) double v[kW];
    for (int j = 0; j < kW; ++j) v[j] = double(e_ + j * step_);
    e_ += kW * step_;
    return load(v);
  }

 private:
  std::int64_t e_, step_;
  bool exact_ = false;
  D lanes_{}, group_step_{};
};

// One blend factor (fragment_ops.cpp blend_factor) for channel c of kW pixels: s, d the clamped
// source and destination, k the clamped constant.
[[gnu::always_inline]] inline D blend_factor_lanes(scene::BlendFactor f, int c, const D* s, const D* d,
                                                   const double* k) {
  using scene::BlendFactor;
  const D one = set1(1);
  switch (f) {
    case BlendFactor::zero: return set1(0);
    case BlendFactor::one: return one;
    case BlendFactor::src_color: return s[c];
    case BlendFactor::one_minus_src_color: return sub(one, s[c]);
    case BlendFactor::dst_color: return d[c];
    case BlendFactor::one_minus_dst_color: return sub(one, d[c]);
    case BlendFactor::src_alpha: return s[3];
    case BlendFactor::one_minus_src_alpha: return sub(one, s[3]);
    case BlendFactor::dst_alpha: return d[3];
    case BlendFactor::one_minus_dst_alpha: return sub(one, d[3]);
    case BlendFactor::constant_color: return set1(k[c]);
    case BlendFactor::one_minus_constant_color: return sub(one, set1(k[c]));
    case BlendFactor::constant_alpha: return set1(k[3]);
    case BlendFactor::one_minus_constant_alpha: return sub(one, set1(k[3]));
    case BlendFactor::src_alpha_saturate: return c == 3 ? one : vmin(sub(one, d[3]), s[3]);  // std::min(s, 1 - d)
  }
  return set1(0);
}

// blend_op: the factors' sum or difference, or min / max (std::min(s, d) = d < s ? d : s).
[[gnu::always_inline]] inline D blend_op_lanes(scene::BlendOp op, D s, D sf, D d, D df) {
  using scene::BlendOp;
  switch (op) {
    case BlendOp::add: return add(mul(s, sf), mul(d, df));
    case BlendOp::subtract: return sub(mul(s, sf), mul(d, df));
    case BlendOp::reverse_subtract: return sub(mul(d, df), mul(s, sf));
    case BlendOp::min: return vmin(d, s);
    case BlendOp::max: return vmax(d, s);
  }
  return set1(0);
}

// The draw's constants, as lanes.
struct SpanConstants {
  D z[3], inv_w[3], v[3][4], flat[4];
  D offset, clamp_lo, clamp_hi, depth_scale, depth_round, color_scale, color_round;
  __m128i depth_lt, depth_eq, depth_gt, sign, channel_mask, byte;
  double k[4];  // the blend constant, clamped to [0, 1]
};

SpanConstants constants(const FragmentState& st, const InterpolationState& in, const PrimitiveAttributes& p) {
  SpanConstants c;
  for (int j = 0; j < 3; ++j) {
    c.z[j] = set1(p.z[j]);
    c.inv_w[j] = set1(p.inv_w[j]);
    for (int ch = 0; ch < 4; ++ch) c.v[j][ch] = set1(double(p.var[j][kColorVarying + ch]));
  }
  for (int ch = 0; ch < 4; ++ch) c.flat[ch] = set1(double(p.flat[kColorVarying + ch]));
  c.offset = set1(p.depth_offset);
  c.clamp_lo = set1(in.clamp_lo);
  c.clamp_hi = set1(in.clamp_hi);
  const int bits = st.depth_format == scene::DepthFormat::d16 ? 16 : 24;
  c.depth_scale = set1(double((std::uint64_t(1) << bits) - 1));
  c.depth_round = set1(st.depth_round);
  c.color_scale = set1(255);
  c.color_round = set1(st.color_round);
  const std::uint8_t m = compare_mask(st.depth_compare);
  c.depth_lt = _mm_set1_epi32(m & 1 ? -1 : 0);
  c.depth_eq = _mm_set1_epi32(m & 2 ? -1 : 0);
  c.depth_gt = _mm_set1_epi32(m & 4 ? -1 : 0);
  c.sign = _mm_set1_epi32(std::int32_t(0x80000000u));
  const scene::ColorWriteMask& w = st.write_mask;
  c.channel_mask = _mm_set1_epi32(
      std::int32_t((w.r ? 0xffu : 0u) | (w.g ? 0xff00u : 0u) | (w.b ? 0xff0000u : 0u) | (w.a ? 0xff000000u : 0u)));
  c.byte = _mm_set1_epi32(0xff);
  for (int ch = 0; ch < 4; ++ch) c.k[ch] = std::clamp(double(st.blend_state.constant[ch]), 0.0, 1.0);
  return c;
}

// compare_u32 on lanes: the unsigned order through the sign bit flipped.
inline __m128i depth_pass(const SpanConstants& c, __m128i code, __m128i stored) {
  const __m128i a = _mm_xor_si128(code, c.sign), b = _mm_xor_si128(stored, c.sign);
  const __m128i lt = _mm_cmplt_epi32(a, b), eq = _mm_cmpeq_epi32(a, b), gt = _mm_cmpgt_epi32(a, b);
  return _mm_or_si128(_mm_or_si128(_mm_and_si128(lt, c.depth_lt), _mm_and_si128(eq, c.depth_eq)),
                      _mm_and_si128(gt, c.depth_gt));
}

// The rgba8 codes of kW pixels (to_unorm of each channel), one 32-bit integer a pixel.
inline __m128i rgba8(const SpanConstants& c, const D* colour) {
  __m128i px = unorm(colour[0], c.color_scale, c.color_round);
  for (int ch = 1; ch < 4; ++ch)
    px = _mm_or_si128(px, _mm_slli_epi32(unorm(colour[ch], c.color_scale, c.color_round), 8 * ch));
  return px;
}

// kW pixels with weights b[3]: depth test and write at `depth`, colour at `color` (kW each).
template <scene::Interpolation kMode, bool kDepth, bool kClamp, bool kBlend>
inline void pixels(const FragmentState& st, const SpanConstants& c, const D* b, std::uint32_t* depth,
                   std::uint8_t* color) {
  __m128i pass = _mm_set1_epi32(-1);
  if constexpr (kDepth) {
    D z = add(add(add(mul(b[0], c.z[0]), mul(b[1], c.z[1])), mul(b[2], c.z[2])), c.offset);
    if constexpr (kClamp) z = clamp_range(z, c.clamp_lo, c.clamp_hi);
    const __m128i code = unorm(z, c.depth_scale, c.depth_round);
    const __m128i stored = load_u32(depth);
    pass = depth_pass(c, code, stored);
    if (!any_lane(pass)) return;
    if (st.depth_write) store_u32(depth, select_i(pass, code, stored));
  }
  // The colour varyings' weights.
  D r[3] = {b[0], b[1], b[2]};
  if constexpr (kMode == scene::Interpolation::perspective) {
    const D q0 = mul(b[0], c.inv_w[0]), q1 = mul(b[1], c.inv_w[1]), q2 = mul(b[2], c.inv_w[2]);
    const D inv = div(set1(1), add(add(q0, q1), q2));
    r[0] = mul(q0, inv), r[1] = mul(q1, inv), r[2] = mul(q2, inv);
  }
  D colour[4];
  for (int ch = 0; ch < 4; ++ch) {
    if constexpr (kMode == scene::Interpolation::flat)
      colour[ch] = c.flat[ch];
    else
      colour[ch] = through_float(add(add(mul(r[0], c.v[0][ch]), mul(r[1], c.v[1][ch])), mul(r[2], c.v[2][ch])));
  }
  const __m128i written = _mm_and_si128(pass, c.channel_mask);  // the bits of each pixel that change
  if constexpr (kBlend) {
    const __m128i old = load_u32(color);
    D s[4], d[4];
    for (int ch = 0; ch < 4; ++ch) {
      s[ch] = clamp01(colour[ch]);
      const __m128i k = _mm_and_si128(_mm_srli_epi32(old, 8 * ch), c.byte);
      d[ch] = div(from_int(k), set1(255));  // kUnorm8Value's k / 255: the same correctly rounded quotient
    }
    const D zero = set1(0), one = set1(1);
    for (int ch = 0; ch < 4; ++ch) {
      const scene::BlendEquation& eq = ch == 3 ? st.blend_state.alpha : st.blend_state.color;
      const D sf = clamp_range(blend_factor_lanes(eq.src, ch, s, d, c.k), zero, one);
      const D df = clamp_range(blend_factor_lanes(eq.dst, ch, s, d, c.k), zero, one);
      colour[ch] = blend_op_lanes(eq.op, s[ch], sf, d[ch], df);
    }
    store_u32(color, select_i(written, rgba8(c, colour), old));
  } else {
    // Without blending the destination is read only where some of its bits are kept.
    const __m128i px = rgba8(c, colour);
    store_u32(color, all_bits(written) ? px : select_i(written, px, load_u32(color)));
  }
}

template <scene::Interpolation kMode, bool kDepth, bool kClamp, bool kBlend>
void span(const FragmentState& st, const InterpolationState& in, const PrimitiveAttributes& p, const SpanRun& run) {
  const SpanConstants c = constants(st, in, p);
  const std::int64_t n = std::int64_t(run.xe) - run.xb;
  EdgeLanes e[3] = {{run.e[0], run.step[0], n}, {run.e[1], run.step[1], n}, {run.e[2], run.step[2], n}};
  const D inv_d = set1(run.inv_d);
  const std::size_t row = std::size_t(run.y) * st.target.width;
  std::uint32_t* const depth = kDepth ? st.target.depth + row : nullptr;
  std::uint8_t* const color = st.target.color8 + row * 4;
  for (std::int32_t x = run.xb; x < run.xe; x += kW) {
    const D b[3] = {mul(e[0].next(), inv_d), mul(e[1].next(), inv_d), mul(e[2].next(), inv_d)};
    const int lanes = int(std::min<std::int64_t>(kW, std::int64_t(run.xe) - x));
    if (lanes == kW) {
      pixels<kMode, kDepth, kClamp, kBlend>(st, c, b, kDepth ? depth + x : nullptr, color + std::size_t(x) * 4);
      continue;
    }
    // The run's last pixels: through a copy, of which only the run's lanes go back.
    alignas(16) std::uint32_t zs[kW] = {}, px[kW] = {};
    if constexpr (kDepth) std::memcpy(zs, depth + x, std::size_t(lanes) * 4);
    std::memcpy(px, color + std::size_t(x) * 4, std::size_t(lanes) * 4);
    pixels<kMode, kDepth, kClamp, kBlend>(st, c, b, zs, reinterpret_cast<std::uint8_t*>(px));
    if constexpr (kDepth) std::memcpy(depth + x, zs, std::size_t(lanes) * 4);
    std::memcpy(color + std::size_t(x) * 4, px, std::size_t(lanes) * 4);
  }
}

template <scene::Interpolation kMode, bool kDepth, bool kClamp>
SpanKernel pick_blend(bool blend) {
  return blend ? span<kMode, kDepth, kClamp, true> : span<kMode, kDepth, kClamp, false>;
}
template <scene::Interpolation kMode, bool kDepth>
SpanKernel pick_clamp(bool clamp, bool blend) {
  return clamp ? pick_blend<kMode, kDepth, true>(blend) : pick_blend<kMode, kDepth, false>(blend);
}
template <scene::Interpolation kMode>
SpanKernel pick_depth(bool depth, bool clamp, bool blend) {
  return depth ? pick_clamp<kMode, true>(clamp, blend) : pick_clamp<kMode, false>(clamp, blend);
}
SpanKernel pick(scene::Interpolation mode, bool depth, bool clamp, bool blend) {
  using scene::Interpolation;
  switch (mode) {
    case Interpolation::perspective: return pick_depth<Interpolation::perspective>(depth, clamp, blend);
    case Interpolation::noperspective: return pick_depth<Interpolation::noperspective>(depth, clamp, blend);
    case Interpolation::flat: return pick_depth<Interpolation::flat>(depth, clamp, blend);
  }
  return nullptr;
}
