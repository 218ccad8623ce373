// The per-pixel envelope: every value a conformant device may leave in each pixel.
//
// Implements (docs/oracles.md): for one pixel, the fragments of every primitive that MAY or MUST
// cover its centre (geometry.hpp), in draw order, each with its exact-interval colour, depth and
// alpha (vertex colour interpolation, depth plane, depth bias, the profile's error budgets:
// docs/tolerances.md), pushed through the fragment operations on a small set of scenarios: a
// scenario is one admissible history (colour and depth intervals in the attachment's stored
// units, the exact set of stencil values, and which side took each shared-edge sample). A MAY
// coverage, a depth or alpha test the intervals cannot decide, or a stencil set that both passes
// and fails, splits a scenario; two fragments whose only undecided edge is the same edge in
// opposite directions are a pair, and each scenario lets exactly one of them cover the sample
// (docs/spec-rules.md §2). Beyond kMaxScenarios scenarios merge into their hull (sound, looser). The
// envelope is the hull of the final scenarios: per channel [lo, hi], depth [lo, hi], stencil set.
// Operations (fragops.adoc, framebuffer.adoc): alpha test (GL semantics, ties MAY), stencil test
// and ops with the back state for back-facing polygons, depth test with compare op and writes,
// blending with every factor and op (UNORM clamps), write masks, float -> UNORM either
// neighbour (spec) or round-to-nearest (reference profile).
//
// Lighting: lighting.hpp. Texturing (texture_envelope.hpp): per sample on filled triangles
// (lit or not, any projector and interpolation); the draw's texel hull through the texture
// function for lines, points, polygon modes line and point, and incomplete texture inputs; the
// texture format's range with anisotropic filtering (implementation-dependent).
// Does not implement: multisampling, sRGB, logic ops, depth bounds.
#pragma once

#include <array>
#include <bitset>
#include <cmath>
#include <limits>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "oracles/geometry.hpp"
#include "oracles/interval.hpp"
#include "oracles/profile.hpp"
#include "oracles/texture_envelope.hpp"
#include "scene/scene.hpp"

namespace rasterproof::oracles {

inline constexpr int kMaxScenarios = 32;
inline constexpr int kEnvelopeTile = 16;  // binning tile and fast-pass band height, pixels

// One admissible final state of a pixel.
struct PixelState {
  std::array<Iv, 4> color;  // stored units: rgba8 integers 0..255, rgba32f float values
  Iv depth;                 // stored units: d16/d24 integer k, d32f the float value
  std::bitset<256> stencil;
};

// The envelope of a pixel: the hull of its admissible states (what reports show), and the
// states themselves (what the judge checks: a value must fit one of them, which keeps the
// exactly-once rule of shared edges).
struct PixelEnvelope {
  std::array<Iv, 4> color;
  Iv depth;
  std::bitset<256> stencil;
  std::vector<PixelState> states;
};

// A fragment at one pixel: which primitive, with which coverage verdict.
struct PixelFragment {
  int prim = 0;  // index into SceneOracle::prims()
  Cover cover = Cover::must;
  int pair = -1;  // pair id at this pixel, or -1
  std::uint8_t role = 0;  // 0: first of its pair, 1: second
};

// What to relax when explaining a violation (judge.cpp): each relaxation admits more.
struct Relax {
  int coverage_may_prim = -1;   // this primitive's verdict becomes MAY (even MUST_NOT)
  bool all_coverage_may = false;
  bool depth_may = false;       // every depth test MAY pass or fail
  bool alpha_may = false;       // every alpha test MAY pass or fail
  bool stencil_any = false;     // the stencil plane is not judged
  int pairs = 0;                // shared-edge pairs: 0 exactly once, 1 both cover, 2 neither
  bool operator==(const Relax&) const = default;
};

struct EnvelopeStats {
  std::uint64_t fragments = 0, pairs = 0, scenario_merges = 0;
  std::uint64_t fast_fragments = 0;  // fragments applied by the fast pass (fast_band)
};

// One admissible history of a pixel from the fast pass (SceneOracle::fast_band), in stored
// units: integers below 2^24 (UNORM colour and depth) or float values (rgba32f, d32f), so
// floats hold them exactly (and half the memory of doubles: the pass writes every pixel).
struct FastPixel {
  std::array<float, 4> clo{}, chi{};
  float zlo = 0, zhi = 0;
  bool single = true;  // false: the pass could not follow this pixel; evaluate() decides it
  // Followed past pending MAY fragments in one chosen way (SceneOracle::resolve_pending): a
  // later MAY fragment is not left pending (it could be a chosen one's pair).
  bool chosen = false;
  // With may_prim >= 0 (a second pending MAY fragment): its primitive is may_prim + may_next.
  std::int16_t may_next = 0;
  // With single false: >= 0 when the pass stopped at one MAY fragment of this fast-class
  // triangle that nothing after it reached. The history above is then the pixel's without the
  // fragment (admissible: the sample not covered), and SceneOracle::may_alternative gives the
  // one with it; the judge tries both before evaluate().
  // With a second such fragment after it (may_next > 0) and nothing after that, the history
  // above is the pixel's before both, and the judge tries each of them alone (may_alternative
  // 0 and 1): exactly one of two MAY fragments covering the sample is always admissible (were
  // they a shared edge's pair, the one way it may be), neither or both not always.
  std::int32_t may_prim = -1;
  Iv color(int k) const { return {double(clo[std::size_t(k)]), double(chi[std::size_t(k)])}; }
  Iv depth() const { return {double(zlo), double(zhi)}; }
  // Rounded inwards should a value not be a float (a subset of a history stays admissible).
  static float in_lo(double v) {
    float f = float(v);
    return double(f) < v ? std::nextafter(f, std::numeric_limits<float>::infinity()) : f;
  }
  static float in_hi(double v) {
    float f = float(v);
    return double(f) > v ? std::nextafter(f, -std::numeric_limits<float>::infinity()) : f;
  }
  void set_color(int k, Iv v) { clo[std::size_t(k)] = in_lo(v.lo), chi[std::size_t(k)] = in_hi(v.hi); }
  void set_depth(Iv v) { zlo = in_lo(v.lo), zhi = in_hi(v.hi); }
};

// The fast pass's kernel (SceneOracle::fast_band) comes in two builds computing the same values:
// the x86-64 baseline's (SSE2) and an AVX2 one (GCC on x86-64), chosen at run time where the CPU
// has AVX2. Tests run both.
enum class KernelIsa { baseline, avx2 };
bool kernel_isa_available(KernelIsa isa);
KernelIsa kernel_isa();
// Selects the kernel for later fast passes (tests, benchmarks); an unavailable one selects the
// baseline. Returns the one selected.
KernelIsa set_kernel_isa(KernelIsa isa);

class SceneOracle {
 public:
  SceneOracle(const scene::Scene& s, const PrecisionProfile& p);

  const scene::Scene& scene() const { return s_; }
  const PrecisionProfile& profile() const { return p_; }
  const std::vector<Prim>& prims() const { return prims_; }
  // Textured draws whose colour is bounded only by the texel hull (texture_envelope.hpp): lines,
  // points, polygon modes line and point, incomplete texture inputs.
  const std::vector<int>& unmodelled_draws() const { return unmodelled_; }
  // Textured draws with anisotropic filtering: "implementation-dependent" (textures.adoc §Texel
  // Anisotropic Filtering), so their colour is bounded by the texture format's range alone.
  const std::vector<int>& format_bounded_draws() const { return format_bounded_; }

  // Fragments at pixel (x, y) in draw order (with pairs marked).
  void fragments(std::int32_t x, std::int32_t y, const Relax& relax,
                 std::vector<PixelFragment>& out);
  PixelEnvelope evaluate(std::int32_t x, std::int32_t y, const Relax& relax = {});
  // The same into `out`, reusing its storage (the judge's loop).
  void evaluate(std::int32_t x, std::int32_t y, const Relax& relax, PixelEnvelope& out);
  // The fragments the last evaluate() pushed through the fragment operations (its pixel, its
  // relaxation), in draw order: what fragments() would give there again.
  const std::vector<PixelFragment>& evaluated_fragments() const { return frags_; }
  // The colour / depth interval (float domain / depth units after bias) of a primitive's
  // fragment at the pixel, before any fragment operation (tests, reports).
  std::array<Iv, 4> fragment_color(int prim, std::int32_t x, std::int32_t y);
  Iv fragment_depth(int prim, std::int32_t x, std::int32_t y);

  // The fast pass (docs/oracles.md "Speed"). For the pixels of rows [y0, y0 + kEnvelopeTile)
  // (out: width x kEnvelopeTile, row-major; rows past the framebuffer are left untouched), in
  // primitive order like a renderer: where every fragment at a pixel is a MUST of a triangle in
  // the fast class (untextured, unlit / Gouraud / flat, no alpha or stencil test) and
  // every depth test is decided, one history of the pixel with its state contained in a state
  // of evaluate()'s envelope (the same scenario, narrower intervals: attribute and depth values
  // of the box-centre instance in plain doubles, less their rounding bound, with the same error
  // budget). A value inside it is inside the envelope; anything else goes to evaluate().
  void fast_band(std::int32_t y0, std::vector<FastPixel>& out) { fast_band(y0, out, nullptr); }
  // The same filling only, in each row y0 + k, the span reach[k] of pixels some primitive may
  // reach (x0 >= x1: none; the rest of the row is out of every primitive's reach: the clear
  // state, clear_history()), reach: kEnvelopeTile entries.
  struct RowSpan {
    std::int32_t x0 = 0, x1 = 0;
  };
  void fast_band(std::int32_t y0, std::vector<FastPixel>& out, RowSpan* reach);
  // The clear state as a fast-pass history.
  FastPixel clear_history() const;
  // For a band pixel with a pending MAY fragment (FastPixel::may_prim >= 0): its history with
  // the fragment, from the one without (`before`), in `out`; false where the pass cannot follow
  // it (then evaluate() decides the pixel).
  // A pixel with pending MAY fragments that a later MUST one reaches: its history in one
  // admissible way of taking them (one fragment: not covered; two: the first alone, exactly one
  // being admissible whether or not they pair), single and `chosen`, which the pass then
  // follows on (evaluate() decides should the target not lie in it); false where the pixel is
  // not followed (then its may_prim is -1).
  bool resolve_pending(FastPixel& px, std::int32_t x, std::int32_t y);
  // With two pending fragments (may_next > 0): `which` 0 applies the first alone, 1 the second.
  bool may_alternative(const FastPixel& before, std::int32_t x, std::int32_t y, FastPixel& out, int which = 0);
  const PixelState& clear_state() const { return clear_; }

  CoverageStats coverage_stats;
  EnvelopeStats envelope_stats;

 private:
  // Per-triangle constants of the interpolation envelope (computed once in the constructor).
  struct PrimSetup {
    BaryBox box;
    std::array<double, 4> color_err0{}, color_err_pos{};  // err = err0 + err_pos (|x|+|y|)
    double depth_g = 0;                                    // depth's gradient term
    double grad[3] = {}, wratio = 1;                       // |grad b_k|_1, max/min 1/w
    double wgrad = 0;  // sum_k |1/w_k - 1/w_0| |grad b_k|_1 / min 1/w (perspective; 0 otherwise)
    std::array<Iv, 4> dcolor1, dcolor2;                    // c1 - c0, c2 - c0
    Iv dz1, dz2;                                           // z1 - z0, z2 - z0
    bool flat_lit = false;                                 // flat lighting: lit once
    std::array<Iv, 4> lit;                                 // ... its colour
  };
  std::array<Iv, 4> phong_color(int prim, std::int32_t x, std::int32_t y);
  std::array<Iv, 4> base_color(int prim, std::int32_t x, std::int32_t y);  // untextured
  std::vector<std::optional<TextureDraw>> tex_;  // per draw (textured): texture_envelope.hpp
  // Texturing per sample (texture_envelope.hpp): the texture input at a pixel (`quad`: as a
  // neighbour in a derivative, unrounded too), its (s, t) boxes (0: not modelled) and lambda.
  bool tex_input(int prim, std::int32_t x, std::int32_t y, bool quad, std::array<Iv, 3>& in);
  int tex_coords(int prim, std::int32_t x, std::int32_t y, bool quad, std::array<TexCoordBox, 6>& out);
  Iv tex_lod(int prim, std::int32_t x, std::int32_t y);
  struct LodMemo {
    int prim = -1;
    std::int32_t qx = 0, qy = 0;
    Iv lambda;
  };
  std::vector<LodMemo> lod_memo_;  // per 2x2 quad, direct-mapped
  const std::array<Iv, 3>& bary(int prim, std::int32_t x, std::int32_t y);
  // The interpolation weights: bary, or perspective-corrected for perspective draws (memoized).
  const std::array<Iv, 3>& weights(int prim, std::int32_t x, std::int32_t y);
  Iv interpolate(int prim, const std::array<Iv, 3>& r, double pos, Iv v0, Iv v1, Iv v2, Iv poly) const;
  std::vector<PrimSetup> setup_;
  // The fast pass's per-triangle constants (fast_band): barycentrics of the box-centre
  // instance as planes in pixel indices, colour and depth planes, their rounding bounds.
  struct FastSetup {
    std::uint8_t mode = 0;  // 0: not in the fast class, 1: affine colour, 2: perspective, 3: constant
    bool depth_ok = false;  // the depth plane (and bias) is evaluable
    double A[3] = {}, Bx[3] = {}, By[3] = {};       // b_k = A + Bx x + By y
    std::array<double, 4> F0{}, Fx{}, Fy{};         // mode 1: the colour plane
    std::array<double, 4> c0{}, d1{}, d2{};         // mode 2: c0 + w1 d1 + w2 d2 (d1, d2: both)
    double q[3] = {};                               // mode 2: 1 / w per vertex
    std::array<double, 4> slop{};                   // rounding bound of the colour, per channel
    double Z0 = 0, Zx = 0, Zy = 0, zslop = 0, zbias = 0, dz1 = 0, dz2 = 0;
    double zclamp_lo = 0, zclamp_hi = 1;            // depth clamp: the viewport's depth range
    // barycentrics()' box term of edges 1, 2 at subpixel (X, Y), over D (candidate positions):
    // B_k = (bu |Y - cy| + bw |X - cx| + b0) / D
    bool boxed = false;
    double bu[3] = {}, bw[3] = {}, b0[3] = {}, bcx[3] = {}, bcy[3] = {};
    std::array<Iv, 4> constant;                     // mode 3: the fragment colour, stored units
    std::array<Iv, 4> constant_f;                   // ... before conversion (blending)
    // fast_block's case (modes 1 and 2, UNORM8 colour without blending, UNORM depth without bias
    // or clamp, or no depth test) and fast_apply's constants there.
    bool block = false, depth_on = false, depth_write = false;
    scene::CompareOp depth_op = scene::CompareOp::always;
    double zk = 0, zg2 = 0, zlsb = 0, zM = 0;       // depth budget: zk (|z| + zg2 pos) + zlsb (UNORM); 2^n - 1
    std::uint8_t mask = 0;                          // colour write mask, bit k: channel k
    // The vertex values' own uncertainty that evaluate()'s interval expressions carry (their
    // radii: v0 + b1 (v1 - v0) + b2 (v2 - v0) spans v +- (r0 + b1 r1 + b2 r2) for the
    // instance's b): zr for depth, cr0..cr2 per colour channel; delta / dw bound the error of the
    // instance's barycentrics / perspective weights (lower bounds of b and w use them).
    double zr[3] = {}, delta[3] = {}, dw = 0;
    bool zspread = false, cspread = false;          // some zr / cr nonzero
    // The pass's arithmetic shared by fast_apply and fast_block (envelope.cpp): the
    // barycentrics' box spread H at a pixel, the perspective weights w and their spread m, the
    // vertex values' spread in the depth budget, the lower bounds l of the weights that scale
    // the colours' spread, and one channel's narrowed ends.
    void box_spread(double S, double X, double Y, double& H1, double& H2) const;
    void persp_weights(double X, double Y, double H1, double H2, double& w1, double& w2, double& m1,
                       double& m2) const;
    double depth_spread(double X, double Y, double H1, double H2) const;
    void spread_weights(double X, double Y, double w1, double w2, double m1, double m2, double& l1,
                        double& l2) const;
    void channel(int k, const PrimSetup& su, double X, double Y, double pos, double w1, double w2, double m1,
                 double m2, double l1, double l2, double& lo, double& hi) const;
    std::array<double, 4> cr0{}, cr1{}, cr2{};
    // fast_block's budgets over a block of pixels: each a lower bound of the budget the
    // per-pixel arithmetic above computes at every pixel of the block (envelope.cpp). False:
    // not bounded here (a non-finite term, a weight sum not surely positive).
    struct BlockBudget {
      double ez = 0;               // depth
      std::array<double, 4> ec{};  // colour channels
    };
    bool block_budget(const PrimSetup& su, const PixelBox& b, BlockBudget& out) const;
  };
  std::vector<FastSetup> fast_;
  // The filtered edge tests' constants per primitive (geometry.hpp), for fast_band.
  std::vector<EdgeFilter> edges_;
  void fast_setup();
  bool fast_apply(int prim, std::int32_t x, std::int32_t y, FastPixel& px);
  // The fast pass over the pixels of b (each a MUST of the triangle inside the draw's sure
  // rectangle; with `mask`, only those whose bit (y - b.y0) * 4 + (x - b.x0) is set, b at most
  // 4x4), for FastSetup::block triangles; band: fast_band's rows from y0; count: add the pixels
  // to the coverage statistics (samples_fast).
  // fast_block_wide: the same kernel compiled for AVX2 (KernelIsa), the same values.
  template <int kMode, bool kDepth>
  void fast_block(int prim, const PixelBox& b, FastPixel* band, std::int32_t y0, bool count,
                  std::uint16_t mask);
  template <int kMode, bool kDepth>
  void fast_block_wide(int prim, const PixelBox& b, FastPixel* band, std::int32_t y0, bool count,
                       std::uint16_t mask);
  int memo_prim_ = -1;
  std::int32_t memo_x_ = 0, memo_y_ = 0;
  std::array<Iv, 3> memo_b_;
  int memo_w_prim_ = -1;
  std::int32_t memo_w_x_ = 0, memo_w_y_ = 0;
  std::array<Iv, 3> memo_w_;
  std::vector<PixelFragment> frags_;
  struct EdgeKey {
    std::uint64_t from, to;
    bool pairable;
  };
  std::vector<EdgeKey> keys_;
  const scene::Scene& s_;
  PrecisionProfile p_;
  std::vector<Prim> prims_;
  std::vector<int> prim_draw_;
  std::vector<DrawGeometry> geo_;
  std::vector<int> unmodelled_, format_bounded_;
  int tiles_x_ = 0, tiles_y_ = 0;
  // The primitives whose boxes meet tile t, in order: bin_prims_[bin_start_[t], bin_start_[t + 1]).
  std::vector<std::uint32_t> bin_start_;
  std::vector<int> bin_prims_;
  std::span<const int> bin(std::size_t t) const {
    return {bin_prims_.data() + bin_start_[t], bin_prims_.data() + bin_start_[t + 1]};
  }
  std::vector<PixelFragment> scratch_;
  PixelState clear_;  // the framebuffer's clear values in stored units
};

}  // namespace rasterproof::oracles
