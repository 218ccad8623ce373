#include "oracles/judge.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#include <sstream>

namespace rasterproof::oracles {

namespace {

constexpr int kMaxRelaxCandidates = 24;  // primitives tried one by one when explaining a pixel
// Explaining a pixel that a MUST fragment covers, a primitive is blamed for unexpected coverage
// only where it may cover a pixel within this many pixels (a rasterizer's coverage errors move
// edges by less than a pixel). Farther away, a primitive "covering" explains a value only by
// its extrapolated colour or depth matching by chance, and a shading error of the covering
// fragment is the likelier cause. Pixels: an explanation heuristic, not a tolerance (no verdict
// depends on it).
constexpr std::int32_t kBlameReachPx = 1;

// v within [lo, hi]; a NaN only within an unbounded interval (the envelope's "anything").
bool value_inside(double lo, double hi, double v) {
  if (std::isnan(v)) return std::isinf(lo) && std::isinf(hi);
  return lo <= v && v <= hi;
}


bool color_inside(const PixelState& e, const image::Framebuffer& fb, std::size_t i, int c) {
  return value_inside(e.color[c].lo, e.color[c].hi, image::stored_color(fb, i, c));
}


bool has_depth(const image::Framebuffer& fb) { return fb.depth_format != scene::DepthFormat::none && !fb.depth.empty(); }

bool depth_inside(const PixelState& e, const image::Framebuffer& fb, std::size_t i) {
  return !has_depth(fb) || value_inside(e.depth.lo, e.depth.hi, image::stored_depth(fb, i));
}

bool stencil_inside(const std::bitset<256>& set, const image::Framebuffer& fb, std::size_t i) {
  return !fb.has_stencil || fb.stencil.empty() || set.test(fb.stencil[i]);
}
bool stencil_inside(const PixelState& e, const image::Framebuffer& fb, std::size_t i) {
  return stencil_inside(e.stencil, fb, i);
}

bool color_inside_all(const PixelState& e, const image::Framebuffer& fb, std::size_t i) {
  for (int c = 0; c < 4; ++c)
    if (!color_inside(e, fb, i, c)) return false;
  return true;
}

// Is the target's pixel i inside a fast-pass history (envelope.hpp: stored units as floats)?
// The same tests as a PixelState's, without building one (the clear stencil set stays shared).
bool fast_inside_state(const FastPixel& f, const std::bitset<256>& stencil, const image::Framebuffer& fb,
                       std::size_t i) {
  for (int c = 0; c < 4; ++c)
    if (!value_inside(f.clo[std::size_t(c)], f.chi[std::size_t(c)], image::stored_color(fb, i, c))) return false;
  if (has_depth(fb) && !value_inside(f.zlo, f.zhi, image::stored_depth(fb, i))) return false;
  return stencil_inside(stencil, fb, i);
}

std::string fmt(double v) {
  std::ostringstream o;
  o.precision(9);
  o << v;
  return o.str();
}

std::string broken_bound(const PixelState& e, const image::Framebuffer& fb, std::size_t i) {
  for (int c = 0; c < 4; ++c) {
    if (color_inside(e, fb, i, c)) continue;
    const double v = image::stored_color(fb, i, c);
    return std::string("colour channel ") + "rgba"[c] + ": " + fmt(v) + " not in [" + fmt(e.color[c].lo) +
           ", " + fmt(e.color[c].hi) + "]";
  }
  if (!depth_inside(e, fb, i))
    return "depth: " + fmt(image::stored_depth(fb, i)) + " not in [" + fmt(e.depth.lo) + ", " + fmt(e.depth.hi) + "]";
  if (!stencil_inside(e, fb, i)) {
    std::string s = "stencil: " + std::to_string(fb.stencil[i]) + " not in {";
    int n = 0;
    for (unsigned v = 0; v < 256 && n < 8; ++v)
      if (e.stencil.test(v)) {
        if (n++) s += ",";
        s += std::to_string(v);
      }
    return s + (e.stencil.count() > 8 ? ",...}" : "}");
  }
  return "";
}

// Upper ends of the width buckets 0..7 (LSB); wider: bucket 8 (judge.hpp).
constexpr double kWidthEdges[] = {0, 1, 2, 4, 8, 16, 64, 254};

constexpr int width_bucket_finite(double w) {
  for (int b = 0; b < 8; ++b)
    if (w <= kWidthEdges[b]) return b;
  return 8;
}

int width_bucket_of(double w) {
  if (!std::isfinite(w) || w >= 255) return 8;
  return width_bucket_finite(w);
}

// The width buckets of the integer widths 0..255 (width_bucket_of) as increments of nine 7-bit
// counters packed in one word (bucket b at bit 7b): the judge's rgba8 loop counts its buckets
// without a branch a pixel, and unpacks at most every kPackedRun pixels (no counter overflows).
constexpr int kPackedBits = 7;
constexpr std::uint32_t kPackedRun = (1u << kPackedBits) - 1;
constexpr std::array<std::uint64_t, 256> kBucketInc = [] {
  std::array<std::uint64_t, 256> t{};
  for (int w = 0; w < 256; ++w) t[std::size_t(w)] = std::uint64_t(1) << (kPackedBits * (w >= 255 ? 8 : width_bucket_finite(w)));
  return t;
}();
static_assert(9 * kPackedBits <= 64);

// The fast history check (fast_inside_state) for rgba8 colour with UNORM depth or none and no
// stencil plane, on the stored integers (exact in float); `width`: the widest channel's width
// in LSB (the history's ends are integers in 0..255).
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
  width = in ? int(w) : 0;  // inside: 0 <= w <= 255
  return in;
}

int width_bucket(const std::array<Iv, 4>& color, bool unorm8) {
  double w = 0;
  for (const Iv& c : color) w = std::max(w, unorm8 ? c.width() : c.width() * 255);
  return width_bucket_of(w);
}

}  // namespace

std::string_view reason_name(Reason r) {
  static constexpr std::string_view kNames[] = {
#define RP_X(n) #n,
      RP_REASONS(RP_X)
#undef RP_X
  };
  return kNames[static_cast<std::size_t>(r)];
}

bool inside(const PixelEnvelope& e, const image::Framebuffer& fb, std::uint32_t x, std::uint32_t y,
            bool judge_stencil) {
  const std::size_t i = fb.index(x, y);
  for (const PixelState& st : e.states)
    if (color_inside_all(st, fb, i) && depth_inside(st, fb, i) &&
        (!judge_stencil || stencil_inside(st, fb, i)))
      return true;
  return false;
}

namespace {
PixelState hull_state(const PixelEnvelope& e) { return {e.color, e.depth, e.stencil}; }
// The state nearest to the target (fewest planes off): the one a violation is reported against.
PixelState nearest_state(const PixelEnvelope& e, const image::Framebuffer& fb, std::size_t i) {
  int best = 99;
  PixelState r = hull_state(e);
  for (const PixelState& st : e.states) {
    int bad = 0;
    for (int c = 0; c < 4; ++c) bad += !color_inside(st, fb, i, c);
    bad += 2 * !depth_inside(st, fb, i) + 2 * !stencil_inside(st, fb, i);
    if (bad < best) best = bad, r = st;
  }
  return r;
}
}  // namespace

namespace {

Violation explain(SceneOracle& o, const image::Framebuffer& fb, std::int32_t x, std::int32_t y,
                  const PixelEnvelope& full) {
  Violation v;
  v.x = x, v.y = y;
  const std::size_t i = fb.index(std::uint32_t(x), std::uint32_t(y));
  const PixelState env = nearest_state(full, fb, i);
  v.bound = broken_bound(env, fb, i);
  const auto& prims = o.prims();
  const auto set_prim = [&](int pi) {
    if (pi < 0) return;
    v.draw = prims[std::size_t(pi)].draw;
    v.primitive = prims[std::size_t(pi)].prim;
  };
  const bool color_ok = color_inside_all(env, fb, i), depth_ok = depth_inside(env, fb, i);
  std::vector<PixelFragment> frags;
  o.fragments(x, y, Relax{}, frags);
  const auto last_with = [&](auto pred) {
    for (auto it = frags.rbegin(); it != frags.rend(); ++it)
      if (pred(o.scene().draws[std::size_t(prims[std::size_t(it->prim)].draw)])) return it->prim;
    return frags.empty() ? -1 : frags.back().prim;
  };
  if (color_ok && depth_ok) {
    v.reason = Reason::stencil_value;
    set_prim(last_with([](const scene::Draw& d) { return d.state.stencil.has_value(); }));
    return v;
  }
  const auto fits = [&](const Relax& r) {
    const PixelEnvelope e = o.evaluate(x, y, r);
    return inside(e, fb, std::uint32_t(x), std::uint32_t(y));
  };
  // Candidates: every primitive binned at this pixel, split by their verdict here.
  std::vector<int> must_not, must;
  {
    std::vector<PixelFragment> all;
    Relax everything;
    everything.all_coverage_may = true;
    o.fragments(x, y, everything, all);
    for (const auto& f : all) {
      bool present = false;
      Cover c = Cover::must_not;
      for (const auto& g : frags)
        if (g.prim == f.prim) present = true, c = g.cover;
      if (!present) must_not.push_back(f.prim);
      else if (c == Cover::must) must.push_back(f.prim);
    }
  }
  // The must-not primitives that may be blamed (kBlameReachPx).
  const bool covered = std::any_of(frags.begin(), frags.end(), [](const PixelFragment& f) { return f.cover == Cover::must; });
  std::vector<int> blamable;
  for (int pi : must_not) {
    bool near = !covered;
    for (std::int32_t dy = -kBlameReachPx; dy <= kBlameReachPx && !near; ++dy)
      for (std::int32_t dx = -kBlameReachPx; dx <= kBlameReachPx && !near; ++dx) {
        CoverageStats scratch;
        near = (dx != 0 || dy != 0) &&
               classify(prims[std::size_t(pi)], x + dx, y + dy, o.profile(), scratch).cover != Cover::must_not;
      }
    if (near) blamable.push_back(pi);
  }
  const auto try_each = [&](const std::vector<int>& list, Reason reason) {
    int tried = 0;
    for (auto it = list.rbegin(); it != list.rend() && tried < kMaxRelaxCandidates; ++it, ++tried) {
      Relax r;
      r.coverage_may_prim = *it;
      if (fits(r)) {
        v.reason = reason;
        set_prim(*it);
        return true;
      }
    }
    return false;
  };
  // 1. A primitive that must not cover the sample explains the value: unexpected coverage; or
  //    both primitives of a shared edge covered it (the exactly-once rule broken).
  if (try_each(blamable, Reason::unexpected_coverage)) return v;
  int paired = -1, paired_first = -1;
  for (const auto& f : frags)
    if (f.pair >= 0) (f.role == 1 ? paired : paired_first) = f.prim;
  if (paired >= 0) {
    Relax both;
    both.pairs = 1;
    if (fits(both)) {
      v.reason = Reason::unexpected_coverage;
      set_prim(paired);
      return v;
    }
    Relax neither;
    neither.pairs = 2;
    if (fits(neither)) {
      v.reason = Reason::missing_coverage;
      set_prim(paired_first);
      return v;
    }
  }
  // 2. Depth tests left free explain it, and the colour is that of a fragment present here:
  //    that fragment won (or lost) the depth test wrongly.
  const auto matching_fragment = [&]() {
    for (auto it = frags.rbegin(); it != frags.rend(); ++it) {
      const auto c = o.fragment_color(it->prim, x, y);
      bool match = true;
      for (int k = 0; k < 4 && match; ++k) {
        const double t = fb.color_format == scene::ColorFormat::rgba8
                             ? fb.color8[i * 4 + std::size_t(k)] / 255.0
                             : double(fb.color32f[i * 4 + std::size_t(k)]);
        match = widen(c[k], 1.0 / 255).contains(t) || (c[k].hi >= 1 && t >= 1) || (c[k].lo <= 0 && t <= 0);
      }
      if (match) return it->prim;
    }
    return -1;
  };
  const bool any_depth_test = [&] {
    for (const auto& f : frags) {
      const auto& d = o.scene().draws[std::size_t(prims[std::size_t(f.prim)].draw)];
      if (d.state.depth && d.state.depth->test) return true;
    }
    return false;
  }();
  if (any_depth_test) {
    Relax r;
    r.depth_may = true;
    const int who = matching_fragment();
    if (fits(r) && (who >= 0 || color_ok)) {
      v.reason = color_ok ? Reason::depth_value : Reason::wrong_depth_winner;
      set_prim(who >= 0 ? who : last_with([](const scene::Draw& d) { return d.state.depth && d.state.depth->write; }));
      return v;
    }
  }
  // 3. Alpha tests left free.
  {
    Relax r;
    r.alpha_may = true;
    if (fits(r)) {
      v.reason = Reason::alpha_test;
      set_prim(last_with([](const scene::Draw& d) { return d.state.alpha_test.has_value(); }));
      return v;
    }
  }
  // 4. A primitive that must cover the sample, allowed not to: missing coverage.
  if (try_each(must, Reason::missing_coverage)) return v;
  // Every coverage free (unless only primitives too far to blame could cover more).
  if (must_not.empty() || !blamable.empty()) {
    Relax r;
    r.all_coverage_may = true;
    if (fits(r)) {
      v.reason = must_not.empty() ? Reason::missing_coverage : Reason::unexpected_coverage;
      set_prim(must_not.empty() ? (must.empty() ? -1 : must.back()) : blamable.back());
      return v;
    }
  }
  if (color_ok && !depth_ok) {
    v.reason = Reason::depth_value;
    set_prim(last_with([](const scene::Draw& d) { return d.state.depth && d.state.depth->write; }));
    return v;
  }
  // No primitive may cover this pixel, and letting one cover it explains nothing: the pixel
  // must keep its clear state, so the value is coverage by nothing the scene draws (no draw to
  // blame).
  if (frags.empty()) {
    v.reason = Reason::unexpected_coverage;
    v.bound = "no primitive may cover this pixel; " + v.bound;
    return v;
  }
  const int last = frags.back().prim;
  const bool blends = last >= 0 && o.scene().draws[std::size_t(prims[std::size_t(last)].draw)].state.blend;
  v.reason = blends ? Reason::blend_out_of_bounds : Reason::shading_out_of_bounds;
  set_prim(last);
  return v;
}

}  // namespace

namespace {
JudgeProgress g_progress;
}  // namespace

void set_judge_progress(JudgeProgress f) { g_progress = std::move(f); }

Verdict judge(const scene::Scene& s, const image::Framebuffer& target,
              const image::Framebuffer* reference, const PrecisionProfile& p) {
  Verdict v;
  v.profile = p.name;
  v.width = s.framebuffer.width;
  v.height = s.framebuffer.height;
  SceneOracle o(s, p);
  v.unmodelled_draws = o.unmodelled_draws();
  v.format_bounded_draws = o.format_bounded_draws();
  v.classes.assign(std::size_t(v.width) * v.height, PixelClass::permitted);
  const bool unorm8 = s.framebuffer.color == scene::ColorFormat::rgba8;
  PixelEnvelope e;
  std::vector<FastPixel> band;
  const std::bitset<256>& clear_stencil = o.clear_state().stencil;
  // The common formats' fast check on the stored integers (fast_inside_u8).
  const bool depth_u = has_depth(target) && (target.depth_format == scene::DepthFormat::d16 ||
                                              target.depth_format == scene::DepthFormat::d24);
  const bool plain_u8 = unorm8 && target.color_format == scene::ColorFormat::rgba8 &&
                        target.color8.size() == target.pixels() * 4 && (!has_depth(target) || depth_u) &&
                        !(target.has_stencil && !target.stencil.empty());
  // One pixel in full: `fast_inside`, its value lies inside its followed history; else the
  // envelope is evaluated.
  FastPixel alt[2];
  const auto judge_pixel = [&](std::uint32_t x, std::uint32_t y, const FastPixel& fp, bool fast_inside)
                               __attribute__((noinline)) {
    const std::size_t i = target.index(x, y);
    PixelClass c;
    // A pending MAY fragment (FastPixel::may_prim): the history without it, then the one with
    // it; two (may_next): each of them alone. The width counted is that of the hull of the
    // histories tried (the envelope's states).
    const FastPixel* tried[2] = {&fp, nullptr};
    int n_tried = 1;
    if (!fast_inside && fp.may_prim >= 0) {
      n_tried = 0;
      if (fp.may_next == 0) tried[n_tried++] = &fp;
      for (int which = 0; which < (fp.may_next > 0 ? 2 : 1); ++which)
        if (o.may_alternative(fp, std::int32_t(x), std::int32_t(y), alt[which], which)) tried[n_tried++] = &alt[which];
      // One pending fragment whose alternative cannot be followed: evaluate() decides.
      if (fp.may_next == 0 && n_tried < 2) n_tried = 0;
      for (int h = 0; h < n_tried && !fast_inside; ++h) fast_inside = fast_inside_state(*tried[h], clear_stencil, target, i);
    }
    if (fast_inside) {
      ++v.fast_pixels;
      double w = 0;
      for (int k = 0; k < 4; ++k) {
        const std::size_t kk = std::size_t(k);
        double lo = tried[0]->clo[kk], hi = tried[0]->chi[kk];
        for (int h = 1; h < n_tried; ++h) lo = std::min<double>(lo, tried[h]->clo[kk]), hi = std::max<double>(hi, tried[h]->chi[kk]);
        w = std::max(w, hi - lo);
      }
      ++v.width_histogram[std::size_t(width_bucket_of(unorm8 ? w : w * 255))];
    } else {
      o.evaluate(std::int32_t(x), std::int32_t(y), Relax{}, e);
      ++v.width_histogram[std::size_t(width_bucket(e.color, unorm8))];
    }
    if (!fast_inside && !inside(e, target, x, y)) {
      c = PixelClass::violation;
      ++v.violation;
      Violation vi = explain(o, target, std::int32_t(x), std::int32_t(y), e);
      ++v.by_reason[static_cast<std::size_t>(vi.reason)];
      v.violations.push_back(std::move(vi));
    } else {
      bool same = false;
      if (reference) {
        same = true;
        if (unorm8) {
          for (int k = 0; k < 4; ++k) same &= target.color8[i * 4 + k] == reference->color8[i * 4 + k];
        } else {
          for (int k = 0; k < 4; ++k)
            same &= std::bit_cast<std::uint32_t>(target.color32f[i * 4 + k]) ==
                    std::bit_cast<std::uint32_t>(reference->color32f[i * 4 + k]);
        }
        if (!target.depth.empty()) same &= target.depth[i] == reference->depth[i];
        if (!target.stencil.empty()) same &= target.stencil[i] == reference->stencil[i];
      }
      c = same ? PixelClass::exact : PixelClass::permitted;
      ++(same ? v.exact : v.permitted);
    }
    v.classes[i] = c;
  };
  // Pixels out of every primitive's reach keep the clear state. Where it is one value, the
  // rgba8 loop checks them against it directly (clear_run), not through the band.
  const FastPixel clear_fp = o.clear_history();
  bool clear_point = plain_u8;
  std::uint32_t clear_rgba = 0, clear_z = 0;
  for (int k = 0; k < 4 && clear_point; ++k) {
    const float lo = clear_fp.clo[std::size_t(k)], hi = clear_fp.chi[std::size_t(k)];
    clear_point = lo == hi && lo >= 0 && lo <= 255 && lo == float(int(lo));
    if (clear_point) clear_rgba |= std::uint32_t(lo) << (8 * k);  // little-endian bytes r, g, b, a
  }
  if (clear_point && depth_u) {
    clear_point = clear_fp.zlo == clear_fp.zhi && clear_fp.zlo >= 0 && clear_fp.zlo == float(std::uint32_t(clear_fp.zlo));
    clear_z = std::uint32_t(clear_fp.zlo);
  }
  if (std::endian::native != std::endian::little) clear_point = false;
  FastPixel not_followed;
  not_followed.single = false;
  std::array<SceneOracle::RowSpan, kEnvelopeTile> reach;
  for (std::uint32_t y0 = 0; y0 < v.height; y0 += kEnvelopeTile) {
    if (y0 > 0 && g_progress && !g_progress(y0, v.height)) throw JudgeStopped();
    // The fast pass's single histories for these rows (envelope.hpp): a value inside one is
    // inside the envelope; every other pixel is evaluated in full. With clear_point only the
    // pixels some primitive may reach are in the band.
    if (clear_point) o.fast_band(std::int32_t(y0), band, reach.data());
    else o.fast_band(std::int32_t(y0), band);
    for (std::uint32_t y = y0; y < std::min(v.height, y0 + kEnvelopeTile); ++y) {
      const FastPixel* frow = &band[std::size_t(y - y0) * v.width];
      std::uint32_t x = 0;
      if (plain_u8) {
        // The common case in a tight loop: followed rgba8 pixels inside their histories, their
        // counts kept in registers over a run of at most kPackedRun pixels (the histogram's
        // buckets packed, kBucketInc). The first other pixel ends the run and takes the full path.
        const std::size_t i0 = target.index(0, y);
        const std::uint8_t* tc = target.color8.data() + i0 * 4;
        const std::uint32_t* tz = depth_u ? target.depth.data() + i0 : nullptr;
        const std::uint8_t* rc = reference ? reference->color8.data() + i0 * 4 : nullptr;
        const std::uint32_t* rz = reference && !target.depth.empty() ? reference->depth.data() + i0 : nullptr;
        const std::uint32_t* tz_any = !target.depth.empty() ? target.depth.data() + i0 : nullptr;
        PixelClass* cls = v.classes.data() + i0;
        // Pixel x's class, exact where the target's planes equal the reference's; true if so.
        const auto mark = [&]<bool kRef, bool kRefZ>(std::uint32_t x_at) __attribute__((always_inline)) {
          bool same = false;
          if constexpr (kRef) {
            same = std::memcmp(tc + std::size_t(x_at) * 4, rc + std::size_t(x_at) * 4, 4) == 0;
            if constexpr (kRefZ) same &= tz_any[x_at] == rz[x_at];
          }
          cls[x_at] = same ? PixelClass::exact : PixelClass::permitted;
          return same;
        };
        // f's copy for this row's optional planes: the target's depth, the reference, its depth.
        const auto with_planes = [&](auto&& f, std::uint32_t end) __attribute__((always_inline)) {
          if (tz) {
            return rc ? (rz ? f.template operator()<true, true, true>(end) : f.template operator()<true, true, false>(end))
                      : f.template operator()<true, false, false>(end);
          }
          return rc ? (rz ? f.template operator()<false, true, true>(end) : f.template operator()<false, true, false>(end))
                    : f.template operator()<false, false, false>(end);
        };
        // One copy of the loop for each combination of the optional planes (no test a pixel).
        const auto run = [&]<bool kZ, bool kRef, bool kRefZ>(std::uint32_t end) {
          const std::uint32_t x_start = x, x_end = std::min(end, x + kPackedRun);
          std::uint64_t n_exact = 0, packed = 0;
          bool other = false;
          for (; x < x_end; ++x) {
            const FastPixel& fp = frow[x];
            int width;
            if (!fp.single || !fast_inside_u8(fp, tc + std::size_t(x) * 4, kZ ? tz + x : nullptr, width)) {
              other = true;
              break;
            }
            packed += kBucketInc[std::size_t(width)];
            n_exact += mark.template operator()<kRef, kRefZ>(x);
          }
          for (std::size_t b = 0; b < 9; ++b) v.width_histogram[b] += (packed >> (kPackedBits * b)) & kPackedRun;
          const std::uint64_t n_fast = x - x_start;
          v.fast_pixels += n_fast;
          v.exact += n_exact;
          v.permitted += n_fast - n_exact;
          return other;
        };
        // Pixels [x, end) out of every primitive's reach against the clear value (a pixel not
        // equal to it: in full, where evaluate() finds the clear state alone).
        const auto clear_run = [&]<bool kZ, bool kRef, bool kRefZ>(std::uint32_t end) {
          std::uint64_t n = 0, n_exact = 0;
#if defined(__SSE2__)
          // Four pixels at a time while all four hold the clear value (the same tests).
          const __m128i crgba = _mm_set1_epi32(std::int32_t(clear_rgba)), cz = _mm_set1_epi32(std::int32_t(clear_z));
          while (x + 4 <= end) {
            const __m128i t = _mm_loadu_si128(reinterpret_cast<const __m128i*>(tc + std::size_t(x) * 4));
            __m128i in = _mm_cmpeq_epi32(t, crgba);
            if constexpr (kZ) in = _mm_and_si128(in, _mm_cmpeq_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(tz + x)), cz));
            if (_mm_movemask_epi8(in) != 0xffff) break;
            int same = 0;
            if constexpr (kRef) {
              __m128i eq = _mm_cmpeq_epi32(t, _mm_loadu_si128(reinterpret_cast<const __m128i*>(rc + std::size_t(x) * 4)));
              if constexpr (kRefZ)
                eq = _mm_and_si128(eq, _mm_cmpeq_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(tz_any + x)),
                                                       _mm_loadu_si128(reinterpret_cast<const __m128i*>(rz + x))));
              same = _mm_movemask_ps(_mm_castsi128_ps(eq));
            }
            for (int k = 0; k < 4; ++k) cls[x + std::uint32_t(k)] = (same >> k) & 1 ? PixelClass::exact : PixelClass::permitted;
            n += 4;
            n_exact += std::uint64_t(std::popcount(unsigned(same)));
            x += 4;
          }
#endif
          for (; x < end; ++x) {
            std::uint32_t t;
            std::memcpy(&t, tc + std::size_t(x) * 4, 4);
            bool in = t == clear_rgba;
            if constexpr (kZ) in &= tz[x] == clear_z;
            if (!in) {
              judge_pixel(x, y, not_followed, false);
              continue;
            }
            ++n;
            n_exact += mark.template operator()<kRef, kRefZ>(x);
          }
          v.width_histogram[0] += n;  // a point: width 0
          v.fast_pixels += n;
          v.exact += n_exact;
          v.permitted += n - n_exact;
        };
        std::uint32_t span_end = v.width;
        if (clear_point) {
          const SceneOracle::RowSpan& r = reach[y - y0];
          const std::uint32_t s0 = r.x0 < r.x1 ? std::uint32_t(r.x0) : v.width;
          span_end = r.x0 < r.x1 ? std::uint32_t(r.x1) : v.width;
          with_planes(clear_run, s0);
        }
        while (x < span_end)
          if (with_planes(run, span_end)) judge_pixel(x, y, frow[x], false), ++x;
        if (clear_point) with_planes(clear_run, v.width);
        continue;
      }
      for (; x < v.width; ++x)
        judge_pixel(x, y, frow[x], frow[x].single && fast_inside_state(frow[x], clear_stencil, target, target.index(x, y)));
    }
  }
  v.coverage = o.coverage_stats;
  v.envelope = o.envelope_stats;
  return v;
}

nlohmann::json to_json(const Verdict& v, std::size_t max_violations) {
  nlohmann::json j;
  j["profile"] = v.profile;
  j["pixels"] = {{"exact", v.exact}, {"permitted", v.permitted}, {"violation", v.violation}};
  nlohmann::json reasons = nlohmann::json::object();
  for (std::size_t r = 0; r < kReasonCount; ++r)
    if (v.by_reason[r]) reasons[std::string(reason_name(Reason(r)))] = v.by_reason[r];
  j["violations_by_reason"] = reasons;
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t k = 0; k < v.violations.size() && k < max_violations; ++k) {
    const Violation& x = v.violations[k];
    list.push_back({{"x", x.x}, {"y", x.y}, {"reason", std::string(reason_name(x.reason))},
                    {"draw", x.draw}, {"primitive", x.primitive}, {"bound", x.bound}});
  }
  j["violations"] = list;
  const std::uint64_t fast = v.coverage.samples_fast, ex = v.coverage.samples_exact;
  j["statistics"] = {
      {"coverage_fast_decisions", fast},
      {"coverage_exact_fallbacks", ex},
      {"coverage_exact_fallback_rate", fast + ex ? double(ex) / double(fast + ex) : 0.0},
      {"snap_fast", v.coverage.snap_fast},
      {"snap_exact_rational", v.coverage.snap_exact},
      {"clip_exact_rational", v.coverage.clip_exact},
      {"clip_interval_filter", v.coverage.clip_filtered},
      {"fragments", v.envelope.fragments},
      {"shared_edge_pairs", v.envelope.pairs},
      {"scenario_merges", v.envelope.scenario_merges},
      {"pixels_fast_pass", v.fast_pixels},
      {"fragments_fast_pass", v.envelope.fast_fragments},
      {"envelope_width_histogram_lsb",
       {{"0", v.width_histogram[0]}, {"1", v.width_histogram[1]}, {"2", v.width_histogram[2]},
        {"3-4", v.width_histogram[3]}, {"5-8", v.width_histogram[4]}, {"9-16", v.width_histogram[5]},
        {"17-64", v.width_histogram[6]}, {"65-254", v.width_histogram[7]},
        {"255+", v.width_histogram[8]}}}};
  j["unmodelled_draws"] = v.unmodelled_draws;
  j["format_bounded_draws"] = v.format_bounded_draws;
  return j;
}

}  // namespace rasterproof::oracles
