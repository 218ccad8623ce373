// The judge's loop for the common formats (judge_pixels.hpp, judge_row_rgba8): rgba8 colour,
// UNORM depth or none, no stencil plane. A followed pixel inside its fast-pass history, and a
// pixel out of every primitive's reach holding the clear value, is counted here on the stored
// integers (exact in float) with its class, width bucket and tightness (a pixel whose history is
// the clear one is not covered), in runs kept in registers; the first other pixel ends a run and
// goes to PixelJudge::judge, the verdict rule.
#include <algorithm>
#include <bit>
#include <cstring>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "oracles/judge_pixels.hpp"

namespace rasterproof::oracles {

namespace {

// The width buckets of the integer widths 0..255 (width_bucket_of) as increments of nine 7-bit
// counters packed in one word (bucket b at bit 7b): the loop counts its buckets without a branch
// a pixel, and unpacks at most every kPackedRun pixels (no counter overflows).
constexpr int kPackedBits = 7;
constexpr std::uint32_t kPackedRun = (1u << kPackedBits) - 1;
constexpr std::array<std::uint64_t, 256> kBucketInc = [] {
  std::array<std::uint64_t, 256> t{};
  for (int w = 0; w < 256; ++w)
    t[std::size_t(w)] = std::uint64_t(1) << (kPackedBits * (w >= 255 ? 8 : width_bucket_finite(w)));
  return t;
}();
static_assert(9 * kPackedBits <= 64);

// The fast history check (fast_inside_state) on the stored integers: rgba8 colour `c`, UNORM
// depth `z` or none; `width`: the widest channel's width in LSB (the history's ends are integers
// in 0..255).
bool fast_inside_u8(const FastPixel& f, const std::uint8_t* c, const std::uint32_t* z, int& width) {
  bool in;
  float w;
#if defined(__SSE2__)
  std::int32_t bytes;
  std::memcpy(&bytes, c, 4);
  const __m128i zero = _mm_setzero_si128();
  const __m128 t = _mm_cvtepi32_ps(_mm_unpacklo_epi16(_mm_unpacklo_epi8(_mm_cvtsi32_si128(bytes), zero), zero));
  const __m128 lo = _mm_loadu_ps(f.clo.data()), hi = _mm_loadu_ps(f.chi.data());
  in = _mm_movemask_ps(_mm_and_ps(_mm_cmple_ps(lo, t), _mm_cmple_ps(t, hi))) == 15;
  __m128 d = _mm_sub_ps(hi, lo);
  d = _mm_max_ps(d, _mm_shuffle_ps(d, d, _MM_SHUFFLE(1, 0, 3, 2)));
  d = _mm_max_ps(d, _mm_shuffle_ps(d, d, _MM_SHUFFLE(2, 3, 0, 1)));
  w = _mm_cvtss_f32(d);
#else
  in = true;
  w = 0;
  for (int k = 0; k < 4; ++k) {
    const float v = float(c[k]);
    in &= f.clo[std::size_t(k)] <= v && v <= f.chi[std::size_t(k)];
    w = std::max(w, f.chi[std::size_t(k)] - f.clo[std::size_t(k)]);
  }
#endif
  if (z) in &= f.zlo <= float(*z) && float(*z) <= f.zhi;  // d16 / d24: exact in float
  width = in ? int(w) : 0;                                // inside: 0 <= w <= 255
  return in;
}

// One row of the target (and of the reference, if any) with its band row.
class Rgba8Row {
 public:
  Rgba8Row(PixelJudge& pj, std::uint32_t y, const FastPixel* row, const ClearValue& clear)
      : pj_(pj), v_(pj.verdict()), y_(y), row_(row), clear_(clear) {
    const image::Framebuffer& t = pj.target();
    const std::size_t i0 = t.index(0, y);
    tc_ = t.color8.data() + i0 * 4;
    tz_ = has_depth(t) ? t.depth.data() + i0 : nullptr;
    if (const image::Framebuffer* r = pj.reference()) {
      rc_ = r->color8.data() + i0 * 4;
      tz_ref_ = t.depth.empty() ? nullptr : t.depth.data() + i0;  // the planes same_planes compares
      rz_ = tz_ref_ ? r->depth.data() + i0 : nullptr;
    }
    cls_ = v_.classes.data() + i0;
  }

  // Followed pixels from x to `end` (at most kPackedRun); true when a pixel ended the run. The
  // loop works on local copies (the class array it writes may alias members).
  template <bool kZ, bool kRef, bool kRefZ>
  bool run(std::uint32_t end) {
    const std::uint32_t x_start = x, x_end = std::min(end, x + kPackedRun);
    const FastPixel* row = row_;
    const std::uint8_t* tc = tc_;
    const std::uint32_t* tz = tz_;
    const Marker m = marker();
    // A pixel whose history is the clear one holds a value inside it: with a clear point, that
    // value, so only the pixels holding it are compared with the clear history.
    const FastPixel& ch = pj_.clear_history();
    const bool any_value = !clear_.point;
    const std::uint32_t clear_rgba = clear_.rgba;
    std::uint64_t n_exact = 0, packed = 0, n_clear = 0, n_instance = 0;
    bool other = false;
    std::uint32_t xx = x_start;
    for (; xx < x_end; ++xx) {
      const FastPixel& fp = row[xx];
      int width;
      if (!fp.single || !fast_inside_u8(fp, tc + std::size_t(xx) * 4, kZ ? tz + xx : nullptr, width)) {
        other = true;
        break;
      }
      n_exact += m.mark<kRef, kRefZ>(xx);
      if (fp.instance) {  // an instance's codes: no width recorded (Verdict::unmeasured)
        ++n_instance;
        continue;
      }
      packed += kBucketInc[std::size_t(width)];
      std::uint32_t rgba;
      std::memcpy(&rgba, tc + std::size_t(xx) * 4, 4);
      if (any_value || rgba == clear_rgba) n_clear += same_history(fp, ch);
    }
    x = xx;
    const std::uint64_t n_fast = x - x_start;
    count_widths(packed, n_fast - n_instance, n_clear);
    v_.unmeasured += n_instance;
    v_.fast_pixels += n_fast;
    v_.exact += n_exact;
    v_.permitted += n_fast - n_exact;
    return other;
  }

  // Pixels [x, end) out of every primitive's reach against the clear value (a pixel not equal to
  // it: in full, where evaluate() finds the clear state alone).
  template <bool kZ, bool kRef, bool kRefZ>
  void clear_run(std::uint32_t end) {
    const Marker m = marker();
    std::uint64_t n = 0, n_exact = 0;
#if defined(__SSE2__)
    // Four pixels at a time while all four hold the clear value (the same tests).
    const __m128i crgba = _mm_set1_epi32(std::int32_t(clear_.rgba)), cz = _mm_set1_epi32(std::int32_t(clear_.z));
    while (x + 4 <= end) {
      const __m128i t = _mm_loadu_si128(reinterpret_cast<const __m128i*>(tc_ + std::size_t(x) * 4));
      __m128i in = _mm_cmpeq_epi32(t, crgba);
      if constexpr (kZ)
        in = _mm_and_si128(in, _mm_cmpeq_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(tz_ + x)), cz));
      if (_mm_movemask_epi8(in) != 0xffff) break;
      for (std::uint32_t k = 0; k < 4; ++k) n_exact += m.mark<kRef, kRefZ>(x + k);
      n += 4;
      x += 4;
    }
#endif
    for (; x < end; ++x) {
      std::uint32_t t;
      std::memcpy(&t, tc_ + std::size_t(x) * 4, 4);
      bool in = t == clear_.rgba;
      if constexpr (kZ) in &= tz_[x] == clear_.z;
      if (!in) {
        pj_.judge(x, y_, not_followed(), false);
        continue;
      }
      ++n;
      n_exact += m.mark<kRef, kRefZ>(x);
    }
    v_.width_histogram[0] += n;  // a point: width 0
    v_.fast_pixels += n;
    v_.exact += n_exact;
    v_.permitted += n - n_exact;
  }

  std::uint32_t x = 0;  // the next pixel

 private:
  // Pixel x's class, exact where the target's planes equal the reference's (same_planes); true
  // if so. (No stencil plane here: judge() sends targets with one to the generic row.)
  struct Marker {
    PixelClass* cls;
    const std::uint8_t *tc, *rc;
    const std::uint32_t *tz, *rz;
    template <bool kRef, bool kRefZ>
    [[gnu::always_inline]] bool mark(std::uint32_t at) const {
      bool same = false;
      if constexpr (kRef)
        same = same_planes(tc + std::size_t(at) * 4, rc + std::size_t(at) * 4, 4, kRefZ ? tz + at : nullptr,
                           kRefZ ? rz + at : nullptr, nullptr, nullptr);
      cls[at] = same ? PixelClass::exact : PixelClass::permitted;
      return same;
    }
  };
  Marker marker() const { return {cls_, tc_, rc_, tz_ref_, rz_}; }
  // A run's width buckets (packed counters) into the verdict, with its covered and tight pixels:
  // all `n` less the `n_clear` whose history is the clear one (each in the clear's bucket).
  void count_widths(std::uint64_t packed, std::uint64_t n, std::uint64_t n_clear) {
    std::uint64_t tight = 0;
    for (std::size_t b = 0; b < 9; ++b) {
      const std::uint64_t k = (packed >> (kPackedBits * b)) & kPackedRun;
      v_.width_histogram[b] += k;
      tight += int(b) <= pj_.tight_bucket() ? k : 0;
    }
    v_.covered += n - n_clear;
    v_.tight += tight - (pj_.clear_tight() ? n_clear : 0);
  }
  static const FastPixel& not_followed() {
    static const FastPixel f = [] {
      FastPixel p;
      p.single = false;
      return p;
    }();
    return f;
  }

  PixelJudge& pj_;
  Verdict& v_;
  const std::uint32_t y_;
  const FastPixel* row_;
  const ClearValue& clear_;
  const std::uint8_t* tc_ = nullptr;
  const std::uint32_t* tz_ = nullptr;
  const std::uint8_t* rc_ = nullptr;       // the reference's colour row
  const std::uint32_t* tz_ref_ = nullptr;  // the target's depth row where compared
  const std::uint32_t* rz_ = nullptr;      // the reference's depth row
  PixelClass* cls_ = nullptr;
};

// The row's loops, one copy for each combination of the optional planes (no test a pixel).
template <bool kZ, bool kRef, bool kRefZ>
void judge_row_planes(PixelJudge& pj, Rgba8Row& r, std::uint32_t y, const FastPixel* row, const ClearValue& clear,
                      const SceneOracle::RowSpan* reach) {
  const std::uint32_t width = pj.verdict().width;
  std::uint32_t span_end = width;
  if (clear.point) {
    const std::uint32_t s0 = reach->x0 < reach->x1 ? std::uint32_t(reach->x0) : width;
    span_end = reach->x0 < reach->x1 ? std::uint32_t(reach->x1) : width;
    r.clear_run<kZ, kRef, kRefZ>(s0);
  }
  while (r.x < span_end)
    if (r.run<kZ, kRef, kRefZ>(span_end)) pj.judge(r.x, y, row[r.x], false), ++r.x;
  if (clear.point) r.clear_run<kZ, kRef, kRefZ>(width);
}

}  // namespace

ClearValue clear_value(const FastPixel& clear, bool depth_u) {
  ClearValue c;
  c.point = std::endian::native == std::endian::little;
  for (int k = 0; k < 4 && c.point; ++k) {
    const float lo = clear.clo[std::size_t(k)], hi = clear.chi[std::size_t(k)];
    c.point = lo == hi && lo >= 0 && lo <= 255 && lo == float(int(lo));
    if (c.point) c.rgba |= std::uint32_t(lo) << (8 * k);  // little-endian bytes r, g, b, a
  }
  if (c.point && depth_u) {
    c.point = clear.zlo == clear.zhi && clear.zlo >= 0 && clear.zlo == float(std::uint32_t(clear.zlo));
    c.z = std::uint32_t(clear.zlo);
  }
  return c;
}

void judge_row_rgba8(PixelJudge& pj, std::uint32_t y, const FastPixel* row, const ClearValue& clear,
                     const SceneOracle::RowSpan* reach) {
  Rgba8Row r(pj, y, row, clear);
  const image::Framebuffer* ref = pj.reference();
  const bool z = has_depth(pj.target()), rz = ref && !pj.target().depth.empty();
  if (z) {
    if (!ref)
      judge_row_planes<true, false, false>(pj, r, y, row, clear, reach);
    else if (rz)
      judge_row_planes<true, true, true>(pj, r, y, row, clear, reach);
    else
      judge_row_planes<true, true, false>(pj, r, y, row, clear, reach);
  } else {
    if (!ref)
      judge_row_planes<false, false, false>(pj, r, y, row, clear, reach);
    else if (rz)
      judge_row_planes<false, true, true>(pj, r, y, row, clear, reach);
    else
      judge_row_planes<false, true, false>(pj, r, y, row, clear, reach);
  }
}

}  // namespace rasterproof::oracles
