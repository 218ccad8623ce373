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
// (lit or not, any projector and interpolation; an environment map's reflection vector:
// reflection_input), a nearest-filtered sample's candidate texels each a colour and scenario of
// its own (fragment_colors), points (polygon mode point too) and lines
// between their ends (any lambda); the draw's texel hull through the texture function for line
// fragments beyond the ends and incomplete texture inputs; the texture format's range with
// anisotropic filtering (implementation-dependent).
// Does not implement: multisampling itself (one sample: a multisampled scene is the resolve of
// its samples' oracles, multisample.hpp, each built with the attribute latitude), sRGB, logic ops,
// depth bounds.
#pragma once

#include <array>
#include <bitset>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "oracles/geometry.hpp"
#include "oracles/interval.hpp"
#include "oracles/lighting.hpp"
#include "oracles/profile.hpp"
#include "oracles/shadow.hpp"
#include "oracles/texture_envelope.hpp"
#include "oracles/vertex_setup.hpp"
#include "scene/scene.hpp"

namespace rasterproof::oracles {

inline constexpr int kMaxScenarios = 32;  // scenarios.hpp, cap_scenarios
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
// The envelope of each pass's colour of `s`, pass by pass (each pass's oracle sees the earlier
// passes' texels): per pixel the hull of its envelope's colour, in texel units.
PassTexels pass_envelopes(const scene::Scene& s, const PrecisionProfile& p);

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
  int pair = -1;          // pair id at this pixel, or -1
  std::uint8_t role = 0;  // 0: first of its pair, 1: second
  // The pair's rule: exactly one of the two covers the sample (the shared edge is the only
  // edge either leaves undecided, so the sample is inside the pair's union for every snapping),
  // or at most one (another edge is undecided too: the sample may lie outside both; the two
  // lie on either side of their common edge for every snapping of its shared vertices).
  bool at_most_one = false;
};

// What to relax when explaining a violation (judge_explain.cpp): each relaxation admits more.
struct Relax {
  int coverage_may_prim = -1;  // this primitive's verdict becomes MAY (even MUST_NOT)
  bool all_coverage_may = false;
  bool depth_may = false;     // every depth test MAY pass or fail
  bool alpha_may = false;     // every alpha test MAY pass or fail
  bool stencil_any = false;   // the stencil plane is not judged
  int pairs = 0;              // shared-edge pairs: 0 exactly once, 1 both cover, 2 neither
  bool texture_hull = false;  // a textured fragment's texture value: its draw's texel hull
  bool operator==(const Relax&) const = default;
};

struct EnvelopeStats {
  std::uint64_t fragments = 0, pairs = 0, scenario_merges = 0;
  std::uint64_t fast_fragments = 0;  // fragments applied by the fast pass (fast_band)
  // ... of them, Phong-lit ones whose colour is the instance's own codes (fast_phong_point)
  std::uint64_t fast_lit_instances = 0;
  std::uint64_t fast_tex_instances = 0;  // ... textured ones sampled as the instance (fast_tex_point)
  std::uint64_t fast_cut_fragments = 0;  // ... of pieces followed with their primitive's values (FastSetup::cut)
};

// One admissible history of a pixel from the fast pass (SceneOracle::fast_band), in stored
// units: integers below 2^24 (UNORM colour and depth) or float values (rgba32f, d32f), so
// floats hold them exactly (and half the memory of doubles: the pass writes every pixel).
class FastPixel {
 public:
  std::array<float, 4> clo{}, chi{};
  float zlo = 0, zhi = 0;
  bool single : 1 = true;  // false: the pass could not follow this pixel (SceneOracle::fast_histories)
  // Some fragment's colour is an instance's own codes (SceneOracle::fast_instance_codes): the
  // history's width says nothing of the envelope's (the judge leaves it out of the recorded widths).
  bool instance : 1 = false;
  Iv color(int k) const { return {double(clo[std::size_t(k)]), double(chi[std::size_t(k)])}; }
  Iv depth() const { return {double(zlo), double(zhi)}; }
  // MAY fragments the pass left pending at this pixel (0, 1 or 2; SceneOracle::fast_histories).
  int pending() const { return may_prim < 0 ? 0 : may_next > 0 ? 2 : 1; }
  // The same pending fragments and choices as `o` (the two kernels' outputs are compared).
  bool same_bookkeeping(const FastPixel& o) const {
    return chosen == o.chosen && may_next == o.may_next && may_prim == o.may_prim;
  }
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

 private:
  friend class SceneOracle;
  // The pass's bookkeeping of pending MAY fragments (fast_pass.cpp).
  // Followed past pending MAY fragments in one chosen way (SceneOracle::resolve_pending): a
  // later MAY fragment is not left pending (it could be a chosen one's pair).
  bool chosen = false;
  // With may_prim >= 0 (a second pending MAY fragment): its primitive is may_prim + may_next.
  std::int16_t may_next = 0;
  // With single false: >= 0 when the pass stopped at one MAY fragment of this fast-class
  // triangle that nothing after it reached. The history above is then the pixel's without the
  // fragment (admissible: the sample not covered), and may_alternative gives the one with it.
  // With a second such fragment after it (may_next > 0) and nothing after that, the history
  // above is the pixel's before both, and each of them alone is admissible (may_alternative 0
  // and 1): exactly one of two MAY fragments covering the sample is always admissible (were
  // they a shared edge's pair, the one way it may be), neither or both not always.
  std::int32_t may_prim = -1;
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

struct Scenario;       // scenarios.hpp
struct FragmentInput;  // scenarios.hpp

class SceneOracle {
 public:
  // A scene with passes (scene/passes.hpp): the envelope of its own draws, each pass texture's
  // texels the envelope of its pass's colour, pixel by pixel (pass_envelopes; `passes`: given by
  // the caller, as the pass oracles of pass_envelopes are).
  // `latitude`: how far (pixels, each axis) from the sample a device may evaluate a fragment's
  // attributes: a multisampled scene's sample oracles take the pixel's reach from the sample
  // (without sample shading an input may be interpolated anywhere within the pixel, shaders.adoc
  // §Interpolation Decorations; multisample.hpp): the interpolation weights range over that
  // square (weights_over_square), every other oracle 0 (one sample: its centre).
  SceneOracle(const scene::Scene& s, const PrecisionProfile& p, const PassTexels* passes = nullptr,
              double latitude = 0);
  ~SceneOracle();
  SceneOracle(const SceneOracle&) = delete;
  SceneOracle& operator=(const SceneOracle&) = delete;

  const scene::Scene& scene() const { return s_; }
  const PrecisionProfile& profile() const { return p_; }
  const std::vector<Prim>& prims() const { return prims_; }
  // Textured draws whose colour is bounded by the draw's texel hull at some fragments
  // (texture_envelope.hpp): incomplete texture inputs, and lines (polygon mode line too) beyond
  // their ends and where an end's outputs are undefined; lines sample any lambda in [min_lod,
  // max_lod]. Points and filled triangles are bounded per sample.
  const std::vector<int>& unmodelled_draws() const { return unmodelled_; }
  // Textured draws with anisotropic filtering: "implementation-dependent" (textures.adoc §Texel
  // Anisotropic Filtering), so their colour is bounded by the texture format's range alone.
  const std::vector<int>& format_bounded_draws() const { return format_bounded_; }

  // Fragments at pixel (x, y) in draw order (with pairs marked).
  void fragments(std::int32_t x, std::int32_t y, const Relax& relax, std::vector<PixelFragment>& out);
  PixelEnvelope evaluate(std::int32_t x, std::int32_t y, const Relax& relax = {});
  // The same into `out`, reusing its storage (the judge's loop).
  void evaluate(std::int32_t x, std::int32_t y, const Relax& relax, PixelEnvelope& out);
  // The fragments the last evaluate() pushed through the fragment operations (its pixel, its
  // relaxation), in draw order: what fragments() would give there again.
  const std::vector<PixelFragment>& evaluated_fragments() const { return frags_; }
  // The colour / depth interval (float domain / depth units after bias) of a primitive's
  // fragment at the pixel, before any fragment operation (tests, reports).
  std::array<Iv, 4> fragment_color(int prim, std::int32_t x, std::int32_t y);
  // The same, one colour per discrete texel value the sample may take (at most
  // TexelCandidates::kMax; their hull is fragment_color's); the count.
  int fragment_colors(int prim, std::int32_t x, std::int32_t y,
                      std::array<std::array<Iv, 4>, TexelCandidates::kMax>& out);
  Iv fragment_depth(int prim, std::int32_t x, std::int32_t y);

  // The fast pass (docs/oracles.md "Speed"). For the pixels of rows [y0, y0 + kEnvelopeTile)
  // (out: width x kEnvelopeTile, row-major; rows past the framebuffer are left untouched), in
  // primitive order like a renderer: where every fragment at a pixel is a MUST of a triangle in
  // the fast class (unlit / Gouraud / flat, Phong-lit, textured as the instance: fast_pass.hpp;
  // no alpha or stencil test) and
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
  // The target's colours, RGBA8 row-major at the scene's width (null: none), which later fast
  // passes aim at where they may choose among subsets of the envelope (a Phong-lit fragment's
  // instance, fast_phong_point). Kept by pointer: it must outlive the passes.
  void set_fast_hint(const std::uint8_t* rgba8) { hint8_ = rgba8; }
  // The histories of band pixel `px` at (x, y) that the judge tries when the target's value is
  // not inside px itself: with pending MAY fragments (FastPixel::pending), px without them and
  // each admissible way of taking them the pass can follow, pointed to by `out` (those it builds
  // in `scratch`); returns how many, 0 where evaluate() must decide the pixel.
  int fast_histories(const FastPixel& px, std::int32_t x, std::int32_t y, FastPixel (&scratch)[2],
                     const FastPixel* (&out)[2]);
  const PixelState& clear_state() const { return clear_; }
  // Texturing per sample (texture_envelope.hpp) of primitive `prim` at pixel (x, y) (`quad`: as a
  // neighbour in a derivative, unrounded too): its (s, t) boxes (returns how many; 0: not
  // modelled, the draw's texel hull) and its quad's lambda.
  int tex_coords(int prim, std::int32_t x, std::int32_t y, bool quad, std::array<TexCoordBox, 6>& out);
  Iv tex_lod(int prim, std::int32_t x, std::int32_t y);

  CoverageStats coverage_stats;
  EnvelopeStats envelope_stats;

 private:
  // The constructor's steps, in order (envelope_setup.cpp).
  void collect_prims();
  void classify_textured_draws();
  void set_depth_bias();
  void interpolation_setup();
  void lighting_setup();
  void phong_setup(int prim);
  void set_clear_state();
  void bin_prims();
  // evaluate()'s steps (envelope.cpp): one fragment's inputs to the fragment operations, the
  // operations on every scenario, a polygon-mode group's fragments in every order.
  FragmentInput fragment_input(const PixelFragment& f, std::int32_t x, std::int32_t y, const Relax& relax);
  static void take_candidate(FragmentInput& in, int i, bool unorm8, const Relax& relax);
  void apply_fragment(const PixelFragment& f, std::int32_t x, std::int32_t y, const Relax& relax,
                      std::vector<Scenario>& cur);
  std::size_t unordered_group_end(std::size_t i) const;
  void apply_unordered(std::size_t i, std::size_t j, std::int32_t x, std::int32_t y, const Relax& relax,
                       std::vector<Scenario>& cur);
  // Per-triangle constants of the interpolation envelope (computed once in the constructor).
  struct PrimSetup {
    BaryBox box;
    std::array<double, 4> color_err0{}, color_err_pos{};  // err = err0 + err_pos (|x|+|y|)
    std::array<double, 4> color_g{};     // |grad colour|_1 per pixel (times wratio): Prim::clip_shift's factor
    std::array<double, 4> color_grad{};  // color_g plus the 1/w variation's term: a perspective value's gradient
    double depth_g = 0;                  // depth's gradient term
    double grad[3] = {}, wratio = 1;     // |grad b_k|_1, max/min 1/w
    double wgrad = 0;                    // sum_k |1/w_k - 1/w_0| |grad b_k|_1 / min 1/w (perspective; 0 otherwise)
    std::array<Iv, 4> dcolor1, dcolor2;  // c1 - c0, c2 - c0
    Iv dz1, dz2;                         // z1 - z0, z2 - z0
    bool flat_lit = false;               // flat lighting: lit once
    std::array<Iv, 4> lit;               // ... its colour
    Iv3 face_normal;                     // Phong without vertex normals: the unit face normal
    // Pieces a device that clips at the view volume's x / y planes may draw this triangle as
    // (sliver_setup): triangles of three vertices of the triangle's polygon inside the viewport
    // whose barycentric gradients exceed the triangle's own. A device fits its attribute planes
    // to such a piece, and the fit's float rounding grows with sum_k |grad b_k|_1 of the piece
    // (docs/tolerances.md, "Slivers of a polygon clipped at the view volume").
    struct Sliver {
      std::array<double, 6> xy{};  // window positions of the three vertices, pixels
      double margin = 0;           // pixels: how far a device's piece may lie from xy
      double grad = 0;             // sum_k |grad b_k|_1 per pixel (infinite: may be degenerate)
      double reach = 0;            // |x| + |y| of its farthest vertex (a plane's origin)
    };
    std::vector<Sliver> slivers;
    // With slivers: the ranges over the vertices of each colour channel, of 1/w (and its least
    // value) and of z.
    std::array<double, 4> color_range{};
    double inv_w_range = 0, inv_w_min = 1;
    double z_range = 0;
  };
  // The largest Sliver::grad of `prim`'s slivers that may hold pixel (x, y)'s centre (0: none),
  // and its reach.
  double sliver_grad(int prim, std::int32_t x, std::int32_t y, double& reach) const;
  // The widening that sliver's plane fit needs for a value whose vertex values span `range`
  // (largest magnitude fmax), in ULP `ulps` (sliver_grad's budget; 0 where no sliver holds the
  // sample, infinite where one may be degenerate).
  double sliver_budget(int prim, std::int32_t x, std::int32_t y, double range, double fmax, bool perspective,
                       double ulps) const;
  void sliver_setup(std::size_t prim, PrimSetup& su);
  std::array<Iv, 4> phong_color(int prim, std::int32_t x, std::int32_t y);
  // phong_color's lighting of its ten varyings (and a bump-mapped draw's uv and tangent, `bump`:
  // s, t, T), and a lit colour rounded to the shader's float output (envelope.cpp).
  std::array<Iv, 4> phong_lit(int prim, std::array<Iv, 10> v, const std::array<Iv, 5>* bump = nullptr) const;
  Iv3 bumped_normal(int draw, const Iv3& N, std::array<Iv, 5> b) const;
  std::array<Iv, 4> lit_output(std::array<Iv, 4> c) const;
  std::array<Iv, 4> textured_output(const scene::Draw& d, const std::array<Iv, 4>& tex, std::array<Iv, 4> f) const;
  // Lit draws' constants (lighting_setup): the shader's precision, each lit draw's lights and
  // material (empty for other draws).
  ShaderPrecision shader_pr_;
  std::vector<LightingIv> lighting_;
  std::array<Iv, 4> base_color(int prim, std::int32_t x, std::int32_t y);  // untextured
  std::vector<std::optional<TextureDraw>> tex_;                            // per draw (textured): texture_envelope.hpp
  // A bump-mapped draw's heights, texel step and scale (bump.hpp), set up once.
  struct BumpDraw {
    TextureDraw heights;
    std::array<float, 2> step{};
    double scale = 0;
  };
  std::vector<std::optional<BumpDraw>> bump_;  // per draw (bump-mapped)
  // A shadow-mapped draw's depth texture, matrix and bias (shadow.hpp), set up once; none: the
  // visibility is either (shadow_visibility).
  std::vector<std::optional<ShadowDraw>> shadow_;  // per draw (shadow-mapped)
  Iv shadow_visibility(int draw, const Iv3& P) const;
  double latitude_ = 0;                 // attribute evaluation latitude, pixels (constructor)
  PassTexels own_passes_;               // the scene's passes' texels
  const PassTexels* passes_ = nullptr;  // own_passes_ or the caller's
  // Texturing per sample: the texture input at a pixel (public: tex_coords, tex_lod).
  bool tex_input(int prim, std::int32_t x, std::int32_t y, bool quad, std::array<Iv, 3>& in);
  bool reflection_input(int prim, std::int32_t x, std::int32_t y, bool quad, std::array<Iv, 3>& in);
  bool local_viewer_ = false;  // the scene's eye (eye_iv), for environment maps' reflection vector
  Iv3 eye_{Iv(0), Iv(0), Iv(0)};
  struct LodMemo {
    int prim = -1;
    std::int32_t qx = 0, qy = 0;
    Iv lambda;
  };
  std::vector<LodMemo> lod_memo_;  // per 2x2 quad, direct-mapped
  bool texture_hull_ = false;      // evaluate()'s Relax::texture_hull, while it runs
  const std::array<Iv, 3>& bary(int prim, std::int32_t x, std::int32_t y);
  // The interpolation weights: bary, or perspective-corrected for perspective draws (memoized).
  const std::array<Iv, 3>& weights(int prim, std::int32_t x, std::int32_t y);
  std::array<Iv, 3> interpolation_weights(const Prim& t, const std::array<Iv, 3>& b, bool perspective, Iv* sum) const;
  std::array<Iv, 3> weights_over_square(int prim, std::int32_t x, std::int32_t y, bool perspective) const;
  Iv interpolate(int prim, std::int32_t x, std::int32_t y, const std::array<Iv, 3>& r, Iv v0, Iv v1, Iv v2, Iv poly,
                 double poly_err, int slot) const;
  // One attribute's per-triangle terms of interpolate(): the vertex differences, the vertices'
  // hull, and the parts of the error budget that do not depend on the pixel.
  // Pieces of clipped polygons: `poly` the polygon's hull of the value and `poly_err` its widest
  // vertex error (a triangulated piece's widening: envelope.cpp, polygon_value).
  // `slot`: which value it is, for a piece that takes its primitive's own value at the sample
  // (Prim::cut_index, cut_value): an extra slot (0 .. kExtraSlots - 1), kCutColourSlot + a colour
  // channel, or -1.
  struct AttrPlane {
    Iv v0, d1, d2, hull, poly;
    double fmax = 0, G = 0, tail = 0, poly_err = 0;
    int slot = -1;
  };
  static constexpr int kCutColourSlot = 16;
  AttrPlane attr_plane(int prim, Iv v0, Iv v1, Iv v2, Iv poly, double poly_err, int slot) const;
  Iv interpolate(int prim, const AttrPlane& a, const std::array<Iv, 3>& r, std::int32_t x, std::int32_t y) const;
  // interpolate()'s least widening of a value of magnitude up to `fmax` and gradient sum `G` at
  // pos = |x| + |y| (the attribute budget, docs/tolerances.md); the fast pass's Phong histories
  // take it from here too, so both compute it alike.
  double attribute_budget(double fmax, double G, double pos) const {
    return p_.attribute_ulps * 0x1p-24 * (fmax + 2 * G * pos) + p_.attribute_abs_error;
  }
  // The primitive's own perspective-correct value `slot` within Prim::cut_shift of the centre of
  // pixel (x, y), from the original vertices of a piece with Prim::cut_index, and how far a
  // device's cut vertex's value may lie off it (`err`); false where it is not bounded.
  bool cut_value(int prim, int slot, std::int32_t x, std::int32_t y, Iv& out, double& err) const;
  // The slot interpolate() takes cut_value for: none (-1) for a helper invocation (`quad`: the
  // value at a pixel of the fragment's 2x2 quad, for derivatives). cut_value's bound holds where
  // the device's triangle holds the sample (its point is a convex combination of the device
  // vertices' errors); a helper may lie outside that triangle, whose extrapolation magnifies
  // them, so it takes the piece's own interpolation.
  static int cut_slot(bool quad, int slot) { return quad ? -1 : slot; }
  bool cut_weights(const Prim& t, const DrawGeometry::CutSource& c, std::int32_t x, std::int32_t y,
                   std::array<std::array<Iv, 2>, 4>& w) const;
  // cut_value's weights at the last pixel asked (memoized: every value of a piece at a pixel
  // shares them), and the scene's viewport.
  struct CutWeights {
    int prim = -1;
    std::int32_t x = 0, y = 0;
    bool ok = false;
    std::array<std::array<Iv, 2>, 4> w{};
  };
  mutable CutWeights cut_memo_;
  setup::ViewportIv cut_viewport_{};
  // Phong triangles' ten attributes (kLitSlots world position and normal, then the colour),
  // once a triangle (lighting_setup); empty where the scene has none.
  std::vector<std::array<AttrPlane, 10>> phong_planes_;
  std::vector<PrimSetup> setup_;
  // The fast pass's per-triangle constants (fast_band): fast_pass.hpp.
  struct FastSetup;
  std::vector<FastSetup> fast_;
  // Phong-lit triangles of the fast class (FastSetup::phong indexes it): fast_pass.hpp.
  struct FastVaryings;
  std::vector<FastVaryings> varyings_fast_;
  // The lit colour of a Phong-lit fast-class triangle's MUST fragment at (x, y) from its
  // narrowed varyings, as base_color outputs it; false where they cannot be narrowed.
  bool fast_phong_color(int prim, std::int32_t x, std::int32_t y, std::array<Iv, 4>& out) const;
  // The same triangle's instance lit in doubles (lighting_point.hpp) and converted to UNORM8
  // without blending: the codes every value within its error bound converts to, set on `px`
  // where they hold the hint's value at (x, y); false otherwise (px untouched).
  bool fast_phong_point(int prim, std::int32_t x, std::int32_t y, const scene::State& st, FastPixel& px) const;
  // A textured fast-class triangle's instance sampled in doubles (sample_point), the same way.
  bool fast_tex_point(int prim, std::int32_t x, std::int32_t y, const scene::State& st, FastPixel& px);
  // Their common end: an instance's output colour, each channel admitted between an upper bound
  // zl of its least value and a lower bound zh of its greatest, as codes.
  bool fast_instance_codes(const std::array<double, 4>& zl, const std::array<double, 4>& zh, std::int32_t x,
                           std::int32_t y, const scene::State& st, FastPixel& px) const;
  // The target's UNORM8 colours (set_fast_hint): the fast pass aims the subsets it may choose at
  // them. Any subset of evaluate()'s envelope is admissible, so the hint changes no verdict.
  const std::uint8_t* hint8_ = nullptr;
  // A fast-class fragment's colour (float domain, base_color's output) written on the history:
  // the blend over the history's colour where the draw blends, then step()'s conversion, under
  // the write mask; false where a channel is empty.
  bool fast_write(FastPixel& px, const scene::State& st, const std::array<Iv, 4>& src) const;
  // A pixel with pending MAY fragments that a later MUST one reaches: its history in one
  // admissible way of taking them (one fragment: not covered; two: the first alone, exactly one
  // being admissible whether or not they pair), single and `chosen`, which the pass then
  // follows on (evaluate() decides should the target not lie in it); false where the pixel is
  // not followed (then its may_prim is -1).
  bool resolve_pending(FastPixel& px, std::int32_t x, std::int32_t y);
  // The history with pending fragment `which` (0 the first, 1 the second) applied to `before`,
  // in `out`; false where the pass cannot follow it.
  bool may_alternative(const FastPixel& before, std::int32_t x, std::int32_t y, FastPixel& out, int which = 0);
  // The filtered edge tests' constants per primitive (geometry.hpp), for fast_band.
  std::vector<EdgeFilter> edges_;
  void fast_setup();
  bool fast_apply(int prim, std::int32_t x, std::int32_t y, FastPixel& px);
  // fast_band's steps (fast_pass.cpp): the band's clear histories, a primitive's rectangle in a
  // tile of the band, and its visit of the band.
  void clear_band(std::int32_t y0, std::vector<FastPixel>& out, RowSpan* reach) const;
  PixelBox band_reach(int tx, int prim, std::int32_t y0) const;
  class BandVisit;
  // The fast pass over the pixels of b (each a MUST of the triangle inside the draw's sure
  // rectangle; with `mask`, only those whose bit (y - b.y0) * 4 + (x - b.x0) is set, b at most
  // 4x4), for FastSetup::block triangles; band: fast_band's rows from y0; count: add the pixels
  // to the coverage statistics (samples_fast).
  // fast_block_wide: the same kernel compiled for AVX2 (KernelIsa), the same values.
  template <int kMode, bool kDepth>
  void fast_block(int prim, const PixelBox& b, FastPixel* band, std::int32_t y0, bool count, std::uint16_t mask);
  template <int kMode, bool kDepth>
  void fast_block_wide(int prim, const PixelBox& b, FastPixel* band, std::int32_t y0, bool count, std::uint16_t mask);
  int memo_prim_ = -1;
  std::int32_t memo_x_ = 0, memo_y_ = 0;
  std::array<Iv, 3> memo_b_;
  int memo_w_prim_ = -1;
  std::int32_t memo_w_x_ = 0, memo_w_y_ = 0;
  std::array<Iv, 3> memo_w_;
  std::vector<PixelFragment> frags_;
  // The profile's shaders may flush denormals to zero (ShaderPrecision::flush, lighting.hpp):
  // fragment_input widens the fragment colour by it.
  bool shader_flush_ = false;
  struct EdgeKey {  // a fragment's undecided edges (from, to: the end points' keys)
    std::array<std::uint64_t, 3> from{}, to{};
    int edges = 0;  // how many
    bool pairable;  // a candidate for a pair not yet taken
  };
  std::vector<EdgeKey> keys_;
  static void edge_keys(const Prim& t, std::uint8_t undecided, EdgeKey& k);
  // Marks the shared-edge pairs among a pixel's fragments (their undecided edges in `keys`).
  void pair_fragments(std::vector<PixelFragment>& out, const std::vector<EdgeKey>& keys);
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
