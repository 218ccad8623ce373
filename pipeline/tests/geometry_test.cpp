// Vertex transforms, primitive assembly, clipping, viewport/snapping, setup/culling and
// interpolation, with hand-derived expectations.
#include <gtest/gtest.h>

#include <cmath>

#include "pipeline/assemble.hpp"
#include "pipeline/clip.hpp"
#include "pipeline/setup.hpp"
#include "pipeline/tests/test_util.hpp"
#include "pipeline/vertex.hpp"
#include "pipeline/viewport.hpp"

namespace rasterproof::pipeline {
namespace {

using scene::Topology;
using namespace test;

TEST(Assemble, StripAlternatesWindingAndProvokingVertex) {
  const auto first = assemble(Topology::triangle_strip, 5, std::nullopt, scene::ProvokingVertex::first);
  ASSERT_EQ(first.size(), 3u);
  EXPECT_EQ(first[0].v, (std::array<std::uint32_t, 3>{0, 1, 2}));
  EXPECT_EQ(first[1].v, (std::array<std::uint32_t, 3>{1, 3, 2}));
  EXPECT_EQ(first[2].v, (std::array<std::uint32_t, 3>{2, 3, 4}));
  EXPECT_EQ(first[0].provoking, 0u);
  EXPECT_EQ(first[1].provoking, 1u);
  EXPECT_EQ(first[2].provoking, 2u);
  const auto last = assemble(Topology::triangle_strip, 5, std::nullopt, scene::ProvokingVertex::last);
  EXPECT_EQ(last[0].provoking, 2u);
  EXPECT_EQ(last[1].provoking, 3u);
  EXPECT_EQ(last[2].provoking, 4u);
}

TEST(Assemble, FanListsLinesPointsAndIndices) {
  const auto fan = assemble(Topology::triangle_fan, 4, std::nullopt, scene::ProvokingVertex::first);
  ASSERT_EQ(fan.size(), 2u);
  EXPECT_EQ(fan[0].v, (std::array<std::uint32_t, 3>{1, 2, 0}));
  EXPECT_EQ(fan[1].v, (std::array<std::uint32_t, 3>{2, 3, 0}));
  EXPECT_EQ(fan[0].provoking, 1u);
  EXPECT_EQ(assemble(Topology::triangle_fan, 4, std::nullopt, scene::ProvokingVertex::last)[1].provoking, 3u);
  const auto list = assemble(Topology::triangle_list, 7, std::nullopt, scene::ProvokingVertex::last);
  ASSERT_EQ(list.size(), 2u);  // the 7th vertex is an incomplete primitive
  EXPECT_EQ(list[1].provoking, 5u);
  const auto strip = assemble(Topology::line_strip, 3, std::nullopt, scene::ProvokingVertex::first);
  ASSERT_EQ(strip.size(), 2u);
  EXPECT_EQ(strip[1].v[0], 1u);
  EXPECT_EQ(strip[1].v[1], 2u);
  EXPECT_EQ(strip[1].count, 2);
  const auto lines = assemble(Topology::line_list, 4, std::nullopt, scene::ProvokingVertex::last);
  EXPECT_EQ(lines[1].provoking, 3u);
  const auto pts = assemble(Topology::point_list, 3, std::nullopt, scene::ProvokingVertex::first);
  EXPECT_EQ(pts.size(), 3u);
  EXPECT_EQ(pts[2].count, 1);
  // Indexed: the index 9 is out of range (4 vertices): that triangle is dropped.
  const auto idx =
      assemble(Topology::triangle_list, 4, std::vector<std::uint32_t>{3, 2, 1, 0, 9, 1}, scene::ProvokingVertex::first);
  ASSERT_EQ(idx.size(), 1u);
  EXPECT_EQ(idx[0].v, (std::array<std::uint32_t, 3>{3, 2, 1}));
  EXPECT_EQ(idx[0].provoking, 3u);
}

// A strip and a fan that tile an 8x8 quad: with cull back every pixel is drawn (Vulkan's
// alternation keeps the second triangle counter-clockwise), with cull front none.
TEST(Setup, StripAndFanWindingWithCulling) {
  for (Topology t : {Topology::triangle_strip, Topology::triangle_fan}) {
    scene::Scene s = make_scene(8, 8);
    // strip: (0,0) (0,8) (8,0) (8,8): triangles (v0,v1,v2), (v1,v3,v2) both 2a = +64 px^2 (ccw
    // on screen). fan: (0,0) (0,8) (8,8) (8,0): (v1,v2,v0), (v2,v3,v0) both 2a = +64.
    std::vector<scene::Vec4> pos = t == Topology::triangle_strip
                                       ? std::vector<scene::Vec4>{at(s, 0, 0), at(s, 0, 8), at(s, 8, 0), at(s, 8, 8)}
                                       : std::vector<scene::Vec4>{at(s, 0, 0), at(s, 0, 8), at(s, 8, 8), at(s, 8, 0)};
    scene::Draw& d = add_draw(s, t, pos);
    d.state.cull = scene::CullMode::back;
    EXPECT_EQ(count_lit(render_scene(s)), 64);
    s.draws[0].state.cull = scene::CullMode::front;
    EXPECT_EQ(count_lit(render_scene(s)), 0);
    s.draws[0].state.cull = scene::CullMode::back;
    s.draws[0].state.front_face = scene::FrontFace::cw;
    EXPECT_EQ(count_lit(render_scene(s)), 0);
    s.draws[0].state.cull = scene::CullMode::front_and_back;
    EXPECT_EQ(count_lit(render_scene(s)), 0);
  }
}

TEST(Setup, VulkanFacingFormulaOnTheSpecExample) {
  // docs/spec-rules.md §2: (0,0),(1,0),(0,1) gives a = -1/2 (clockwise). In 8-bit fixed point: 2a = -65536.
  ScreenVertex a, b, c;
  a.x = 0, a.y = 0, b.x = 256, b.y = 0, c.x = 0, c.y = 256;
  EXPECT_EQ(twice_area(a, b, c), -65536);
  EXPECT_FALSE(is_front_facing(false, scene::FrontFace::ccw));
  EXPECT_TRUE(is_front_facing(false, scene::FrontFace::cw));
  TriangleSetup t;
  ASSERT_TRUE(orient_triangle(a, b, c, false, t));
  EXPECT_EQ(t.D, 65536);
  EXPECT_FALSE(orient_triangle(a, b, c, true, t));   // opposite to its polygon: skipped
  EXPECT_FALSE(orient_triangle(a, a, c, false, t));  // zero area
}

TEST(Setup, ZeroAreaTriangleDrawsNothing) {
  scene::Scene s = make_scene(8, 8);
  add_draw(s, Topology::triangle_list, {at(s, 1, 1), at(s, 4, 4), at(s, 7, 7)});
  EXPECT_EQ(count_lit(render_scene(s)), 0);
}

TEST(Viewport, SnapRoundsHalfToEvenAndTruncates) {
  std::int64_t v = 0;
  ASSERT_TRUE(snap(2.5 + 0.5 / 256, 8, SnapRule::nearest_even, v));  // 640.5 -> 640 (even)
  EXPECT_EQ(v, 640);
  ASSERT_TRUE(snap(2.5 + 1.5 / 256, 8, SnapRule::nearest_even, v));  // 641.5 -> 642
  EXPECT_EQ(v, 642);
  ASSERT_TRUE(snap(2.5 + 0.75 / 256, 8, SnapRule::truncate, v));  // 640.75 -> 640
  EXPECT_EQ(v, 640);
  ASSERT_TRUE(snap(-2.5 - 0.75 / 256, 8, SnapRule::truncate, v));  // towards zero: -640
  EXPECT_EQ(v, -640);
  ASSERT_TRUE(snap(1.0 / 32, 4, SnapRule::nearest_even, v));  // 0.5 -> 0
  EXPECT_EQ(v, 0);
  EXPECT_FALSE(snap(1e30, 8, SnapRule::nearest_even, v));
  EXPECT_FALSE(snap(std::nan(""), 8, SnapRule::nearest_even, v));
}

TEST(Viewport, TransformWithDepthRangeAndNegativeHeight) {
  scene::Viewport vp{10, 20, 100, -50, 0.25f, 0.75f};
  const ViewportTransform t = make_viewport_transform(vp, 8, SnapRule::nearest_even);
  ClippedVertex v;
  v.position = {0.5, 0.5, 0.5, 2};  // NDC (0.25, 0.25, 0.25)
  ScreenVertex sv;
  ASSERT_TRUE(to_screen(v, t, sv));
  EXPECT_DOUBLE_EQ(sv.xf, 50 * 0.25 + 60);    // 72.5
  EXPECT_DOUBLE_EQ(sv.yf, -25 * 0.25 - 5);    // o_y = 20 - 25 = -5 -> -11.25
  EXPECT_DOUBLE_EQ(sv.z, 0.5 * 0.25 + 0.25);  // 0.375
  EXPECT_EQ(sv.x, 72 * 256 + 128);
  EXPECT_EQ(sv.y, -11 * 256 - 64);
  EXPECT_DOUBLE_EQ(sv.inv_w, 0.5);
}

TEST(Vertex, PerspectiveAndLookAtGiveVulkanClipSpace) {
  scene::Perspective p{90, 1, 1, 3};
  const Mat4d P = perspective(p);
  // z_view = -1 (near) -> z_c = 0, w = 1; z_view = -3 (far) -> z_c = w = 3.
  EXPECT_NEAR(P[2][2] * -1 + P[2][3], 0, 1e-15);
  EXPECT_NEAR(P[2][2] * -3 + P[2][3], 3, 1e-15);
  EXPECT_DOUBLE_EQ(P[3][2], -1);
  EXPECT_NEAR(P[1][1], -1, 1e-15);  // y flipped, f = 1/tan(45 deg) = 1
  scene::LookAt l{{0, 0, 3}, {0, 0, 0}, {0, 1, 0}};
  const Mat4d V = look_at(l);
  // The origin is 3 units in front of the eye: view (0, 0, -3).
  EXPECT_NEAR(V[2][3], -3, 1e-15);
  EXPECT_NEAR(V[0][0], 1, 1e-15);
  // Object draw: a point at the origin through camera eye (0,0,3), fov 90, near 1, far 3 maps to
  // z_c = far / (n - f) * -3 + n f / (n - f) = 4.5 - 1.5 = 3 = w: the far plane.
  scene::Scene s = make_scene(8, 8);
  s.camera = scene::Camera{l, p};
  scene::Draw d;
  d.space = scene::Space::object;
  d.vertices.position = {{0, 0, 0, 1}, {1, 1, 2, 1}};
  const VertexOutput vo = run_vertex_stage(s, d);
  EXPECT_FLOAT_EQ(vo.vertices[0].position[2], 3);
  EXPECT_FLOAT_EQ(vo.vertices[0].position[3], 3);
  // (1, 1, 2): view (1, 1, -1) -> clip (1, -1, 0, 1): on the near plane, y flipped.
  EXPECT_FLOAT_EQ(vo.vertices[1].position[0], 1);
  EXPECT_FLOAT_EQ(vo.vertices[1].position[1], -1);
  EXPECT_NEAR(vo.vertices[1].position[2], 0, 1e-7);
  EXPECT_FLOAT_EQ(vo.vertices[1].position[3], 1);
  EXPECT_EQ(vo.vertices[1].varyings[0], 1.0f);  // default colour white
  // model matrix: translate x by +1 (row-major, column vectors)
  d.model = scene::Mat4{{{1, 0, 0, 1}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}}};
  EXPECT_FLOAT_EQ(run_vertex_stage(s, d).vertices[0].position[0], 1);
}

TEST(Clip, NearPlaneCutsTriangleAtZeroDepth) {
  // w = 1 everywhere; z = -1 + 2 x / 16 over the triangle (0,0) (16,0) (0,16): z >= 0 iff
  // x >= 8. Pixels: x >= 8 (centre > 8) and x + y < 15: 7 + 6 + ... + 1 = 28.
  scene::Scene s = make_scene(16, 16);
  add_draw(s, Topology::triangle_list, {at(s, 0, 0, -1), at(s, 16, 0, 1), at(s, 0, 16, -1)});
  const image::Framebuffer fb = render_scene(s);
  EXPECT_EQ(count_lit(fb), 28);
  EXPECT_FALSE(lit(fb, 7, 0));
  EXPECT_TRUE(lit(fb, 8, 0));
  EXPECT_TRUE(lit(fb, 14, 0));
  EXPECT_FALSE(lit(fb, 8, 7));
  // Without near clipping (fault no-near-clip) the whole triangle is drawn: x + y < 15: 120.
  EXPECT_EQ(count_lit(render_scene(s, with_fault(Fault::no_near_clip))), 120);
  // Depth clamp also turns near clipping off (no depth test: the framebuffer has no depth).
  s.draws[0].state.depth = scene::DepthState{};
  s.draws[0].state.depth->test = false;
  s.draws[0].state.depth->clamp = true;
  EXPECT_EQ(count_lit(render_scene(s)), 120);
}

TEST(Clip, TriangleCrossingWZeroKeepsOnlyTheFrontPart) {
  // A = (-.5,-.5,.5,1), B = (.5,-.5,.5,1), C = (0,-.5,-1.5,-1): z = w - 1/2 on all three, so the
  // near plane z = 0 cuts at w = 1/2, before w = 0: along A->C at t = 1/4: clip
  // (-.375,-.5,0,.5) -> NDC (-.75,-1); along B->C: NDC (.75,-1). Visible: the trapezoid
  // (4,4) (12,4) (14,0) (2,0) in a 16x16 window; its sides are x = 2 + y/2 and x = 14 - y/2.
  // Rows: y=0: centres 2.5..13.5 (12), y=1: 3.5..12.5 (10), y=2: 3.5..12.5 (10), y=3: 4.5..11.5 (8).
  scene::Scene s = make_scene(16, 16);
  add_draw(s, Topology::triangle_list, {{-0.5f, -0.5f, 0.5f, 1}, {0.5f, -0.5f, 0.5f, 1}, {0, -0.5f, -1.5f, -1}});
  const image::Framebuffer fb = render_scene(s);
  EXPECT_EQ(count_lit(fb), 40);
  EXPECT_TRUE(lit(fb, 2, 0));
  EXPECT_TRUE(lit(fb, 13, 0));
  EXPECT_FALSE(lit(fb, 14, 0));
  EXPECT_TRUE(lit(fb, 4, 3));
  EXPECT_FALSE(lit(fb, 3, 3));
  EXPECT_FALSE(lit(fb, 8, 4));
}

TEST(Clip, ClipperOutputsAreOnThePlanes) {
  ClipState st;
  ClipVertex a, b, c;
  a.position = {0, 0, -1, 1};
  b.position = {1, 0, 1, 1};
  c.position = {0, 1, 1, 1};
  ClippedVertex out[kMaxPolygonVertices];
  const int n = clip_triangle(a, b, c, st, out);
  ASSERT_EQ(n, 4);  // one corner cut off: a quadrilateral
  int on_plane = 0;
  for (int i = 0; i < n; ++i) {
    EXPECT_GE(out[i].position[2], 0);
    on_plane += out[i].position[2] == 0;
  }
  EXPECT_EQ(on_plane, 2);
  // NaN / Inf positions: discarded, never a crash.
  a.position = {std::nanf(""), 0, 0.5f, 1};
  EXPECT_EQ(clip_triangle(a, b, c, st, out), 0);
  a.position = {0, 0, 0.5f, INFINITY};
  EXPECT_EQ(clip_triangle(a, b, c, st, out), 0);
  // All behind the eye: nothing.
  a.position = {0, 0, 0.5f, -1};
  b.position = {1, 0, 0.5f, -1};
  c.position = {0, 1, 0.5f, -1};
  EXPECT_EQ(clip_triangle(a, b, c, st, out), 0);
}

TEST(Clip, HugeAndNonFiniteInputsNeverCrash) {
  scene::Scene s = make_scene(16, 16, scene::DepthFormat::d24);
  const float big = 3e38f, nan = std::nanf("");
  add_draw(s, Topology::triangle_list,
           {{-big, -big, 0.5f, 1},
            {big, -big, 0.5f, 1},
            {0, big, 0.5f, 1},  // huge: covers all
            {nan, 0, 0, 1},
            {1, 0, 0, 1},
            {0, 1, 0, 1},  // NaN: discarded
            {0, 0, 0.5f, 0},
            {1, 0, 0.5f, 0},
            {0, 1, 0.5f, 0},  // w = 0: nothing
            {0, 0, 0.5f, 1e-30f},
            {1e-30f, 0, 0.5f, 1e-30f},
            {0, 1e-30f, 0.5f, 1e-30f}},
           std::vector<scene::Vec4>(12, {nan, 1, 1, 1}));
  scene::Draw& lines = add_draw(s, Topology::line_list, {{-big, 0, 0.5f, 1}, {big, 0, 0.5f, 1}});
  lines.state.line_width = nan;
  scene::Draw& pts = add_draw(s, Topology::point_list, {{0, 0, 0.5f, 1}});
  pts.state.point_size = INFINITY;
  const image::Framebuffer fb = render_scene(s);
  // The huge triangle covers every pixel; its NaN red channel writes 0, green 255.
  for (std::uint32_t y = 0; y < 16; ++y)
    for (std::uint32_t x = 0; x < 16; ++x) EXPECT_EQ(rgba8(fb, x, y)[1], 255);
  EXPECT_EQ(rgba8(fb, 3, 3)[0], 0);
}

TEST(Interpolate, PerspectiveCorrectVersusNoperspective) {
  // v0 (0,0) w=1 red 0, v1 (8,0) w=3 red 1, v2 (0,8) w=1 red 0. At pixel (5,0), centre
  // (5.5, .5): screen weights b1 = 5.5/8 = .6875, b2 = .5/8, b0 = 1 - b1 - b2.
  // Perspective: f = (b1/3) / (b0 + b1/3 + b2) = (b1/3) / (1 - 2 b1/3) = .6875/1.625
  //   = .42307... -> 255 f = 107.88 -> 108.  Noperspective: f = b1 = .6875 -> 175.31 -> 175.
  scene::Scene s = make_scene(8, 8);
  add_draw(s, Topology::triangle_list, {at(s, 0, 0, 0.5, 1), at(s, 8, 0, 0.5, 3), at(s, 0, 8, 0.5, 1)},
           {{0, 0, 0, 1}, {1, 0, 0, 1}, {0, 0, 0, 1}});
  EXPECT_EQ(rgba8(render_scene(s), 5, 0)[0], 108);
  EXPECT_EQ(rgba8(render_scene(s, with_fault(Fault::no_perspective)), 5, 0)[0], 175);
  s.draws[0].state.interpolation = scene::Interpolation::noperspective;
  EXPECT_EQ(rgba8(render_scene(s), 5, 0)[0], 175);
  // Flat: the provoking vertex (first: v0, red 0; last: v2, red 0) -> use green to tell apart.
  s.draws[0].state.interpolation = scene::Interpolation::flat;
  s.draws[0].vertices.color = {{0, 1, 0, 1}, {1, 0, 0, 1}, {0, 0, 1, 1}};
  EXPECT_EQ(rgba8(render_scene(s), 5, 0), (std::array<int, 4>{0, 255, 0, 255}));
  s.draws[0].state.provoking_vertex = scene::ProvokingVertex::last;
  EXPECT_EQ(rgba8(render_scene(s), 5, 0), (std::array<int, 4>{0, 0, 255, 255}));
}

TEST(Interpolate, FlatStripUsesEachTrianglesProvokingVertex) {
  // Strip (0,0) (0,8) (8,0) (8,8): triangle 1 is (v1, v3, v2); provoking first v1, last v3.
  // Pixel (6,6) lies in triangle 1, pixel (1,1) in triangle 0 (first v0, last v2).
  scene::Scene s = make_scene(8, 8);
  scene::Draw& d = add_draw(s, Topology::triangle_strip, {at(s, 0, 0), at(s, 0, 8), at(s, 8, 0), at(s, 8, 8)},
                            {{1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1}, {1, 1, 1, 1}});
  d.state.interpolation = scene::Interpolation::flat;
  image::Framebuffer fb = render_scene(s);
  EXPECT_EQ(rgba8(fb, 1, 1), (std::array<int, 4>{255, 0, 0, 255}));
  EXPECT_EQ(rgba8(fb, 6, 6), (std::array<int, 4>{0, 255, 0, 255}));
  fb = render_scene(s, with_fault(Fault::provoking_last));
  EXPECT_EQ(rgba8(fb, 1, 1), (std::array<int, 4>{0, 0, 255, 255}));
  EXPECT_EQ(rgba8(fb, 6, 6), (std::array<int, 4>{255, 255, 255, 255}));
}

TEST(Raster, SubpixelBitsAndSnapRuleMoveEdges) {
  // Right edge at x = 2.5 + 0.75/256 (snapped 640.75 -> 641 at 8 bits, nearest): the centre 2.5 of
  // column 2 is strictly inside -> covered. Truncation snaps to 640 = 2.5: on a right edge,
  // exclusive -> not covered (fault snap-truncate).
  scene::Scene s = make_scene(8, 8);
  const double xr = 2.5 + 0.75 / 256;
  add_draw(s, Topology::triangle_list, {at(s, 0, 0), at(s, xr, 0), at(s, xr, 8)});
  EXPECT_TRUE(lit(render_scene(s), 2, 7));
  EXPECT_FALSE(lit(render_scene(s, with_fault(Fault::snap_truncate)), 2, 7));
  // Left edge at x = 2.5 + 1/64: at 8 bits the edge stays right of centre 2.5 -> column 2 not
  // covered; at 4 bits 1/64 = 0.25/16 rounds away: the edge sits on the centre, a left edge,
  // inclusive -> covered (fault subpixel-4).
  s.draws.clear();
  const double xl = 2.5 + 1.0 / 64;
  add_draw(s, Topology::triangle_list, {at(s, xl, 0), at(s, 8, 0), at(s, xl, 8)});
  EXPECT_FALSE(lit(render_scene(s), 2, 0));
  EXPECT_TRUE(lit(render_scene(s), 3, 0));
  EXPECT_TRUE(lit(render_scene(s, with_fault(Fault::subpixel_4)), 2, 0));
  RenderOptions o;
  o.subpixel_bits = 4;
  EXPECT_TRUE(lit(render_scene(s, o), 2, 0));
  o.subpixel_bits = 13;
  EXPECT_THROW(render_scene(s, o), std::invalid_argument);
}

TEST(Render, ScissorAndViewportLimitFragments) {
  scene::Scene s = make_scene(8, 8);
  add_draw(s, Topology::triangle_list, {at(s, -8, -8), at(s, 24, -8), at(s, -8, 24)});
  s.scissor = scene::Scissor{2, 3, 4, 2};
  EXPECT_EQ(count_lit(render_scene(s)), 8);
  s.scissor.reset();
  // Viewport (1, 1, 4, 4): the triangle in NDC covers everything, fragments stay in [1, 5)^2.
  s.viewport = scene::Viewport{1, 1, 4, 4, 0, 1};
  const image::Framebuffer fb = render_scene(s);
  EXPECT_EQ(count_lit(fb), 16);
  EXPECT_TRUE(lit(fb, 1, 1));
  EXPECT_FALSE(lit(fb, 5, 5));
}

TEST(Render, SixteenSamplesAreUnsupported) {
  scene::Scene s = make_scene(8, 8);
  s.framebuffer.samples = 16;
  EXPECT_THROW(render_scene(s), Unsupported);
}

TEST(Render, MultisampledPixelsResolveToTheirCoveredShare) {
  // A white rectangle over x in [0, 2.5]: in column 2 the standard locations left of 0.5 are
  // covered (2 of 4: x = 0.375, 0.125; 1 of 2: x = 0.25; 4 of 8), so the resolve is half white.
  for (std::uint32_t n : {2u, 4u, 8u}) {
    scene::Scene s = make_scene(4, 2, scene::DepthFormat::d24);
    s.framebuffer.samples = n;
    scene::test::add_rect(s, 0, 0, 2.5, 2, {1, 1, 1, 1}, 0.25).state.depth = scene::DepthState{};
    const image::Framebuffer fb = render_scene(s);
    EXPECT_EQ(fb.color8[fb.index(1, 0) * 4], 255) << n;
    EXPECT_EQ(fb.color8[fb.index(2, 0) * 4], 128) << n;  // 127.5 stored round half up: 128
    EXPECT_EQ(fb.color8[fb.index(3, 0) * 4], 0) << n;
    // Depth is sample 0's: covered for 4 samples (x = 0.375), not for 2 (0.75) or 8 (0.5625).
    EXPECT_EQ(fb.depth[fb.index(2, 0)] != fb.depth[fb.index(3, 0)], n == 4) << n;
  }
}

TEST(Render, PolygonModeLineAndPoint) {
  // Triangle (0.5,0.5) (6.5,0.5) (0.5,6.5): line mode draws its three edges.
  scene::Scene s = make_scene(8, 8);
  scene::Draw& d = add_draw(s, Topology::triangle_list, {at(s, 0.5, 0.5), at(s, 6.5, 0.5), at(s, 0.5, 6.5)});
  d.state.polygon_mode = scene::PolygonMode::point;
  EXPECT_EQ(picture(render_scene(s)),
            "#.....#.\n"
            "........\n"
            "........\n"
            "........\n"
            "........\n"
            "........\n"
            "#.......\n"
            "........\n");
  s.draws[0].state.polygon_mode = scene::PolygonMode::line;
  // Edges: (0,0)->(6,0) row 0 columns 0..5; (6,0)->(0,6) diagonal: columns 6..1 (start
  // inclusive, end exclusive) at rows 0..5; (0,6)->(0,0) column 0 rows 6..1.
  EXPECT_EQ(picture(render_scene(s)),
            "#######.\n"
            "#....#..\n"
            "#...#...\n"
            "#..#....\n"
            "#.#.....\n"
            "##......\n"
            "#.......\n"
            "........\n");
}

}  // namespace
}  // namespace rasterproof::pipeline
