// Properties over generated scenes (fuzz/generators):
// - soundness against our own pipeline: the clean reference render is never judged a violation,
//   under the `reference` and the `spec` profile (RASTERPROOF_SOUNDNESS_CASES scenes: 2000 in the
//   default suite, 100000 in the `slow` one);
// - the filtered coverage test agrees with the exact corner evaluation wherever it decides
//   (>= 100k random samples against random candidate boxes);
// - every generated scene validates.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <random>

#include "fuzz/generators/scene_gen.hpp"
#include "oracles/geometry.hpp"
#include "oracles/judge.hpp"
#include "pipeline/render.hpp"
#include "scene/json.hpp"
#include "scene/validate.hpp"

#ifndef RASTERPROOF_SOUNDNESS_CASES
#define RASTERPROOF_SOUNDNESS_CASES 2000
#endif

namespace rasterproof::oracles {
namespace {

TEST(Generators, ScenesValidate) {
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    const scene::Scene s = fuzz::sample_scene(seed);
    const auto errors = scene::validate(s);
    EXPECT_TRUE(errors.empty()) << "seed " << seed << ": " << errors.front().str() << "\n" << scene::to_json_string(s);
    if (!errors.empty()) break;
  }
}

TEST(Soundness, CleanReferenceIsNeverAViolation) {
  int failures = 0, judged = 0, textured = 0;
  std::uint64_t fast = 0, exact = 0, pixels = 0;
  for (std::uint64_t seed = 1; seed <= RASTERPROOF_SOUNDNESS_CASES && failures < 3; ++seed) {
    const scene::Scene s = fuzz::sample_scene(seed);
    if (!scene::validate(s).empty()) continue;
    const image::Framebuffer fb = pipeline::render(s);
    ++judged;
    textured += std::any_of(s.draws.begin(), s.draws.end(), [](const scene::Draw& d) { return d.texture.has_value(); });
    for (const PrecisionProfile& p : {reference_profile(), spec_profile()}) {
      const Verdict v = judge(s, fb, &fb, p);
      fast += v.coverage.samples_fast, exact += v.coverage.samples_exact;
      pixels += v.width * v.height;
      if (v.violation) {
        ++failures;
        const Violation& x = v.violations.front();
        ADD_FAILURE() << "seed " << seed << " profile " << p.name << ": " << v.violation << " violations, first ("
                      << x.x << "," << x.y << ") " << reason_name(x.reason) << " draw " << x.draw << " prim "
                      << x.primitive << ": " << x.bound << "\n"
                      << scene::to_json_string(s);
      }
    }
  }
  EXPECT_GE(judged, RASTERPROOF_SOUNDNESS_CASES * 9 / 10);
  std::cout << "[ soundness ] " << judged << " scenes (" << textured << " textured), " << pixels
            << " pixel judgements, coverage " << fast << " fast / " << exact << " exact ("
            << (fast + exact ? 100.0 * double(exact) / double(fast + exact) : 0) << "% fallback)\n";
}

// Seeds that once broke soundness (docs/oracles.md "Soundness fixes"), judged clean under both
// profiles: guard-band clip vertices (805), polygon-mode edge order (3718), noperspective lines
// behind the eye (5489, 6844, 7796, 9313, 9466), depth-bias slope of clipped polygons (15484),
// non-convex snapped polygons (22137): scenes of the generator without lighting; lit scenes:
// Phong on lines (21697), float varyings of Phong fragments (33174, 39107, 47725).
TEST(Soundness, KnownSeedsStayClean) {
  fuzz::SceneGenOptions unlit;
  unlit.lighting = false;
  const std::pair<std::uint64_t, bool> cases[] = {
      {805, false},   {3718, false},  {5489, false}, {6844, false}, {7796, false}, {9313, false}, {9466, false},
      {15484, false}, {22137, false}, {21697, true}, {33174, true}, {39107, true}, {47725, true}};
  for (const auto& [seed, lit] : cases) {
    const scene::Scene s = lit ? fuzz::sample_scene(seed) : fuzz::sample_scene(seed, unlit);
    ASSERT_TRUE(scene::validate(s).empty()) << seed;
    const image::Framebuffer fb = pipeline::render(s);
    for (const PrecisionProfile& p : {reference_profile(), spec_profile()}) {
      const Verdict v = judge(s, fb, &fb, p);
      EXPECT_EQ(v.violation, 0u) << "seed " << seed << " profile " << p.name;
    }
  }
}

// Scenes of the generator's distributions that once broke soundness, kept as files
// (goldens/regressions/oracle-soundness; docs/oracles.md "Soundness fixes"): a shared-edge pair outside
// a fractional viewport's sure rectangle (huge-*, mixture-1466, mixture-54, object_mesh-590),
// clipped colours of object-space draws (object_mesh-730, -777), the d32f bias unit of a triangle
// cut at the guard band (mixture-1277, near_crossing-19532), cut weights of a triangle nearly
// parallel to the far plane (object_mesh-1378), a displaced triangle whose far-plane cuts slide
// along their edges (object_mesh-2563), a polygon-mode-point triangle made wild whose
// point spills past the viewport (near_crossing-3010), an unstable piece with a corner on its
// edge (mixture-50634), a guard-band cut whose device sample square reaches the primitive's
// horizon (huge-1139). Each is judged clean under both profiles and under the Vulkan targets'
// spec+binary32+triangulated.
TEST(Soundness, RecordedScenesStayClean) {
  const std::filesystem::path dir =
      std::filesystem::path(RASTERPROOF_SOURCE_DIR) / "goldens/regressions/oracle-soundness";
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".json" || e.path().filename() == "manifest.json") continue;
    const auto r = scene::load_scene_file(e.path().string());
    ASSERT_TRUE(r.scene.has_value()) << e.path();
    const scene::Scene& s = *r.scene;
    const image::Framebuffer fb = pipeline::render(s);
    for (const PrecisionProfile& p :
         {reference_profile(), spec_profile(), with_triangulated(with_binary32(spec_profile()))}) {
      const Verdict v = judge(s, fb, &fb, p);
      EXPECT_EQ(v.violation, 0u) << e.path().filename() << " profile " << p.name;
    }
    ++n;
  }
  EXPECT_GE(n, 15);
}

// Random triangles with random candidate boxes (0..2 subpixels wide), random samples around
// them: wherever the filtered test decides, the exact corner evaluation agrees.
TEST(FastPath, AgreesWithExactOn100kSamples) {
  std::mt19937_64 rng(12345);
  std::uniform_int_distribution<int> coord(-64 * 256, 64 * 256), width(0, 2), near(-600, 600);
  int decided = 0, total = 0, decided_filter = 0, decided_block = 0;
  for (const PrecisionProfile& p : {reference_profile(), spec_profile()}) {
    for (int tri = 0; tri < 2000; ++tri) {
      std::array<ScreenVertex, 3> v;
      for (auto& sv : v) {
        sv.xlo = coord(rng), sv.ylo = coord(rng);
        if (tri % 3 == 0) sv.xlo = sv.xlo / 256 * 256 + 128, sv.ylo = sv.ylo / 256 * 256;  // on centres
        sv.xhi = sv.xlo + width(rng), sv.yhi = sv.ylo + width(rng);
      }
      Prim t = make_triangle(v, 8);
      // Border-clip slack on some edges (edge_slack: 0..2 subpixels).
      if (tri % 4 == 1)
        for (auto& sl : t.edge_slack) sl = std::uint8_t(width(rng));
      const EdgeFilter ef = EdgeFilter::of(t);
      for (int k = 0; k < 30; ++k) {
        // Samples near a vertex or an edge midpoint (where ties live), on pixel centres.
        const auto& a = v[std::size_t(k % 3)];
        const auto& b = v[std::size_t((k + 1) % 3)];
        const std::int64_t mx = (k % 2) ? (a.xlo + b.xlo) / 2 : a.xlo, my = (k % 2) ? (a.ylo + b.ylo) / 2 : a.ylo;
        const std::int64_t X = (mx + near(rng)) / 256 * 256 + 128, Y = (my + near(rng)) / 256 * 256 + 128;
        SampleVerdict f;
        const SampleVerdict e = classify_exact(t, X, Y, p);
        ++total;
        if (classify_fast(t, X, Y, p, f)) {
          ++decided;
          ASSERT_EQ(int(f.cover), int(e.cover)) << "tri " << tri << " sample " << X << "," << Y;
        }
        // The fast pass's filter with precomputed constants: the same wherever it decides, and
        // its block verdict over the 3x3 pixels around the sample agrees with each of them.
        const Cover c = ef.sample(double(X), double(Y));
        if (c != Cover::may) {
          ++decided_filter;
          ASSERT_EQ(int(c), int(e.cover)) << "filter, tri " << tri << " sample " << X << "," << Y;
        }
        // classify (evaluate()'s test: the filter on the edges it decides, the exact evaluation on
        // the rest) at the pixel of this centre: exact's verdict and undecided edges.
        if (p.subpixel_bits == 8) {
          const std::int32_t cx = std::int32_t((X - 128) / 256), cy = std::int32_t((Y - 128) / 256);
          if (t.bbox.contains(cx, cy)) {
            CoverageStats st;
            const SampleVerdict u = classify_unbounded(t, cx, cy, p, st);
            ASSERT_EQ(int(u.cover), int(e.cover)) << "classify, tri " << tri << " sample " << X << "," << Y;
            if (u.cover == Cover::may) {
              ASSERT_EQ(int(u.undecided_edges), int(e.undecided_edges))
                  << "classify, tri " << tri << " sample " << X << "," << Y;
            }
          }
        }
        // The filter on the edges it decides, the exact evaluation on the rest: always exact's.
        bool needed_exact;
        ASSERT_EQ(int(ef.sample_exact(t, X, Y, p, needed_exact)), int(e.cover))
            << "filter + exact, tri " << tri << " sample " << X << "," << Y;
        const std::int32_t px = std::int32_t((X - 128) / 256), py = std::int32_t((Y - 128) / 256);
        const Cover bc = ef.block(PixelBox{px - 1, py - 1, px + 2, py + 2}, 256);
        // The edges the block test leaves open are the only ones its samples need.
        unsigned open = 7;
        const Cover bo = ef.block(PixelBox{px - 1, py - 1, px + 2, py + 2}, 256, open);
        ASSERT_EQ(int(bo), int(bc));
        // The states of the block's centres: sure()'s decision on each open edge at each of them.
        std::uint8_t st[9];
        ef.block_states(PixelBox{px - 1, py - 1, px + 2, py + 2}, 256, open, st);
        for (int q = 0; q < 9; ++q) {
          const double SX = double(px - 1 + q % 3) * 256 + 128, SY = double(py - 1 + q / 3) * 256 + 128;
          std::uint8_t want = 0;
          for (int k = 0; k < 3; ++k) {
            if (!(open & (1u << k))) continue;
            const int e = ef.sure(k, SX, SY);
            want |= std::uint8_t(e < 0 ? EdgeFilter::kSurelyOut : e == 0 ? 1u << k : 0u);
          }
          ASSERT_EQ(int(st[q]), int(want)) << "states, tri " << tri << " pixel " << q;
        }
        if (bo != Cover::must_not)
          for (std::int32_t yy = py - 1; yy <= py + 1; ++yy)
            for (std::int32_t xx = px - 1; xx <= px + 1; ++xx) {
              bool ex;
              const std::int64_t SX = std::int64_t(xx) * 256 + 128, SY = std::int64_t(yy) * 256 + 128;
              ASSERT_EQ(int(ef.sample_exact(t, SX, SY, p, ex, open)), int(classify_exact(t, SX, SY, p).cover))
                  << "open edges " << open << ", tri " << tri << " pixel " << xx << "," << yy;
            }
        if (bc != Cover::may) {
          ++decided_block;
          for (std::int32_t yy = py - 1; yy <= py + 1; ++yy)
            for (std::int32_t xx = px - 1; xx <= px + 1; ++xx)
              ASSERT_EQ(int(bc),
                        int(classify_exact(t, std::int64_t(xx) * 256 + 128, std::int64_t(yy) * 256 + 128, p).cover))
                  << "block, tri " << tri << " pixel " << xx << "," << yy;
        }
      }
    }
  }
  EXPECT_GE(total, 100000) << "samples";
  EXPECT_GT(decided, total / 2);
  EXPECT_GT(decided_filter, total / 2);
  EXPECT_GT(decided_block, total / 10);
  std::cout << "[ fast path ] " << decided << " of " << total << " samples decided by the filter, " << decided_filter
            << " by the fast pass's filter, " << decided_block << " 3x3 blocks by its block test\n";
}

// Unstable triangles (slivers whose candidates may face either way, wide boxes, border slack):
// the filtered verdict (classify, EdgeFilter::unstable_exact) is classify_exact's at every
// sample, and a rectangle unstable_block calls MUST_NOT is so at each of its centres.
TEST(FastPath, UnstableTrianglesAgreeWithExact) {
  std::mt19937_64 rng(777);
  std::uniform_int_distribution<int> coord(-64 * 256, 64 * 256), width(0, 64), off(-300, 300), slack(0, 3),
      near(-3000, 3000);
  int unstable = 0, samples = 0, filtered = 0, blocks = 0;
  for (const PrecisionProfile& p : {reference_profile(), spec_profile()}) {
    for (int tri = 0; tri < 4000 && unstable < 3000; ++tri) {
      std::array<ScreenVertex, 3> v;
      v[0].xlo = coord(rng), v[0].ylo = coord(rng), v[1].xlo = coord(rng), v[1].ylo = coord(rng);
      v[2].xlo = (v[0].xlo + v[1].xlo) / 2 + off(rng), v[2].ylo = (v[0].ylo + v[1].ylo) / 2 + off(rng);
      for (auto& sv : v) sv.xhi = sv.xlo + width(rng), sv.yhi = sv.ylo + width(rng);
      Prim t = make_triangle(v, 8);
      if (t.stable) continue;
      ++unstable;
      if (tri % 2) {
        for (auto& sl : t.edge_slack) sl = std::uint16_t(slack(rng));
      }
      const EdgeFilter ef = EdgeFilter::of(t);
      ASSERT_TRUE(ef.unstable && !ef.ok);
      for (int k = 0; k < 12; ++k) {
        const std::int32_t px = std::int32_t((v[std::size_t(k % 3)].xlo + near(rng)) >> 8);
        const std::int32_t py = std::int32_t((v[std::size_t(k % 3)].ylo + near(rng)) >> 8);
        const std::int64_t X = std::int64_t(px) * 256 + 128, Y = std::int64_t(py) * 256 + 128;
        const SampleVerdict e = classify_exact(t, X, Y, p);
        ++samples;
        bool ex;
        ASSERT_EQ(int(ef.unstable_exact(t, X, Y, p, ex)), int(e.cover)) << "tri " << tri << " " << X << "," << Y;
        filtered += !ex;
        if (t.bbox.contains(px, py)) {
          CoverageStats st;
          for (const EdgeFilter* f : {static_cast<const EdgeFilter*>(nullptr), &ef}) {
            const SampleVerdict u = classify_unbounded(t, px, py, p, st, f);
            ASSERT_EQ(int(u.cover), int(e.cover)) << "classify, tri " << tri;
            ASSERT_EQ(int(u.undecided_edges), int(e.undecided_edges)) << "classify, tri " << tri;
          }
        }
        const PixelBox b{px - 2, py - 2, px + 3, py + 3};
        if (ef.unstable_block(b, 256) == Cover::must_not) {
          ++blocks;
          for (std::int32_t yy = b.y0; yy < b.y1; ++yy)
            for (std::int32_t xx = b.x0; xx < b.x1; ++xx)
              ASSERT_EQ(int(classify_exact(t, std::int64_t(xx) * 256 + 128, std::int64_t(yy) * 256 + 128, p).cover),
                        int(Cover::must_not))
                  << "block, tri " << tri << " pixel " << xx << "," << yy;
        }
      }
    }
  }
  EXPECT_GE(unstable, 1000);
  EXPECT_GT(filtered, samples / 4);
  EXPECT_GT(blocks, samples / 20);
  std::cout << "[ unstable ] " << unstable << " triangles, " << filtered << " of " << samples
            << " samples decided by the filter alone, " << blocks << " 5x5 blocks MUST_NOT\n";
}

// Long edges whose ends have wide candidate boxes (clipped vertices far outside the viewport,
// either-way snapping), samples at any subpixel within the old box term's reach of the edge
// (where the box term decides): the filter agrees with the exact corner evaluation wherever it
// decides, and it decides most samples farther from the edge than its own box term.
TEST(FastPath, AgreesWithExactOnLongEdgesWithWideBoxes) {
  std::mt19937_64 rng(2718);
  std::uniform_int_distribution<int> coord(-(1 << 20), 1 << 20), width(0, 64), slack(0, 2);
  std::uniform_real_distribution<double> along(0.0, 1.0), across(-1.0, 1.0);
  const PrecisionProfile p = spec_profile();
  int decided = 0, total = 0, far = 0, far_decided = 0;
  for (int tri = 0; tri < 3000; ++tri) {
    std::array<ScreenVertex, 3> v;
    for (auto& sv : v) {
      sv.xlo = coord(rng), sv.ylo = coord(rng);
      sv.xhi = sv.xlo + width(rng), sv.yhi = sv.ylo + width(rng);
    }
    Prim t = make_triangle(v, 8);
    if (tri % 2)
      for (auto& sl : t.edge_slack) sl = std::uint8_t(slack(rng));
    const EdgeFilter ef = EdgeFilter::of(t);
    if (!ef.ok) continue;
    for (int k = 0; k < 3; ++k) {
      const ScreenVertex& a = t.v[std::size_t((k + 1) % 3)];
      const ScreenVertex& b = t.v[std::size_t((k + 2) % 3)];
      const double ax = 0.5 * double(a.xlo + a.xhi), ay = 0.5 * double(a.ylo + a.yhi);
      const double bx = 0.5 * double(b.xlo + b.xhi), by = 0.5 * double(b.ylo + b.yhi);
      const double len = std::hypot(bx - ax, by - ay);
      if (len < 1) continue;
      // The older, wider box term's reach mid-edge: (h1 + h2) times the edge's length an axis.
      const double reach =
          (double(a.xhi - a.xlo) + double(b.xhi - b.xlo) + double(a.yhi - a.ylo) + double(b.yhi - b.ylo)) + 8;
      for (int s = 0; s < 40; ++s) {
        const double f = along(rng), d = across(rng) * reach;
        const std::int64_t X = std::llround(ax + f * (bx - ax) - d * (by - ay) / len);
        const std::int64_t Y = std::llround(ay + f * (by - ay) + d * (bx - ax) / len);
        const int e = ef.sure(k, double(X), double(Y));
        // The exact state of this one edge, every corner of both boxes.
        const SampleVerdict ex = classify_exact(t, X, Y, p);
        ++total;
        if (e != 0) {
          ++decided;
          // A surely negative edge excludes the sample; a surely positive one is not undecided.
          if (e < 0)
            ASSERT_EQ(int(ex.cover), int(Cover::must_not)) << "tri " << tri << " edge " << k << " at " << X << "," << Y;
          else
            ASSERT_FALSE(ex.undecided_edges & (1u << k)) << "tri " << tri << " edge " << k << " at " << X << "," << Y;
        }
        // Farther from the edge than the box term's mid-edge half (f in [1/4, 3/4]): decided.
        const double h = 0.5 * reach * std::max(f, 1 - f);
        if (std::abs(d) > h + 4 && f > 0.25 && f < 0.75) ++far, far_decided += e != 0;
      }
    }
  }
  EXPECT_GT(total, 300000);
  EXPECT_GT(decided, total / 4);
  // The bound weights each end's box by the sample's distance from the other end, so mid-edge
  // it reaches max(f, 1 - f) of the boxes' widths: beyond that, every sample is decided but for
  // rounding at the margin. (The older bound weighted the first end's box by 1 + f: with it
  // about 3% of these stay undecided, and this fails.)
  EXPECT_GT(far_decided, far * 99 / 100) << far_decided << " of " << far;
  std::cout << "[ long edges ] " << decided << " of " << total << " samples decided, " << far_decided << " of " << far
            << " beyond the box term's mid-edge reach\n";
}

}  // namespace
}  // namespace rasterproof::oracles
