// The lane kernels (pipeline/lanes.hpp: the fused span kernel, the Phong kernel) against the
// scalar code: every golden and a few thousand campaign scenes (the sound mixture, every state
// value, meshes, lighting) rendered with RenderOptions::kernels off, baseline (SSE2) and best
// (AVX2 where the CPU has it) give the same planes bit for bit.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "fuzz/campaign_scene.hpp"
#include "fuzz/tests/render_compare.hpp"
#include "pipeline/render.hpp"
#include "pipeline/span_kernel.hpp"
#include "scene/json.hpp"

namespace rasterproof {
namespace {

using pipeline::Kernels;

test::RenderOutcome render_with(const scene::Scene& s, Kernels path, pipeline::FaultSet faults = {}) {
  pipeline::RenderOptions opt;
  opt.threads = 1;
  opt.kernels = path;
  opt.faults = faults;
  return test::render_outcome(s, opt);
}

// Empty when the fused paths agree with the staged one, else what differs.
std::string fused_difference(const scene::Scene& s, pipeline::FaultSet faults = {}) {
  const test::RenderOutcome staged = render_with(s, Kernels::off, faults);
  for (Kernels path : {Kernels::baseline, Kernels::best}) {
    const std::string d = test::outcome_difference(staged, render_with(s, path, faults));
    if (!d.empty()) return (path == Kernels::baseline ? "baseline: " : "best: ") + d;
  }
  return {};
}

TEST(LaneKernels, EveryGoldenIsTheSameOnEveryPath) {
  int scenes = 0;
  for (const std::filesystem::path& p : test::golden_scenes()) {
    const scene::LoadResult r = scene::load_scene_file(p);
    if (!r.ok()) continue;  // the goldens of invalid scenes
    ++scenes;
    EXPECT_EQ(fused_difference(*r.scene), "") << p;
  }
  EXPECT_GT(scenes, 100);
}

TEST(LaneKernels, CampaignScenesAreTheSameOnEveryPath) {
  for (std::uint64_t seed = 1; seed <= 2000; ++seed) {
    const scene::Scene s = fuzz::campaign_scene(seed, fuzz::kSoundMixture);
    EXPECT_EQ(fused_difference(s), "") << "seed " << seed;
  }
  // Every state value (blend factors and ops, compare ops, write masks, depth clamp), meshes
  // (runs that end inside a group of lanes, shared edges), every light and reflection model,
  // object-space meshes (normal matrices, cameras).
  for (std::string_view dist : {"states", "mesh", "shading", "object_mesh"})
    for (std::uint64_t seed = 1; seed <= 1000; ++seed)
      EXPECT_EQ(fused_difference(fuzz::campaign_scene(seed, dist)), "") << dist << " seed " << seed;
}

// The faults the kernel sees through the draw's state (rounding constants, compare ops, blend
// factors, the interpolation mode) take effect on every path alike.
TEST(LaneKernels, FaultyRendersAreTheSameOnEveryPath) {
  using pipeline::Fault;
  for (Fault f : {Fault::no_perspective, Fault::depth_lequal_as_less, Fault::d24_truncate, Fault::blend_factors_swapped,
                  Fault::unorm_truncate, Fault::depth_bias_sign, Fault::provoking_last}) {
    pipeline::FaultSet faults;
    faults.add(f);
    for (std::uint64_t seed = 1; seed <= 100; ++seed)
      EXPECT_EQ(fused_difference(fuzz::campaign_scene(seed, fuzz::kSoundMixture), faults), "")
          << "seed " << seed << " fault " << int(f);
  }
}

}  // namespace
}  // namespace rasterproof
