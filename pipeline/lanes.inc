// The lane operations of the pipeline's kernels (pipeline/lanes.hpp), included once for each
// form inside its namespace: RP_LANES_AVX2 1 (inside a target("avx2") region) gives kW = 4
// lanes in __m256d, 0 the baseline's kW = 2 in __m128d (SSE2). D holds kW doubles (a mask: all
// bits set or clear per lane); a __m128i holds kW 32-bit integers and a __m128 kW floats (the
// low ones for kW = 2). Each operation is its IEEE operation lane by lane; the comments give the
// scalar expression an operation equals where the order of operands matters (NaN, signed zero).
#if RP_LANES_AVX2
constexpr int kW = 4;
using D = __m256d;
inline D set1(double v) { return _mm256_set1_pd(v); }
inline D iota() { return _mm256_setr_pd(0, 1, 2, 3); }
inline D add(D a, D b) { return _mm256_add_pd(a, b); }
inline D sub(D a, D b) { return _mm256_sub_pd(a, b); }
inline D mul(D a, D b) { return _mm256_mul_pd(a, b); }
inline D div(D a, D b) { return _mm256_div_pd(a, b); }
inline D sqrt(D a) { return _mm256_sqrt_pd(a); }
inline D vmin(D a, D b) { return _mm256_min_pd(a, b); }  // a < b ? a : b
inline D vmax(D a, D b) { return _mm256_max_pd(a, b); }  // a > b ? a : b
inline D less(D a, D b) { return _mm256_cmp_pd(a, b, _CMP_LT_OQ); }
inline D less_equal(D a, D b) { return _mm256_cmp_pd(a, b, _CMP_LE_OQ); }
inline D equal(D a, D b) { return _mm256_cmp_pd(a, b, _CMP_EQ_OQ); }
inline D not_equal(D a, D b) { return _mm256_cmp_pd(a, b, _CMP_NEQ_UQ); }  // true for NaN
inline D ordered(D a) { return _mm256_cmp_pd(a, a, _CMP_ORD_Q); }          // not NaN
inline D mask_and(D a, D b) { return _mm256_and_pd(a, b); }
inline D mask_or(D a, D b) { return _mm256_or_pd(a, b); }
inline D mask_andnot(D a, D b) { return _mm256_andnot_pd(a, b); }  // !a && b
inline int lanes_of(D m) { return _mm256_movemask_pd(m); }         // bit j: lane j
inline D select(D m, D a, D b) { return _mm256_blendv_pd(b, a, m); }
inline D load(const double* p) { return _mm256_loadu_pd(p); }
inline void store(double* p, D v) { _mm256_storeu_pd(p, v); }
inline __m128i truncate(D v) { return _mm256_cvttpd_epi32(v); }
inline __m128 to_float(D v) { return _mm256_cvtpd_ps(v); }
inline D through_float(D v) { return _mm256_cvtps_pd(_mm256_cvtpd_ps(v)); }
inline D from_int(__m128i v) { return _mm256_cvtepi32_pd(v); }
inline __m128i load_u32(const void* p) { return _mm_loadu_si128(static_cast<const __m128i*>(p)); }
inline void store_u32(void* p, __m128i v) { _mm_storeu_si128(static_cast<__m128i*>(p), v); }
inline void store_floats(float* p, __m128 v) { _mm_storeu_ps(p, v); }
inline int any_lane(__m128i m) { return _mm_movemask_ps(_mm_castsi128_ps(m)); }
inline bool all_bits(__m128i m) { return _mm_movemask_epi8(m) == 0xffff; }  // every bit of the kW integers
#else
constexpr int kW = 2;
using D = __m128d;
inline D set1(double v) { return _mm_set1_pd(v); }
inline D iota() { return _mm_setr_pd(0, 1); }
inline D add(D a, D b) { return _mm_add_pd(a, b); }
inline D sub(D a, D b) { return _mm_sub_pd(a, b); }
inline D mul(D a, D b) { return _mm_mul_pd(a, b); }
inline D div(D a, D b) { return _mm_div_pd(a, b); }
inline D sqrt(D a) { return _mm_sqrt_pd(a); }
inline D vmin(D a, D b) { return _mm_min_pd(a, b); }
inline D vmax(D a, D b) { return _mm_max_pd(a, b); }
inline D less(D a, D b) { return _mm_cmplt_pd(a, b); }
inline D less_equal(D a, D b) { return _mm_cmple_pd(a, b); }
inline D equal(D a, D b) { return _mm_cmpeq_pd(a, b); }
inline D not_equal(D a, D b) { return _mm_cmpneq_pd(a, b); }
inline D ordered(D a) { return _mm_cmpord_pd(a, a); }
inline D mask_and(D a, D b) { return _mm_and_pd(a, b); }
inline D mask_or(D a, D b) { return _mm_or_pd(a, b); }
inline D mask_andnot(D a, D b) { return _mm_andnot_pd(a, b); }
inline int lanes_of(D m) { return _mm_movemask_pd(m); }
inline D select(D m, D a, D b) { return _mm_or_pd(_mm_and_pd(m, a), _mm_andnot_pd(m, b)); }
inline D load(const double* p) { return _mm_loadu_pd(p); }
inline void store(double* p, D v) { _mm_storeu_pd(p, v); }
inline __m128i truncate(D v) { return _mm_cvttpd_epi32(v); }
inline __m128 to_float(D v) { return _mm_cvtpd_ps(v); }
inline D through_float(D v) { return _mm_cvtps_pd(_mm_cvtpd_ps(v)); }
inline D from_int(__m128i v) { return _mm_cvtepi32_pd(v); }
inline __m128i load_u32(const void* p) { return _mm_loadl_epi64(static_cast<const __m128i*>(p)); }
inline void store_u32(void* p, __m128i v) { _mm_storel_epi64(static_cast<__m128i*>(p), v); }
inline void store_floats(float* p, __m128 v) { _mm_storel_pi(reinterpret_cast<__m64*>(p), v); }
inline int any_lane(__m128i m) { return _mm_movemask_ps(_mm_castsi128_ps(m)) & 0x3; }
inline bool all_bits(__m128i m) { return (_mm_movemask_epi8(m) & 0xff) == 0xff; }
#endif

inline __m128i select_i(__m128i m, __m128i a, __m128i b) {
  return _mm_or_si128(_mm_and_si128(m, a), _mm_andnot_si128(m, b));
}
inline D all_lanes() { return equal(set1(0), set1(0)); }
// to_unorm's clamp: max(v, 0) maps NaN to 0, then min(., 1).
inline D clamp01(D v) { return vmin(vmax(v, set1(0)), set1(1)); }
// std::clamp(v, lo, hi): v < lo ? lo : (hi < v ? hi : v).
inline D clamp_range(D v, D lo, D hi) { return select(less(v, lo), lo, select(less(hi, v), hi, v)); }
// std::max(a, b) = a < b ? b : a and std::min(a, b) = b < a ? b : a.
inline D std_max(D a, D b) { return vmax(b, a); }
inline D std_min(D a, D b) { return vmin(b, a); }
// floor(clamp01(v) * scale + round) as 32-bit integers (to_unorm).
inline __m128i unorm(D v, D scale, D round) { return truncate(add(mul(clamp01(v), scale), round)); }
