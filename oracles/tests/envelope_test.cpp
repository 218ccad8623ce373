// Hand-worked envelope cases: UNORM conversion latitude, coplanar depth at d16 vs d32f, stencil.
#include <gtest/gtest.h>

#include <set>

#include "oracles/envelope.hpp"
#include "oracles/judge.hpp"
#include "oracles/tests/test_scenes.hpp"
#include "pipeline/render.hpp"

namespace rasterproof::oracles {
namespace {

using test::full;

// 0.5 * 255 = 127.5: the spec admits either neighbour (127, 128; docs/spec-rules.md §7), the reference
// rounds to nearest with ties up: 128. The reference interpolates a constant exactly, so 1.0 and
// 0.0 map to 255 and 0; the spec bounds interpolation only by its budget (docs/tolerances.md:
// 2^-20 and more), so a constant 1.0 may arrive as 1 - 2^-20 (254.9997: 254 or 255) and 0.0 as
// 2^-20 (0 or 1).
TEST(Envelope, UnormConversionLatitude) {
  scene::Scene s = test::make_scene(4, 4);
  full(s, 0.5f, {0.5f, 1, 0, 1});
  const PixelEnvelope spec = SceneOracle(s, spec_profile()).evaluate(1, 1);
  EXPECT_EQ(spec.color[0].lo, 127);
  EXPECT_EQ(spec.color[0].hi, 128);
  EXPECT_EQ(spec.color[1].lo, 254);
  EXPECT_EQ(spec.color[1].hi, 255);
  EXPECT_EQ(spec.color[2].lo, 0);
  EXPECT_EQ(spec.color[2].hi, 1);
  const PixelEnvelope ref = SceneOracle(s, reference_profile()).evaluate(1, 1);
  EXPECT_EQ(ref.color[0].lo, 128);
  EXPECT_EQ(ref.color[0].hi, 128);
  EXPECT_EQ(ref.color[1].lo, 255);
  EXPECT_EQ(ref.color[1].hi, 255);
  EXPECT_EQ(ref.color[2].hi, 0);
}

// A flat colour whose red and alpha are binary32 subnormals (1e-40) on an rgba32f target: a
// shader may flush a denormal input or result to 0 (spirvenv.adoc §Precision and Operation of
// SPIR-V Instructions), so the spec profile admits 0 there as well as 1e-40 (lavapipe flushes the
// product of a flat-lit alpha: goldens/hard/alpha-denormal-flat-rgba32f.json); the reference,
// which keeps them, admits 1e-40 alone; a normal value (green 0.5) is not widened.
TEST(Envelope, ShaderMayFlushDenormalColours) {
  scene::Scene s = test::make_scene(4, 4);
  s.framebuffer.color = scene::ColorFormat::rgba32f;
  full(s, 0.5f, {1e-40f, 0.5f, 0, 1e-40f}).state.interpolation = scene::Interpolation::flat;
  const PixelEnvelope spec = SceneOracle(s, spec_profile()).evaluate(1, 1);
  for (int k : {0, 3}) {
    EXPECT_LE(spec.color[std::size_t(k)].lo, 0) << k;
    EXPECT_GE(spec.color[std::size_t(k)].hi, double(1e-40f)) << k;
  }
  EXPECT_GT(spec.color[1].lo, 0.49);
  const PixelEnvelope ref = SceneOracle(s, reference_profile()).evaluate(1, 1);
  for (int k : {0, 3}) {
    EXPECT_GT(ref.color[std::size_t(k)].lo, 0) << k;
    EXPECT_GE(ref.color[std::size_t(k)].hi, double(1e-40f)) << k;
  }
}

// Float blending on rgba32f: a destination alpha of 2^-63 times itself (alpha factor dst_color
// over src zero) is 2^-126 / 8, a denormal. Fixed-function float arithmetic need not keep
// denormals (fundamentals.adoc §Floating-Point Computation), so under the spec profile the blend
// may read or return 0 (softpipe flushes: the campaign's case of docs/targets.md); the reference,
// which blends in double, keeps the product alone. A normal product (green: 0.5 * 0.5) is not
// widened to 0.
TEST(Envelope, FloatBlendMayFlushDenormals) {
  scene::Scene s = test::make_scene(4, 4);
  s.framebuffer.color = scene::ColorFormat::rgba32f;
  s.framebuffer.clear.color = {0, 0.5f, 0, 0x1p-63f};
  scene::Blend b;
  b.color = {scene::BlendFactor::dst_color, scene::BlendFactor::zero, scene::BlendOp::add};
  b.alpha = {scene::BlendFactor::zero, scene::BlendFactor::dst_color, scene::BlendOp::add};
  full(s, 0.5f, {0, 0.5f, 0, 1}).state.blend = b;
  const double product = 0x1p-126 / 8;
  const PixelEnvelope spec = SceneOracle(s, spec_profile()).evaluate(1, 1);
  EXPECT_LE(spec.color[3].lo, 0);
  EXPECT_GE(spec.color[3].hi, product);
  EXPECT_GT(spec.color[1].lo, 0.24);
  const PixelEnvelope ref = SceneOracle(s, reference_profile()).evaluate(1, 1);
  EXPECT_GT(ref.color[3].lo, 0);
  EXPECT_GE(ref.color[3].hi, product);
}

// A white point of size 4 in a 4x4 target at clip x (y = 0, w = 1).
scene::Scene white_point(float x) {
  scene::Scene s = test::make_scene(4, 4);
  scene::Draw d;
  d.topology = scene::Topology::point_list;
  d.vertices.position = {{x, 0, 0.5f, 1}};
  d.vertices.color = {{1, 1, 1, 1}};
  d.state.point_size = 4;
  s.draws.push_back(d);
  return s;
}

// A point of size 4 whose vertex lies left of the view volume (x_c = -1.25 w_c) with its square
// reaching pixel column 0 of a 4x4 target (goldens/known-failures/lavapipe/lavapipe-point-outside-view-
// volume.json): discarded under ALL_CLIP_PLANES (the reference profile, a device reporting it),
// drawable under USER_CLIP_PLANES_ONLY and so under the spec profile, which admits either
// (vertexpostproc.adoc §Primitive Clipping). Column 1 is beyond its square either way.
TEST(Envelope, PointClippingBehaviour) {
  const scene::Scene s = white_point(-1.25f);
  PrecisionProfile all = spec_profile(), user = spec_profile();
  all.point_clipping = PointClipping::all_clip_planes;
  user.point_clipping = PointClipping::user_clip_planes_only;
  for (const PrecisionProfile& p : {reference_profile(), all})
    EXPECT_EQ(SceneOracle(s, p).evaluate(0, 1).color[0].hi, 0) << p.name;
  for (const PrecisionProfile& p : {spec_profile(), user}) {
    const PixelEnvelope e = SceneOracle(s, p).evaluate(0, 1);
    EXPECT_EQ(e.color[0].lo, 0) << p.name;
    EXPECT_EQ(e.color[0].hi, 255) << p.name;
    EXPECT_EQ(SceneOracle(s, p).evaluate(2, 1).color[0].hi, 0) << p.name;
  }
}

// A device that clips only beyond the view volume by more than its clip epsilon (here 1e-3 w):
// a point of size 4 whose vertex lies 5e-4 w left of it is discarded by an exact clipper under
// ALL_CLIP_PLANES, and may be drawn by this one; a triangle reaching 5e-4 w beyond the right
// border of a 4000-pixel viewport (1 px) may cover the column past the border.
TEST(Envelope, ClipEpsilonMayDrawJustOutside) {
  const scene::Scene s = white_point(-1.0005f);
  PrecisionProfile exact = spec_profile(), eps = spec_profile();
  exact.point_clipping = eps.point_clipping = PointClipping::all_clip_planes;
  eps.clip_epsilon = 1e-3;
  EXPECT_EQ(SceneOracle(s, exact).evaluate(0, 1).color[0].hi, 0);
  EXPECT_EQ(SceneOracle(s, eps).evaluate(0, 1).color[0].hi, 255);
  scene::Scene t = test::make_scene(4002, 2);
  t.viewport = scene::Viewport{0, 0, 4000, 2, 0, 1};
  test::add_tri(t, {{0, -1, 0.5f, 1}, {1.0005f, -1, 0.5f, 1}, {1.0005f, 3, 0.5f, 1}},
                {{1, 1, 1, 1}, {1, 1, 1, 1}, {1, 1, 1, 1}});
  EXPECT_EQ(SceneOracle(t, exact).evaluate(4000, 0).color[0].hi, 0);
  EXPECT_EQ(SceneOracle(t, eps).evaluate(4000, 0).color[0].hi, 255);
}

// Coplanar triangles: the second (green) is the first (red) with its vertices rotated, depth
// test less. Their depths are equal, so under the spec either may be visible (z-fighting is
// MAY) at d16 and at d32f. With green 0.01 nearer it must win at both formats: the spec's
// depth latitude at the sample is 1 LSB + either neighbour at d16, plus the snapping latitude
// (dz/dx ~ 0.3 / 16 per pixel times up to 2 subpixels of each of 3 vertices: < 1e-3), far
// below 0.01 (655 LSB of d16). At 8 LSB of d16 the snapping latitude alone (~46 LSB) admits
// both: the envelope treats the two triangles' snapping as independent (docs/oracles.md).
TEST(Envelope, CoplanarTrianglesD16AndD32f) {
  for (auto df : {scene::DepthFormat::d16, scene::DepthFormat::d32f}) {
    for (double offset : {0.0, 0.01}) {
      scene::Scene s = test::make_scene(8, 8, df);
      scene::DepthState ds;
      ds.compare = scene::CompareOp::less;
      const scene::Vec4 r{1, 0, 0, 1}, g{0, 1, 0, 1};
      const float z0 = 0.3f, z1 = 0.6f, z2 = 0.45f;
      const float o = float(offset);
      test::add_tri(s, {{-1, -1, z0, 1}, {3, -1, z1, 1}, {-1, 3, z2, 1}}, {r, r, r}).state.depth = ds;
      test::add_tri(s, {{3, -1, z1 - o, 1}, {-1, 3, z2 - o, 1}, {-1, -1, z0 - o, 1}}, {g, g, g}).state.depth = ds;
      const PixelEnvelope e = SceneOracle(s, spec_profile()).evaluate(3, 3);
      bool red = false, green = false;
      for (const PixelState& st : e.states) {
        red |= st.color[0].contains(255) && st.color[1].contains(0);
        green |= st.color[1].contains(255) && st.color[0].contains(0);
      }
      EXPECT_TRUE(green) << int(df) << " " << offset;
      EXPECT_EQ(red, offset == 0) << int(df) << " " << offset;
    }
  }
}

// Stencil increment_and_wrap from 255 gives exactly {0}; clamp would give 255.
TEST(Envelope, StencilWrapIsExact) {
  scene::Scene s = test::make_scene(4, 4, scene::DepthFormat::none, true);
  s.framebuffer.clear.stencil = 255;
  scene::StencilFace f;
  f.pass = scene::StencilOp::increment_and_wrap;
  full(s, 0.5f, {1, 1, 1, 1}).state.stencil = scene::StencilState{f, f};
  for (const PrecisionProfile& p : {spec_profile(), reference_profile()}) {
    const PixelEnvelope e = SceneOracle(s, p).evaluate(2, 2);
    EXPECT_EQ(e.stencil.count(), 1u);
    EXPECT_TRUE(e.stencil.test(0));
  }
}

// Alpha test greater_or_equal 0.5 with alpha exactly 0.5: the reference interpolates a constant
// exactly (double, rounded to float), so the fragment MUST pass; the spec bounds interpolation
// only to its budget, so the tie is MAY.
TEST(Envelope, AlphaTestTie) {
  scene::Scene s = test::make_scene(4, 4);
  full(s, 0.5f, {1, 1, 1, 0.5f}).state.alpha_test = scene::AlphaTest{scene::CompareOp::greater_or_equal, 0.5f};
  const PixelEnvelope ref = SceneOracle(s, reference_profile()).evaluate(1, 1);
  EXPECT_EQ(ref.color[0].lo, 255);
  const PixelEnvelope spec = SceneOracle(s, spec_profile()).evaluate(1, 1);
  EXPECT_EQ(spec.color[0].lo, 0);
  EXPECT_EQ(spec.color[0].hi, 255);
}

// The judge on the clean reference of every hand-made scene above: no violation, and the
// statistics add up.
TEST(Judge, CleanReferenceAndStatistics) {
  scene::Scene s = test::make_scene(16, 16, scene::DepthFormat::d24);
  full(s, 0.5f, {0.2f, 0.4f, 0.6f, 1}).state.depth = scene::DepthState{};
  const image::Framebuffer fb = pipeline::render(s);
  for (const PrecisionProfile& p : {spec_profile(), reference_profile()}) {
    const Verdict v = judge(s, fb, &fb, p);
    EXPECT_EQ(v.violation, 0u);
    EXPECT_EQ(v.exact, 256u);
    EXPECT_EQ(v.profile, p.name);
    std::uint64_t hist = 0;
    for (auto h : v.width_histogram) hist += h;
    EXPECT_EQ(hist, 256u);
    const auto j = to_json(v);
    EXPECT_EQ(j["pixels"]["exact"], 256);
  }
}

// A value written where no primitive may reach: unexpected coverage with no draw to blame (not
// a shading bound of some draw), and the bound says so.
TEST(Judge, WriteOutsideEveryPrimitiveIsUnexpectedCoverage) {
  scene::Scene s = test::make_scene(16, 16);
  test::add_tri(s, {test::at(s, 1, 1), test::at(s, 5, 1), test::at(s, 1, 5)},
                {{1, 1, 1, 1}, {1, 1, 1, 1}, {1, 1, 1, 1}});
  image::Framebuffer fb = pipeline::render(s);
  const std::size_t i = fb.index(12, 12);
  fb.color8[i * 4] = 200;  // red written far from the triangle
  for (const PrecisionProfile& p : {spec_profile(), reference_profile()}) {
    const Verdict v = judge(s, fb, nullptr, p);
    ASSERT_EQ(v.violation, 1u) << p.name;
    const Violation& vi = v.violations.front();
    EXPECT_EQ(vi.x, 12);
    EXPECT_EQ(vi.y, 12);
    EXPECT_EQ(vi.reason, Reason::unexpected_coverage) << p.name;
    EXPECT_EQ(vi.draw, -1);
    EXPECT_NE(vi.bound.find("no primitive may cover this pixel"), std::string::npos) << vi.bound;
  }
}

// The fast pass's kernel choice: the baseline always, AVX2 only where the CPU has it; the
// judge's verdict is the same with either (FastPass tests compare their histories bit for bit).
TEST(Judge, KernelChoiceFallsBackAndKeepsTheVerdict) {
  const KernelIsa saved = kernel_isa();
  EXPECT_EQ(set_kernel_isa(KernelIsa::baseline), KernelIsa::baseline);
  EXPECT_EQ(kernel_isa(), KernelIsa::baseline);
  scene::Scene s = test::make_scene(32, 32);
  s.framebuffer.depth = scene::DepthFormat::d24;
  test::add_tri(s, {test::at(s, 2, 3), test::at(s, 30, 5), test::at(s, 9, 29)},
                {{1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1}});
  s.draws.back().state.depth = scene::DepthState{};
  image::Framebuffer fb = pipeline::render(s);
  fb.color8[fb.index(12, 12) * 4 + 2] ^= 0x40;  // inside the triangle: out of its bounds
  const Verdict base = judge(s, fb, nullptr, spec_profile());
  const KernelIsa wide = set_kernel_isa(KernelIsa::avx2);
  EXPECT_EQ(wide == KernelIsa::avx2, kernel_isa_available(KernelIsa::avx2));
  const Verdict other = judge(s, fb, nullptr, spec_profile());
  EXPECT_EQ(base.violation, 1u);
  EXPECT_EQ(other.violation, base.violation);
  EXPECT_EQ(other.fast_pixels, base.fast_pixels);
  EXPECT_EQ(other.width_histogram, base.width_histogram);
  set_kernel_isa(saved);
}

// Two triangles sharing a diagonal through pixel centres: under the spec profile either may
// take those samples (a shared edge's pair). The fast pass keeps both fragments pending and the
// judge tries each alone, so every pixel is followed (none is evaluated in full); the other
// triangle's colour there is admissible, the clear colour (neither) is not.
TEST(Judge, TwoPendingMayFragmentsAreEachTriedAlone) {
  scene::Scene s = test::make_scene(16, 16);
  test::add_tri(s,
                {test::at(s, 0, 0), test::at(s, 16, 0), test::at(s, 16, 16), test::at(s, 0, 0), test::at(s, 16, 16),
                 test::at(s, 0, 16)},
                {{1, 0, 0, 1}, {1, 0, 0, 1}, {1, 0, 0, 1}, {0, 0, 1, 1}, {0, 0, 1, 1}, {0, 0, 1, 1}});
  const PrecisionProfile p = spec_profile();
  // The pass leaves the diagonal's pixels with two pending fragments.
  SceneOracle o(s, p);
  std::vector<FastPixel> band;
  int two = 0;
  for (std::int32_t y0 = 0; y0 < 16; y0 += kEnvelopeTile) {
    o.fast_band(y0, band);
    for (const FastPixel& f : band) two += !f.single && f.pending() == 2;
  }
  EXPECT_GE(two, 8);
  const image::Framebuffer ref = pipeline::render(s);
  const Verdict clean = judge(s, ref, &ref, p);
  EXPECT_EQ(clean.violation, 0u);
  EXPECT_EQ(clean.fast_pixels, 256u);
  // A diagonal pixel in the other triangle's colour: still followed and admissible.
  image::Framebuffer fb = ref;
  const std::size_t i = fb.index(7, 7) * 4;
  const bool red = fb.color8[i] == 255;
  fb.color8[i] = red ? 0 : 255, fb.color8[i + 2] = red ? 255 : 0;
  const Verdict other = judge(s, fb, &ref, p);
  EXPECT_EQ(other.violation, 0u);
  EXPECT_EQ(other.permitted, 1u);
  EXPECT_EQ(other.fast_pixels, 256u);
  // Neither triangle's: exactly one of the pair covers the sample.
  fb.color8[i] = 0, fb.color8[i + 2] = 0;
  const Verdict none = judge(s, fb, &ref, p);
  ASSERT_EQ(none.violation, 1u);
  EXPECT_EQ(none.violations.front().x, 7);
  EXPECT_EQ(none.violations.front().y, 7);
}

// Rows where a primitive reaches only some pixels: the pixels on both sides of its span keep
// the clear state, and a colour or a depth changed there (at positions not on a multiple of
// four) is a violation at that pixel alone; every other pixel stays exact against the reference.
TEST(Judge, ChangesBesideAPrimitivesReachAreViolations) {
  scene::Scene s = test::make_scene(40, 8);
  s.framebuffer.depth = scene::DepthFormat::d24;
  test::add_tri(s, {test::at(s, 16, 1), test::at(s, 24, 1), test::at(s, 20, 7)},
                {{1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1}});
  s.draws.back().state.depth = scene::DepthState{};
  const image::Framebuffer ref = pipeline::render(s);
  image::Framebuffer fb = ref;
  fb.color8[fb.index(2, 3) * 4 + 1] = 7;     // green, left of the span
  fb.depth[fb.index(37, 3)] -= 1;            // depth alone, right of it
  fb.color8[fb.index(35, 5) * 4 + 3] = 254;  // alpha
  for (const PrecisionProfile& p : {spec_profile(), reference_profile()}) {
    const Verdict v = judge(s, fb, &ref, p);
    ASSERT_EQ(v.violation, 3u) << p.name;
    EXPECT_EQ(v.exact, 40u * 8u - 3u) << p.name;
    std::set<std::pair<int, int>> at;
    for (const Violation& vi : v.violations) {
      at.insert({vi.x, vi.y});
      EXPECT_EQ(vi.draw, -1) << p.name << " (" << vi.x << "," << vi.y << ")";
      EXPECT_EQ(vi.reason, vi.x == 37 ? Reason::depth_value : Reason::unexpected_coverage)
          << p.name << " (" << vi.x << "," << vi.y << ")";
    }
    EXPECT_EQ(at, (std::set<std::pair<int, int>>{{2, 3}, {37, 3}, {35, 5}})) << p.name;
    EXPECT_EQ(v.classes[fb.index(37, 3)], PixelClass::violation);
  }
}

}  // namespace
}  // namespace rasterproof::oracles

namespace rasterproof::oracles {
namespace {

// A violation's message names the bounds of the scenario its value is closest to: at a pixel
// centre on a triangle's edge (MAY under the spec profile: no tie rule) the envelope has two
// scenarios, the clear colour (0) and the triangle's (101, within its conversion latitude); a
// value of 88 is reported against the triangle's bound, not [0, 0].
TEST(Judge, ViolationNamesTheClosestScenariosBound) {
  scene::Scene s = scene::test::blank(16, 16);
  const float g = 101.0f / 255;
  scene::test::add_triangles(s, {{0, 0}, {16, 0}, {0, 16}}, {g, g, g, 1});
  const PrecisionProfile p = spec_profile();
  image::Framebuffer fb = pipeline::render(s);
  const std::size_t i = fb.index(7, 8) * 4;  // centre (7.5, 8.5) on the edge x + y = 16
  for (int k = 0; k < 3; ++k) fb.color8[i + std::size_t(k)] = 88;
  fb.color8[i + 3] = 255;
  const Verdict v = judge(s, fb, nullptr, p);
  ASSERT_EQ(v.violation, 1u);
  EXPECT_EQ(v.violations.front().x, 7);
  const std::string& bound = v.violations.front().bound;
  EXPECT_NE(bound.find("88 not in [10"), std::string::npos) << bound;
  EXPECT_EQ(bound.find("[0, 0]"), std::string::npos) << bound;
}

}  // namespace
}  // namespace rasterproof::oracles

namespace rasterproof::oracles {
namespace {

// A clip-space triangle cut by the near plane (z = 0): its vertex at z = -1 is replaced by two on
// the plane, a 4-vertex polygon inside the guard band, drawn as two fan pieces. Its red channel
// runs from 0 to 1 across the triangle. Under the spec any convex combination of the polygon's
// values is allowed (the red hull, about [0, 1]); under `triangulated` the pieces keep the
// primitive's own plane: with binary32 arithmetic the stored red is one of at most three values, with
// the spec's 1 part in 10^5 (its clipped vertices' error) within 32 LSB; always inside the hull,
// and the reference render is permitted under each.
TEST(Envelope, TriangulatedClippedPolygonKeepsItsPlane) {
  scene::Scene s = test::make_scene(32, 32);
  test::add_tri(s, {{-0.9f, -0.9f, -1, 1}, {0.9f, -0.9f, 1, 1}, {-0.9f, 0.9f, 1, 1}},
                {{0, 0, 0, 1}, {1, 0, 0, 1}, {0, 0, 0, 1}});
  const image::Framebuffer fb = pipeline::render(s);
  const PrecisionProfile spec = with_binary32(spec_profile()), tri = with_triangulated(spec);
  SceneOracle os(s, spec), ot(s, tri), ots(s, with_triangulated(spec_profile()));
  int polygon_pieces = 0;
  for (const Prim& p : ot.prims()) polygon_pieces += p.polygon && p.triangulated;
  ASSERT_EQ(polygon_pieces, 2);
  for (const Prim& p : os.prims()) EXPECT_FALSE(p.triangulated);
  int compared = 0;
  for (std::int32_t y = 4; y < 28; y += 3)
    for (std::int32_t x = 4; x < 28; x += 3) {
      const PixelEnvelope es = os.evaluate(x, y), et = ot.evaluate(x, y);
      if (os.evaluated_fragments().size() != 1 || os.evaluated_fragments()[0].cover != Cover::must) continue;
      ++compared;
      const double red = fb.color(std::uint32_t(x), std::uint32_t(y))[0] * 255;
      EXPECT_TRUE(et.color[0].lo <= red && red <= et.color[0].hi) << x << "," << y;
      EXPECT_TRUE(es.color[0].lo <= et.color[0].lo && et.color[0].hi <= es.color[0].hi) << x << "," << y;
      EXPECT_LE(et.color[0].width(), 3) << x << "," << y;  // stored red: at most three values
      EXPECT_GE(es.color[0].width(), 200) << x << "," << y;
      const PixelEnvelope e3 = ots.evaluate(x, y);
      EXPECT_TRUE(e3.color[0].lo <= red && red <= e3.color[0].hi) << x << "," << y;
      EXPECT_LE(e3.color[0].width(), 32) << x << "," << y;
    }
  EXPECT_GT(compared, 20);
}

// A clip-space triangle with a vertex 400 w outside in x (w 1, 4, 0.5: perspective-correct), cut
// at the guard band (64 w): a 4-vertex polygon whose new vertices lie about 10^3 px off screen,
// where a device with another band (the reference pipeline's: 2^19 px) makes other vertices. Red
// is 1 at the on-screen vertex (3.2, 3.2) and 0 at the others. The value at a pixel is the
// primitive's own at a point of the sample's square (cut_polygon_shift), computed here from the
// unclipped triangle's perspective-correct barycentrics (window positions and 1 / w; the far
// vertex has them: w = 0.5): it lies in the envelope under spec+binary32+triangulated, which is
// at most 3 stored values wide, where the hull (spec+binary32) is [0, 255]; the reference render
// is inside both.
TEST(Envelope, GuardCutPolygonTakesThePrimitivesOwnValue) {
  scene::Scene s = test::make_scene(32, 32);
  const std::array<std::array<float, 4>, 3> pos{
      {{-0.8f, -0.8f, 0.5f, 1}, {-3.2f, 3.2f, 2, 4}, {200, 0.1f, 0.25f, 0.5f}}};
  test::add_tri(s, {pos[0], pos[1], pos[2]}, {{1, 0, 0, 1}, {0, 0, 0, 1}, {0, 0, 0, 1}});
  const image::Framebuffer fb = pipeline::render(s);
  const PrecisionProfile hull_p = with_binary32(spec_profile()), tri = with_triangulated(hull_p);
  SceneOracle oh(s, hull_p), ot(s, tri);
  int cut_pieces = 0;
  for (const Prim& p : ot.prims()) cut_pieces += p.cut_index >= 0;
  ASSERT_GE(cut_pieces, 1);
  for (const Prim& p : oh.prims()) EXPECT_LT(p.cut_index, 0);
  // Window position (32 x 32 viewport: x_w = 16 (x / w + 1)) and 1 / w of each vertex.
  double X[3], Y[3], q[3];
  for (int j = 0; j < 3; ++j) {
    q[j] = 1 / double(pos[std::size_t(j)][3]);
    X[j] = 16 * (double(pos[std::size_t(j)][0]) * q[j] + 1), Y[j] = 16 * (double(pos[std::size_t(j)][1]) * q[j] + 1);
  }
  const auto own_red = [&](double px, double py) {
    const auto area = [](double ax, double ay, double bx, double by, double cx, double cy) {
      return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
    };
    const double b0 = area(px, py, X[1], Y[1], X[2], Y[2]), b1 = area(X[0], Y[0], px, py, X[2], Y[2]),
                 b2 = area(X[0], Y[0], X[1], Y[1], px, py);
    return b0 * q[0] / (b0 * q[0] + b1 * q[1] + b2 * q[2]);
  };
  int compared = 0;
  for (std::int32_t y = 2; y < 30; y += 3)
    for (std::int32_t x = 2; x < 30; x += 3) {
      const PixelEnvelope eh = oh.evaluate(x, y), et = ot.evaluate(x, y);
      if (oh.evaluated_fragments().size() != 1 || oh.evaluated_fragments()[0].cover != Cover::must) continue;
      ++compared;
      const double exact = own_red(x + 0.5, y + 0.5) * 255, red = fb.color(std::uint32_t(x), std::uint32_t(y))[0] * 255;
      EXPECT_TRUE(et.color[0].lo <= exact + 1 && exact - 1 <= et.color[0].hi) << x << "," << y << " exact " << exact;
      EXPECT_TRUE(et.color[0].lo <= red && red <= et.color[0].hi) << x << "," << y;
      EXPECT_TRUE(eh.color[0].lo <= red && red <= eh.color[0].hi) << x << "," << y;
      // The value's own interval (under 2 LSB here: the sample square and the interpolation
      // budget, `envelope_probe`) converted to either neighbouring UNORM value: at most 3 apart.
      EXPECT_LE(et.color[0].width(), 3) << x << "," << y;
      EXPECT_GE(eh.color[0].width(), 200) << x << "," << y;
    }
  EXPECT_GT(compared, 20);
}

// A wide line's replicated fragments (docs/evidence/gl-open-findings/README.md's scene, now
// goldens/regressions/gl-fixed/llvmpipe-wide-line-start-alpha): an 8x16 framebuffer, a
// perspective line from window (3.32, 0.8), w 1, alpha 0.1, to (4, 8), w 0.3, alpha 1:
// y-major, d = (0.68, 7.2), |d|^2 = 52.3024. Pixel (4,0)'s centre (4.5, 0.5) projects at
// t = (1.18 * 0.68 - 0.3 * 7.2) / 52.3024 = -0.02596, where the perspective alpha is
// (1.02596 * 0.1 - 0.02596 / 0.3) / (1.02596 - 0.02596 / 0.3) = +0.0171. Width 3 under Bresenham
// rules (OpenGL 4.6 core §Wide Lines): the fragment may replicate a source one pixel away along
// x, whose t is -0.02596 +- 1 * 0.68 / 52.3024 = -0.02596 +- 0.0130; at t = -0.03896 the alpha is
// (0.10390 - 0.12987) / 0.90909 = -0.0286 (stored 0). So a non-strict profile admits alpha 0
// there, and no value below the one at t = -0.03896; a width-1 line (no replicas), a strict
// line (no Bresenham) and the reference's diamond-exit keep the fragment's own t: alpha above 0.
TEST(Envelope, WideBresenhamLineReplicaTakesItsSourcesParameter) {
  const auto line = [](float width) {
    scene::Scene s = test::make_scene(8, 16);
    scene::Draw& d = scene::test::add_draw(s, scene::Topology::line_list, {{-0.17f, -0.9f, 0, 1}, {0, 0, 0, 0.3f}},
                                           {{0, 0, 0, 0.1f}, {0, 0, 0, 1}});
    d.state.line_width = width;
    return s;
  };
  const scene::Scene wide = line(3), thin = line(1);
  const PrecisionProfile nonstrict = with_binary32(spec_profile());
  PrecisionProfile strict = nonstrict;
  strict.strict_lines = true;
  const double own_alpha = 0.0171, source_alpha = -0.0286;  // at t = -0.02596 and -0.03896
  const Iv a_wide = SceneOracle(wide, nonstrict).fragment_color(0, 4, 0)[3];
  EXPECT_LE(a_wide.lo, 0);
  EXPECT_GE(a_wide.hi, own_alpha);
  // The widening stops at the farthest source: below its alpha only by the interval evaluation
  // of the perspective quotient, whose numerator and denominator take t's interval independently
  // (0.0262 wide here, end boxes included: about 0.006 of alpha).
  constexpr double kQuotientSlack = 0.01;  // alpha units
  EXPECT_GT(a_wide.lo, source_alpha - kQuotientSlack);
  for (const auto& [s, p] :
       {std::pair{&thin, nonstrict}, std::pair{&wide, strict}, std::pair{&wide, reference_profile()}}) {
    const Iv a = SceneOracle(*s, p).fragment_color(0, 4, 0)[3];
    EXPECT_GT(a.lo, own_alpha - 0.002) << p.name << " width " << s->draws[0].state.line_width;
    EXPECT_LE(a.lo, own_alpha) << p.name;
  }
}

}  // namespace
}  // namespace rasterproof::oracles

namespace rasterproof::oracles {
namespace {

// A thin triangle whose vertex lies 0.06 px past the viewport's bottom edge (goldens/regressions/
// gl-fixed/sliver-constant-colour.json): a device that clips at the view volume's y = w plane
// draws the polygon (0.77, 2.88), (11.5507, 16), (11.5567, 16), (0, 0) in window coordinates,
// and a fan from its first vertex has the sliver (0.77, 2.88), (11.5507, 16), (11.5567, 16),
// 0.04 px^2 in area, which holds pixel (9,13)'s centre. Fitting the constant colour 0.057's a/w
// and 1/w planes to it in binary32 (softpipe's setup, reproduced operation by operation) gives
// 0.057008266 there, 0.0145% high: conformant (every operation rounds as binary32), and outside
// the triangle's own interpolation budget (+-5.4e-6). Under a profile whose devices may clip at
// the view volume the envelope admits it; under the reference profile (a guard band: no such
// piece) it does not.
TEST(Envelope, SliverOfAViewVolumeClipAdmitsItsPlaneFit) {
  scene::Scene s = test::make_scene(16, 16);
  s.framebuffer.color = scene::ColorFormat::rgba32f;
  test::add_tri(s, {{-0.9038086f, -0.64f, 0, 1}, {1.8f, 4.03f, 0, 4}, {-1, -1, 0, 1}},
                {{0.057f, 0, 0, 1}, {0.057f, 0, 0, 1}, {0.057f, 0, 0, 1}});
  const PrecisionProfile spec = with_triangulated(with_binary32(spec_profile()));
  PrecisionProfile guard = reference_profile();
  ASSERT_TRUE(spec.border_clip_snap);
  ASSERT_FALSE(guard.border_clip_snap);
  SceneOracle os(s, spec), og(s, guard);
  const double fit = 0.057008266;
  const PixelEnvelope es = os.evaluate(9, 13), eg = og.evaluate(9, 13);
  EXPECT_TRUE(es.color[0].lo <= fit && fit <= es.color[0].hi) << es.color[0].lo << " " << es.color[0].hi;
  EXPECT_FALSE(eg.color[0].lo <= fit && fit <= eg.color[0].hi) << eg.color[0].lo << " " << eg.color[0].hi;
  // Only the sliver's own pixels widen (here its one pixel, unbounded: within the snapping's
  // 2^-8 px its area may vanish); every other pixel keeps the triangle's own budget.
  int wide = 0, covered = 0;
  for (std::int32_t y = 0; y < 16; ++y)
    for (std::int32_t x = 0; x < 16; ++x) {
      const PixelEnvelope e = os.evaluate(x, y);
      if (!(e.color[0].hi > 0.05)) continue;
      ++covered;
      wide += e.color[0].width() > 1e-4;
    }
  EXPECT_GE(covered, 8);
  EXPECT_LE(wide, 1);
}

}  // namespace
}  // namespace rasterproof::oracles
