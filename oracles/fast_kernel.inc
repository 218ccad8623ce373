// The fast pass's kernel (SceneOracle::fast_block and its helpers), included by fast_pass.cpp
// once for each instruction set: RP_KERNEL_NAME names the member function, RP_KERNEL_NS the
// helpers' namespace, RP_KERNEL_AVX2 selects the AVX2 forms (inside a target("avx2") region).
// Every form computes the same values, lane by lane the same IEEE operations in the same order;
// where a form rounds to an integer its own way (AVX2's floor / ceil against SSE2's
// truncation), the argument's range makes the integers the same.
namespace {
namespace RP_KERNEL_NS {

// The depth ends of a block's row (fast_block): for each column c, z = colz[c] + rowz, the ends
// (z - e) + slop and (z + e) - slop and their narrowed conversion to 0..M (narrow_unorm), as
// floats (integers below 2^25: exact); ok[c]: no NaN end and L <= U. Four (AVX2) or two (SSE2)
// columns at a time, each lane narrow_unorm's operations; the rest by narrow_unorm itself.
inline void depth_row(const double* colz, double rowz, int n, double e, double slop, double M, double margin,
                      bool nearest, float* L, float* U, bool* ok) {
  [[maybe_unused]] const double add_lo = (nearest ? 0.5 : 0.0) + margin, add_hi = nearest ? 0.5 - margin : -margin;
  int c = 0;
#if RP_KERNEL_AVX2
  {
    // Four columns at a time; floor / ceil by rounding (the truncations' values: the arguments
    // lie in [-margin, M + 1]), a negative zero taken to +0 by the max with 0.
    const __m256d vrow = _mm256_set1_pd(rowz), ve = _mm256_set1_pd(e), vs = _mm256_set1_pd(slop),
                  vm = _mm256_set1_pd(M);
    const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0), alo = _mm256_set1_pd(add_lo),
                  ahi = _mm256_set1_pd(add_hi);
    for (; c + 4 <= n; c += 4) {
      const __m256d z = _mm256_add_pd(_mm256_loadu_pd(colz + c), vrow);
      const __m256d lo = _mm256_add_pd(_mm256_sub_pd(z, ve), vs), hi = _mm256_sub_pd(_mm256_add_pd(z, ve), vs);
      const int ord = _mm256_movemask_pd(_mm256_cmp_pd(lo, hi, _CMP_ORD_Q));
      const __m256d lc = _mm256_min_pd(_mm256_max_pd(lo, zero), one), hc = _mm256_min_pd(_mm256_max_pd(hi, zero), one);
      const __m256d l = _mm256_floor_pd(_mm256_add_pd(_mm256_mul_pd(lc, vm), alo));
      const __m256d b = _mm256_add_pd(_mm256_mul_pd(hc, vm), ahi);
      const __m256d u = nearest ? _mm256_floor_pd(b) : _mm256_max_pd(_mm256_ceil_pd(b), zero);
      const int le = _mm256_movemask_pd(_mm256_cmp_pd(l, u, _CMP_LE_OQ)) & ord;
      _mm_storeu_ps(L + c, _mm256_cvtpd_ps(l));
      _mm_storeu_ps(U + c, _mm256_cvtpd_ps(u));
      for (int k = 0; k < 4; ++k) ok[c + k] = (le >> k) & 1;
    }
  }
#endif
#if defined(__SSE2__)
  const __m128d vrow = _mm_set1_pd(rowz), ve = _mm_set1_pd(e), vs = _mm_set1_pd(slop), vm = _mm_set1_pd(M);
  const __m128d zero = _mm_setzero_pd(), one = _mm_set1_pd(1.0), alo = _mm_set1_pd(add_lo), ahi = _mm_set1_pd(add_hi);
  for (; c + 2 <= n; c += 2) {
    const __m128d z = _mm_add_pd(_mm_loadu_pd(colz + c), vrow);
    const __m128d lo = _mm_add_pd(_mm_sub_pd(z, ve), vs), hi = _mm_sub_pd(_mm_add_pd(z, ve), vs);
    const int ord = _mm_movemask_pd(_mm_cmpord_pd(lo, hi));
    const __m128d lc = _mm_min_pd(_mm_max_pd(lo, zero), one), hc = _mm_min_pd(_mm_max_pd(hi, zero), one);
    const __m128d l = _mm_cvtepi32_pd(_mm_cvttpd_epi32(_mm_add_pd(_mm_mul_pd(lc, vm), alo)));
    const __m128d b = _mm_add_pd(_mm_mul_pd(hc, vm), ahi);
    __m128d u = _mm_cvtepi32_pd(_mm_cvttpd_epi32(b));
    if (!nearest) u = _mm_add_pd(u, _mm_and_pd(_mm_cmplt_pd(u, b), one));  // ceil (b >= -margin)
    const int le = _mm_movemask_pd(_mm_cmple_pd(l, u)) & ord;
    const __m128 lf = _mm_cvtpd_ps(l), uf = _mm_cvtpd_ps(u);
    _mm_store_ss(L + c, lf), _mm_store_ss(L + c + 1, _mm_shuffle_ps(lf, lf, 1));
    _mm_store_ss(U + c, uf), _mm_store_ss(U + c + 1, _mm_shuffle_ps(uf, uf, 1));
    ok[c] = le & 1, ok[c + 1] = (le >> 1) & 1;
  }
#endif
  for (; c < n; ++c) {
    const double z = colz[c] + rowz;
    double l, u;
    ok[c] = narrow_unorm(z - e + slop, z + e - slop, M, margin, nearest, l, u) & (l <= u);
    L[c] = float(l), U[c] = float(u);
  }
}

// The colour step of fast_block on four channels at once: each channel's value (mode 1: the
// plane F0 + Fx X + Fy Y; mode 2: c0 + w1 d1 + w2 d2), its ends (v - e) + slop and (v + e) -
// slop and their narrowed conversion (narrow_unorm), with SSE2 where there is (the x86-64
// baseline; each lane the scalar form's IEEE operations, in its order). Lanes whose bit of
// `lanes` is clear are ignored; true when every other lane has no NaN end and L <= U.
struct Color4 {
  double a[4], b[4], c[4];  // mode 1: F0, Fx, Fy; mode 2: c0, d1, d2
  double e[4], s[4];        // the block's budget, the rounding bound (slop)
};
#if RP_KERNEL_AVX2
// The four channels in one register; floor / ceil by rounding (the SSE2 form's truncations give
// the same integers: the arguments lie in [-margin, M + 1]; a negative zero goes to +0).
template <int kMode>
[[gnu::always_inline]] inline bool color_step(const Color4& c, double X, double Y, double w1, double w2, double M,
                                              double margin, bool nearest, int lanes, float* L, float* U) {
  __m256d v;
  if constexpr (kMode == 1)
    v = _mm256_add_pd(_mm256_add_pd(_mm256_loadu_pd(c.a), _mm256_mul_pd(_mm256_loadu_pd(c.b), _mm256_set1_pd(X))),
                      _mm256_mul_pd(_mm256_loadu_pd(c.c), _mm256_set1_pd(Y)));
  else
    v = _mm256_add_pd(_mm256_add_pd(_mm256_loadu_pd(c.a), _mm256_mul_pd(_mm256_set1_pd(w1), _mm256_loadu_pd(c.b))),
                      _mm256_mul_pd(_mm256_set1_pd(w2), _mm256_loadu_pd(c.c)));
  const __m256d e = _mm256_loadu_pd(c.e), s = _mm256_loadu_pd(c.s);
  const __m256d lo = _mm256_add_pd(_mm256_sub_pd(v, e), s), hi = _mm256_sub_pd(_mm256_add_pd(v, e), s);
  const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0), m = _mm256_set1_pd(M);
  const int ord = _mm256_movemask_pd(_mm256_cmp_pd(lo, hi, _CMP_ORD_Q));
  const __m256d lc = _mm256_min_pd(_mm256_max_pd(lo, zero), one), hc = _mm256_min_pd(_mm256_max_pd(hi, zero), one);
  const __m256d l =
      _mm256_floor_pd(_mm256_add_pd(_mm256_mul_pd(lc, m), _mm256_set1_pd((nearest ? 0.5 : 0.0) + margin)));
  const __m256d u =
      nearest ? _mm256_floor_pd(_mm256_add_pd(_mm256_mul_pd(hc, m), _mm256_set1_pd(0.5 - margin)))
              : _mm256_max_pd(_mm256_ceil_pd(_mm256_sub_pd(_mm256_mul_pd(hc, m), _mm256_set1_pd(margin))), zero);
  const int le = _mm256_movemask_pd(_mm256_cmp_pd(l, u, _CMP_LE_OQ));
  _mm_storeu_ps(L, _mm256_cvtpd_ps(l));
  _mm_storeu_ps(U, _mm256_cvtpd_ps(u));
  return ((le & ord) & lanes) == lanes;
}
#elif defined(__SSE2__)
template <int kMode>
[[gnu::always_inline]] inline bool color_step(const Color4& c, double X, double Y, double w1, double w2, double M,
                                              double margin, bool nearest, int lanes, float* L, float* U) {
  __m128d v0, v1;
  if constexpr (kMode == 1) {
    const __m128d x = _mm_set1_pd(X), y = _mm_set1_pd(Y);
    v0 = _mm_add_pd(_mm_add_pd(_mm_loadu_pd(c.a), _mm_mul_pd(_mm_loadu_pd(c.b), x)), _mm_mul_pd(_mm_loadu_pd(c.c), y));
    v1 = _mm_add_pd(_mm_add_pd(_mm_loadu_pd(c.a + 2), _mm_mul_pd(_mm_loadu_pd(c.b + 2), x)),
                    _mm_mul_pd(_mm_loadu_pd(c.c + 2), y));
  } else {
    const __m128d p = _mm_set1_pd(w1), q = _mm_set1_pd(w2);
    v0 = _mm_add_pd(_mm_add_pd(_mm_loadu_pd(c.a), _mm_mul_pd(p, _mm_loadu_pd(c.b))), _mm_mul_pd(q, _mm_loadu_pd(c.c)));
    v1 = _mm_add_pd(_mm_add_pd(_mm_loadu_pd(c.a + 2), _mm_mul_pd(p, _mm_loadu_pd(c.b + 2))),
                    _mm_mul_pd(q, _mm_loadu_pd(c.c + 2)));
  }
  const __m128d e0 = _mm_loadu_pd(c.e), e1 = _mm_loadu_pd(c.e + 2), s0 = _mm_loadu_pd(c.s), s1 = _mm_loadu_pd(c.s + 2);
  const __m128d lo0 = _mm_add_pd(_mm_sub_pd(v0, e0), s0), lo1 = _mm_add_pd(_mm_sub_pd(v1, e1), s1);
  const __m128d hi0 = _mm_sub_pd(_mm_add_pd(v0, e0), s0), hi1 = _mm_sub_pd(_mm_add_pd(v1, e1), s1);
  const __m128d zero = _mm_setzero_pd(), one = _mm_set1_pd(1.0), m = _mm_set1_pd(M);
  // NaN: refused through `ord` (max / min would turn it into a bound).
  const int ord = _mm_movemask_pd(_mm_cmpord_pd(lo0, hi0)) | (_mm_movemask_pd(_mm_cmpord_pd(lo1, hi1)) << 2);
  const auto clamp01 = [&](__m128d v) { return _mm_min_pd(_mm_max_pd(v, zero), one); };
  const __m128d add_lo = _mm_set1_pd((nearest ? 0.5 : 0.0) + margin);  // an exact sum
  // In [0, M + 1]: truncation is floor.
  const __m128d a0 = _mm_add_pd(_mm_mul_pd(clamp01(lo0), m), add_lo);
  const __m128d a1 = _mm_add_pd(_mm_mul_pd(clamp01(lo1), m), add_lo);
  const __m128 Lf = _mm_cvtepi32_ps(_mm_unpacklo_epi64(_mm_cvttpd_epi32(a0), _mm_cvttpd_epi32(a1)));
  __m128 Uf;
  if (nearest) {
    const __m128d add_hi = _mm_set1_pd(0.5 - margin);
    const __m128d b0 = _mm_add_pd(_mm_mul_pd(clamp01(hi0), m), add_hi);
    const __m128d b1 = _mm_add_pd(_mm_mul_pd(clamp01(hi1), m), add_hi);
    Uf = _mm_cvtepi32_ps(_mm_unpacklo_epi64(_mm_cvttpd_epi32(b0), _mm_cvttpd_epi32(b1)));
  } else {
    // ceil(c) for c >= -margin: truncation, plus one where it lies below c.
    const __m128d mg = _mm_set1_pd(margin);
    const __m128d c0 = _mm_sub_pd(_mm_mul_pd(clamp01(hi0), m), mg), c1 = _mm_sub_pd(_mm_mul_pd(clamp01(hi1), m), mg);
    __m128d t0 = _mm_cvtepi32_pd(_mm_cvttpd_epi32(c0)), t1 = _mm_cvtepi32_pd(_mm_cvttpd_epi32(c1));
    t0 = _mm_add_pd(t0, _mm_and_pd(_mm_cmplt_pd(t0, c0), one));
    t1 = _mm_add_pd(t1, _mm_and_pd(_mm_cmplt_pd(t1, c1), one));
    Uf = _mm_movelh_ps(_mm_cvtpd_ps(t0), _mm_cvtpd_ps(t1));
  }
  const int le = _mm_movemask_ps(_mm_cmple_ps(Lf, Uf));
  _mm_storeu_ps(L, Lf);
  _mm_storeu_ps(U, Uf);
  return ((le & ord) & lanes) == lanes;
}
#else
template <int kMode>
inline bool color_step(const Color4& c, double X, double Y, double w1, double w2, double M, double margin, bool nearest,
                       int lanes, float* L, float* U) {
  bool ok = true;
  for (int k = 0; k < 4; ++k) {
    const double v = kMode == 1 ? c.a[k] + c.b[k] * X + c.c[k] * Y : c.a[k] + w1 * c.b[k] + w2 * c.c[k];
    double l, u;
    const bool good = narrow_unorm(v - c.e[k] + c.s[k], v + c.e[k] - c.s[k], M, margin, nearest, l, u) && l <= u;
    L[k] = float(l), U[k] = float(u);
    ok = ok && (good || !(lanes & (1 << k)));
  }
  return ok;
}
#endif

}  // namespace RP_KERNEL_NS
}  // namespace

// The fast pass over a block of MUST pixels of a FastSetup::block triangle: fast_apply's values
// (the same expressions, so the same rounding bounds) with the block's budgets (block_budget,
// at most the per-pixel ones) and narrowed conversions (narrow_unorm): a subset of fast_apply's
// history at each pixel. A pixel whose narrowed interval comes out empty goes to fast_apply.
template <int kMode, bool kDepth>
void SceneOracle::RP_KERNEL_NAME(int pi, const PixelBox& b, FastPixel* band, std::int32_t y0, bool count,
                                 std::uint16_t mask) {
  const FastSetup& f = fast_[std::size_t(pi)];
  const PrimSetup& su = setup_[std::size_t(pi)];
  const std::int32_t W = std::int32_t(s_.framebuffer.width);
  const auto each = [&](auto&& fn) {
    for (std::int32_t y = b.y0; y < b.y1; ++y) {
      FastPixel* row = band + std::ptrdiff_t(y - y0) * W;
      for (std::int32_t x = b.x0; x < b.x1; ++x) {
        if (mask && !(mask & (1u << ((y - b.y0) * 4 + (x - b.x0))))) continue;
        // After pending MAY fragments: followed on in a chosen way where it can be.
        if (row[x].single || resolve_pending(row[x], x, y)) fn(x, y, row[x]);
      }
    }
  };
  // The block's columns are at most a tile wide (fast_band); each pixel in full otherwise, or
  // where the budget is not bounded.
  const std::int32_t bw = b.x1 - b.x0;
  FastSetup::BlockBudget bb;
  if (bw > kTile || !f.block_budget(su, b, bb)) {
    each([&](std::int32_t x, std::int32_t y, FastPixel& px) {
      if (count) ++coverage_stats.samples_fast;
      if (!fast_apply(pi, x, y, px)) px.single = false;
    });
    return;
  }
  const bool nearest = p_.unorm == UnormRounding::nearest;
  const double cmargin = p_.attribute_rounds_to_float ? 0x1p-14 : kIntegerMargin;
  const int lanes = f.mask;
  RP_KERNEL_NS::Color4 c4;
  for (int k = 0; k < 4; ++k) {
    c4.a[k] = kMode == 1 ? f.color0[k] : f.persp_color0[k];
    c4.b[k] = kMode == 1 ? f.color_dx[k] : f.persp_d1[k];
    c4.c[k] = kMode == 1 ? f.color_dy[k] : f.persp_d2[k];
    c4.e[k] = bb.ec[std::size_t(k)], c4.s[k] = f.color_slop[k];
  }
  std::uint64_t n = 0, fragments = 0;
  // The planes a + bx X + by Y as (a + bx X) + by Y, the same operations: their column parts
  // once a block, their row parts once a row.
  double colz[kTile], colr[3][kTile];
  for (std::int32_t c = 0; c < bw; ++c) {
    const double X = b.x0 + c;
    if constexpr (kDepth) colz[c] = f.depth0 + f.depth_dx * X;
    if constexpr (kMode == 2)
      for (int k = 0; k < 3; ++k) colr[k][c] = f.bary0[k] + f.bary_dx[k] * X;
  }
  for (std::int32_t y = b.y0; y < b.y1; ++y) {
    FastPixel* row = band + std::ptrdiff_t(y - y0) * W;
    const double Y = y;
    [[maybe_unused]] const double rowz = f.depth_dy * Y;
    [[maybe_unused]] const double rowr[3] = {f.bary_dy[0] * Y, f.bary_dy[1] * Y, f.bary_dy[2] * Y};
    // The perspective weights of the whole row first (independent divisions, one loop the
    // compiler may vectorize; each lane persp_weights' operations in its order).
    [[maybe_unused]] double w1s[kTile], w2s[kTile];
    if constexpr (kMode == 2) {
      for (std::int32_t c = 0; c < bw; ++c) {
        const double r1 = colr[1][c] + rowr[1], r2 = colr[2][c] + rowr[2];
        const double n0 = (colr[0][c] + rowr[0]) * f.inv_w[0];
        const double n1 = r1 * f.inv_w[1], n2 = r2 * f.inv_w[2];
        const double inv = 1 / (n0 + n1 + n2);
        w1s[c] = n1 * inv, w2s[c] = n2 * inv;
      }
    }
    // The depth ends of the whole row likewise (depth_row).
    [[maybe_unused]] float zls[kTile], zhs[kTile];
    [[maybe_unused]] bool zok[kTile];
    if constexpr (kDepth)
      RP_KERNEL_NS::depth_row(colz, rowz, bw, bb.ez, f.depth_slop, f.depth_unorm_max, kIntegerMargin, nearest, zls, zhs,
                              zok);
    // The row's pixels, the depth op a constant of each copy (the orderings; the others share
    // one copy testing the op itself).
    const auto columns = [&]<scene::CompareOp kOp, bool kConstOp>() __attribute__((always_inline)) {
      for (std::int32_t x = b.x0; x < b.x1; ++x) {
        if (mask && !(mask & (1u << ((y - b.y0) * 4 + (x - b.x0))))) continue;
        FastPixel& px = row[x];
        // After pending MAY fragments: followed on in a chosen way where it can be.
        if (!px.single && !resolve_pending(px, x, y)) continue;
        ++n;
        const double X = x;
        [[maybe_unused]] const std::int32_t c = x - b.x0;
        float zl = 0, zh = 0;
        if constexpr (kDepth) {
          zl = zls[c], zh = zhs[c];
          if (!zok[c]) {
            if (!fast_apply(pi, x, y, px)) px.single = false;
            continue;
          }
          bool pass = true, fail = false;
          compare_ends(kConstOp ? kOp : f.depth_op, zl, zh, px.zlo, px.zhi, pass, fail);
          if (pass && fail) {
            px.single = false;  // undecided
            continue;
          }
          if (!pass) {
            ++fragments;
            continue;  // fails: the pixel keeps its state
          }
        }
        double w1 = 0, w2 = 0;
        if constexpr (kMode == 2) w1 = w1s[c], w2 = w2s[c];
        float L[4], U[4];
        if (!RP_KERNEL_NS::color_step<kMode>(c4, X, Y, w1, w2, 255, cmargin, nearest, lanes, L, U)) {
          if (!fast_apply(pi, x, y, px)) px.single = false;
          continue;
        }
        ++fragments;
        if (kDepth && f.depth_write) px.zlo = zl, px.zhi = zh;  // integers below 2^25: exact
        if (lanes == 15) {
          std::memcpy(px.clo.data(), L, 4 * sizeof(float));
          std::memcpy(px.chi.data(), U, 4 * sizeof(float));
        } else {
          for (int k = 0; k < 4; ++k)
            if (lanes & (1 << k)) px.clo[std::size_t(k)] = L[k], px.chi[std::size_t(k)] = U[k];
        }
      }
    };
    using scene::CompareOp;
    if (!kDepth)
      columns.template operator()<CompareOp::always, false>();
    else if (f.depth_op == CompareOp::less)
      columns.template operator()<CompareOp::less, true>();
    else if (f.depth_op == CompareOp::less_or_equal)
      columns.template operator()<CompareOp::less_or_equal, true>();
    else
      columns.template operator()<CompareOp::always, false>();
  }
  if (count) coverage_stats.samples_fast += n;
  envelope_stats.fast_fragments += fragments;
}
