// The lane kernels (pipeline/lanes.hpp: the fused span kernel, the Phong kernel) against the
// scalar code: every golden and a few thousand campaign scenes (the sound mixture, every state
// value, meshes, lighting) rendered with RenderOptions::kernels off, baseline (SSE2) and best
// (AVX2 where the CPU has it) give the same planes bit for bit.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "fuzz/campaign_scene.hpp"
#include "pipeline/render.hpp"
#include "pipeline/span_kernel.hpp"
#include "scene/json.hpp"

namespace rasterproof {
namespace {

using pipeline::Kernels;

template <class T>
bool same_bytes(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

struct Outcome {
  image::Framebuffer fb;
  std::string error;
};

Outcome render_with(const scene::Scene& s, Kernels path, pipeline::FaultSet faults = {}) {
  pipeline::RenderOptions opt;
  opt.threads = 1;
  opt.kernels = path;
  opt.faults = faults;
  Outcome o;
  try {
    o.fb = pipeline::render(s, opt);
  } catch (const std::exception& e) {
    o.error = e.what();
  }
  return o;
}

// Empty when the fused paths agree with the staged one, else what differs.
std::string fused_difference(const scene::Scene& s, pipeline::FaultSet faults = {}) {
  const Outcome staged = render_with(s, Kernels::off, faults);
  for (Kernels path : {Kernels::baseline, Kernels::best}) {
    const Outcome o = render_with(s, path, faults);
    const std::string name = path == Kernels::baseline ? "baseline: " : "best: ";
    if (o.error != staged.error) return name + "errors differ: '" + staged.error + "' vs '" + o.error + "'";
    if (!same_bytes(staged.fb.color8, o.fb.color8)) return name + "rgba8 colour differs";
    if (!same_bytes(staged.fb.color32f, o.fb.color32f)) return name + "rgba32f colour differs";
    if (!same_bytes(staged.fb.depth, o.fb.depth)) return name + "depth differs";
    if (!same_bytes(staged.fb.stencil, o.fb.stencil)) return name + "stencil differs";
  }
  return {};
}

std::vector<std::filesystem::path> golden_scenes() {
  std::vector<std::filesystem::path> out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(RASTERPROOF_SOURCE_DIR "/goldens"))
    if (e.path().extension() == ".json" && e.path().filename() != "manifest.json" &&
        e.path().string().find("/reference/") == std::string::npos)
      out.push_back(e.path());
  return out;
}

TEST(LaneKernels, EveryGoldenIsTheSameOnEveryPath) {
  int scenes = 0;
  for (const std::filesystem::path& p : golden_scenes()) {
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
