// Hand-worked coverage cases: samples exactly on edges, vertices exactly on snapping boundaries,
// exact clipping. Every expectation is derived by hand in the comment above it.
#include <gtest/gtest.h>

#include <random>

#include "oracles/envelope.hpp"
#include "oracles/exact.hpp"
#include "oracles/geometry.hpp"
#include "oracles/judge.hpp"
#include "oracles/tests/test_scenes.hpp"
#include "pipeline/faults.hpp"
#include "pipeline/render.hpp"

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
    if (v.wx.lo <= vertex_x_window_index + 1 && v.wx.hi >= vertex_x_window_index) return {v.xlo, v.xhi};
  return {-1, -1};
}

// x_f = 10.5 + 1/512 is exactly halfway between the 8-bit grid points 2688/256 and 2689/256
// ((10.5 + 1/512) * 256 = 2688.5). Round-half-even (reference) gives 2688 only; the spec leaves
// the rounding mode open (docs/spec-rules.md §2), so both neighbours are admissible.
TEST(Snapping, VertexExactlyOnASnappingBoundary) {
  scene::Scene s = test::make_scene(64, 64);
  test::add_tri(s, {at(s, 10.5 + 1.0 / 512, 2), at(s, 40, 2), at(s, 10.5 + 1.0 / 512, 40)});
  const auto ref = snapped_x(s, reference_profile(), 10);
  EXPECT_EQ(ref.first, 2688);
  EXPECT_EQ(ref.second, 2688);
  for (const PrecisionProfile& p : {spec_profile(), with_binary32(spec_profile())}) {
    const auto spec = snapped_x(s, p, 10);
    EXPECT_LE(spec.first, 2688) << p.name;
    EXPECT_GE(spec.second, 2689) << p.name;
  }
  // Binary32 arithmetic errs by far less than a subpixel here: the two neighbours and at most one
  // more. The spec's 1 part in 10^5 per operation (8e-5 of the terms, 1.3 subpixels at x = 10.5
  // of a 64-pixel viewport) admits more.
  const auto b32 = snapped_x(s, with_binary32(spec_profile()), 10);
  EXPECT_LE(b32.second - b32.first, 2);
}

// docs/lavapipe-numerics.md §2: a left edge at 10.5 + 1/1024 (= 2688.25 / 256) snaps to 10.5 under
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
  test::add_tri(s, {at(s, 3.5, 0), at(s, 8, 4), at(s, 3.5, 8)});  // right of x = 3.5
  test::add_tri(s, {at(s, 3.5, 0), at(s, 3.5, 8), at(s, 0, 4)});  // left of x = 3.5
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

// A triangle whose orientation differs between candidates (v2's box straddles the line v0 v1),
// judged at P = (25.5, 9.5) px. v0 = (20.5, 10.5), v1 = (30.5, 10.5): edge 2 (v0 -> v1) is
// 10 (Py - 10.5) = -10 at P for every candidate, so no counter-clockwise candidate covers P.
// v2 in x [0.5, 5.5], y [5.5, 15.5]: edge 0 (v1 -> v2) at P is 10 - x' + 5 y' with x', y' v2's
// offsets from (20.5, 10.5), i.e. 5, 0, 55 and 50 at its four corners: never negative, and 0 at
// the corner v2 = (5.5, 5.5). That candidate is clockwise (edge 2 at v2: -50) with edge 1
// (v2 -> v0) at P = x' - 25 = -40, so P lies on its edge 0 and is covered where the device's tie
// rule gives it the sample: MAY, never MUST_NOT (seed mixture-50634: a corner within the edge's
// slack read as strictly positive made the sample MUST_NOT).
TEST(Coverage, UnstableTriangleSampleOnOneCandidatesEdgeIsMay) {
  const PrecisionProfile p = spec_profile();
  const std::int64_t S = std::int64_t(1) << p.subpixel_bits;
  const auto vertex = [&](double x0, double x1, double y0, double y1) {
    ScreenVertex v;
    v.xlo = std::int64_t(x0 * double(S)), v.xhi = std::int64_t(x1 * double(S));
    v.ylo = std::int64_t(y0 * double(S)), v.yhi = std::int64_t(y1 * double(S));
    v.wx = Iv(x0, x1), v.wy = Iv(y0, y1);
    return v;
  };
  const Prim t = make_triangle(
      {vertex(20.5, 20.5, 10.5, 10.5), vertex(30.5, 30.5, 10.5, 10.5), vertex(0.5, 5.5, 5.5, 15.5)}, p.subpixel_bits);
  ASSERT_FALSE(t.stable);
  const std::int64_t X = 25 * S + S / 2, Y = 9 * S + S / 2;
  EXPECT_EQ(classify_exact(t, X, Y, p).cover, Cover::may);
  // Moving v2's box off the tie (x [0.5, 5.25]: edge 0 is at least 0.25 S^2 > 0 at P) leaves no
  // candidate covering P: MUST_NOT.
  const Prim off = make_triangle(
      {vertex(20.5, 20.5, 10.5, 10.5), vertex(30.5, 30.5, 10.5, 10.5), vertex(0.5, 5.25, 5.5, 15.5)}, p.subpixel_bits);
  ASSERT_FALSE(off.stable);
  EXPECT_EQ(classify_exact(off, X, Y, p).cover, Cover::must_not);
}
// Shared edge with additive blending: 0.25 + 0.5 over black. Covered once: 64 (0.25*255 =
// 63.75) or 128 (127.5); covered twice (0.75*255 = 191.25 -> 191): not admissible by any state.
TEST(Coverage, SharedEdgeExactlyOnceUnderBlending) {
  scene::Scene s = test::make_scene(8, 8);
  scene::Blend add;
  add.color = {scene::BlendFactor::one, scene::BlendFactor::one, scene::BlendOp::add};
  add.alpha = add.color;
  test::add_tri(s, {at(s, 3.5, 0), at(s, 8, 4), at(s, 3.5, 8)}, {{0.25f, 0, 0, 1}, {0.25f, 0, 0, 1}, {0.25f, 0, 0, 1}})
      .state.blend = add;
  test::add_tri(s, {at(s, 3.5, 0), at(s, 3.5, 8), at(s, 0, 4)}, {{0.5f, 0, 0, 1}, {0.5f, 0, 0, 1}, {0.5f, 0, 0, 1}})
      .state.blend = add;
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

// Lines and points (docs/spec-rules.md §5). The cover of the only primitive at a pixel (MUST_NOT
// when the oracle lists no fragment there).
Cover cover_at(SceneOracle& o, std::int32_t x, std::int32_t y) {
  std::vector<PixelFragment> f;
  o.fragments(x, y, Relax{}, f);
  EXPECT_LE(f.size(), 1u);
  return f.empty() ? Cover::must_not : f[0].cover;
}

scene::Scene point_scene(double x, double y, float size) {
  scene::Scene s = test::make_scene(32, 32);
  scene::Draw d;
  d.topology = scene::Topology::point_list;
  d.vertices.position = {at(s, x, y)};
  d.state.point_size = size;
  s.draws.push_back(d);
  return s;
}

scene::Scene line_scene(double x0, double y0, double x1, double y1, float width = 1) {
  scene::Scene s = test::make_scene(32, 32);
  scene::Draw d;
  d.topology = scene::Topology::line_list;
  d.vertices.position = {at(s, x0, y0), at(s, x1, y1)};
  d.state.line_width = width;
  s.draws.push_back(d);
  return s;
}

// A device reporting strictLines with lavapipe's lineWidthGranularity (1/128).
// A strictLines device with binary32 arithmetic (the spec's 1 part in 10^5 would let a clipped
// end move by more than the MUST's margin).
PrecisionProfile strict_profile() {
  PrecisionProfile p = with_binary32(spec_profile());
  p.strict_lines = true;
  p.line_width_granularity = 1.0 / 128;
  return p;
}

// A point on the centre of pixel (10, 10). Size 1: the square [10, 11]^2 holds that centre with
// a margin of 1/2 pixel; the spec's size latitude (pointSizeGranularity <= 1: side 0.5..1.5,
// half 0.25..0.75) and the edge and snapping latitude (a subpixel each) keep it inside: MUST.
// The centre of pixel (11, 10) lies 1 pixel away, beyond 0.75 + 2/256: MUST_NOT. Size 3: the
// square [9, 12]^2 holds the centres of pixels 9..11 (1 pixel from the vertex < 1.25 - 2/256:
// MUST); pixel 12 lies 2 pixels away, beyond 1.75 + 2/256: MUST_NOT. Both profiles.
TEST(PointCoverage, SizeOneAndThreeOnAPixelCentre) {
  for (const PrecisionProfile& p : {spec_profile(), reference_profile()}) {
    const scene::Scene one_scene = point_scene(10.5, 10.5, 1);
    SceneOracle one(one_scene, p);
    EXPECT_EQ(cover_at(one, 10, 10), Cover::must) << p.name;
    EXPECT_EQ(cover_at(one, 11, 10), Cover::must_not) << p.name;
    EXPECT_EQ(cover_at(one, 10, 9), Cover::must_not) << p.name;
    const scene::Scene three_scene = point_scene(10.5, 10.5, 3);
    SceneOracle three(three_scene, p);
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) EXPECT_EQ(cover_at(three, 10 + dx, 10 + dy), Cover::must) << p.name;
    EXPECT_EQ(cover_at(three, 12, 10), Cover::must_not) << p.name;
    EXPECT_EQ(cover_at(three, 8, 10), Cover::must_not) << p.name;
    EXPECT_EQ(cover_at(three, 10, 12), Cover::must_not) << p.name;
  }
}

// Size 2 on the centre of pixel (10, 10): the square [9.5, 11.5]^2 has its edges exactly on the
// centres of pixels 9 and 11. The spec names no tie rule for a point's edges: MAY (the
// reference's own square is left/top inclusive, raster.hpp, so it covers 9 and not 11; both
// are admissible). Its centre pixel stays MUST, pixel 12 MUST_NOT.
TEST(PointCoverage, SampleExactlyOnTheSquaresEdgeIsMay) {
  for (const PrecisionProfile& p : {spec_profile(), reference_profile()}) {
    const scene::Scene o_scene = point_scene(10.5, 10.5, 2);
    SceneOracle o(o_scene, p);
    EXPECT_EQ(cover_at(o, 10, 10), Cover::must) << p.name;
    EXPECT_EQ(cover_at(o, 11, 10), Cover::may) << p.name;
    EXPECT_EQ(cover_at(o, 9, 10), Cover::may) << p.name;
    EXPECT_EQ(cover_at(o, 10, 11), Cover::may) << p.name;
    EXPECT_EQ(cover_at(o, 11, 11), Cover::may) << p.name;
    EXPECT_EQ(cover_at(o, 12, 10), Cover::must_not) << p.name;
  }
}

// A horizontal line of width 1 from (4.5, 10.5) to (20.5, 10.5), through the centres of row 10.
// strictLines: the rectangle [4.5, 20.5] x [10, 11] holds the centres of columns 5..19 with
// margin (>= 1 pixel from both ends, 1/2 from the sides) beyond the corner latitude: MUST; the
// centres of columns 4 and 20 lie on its end edges: MAY. Diamond-exit (the reference): the
// columns 5..19 lie a pixel inside both ends and y = 10.5 is inside row 10's diamond: MUST. The
// spec's non-strict lines (Bresenham's other algorithms may move a fragment by one unit):
// MAY. Row 11's centres lie 1/2 pixel outside the rectangle: MUST_NOT under strictLines, MAY
// for Bresenham (one unit of deviation). Row 13 is 3 pixels away, beyond width/2 + 1: MUST_NOT
// for all.
TEST(LineCoverage, HorizontalWidthOneThroughPixelCentres) {
  for (const PrecisionProfile& p : {strict_profile(), reference_profile(), spec_profile()}) {
    const bool must = p.strict_lines || p.nonstrict_lines == NonStrictLines::diamond_exit;
    const scene::Scene o_scene = line_scene(4.5, 10.5, 20.5, 10.5);
    SceneOracle o(o_scene, p);
    for (int x = 5; x <= 19; ++x)
      EXPECT_EQ(cover_at(o, x, 10), must ? Cover::must : Cover::may) << p.name << " x " << x;
    EXPECT_EQ(cover_at(o, 4, 10), Cover::may) << p.name;
    EXPECT_EQ(cover_at(o, 20, 10), Cover::may) << p.name;
    EXPECT_EQ(cover_at(o, 12, 11), p.strict_lines ? Cover::must_not : Cover::may) << p.name;
    EXPECT_EQ(cover_at(o, 12, 13), Cover::must_not) << p.name;
    EXPECT_EQ(cover_at(o, 25, 10), Cover::must_not) << p.name;
  }
}

// A diagonal of slope 1/2 from (4.5, 4.25) to (24.5, 14.25): at the centre of column x the line
// has y = 4.25 + (x - 4) / 2, so column 10 meets y = 7.25 and column 11 y = 7.75, both inside
// row 7's diamond (diamond-exit: pixels (10, 7) and (11, 7)); the centres (10.5, 7.5) and
// (11.5, 7.5) lie 0.25 vertically, 0.25 * 2 / sqrt 5 = 0.224 across, from the line, inside the
// width-1 rectangle: both rules cover them: MUST under both profiles. (11, 8) lies 0.75
// vertically (0.67 across) below: outside the rectangle (MUST_NOT under strictLines), within a
// unit of diamond-exit's (11, 7) (MAY under the reference).
TEST(LineCoverage, DiagonalPixelsBothRulesCover) {
  for (const PrecisionProfile& p : {strict_profile(), reference_profile()}) {
    const scene::Scene o_scene = line_scene(4.5, 4.25, 24.5, 14.25);
    SceneOracle o(o_scene, p);
    EXPECT_EQ(cover_at(o, 10, 7), Cover::must) << p.name;
    EXPECT_EQ(cover_at(o, 11, 7), Cover::must) << p.name;
    EXPECT_EQ(cover_at(o, 16, 10), Cover::must) << p.name;  // y(16.5) = 10.25
    EXPECT_EQ(cover_at(o, 11, 8), p.strict_lines ? Cover::must_not : Cover::may) << p.name;
    EXPECT_EQ(cover_at(o, 11, 11), Cover::must_not) << p.name;
  }
  // Slope 1 from (4.5, 4.5) to (14.5, 14.5) (x-major on the tie): the line runs through the
  // centres of (k, k), k = 5..13, a pixel inside both ends: MUST under both.
  for (const PrecisionProfile& p : {strict_profile(), reference_profile()}) {
    const scene::Scene o_scene = line_scene(4.5, 4.5, 14.5, 14.5);
    SceneOracle o(o_scene, p);
    for (int k = 5; k <= 13; ++k) EXPECT_EQ(cover_at(o, k, k), Cover::must) << p.name << " k " << k;
  }
}

// strictLines use lineWidth itself, not round(lineWidth): a horizontal line at y = 10.1 passes
// 0.4 pixel above row 10's centres. Width 1 holds them (0.4 < 1/2 by far more than the corner
// and snapping latitude): MUST; width 0.5 does not (0.4 > 1/4 by as much): MUST_NOT. The
// reference draws both one fragment wide (Bresenham: round(0.5) = 1 at least), row 10: MUST.
TEST(LineCoverage, StrictWidthIsNotRounded) {
  const scene::Scene one_scene = line_scene(4.5, 10.1, 20.5, 10.1, 1);
  SceneOracle one(one_scene, strict_profile());
  const scene::Scene half_scene = line_scene(4.5, 10.1, 20.5, 10.1, 0.5f);
  SceneOracle half(half_scene, strict_profile());
  const scene::Scene ref_scene = line_scene(4.5, 10.1, 20.5, 10.1, 0.5f);
  SceneOracle ref(ref_scene, reference_profile());
  for (int x = 6; x <= 18; x += 4) {
    EXPECT_EQ(cover_at(one, x, 10), Cover::must) << x;
    EXPECT_EQ(cover_at(half, x, 10), Cover::must_not) << x;
    EXPECT_EQ(cover_at(ref, x, 10), Cover::must) << x;
  }
}

// A line that leaves the viewport (its end at x = 40 of 32 pixels, clipped by a device at x = w,
// docs/lavapipe-numerics.md §1, or at a guard band): MUST only width/2 + 2 pixels inside the viewport.
TEST(LineCoverage, ClippedEndKeepsMustInside) {
  for (const PrecisionProfile& p : {strict_profile(), reference_profile()}) {
    const scene::Scene o_scene = line_scene(4.5, 10.5, 40.5, 10.5);
    SceneOracle o(o_scene, p);
    EXPECT_EQ(cover_at(o, 20, 10), Cover::must) << p.name;
    EXPECT_EQ(cover_at(o, 31, 10), Cover::may) << p.name;
  }
}

// A 32x32 framebuffer with the viewport (0, 0, 32, 24): its bottom border at window y = 24. A
// line from window (x0, y0) to (x1, y1) in it (clip w = 1).
scene::Scene line_in_short_viewport(double x0, double y0, double x1, double y1) {
  scene::Scene s = test::make_scene(32, 32);
  s.viewport = scene::Viewport{0, 0, 32, 24, 0, 1};
  const auto win = [](double x, double y) { return scene::Vec4{float(x / 16 - 1), float(y / 12 - 1), 0.5f, 1}; };
  scene::Draw d;
  d.topology = scene::Topology::line_list;
  d.vertices.position = {win(x0, y0), win(x1, y1)};
  s.draws.push_back(d);
  return s;
}

// Fragments beyond the viewport's border. A horizontal line at y = 23.9, 0.1 above the border:
// diamond-exit produces row 23 ((12.5, 23.5) is 0.4 from it); a non-strict device may move a
// fragment by one unit in y (§Bresenham Line Segment Rasterization; OpenGL 4.6 core §Basic Line
// Segment Rasterization, which leaves GL no other kind of line), to row 24, outside the
// viewport, whose centre (12.5, 24.5) lies 0.6 from the line, within width/2 + 1: MAY under the
// spec profile (softpipe draws such a fragment). Row 26 lies 2.6 away: MUST_NOT. strictLines:
// the rectangle ends 0.4 above row 24's centres: MUST_NOT. A vertical line from y = 20.5 down
// to 40.5, cut by the device at the border y = 24: row 24's centre lies 0.5 beyond the cut end
// (MAY, non-strict); row 28's lies 4.5 beyond the viewport, far beyond any fragment of the cut
// segment: MUST_NOT, although it lies on our uncut segment.
TEST(LineCoverage, NonStrictFragmentsBeyondTheViewportBorder) {
  const scene::Scene h = line_in_short_viewport(4.5, 23.9, 20.5, 23.9);
  const scene::Scene v = line_in_short_viewport(4.5, 20.5, 4.5, 40.5);
  for (const PrecisionProfile& p : {spec_profile(), with_binary32(spec_profile()), strict_profile()}) {
    SceneOracle oh(h, p);
    EXPECT_EQ(cover_at(oh, 12, 24), p.strict_lines ? Cover::must_not : Cover::may) << p.name;
    EXPECT_EQ(cover_at(oh, 12, 26), Cover::must_not) << p.name;
    SceneOracle ov(v, p);
    EXPECT_EQ(cover_at(ov, 4, 24), p.strict_lines ? Cover::must_not : Cover::may) << p.name;
    EXPECT_EQ(cover_at(ov, 4, 28), Cover::must_not) << p.name;
    // The same with a scissor of row 24 alone, wholly outside the viewport (the OpenGL campaigns'
    // softpipe seed 7241342): the deviated fragment is still there to meet it.
    scene::Scene hs = h;
    hs.scissor = scene::Scissor{0, 24, 32, 1};
    SceneOracle os(hs, p);
    EXPECT_EQ(cover_at(os, 12, 24), p.strict_lines ? Cover::must_not : Cover::may) << p.name;
    EXPECT_EQ(cover_at(os, 12, 23), Cover::must_not) << p.name;  // outside the scissor
  }
}

// A dropped line is caught where diamond-exit (the reference profile) or the rectangle decides.
TEST(LineCoverage, DroppedLineIsMissingCoverage) {
  const scene::Scene s = line_scene(4.5, 10.5, 20.5, 10.5);
  const image::Framebuffer clean = pipeline::render(s);
  pipeline::RenderOptions opt;
  opt.faults.add(pipeline::Fault::lines_points_dropped);
  const image::Framebuffer faulty = pipeline::render(s, opt);
  for (const PrecisionProfile& p : {reference_profile(), spec_profile()})
    EXPECT_TRUE(judge(s, clean, &clean, p).clean()) << p.name;
  const Verdict v = judge(s, faulty, &clean, reference_profile());
  ASSERT_GT(v.violation, 0u);
  EXPECT_EQ(v.violations[0].reason, Reason::missing_coverage);
  EXPECT_EQ(judge(s, faulty, &clean, spec_profile()).violation, 0u);  // non-strict: no MUST
}

}  // namespace
}  // namespace rasterproof::oracles

namespace rasterproof::oracles {
namespace {

// The exact barycentrics of pixel (x, y)'s centre for vertices at subpixel positions (vx, vy).
std::array<double, 3> exact_bary(const double vx[3], const double vy[3], std::int32_t x, std::int32_t y, double S) {
  const double X = x * S + S / 2, Y = y * S + S / 2;
  std::array<double, 3> e;
  for (int k = 0; k < 3; ++k) {
    const int a = (k + 1) % 3, b = (k + 2) % 3;
    e[k] = (vx[b] - vx[a]) * (Y - vy[a]) - (vy[b] - vy[a]) * (X - vx[a]);
  }
  const double D = e[0] + e[1] + e[2];
  return {e[0] / D, e[1] / D, e[2] / D};
}

// The linearised barycentrics (BaryBox::linearised) contain the barycentrics of every vertex
// position in the boxes: checked at the boxes' corners and at random points, on small and large
// triangles and pixels inside and outside them; and they are tighter than the plain box term on a
// 10-pixel triangle whose vertices may lie anywhere in a 2 x 2 subpixel box (either rounding).
TEST(Barycentrics, LinearisedBoundContainsEveryPositionAndIsTighter) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u01(0, 1);
  const double S = 256;
  int tighter = 0, trials = 0;
  for (double size : {3.0, 10.0, 200.0}) {
    for (int tri = 0; tri < 40; ++tri) {
      BaryBox bb;
      bb.S = S;
      for (int i = 0; i < 3; ++i) {
        bb.cx[i] = std::round((20 + size * u01(rng)) * S), bb.cy[i] = std::round((20 + size * u01(rng)) * S);
        bb.hx[i] = std::round(4 * u01(rng)) / 2, bb.hy[i] = std::round(4 * u01(rng)) / 2;
      }
      const double D = (bb.cx[1] - bb.cx[0]) * (bb.cy[2] - bb.cy[0]) - (bb.cy[1] - bb.cy[0]) * (bb.cx[2] - bb.cx[0]);
      if (D < 0) std::swap(bb.cx[1], bb.cx[2]), std::swap(bb.cy[1], bb.cy[2]);
      if ((bb.cx[1] - bb.cx[0]) * (bb.cy[2] - bb.cy[0]) - (bb.cy[1] - bb.cy[0]) * (bb.cx[2] - bb.cx[0]) < 64 * S)
        continue;
      BaryBox lin = bb;
      set_linearised(lin);
      for (int px = 0; px < 8; ++px) {
        const std::int32_t x = std::int32_t(18 + (size + 4) * u01(rng)), y = std::int32_t(18 + (size + 4) * u01(rng));
        const std::array<Iv, 3> plain = barycentrics(bb, x, y), tight = barycentrics(lin, x, y);
        for (int k = 0; k < 3; ++k) EXPECT_TRUE(tight[k].lo >= plain[k].lo && tight[k].hi <= plain[k].hi);
        for (int sample = 0; sample < 64 + 64; ++sample) {
          double vx[3], vy[3];
          for (int i = 0; i < 3; ++i) {
            // The first 64: corners of the six-dimensional box; then random points in it.
            const double sx = sample < 64 ? ((sample >> (2 * i)) & 1 ? 1 : -1) : 2 * u01(rng) - 1;
            const double sy = sample < 64 ? ((sample >> (2 * i + 1)) & 1 ? 1 : -1) : 2 * u01(rng) - 1;
            vx[i] = bb.cx[i] + sx * bb.hx[i], vy[i] = bb.cy[i] + sy * bb.hy[i];
          }
          const std::array<double, 3> b = exact_bary(vx, vy, x, y, S);
          for (int k = 0; k < 3; ++k)
            ASSERT_TRUE(b[k] >= tight[k].lo - 1e-15 && b[k] <= tight[k].hi + 1e-15)
                << "triangle size " << size << " pixel " << x << "," << y << " b" << k << " = " << b[k] << " not in ["
                << tight[k].lo << ", " << tight[k].hi << "]";
        }
        if (size == 10.0) {
          ++trials;
          tighter += tight[1].width() < 0.5 * plain[1].width();
        }
      }
    }
  }
  // On 10-pixel triangles the linearised bound is at least twice as tight in most cases.
  ASSERT_GT(trials, 100);
  EXPECT_GT(tighter, trials * 3 / 4);
}

}  // namespace
}  // namespace rasterproof::oracles

namespace rasterproof::oracles {
namespace {

// share_of_sum (the perspective weights' quotient): every n / (n + K) with n and K in their
// intervals lies inside it (a grid over both, negative n included), it is never wider than
// n / (n + K) in plain intervals, and with n in the numerator and the sum it is far tighter.
TEST(Intervals, ShareOfSumContainsEveryQuotientAndIsTighter) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-0.2, 2);
  int tighter = 0;
  for (int trial = 0; trial < 200; ++trial) {
    double a = u(rng), b = u(rng), c = std::abs(u(rng)), d = std::abs(u(rng));
    const Iv n(std::min(a, b), std::max(a, b)), K(std::min(c, d) + 0.01, std::max(c, d) + 0.01);
    const Iv sum = n + K;
    if (!(sum.lo > 0)) continue;
    const Iv w = share_of_sum(n, K, sum), plain = n / sum;
    const double ulps = 1e-14 * (1 + plain.mag());  // a few ULP of the bounds' rounding
    EXPECT_TRUE(w.lo >= plain.lo - ulps && w.hi <= plain.hi + ulps)
        << w.lo << " " << w.hi << " vs " << plain.lo << " " << plain.hi;
    tighter += w.width() < 0.9 * plain.width();
    for (int i = 0; i <= 16; ++i)
      for (int j = 0; j <= 16; ++j) {
        const double nn = n.lo + (n.hi - n.lo) * i / 16, kk = K.lo + (K.hi - K.lo) * j / 16;
        const double q = nn / (nn + kk);
        ASSERT_TRUE(q >= w.lo && q <= w.hi)
            << nn << " / (" << nn << " + " << kk << ") not in [" << w.lo << ", " << w.hi << "]";
      }
  }
  EXPECT_GT(tighter, 100);
}

}  // namespace
}  // namespace rasterproof::oracles
