// Rasterization: top-left rule, shared edges, lines (seed 000's DDA), points.
#include <gtest/gtest.h>

#include "pipeline/raster.hpp"
#include "pipeline/tests/test_util.hpp"

namespace rasterproof::pipeline {
namespace {

using scene::Topology;
using namespace test;

TEST(Raster, SmallTriangleCoversExpectedCentres) {
  // Triangle (1,1) (5,1) (1,5) in an 8x8 framebuffer. Centre (x+.5, y+.5) is inside when
  // x+.5 > 1, y+.5 > 1 and (x+.5)+(y+.5) < 6, i.e. x >= 1, y >= 1, x + y < 5; a centre with
  // x + y = 5, e.g. (4.5, 1.5), lies exactly on the hypotenuse, a bottom-right edge: out.
  scene::Scene s = make_scene(8, 8);
  add_draw(s, Topology::triangle_list, {at(s, 1, 1), at(s, 5, 1), at(s, 1, 5)});
  const image::Framebuffer fb = render_scene(s);
  EXPECT_EQ(picture(fb),
            "........\n"
            ".###....\n"
            ".##.....\n"
            ".#......\n"
            "........\n"
            "........\n"
            "........\n"
            "........\n");
}

TEST(Raster, TopLeftEdgesThroughPixelCentresAreInclusive) {
  // Square [1.5, 4.5] x [1.5, 4.5]: left edge x = 1.5 and top edge y = 1.5 run through pixel
  // centres of column 1 / row 1 (covered), right edge x = 4.5 and bottom y = 4.5 through column
  // 4 / row 4 (not covered). Two triangles sharing the diagonal.
  scene::Scene s = make_scene(8, 8);
  add_draw(s, Topology::triangle_list,
           {at(s, 1.5, 1.5), at(s, 4.5, 1.5), at(s, 4.5, 4.5), at(s, 1.5, 1.5), at(s, 4.5, 4.5), at(s, 1.5, 4.5)});
  const image::Framebuffer fb = render_scene(s);
  EXPECT_EQ(picture(fb),
            "........\n"
            ".###....\n"
            ".###....\n"
            ".###....\n"
            "........\n"
            "........\n"
            "........\n"
            "........\n");
}

// Split square with a counter per pixel: each pixel must get exactly one of the two triangles.
TEST(Raster, SplitSquareCoversEachCentreExactlyOnce) {
  for (int variant = 0; variant < 2; ++variant) {
    scene::Scene s = make_scene(8, 8);
    s.draws.clear();
    // Square [0.5, 6.5]^2: corners at pixel centres, diagonal through centres too.
    const scene::Vec4 a = at(s, 0.5, 0.5), b = at(s, 6.5, 0.5), c = at(s, 6.5, 6.5), d = at(s, 0.5, 6.5);
    scene::Draw& t1 = variant == 0 ? add_draw(s, Topology::triangle_list, {a, b, c})
                                   : add_draw(s, Topology::triangle_list, {a, b, d});
    t1.vertices.color = {{1, 0, 0, 1}, {1, 0, 0, 1}, {1, 0, 0, 1}};
    t1.state.blend = scene::Blend{{scene::BlendFactor::one, scene::BlendFactor::one, scene::BlendOp::add},
                                  {scene::BlendFactor::one, scene::BlendFactor::one, scene::BlendOp::add},
                                  {0, 0, 0, 0}};
    scene::Draw t2 = t1;
    t2.vertices.position = variant == 0 ? std::vector<scene::Vec4>{a, c, d} : std::vector<scene::Vec4>{b, c, d};
    t2.vertices.color = {{0, 1, 0, 1}, {0, 1, 0, 1}, {0, 1, 0, 1}};
    s.draws.push_back(t2);
    auto expect_once = [&](const RenderOptions& opt, int expected_double, int expected_none) {
      const image::Framebuffer fb = render_scene(s, opt);
      int doubles = 0, none = 0;
      for (std::uint32_t y = 0; y < 8; ++y)
        for (std::uint32_t x = 0; x < 8; ++x) {
          const auto p = rgba8(fb, x, y);
          const bool inside = x <= 6 && y <= 6;  // centres in [0.5, 6.5]: closed square
          const int hits = (p[0] == 255) + (p[1] == 255);
          if (hits == 2) ++doubles;
          if (inside && hits == 0) ++none;
        }
      EXPECT_EQ(doubles, expected_double) << "variant " << variant;
      EXPECT_EQ(none, expected_none) << "variant " << variant;
      return fb;
    };
    // Top-left: rows/columns 0..5 covered (left/top edges in, right/bottom out), diagonal
    // centres owned by exactly one triangle: 36 pixels, none twice.
    const image::Framebuffer fb = expect_once({}, 0, 13);
    EXPECT_EQ(count_lit(fb), 36);
    // Variant 0: the diagonal a-c is the left edge of the upper-right (red) triangle a,b,c and
    // the right edge of the lower-left (green) one: red owns its centres.
    if (variant == 0) {
      for (std::uint32_t i = 0; i < 6; ++i) EXPECT_EQ(rgba8(fb, i, i), (std::array<int, 4>{255, 0, 0, 255})) << i;
    } else {
      // Variant 1: diagonal b-d runs down-left; it is the bottom-right edge of a,b,d (red) and
      // the top-left edge of b,c,d (green): green owns (6-i, i)... for i = 1..5 inside 0..5.
      for (std::uint32_t i = 1; i < 6; ++i) EXPECT_EQ(rgba8(fb, 6 - i, i), (std::array<int, 4>{0, 255, 0, 255})) << i;
    }
    // ties-both: every edge inclusive, so the closed square's 7x7 centres are all covered and
    // the 7 centres on the shared diagonal, (i+.5, i+.5) for i = 0..6 (variant 0) or
    // (6-i+.5, i+.5) (variant 1), are covered twice.
    expect_once(with_fault(Fault::ties_both), 7, 0);
  }
}

TEST(Raster, FillRuleOwnershipOfSharedDiagonal) {
  // Square [0,4]^2 split along the diagonal (0,0)-(4,4): centres (i+.5, i+.5) lie on it.
  // Upper-right triangle (0,0),(4,0),(4,4): the diagonal is its left edge (interior to the
  // right) -> top-left rule gives it the diagonal pixels.
  scene::Scene s = make_scene(4, 4);
  add_draw(s, Topology::triangle_list, {at(s, 0, 0), at(s, 4, 0), at(s, 4, 4)},
           {{1, 0, 0, 1}, {1, 0, 0, 1}, {1, 0, 0, 1}});
  add_draw(s, Topology::triangle_list, {at(s, 0, 0), at(s, 4, 4), at(s, 0, 4)},
           {{0, 1, 0, 1}, {0, 1, 0, 1}, {0, 1, 0, 1}});
  const image::Framebuffer fb = render_scene(s);
  for (std::uint32_t i = 0; i < 4; ++i) {
    EXPECT_EQ(rgba8(fb, i, i), (std::array<int, 4>{255, 0, 0, 255})) << i;
  }
  EXPECT_EQ(count_lit(fb), 16);
  // fill-bottom-right hands the diagonal to the lower-left (green) triangle.
  const image::Framebuffer br = render_scene(s, with_fault(Fault::fill_bottom_right));
  for (std::uint32_t i = 0; i < 4; ++i) EXPECT_EQ(rgba8(br, i, i), (std::array<int, 4>{0, 255, 0, 255})) << i;
}

TEST(Raster, EdgeFunctionInclusionRule) {
  // Direct check of the tie classification on the oriented (D > 0) triangle (0,0),(1,0),(0,1).
  EXPECT_TRUE(edge_inclusive(FillRule::top_left, 1, 0));    // top edge
  EXPECT_TRUE(edge_inclusive(FillRule::top_left, 0, -1));   // left edge
  EXPECT_FALSE(edge_inclusive(FillRule::top_left, -1, 1));  // hypotenuse: bottom-right
  EXPECT_FALSE(edge_inclusive(FillRule::bottom_right, 1, 0));
  EXPECT_TRUE(edge_inclusive(FillRule::bottom_right, -1, 1));
  EXPECT_TRUE(edge_inclusive(FillRule::inclusive, -1, 1));
  EXPECT_FALSE(edge_inclusive(FillRule::exclusive, 1, 0));
  EXPECT_EQ(floor_div(-1, 256), -1);
  EXPECT_EQ(floor_div(-256, 256), -1);
  EXPECT_EQ(ceil_div(-1, 256), 0);
  EXPECT_EQ(ceil_div(257, 256), 2);
}

TEST(Raster, WatertightFanOfSharedEdges) {
  // A fan of 6 triangles around (8.25, 8.1) with irregular rim points; blending ONE+ONE with
  // colour 1/255 per triangle counts the coverage of each pixel: every pixel inside the hull is
  // exactly 1, none 2.
  scene::Scene s = make_scene(16, 16);
  const double cx = 8.25, cy = 8.1;
  const double rim[6][2] = {{2.3, 1.7}, {13.9, 2.2}, {15.1, 9.05}, {12.4, 14.7}, {3.3, 15.2}, {0.7, 7.5}};
  std::vector<scene::Vec4> pos;
  pos.push_back(at(s, cx, cy));
  for (auto& r : rim) pos.push_back(at(s, r[0], r[1]));
  pos.push_back(at(s, rim[0][0], rim[0][1]));
  const float k = 1.0f / 255;
  scene::Draw& d = add_draw(s, Topology::triangle_fan, pos, std::vector<scene::Vec4>(pos.size(), {k, k, k, 1}));
  d.state.blend = scene::Blend{{scene::BlendFactor::one, scene::BlendFactor::one, scene::BlendOp::add},
                               {scene::BlendFactor::zero, scene::BlendFactor::one, scene::BlendOp::add},
                               {0, 0, 0, 0}};
  const image::Framebuffer fb = render_scene(s);
  int ones = 0, more = 0;
  for (std::uint32_t y = 0; y < 16; ++y)
    for (std::uint32_t x = 0; x < 16; ++x) {
      const int v = rgba8(fb, x, y)[0];
      ones += v == 1;
      more += v > 1;
    }
  EXPECT_EQ(more, 0);
  EXPECT_GT(ones, 120);
  // With ties-both, samples on the shared spokes are counted twice wherever a centre lies
  // exactly on one; the spoke to (15.1, 9.05)... not guaranteed; use the exact-diagonal test.
}

TEST(Raster, SeedLineFrom00To43) {
  // Seed 000: the line from (0,0) to (4,3) lights the pixels found by rounding the
  // intersections with x = 0..4: y = 0, 1, 2, 2, 3 (3/4 = 0.75 -> 1, 1.5 -> 2, 2.25 -> 2).
  // In Vulkan's framebuffer the seed's pixel (i, j) has its centre at (i + .5, j + .5), so the
  // seed's line is (0.5, 0.5) -> (4.5, 3.5). Vulkan's diamond-exit rule leaves out the last
  // endpoint's pixel (4, 3); a strip that goes on from (4,3) draws it.
  scene::Scene s = make_scene(8, 5);
  add_draw(s, Topology::line_list, {at(s, 0.5, 0.5), at(s, 4.5, 3.5)});
  EXPECT_EQ(picture(render_scene(s)),
            "#.......\n"
            ".#......\n"
            "..##....\n"
            "........\n"
            "........\n");
  s.draws.clear();
  add_draw(s, Topology::line_strip, {at(s, 0.5, 0.5), at(s, 4.5, 3.5), at(s, 7.5, 3.5)});
  EXPECT_EQ(picture(render_scene(s)),
            "#.......\n"
            ".#......\n"
            "..##....\n"
            "....###.\n"
            "........\n");
}

TEST(Raster, LineDirectionsAndMajorAxis) {
  scene::Scene s = make_scene(6, 6);
  // Reverse direction: (4.5,3.5) -> (0.5,0.5) starts at (4,3), ends before (0,0). At x centre
  // 2.5 the y is exactly 2.0 (boundary): slope 3/4 > 0 picks row 2.
  add_draw(s, Topology::line_list, {at(s, 4.5, 3.5), at(s, 0.5, 0.5)});
  EXPECT_EQ(picture(render_scene(s)),
            "......\n"
            ".#....\n"
            "..##..\n"
            "....#.\n"
            "......\n"
            "......\n");
  // y-major vertical line (2.5, 0.5) -> (2.5, 4.5): rows 0..3 in column 2.
  s.draws.clear();
  add_draw(s, Topology::line_list, {at(s, 2.5, 0.5), at(s, 2.5, 4.5)});
  EXPECT_EQ(picture(render_scene(s)),
            "..#...\n"
            "..#...\n"
            "..#...\n"
            "..#...\n"
            "......\n"
            "......\n");
  // Horizontal line along a row boundary y = 2.0: slope 0 -> the row above (1).
  s.draws.clear();
  add_draw(s, Topology::line_list, {at(s, 0.5, 2.0), at(s, 4.5, 2.0)});
  EXPECT_EQ(picture(render_scene(s)),
            "......\n"
            "####..\n"
            "......\n"
            "......\n"
            "......\n"
            "......\n");
  // Wide line (width 3) around row 2: rows 1..3.
  s.draws.clear();
  scene::Draw& d = add_draw(s, Topology::line_list, {at(s, 0.5, 2.5), at(s, 4.5, 2.5)});
  d.state.line_width = 3;
  EXPECT_EQ(picture(render_scene(s)),
            "......\n"
            "####..\n"
            "####..\n"
            "####..\n"
            "......\n"
            "......\n");
}

TEST(Raster, PointsAreSquaresOfTheirSize) {
  scene::Scene s = make_scene(8, 8);
  scene::Draw& d = add_draw(s, Topology::point_list, {at(s, 2.5, 2.5), at(s, 6, 6)});
  d.state.point_size = 1;
  // Size 1 at a centre: one pixel. Size 1 at (6,6) (a pixel corner): square [5.5, 6.5)^2 holds
  // the centre (6.5, 6.5)? No: 6.5 is excluded; it holds (5.5, 5.5) only -> pixel (5,5).
  EXPECT_EQ(picture(render_scene(s)),
            "........\n"
            "........\n"
            "..#.....\n"
            "........\n"
            "........\n"
            ".....#..\n"
            "........\n"
            "........\n");
  d.state.point_size = 3;
  s.draws.back().state.point_size = 3;
  // Size 3 at (2.5, 2.5): centres in [1, 4): columns/rows 1..3. At (6, 6): [4.5, 7.5): 4..6.
  EXPECT_EQ(picture(render_scene(s)),
            "........\n"
            ".###....\n"
            ".###....\n"
            ".###....\n"
            "....###.\n"
            "....###.\n"
            "....###.\n"
            "........\n");
}

}  // namespace
}  // namespace rasterproof::pipeline
