// Coverage, facing, clipping and snapping properties.
#include <algorithm>
#include <cmath>

#include "properties/harness.hpp"
#include "properties/props.hpp"
#include "properties/scenes.hpp"
#include "scene/multisample.hpp"

namespace rasterproof::properties {

namespace {

using Tri = std::vector<std::array<double, 2>>;
constexpr std::uint32_t kW = 32, kH = 32;

int red(const image::Framebuffer& fb, std::uint32_t x, std::uint32_t y) { return rgba8_at(fb, x, y)[0]; }

// A rectangle [x0,x1] x [y0,y1] whose sides lie a quarter pixel off the pixel centres, cut into
// a grid of cells whose interior vertices sit anywhere on the quarter-pixel grid (so interior
// edges often pass exactly through centres), each cell split on a random diagonal.
struct Mesh {
  double x0, y0, x1, y1;
  std::vector<Tri> triangles;
};

rc::Gen<Mesh> partition_mesh() {
  return rc::gen::exec([] {
    Mesh m;
    const int cx = *rc::gen::inRange(1, 4), cy = *rc::gen::inRange(1, 4);
    m.x0 = *rc::gen::inRange(0, 6) + 0.25;
    m.y0 = *rc::gen::inRange(0, 6) + 0.25;
    m.x1 = m.x0 + 4.0 * cx + *rc::gen::inRange(0, 8) + 0.5;
    m.y1 = m.y0 + 4.0 * cy + *rc::gen::inRange(0, 8) + 0.5;
    // Grid vertices: borders fixed, interior jittered by up to a cell on the quarter grid,
    // keeping the columns and rows ordered so the cells stay convex enough (any simple
    // quadrilateral split on a diagonal that lies inside it tiles the rectangle).
    std::vector<double> xs(cx + 1), ys(cy + 1);
    for (int i = 0; i <= cx; ++i) xs[i] = m.x0 + (m.x1 - m.x0) * i / cx;
    for (int j = 0; j <= cy; ++j) ys[j] = m.y0 + (m.y1 - m.y0) * j / cy;
    auto q = [](double v) { return std::round(v * 4) / 4; };
    for (int i = 1; i < cx; ++i) xs[i] = q(xs[i]) + *rc::gen::inRange(-2, 3) * 0.25;
    for (int j = 1; j < cy; ++j) ys[j] = q(ys[j]) + *rc::gen::inRange(-2, 3) * 0.25;
    for (int j = 0; j < cy; ++j)
      for (int i = 0; i < cx; ++i) {
        const std::array<double, 2> a{xs[i], ys[j]}, b{xs[i + 1], ys[j]}, c{xs[i + 1], ys[j + 1]}, d{xs[i], ys[j + 1]};
        const bool flip = *rc::gen::arbitrary<bool>();
        const bool reverse = *rc::gen::arbitrary<bool>();  // winding does not matter
        Tri t1 = flip ? Tri{a, b, c} : Tri{a, b, d};
        Tri t2 = flip ? Tri{a, c, d} : Tri{b, c, d};
        if (reverse) std::swap(t1[1], t1[2]);
        m.triangles.push_back(t1);
        m.triangles.push_back(t2);
      }
    return m;
  });
}

// The mesh drawn additively in colour code k (red k/255): every sample inside the rectangle is
// covered exactly once. The rendering is judged by the envelope under the target's profile, so
// on the reference (round to nearest, double arithmetic) each covered pixel holds exactly k and
// a sample covered twice 2k, and on a spec device a one-cover value is within the conversion's
// neighbours (fundamentals.adoc §Conversion from Floating-Point to Normalized Fixed-Point) and
// the interpolation and blend budgets (docs/tolerances.md). k runs from 1 (where a truncating
// device may store 0, as if uncovered) to 32: the larger codes keep no, one and two covers
// apart by more than the spec profile's few LSB of latitude. A case whose image differs from
// the exact codes (and is permitted) is tagged.
void partition_covers_once(targets::Target& t) {
  const Mesh m = *partition_mesh();
  const bool separate_draws = *rc::gen::arbitrary<bool>();
  const int k = *rc::gen::inRange(1, 33);
  scene::Scene s = blank(kW, kH);
  const scene::Vec4 colour{float(k) / 255, 0, 0, 1};
  if (separate_draws) {
    for (const Tri& tri : m.triangles) additive(add_triangles(s, tri, colour));
  } else {
    Tri all;
    for (const Tri& tri : m.triangles) all.insert(all.end(), tri.begin(), tri.end());
    additive(add_triangles(s, all, colour));
  }
  record_case("coverage-partition-exactly-once", s);
  const image::Framebuffer fb = render_case(t, s);
  assert_permitted(t, s, fb, "colour code " + std::to_string(k) + " drawn once per sample");
  bool exact = true;
  for (std::uint32_t y = 0; y < kH; ++y)
    for (std::uint32_t x = 0; x < kW; ++x) {
      const double cxp = x + 0.5, cyp = y + 0.5;
      const bool inside = cxp > m.x0 && cxp < m.x1 && cyp > m.y0 && cyp < m.y1;
      exact = exact && red(fb, x, y) == (inside ? k : 0);
    }
  if (!exact) RC_TAG("permitted, not the exact code");
}

// Axis-aligned rectangle with its edges exactly on pixel-centre rows and columns: under the
// top-left rule the top and left edges are in, the bottom and right edges out.
void top_left_ownership(targets::Target& t) {
  const int x0 = *rc::gen::inRange(0, 12), y0 = *rc::gen::inRange(0, 12);
  const int x1 = x0 + *rc::gen::inRange(1, 12), y1 = y0 + *rc::gen::inRange(1, 12);
  scene::Scene s = blank(kW, kH);
  add_rect(s, x0 + 0.5, y0 + 0.5, x1 + 0.5, y1 + 0.5, {1, 1, 1, 1});
  record_case("coverage-top-left-rule", s);
  const image::Framebuffer fb = render_case(t, s);
  for (std::uint32_t y = 0; y < kH; ++y)
    for (std::uint32_t x = 0; x < kW; ++x) {
      const bool in = int(x) >= x0 && int(x) < x1 && int(y) >= y0 && int(y) < y1;
      RC_ASSERT((red(fb, x, y) == 255) == in);
    }
}

void winding_reversal(targets::Target& t) {
  Tri tri = *triangle_in(kW, kH);
  scene::Scene a = blank(kW, kH), b = blank(kW, kH);
  add_triangles(a, tri, {1, 1, 1, 1});
  std::swap(tri[1], tri[2]);
  add_triangles(b, tri, {1, 1, 1, 1});
  record_case("coverage-winding-reversal", a);
  RC_ASSERT(render_case(t, a).color8 == render_case(t, b).color8);
}

// Facing from the exact signed area: counter-clockwise on screen (y down) is front for
// front_face ccw; cull back keeps exactly the front faces and cull front exactly the back ones,
// each identical to the unculled image or empty.
void cull_consistency(targets::Target& t) {
  const Tri tri = *triangle_in(kW, kH, 8);
  const bool cw_front = *rc::gen::arbitrary<bool>();
  // Vulkan's a = -1/2 sum (x_i y_{i+1} - x_{i+1} y_i); a > 0 is counter-clockwise on screen.
  double a = 0;
  for (int i = 0; i < 3; ++i) a += tri[i][0] * tri[(i + 1) % 3][1] - tri[(i + 1) % 3][0] * tri[i][1];
  a *= -0.5;
  const bool front = cw_front ? a < 0 : a > 0;
  auto img = [&](scene::CullMode c) {
    scene::Scene s = blank(kW, kH);
    scene::Draw& d = add_triangles(s, tri, {1, 1, 1, 1});
    d.state.cull = c;
    d.state.front_face = cw_front ? scene::FrontFace::cw : scene::FrontFace::ccw;
    record_case("coverage-cull-consistency", s);
    return render_case(t, s).color8;
  };
  const auto none = img(scene::CullMode::none);
  const auto empty = render_case(t, blank(kW, kH)).color8;
  RC_PRE(none != empty);  // a sliver between pixel centres covers nothing: no facing to see
  RC_ASSERT(img(scene::CullMode::back) == (front ? none : empty));
  RC_ASSERT(img(scene::CullMode::front) == (front ? empty : none));
  RC_ASSERT(img(scene::CullMode::front_and_back) == empty);
}

void integer_translation(targets::Target& t) {
  const Tri tri = *triangle_in(16, 16);
  const int dx = *rc::gen::inRange(0, 16), dy = *rc::gen::inRange(0, 16);
  scene::Scene a = blank(kW, kH), b = blank(kW, kH);
  add_triangles(a, tri, {1, 1, 1, 1});
  Tri moved = tri;
  for (auto& p : moved) p[0] += dx, p[1] += dy;
  add_triangles(b, moved, {1, 1, 1, 1});
  record_case("coverage-integer-translation", a);
  const image::Framebuffer fa = render_case(t, a), fbm = render_case(t, b);
  for (std::uint32_t y = 0; y < 16; ++y)
    for (std::uint32_t x = 0; x < 16; ++x) RC_ASSERT(red(fa, x, y) == red(fbm, x + dx, y + dy));
}

// A primitive entirely in front of the near plane (z < 0 at every vertex) is clipped away.
void behind_near_plane(targets::Target& t) {
  const Tri tri = *triangle_in(kW, kH);
  scene::Scene s = blank(kW, kH);
  const double z = -double(*rc::gen::inRange(1, 100)) / 100.0;
  add_triangles(s, tri, {1, 1, 1, 1}, z);
  record_case("clip-near-plane", s);
  RC_ASSERT(render_case(t, s).color8 == render_case(t, blank(kW, kH)).color8);
}

// The reference snaps window coordinates to the nearest 1/256 pixel: a left edge at
// k + 1/2 + d covers the centre k + 1/2 exactly when round(256 d) <= 0.
void snaps_to_nearest_256th(targets::Target& t) {
  const int k = *rc::gen::inRange(2, 20);
  const int q = *rc::gen::inRange(-8, 9);  // d = q / 1024 px: 1/4 of a snapping step
  const double x = k + 0.5 + q / 1024.0;
  scene::Scene s = blank(kW, kH);
  add_triangles(s, {{x, 0}, {kW, 0}, {x, double(kH)}}, {1, 1, 1, 1});
  record_case("snap-nearest-256th", s);
  const image::Framebuffer fb = render_case(t, s);
  // round half to even on the 1/256 grid: q/4 steps; ties at q = +-2 go to even (0 for +-2).
  const double steps = q / 4.0;
  const double snapped = std::nearbyint(steps);  // default rounding mode: ties to even
  RC_ASSERT((red(fb, k, 5) == 255) == (snapped <= 0));
}

// A point of size 2..6 covers the pixel that contains its position: that pixel's centre lies
// within 1/2 pixel of it on each axis, inside the square of side PointSize even at the size's
// latitude (half the pointSizeGranularity, at most 1/2) and a subpixel of edge precision
// (primsrast.adoc §Basic Point Rasterization). A horizontal line through the centres of a row,
// 4..16 pixels long, produces fragments (§Basic Line Segment Rasterization: the rectangle covers
// the row's centres between its ends; §Bresenham Line Segment Rasterization: diamond-exit gives
// one per column, other algorithms at most one fewer).
void points_and_lines_drawn(targets::Target& t) {
  const int size = *rc::gen::inRange(2, 7);
  const double px = *rc::gen::inRange(6 * 16, 26 * 16) / 16.0, py = *rc::gen::inRange(6 * 16, 14 * 16) / 16.0;
  const int x0 = *rc::gen::inRange(2, 14), len = *rc::gen::inRange(4, 17), row = *rc::gen::inRange(20, 30);
  scene::Scene s = blank(kW, kH);
  scene::Draw point;
  point.topology = scene::Topology::point_list;
  point.vertices.position = {clip_at(s, px, py)};
  point.vertices.color = {{1, 0, 0, 1}};
  point.state.point_size = float(size);
  s.draws.push_back(point);
  scene::Draw line;
  line.topology = scene::Topology::line_list;
  line.vertices.position = {clip_at(s, x0 + 0.5, row + 0.5), clip_at(s, x0 + len + 0.5, row + 0.5)};
  line.vertices.color = {{1, 0, 0, 1}, {1, 0, 0, 1}};
  s.draws.push_back(line);
  record_case("coverage-points-and-lines-drawn", s);
  const image::Framebuffer fb = render_case(t, s);
  RC_ASSERT(red(fb, std::uint32_t(std::floor(px)), std::uint32_t(std::floor(py))) == 255);
  int lit = 0;
  for (std::uint32_t x = 0; x < kW; ++x) lit += red(fb, x, std::uint32_t(row)) == 255;
  RC_ASSERT(lit >= 1);
}

// A multisampled pixel resolves to the share of its samples a primitive covers: a white rectangle
// over x in [0, k + m/32] (m odd: 1/32 px or more from every standard location, which are
// multiples of 1/16) on black, 2, 4 or 8 samples: columns left of k are white, right of it black,
// and column k holds c / n white, c the standard locations (scene/multisample.hpp) with x below
// m/32, stored as either 8-bit neighbour.
void multisample_resolve_counts(targets::Target& t) {
  const std::uint32_t n = *rc::gen::element(2u, 4u, 8u);
  const int k = *rc::gen::inRange(1, 7), m = 2 * *rc::gen::inRange(0, 16) + 1;
  const double f = m / 32.0;
  scene::Scene s = blank(8, 4);
  s.framebuffer.samples = n;
  add_rect(s, 0, 0, k + f, 4, {1, 1, 1, 1});
  record_case("coverage-multisample-resolve-counts", s);
  const image::Framebuffer fb = render_case(t, s);
  int c = 0;
  for (const auto& at : scene::standard_sample_locations(n)) c += at[0] < f;
  const double share = 255.0 * c / n;
  for (std::uint32_t y = 0; y < 4; ++y)
    for (std::uint32_t x = 0; x < 8; ++x) {
      const int v = red(fb, x, y);
      if (int(x) < k) RC_ASSERT(v == 255);
      if (int(x) > k) RC_ASSERT(v == 0);
      if (int(x) == k) RC_ASSERT(v == int(std::floor(share)) || v == int(std::ceil(share)));
    }
}

}  // namespace

std::vector<Property> coverage_properties() {
  return {
      {"coverage-partition-exactly-once",
       "primsrast.adoc §Basic Polygon Rasterization: a sample on an edge shared by two polygons is "
       "covered by exactly one of them",
       Requirement::spec, partition_covers_once},
      {"coverage-top-left-rule",
       "reference: top-left tie rule (raster.hpp); Vulkan leaves unshared edges open (docs/spec-rules.md §2)",
       Requirement::reference_only, top_left_ownership},
      {"coverage-winding-reversal",
       "reference: the tie rule is applied to the oriented triangle, so vertex order does not change "
       "coverage; Vulkan gives unshared edges no rule",
       Requirement::reference_only, winding_reversal},
      {"coverage-cull-consistency",
       "primsrast.adoc §Basic Polygon Rasterization: facing from the signed area a; culling discards "
       "front, back or both",
       Requirement::spec, cull_consistency},
      {"coverage-integer-translation",
       "reference: fixed-point snapping commutes with integer translation; Vulkan dropped that "
       "invariance (appendices/invariance.adoc, docs/spec-rules.md §0)",
       Requirement::reference_only, integer_translation},
      {"clip-near-plane", "vertexpostproc.adoc §Primitive Clipping: the view volume has 0 <= z_c <= w_c",
       Requirement::spec, behind_near_plane},
      {"coverage-multisample-resolve-counts",
       "primsrast.adoc §Multisampling (the standard sample locations, coverage per sample); "
       "VK_RESOLVE_MODE_AVERAGE_BIT (the mean of the samples); fundamentals.adoc §Conversion from "
       "Floating-Point to Normalized Fixed-Point (either neighbour)",
       Requirement::spec, multisample_resolve_counts},
      {"coverage-points-and-lines-drawn",
       "primsrast.adoc §Basic Point Rasterization: a point covers the samples of its square; §Basic "
       "and §Bresenham Line Segment Rasterization: a segment through pixel centres produces fragments",
       Requirement::spec, points_and_lines_drawn},
      {"snap-nearest-256th",
       "reference: window coordinates snap to the nearest 1/256 pixel, ties to even (viewport.hpp); "
       "Vulkan does not fix the rounding (docs/spec-rules.md §2)",
       Requirement::reference_only, snaps_to_nearest_256th},
  };
}

}  // namespace rasterproof::properties
