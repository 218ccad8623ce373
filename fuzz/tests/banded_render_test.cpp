// The banded render (pipeline/bands.hpp) against the one-band render: every golden and a few
// hundred campaign scenes (the sound mixture) rendered with 2, 3 and 7 bands give the same planes
// bit for bit as with one; and the band split itself.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "fuzz/campaign_scene.hpp"
#include "fuzz/tests/render_compare.hpp"
#include "pipeline/bands.hpp"
#include "pipeline/render.hpp"
#include "scene/json.hpp"

namespace rasterproof {
namespace {

// Empty when both renders agree (or both throw the same message), else what differs.
std::string banded_difference(const scene::Scene& s, int bands) {
  pipeline::RenderOptions one, many;
  one.threads = 1;
  many.threads = bands;
  return test::outcome_difference(test::render_outcome(s, one), test::render_outcome(s, many));
}

TEST(BandedRender, EveryGoldenIsTheSameOnAnyBandCount) {
  int scenes = 0;
  for (const std::filesystem::path& p : test::golden_scenes()) {
    const scene::LoadResult r = scene::load_scene_file(p);
    if (!r.ok()) continue;  // the goldens of invalid scenes
    ++scenes;
    for (int bands : {2, 3, 7}) EXPECT_EQ(banded_difference(*r.scene, bands), "") << p << " in " << bands << " bands";
  }
  EXPECT_GT(scenes, 100);
}

TEST(BandedRender, CampaignScenesAreTheSameOnAnyBandCount) {
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    const scene::Scene s = fuzz::campaign_scene(seed, fuzz::kSoundMixture);
    EXPECT_EQ(banded_difference(s, seed % 2 ? 2 : 5), "") << "seed " << seed;
  }
}

TEST(BandedRender, BandsCoverEveryRowOnce) {
  for (std::uint32_t h : {1u, 2u, 7u, 1080u})
    for (int n = 1; n <= 8; ++n) {
      const int count = pipeline::band_count(n, 5, h);
      EXPECT_EQ(count, std::min<int>(n, int(h)));
      std::int32_t next = 0;
      for (int i = 0; i < count; ++i) {
        const pipeline::PixelRect r = pipeline::band_rect(i, count, 5, h);
        EXPECT_EQ(r.y0, next);
        EXPECT_GT(r.y1, r.y0);
        EXPECT_EQ(r.x0, 0);
        EXPECT_EQ(r.x1, 5);
        next = r.y1;
      }
      EXPECT_EQ(next, std::int32_t(h));
    }
}

TEST(BandedRender, DefaultIsOneBandBelowTheThreshold) {
  EXPECT_EQ(pipeline::band_count(0, 64, 64), 1);
  EXPECT_EQ(pipeline::band_count(0, 511, 512), 1);
  EXPECT_GE(pipeline::band_count(0, 1920, 1080), 1);
  EXPECT_LE(pipeline::band_count(0, 1920, 1080), pipeline::kMaxRenderThreads);
  EXPECT_EQ(pipeline::band_count(100, 1920, 1080), pipeline::kMaxRenderThreads);
  pipeline::RenderOptions negative;
  negative.threads = -1;
  EXPECT_THROW(pipeline::render(scene::Scene{}, negative), std::invalid_argument);
}

}  // namespace
}  // namespace rasterproof
