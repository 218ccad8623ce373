// Hand-worked coverage cases: samples exactly on edges, vertices exactly on snapping boundaries,
// exact clipping. Every expectation is derived by hand in the comment above it.
#include <gtest/gtest.h>

#include "oracles/envelope.hpp"
#include "oracles/exact.hpp"
#include "oracles/geometry.hpp"
#include "oracles/tests/test_scenes.hpp"

namespace rasterproof::oracles {
namespace {

using test::at;

// Window x of the single vertex 0 of draw 0's first primitive, as its candidate range.
std::pair<std::int64_t, std::int64_t> snapped_x(const scene::Scene& s, const PrecisionProfile& p,
                                               int vertex_x_window_index) {
  CoverageStats st;
  const auto g = build_geometry(s, p, st);
  const Prim& t = g[0].prims[0];
  for (const auto& v : t.v)
    if (v.wx.lo <= vertex_x_window_index + 1 && v.wx.hi >= vertex_x_window_index)
      return {v.xlo, v.xhi};
  return {-1, -1};
}

// x_f = 10.5 + 1/512 is exactly halfway between the 8-bit grid points 2688/256 and 2689/256
// ((10.5 + 1/512) * 256 = 2688.5). Round-half-even (reference) gives 2688 only; the spec leaves
// the rounding mode open (SPEC-NOTES §2), so both neighbours are admissible.
TEST(Snapping, VertexExactlyOnASnappingBoundary) {
  scene::Scene s = test::make_scene(64, 64);
  test::add_tri(s, {at(s, 10.5 + 1.0 / 512, 2), at(s, 40, 2), at(s, 10.5 + 1.0 / 512, 40)});
  const auto ref = snapped_x(s, reference_profile(), 10);
  EXPECT_EQ(ref.first, 2688);
  EXPECT_EQ(ref.second, 2688);
  const auto spec = snapped_x(s, spec_profile(), 10);
  EXPECT_LE(spec.first, 2688);
  EXPECT_GE(spec.second, 2689);
  EXPECT_LE(spec.second - spec.first, 2);
}

// LAVAPIPE-NOTES §2: a left edge at 10.5 + 1/1024 (= 2688.25 / 256) snaps to 10.5 under
// round-to-nearest, so it runs through the centres of column 10 and, being a left edge, covers
// them (top-left rule): MUST under the reference profile. The exact edge lies right of the
// centre, so a device that rounds up does not cover it: MAY under the spec profile.
TEST(Coverage, LeftEdgeJustRightOfPixelCentres) {
  scene::Scene s = test::make_scene(32, 32);
  const double x = 10.5 + 1.0 / 1024;
  test::add_tri(s, {at(s, x, 1), at(s, 30, 16), at(s, x, 31)});
  for (const PrecisionProfile& p : {reference_profile(), spec_profile()}) {
    SceneOracle o(s, p);
    std::vector<PixelFragment> f;
    o.fragments(10, 16, Relax{}, f);
    ASSERT_EQ(f.size(), 1u) << p.name;
    EXPECT_EQ(f[0].cover, p.name == "reference" ? Cover::must : Cover::may) << p.name;
    o.fragments(11, 16, Relax{}, f);
    ASSERT_EQ(f.size(), 1u);
    EXPECT_EQ(f[0].cover, Cover::must);
    o.fragments(9, 16, Relax{}, f);
    EXPECT_TRUE(f.empty());
  }
}

// A vertical edge exactly through the centres of column 3 (x = 3.5): as the left edge of a
// triangle to its right it is inclusive (top-left), as the right edge of a triangle to its left
// exclusive. The spec names no tie rule for unshared edges: MAY for both.
TEST(Coverage, SampleExactlyOnAnEdge) {
  scene::Scene s = test::make_scene(8, 8);
  test::add_tri(s, {at(s, 3.5, 0), at(s, 8, 4), at(s, 3.5, 8)});   // right of x = 3.5
  test::add_tri(s, {at(s, 3.5, 0), at(s, 3.5, 8), at(s, 0, 4)});   // left of x = 3.5
  SceneOracle ref(s, reference_profile()), spec(s, spec_profile());
  std::vector<PixelFragment> f;
  ref.fragments(3, 4, Relax{}, f);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(ref.prims()[std::size_t(f[0].prim)].draw, 0);
  EXPECT_EQ(f[0].cover, Cover::must);
  spec.fragments(3, 4, Relax{}, f);
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f[0].cover, Cover::may);
  EXPECT_EQ(f[1].cover, Cover::may);
  // The two triangles share the edge (identical endpoints): exactly one covers the sample.
  EXPECT_GE(f[0].pair, 0);
  EXPECT_EQ(f[0].pair, f[1].pair);
}

// Shared edge with additive blending: 0.25 + 0.5 over black. Covered once: 64 (0.25*255 =
// 63.75) or 128 (127.5); covered twice (0.75*255 = 191.25 -> 191): not admissible by any state.
TEST(Coverage, SharedEdgeExactlyOnceUnderBlending) {
  scene::Scene s = test::make_scene(8, 8);
  scene::Blend add;
  add.color = {scene::BlendFactor::one, scene::BlendFactor::one, scene::BlendOp::add};
  add.alpha = add.color;
  test::add_tri(s, {at(s, 3.5, 0), at(s, 8, 4), at(s, 3.5, 8)},
                {{0.25f, 0, 0, 1}, {0.25f, 0, 0, 1}, {0.25f, 0, 0, 1}}).state.blend = add;
  test::add_tri(s, {at(s, 3.5, 0), at(s, 3.5, 8), at(s, 0, 4)},
                {{0.5f, 0, 0, 1}, {0.5f, 0, 0, 1}, {0.5f, 0, 0, 1}}).state.blend = add;
  SceneOracle o(s, spec_profile());
  const PixelEnvelope e = o.evaluate(3, 4);
  bool once_a = false, once_b = false, twice = false;
  for (const PixelState& st : e.states) {
    once_a |= st.color[0].contains(64);
    once_b |= st.color[0].contains(128);
    twice |= st.color[0].contains(191);
  }
  EXPECT_TRUE(once_a);
  EXPECT_TRUE(once_b);
  EXPECT_FALSE(twice);
  EXPECT_FALSE(e.color[0].contains(0));  // never left uncovered either
}

// Exact clipping: the edge from z = -1 to z = 1 (w = 1) crosses the near plane at t = 1/2 exactly.
TEST(Clipping, NearPlaneCutIsExact) {
  std::array<std::array<double, 4>, 3> p{{{0, 0, -1, 1}, {0.5, 0, 1, 1}, {0, 0.5, 1, 1}}};
  std::array<exact::ClippedPoint, exact::kMaxClipVertices> out;
  const int n = exact::clip_triangle_exact(p, exact::ClipPlanes{}, out);
  ASSERT_EQ(n, 4);
  int moved = 0;
  for (int i = 0; i < n; ++i) {
    if (out[i].original >= 0) continue;
    ++moved;
    EXPECT_EQ(out[i].pos[2].lo, 0);
    EXPECT_EQ(out[i].pos[2].hi, 0);
    EXPECT_EQ(out[i].lambda[0].lo, 0.5);
    EXPECT_EQ(out[i].lambda[0].hi, 0.5);
  }
  EXPECT_EQ(moved, 2);
}

// cot(45 degrees) = 1: the MPFR enclosure contains it and is one ULP wide at most each side.
TEST(Exact, CotangentEnclosure) {
  const Iv c = exact::cot_half_angle_deg(90);
  EXPECT_TRUE(c.contains(1.0));
  EXPECT_LE(c.width(), 4e-16);
}

// Rational snapping: x = 1 * (3 / 1) + 0.5 with e = 0 at 1 bit: 3.5 * 2 = 7 exactly.
TEST(Exact, SnapRangeRational) {
  std::int64_t lo, hi;
  ASSERT_TRUE(exact::snap_range_exact(3, 1, 1, 0.5, 0, 1, SnapRounding::either, lo, hi));
  EXPECT_EQ(lo, 7);
  EXPECT_EQ(hi, 7);
  // 3.25 * 2 = 6.5: a tie; nearest-even gives 6, either rounding admits 6 and 7.
  ASSERT_TRUE(exact::snap_range_exact(3, 1, 1, 0.25, 0, 1, SnapRounding::nearest_even, lo, hi));
  EXPECT_EQ(lo, 6);
  EXPECT_EQ(hi, 6);
  ASSERT_TRUE(exact::snap_range_exact(3, 1, 1, 0.25, 0, 1, SnapRounding::either, lo, hi));
  EXPECT_EQ(lo, 6);
  EXPECT_EQ(hi, 7);
}

}  // namespace
}  // namespace rasterproof::oracles
