// The per-pixel envelope: every value a conformant device may leave in each pixel.
//
// Implements (DESIGN.md §5): for one pixel, the fragments of every primitive that MAY or MUST
// cover its centre (geometry.hpp), in draw order, each with its exact-interval colour, depth and
// alpha (vertex colour interpolation, depth plane, depth bias, the profile's error budgets:
// docs/tolerances.md), pushed through the fragment operations on a small set of scenarios: a
// scenario is one admissible history (colour and depth intervals in the attachment's stored
// units, the exact set of stencil values, and which side took each shared-edge sample). A MAY
// coverage, a depth or alpha test the intervals cannot decide, or a stencil set that both passes
// and fails, splits a scenario; two fragments whose only undecided edge is the same edge in
// opposite directions are a pair, and each scenario lets exactly one of them cover the sample
// (SPEC-NOTES §2). Beyond kMaxScenarios scenarios merge into their hull (sound, looser). The
// envelope is the hull of the final scenarios: per channel [lo, hi], depth [lo, hi], stencil set.
// Operations (fragops.adoc, framebuffer.adoc): alpha test (GL semantics, ties MAY), stencil test
// and ops with the back state for back-facing polygons, depth test with compare op and writes,
// blending with every factor and op (UNORM clamps), write masks, float -> UNORM either
// neighbour (spec) or round-to-nearest (reference profile).
//
// Lighting: lighting.hpp. Texturing: only the texel hull through the texture function
// (texture_envelope.hpp), not per sample yet.
// Does not implement: multisampling, sRGB, logic ops, depth bounds.
#pragma once

#include <array>
#include <bitset>
#include <cstdint>
#include <optional>
#include <vector>

#include "oracles/geometry.hpp"
#include "oracles/interval.hpp"
#include "oracles/profile.hpp"
#include "oracles/texture_envelope.hpp"
#include "scene/scene.hpp"

namespace rasterproof::oracles {

inline constexpr int kMaxScenarios = 32;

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
};

class SceneOracle {
 public:
  SceneOracle(const scene::Scene& s, const PrecisionProfile& p);

  const scene::Scene& scene() const { return s_; }
  const PrecisionProfile& profile() const { return p_; }
  const std::vector<Prim>& prims() const { return prims_; }
  // Textured draws: their colour is bounded only by the texel hull (texture_envelope.hpp), not
  // modelled per sample yet.
  const std::vector<int>& unmodelled_draws() const { return unmodelled_; }

  // Fragments at pixel (x, y) in draw order (with pairs marked).
  void fragments(std::int32_t x, std::int32_t y, const Relax& relax,
                 std::vector<PixelFragment>& out);
  PixelEnvelope evaluate(std::int32_t x, std::int32_t y, const Relax& relax = {});
  // The same into `out`, reusing its storage (the judge's loop).
  void evaluate(std::int32_t x, std::int32_t y, const Relax& relax, PixelEnvelope& out);
  // The colour / depth interval (float domain / depth units after bias) of a primitive's
  // fragment at the pixel, before any fragment operation (tests, reports).
  std::array<Iv, 4> fragment_color(int prim, std::int32_t x, std::int32_t y);
  Iv fragment_depth(int prim, std::int32_t x, std::int32_t y);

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
  std::vector<int> unmodelled_;
  int tiles_x_ = 0, tiles_y_ = 0;
  std::vector<std::vector<int>> bins_;
  std::vector<PixelFragment> scratch_;
  PixelState clear_;  // the framebuffer's clear values in stored units
};

}  // namespace rasterproof::oracles
