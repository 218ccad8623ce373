#include "oracles/envelope.hpp"

#include "oracles/texture_envelope.hpp"

#include "oracles/lighting.hpp"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cstdio>
#include <cstring>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
// The AVX2 kernel: GCC on x86-64 (its target pragma; other compilers build the baseline alone).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define RP_WIDE_KERNEL 1
#include <immintrin.h>
#else
#define RP_WIDE_KERNEL 0
#endif
#include <cmath>

namespace rasterproof::oracles {

namespace {

using scene::BlendFactor;
using scene::BlendOp;
using scene::CompareOp;
using scene::StencilOp;

constexpr int kTile = kEnvelopeTile;  // binning tile, pixels
constexpr int kMaxUnorderedGroup = 4;  // polygon-mode pieces of one primitive at one pixel
constexpr double kFloat32Ulp = 0x1p-23;  // relative spacing of binary32 (ULP at 1)

int unorm_bits(scene::DepthFormat f) { return f == scene::DepthFormat::d16 ? 16 : 24; }

// Can some pair (a in [al, ah], b in [bl, bh]) pass / fail "a OP b"? (VkCompareOp, reference
// OP test.) T: double for the envelope's intervals, float for the fast pass's stored ends.
template <class T>
[[gnu::always_inline]] inline void compare_ends(CompareOp op, T al, T ah, T bl, T bh, bool& can_pass, bool& can_fail) {
  const bool pt = al == ah && bl == bh && al == bl;  // both the same single value
  const bool overlap = al <= bh && bl <= ah;
  switch (op) {
    case CompareOp::never: can_pass = false, can_fail = true; break;
    case CompareOp::always: can_pass = true, can_fail = false; break;
    case CompareOp::less: can_pass = al < bh, can_fail = ah >= bl; break;
    case CompareOp::less_or_equal: can_pass = al <= bh, can_fail = ah > bl; break;
    case CompareOp::greater: can_pass = ah > bl, can_fail = al <= bh; break;
    case CompareOp::greater_or_equal: can_pass = ah >= bl, can_fail = al < bh; break;
    case CompareOp::equal: can_pass = overlap, can_fail = !pt; break;
    case CompareOp::not_equal: can_pass = !pt, can_fail = overlap; break;
  }
}
inline void compare_iv(CompareOp op, Iv a, Iv b, bool& can_pass, bool& can_fail) {
  compare_ends(op, a.lo, a.hi, b.lo, b.hi, can_pass, can_fail);
}

bool compare_exact(CompareOp op, unsigned a, unsigned b) {
  switch (op) {
    case CompareOp::never: return false;
    case CompareOp::less: return a < b;
    case CompareOp::equal: return a == b;
    case CompareOp::less_or_equal: return a <= b;
    case CompareOp::greater: return a > b;
    case CompareOp::not_equal: return a != b;
    case CompareOp::greater_or_equal: return a >= b;
    case CompareOp::always: return true;
  }
  return false;
}

unsigned stencil_op(StencilOp op, unsigned s, unsigned ref) {
  switch (op) {
    case StencilOp::keep: return s;
    case StencilOp::zero: return 0;
    case StencilOp::replace: return ref & 0xff;
    case StencilOp::increment_and_clamp: return s == 0xff ? s : s + 1;
    case StencilOp::decrement_and_clamp: return s == 0 ? s : s - 1;
    case StencilOp::invert: return ~s & 0xff;
    case StencilOp::increment_and_wrap: return (s + 1) & 0xff;
    case StencilOp::decrement_and_wrap: return (s - 1) & 0xff;
  }
  return s;
}

std::bitset<256> apply_stencil(const std::bitset<256>& in, StencilOp op, const scene::StencilFace& f) {
  if (op == StencilOp::keep) return in;
  std::bitset<256> out;
  const unsigned wm = f.write_mask & 0xff;
  for (unsigned s = 0; s < 256; ++s)
    if (in.test(s)) out.set((s & ~wm & 0xff) | (stencil_op(op, s, f.reference) & wm));
  return out;
}

// Float -> stored UNORM8 / UNORMn range (docs/spec-rules.md §7).
// Fast path: a double product (or sum) whose value is more than kIntegerMargin away from every
// integer floors (ceils) like every value within a few ULP of it, so the outward-rounded interval
// below would give the same integer; only values near an integer take the interval path.
constexpr double kIntegerMargin = 0x1p-20;  // >> the few ULP (<= 2^-26 below 2^24) of the expressions
// floor / ceil of a value in [0, 2^52] (the arguments here: v (2^n - 1) (+ 1/2), v in [0, 1],
// n <= 24) by integer truncation: the x86-64 baseline has no rounding instruction, and libm's
// floor is a call on the judge's hottest path.
inline double floor_small(double v) {
  const double t = double(std::int64_t(v));
  return t > v ? t - 1 : t;
}
inline double ceil_small(double v) {
  const double t = double(std::int64_t(v));
  return t < v ? t + 1 : t;
}
bool far_from_integer(double v, double margin = kIntegerMargin) {
  const double f = v - floor_small(v);
  return f > margin && f < 1 - margin;
}

Iv to_unorm(Iv v, int bits, UnormRounding r) {
  const double M = double((std::uint64_t(1) << bits) - 1);
  if (!(v.lo <= v.hi)) return {0, M};  // NaN: any value (undefined)
  const double lo = std::clamp(v.lo, 0.0, 1.0), hi = std::clamp(v.hi, 0.0, 1.0);
  if (r == UnormRounding::nearest) {
    const double a = lo * M + 0.5, b = hi * M + 0.5;
    if (far_from_integer(a) && far_from_integer(b)) return {floor_small(a), floor_small(b)};
    // floor(v (2^n - 1) + 1/2), the reference's own expression, in outward-rounded intervals
    // (exact where the double arithmetic is exact, so ties land where the reference puts them).
    return {floor_small((Iv(lo) * Iv(M) + Iv(0.5)).lo), floor_small((Iv(hi) * Iv(M) + Iv(0.5)).hi)};
  }
  // Products by 2^n - 1 are exact for most values (Iv keeps exact products exact), so exact
  // integers map exactly (0 -> 0, 1 -> 2^n - 1: their products need no interval).
  const double a = lo * M, b = hi * M;
  if ((lo == 0 || lo == 1 || far_from_integer(a)) && (hi == 0 || hi == 1 || far_from_integer(b)))
    return {floor_small(a), ceil_small(b)};
  return {std::max(0.0, floor_small((Iv(lo) * Iv(M)).lo)), std::min(M, ceil_small((Iv(hi) * Iv(M)).hi))};
}

// The fast pass's UNORM conversion of [L(l), U(h)] to 0..M (fast_apply), inline, where each end
// is far from a rounding boundary: the same integers as to_unorm (UNORM8 colour after
// to_float32 under the reference profile, `float_first`: float rounding moves a value in [0, 1]
// by at most 2^-25, 255 * 2^-25 < 2^-17 on the UNORM scale, far below the 2^-14 margin used
// then). False: not decided here.
inline bool quick_unorm(double l, double h, double M, bool float_first, UnormRounding r, Iv& out) {
  const double margin = float_first ? 0x1p-14 : kIntegerMargin;
  if (std::isnan(l) || std::isnan(h)) return false;
  // Clamped to [0, 1] first (docs/spec-rules.md §7); the products below are then in [0, M + 1/2], where
  // truncation is floor. Written without branches: both ends' tests are combined at the end.
  const double lc = std::min(std::max(l, 0.0), 1.0), hc = std::min(std::max(h, 0.0), 1.0);
  const auto far = [margin](double f) { return (f > margin) & (f < 1 - margin); };
  if (r == UnormRounding::nearest) {
    // floor(v M + 1/2): 0 and 1 give 1/2 and M + 1/2 (exact), far from an integer.
    const double a = lc * M + 0.5, b = hc * M + 0.5;
    const double ta = double(std::int64_t(a)), tb = double(std::int64_t(b));
    if (!(far(a - ta) & far(b - tb))) return false;
    out = Iv(ta, tb);
    return true;
  }
  // floor(v M) and ceil(v M); 0 and 1 map exactly (0 and M).
  const double a = lc * M, b = hc * M;
  const double ta = double(std::int64_t(a)), tb = double(std::int64_t(b));
  const bool oka = (lc == 0) | (lc == 1) | far(a - ta), okb = (hc == 0) | (hc == 1) | far(b - tb);
  if (!(oka & okb)) return false;
  out = Iv(ta, b > tb ? tb + 1 : tb);
  return true;
}

// C([lo, hi]) for a conversion C to stored units whose ends are each a function of their own
// input (fast_apply): [L(lo), U(hi)], also when lo > hi (then two point conversions).
template <class Conv>
Iv convert_ends(const Conv& conv, double lo, double hi) {
  return lo <= hi ? conv(lo, hi) : Iv(conv(lo, lo).lo, conv(hi, hi).hi);
}

// Kept out of line: inlined into fragment_color, g++ 12 -O3 was seen to drop the float rounding
// (the interval came back unrounded); the envelope tests catch a regression.
[[gnu::noinline]] Iv to_float32(Iv v, UnormRounding r) {
  if (!(v.lo <= v.hi)) return Iv::entire();
  float lo = float(v.lo), hi = float(v.hi);  // round to nearest: monotone
  if (r == UnormRounding::either_neighbour) {
    lo = std::nextafter(lo, -INFINITY);
    hi = std::nextafter(hi, INFINITY);
  }
  return {double(lo), double(hi)};
}

Iv blend_factor(BlendFactor f, int c, const std::array<Iv, 4>& s, const std::array<Iv, 4>& d,
                const std::array<Iv, 4>& k) {
  const Iv one(1);
  switch (f) {
    case BlendFactor::zero: return Iv(0);
    case BlendFactor::one: return one;
    case BlendFactor::src_color: return s[c];
    case BlendFactor::one_minus_src_color: return one - s[c];
    case BlendFactor::dst_color: return d[c];
    case BlendFactor::one_minus_dst_color: return one - d[c];
    case BlendFactor::src_alpha: return s[3];
    case BlendFactor::one_minus_src_alpha: return one - s[3];
    case BlendFactor::dst_alpha: return d[3];
    case BlendFactor::one_minus_dst_alpha: return one - d[3];
    case BlendFactor::constant_color: return k[c];
    case BlendFactor::one_minus_constant_color: return one - k[c];
    case BlendFactor::constant_alpha: return k[3];
    case BlendFactor::one_minus_constant_alpha: return one - k[3];
    case BlendFactor::src_alpha_saturate: return c == 3 ? one : min(s[3], one - d[3]);
  }
  return Iv(0);
}

Iv blend_op(BlendOp op, Iv s, Iv sf, Iv d, Iv df) {
  switch (op) {
    case BlendOp::add: return s * sf + d * df;
    case BlendOp::subtract: return s * sf - d * df;
    case BlendOp::reverse_subtract: return d * df - s * sf;
    case BlendOp::min: return min(s, d);
    case BlendOp::max: return max(s, d);
  }
  return Iv(0);
}

// Blending of a fragment's colour (float domain) over the stored colour `dst` (stored units):
// every factor and op in intervals, UNORM clamps, the profile's blend error
// (framebuffer.adoc §Blending). Inclusion-isotone: narrower inputs give a narrower result.
std::array<Iv, 4> blend_iv(const scene::Blend& b, const std::array<Iv, 4>& color, const std::array<Iv, 4>& dst,
                           bool unorm8, double blend_lsb_error) {
  std::array<Iv, 4> sv = color, dv, kv, out;
  for (int c = 0; c < 4; ++c) {
    dv[c] = unorm8 ? Iv(dst[c].lo / 255, dst[c].hi / 255) * Iv(1) : dst[c];
    kv[c] = Iv(b.constant[c]);
    if (unorm8) sv[c] = clamp(sv[c], 0, 1), dv[c] = clamp(dv[c], 0, 1), kv[c] = clamp(kv[c], 0, 1);
    if (!(sv[c].lo <= sv[c].hi)) sv[c] = unorm8 ? Iv(0, 1) : Iv::entire();
  }
  for (int c = 0; c < 4; ++c) {
    const scene::BlendEquation& eq = c == 3 ? b.alpha : b.color;
    Iv fs = blend_factor(eq.src, c, sv, dv, kv), fd = blend_factor(eq.dst, c, sv, dv, kv);
    if (unorm8) fs = clamp(fs, 0, 1), fd = clamp(fd, 0, 1);
    Iv r = blend_op(eq.op, sv[c], fs, dv[c], fd);
    if (unorm8) {
      r = widen(r, blend_lsb_error / 255);
    } else {
      // Float destinations: blending is carried out in floating point of at least the
      // destination's precision (framebuffer.adoc §Blending), so each operation may round by an
      // ULP of its own result: a factor (1 - a) and its product (2 ULP of each term s fs, d fd)
      // and the sum (1 ULP of r). Relative to r alone, a subtraction that cancels would get
      // far less than its operands' rounding (lavapipe, seed 44 of the differential).
      const bool sum = eq.op == BlendOp::add || eq.op == BlendOp::subtract || eq.op == BlendOp::reverse_subtract;
      const double terms = sum ? 2 * ((sv[c] * fs).mag() + (dv[c] * fd).mag()) : 0;
      r = widen(r, blend_lsb_error * kFloat32Ulp * (terms + r.mag()));
    }
    out[c] = r;
  }
  return out;
}

struct Scenario {
  std::array<Iv, 4> color;
  Iv depth;
  std::bitset<256> stencil;
  std::uint32_t decided = 0, value = 0;  // pairs: decided bit, 1 = the first took the sample
};

double width_sum(const Scenario& a) {
  double w = a.depth.width();
  for (const Iv& c : a.color) w += c.width();
  return w;
}

Scenario merge(const Scenario& a, const Scenario& b) {
  Scenario r;
  for (int c = 0; c < 4; ++c) r.color[c] = hull(a.color[c], b.color[c]);
  r.depth = hull(a.depth, b.depth);
  r.stencil = a.stencil | b.stencil;
  const std::uint32_t agree = ~(a.value ^ b.value);
  r.decided = a.decided & b.decided & agree;
  r.value = a.value & r.decided;
  return r;
}

bool same_state(const Scenario& a, const Scenario& b) {
  for (int c = 0; c < 4; ++c)
    if (a.color[c].lo != b.color[c].lo || a.color[c].hi != b.color[c].hi) return false;
  return a.depth.lo == b.depth.lo && a.depth.hi == b.depth.hi && a.stencil == b.stencil &&
         a.decided == b.decided && a.value == b.value;
}

// The line parameter t of the pixel centre over every admissible end point position (the
// window interval and the snapped box).
Iv line_parameter(const Prim& t, std::int32_t x, std::int32_t y, int bits) {
  const double S = std::ldexp(1.0, bits);
  const auto pos = [&](const ScreenVertex& v, Iv& X, Iv& Y) {
    X = hull(v.wx, Iv(double(v.xlo) / S, double(v.xhi) / S));
    Y = hull(v.wy, Iv(double(v.ylo) / S, double(v.yhi) / S));
  };
  Iv ax, ay, bx, by;
  pos(t.v[0], ax, ay);
  pos(t.v[1], bx, by);
  const Iv dx = bx - ax, dy = by - ay;
  const Iv l2 = dx * dx + dy * dy;
  if (!(l2.lo > 0)) return Iv::entire();
  return ((Iv(x + 0.5) - ax) * dx + (Iv(y + 0.5) - ay) * dy) / l2;
}

}  // namespace

SceneOracle::SceneOracle(const scene::Scene& s, const PrecisionProfile& p) : s_(s), p_(p) {
  geo_ = build_geometry(s, p, coverage_stats);
  std::size_t nprims = 0;
  for (const DrawGeometry& g : geo_) nprims += g.prims.size();
  prim_draw_.reserve(nprims);
  for (std::size_t d = 0; d < geo_.size(); ++d) {
    // Moved: the per-draw lists are not used again (only the draw's rectangles are); the first
    // non-empty one as a whole (a Prim is large: no copy of a one-draw scene's list).
    prim_draw_.insert(prim_draw_.end(), geo_[d].prims.size(), int(d));
    if (prims_.empty()) {
      prims_ = std::move(geo_[d].prims);
      prims_.reserve(nprims);
    } else {
      for (Prim& t : geo_[d].prims) prims_.push_back(std::move(t));
    }
    geo_[d].prims = {};
    const scene::Draw& dr = s.draws[d];
    tex_.emplace_back();
    if (dr.texture) {
      // Texturing is bounded per sample (texture_envelope.hpp) for triangles (lit or not, any
      // interpolation), without anisotropy; elsewhere only by the draw's texel hull.
      const bool tri = dr.topology != scene::Topology::point_list && dr.topology != scene::Topology::line_list &&
                       dr.topology != scene::Topology::line_strip && dr.state.polygon_mode == scene::PolygonMode::fill;
      const auto& sm = s.samplers.find(dr.texture->sampler);
      if (sm != s.samplers.end() && sm->second.anisotropy > 1)
        format_bounded_.push_back(int(d));  // implementation-dependent (texture_envelope.cpp)
      else if (!texture_inputs_complete(dr) || !tri || sm == s.samplers.end())
        unmodelled_.push_back(int(d));
      tex_.back() = prepare_texture(s, *dr.texture);
    }
  }
  // Depth bias per triangle (primsrast.adoc §Depth Bias Computation; docs/spec-rules.md §4). For a
  // piece of a clipped polygon the device takes m from the polygon's plane, which snapping makes
  // non-planar: any triangle of the polygon's vertices may be the one it uses (the reference:
  // the first proper triangle of its own fan, which starts at another vertex than ours; seed
  // 15484), so m is the hull over every triangle of them.
  const scene::DepthFormat df = s.framebuffer.depth;
  const double S = std::ldexp(1.0, p.subpixel_bits);
  const bool box = p.positions == InterpolationPositions::snapped_or_unsnapped;
  // m over one triangle; `proper` false when it has zero area for every candidate.
  const auto slope = [&](const ScreenVertex& a, const ScreenVertex& b, const ScreenVertex& c,
                         bool& proper) {
    const ScreenVertex* v[3] = {&a, &b, &c};
    std::array<Iv, 3> X, Y;
    for (int i = 0; i < 3; ++i) {
      X[i] = Iv(double(v[i]->xlo) / S, double(v[i]->xhi) / S);
      Y[i] = Iv(double(v[i]->ylo) / S, double(v[i]->yhi) / S);
      if (box) X[i] = hull(X[i], v[i]->wx), Y[i] = hull(Y[i], v[i]->wy);
    }
    const Iv dx1 = X[1] - X[0], dy1 = Y[1] - Y[0], dx2 = X[2] - X[0], dy2 = Y[2] - Y[0];
    const Iv dz1 = v[1]->z - v[0]->z, dz2 = v[2]->z - v[0]->z;
    const Iv det = dx1 * dy2 - dx2 * dy1;
    proper = !(det.lo == 0 && det.hi == 0);
    const Iv dzdx = (dz1 * dy2 - dz2 * dy1) / det, dzdy = (dx1 * dz2 - dx2 * dz1) / det;
    const Iv m_exact = sqrt(dzdx * dzdx + dzdy * dzdy);
    return p.depth_bias_slope_exact ? m_exact : hull(m_exact, max(abs(dzdx), abs(dzdy)));
  };
  for (std::size_t i0 = 0; i0 < prims_.size();) {
    // The pieces of one primitive are contiguous.
    std::size_t i1 = i0 + 1;
    while (i1 < prims_.size() && prims_[i1].draw == prims_[i0].draw && prims_[i1].prim == prims_[i0].prim) ++i1;
    const Prim& t0 = prims_[i0];
    const scene::Draw& dr = s.draws[std::size_t(t0.draw)];
    if (df == scene::DepthFormat::none || !dr.state.depth || !dr.state.depth->bias ||
        t0.kind != PrimKind::triangle || t0.wild) {
      i0 = i1;
      continue;
    }
    const scene::DepthBias& b = *dr.state.depth->bias;
    // The polygon's vertices (a piece has the fan's first vertex and two neighbours).
    std::vector<const ScreenVertex*> pv;
    for (std::size_t i = i0; i < i1; ++i)
      for (const ScreenVertex& v : prims_[i].v) {
        bool seen = false;
        for (const ScreenVertex* q : pv)
          seen = seen || (q->xlo == v.xlo && q->xhi == v.xhi && q->ylo == v.ylo && q->yhi == v.yhi &&
                          q->z.lo == v.z.lo && q->z.hi == v.z.hi);
        if (!seen) pv.push_back(&v);
      }
    Iv m;
    bool any = false;
    if (!t0.polygon) {
      bool proper = true;
      m = slope(t0.v[0], t0.v[1], t0.v[2], proper);
      any = true;
    } else {
      for (std::size_t a = 0; a < pv.size(); ++a)
        for (std::size_t bb = a + 1; bb < pv.size(); ++bb)
          for (std::size_t c = bb + 1; c < pv.size(); ++c) {
            bool proper = true;
            const Iv mi = slope(*pv[a], *pv[bb], *pv[c], proper);
            if (!proper) continue;
            m = any ? hull(m, mi) : mi;
            any = true;
          }
      if (!any) m = Iv(0);  // no proper triangle: no slope (the reference: m = 0)
    }
    Iv r;
    if (df == scene::DepthFormat::d32f) {
      double zmax_lo = 0, zmax_hi = 0;
      for (const ScreenVertex* v : pv) {
        const double lo = v->z.lo > 0 ? v->z.lo : (v->z.hi < 0 ? -v->z.hi : 0);
        zmax_lo = std::max(zmax_lo, lo), zmax_hi = std::max(zmax_hi, v->z.mag());
      }
      // Cut at the guard band or w plane: a device's own cut lies anywhere from the viewport's
      // planes to the original vertex (seed mixture-1277: the reference does not clip there and
      // takes e from the original vertex's z).
      for (std::size_t i = i0; i < i1; ++i)
        if (prims_[i].guard_cut) zmax_lo = 0, zmax_hi = std::max(zmax_hi, prims_[i].zmax_unclipped);
      const auto expo = [](double z) {
        int e = -126;
        if (!(z < INFINITY)) return 127;  // unbounded: the largest exponent
        if (z > 0) std::frexp(z, &e), e -= 1;
        return std::max(e, -126);
      };
      r = Iv(std::ldexp(1.0, expo(zmax_lo) - 23), std::ldexp(1.0, expo(zmax_hi) - 23));
    } else {
      const double lsb = std::ldexp(1.0, -unorm_bits(df));
      r = p.depth_bias_exact ? Iv(lsb) : Iv(lsb, 2 * lsb);  // r <= 2 * 2^-n (docs/spec-rules.md §4)
    }
    Iv o = m * Iv(b.slope) + r * Iv(b.constant);
    // Not finite over the candidates (a polygon triangle whose area may be 0): any offset; the
    // device computes its own m (seed huge-7388: the reference finds a proper triangle, m finite).
    if (!o.finite()) o = Iv::entire();
    if (b.clamp > 0) o = min(o, Iv(b.clamp));
    else if (b.clamp < 0) o = max(o, Iv(b.clamp));
    for (std::size_t i = i0; i < i1; ++i) prims_[i].depth_bias = o;
    i0 = i1;
  }
  // Interpolation setup per triangle (docs/tolerances.md: the plane-equation terms).
  setup_.resize(prims_.size());
  for (std::size_t i = 0; i < prims_.size(); ++i) {
    const Prim& t = prims_[i];
    if (t.kind != PrimKind::triangle || t.wild) continue;
    PrimSetup& su = setup_[i];
    su.box = bary_box(t, p);
    const scene::Draw& d = s.draws[std::size_t(t.draw)];
    // |grad b_k|_1 per pixel.
    double grad[3];
    const double Dlo = std::max(t.D.lo, 1.0);
    for (int k = 0; k < 3; ++k) {
      const auto& a = t.v[(k + 1) % 3];
      const auto& bb = t.v[(k + 2) % 3];
      grad[k] = S * (std::abs(double(bb.xhi) - double(a.xlo)) + std::abs(double(bb.yhi) - double(a.ylo)) +
                     2 * S) / Dlo;
    }
    double wratio = 1, wgrad = 0;
    if (d.state.interpolation == scene::Interpolation::perspective) {
      double wmin = 1e300, wmax = 0;
      for (const auto& v : t.v) wmin = std::min(wmin, v.inv_w.lo), wmax = std::max(wmax, v.inv_w.hi);
      wratio = wmin > 0 ? wmax / wmin : 1e30;
      // The 1/w plane's own terms relative to 1/w (docs/tolerances.md, perspective): a device
      // interpolates a/w and 1/w as two float planes and divides, so even a constant attribute
      // carries their evaluation error (|grad (1/w)|_1 (|x|+|y|) / (1/w)).
      for (int k = 1; k < 3; ++k) wgrad += (t.v[k].inv_w - t.v[0].inv_w).mag() * grad[k];
      wgrad = wmin > 0 ? wgrad / wmin : 1e30;
    }
    for (int k = 0; k < 4; ++k) {
      const Iv c0 = t.v[0].color[k];
      double g = 0, fmax = 0;
      for (int j = 0; j < 3; ++j) {
        g += (t.v[j].color[k] - c0).mag() * grad[j];
        fmax = std::max(fmax, t.v[j].color[k].mag());
      }
      su.color_err0[k] = p.attribute_ulps * 0x1p-24 * fmax + p.attribute_abs_error;
      su.color_err_pos[k] = p.attribute_ulps * 0x1p-24 * 2 * (g * wratio + 2 * fmax * wgrad);
    }
    double g = 0;
    for (int k = 1; k < 3; ++k) {
      const auto& a = t.v[(k + 1) % 3];
      const auto& bb = t.v[(k + 2) % 3];
      g += (t.v[k].z - t.v[0].z).mag() * S *
           (std::abs(double(bb.xhi) - double(a.xlo)) + std::abs(double(bb.yhi) - double(a.ylo)) + 2 * S) / Dlo;
    }
    su.depth_g = g;
    for (int k = 0; k < 4; ++k)
      su.dcolor1[k] = t.v[1].color[k] - t.v[0].color[k], su.dcolor2[k] = t.v[2].color[k] - t.v[0].color[k];
    su.dz1 = t.v[1].z - t.v[0].z, su.dz2 = t.v[2].z - t.v[0].z;
    for (int k = 0; k < 3; ++k) su.grad[k] = grad[k];
    su.wratio = wratio, su.wgrad = wgrad;
  }
  // Flat lighting (and Phong with flat interpolation): lit once per primitive at the
  // provoking vertex, its normal or the face normal of its world positions (lighting.hpp).
  {
    const ShaderPrecision pr = shader_precision(p);
    std::vector<std::array<Iv, 6>> inputs;
    LightingIv lm;
    int cur_draw = -1;
    for (std::size_t i = 0; i < prims_.size(); ++i) {
      const Prim& t = prims_[i];
      const scene::Draw& d = s.draws[std::size_t(t.draw)];
      if (!d.shading || t.wild) continue;
      const scene::ShadingModel model = d.shading->model;
      const bool flat = model == scene::ShadingModel::flat ||
                        (model == scene::ShadingModel::phong && d.state.interpolation == scene::Interpolation::flat);
      if (!flat) continue;
      if (t.draw != cur_draw) {
        inputs = vertex_inputs(s, d, p);
        lm = make_lighting_iv(s, *d.shading, pr);
        cur_draw = t.draw;
      }
      if (t.provoking >= inputs.size()) continue;
      PrimSetup& su = setup_[i];
      su.flat_lit = true;
      const auto& in = inputs[t.provoking];
      const Iv3 P{in[0], in[1], in[2]};
      const bool has_normals = d.vertices.normal.size() == d.vertices.position.size() ||
                               d.shading->normals == scene::NormalSource::average;
      Iv3 N;
      if (has_normals) {
        N = normalize_iv({in[3], in[4], in[5]}, pr);
      } else if (t.kind == PrimKind::triangle) {
        const auto& a = inputs[t.src[0]];
        const auto& b = inputs[t.src[1]];
        const auto& c = inputs[t.src[2]];
        const Iv3 e1{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, e2{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        N = normalize_iv({e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]}, pr);
      } else {
        N = {Iv(0), Iv(0), Iv(0)};  // lines, points: no face (the reference: zero)
        if (!pr.zero_normal_is_zero) N = {Iv::entire(), Iv::entire(), Iv::entire()};
      }
      Iv3 ka, kd;
      Iv alpha(lm.material.alpha);
      for (int k = 0; k < 3; ++k) ka[k] = Iv(lm.material.ambient[k]), kd[k] = Iv(lm.material.diffuse[k]);
      if (d.vertices.color.size() == d.vertices.position.size()) {
        const scene::Vec4& vc = d.vertices.color[t.provoking];
        for (int k = 0; k < 3; ++k) ka[k] = kd[k] = Iv(vc[k]);
        alpha = alpha * Iv(vc[3]);
      }
      const Iv3 I = shade_iv(lm, P, N, ka, kd, pr);
      for (int k = 0; k < 3; ++k) su.lit[k] = I[k];
      su.lit[3] = alpha;
    }
  }
  // The clear state (the clear converts like a write).
  {
    const scene::Framebuffer& fbd = s.framebuffer;
    const bool unorm8 = fbd.color == scene::ColorFormat::rgba8;
    for (int c = 0; c < 4; ++c)
      clear_.color[c] = unorm8 ? to_unorm(Iv(fbd.clear.color[c]), 8, p_.unorm) : Iv(fbd.clear.color[c]);
    if (fbd.depth == scene::DepthFormat::d32f) clear_.depth = Iv(double(fbd.clear.depth));
    else if (fbd.depth != scene::DepthFormat::none)
      clear_.depth = to_unorm(Iv(fbd.clear.depth), unorm_bits(fbd.depth), p_.unorm);
    clear_.stencil.set(fbd.clear.stencil & 0xff);
  }
  // Bins.
  tiles_x_ = int((s.framebuffer.width + kTile - 1) / kTile);
  tiles_y_ = int((s.framebuffer.height + kTile - 1) / kTile);
  // One flat list (bin_prims_), each tile's run of it from bin_start_ (two passes: count, fill).
  const std::size_t tiles = std::size_t(tiles_x_) * std::size_t(tiles_y_);
  bin_start_.assign(tiles + 1, 0);
  const auto each_tile = [&](std::size_t i, auto&& fn) {
    const PixelBox& b = prims_[i].bbox;
    if (b.x1 <= 0 || b.y1 <= 0) return;
    const int tx0 = std::max(0, b.x0 / kTile), ty0 = std::max(0, b.y0 / kTile);
    const int tx1 = std::min(tiles_x_ - 1, (b.x1 - 1) / kTile);
    const int ty1 = std::min(tiles_y_ - 1, (b.y1 - 1) / kTile);
    for (int ty = ty0; ty <= ty1; ++ty)
      for (int tx = tx0; tx <= tx1; ++tx) fn(std::size_t(ty) * std::size_t(tiles_x_) + std::size_t(tx));
  };
  for (std::size_t i = 0; i < prims_.size(); ++i) each_tile(i, [&](std::size_t t) { ++bin_start_[t + 1]; });
  for (std::size_t t = 0; t < tiles; ++t) bin_start_[t + 1] += bin_start_[t];
  bin_prims_.resize(bin_start_[tiles]);
  {
    std::vector<std::uint32_t> next(bin_start_.begin(), bin_start_.end() - 1);
    for (std::size_t i = 0; i < prims_.size(); ++i) each_tile(i, [&](std::size_t t) { bin_prims_[next[t]++] = int(i); });
  }
  fast_setup();
  edges_.resize(prims_.size());
  for (std::size_t i = 0; i < prims_.size(); ++i) edges_[i] = EdgeFilter::of(prims_[i]);
}

// The fast pass's constants (envelope.hpp, fast_band). The box-centre instance (vertices at
// their snapped boxes' centres, vertex values at their intervals' midpoints) is one of the
// instances every interval of evaluate() contains: barycentrics() evaluates the edge functions
// there and widens them, and the colour and depth planes are interval expressions of the same
// vertex values. Its values are computed in doubles with a rounding bound (slop) that the fast
// pass takes off the error budget, so its intervals stay inside evaluate()'s. The bounds are
// deliberately generous (2^-47 relative, about 64 double ULP, against at most a few ULP of
// rounding in these few operations); a triangle whose bound is not tiny stays out of the class.
void SceneOracle::fast_setup() {
  fast_.assign(prims_.size(), {});
  const scene::Framebuffer& fbd = s_.framebuffer;
  const bool has_depth = fbd.depth != scene::DepthFormat::none;
  constexpr double kRel = 0x1p-47, kTiny = 0x1p-30;
  for (std::size_t i = 0; i < prims_.size(); ++i) {
    const Prim& t = prims_[i];
    // A piece of a clipped polygon follows its own interpolation, inside evaluate()'s hull of the
    // polygon's values; a triangle capped only for culling is followed as drawn (cap_cull_only).
    if (t.kind != PrimKind::triangle || t.wild || !t.stable || (t.cap_may && !t.cap_cull_only)) continue;
    const scene::Draw& d = s_.draws[std::size_t(t.draw)];
    const scene::State& st = d.state;
    if (d.texture || st.alpha_test || (fbd.stencil && st.stencil)) continue;
    const PrimSetup& su = setup_[i];
    FastSetup& f = fast_[i];
    std::uint8_t mode;
    const bool shaded = d.shading && d.shading->model != scene::ShadingModel::unlit &&
                        d.shading->model != scene::ShadingModel::gouraud;
    if (shaded) {
      if (!su.flat_lit) continue;  // Phong: per-sample lighting, evaluate()
      mode = 3;
    } else if (st.interpolation == scene::Interpolation::flat) {
      mode = 3;
    } else {
      mode = st.interpolation == scene::Interpolation::perspective ? 2 : 1;
    }
    // Perspective weights with one 1/w at every vertex (and exact barycentrics: no box) are the
    // barycentrics themselves: b_k q / (q sum b) = b_k.
    const bool equal_w = t.v[0].inv_w.lo == t.v[1].inv_w.lo && t.v[0].inv_w.lo == t.v[2].inv_w.lo &&
                         is_point(t.v[0].inv_w) && is_point(t.v[1].inv_w) && is_point(t.v[2].inv_w);
    // Barycentrics of the centre instance as planes in the pixel indices (x, y): the edge
    // function e_k = ex (Y - cy_a) - ey (X - cx_a) at X = S x + S/2, Y = S y + S/2, over
    // D = e_0 + e_1 + e_2 (constant: twice the area).
    const BaryBox& bb = su.box;
    const double S = bb.S;
    double c[3], cm[3], D = 0, Dmag = 0;
    for (int k = 0; k < 3; ++k) {
      const int a = (k + 1) % 3, b = (k + 2) % 3;
      const double ex = bb.cx[b] - bb.cx[a], ey = bb.cy[b] - bb.cy[a];
      f.bu[k] = bb.hx[a] + bb.hx[b], f.bw[k] = bb.hy[a] + bb.hy[b];
      f.b0[k] = std::abs(ex) * bb.hy[a] + f.bu[k] * bb.hy[a] + std::abs(ey) * bb.hx[a] + f.bw[k] * bb.hx[a];
      f.bcx[k] = bb.cx[a], f.bcy[k] = bb.cy[a];
      f.boxed = f.boxed || f.bu[k] != 0 || f.bw[k] != 0 || f.b0[k] != 0;
      const double u = ex * (S / 2 - bb.cy[a]), w = ey * (S / 2 - bb.cx[a]);
      c[k] = u - w, cm[k] = std::abs(u) + std::abs(w);
      f.Bx[k] = -ey * S, f.By[k] = ex * S;
      D += c[k], Dmag += cm[k];
    }
    if (!(D > 0) || !std::isfinite(Dmag)) continue;
    const double relD = 0x1p-50 * Dmag / D;
    if (!(relD < kTiny)) continue;
    const double xm = std::max(std::abs(double(t.bbox.x0)), std::abs(double(t.bbox.x1))) + 1;
    const double ym = std::max(std::abs(double(t.bbox.y0)), std::abs(double(t.bbox.y1))) + 1;
    double M[3], delta[3];
    bool ok = true;
    // The box term over D, shrunk by its rounding (a few ULP) so that it stays below the
    // widening barycentrics() applies.
    for (int k = 0; k < 3; ++k) {
      const double sh = (1 - 0x1p-40) / D;
      f.bu[k] *= sh, f.bw[k] *= sh, f.b0[k] *= sh;
    }
    for (int k = 0; k < 3; ++k) {
      f.A[k] = c[k] / D, f.Bx[k] /= D, f.By[k] /= D;
      M[k] = cm[k] / D + std::abs(f.Bx[k]) * xm + std::abs(f.By[k]) * ym;
      delta[k] = 0x1p-49 * M[k] + 2 * relD * M[k];
      ok = ok && std::isfinite(M[k]) && delta[k] < kTiny;
    }
    if (!ok) continue;
    if (mode == 2 && equal_w && !f.boxed) mode = 1;
    // Depth plane (depth is interpolated affinely: fragment_depth).
    const bool depth_used = has_depth && st.depth && st.depth->test;
    {
      const double z0 = t.v[0].z.mid(), dz1 = t.v[1].z.mid() - z0, dz2 = t.v[2].z.mid() - z0;
      f.dz1 = dz1, f.dz2 = dz2;
      f.Z0 = z0 + f.A[1] * dz1 + f.A[2] * dz2;
      f.Zx = f.Bx[1] * dz1 + f.Bx[2] * dz2;
      f.Zy = f.By[1] * dz1 + f.By[2] * dz2;
      // A constant plane (dz = 0) is evaluated exactly: z0 + 0 + 0 x + 0 y.
      f.zslop = dz1 == 0 && dz2 == 0 ? 0
                                     : kRel * (std::abs(z0) + M[1] * std::abs(dz1) + M[2] * std::abs(dz2)) +
                                           delta[1] * std::abs(dz1) + delta[2] * std::abs(dz2);
      f.zbias = t.depth_bias.mid();
      if (st.depth && st.depth->clamp) {
        const scene::Viewport vp = scene::effective_viewport(s_);
        f.zclamp_lo = std::min(vp.min_depth, vp.max_depth), f.zclamp_hi = std::max(vp.min_depth, vp.max_depth);
      }
      f.depth_ok = std::isfinite(f.Z0) && std::isfinite(f.Zx) && std::isfinite(f.Zy) &&
                   std::isfinite(f.zslop) && t.depth_bias.finite();
      if (depth_used && !f.depth_ok) continue;
    }
    if (mode == 3) {
      // The fragment colour (position-independent here) in stored units, as step() writes it.
      const bool unorm8 = fbd.color == scene::ColorFormat::rgba8;
      f.constant = base_color(int(i), t.bbox.x0, t.bbox.y0);
      f.constant_f = f.constant;
      for (Iv& c : f.constant)
        c = unorm8 ? to_unorm(c, 8, p_.unorm) : (c.finite() ? to_float32(c, UnormRounding::either_neighbour) : Iv::entire());
    } else {
      double q[3], qmin = INFINITY, qmax = 0;
      for (int j = 0; j < 3; ++j) {
        q[j] = t.v[j].inv_w.mid();
        qmin = std::min(qmin, q[j]), qmax = std::max(qmax, q[j]);
      }
      double dw = 0;
      if (mode == 2) {
        if (!(qmin > 0) || !std::isfinite(qmax)) continue;
        // |w' - w| for w_k = b_k q_k / sum_j b_j q_j with b_j >= 0 (a MUST sample: every edge
        // positive for every candidate, so for the centre instance too, the edge functions
        // being multilinear in the vertex coordinates) and sum >= qmin.
        dw = 4 * (delta[0] * q[0] + delta[1] * q[1] + delta[2] * q[2] + 0x1p-50 * qmax * (M[0] + M[1] + M[2])) /
             (qmin * (1 - 0x1p-20));
        if (!(dw < kTiny)) continue;
        for (int j = 0; j < 3; ++j) f.q[j] = q[j];
        f.dw = dw;
      }
      for (int k = 0; k < 4 && ok; ++k) {
        const double v0 = t.v[0].color[k].mid(), d1 = t.v[1].color[k].mid() - v0, d2 = t.v[2].color[k].mid() - v0;
        f.d1[k] = d1, f.d2[k] = d2;
        if (mode == 1) {
          f.F0[k] = v0 + f.A[1] * d1 + f.A[2] * d2;
          f.Fx[k] = f.Bx[1] * d1 + f.Bx[2] * d2;
          f.Fy[k] = f.By[1] * d1 + f.By[2] * d2;
          f.slop[k] = kRel * (std::abs(v0) + M[1] * std::abs(d1) + M[2] * std::abs(d2)) +
                      delta[1] * std::abs(d1) + delta[2] * std::abs(d2);
        } else {
          f.c0[k] = v0;
          f.slop[k] = (std::abs(d1) + std::abs(d2)) * dw * (1 + 0x1p-20) +
                      kRel * (std::abs(v0) + (1 + dw) * (std::abs(d1) + std::abs(d2)));
        }
        if (d1 == 0 && d2 == 0) f.slop[k] = 0;  // a constant channel is exact (v0 + 0 ...)
        ok = std::isfinite(f.slop[k]) && std::isfinite(v0) && std::isfinite(d1) && std::isfinite(d2);
      }
      if (!ok) continue;
    }
    f.mode = mode;
    // Radii of the vertex values (rounded down: a lower bound of evaluate()'s spread).
    {
      constexpr double kDown = 1 - 0x1p-40;
      const auto rad = [](Iv v) { return std::isfinite(v.hi - v.lo) ? 0.5 * (v.hi - v.lo) * kDown : 0.0; };
      f.zr[0] = rad(t.v[0].z), f.zr[1] = rad(t.v[1].z) + f.zr[0], f.zr[2] = rad(t.v[2].z) + f.zr[0];
      for (int k = 0; k < 4; ++k) {
        f.cr0[k] = rad(t.v[0].color[k]);
        f.cr1[k] = rad(t.v[1].color[k]) + f.cr0[k], f.cr2[k] = rad(t.v[2].color[k]) + f.cr0[k];
      }
      for (int k = 0; k < 3; ++k) f.delta[k] = delta[k];
      f.zspread = f.zr[1] > 0 || f.zr[2] > 0;
      for (int k = 0; k < 4; ++k) f.cspread = f.cspread || f.cr1[k] > 0 || f.cr2[k] > 0;
    }
    // fast_block's case: fast_apply's arithmetic there with its constants computed once.
    const bool unorm_depth = fbd.depth == scene::DepthFormat::d16 || fbd.depth == scene::DepthFormat::d24;
    f.depth_on = depth_used;
    f.block = (mode == 1 || mode == 2) && fbd.color == scene::ColorFormat::rgba8 && !st.blend &&
              (!depth_used || (unorm_depth && f.zbias == 0 && !st.depth->clamp));
    if (depth_used) {
      f.depth_op = st.depth->compare, f.depth_write = st.depth->write;
      f.zk = p_.depth_ulps * 0x1p-24, f.zg2 = 2 * su.depth_g;
      if (unorm_depth) {
        f.zlsb = p_.depth_lsb_error * std::ldexp(1.0, -unorm_bits(fbd.depth));
        f.zM = double((1u << unorm_bits(fbd.depth)) - 1);
      }
    }
    f.mask = std::uint8_t((st.write_mask.r ? 1 : 0) | (st.write_mask.g ? 2 : 0) | (st.write_mask.b ? 4 : 0) |
                          (st.write_mask.a ? 8 : 0));
  }
}

// The fast pass's shared arithmetic (envelope.hpp, FastSetup). fast_apply and fast_block both
// use these, so the two compute the same values (and the containment argument is one).

// barycentrics()' box term of edges 1 and 2 at pixel (X, Y).
void SceneOracle::FastSetup::box_spread(double S, double X, double Y, double& H1, double& H2) const {
  const double XS = X * S + S / 2, YS = Y * S + S / 2;
  H1 = bu[1] * std::abs(YS - bcy[1]) + bw[1] * std::abs(XS - bcx[1]) + b0[1];
  H2 = bu[2] * std::abs(YS - bcy[2]) + bw[2] * std::abs(XS - bcx[2]) + b0[2];
}

// The instance's perspective weights w_k = b_k q_k / sum_j b_j q_j (sum >= qmin > 0:
// fast_setup), and with a box their spread m_k: weights()' interval contains
// w_k(r_k + H_k) - w_k(r_k) either side of w_k (w_k is increasing and concave in r_k:
// r q / (K + r q), K the other two terms), which is K H q / ((sum + H q) sum) >=
// K H q inv^2 (1 - H q inv) (1 / (1 + e) >= 1 - e), shrunk by its rounding.
void SceneOracle::FastSetup::persp_weights(double X, double Y, double H1, double H2, double& w1, double& w2,
                                           double& m1, double& m2) const {
  const double r1 = A[1] + Bx[1] * X + By[1] * Y, r2 = A[2] + Bx[2] * X + By[2] * Y;
  const double n0 = (A[0] + Bx[0] * X + By[0] * Y) * q[0];
  const double n1 = r1 * q[1], n2 = r2 * q[2];
  const double inv = 1 / (n0 + n1 + n2);
  w1 = n1 * inv, w2 = n2 * inv;
  m1 = H1, m2 = H2;
  if (boxed) {
    const double K1 = n0 + n2, K2 = n0 + n1, e1 = H1 * q[1] * inv, e2 = H2 * q[2] * inv;
    m1 = K1 * e1 * inv * (1 - e1) * (1 - 0x1p-40);
    m2 = K2 * e2 * inv * (1 - e2) * (1 - 0x1p-40);
    if (!(m1 >= 0 && m1 <= 1) || !(m2 >= 0 && m2 <= 1)) m1 = m2 = 0;  // weights lie in [0, 1]
  }
}

// The vertex values' spread in evaluate()'s products r_k (v_k - v_0): over r_k in [w - m, w + m]
// and a difference d +- rho, each end of the product lies at least m |d| + rho ||w| - m| beyond
// w d (the corners whose factors' signs agree); the m |d| part is the box term of the budget,
// the rho part is this, with w's error (delta, dw) taken off, plus v_0's own radius.
double SceneOracle::FastSetup::depth_spread(double X, double Y, double H1, double H2) const {
  if (!zspread) return 0;
  return zr[0] + std::max(std::abs(std::abs(A[1] + Bx[1] * X + By[1] * Y) - H1) - delta[1], 0.0) * zr[1] +
         std::max(std::abs(std::abs(A[2] + Bx[2] * X + By[2] * Y) - H2) - delta[2], 0.0) * zr[2];
}
void SceneOracle::FastSetup::spread_weights(double X, double Y, double w1, double w2, double m1, double m2,
                                            double& l1, double& l2) const {
  l1 = l2 = 0;
  if (!cspread) return;
  if (mode == 2) {
    l1 = std::max(std::abs(std::abs(w1) - m1) - dw, 0.0), l2 = std::max(std::abs(std::abs(w2) - m2) - dw, 0.0);
  } else {
    l1 = std::max(std::abs(std::abs(A[1] + Bx[1] * X + By[1] * Y) - m1) - delta[1], 0.0);
    l2 = std::max(std::abs(std::abs(A[2] + Bx[2] * X + By[2] * Y) - m2) - delta[2], 0.0);
  }
}

// Channel k's value, narrowed by the budget less the rounding bound: [lo, hi].
void SceneOracle::FastSetup::channel(int k, const PrimSetup& su, double X, double Y, double pos, double w1,
                                     double w2, double m1, double m2, double l1, double l2, double& lo,
                                     double& hi) const {
  const double v = mode == 1 ? F0[k] + Fx[k] * X + Fy[k] * Y : c0[k] + w1 * d1[k] + w2 * d2[k];
  double err = su.color_err0[k] + su.color_err_pos[k] * pos + m1 * std::abs(d1[k]) + m2 * std::abs(d2[k]);
  err += cr0[k] + l1 * cr1[k] + l2 * cr2[k];
  lo = v - err + slop[k], hi = v + err - slop[k];
}

// One fragment of a fast-class triangle (a MUST at a pixel of the draw's sure rectangle) on
// the pixel's single history; false when the history cannot be followed (an undecided depth
// test, a conversion the rounding bound leaves undecided).
//
// Why the history's intervals lie inside evaluate()'s: with v the instance's value computed here
// (|v - v_exact| <= slop) and err the budget, evaluate()'s interval contains
// [v_exact - err, v_exact + err], so it contains every value of [v - err + slop, v + err - slop]
// and, for each conversion C to stored units (monotone, each end a function of its own input:
// C([a, b]) = [L(a), U(b)]), C of evaluate()'s interval contains [L(v - err + slop),
// U(v + err - slop)] (also when err < slop: then this is the set C gives every value within
// slop of v, non-empty only where C is constant there).
bool SceneOracle::fast_apply(int pi, std::int32_t x, std::int32_t y, FastPixel& px) {
  const Prim& t = prims_[std::size_t(pi)];
  const FastSetup& f = fast_[std::size_t(pi)];
  const PrimSetup& su = setup_[std::size_t(pi)];
  const scene::Framebuffer& fbd = s_.framebuffer;
  const scene::State& st = s_.draws[std::size_t(t.draw)].state;
  const bool unorm8 = fbd.color == scene::ColorFormat::rgba8;
  const scene::DepthFormat df = fbd.depth;
  const double X = x, Y = y;
  const double pos = std::abs(x + 0.5) + std::abs(y + 0.5);
  const bool depth_on = df != scene::DepthFormat::none && st.depth && st.depth->test;
  // The barycentrics' spread over the candidate positions (box term), edges 1 and 2.
  double H1 = 0, H2 = 0;
  if (f.boxed) f.box_spread(su.box.S, X, Y, H1, H2);
  if (depth_on) {
    const double z = f.Z0 + f.Zx * X + f.Zy * Y;
    // fragment_depth's budget with |z| of the instance (<= the interval's magnitude).
    const double zmag = std::max(std::abs(z) - f.zslop, 0.0);
    const bool unorm_depth = df == scene::DepthFormat::d16 || df == scene::DepthFormat::d24;
    double err = f.zk * (zmag + f.zg2 * pos);  // fast_setup: fragment_depth's own terms
    err += unorm_depth ? f.zlsb : p_.depth_lsb_error * 0x1p-24 * zmag;
    // fragment_depth's bias and clamp, then step()'s conversion.
    const auto stored = [&](double l, double h) {
      Iv zz = Iv(l, h) + Iv(f.zbias);
      if (st.depth->clamp) zz = clamp(zz, f.zclamp_lo, f.zclamp_hi);
      return df == scene::DepthFormat::d32f ? to_float32(clamp(zz, 0, 1), p_.unorm)
                                            : to_unorm(zz, unorm_bits(df), p_.unorm);
    };
    // The depth plane over the barycentrics' spread: b_k in [b_k - H_k, b_k + H_k] (each
    // independently, as in fragment_depth's interval expression).
    err += H1 * std::abs(f.dz1) + H2 * std::abs(f.dz2);
    err += f.depth_spread(X, Y, H1, H2);
    const double lo = z - err + f.zslop, hi = z + err - f.zslop;
    Iv zs;
    if (!(unorm_depth && f.zbias == 0 && !st.depth->clamp &&
          quick_unorm(lo, hi, double((1u << unorm_bits(df)) - 1), false, p_.unorm, zs)))
      zs = convert_ends(stored, lo, hi);
    if (!(zs.lo <= zs.hi)) return false;
    bool pass = true, fail = false;
    compare_iv(st.depth->compare, zs, px.depth(), pass, fail);
    if (pass && fail) return false;
    ++envelope_stats.fast_fragments;
    if (!pass) return true;  // fails: the pixel keeps its state
    if (st.depth->write) px.set_depth(zs);
  } else {
    ++envelope_stats.fast_fragments;
  }
  const bool mask[4] = {st.write_mask.r, st.write_mask.g, st.write_mask.b, st.write_mask.a};
  if (f.mode == 3 && !st.blend) {
    for (int k = 0; k < 4; ++k)
      if (mask[k]) px.set_color(k, f.constant[k]);
    return true;
  }
  double w1 = 0, w2 = 0, m1 = H1, m2 = H2, l1, l2;
  if (f.mode == 2) f.persp_weights(X, Y, H1, H2, w1, w2, m1, m2);
  f.spread_weights(X, Y, w1, w2, m1, m2, l1, l2);
  const bool reference = p_.attribute_rounds_to_float;
  // base_color's rounding to float (reference), then step()'s conversion.
  const auto stored = [&](double l, double h) {
    Iv c(l, h);
    if (reference) c = to_float32(c, UnormRounding::nearest);
    return unorm8 ? to_unorm(c, 8, p_.unorm) : to_float32(c, UnormRounding::either_neighbour);
  };
  const auto narrowed = [&](int k, double& lo, double& hi) { f.channel(k, su, X, Y, pos, w1, w2, m1, m2, l1, l2, lo, hi); };
  std::array<Iv, 4> out;
  if (st.blend) {
    // Blending: the narrowed colour in the float domain (base_color's rounding to float under
    // the reference) over the history's stored colour, then step()'s conversion; blend_iv is
    // inclusion-isotone, so the result lies inside step()'s.
    std::array<Iv, 4> src = f.constant_f, dst;
    for (int k = 0; k < 4 && f.mode != 3; ++k) {
      double lo, hi;
      narrowed(k, lo, hi);
      if (!(lo <= hi)) return false;
      src[k] = Iv(lo, hi);
      if (reference) src[k] = to_float32(src[k], UnormRounding::nearest);
    }
    for (int k = 0; k < 4; ++k) dst[k] = px.color(k);
    const std::array<Iv, 4> b = blend_iv(*st.blend, src, dst, unorm8, p_.blend_lsb_error);
    for (int k = 0; k < 4; ++k) {
      if (!mask[k]) continue;
      const Iv c = unorm8 ? to_unorm(b[k], 8, p_.unorm)
                          : (b[k].finite() ? to_float32(b[k], UnormRounding::either_neighbour) : Iv::entire());
      if (!(c.lo <= c.hi)) return false;
      px.set_color(k, c);
    }
    return true;
  }
  for (int k = 0; k < 4; ++k) {
    if (!mask[k]) continue;
    double lo, hi;
    narrowed(k, lo, hi);
    if (unorm8 && quick_unorm(lo, hi, 255, reference, p_.unorm, out[k])) {
      if (!(out[k].lo <= out[k].hi)) return false;
      continue;
    }
    out[k] = convert_ends(stored, lo, hi);
    if (!(out[k].lo <= out[k].hi)) return false;
  }
  for (int k = 0; k < 4; ++k)
    if (mask[k]) px.set_color(k, out[k]);
  return true;
}

namespace {
// The range of a double expression over a block's integer pixels. a + bx X + by Y, evaluated as
// written: each operation is monotone in each operand (IEEE rounding is monotone) and bx, by
// keep their signs, so the value is monotone in X and in Y and its extremes lie at corners.
struct Span {
  double lo, hi;
};
inline Span plane_span(double a, double bx, double by, const PixelBox& b) {
  const double X0 = b.x0, X1 = b.x1 - 1, Y0 = b.y0, Y1 = b.y1 - 1;
  const double xl = bx >= 0 ? X0 : X1, xh = bx >= 0 ? X1 : X0;
  const double yl = by >= 0 ? Y0 : Y1, yh = by >= 0 ? Y1 : Y0;
  return {a + bx * xl + by * yl, a + bx * xh + by * yh};
}
inline double abs_lo(Span s) { return s.lo > 0 ? s.lo : (s.hi < 0 ? -s.hi : 0.0); }
inline double abs_hi(Span s) { return std::max(std::abs(s.lo), std::abs(s.hi)); }
// The range of a * b for a, b >= 0 ranges.
inline Span mul_nonneg(Span a, Span b) { return {a.lo * b.lo, a.hi * b.hi}; }
// max(| |v| - m | - d, 0) over v in V, m in M (the spread weights' form): a lower bound.
inline double spread_lo(Span V, Span M, double d) {
  const Span t{abs_lo(V) - M.hi, abs_hi(V) - M.lo};
  return std::max(abs_lo(t) - d, 0.0);
}

// The narrowed conversion of [l, h] to 0..M (fast_block): [L, U] with L at or above to_unorm's
// lower end of l and U at or below its upper end of h (nearest: floor(v M + 1/2); either
// neighbour: floor(v M), ceil(v M)), both moved inwards by `margin` (units of the stored value),
// which exceeds the expressions' own rounding (and, with the reference's rounding to float
// first, that rounding's 2^-25 of [0, 1], 255 * 2^-25 < 2^-17 on the UNORM8 scale). The result
// is a subset of the conversion's image (possibly empty near a boundary: then fast_apply decides
// the pixel), so the containment argument of fast_apply carries over. False: a NaN end.
// The rounding offset and the margin are added as one constant (an exact sum), the form the
// kernel's vector lanes compute (fast_kernel.inc); M < 2^31, so 32-bit truncation suffices.
inline bool narrow_unorm(double l, double h, double M, double margin, bool nearest, double& L, double& U) {
  const double lc = std::min(std::max(l, 0.0), 1.0), hc = std::min(std::max(h, 0.0), 1.0);
  // Both in [-margin, M + 1]: truncation is floor there (towards zero above -1).
  L = double(std::int32_t(lc * M + ((nearest ? 0.5 : 0.0) + margin)));
  const double b = hc * M + (nearest ? 0.5 - margin : -margin);
  U = double(std::int32_t(b));
  if (!nearest && U < b) U += 1;  // ceil (b >= -margin)
  return (l == l) & (h == h);
}

}  // namespace

// fast_apply's budgets over a block: every term evaluated with the per-pixel expression (same
// operations, same order) on bounds of its inputs over the block, so by the monotonicity of
// each operation the result is at most the per-pixel value at every pixel of the block. A
// smaller budget narrows the history to a subset, which stays admissible (envelope.hpp).
bool SceneOracle::FastSetup::block_budget(const PrimSetup& su, const PixelBox& b, BlockBudget& out) const {
  const double S = su.box.S;
  // pos = |x + 1/2| + |y + 1/2| (exact).
  const double pmin = abs_lo({b.x0 + 0.5, b.x1 - 1 + 0.5}) + abs_lo({b.y0 + 0.5, b.y1 - 1 + 0.5});
  // box_spread's H_k = bu |YS - cy| + bw |XS - cx| + b0 (bu, bw, b0 >= 0).
  Span H[3] = {{0, 0}, {0, 0}, {0, 0}};
  if (boxed) {
    const double XS0 = double(b.x0) * S + S / 2, XS1 = double(b.x1 - 1) * S + S / 2;
    const double YS0 = double(b.y0) * S + S / 2, YS1 = double(b.y1 - 1) * S + S / 2;
    for (int k = 1; k < 3; ++k) {
      const Span dy{YS0 - bcy[k], YS1 - bcy[k]}, dx{XS0 - bcx[k], XS1 - bcx[k]};
      H[k] = {bu[k] * abs_lo(dy) + bw[k] * abs_lo(dx) + b0[k], bu[k] * abs_hi(dy) + bw[k] * abs_hi(dx) + b0[k]};
    }
  }
  const Span r1 = plane_span(A[1], Bx[1], By[1], b), r2 = plane_span(A[2], Bx[2], By[2], b);
  if (depth_on) {
    const Span z = plane_span(Z0, Zx, Zy, b);
    const double zmag = std::max(abs_lo(z) - zslop, 0.0);
    double err = zk * (zmag + zg2 * pmin);
    err += zlsb;
    err += H[1].lo * std::abs(dz1) + H[2].lo * std::abs(dz2);
    if (zspread) err += zr[0] + spread_lo(r1, H[1], delta[1]) * zr[1] + spread_lo(r2, H[2], delta[2]) * zr[2];
    out.ez = err;
    if (!std::isfinite(err)) return false;
  }
  // The weights' spread m_k and the spread weights l_k.
  double m1 = H[1].lo, m2 = H[2].lo, l1 = 0, l2 = 0;
  if (mode == 1) {
    if (cspread) l1 = spread_lo(r1, H[1], delta[1]), l2 = spread_lo(r2, H[2], delta[2]);
  } else {
    // persp_weights: n_k = r_k q_k (q_k > 0), inv = 1 / (n0 + n1 + n2), w_k = n_k inv.
    const Span r0 = plane_span(A[0], Bx[0], By[0], b);
    const Span n0{r0.lo * q[0], r0.hi * q[0]}, n1{r1.lo * q[1], r1.hi * q[1]}, n2{r2.lo * q[2], r2.hi * q[2]};
    const Span sum{n0.lo + n1.lo + n2.lo, n0.hi + n1.hi + n2.hi};
    if (!(sum.lo > 0) || !std::isfinite(sum.hi)) return false;
    const Span inv{1 / sum.hi, 1 / sum.lo};
    const auto weight = [&](Span n) {
      return Span{n.lo >= 0 ? n.lo * inv.lo : n.lo * inv.hi, n.hi >= 0 ? n.hi * inv.hi : n.hi * inv.lo};
    };
    const Span w1 = weight(n1), w2 = weight(n2);
    Span M1{0, 0}, M2{0, 0};
    if (boxed) {
      // m_k = K_k e_k inv (1 - e_k) (1 - 2^-40), e_k = H_k q_k inv, K1 = n0 + n2, K2 = n0 + n1;
      // a pixel whose m1 or m2 leaves [0, 1] takes m1 = m2 = 0.
      const Span K1{n0.lo + n2.lo, n0.hi + n2.hi}, K2{n0.lo + n1.lo, n0.hi + n1.hi};
      const Span e1 = mul_nonneg({H[1].lo * q[1], H[1].hi * q[1]}, inv);
      const Span e2 = mul_nonneg({H[2].lo * q[2], H[2].hi * q[2]}, inv);
      bool valid = K1.lo >= 0 && K2.lo >= 0 && e1.hi <= 1 && e2.hi <= 1;
      if (valid) {
        const auto m = [&](Span K, Span e) {
          const Span one_minus{1 - e.hi, 1 - e.lo};
          const Span a = mul_nonneg(mul_nonneg(mul_nonneg(K, e), inv), one_minus);
          return Span{a.lo * (1 - 0x1p-40), a.hi * (1 - 0x1p-40)};
        };
        M1 = m(K1, e1), M2 = m(K2, e2);
        valid = M1.hi <= 1 && M2.hi <= 1;
      }
      if (!valid) {
        // Zeroed at some pixels: m_k in [0, 1].
        M1 = {0, 1}, M2 = {0, 1};
      }
    }
    m1 = M1.lo, m2 = M2.lo;
    if (cspread) l1 = spread_lo(w1, M1, dw), l2 = spread_lo(w2, M2, dw);
  }
  for (int k = 0; k < 4; ++k) {
    double err = su.color_err0[k] + su.color_err_pos[k] * pmin + m1 * std::abs(d1[k]) + m2 * std::abs(d2[k]);
    err += cr0[k] + l1 * cr1[k] + l2 * cr2[k];
    out.ec[std::size_t(k)] = err;
    if (!std::isfinite(err)) return false;
  }
  return true;
}

// The kernel (fast_block), compiled twice from one source: for the x86-64 baseline (SSE2) and,
// where the compiler can target it, for AVX2 (fast_block_wide; run where the CPU has it:
// kernel_isa()). Both compute the same values (FastPath tests compare them).
#define RP_KERNEL_NAME fast_block
#define RP_KERNEL_NS kernel_baseline
#define RP_KERNEL_AVX2 0
#include "oracles/fast_kernel.inc"
#undef RP_KERNEL_NAME
#undef RP_KERNEL_NS
#undef RP_KERNEL_AVX2
#if RP_WIDE_KERNEL
#pragma GCC push_options
#pragma GCC target("avx2")
#define RP_KERNEL_NAME fast_block_wide
#define RP_KERNEL_NS kernel_avx2
#define RP_KERNEL_AVX2 1
#include "oracles/fast_kernel.inc"
#undef RP_KERNEL_NAME
#undef RP_KERNEL_NS
#undef RP_KERNEL_AVX2
#pragma GCC pop_options
#else
template <int kMode, bool kDepth>
void SceneOracle::fast_block_wide(int pi, const PixelBox& b, FastPixel* band, std::int32_t y0, bool count,
                                  std::uint16_t mask) {
  fast_block<kMode, kDepth>(pi, b, band, y0, count, mask);
}
#endif

namespace {
bool cpu_has_avx2() {
#if RP_WIDE_KERNEL
  // Called from a static initialiser: the CPU model may not be set up yet (GCC's manual).
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2");
#else
  return false;
#endif
}
std::atomic<KernelIsa> g_kernel_isa{cpu_has_avx2() ? KernelIsa::avx2 : KernelIsa::baseline};
}  // namespace

bool kernel_isa_available(KernelIsa isa) { return isa == KernelIsa::baseline || cpu_has_avx2(); }
KernelIsa kernel_isa() { return g_kernel_isa.load(std::memory_order_relaxed); }
KernelIsa set_kernel_isa(KernelIsa isa) {
  if (!kernel_isa_available(isa)) isa = KernelIsa::baseline;
  g_kernel_isa.store(isa, std::memory_order_relaxed);
  return isa;
}

// The band is written for every pixel: keep a history in 48 bytes.
static_assert(sizeof(FastPixel) == 48);

FastPixel SceneOracle::clear_history() const {
  FastPixel init;
  for (int k = 0; k < 4; ++k) init.set_color(k, clear_.color[std::size_t(k)]);
  init.set_depth(clear_.depth);
  return init;
}

void SceneOracle::fast_band(std::int32_t y0, std::vector<FastPixel>& out, RowSpan* reach) {
  const std::int32_t W = std::int32_t(s_.framebuffer.width), H = std::int32_t(s_.framebuffer.height);
  out.resize(std::size_t(W) * kTile);
  const std::int32_t y1 = std::min(H, y0 + kTile);
  const int ty = y0 / kTile;
  const bool in_frame = y0 >= 0 && y0 < H;
  const auto intersect = [](PixelBox a, PixelBox b) {
    return PixelBox{std::max(a.x0, b.x0), std::max(a.y0, b.y0), std::min(a.x1, b.x1), std::min(a.y1, b.y1)};
  };
  // The rectangle of each binned primitive in its tile (what the pass below visits).
  const auto reach_of = [&](int tx, int i) {
    const Prim& t = prims_[std::size_t(i)];
    const DrawGeometry& g = geo_[std::size_t(t.draw)];
    const PixelBox tile{tx * kTile, y0, std::min(W, tx * kTile + kTile), y1};
    return intersect(intersect(tile, t.bbox), t.kind == PrimKind::point ? g.point_rect : g.rect_may);
  };
  const FastPixel init = clear_history();
  if (reach) {
    // Each row's span of pixels some primitive may reach; only those are filled (and read).
    for (std::int32_t y = y0; y < y0 + kTile; ++y) reach[y - y0] = {W, W};
    for (int tx = 0; tx < tiles_x_ && in_frame; ++tx)
      for (int i : bin(std::size_t(ty) * std::size_t(tiles_x_) + std::size_t(tx))) {
        const PixelBox R = reach_of(tx, i);
        if (R.empty()) continue;
        for (std::int32_t y = R.y0; y < R.y1; ++y) {
          RowSpan& r = reach[y - y0];
          if (r.x0 >= r.x1) r = {R.x0, R.x1};
          else r.x0 = std::min(r.x0, R.x0), r.x1 = std::max(r.x1, R.x1);
        }
      }
    for (std::int32_t y = y0; y < y1; ++y) {
      const RowSpan& r = reach[y - y0];
      if (r.x0 < r.x1) std::fill(out.begin() + std::ptrdiff_t(y - y0) * W + r.x0, out.begin() + std::ptrdiff_t(y - y0) * W + r.x1, init);
    }
  } else {
    for (std::int32_t y = y0; y < y1; ++y) std::fill_n(out.begin() + std::ptrdiff_t(y - y0) * W, W, init);
  }
  if (!in_frame) return;
  const bool wide = kernel_isa() == KernelIsa::avx2;
  const auto at = [&](std::int32_t x, std::int32_t y) -> FastPixel& { return out[std::size_t(y - y0) * std::size_t(W) + std::size_t(x)]; };
  for (int tx = 0; tx < tiles_x_; ++tx) {
    for (int i : bin(std::size_t(ty) * std::size_t(tiles_x_) + std::size_t(tx))) {
      const Prim& t = prims_[std::size_t(i)];
      const DrawGeometry& g = geo_[std::size_t(t.draw)];
      const PixelBox R = reach_of(tx, i);
      if (R.empty()) continue;
      const bool fast = fast_[std::size_t(i)].mode != 0;
      // A fast-class triangle capped only for culling: its history draws it where every
      // candidate covers (each candidate's verdict, before the cap).
      const bool uncapped = fast && t.cap_cull_only;
      // Pixels a primitive outside the fast class may cover go to evaluate().
      const FastSetup& fs = fast_[std::size_t(i)];
      const auto run_block = [&](const PixelBox& b, bool count, std::uint16_t m) {
        FastPixel* band = out.data();
        if (wide) {
          if (fs.mode == 1)
            fs.depth_on ? fast_block_wide<1, true>(i, b, band, y0, count, m) : fast_block_wide<1, false>(i, b, band, y0, count, m);
          else
            fs.depth_on ? fast_block_wide<2, true>(i, b, band, y0, count, m) : fast_block_wide<2, false>(i, b, band, y0, count, m);
        } else if (fs.mode == 1) {
          fs.depth_on ? fast_block<1, true>(i, b, band, y0, count, m) : fast_block<1, false>(i, b, band, y0, count, m);
        } else {
          fs.depth_on ? fast_block<2, true>(i, b, band, y0, count, m) : fast_block<2, false>(i, b, band, y0, count, m);
        }
      };

      const EdgeFilter& ef = edges_[std::size_t(i)];
      const double S = std::ldexp(1.0, p_.subpixel_bits);
      // A filtered verdict counted and capped as classify(_unbounded)'s.
      const auto counted = [&](Cover f, bool exact) {
        ++(exact ? coverage_stats.samples_exact : coverage_stats.samples_fast);
        return f == Cover::must && !uncapped && t.cap_may ? Cover::may : f;
      };
      const std::int64_t Si = std::int64_t(1) << p_.subpixel_bits;
      // classify(_unbounded)'s verdict at a pixel, the filtered test first.
      const auto sample_cover = [&](std::int32_t x, std::int32_t y, unsigned edges) {
        if (ef.ok && t.bbox.contains(x, y)) {
          // classify_unbounded's verdict: the filter's where it decides every edge, else the
          // exact evaluation of the edges it leaves undecided (EdgeFilter::sample_exact).
          bool exact;
          const Cover f =
              ef.sample_exact(t, std::int64_t(x) * Si + Si / 2, std::int64_t(y) * Si + Si / 2, p_, exact, edges);
          return counted(f, exact);
        }
        return (uncapped ? classify_unbounded(t, x, y, p_, coverage_stats) : classify(t, x, y, p_, coverage_stats)).cover;
      };
      // sample_cover's verdict from the pixel's filter state (EdgeFilter::block_states).
      const auto state_cover = [&](std::uint8_t st, std::int32_t x, std::int32_t y) {
        if (st & EdgeFilter::kSurelyOut) return counted(Cover::must_not, false);
        if (st == 0) return counted(Cover::must, false);
        bool exact = false;
        const Cover f = EdgeFilter::exact_edges(t, std::int64_t(x) * Si + Si / 2, std::int64_t(y) * Si + Si / 2, p_, st, exact);
        return counted(f, exact);
      };
      // The block's verdict (EdgeFilter::block: may where the filter does not apply); `edges`:
      // those it leaves open over b.
      const auto block_cover = [&](const PixelBox& b, unsigned& edges) {
        const Cover c = ef.block(b, S, edges);
        return c == Cover::must && !uncapped && t.cap_may ? Cover::may : c;
      };
      const auto visit = [&](const PixelBox& b, Cover block, unsigned edges) {
        if (block == Cover::must_not) return;
        if (fast && fs.block && block == Cover::must && g.rect_must.contains(b.x0, b.y0) &&
            g.rect_must.contains(b.x1 - 1, b.y1 - 1)) {
          run_block(b, true, 0);
          return;
        }
        // MUST pixels of a block of at most 4x4 go to fast_block together (one budget).
        const bool small = b.x1 - b.x0 <= 4 && b.y1 - b.y0 <= 4;
        std::uint16_t must = 0;
        // An undecided block's filter states, all its centres at once (EdgeFilter::block_states).
        std::uint8_t states[16];
        const bool by_states = block == Cover::may && small && ef.ok;
        if (by_states) ef.block_states(b, S, edges, states);
        for (std::int32_t y = b.y0; y < b.y1; ++y)
          for (std::int32_t x = b.x0; x < b.x1; ++x) {
            FastPixel& px = at(x, y);
            if (!px.single && px.may_prim < 0) continue;
            Cover c = block;
            if (c == Cover::may) {
              c = by_states && t.bbox.contains(x, y)
                      ? state_cover(states[(y - b.y0) * (b.x1 - b.x0) + (x - b.x0)], x, y)
                      : sample_cover(x, y, edges);
            } else if (fast) {
              ++coverage_stats.samples_fast;
            }
            if (c == Cover::must_not) continue;
            if (!px.single) {
              // A second MAY fragment after the pending one stays pending too (FastPixel::
              // may_next); a MUST one takes the pending ones in one chosen way and the pass
              // goes on (resolve_pending); anything else: evaluate() decides.
              if (fast && c == Cover::may && g.rect_must.contains(x, y) && px.may_next == 0 && i - px.may_prim < 32768) {
                px.may_next = std::int16_t(i - px.may_prim);
                continue;
              }
              if (c != Cover::must || !resolve_pending(px, x, y)) {
                px.may_prim = -1;
                continue;
              }
            }
            if (fast && c == Cover::may && g.rect_must.contains(x, y) && !px.chosen) {
              // The sample may or may not be covered: the history so far is the pixel's
              // without the fragment; the judge computes the one with it (may_alternative).
              px.single = false;
              px.may_prim = i;
              continue;
            }
            if (fast && fs.block && c == Cover::must && g.rect_must.contains(x, y)) {
              // Counted above.
              if (small) must |= std::uint16_t(1u << ((y - b.y0) * 4 + (x - b.x0)));
              else run_block(PixelBox{x, y, x + 1, y + 1}, false, 0);
              continue;
            }
            if (!fast || c != Cover::must || !g.rect_must.contains(x, y) || !fast_apply(i, x, y, px))
              px.single = false;
          }
        if (must) run_block(b, false, must);
      };
      if (t.kind != PrimKind::triangle) {
        visit(R, Cover::must, 7);  // not in the fast class: every pixel of its rectangle
        continue;
      }
      // The tile, its 8x8 quarters, their 4x4 blocks: each level tests only the edges its
      // parent left open; a decided block, or a 4x4 one, is visited.
      const auto descend = [&](auto& self, const PixelBox& r, unsigned edges, std::int32_t size) -> void {
        const Cover c = block_cover(r, edges);
        if (c != Cover::may || size <= 4) {
          visit(r, c, edges);
          return;
        }
        const std::int32_t h = size / 2;
        for (std::int32_t y = r.y0; y < r.y1; y += h)
          for (std::int32_t x = r.x0; x < r.x1; x += h)
            self(self, PixelBox{x, y, std::min(r.x1, x + h), std::min(r.y1, y + h)}, edges, h);
      };
      descend(descend, R, 7, kTile);
    }
  }
}

bool SceneOracle::resolve_pending(FastPixel& px, std::int32_t x, std::int32_t y) {
  if (px.single) return true;
  if (px.may_prim < 0) return false;
  if (px.may_next == 0) {
    px.single = true, px.may_prim = -1, px.chosen = true;  // the fragment not covering
    return true;
  }
  FastPixel first;
  if (!may_alternative(px, x, y, first, 0)) {
    px.may_prim = -1;
    return false;
  }
  px = first;  // the first alone
  px.chosen = true;
  return true;
}

bool SceneOracle::may_alternative(const FastPixel& before, std::int32_t x, std::int32_t y, FastPixel& out,
                                  int which) {
  if (before.may_prim < 0 || (which != 0 && (which != 1 || before.may_next <= 0))) return false;
  const std::int64_t prim = std::int64_t(before.may_prim) + (which ? before.may_next : 0);
  if (std::size_t(prim) >= prims_.size()) return false;
  out = before;
  out.single = true;
  out.may_prim = -1, out.may_next = 0;
  return fast_apply(int(prim), x, y, out);
}

void SceneOracle::fragments(std::int32_t x, std::int32_t y, const Relax& relax,
                            std::vector<PixelFragment>& out) {
  out.clear();
  if (x < 0 || y < 0 || x >= std::int32_t(s_.framebuffer.width) ||
      y >= std::int32_t(s_.framebuffer.height))
    return;
  const std::span<const int> bin = this->bin(std::size_t(y / kTile) * std::size_t(tiles_x_) + std::size_t(x / kTile));
  std::vector<EdgeKey>& keys = keys_;
  keys.clear();
  for (int i : bin) {
    const Prim& t = prims_[std::size_t(i)];
    const DrawGeometry& g = geo_[std::size_t(t.draw)];
    const PixelBox& rect = t.kind == PrimKind::point ? g.point_rect : g.rect_may;
    const bool relaxed = relax.all_coverage_may || relax.coverage_may_prim == i;
    SampleVerdict v;
    bool capped = false;
    if (!rect.contains(x, y)) {
      if (!relaxed) continue;
      v.cover = Cover::may;
      capped = true;
    } else {
      v = classify(t, x, y, p_, coverage_stats);
      // Outside the surely-inside rectangle (viewport bounds the device may round, scissor) a
      // device may drop the sample whatever the edges say: never MUST, and never one of a
      // shared-edge pair (both sides may lose it; seed huge-188: fractional viewport edge).
      if (t.kind == PrimKind::triangle && !g.rect_must.contains(x, y) && v.cover != Cover::must_not)
        v.cover = Cover::may, capped = true;
    }
    if (relaxed) {
      if (!t.bbox.contains(x, y) && !relaxed) continue;
      v.cover = Cover::may;
      capped = true;
    }
    if (v.cover == Cover::must_not) continue;
    PixelFragment f;
    f.prim = i;
    f.cover = v.cover;
    EdgeKey k{0, 0, false};
    if (v.cover == Cover::may && !capped && t.kind == PrimKind::triangle && t.stable && !t.wild &&
        !t.cap_may && std::popcount(unsigned(v.undecided_edges)) == 1) {
      const int e = std::countr_zero(unsigned(v.undecided_edges));
      k = {t.v[(e + 1) % 3].key, t.v[(e + 2) % 3].key, true};
      for (std::size_t j = 0; j < out.size(); ++j) {
        if (keys[j].pairable && out[j].pair < 0 && keys[j].from == k.to && keys[j].to == k.from) {
          const int id = int(envelope_stats.pairs % 32);
          // Pair ids are local to the pixel: count them here.
          int local = 0;
          for (const auto& o : out) local = std::max(local, o.pair + 1);
          if (local >= 32) break;
          (void)id;
          out[j].pair = local, out[j].role = 0;
          f.pair = local, f.role = 1;
          ++envelope_stats.pairs;
          k.pairable = false;
          break;
        }
      }
    }
    out.push_back(f);
    keys.push_back(k);
  }
  envelope_stats.fragments += out.size();
}

const std::array<Iv, 3>& SceneOracle::bary(int prim, std::int32_t x, std::int32_t y) {
  if (prim != memo_prim_ || x != memo_x_ || y != memo_y_) {
    memo_b_ = barycentrics(setup_[std::size_t(prim)].box, x, y);
    memo_prim_ = prim, memo_x_ = x, memo_y_ = y;
  }
  return memo_b_;
}

const std::array<Iv, 3>& SceneOracle::weights(int prim, std::int32_t x, std::int32_t y) {
  if (prim != memo_w_prim_ || x != memo_w_x_ || y != memo_w_y_) {
    const Prim& t = prims_[std::size_t(prim)];
    const std::array<Iv, 3>& b = bary(prim, x, y);
    if (s_.draws[std::size_t(t.draw)].state.interpolation == scene::Interpolation::perspective) {
      const Iv q0 = b[0] * t.v[0].inv_w, q1 = b[1] * t.v[1].inv_w, q2 = b[2] * t.v[2].inv_w;
      const Iv sum = q0 + q1 + q2;
      memo_w_ = {q0 / sum, q1 / sum, q2 / sum};
    } else {
      memo_w_ = b;
    }
    memo_w_prim_ = prim, memo_w_x_ = x, memo_w_y_ = y;
  }
  return memo_w_;
}

// One attribute of triangle `pi` at weights r: the interpolation envelope (docs/tolerances.md:
// attribute_ulps of the largest value and of the position-scaled gradient, the absolute error),
// the vertices' hull where the orientation is unstable, the polygon's hull for clipped pieces.
Iv SceneOracle::interpolate(int pi, const std::array<Iv, 3>& r, double pos, Iv v0, Iv v1, Iv v2, Iv poly) const {
  const Prim& t = prims_[std::size_t(pi)];
  const PrimSetup& su = setup_[std::size_t(pi)];
  Iv f = v0 + r[1] * (v1 - v0) + r[2] * (v2 - v0);
  if (!t.stable) f = hull(f, hull(hull(v0, v1), v2));
  const double g = (v1 - v0).mag() * su.grad[1] + (v2 - v0).mag() * su.grad[2];
  const double fmax = std::max({v0.mag(), v1.mag(), v2.mag()});
  const double err =
      p_.attribute_ulps * 0x1p-24 * (fmax + 2 * (g * su.wratio + 2 * fmax * su.wgrad) * pos) + p_.attribute_abs_error;
  f = widen(f, err);
  if (t.polygon) f = hull(f, widen(poly, err));
  return f;
}

// Phong: world position, normal and colour interpolated at the sample (the draw's
// interpolation, the attribute budget of docs/tolerances.md), the normal renormalised, lit.
std::array<Iv, 4> SceneOracle::phong_color(int pi, std::int32_t x, std::int32_t y) {
  const Prim& t = prims_[std::size_t(pi)];
  const scene::Draw& d = s_.draws[std::size_t(t.draw)];
  const std::array<Iv, 3> r = weights(pi, x, y);
  const double pos = std::abs(x + 0.5) + std::abs(y + 0.5);
  const auto interp = [&](Iv v0, Iv v1, Iv v2, Iv poly) { return interpolate(pi, r, pos, v0, v1, v2, poly); };
  // Pieces of clipped polygons: any triangulation, so the polygon's hull (poly_extra).
  std::array<Iv, 10> v;
  for (std::size_t k = 0; k < kLitSlots; ++k)
    v[k] = interp(t.v[0].extra[k], t.v[1].extra[k], t.v[2].extra[k], t.poly_extra[k]);
  for (int k = 0; k < 4; ++k) v[6 + k] = interp(t.v[0].color[k], t.v[1].color[k], t.v[2].color[k], t.poly_color[k]);
  // The reference's interpolated varyings are floats (FragmentBatch::var).
  if (p_.attribute_rounds_to_float)
    for (Iv& e : v)
      if (e.finite()) e = to_float32(e, UnormRounding::nearest);
  const ShaderPrecision pr = shader_precision(p_);
  const LightingIv lm = make_lighting_iv(s_, *d.shading, pr);
  const bool has_normals = d.vertices.normal.size() == d.vertices.position.size() ||
                           d.shading->normals == scene::NormalSource::average;
  const Iv3 P{v[0], v[1], v[2]};
  Iv3 N;
  if (has_normals) {
    N = normalize_iv({v[3], v[4], v[5]}, pr);
  } else {
    // No normals: the face normal of the primitive's world positions.
    const auto in = vertex_inputs(s_, d, p_);
    const auto& a = in[t.src[0]];
    const auto& bb = in[t.src[1]];
    const auto& c = in[t.src[2]];
    const Iv3 e1{bb[0] - a[0], bb[1] - a[1], bb[2] - a[2]}, e2{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    N = normalize_iv({e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]}, pr);
  }
  Iv3 ka, kd;
  Iv alpha(lm.material.alpha);
  for (int k = 0; k < 3; ++k) ka[k] = Iv(lm.material.ambient[k]), kd[k] = Iv(lm.material.diffuse[k]);
  if (d.vertices.color.size() == d.vertices.position.size()) {
    for (int k = 0; k < 3; ++k) ka[k] = kd[k] = v[6 + std::size_t(k)];
    alpha = alpha * v[9];
  }
  const Iv3 I = shade_iv(lm, P, N, ka, kd, pr);
  return {I[0], I[1], I[2], alpha};
}

// Textured draws: the texture function of the sampler's envelope at the sample (per sample
// where tex_coords bounds (s, t), with the LOD interval of tex_lod; else the draw's texel hull,
// texture_envelope.hpp) and the untextured (lit or vertex) colour, rounded to float like the
// shader's output.
std::array<Iv, 4> SceneOracle::fragment_color(int pi, std::int32_t x, std::int32_t y) {
  const Prim& t = prims_[std::size_t(pi)];
  const scene::Draw& d = s_.draws[std::size_t(t.draw)];
  if (!d.texture || t.wild) return base_color(pi, x, y);
  std::array<Iv, 4> c;
  const auto& th = tex_[std::size_t(t.draw)];
  if (!th) {
    c.fill(Iv::entire());
    return c;
  }
  std::array<Iv, 4> tex = th->hull;
  std::array<TexCoordBox, 6> boxes;
  if (const int n = tex_coords(pi, x, y, false, boxes); n > 0) {
    const Iv lambda = tex_lod(pi, x, y);
    bool any = false;
    for (int i = 0; i < n; ++i) {
      const auto e = sample_envelope(*th, boxes[std::size_t(i)].s, boxes[std::size_t(i)].t, p_, lambda);
      for (std::size_t k = 0; k < 4; ++k) tex[k] = any ? hull(tex[k], e[k]) : e[k];
      any = true;
    }
  }
  std::array<Iv, 4> f = base_color(pi, x, y);
  const bool fin = std::all_of(f.begin(), f.end(), [](Iv v) { return v.finite(); });
  if (!fin && d.texture->function != scene::TextureFunction::replace) {
    // A channel the fragment colour leaves unbounded stays unbounded.
    for (Iv& v : f)
      if (!v.finite()) v = Iv::entire();
  }
  c = apply_texture_function_iv(d.texture->function, tex, f);
  const bool reference = p_.attribute_rounds_to_float;
  for (int k = 0; k < 4; ++k) {
    Iv& v = c[std::size_t(k)];
    const bool depends = d.texture->function != scene::TextureFunction::replace;
    if (!v.finite() || !(v.lo <= v.hi) || (depends && !f[std::size_t(k)].finite())) {
      v = Iv::entire();
      continue;
    }
    // The shader's float arithmetic (a few operations): a few float ulps of the magnitude.
    v = widen(v, 0x1p-20 * (v.mag() + 1));
    v = to_float32(v, reference ? UnormRounding::nearest : UnormRounding::either_neighbour);
  }
  return c;
}

// The texture input (uv: (s, t, 0); another projector: its object position or normal) of a
// triangle's fragment at pixel (x, y), which may lie outside the triangle (a helper invocation
// of the quad: the interpolation extrapolates). Flat interpolation: the provoking vertex's
// input exactly (any draw). Smooth interpolation (lit or unlit draws): the texture slots of
// extra (kTexSlot, geometry.hpp) with the interpolation envelope of phong_color. False where
// not modelled (lines, points: the caller keeps the draw's texel hull). The reference
// rounds the fragment's own input to float, not a quad neighbour's (pipeline/shader.cpp
// evaluates those in double): `quad` admits both.
bool SceneOracle::tex_input(int pi, std::int32_t x, std::int32_t y, bool quad, std::array<Iv, 3>& in) {
  const Prim& t = prims_[std::size_t(pi)];
  const scene::Draw& d = s_.draws[std::size_t(t.draw)];
  if (t.kind != PrimKind::triangle || t.wild || !d.texture || !texture_inputs_complete(d)) return false;
  if (d.state.interpolation == scene::Interpolation::flat) {
    if (t.provoking >= d.vertices.position.size()) return false;
    texture_input(d, t.provoking, in);
    return true;
  }
  const std::array<Iv, 3> r = weights(pi, x, y);
  const double pos = std::abs(x + 0.5) + std::abs(y + 0.5);
  const std::size_t n = d.texture->projector.type == scene::ProjectorType::uv ? 2 : 3;
  in = {Iv(0), Iv(0), Iv(0)};
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t e = kTexSlot + k;
    Iv f = interpolate(pi, r, pos, t.v[0].extra[e], t.v[1].extra[e], t.v[2].extra[e], t.poly_extra[e]);
    if (p_.attribute_rounds_to_float && f.finite()) {
      const Iv rounded = to_float32(f, UnormRounding::nearest);
      f = quad ? hull(f, rounded) : rounded;
    }
    if (!f.finite() || !(f.lo <= f.hi)) return false;
    in[k] = f;
  }
  return true;
}

int SceneOracle::tex_coords(int pi, std::int32_t x, std::int32_t y, bool quad, std::array<TexCoordBox, 6>& out) {
  std::array<Iv, 3> in;
  if (!tex_input(pi, x, y, quad, in)) return 0;
  const scene::Projector& pr = s_.draws[std::size_t(prims_[std::size_t(pi)].draw)].texture->projector;
  return project_iv(pr.type, pr.axis, in, p_, out);
}

// lambda at a fragment: its 2x2 quad (pixels (2i, 2j) .. (2i+1, 2j+1)) gives the implicit
// derivatives, fine (per row / column) or coarse (one pair for the quad), so every difference
// across it is admitted: ds/dx in the hull of s(x0 + 1, y') - s(x0, y') over both rows y',
// ds/dy likewise over both columns, each from the (s, t) boxes at the quad's pixels (outside
// the triangle too: helper invocations extrapolate), widened by the device's float subtraction
// (shaders.adoc §Derivative Operations, textures.adoc §Scale Factor Operation). Flat inputs are
// the same in every invocation: zero derivatives. One lambda serves the whole quad (memoised).
Iv SceneOracle::tex_lod(int pi, std::int32_t x, std::int32_t y) {
  const Prim& t = prims_[std::size_t(pi)];
  const scene::Draw& d = s_.draws[std::size_t(t.draw)];
  const TextureDraw& td = *tex_[std::size_t(t.draw)];
  if (d.state.interpolation == scene::Interpolation::flat) return lod_interval(td, {Iv(0), Iv(0), Iv(0), Iv(0)}, p_);
  const std::int32_t x0 = x - (x & 1), y0 = y - (y & 1);
  if (lod_memo_.empty()) lod_memo_.resize(4096);
  const std::size_t slot = ((std::size_t(pi) * 0x9E3779B1u) ^ (std::size_t(std::uint32_t(y0)) * 0x85EBCA77u)) +
                           std::size_t(std::uint32_t(x0) >> 1);
  LodMemo& m = lod_memo_[slot & (lod_memo_.size() - 1)];
  if (m.prim == pi && m.qx == x0 && m.qy == y0) return m.lambda;
  TexCoordBox q[2][2];
  bool ok = true;
  for (int i = 0; i < 2 && ok; ++i)
    for (int j = 0; j < 2 && ok; ++j) {
      std::array<TexCoordBox, 6> b;
      const int n = tex_coords(pi, x0 + i, y0 + j, true, b);
      ok = n > 0;
      for (int k = 1; k < n; ++k) b[0].s = hull(b[0].s, b[std::size_t(k)].s), b[0].t = hull(b[0].t, b[std::size_t(k)].t);
      q[i][j] = b[0];
    }
  Iv lambda = Iv::entire();
  if (ok) {
    const double ulp = p_.attribute_rounds_to_float ? 0x1p-52 : 0x1p-23;  // the difference's rounding
    const auto diff = [&](Iv a, Iv b, Iv c, Iv e) {
      const Iv r = hull(a - b, c - e);
      return widen(r, ulp * r.mag() + 0x1p-126);
    };
    TexDerivatives D;
    D.dsdx = diff(q[1][0].s, q[0][0].s, q[1][1].s, q[0][1].s);
    D.dtdx = diff(q[1][0].t, q[0][0].t, q[1][1].t, q[0][1].t);
    D.dsdy = diff(q[0][1].s, q[0][0].s, q[1][1].s, q[1][0].s);
    D.dtdy = diff(q[0][1].t, q[0][0].t, q[1][1].t, q[1][0].t);
    lambda = lod_interval(td, D, p_);
  }
  m.prim = pi, m.qx = x0, m.qy = y0, m.lambda = lambda;
  return lambda;
}

std::array<Iv, 4> SceneOracle::base_color(int pi, std::int32_t x, std::int32_t y) {
  const Prim& t = prims_[std::size_t(pi)];
  const scene::Draw& d = s_.draws[std::size_t(t.draw)];
  std::array<Iv, 4> c;
  if (t.wild) {
    c.fill(Iv::entire());
    return c;
  }
  const bool reference = p_.attribute_rounds_to_float;
  if (d.shading && d.shading->model != scene::ShadingModel::unlit &&
      d.shading->model != scene::ShadingModel::gouraud) {
    const PrimSetup& su = setup_[std::size_t(pi)];
    if (su.flat_lit) c = su.lit;
    else if (t.kind == PrimKind::triangle) c = phong_color(pi, x, y);
    else {
      // Phong on lines and points: not modelled; lit RGB is in [0, 1], alpha (material alpha
      // times the interpolated vertex alpha, which a line may extrapolate) unbounded.
      c = {Iv(0, 1), Iv(0, 1), Iv(0, 1), Iv::entire()};
    }
    // Stored as float (the fragment's output).
    for (Iv& v : c) {
      if (!v.finite()) continue;
      v = to_float32(v, reference ? UnormRounding::nearest : UnormRounding::either_neighbour);
    }
    return c;
  }
  if (d.state.interpolation == scene::Interpolation::flat) {
    c = t.flat_color;
  } else if (t.kind == PrimKind::point) {
    // The vertex's values (primsrast.adoc §Basic Point Rasterization), delivered to the fragment
    // with the precision of any varying: the attribute budget (docs/tolerances.md; lavapipe
    // interpolates a point's outputs like a triangle's, about one ULP off).
    for (int k = 0; k < 4; ++k) {
      const Iv v0 = t.v[0].color[k];
      c[k] = v0.finite() ? widen(v0, p_.attribute_ulps * 0x1p-24 * v0.mag() + p_.attribute_abs_error) : v0;
      if (reference && c[k].finite()) c[k] = to_float32(c[k], UnormRounding::nearest);
    }
  } else if (t.kind == PrimKind::line) {
    // t = ((p_r - p_a).(p_b - p_a)) / |p_b - p_a|^2 at the fragment centre, not clamped
    // (primsrast.adoc §Basic Line Segment Rasterization): a fragment beyond an end point
    // extrapolates. Inside [0, 1] the hull of the end values bounds every interpolation.
    const Iv tt = line_parameter(t, x, y, p_.subpixel_bits);
    const bool persp = d.state.interpolation == scene::Interpolation::perspective;
    for (int k = 0; k < 4; ++k) {
      const Iv h = hull(t.v[0].color[k], t.v[1].color[k]);
      Iv f = h;
      if (!(tt.lo >= 0 && tt.hi <= 1)) {
        if (persp) {
          const Iv qa = (Iv(1) - tt) * t.v[0].inv_w, qb = tt * t.v[1].inv_w;
          f = hull(h, (qa * t.v[0].color[k] + qb * t.v[1].color[k]) / (qa + qb));
        } else {
          f = hull(h, t.v[0].color[k] + tt * (t.v[1].color[k] - t.v[0].color[k]));
        }
        if (!f.finite()) f = Iv::entire();
        else f = widen(f, p_.attribute_ulps * 0x1p-24 * f.mag());
      }
      c[k] = widen(f, p_.attribute_abs_error);
      if (reference && c[k].finite()) c[k] = to_float32(c[k], UnormRounding::nearest);
    }
  } else {
    const std::array<Iv, 3>& r = weights(pi, x, y);
    const PrimSetup& su = setup_[std::size_t(pi)];
    const double pos = std::abs(x + 0.5) + std::abs(y + 0.5);
    for (int k = 0; k < 4; ++k) {
      const Iv c0 = t.v[0].color[k];
      Iv f = c0 + r[1] * su.dcolor1[k] + r[2] * su.dcolor2[k];
      if (!t.stable) f = hull(f, hull(hull(t.v[0].color[k], t.v[1].color[k]), t.v[2].color[k]));
      const double err = su.color_err0[k] + su.color_err_pos[k] * pos;
      f = widen(f, err);
      if (t.polygon) f = hull(f, widen(t.poly_color[k], err));
      if (reference && f.finite()) f = to_float32(f, UnormRounding::nearest);
      c[k] = f;
    }
  }
  return c;
}

Iv SceneOracle::fragment_depth(int pi, std::int32_t x, std::int32_t y) {
  const Prim& t = prims_[std::size_t(pi)];
  const scene::Draw& d = s_.draws[std::size_t(t.draw)];
  const scene::DepthFormat df = s_.framebuffer.depth;
  if (t.wild) return Iv(0, 1);
  Iv z;
  if (t.kind == PrimKind::point) {
    z = t.v[0].z;
    if (d.state.depth && d.state.depth->bias) return Iv::entire();  // *may* apply (docs/spec-rules.md §4)
  } else if (t.kind == PrimKind::line) {
    z = hull(t.v[0].z, t.v[1].z);
    if (d.state.depth && d.state.depth->bias) return Iv::entire();
    // z is linear in t (primsrast.adoc §Basic Line Segment Rasterization), t unclamped.
    const Iv tt = line_parameter(t, x, y, p_.subpixel_bits);
    if (!(tt.lo >= 0 && tt.hi <= 1)) {
      z = hull(z, t.v[0].z + tt * (t.v[1].z - t.v[0].z));
      z = z.finite() ? widen(z, p_.depth_ulps * 0x1p-24 * z.mag()) : Iv::entire();
    }
  } else {
    const std::array<Iv, 3>& b = bary(pi, x, y);
    const PrimSetup& su = setup_[std::size_t(pi)];
    z = t.v[0].z + b[1] * su.dz1 + b[2] * su.dz2;
    if (!t.stable) z = hull(z, hull(hull(t.v[0].z, t.v[1].z), t.v[2].z));
    // Error budget: float plane equation anchored anywhere in the framebuffer (lavapipe: pixel
    // (0,0)): depth_ulps ULP of |z| + |dz/dx x| + |dz/dy y|, plus depth_lsb_error LSB.
    const double g = su.depth_g;
    const double pos = std::abs(x + 0.5) + std::abs(y + 0.5);
    double err = p_.depth_ulps * 0x1p-24 * (z.mag() + 2 * g * pos);
    if (df == scene::DepthFormat::d16 || df == scene::DepthFormat::d24)
      err += p_.depth_lsb_error * std::ldexp(1.0, -unorm_bits(df));
    else
      err += p_.depth_lsb_error * 0x1p-24 * z.mag();
    z = widen(z, err);
    // Pieces of clipped polygons: any triangulation (snapped differently) may be the device's.
    if (t.polygon) z = hull(z, widen(t.poly_z, err + 0x1p-12 * t.poly_z.width()));
    z = z + t.depth_bias;
  }
  if (d.state.depth && d.state.depth->clamp) {
    const scene::Viewport vp = scene::effective_viewport(s_);
    z = clamp(z, std::min(vp.min_depth, vp.max_depth), std::max(vp.min_depth, vp.max_depth));
  }
  return z;
}

PixelEnvelope SceneOracle::evaluate(std::int32_t x, std::int32_t y, const Relax& relax) {
  PixelEnvelope env;
  evaluate(x, y, relax, env);
  return env;
}

void SceneOracle::evaluate(std::int32_t x, std::int32_t y, const Relax& relax, PixelEnvelope& env) {
  const scene::Framebuffer& fbd = s_.framebuffer;
  const bool unorm8 = fbd.color == scene::ColorFormat::rgba8;
  const scene::DepthFormat df = fbd.depth;
  const bool has_depth = df != scene::DepthFormat::none;
  env.states.clear();
  fragments(x, y, relax, frags_);
  const std::vector<PixelFragment>& frags = frags_;
  // The clear state (the clear converts like a write: constructor).
  if (frags.empty()) {
    env.color = clear_.color, env.depth = clear_.depth, env.stencil = clear_.stencil;
    env.states.push_back(clear_);
    return;
  }
  Scenario init;
  init.color = clear_.color, init.depth = clear_.depth, init.stencil = clear_.stencil;
  // Scratch scenario lists, reused from pixel to pixel (evaluate is not re-entered).
  static thread_local std::vector<Scenario> cur, next;
  cur.assign(1, init);
  // One fragment through the fragment operations, every scenario of `cur` (in place).
  const auto step = [&](const PixelFragment& f, std::vector<Scenario>& cur) {
    const Prim& t = prims_[std::size_t(f.prim)];
    const scene::Draw& d = s_.draws[std::size_t(t.draw)];
    const scene::State& st = d.state;
    const std::array<Iv, 4> color = fragment_color(f.prim, x, y);
    const bool depth_on = has_depth && st.depth && st.depth->test;
    const bool depth_write = depth_on && st.depth->write;
    Iv zs;  // stored units
    if (depth_on || depth_write) {
      Iv z = fragment_depth(f.prim, x, y);
      const bool out_of_range = !(z.lo >= 0 && z.hi <= 1);
      if (df == scene::DepthFormat::d32f) {
        if (out_of_range && !p_.depth_clamps_out_of_range) zs = Iv::entire();
        else zs = to_float32(clamp(z, 0, 1), p_.unorm);
      } else {
        const int n = unorm_bits(df);
        if (out_of_range && !p_.depth_clamps_out_of_range)
          zs = Iv(0, double((1u << n) - 1));  // outside [0,1] on UNORM: undefined (docs/spec-rules.md §4)
        else zs = to_unorm(z, n, p_.unorm);
      }
    }
    // Alpha test verdict (GL semantics, reference clamped to [0,1]); ties MAY by the intervals.
    bool alpha_pass = true, alpha_fail = false;
    if (st.alpha_test) {
      Iv a = color[3];
      if (unorm8) a = clamp(a, 0, 1);
      if (!a.finite() && !(a.lo <= a.hi)) a = Iv::entire();
      const double ref = std::clamp(double(st.alpha_test->reference), 0.0, 1.0);
      compare_iv(st.alpha_test->compare, a, Iv(double(float(ref))), alpha_pass, alpha_fail);
      if (relax.alpha_may) alpha_pass = alpha_fail = true;
    }
    const bool stencil_on = fbd.stencil && st.stencil.has_value();
    next.clear();
    for (const Scenario& sc : cur) {
      // Coverage branches.
      bool can_cover = true, can_skip = f.cover == Cover::may;
      Scenario base = sc;
      if (f.pair >= 0 && relax.pairs != 0) {
        can_cover = relax.pairs == 1, can_skip = relax.pairs == 2;
      } else if (f.pair >= 0) {
        const std::uint32_t bit = 1u << f.pair;
        if (sc.decided & bit) {
          const bool first_took = sc.value & bit;
          const bool covers = f.role == 0 ? first_took : !first_took;
          can_cover = covers, can_skip = !covers;
        }
      }
      if (can_skip) {
        Scenario s2 = base;
        if (f.pair >= 0 && f.role == 0) s2.decided |= 1u << f.pair, s2.value &= ~(1u << f.pair);
        next.push_back(s2);
      }
      if (!can_cover) continue;
      if (f.pair >= 0 && f.role == 0) base.decided |= 1u << f.pair, base.value |= 1u << f.pair;
      // Alpha test.
      if (alpha_fail) next.push_back(base);  // discarded: unchanged (the pair is decided)
      if (!alpha_pass) continue;
      // Stencil test, per possible face.
      for (int face = 0; face < 2; ++face) {
        if (!(t.faces & (1u << face))) continue;
        if (!stencil_on && face == 1 && (t.faces & 1)) continue;  // faces only matter to stencil
        const scene::StencilFace* sf = nullptr;
        std::bitset<256> pass_set = base.stencil;
        if (stencil_on) {
          sf = face == 0 ? &st.stencil->front : &st.stencil->back;
          std::bitset<256> fail_set;
          pass_set.reset();
          const unsigned cm = sf->compare_mask & 0xff;
          for (unsigned v = 0; v < 256; ++v) {
            if (!base.stencil.test(v)) continue;
            if (compare_exact(sf->compare, sf->reference & cm, v & cm)) pass_set.set(v);
            else fail_set.set(v);
          }
          if (fail_set.any()) {
            Scenario s3 = base;
            s3.stencil = apply_stencil(fail_set, sf->fail, *sf);
            next.push_back(s3);
          }
          if (pass_set.none()) continue;
        }
        bool dpass = true, dfail = false;
        if (depth_on) {
          compare_iv(st.depth->compare, zs, base.depth, dpass, dfail);
          if (relax.depth_may) dpass = dfail = true;
        }
        if (dfail) {
          Scenario s4 = base;
          if (sf) s4.stencil = apply_stencil(pass_set, sf->depth_fail, *sf);
          next.push_back(s4);
        }
        if (!dpass) continue;
        Scenario s5 = base;
        if (sf) s5.stencil = apply_stencil(pass_set, sf->pass, *sf);
        if (depth_write) s5.depth = zs;
        // Colour: blend, convert, write mask.
        const std::array<Iv, 4> out = st.blend ? blend_iv(*st.blend, color, base.color, unorm8, p_.blend_lsb_error) : color;
        const bool mask[4] = {st.write_mask.r, st.write_mask.g, st.write_mask.b, st.write_mask.a};
        for (int c = 0; c < 4; ++c) {
          if (!mask[c]) continue;
          if (unorm8) s5.color[c] = to_unorm(out[c], 8, p_.unorm);
          // rgba32f: either neighbouring float under both profiles (the reference's float-rounded
          // varyings re-enter double arithmetic; a 1-ULP difference was measured, seed 2643).
          else s5.color[c] = out[c].finite() ? to_float32(out[c], UnormRounding::either_neighbour) : Iv::entire();
        }
        next.push_back(s5);
      }
    }
    // Deduplicate, then merge down to the cap.
    cur.clear();
    for (const Scenario& s : next) {
      bool dup = false;
      for (const Scenario& c : cur)
        if (same_state(c, s)) {
          dup = true;
          break;
        }
      if (!dup) cur.push_back(s);
    }
    while (cur.size() > std::size_t(kMaxScenarios)) {
      const Scenario last = cur.back();
      cur.pop_back();
      std::size_t best = 0;
      double best_w = INFINITY;
      for (std::size_t i = 0; i < cur.size(); ++i) {
        const double w = width_sum(merge(cur[i], last)) - width_sum(cur[i]);
        if (w < best_w) best_w = w, best = i;
      }
      cur[best] = merge(cur[best], last);
      ++envelope_stats.scenario_merges;
    }
  };
  // The edges (vertices) of one polygon drawn in polygon mode line (point) are one primitive:
  // the order in which a device rasterizes them, and so blends their fragments at a shared
  // pixel, is not specified (primsrast.adoc §Polygon Mode names no order; seed 3718: the
  // reference starts the clipped polygon's edge loop at another vertex). Every order of such a
  // group is a scenario; more than kMaxUnorderedGroup fragments: anything (sound).
  for (std::size_t i = 0; i < frags.size();) {
    const Prim& t = prims_[std::size_t(frags[i].prim)];
    std::size_t j = i + 1;
    if (t.kind != PrimKind::triangle)
      while (j < frags.size()) {
        const Prim& u = prims_[std::size_t(frags[j].prim)];
        if (u.draw != t.draw || u.prim != t.prim || u.kind == PrimKind::triangle) break;
        ++j;
      }
    if (j - i == 1) {
      step(frags[i], cur);
    } else if (j - i <= std::size_t(kMaxUnorderedGroup)) {
      std::vector<std::size_t> order(j - i);
      for (std::size_t k = 0; k < order.size(); ++k) order[k] = i + k;
      std::vector<Scenario> all;
      do {
        std::vector<Scenario> run = cur;
        for (std::size_t k : order) step(frags[k], run);
        all.insert(all.end(), run.begin(), run.end());
      } while (std::next_permutation(order.begin(), order.end()));
      cur.clear();
      for (const Scenario& sc : all) {
        bool dup = false;
        for (const Scenario& c : cur) dup = dup || same_state(c, sc);
        if (!dup) cur.push_back(sc);
      }
      while (cur.size() > std::size_t(kMaxScenarios)) {
        const Scenario last = cur.back();
        cur.pop_back();
        cur.front() = merge(cur.front(), last);
        ++envelope_stats.scenario_merges;
      }
    } else {
      Scenario any;
      any.color.fill(Iv::entire());
      any.depth = Iv::entire();
      any.stencil.set();
      cur = {any};
    }
    i = j;
  }
  for (const Scenario& c : cur) env.states.push_back({c.color, c.depth, c.stencil});
  env.color = cur[0].color;
  env.depth = cur[0].depth;
  env.stencil = cur[0].stencil;
  for (std::size_t i = 1; i < cur.size(); ++i) {
    for (int c = 0; c < 4; ++c) env.color[c] = hull(env.color[c], cur[i].color[c]);
    env.depth = hull(env.depth, cur[i].depth);
    env.stencil |= cur[i].stencil;
  }
}

}  // namespace rasterproof::oracles
