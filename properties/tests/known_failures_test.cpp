// The known failures of docs/known-failures.md: each minimal scene passes on the reference, and
// on the device it was found on (lavapipe) it still fails and is recognised by its own matcher
// (known_failure(), which the differential property uses to tag instead of failing). A scene that
// starts passing on a newer lavapipe fails this test: the entry is then out of date. Also: the
// scenes of goldens/regressions/lavapipe-fixed (our bugs found on lavapipe, fixed) stay clean.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz/known_failures.hpp"
#include "gate/expectations.hpp"
#include "oracles/judge.hpp"
#include "properties/harness.hpp"
#include "properties/props.hpp"
#include "scene/json.hpp"

namespace rasterproof::properties {
namespace {

std::vector<std::filesystem::path> scenes_in(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> v;
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(RASTERPROOF_SOURCE_DIR) / dir))
    if (e.path().extension() == ".json" && e.path().filename() != "manifest.json") v.push_back(e.path());
  std::sort(v.begin(), v.end());
  return v;
}

// A known-failure scene on the target under test: clean on the reference; on lavapipe still a
// violation, tagged with exactly `ids` by the differential property's matchers.
void expect_known_failure(targets::Target& t, const std::filesystem::path& path, bool lavapipe,
                          const std::string& ids) {
  const scene::LoadResult lr = scene::load_scene_file(path);
  ASSERT_TRUE(lr.ok());
  targets::RenderResult r = t.render(*lr.scene);
  ASSERT_TRUE(r.ok()) << r.message;
  const oracles::Verdict v = oracles::judge(*lr.scene, r.fb, nullptr, t.profile());
  if (t.name() == "reference") {
    EXPECT_TRUE(v.clean()) << v.violation << " violation(s) on the reference";
  } else if (lavapipe) {
    EXPECT_GT(v.violation, 0u) << "no longer fails on " << t.name();
    EXPECT_EQ(known_failure(t, *lr.scene, r.fb, v), ids);
  }
}

// Crashes and hangs of a whole process are explained only by the setting its evidence names
// (lavapipe-vector-width-shader-cache-overflow: LP_NATIVE_VECTOR_WIDTH=128 with the shader cache on).
TEST(KnownFailures, CrashesAreExplainedOnlyUnderTheirSetting) {
  const std::string lvp = "vulkan:llvmpipe (LLVM 15.0.6, 128 bits)";
  EXPECT_EQ(fuzz::known_crash(lvp, {"LP_NATIVE_VECTOR_WIDTH=128"}), "lavapipe-vector-width-shader-cache-overflow");
  EXPECT_EQ(fuzz::known_crash(lvp, {"LP_NATIVE_VECTOR_WIDTH=128", "MESA_SHADER_CACHE_DISABLE=true"}), "");
  EXPECT_EQ(fuzz::known_crash(lvp, {"LP_NATIVE_VECTOR_WIDTH=128", "LP_NATIVE_VECTOR_WIDTH=256"}), "");
  EXPECT_EQ(fuzz::known_crash("reference", {"LP_NATIVE_VECTOR_WIDTH=128"}), "");
  EXPECT_EQ(fuzz::known_crash(lvp, {"LP_NUM_THREADS=0"}),
            std::getenv("LP_NATIVE_VECTOR_WIDTH") && std::string(std::getenv("LP_NATIVE_VECTOR_WIDTH")) == "128"
                ? "lavapipe-vector-width-shader-cache-overflow"
                : "");
}

// A Timeout is explained by lavapipe-anisotropic-unbounded-footprint on the gallivm targets only,
// and only for a scene (or a pass of it) with an anisotropic textured draw: the regression golden
// of that defect, and the same scene with anisotropy off.
TEST(KnownFailures, TimeoutsOfAnisotropicScenesAreTheUnboundedFootprint) {
  const scene::LoadResult lr =
      scene::load_scene_file(std::filesystem::path(RASTERPROOF_SOURCE_DIR) /
                             "goldens/regressions/lavapipe-fixed/lavapipe-anisotropic-constant-texture.json");
  ASSERT_TRUE(lr.ok());
  const std::string id = "lavapipe-anisotropic-unbounded-footprint";
  EXPECT_EQ(fuzz::known_timeout("vulkan:llvmpipe (LLVM 15.0.6, 256 bits)", *lr.scene), id);
  EXPECT_EQ(fuzz::known_timeout("gl:llvmpipe", *lr.scene), id);
  EXPECT_EQ(fuzz::known_timeout("gl:zink", *lr.scene), id);
  EXPECT_EQ(fuzz::known_timeout("gl:softpipe", *lr.scene), "");
  EXPECT_EQ(fuzz::known_timeout("reference", *lr.scene), "");
  scene::Scene iso = *lr.scene;
  for (auto& [name, sm] : iso.samplers) sm.anisotropy = 1;
  EXPECT_EQ(fuzz::known_timeout("vulkan:llvmpipe (LLVM 15.0.6, 256 bits)", iso), "");
  // In a pass: only the pass's draws sample anisotropically (a sampler of their own).
  scene::Scene in_pass = iso;
  scene::Pass ps;
  ps.name = "p";
  ps.draws = lr.scene->draws;
  for (scene::Draw& d : ps.draws)
    if (d.texture) {
      in_pass.samplers["aniso"] = lr.scene->samplers.at(d.texture->sampler);
      d.texture->sampler = "aniso";
    }
  in_pass.passes.push_back(ps);
  EXPECT_EQ(fuzz::known_timeout("vulkan:llvmpipe (LLVM 15.0.6, 256 bits)", in_pass), id);
}

TEST(KnownFailures, EachSceneFailsOnItsDeviceAndIsMatchedByItsId) {
  std::string why;
  targets::Target* t = target_under_test(&why);
  if (!t) GTEST_SKIP() << "target " << target_spelling() << " unavailable: " << why;
  const auto files = scenes_in("goldens/known-failures/lavapipe");
  ASSERT_GE(files.size(), 6u);
  const bool lavapipe = t->name().find("llvmpipe") != std::string::npos;
  for (const auto& f : files) {
    SCOPED_TRACE(f.filename().string());
    const std::string stem = f.stem().string();  // ID or ID--VARIANT
    expect_known_failure(*t, f, lavapipe, stem.substr(0, stem.find("--")));
  }
  if (t->name() != "reference" && !lavapipe) GTEST_SKIP() << "the known failures are lavapipe's; target " << t->name();
}

// Cases of the differential property on lavapipe that combine several known failures (each
// violation explained by one of them): clean on the reference, tagged with every id on lavapipe.
TEST(KnownFailures, CombinationsAreMatchedByEveryId) {
  std::string why;
  targets::Target* t = target_under_test(&why);
  if (!t) GTEST_SKIP() << "target " << target_spelling() << " unavailable: " << why;
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"lavapipe-seed-762288.json", "lavapipe-noperspective-clipped-out-of-hull + lavapipe-point-outside-view-volume"},
      {"lavapipe-seed-984460.json", "lavapipe-point-outside-view-volume + lavapipe-polygon-mode-back-stencil"},
  };
  const auto files = scenes_in("goldens/known-failures/lavapipe-combinations");
  ASSERT_EQ(files.size(), expected.size());
  const bool lavapipe = t->name().find("llvmpipe") != std::string::npos;
  for (const auto& [name, ids] : expected) {
    SCOPED_TRACE(name);
    expect_known_failure(
        *t, std::filesystem::path(RASTERPROOF_SOURCE_DIR) / "goldens/known-failures/lavapipe-combinations" / name,
        lavapipe, ids);
  }
}

// Counterexamples of the differential property on lavapipe that were our bugs, fixed (the
// oracle's: docs/oracles.md, soundness fixes; the Vulkan target's: a spot exponent 0 as GLSL
// pow(0, 0), an alpha test on the unclamped alpha of a UNORM target): judged clean on every
// target from now on.
TEST(FixedFindings, StayCleanOnTheTarget) {
  std::string why;
  targets::Target* t = target_under_test(&why);
  if (!t) GTEST_SKIP() << "target " << target_spelling() << " unavailable: " << why;
  const auto files = scenes_in("goldens/regressions/lavapipe-fixed");
  ASSERT_FALSE(files.empty());
  for (const auto& f : files) {
    SCOPED_TRACE(f.filename().string());
    const scene::LoadResult lr = scene::load_scene_file(f);
    ASSERT_TRUE(lr.ok());
    targets::RenderResult r = t->render(*lr.scene);
    ASSERT_TRUE(r.ok()) << r.message;
    const oracles::Verdict v = oracles::judge(*lr.scene, r.fb, nullptr, t->profile());
    EXPECT_TRUE(v.clean()) << v.violation << " violation(s) on " << t->name();
  }
}

// The lavapipe baseline of the gate (goldens/baselines/lavapipe-22.3.6.csv): every entry names
// known failures documented in docs/known-failures.md, its scene is clean on the reference, and
// on lavapipe it still fails and the matchers tag it with exactly the entry's IDs. A baseline
// entry that a newer lavapipe passes, or one explained by another defect, fails here.
TEST(KnownFailures, LavapipeBaselineEntriesAreMatchedByTheirIds) {
  std::string why;
  targets::Target* t = target_under_test(&why);
  if (!t) GTEST_SKIP() << "target " << target_spelling() << " unavailable: " << why;
  const std::filesystem::path src(RASTERPROOF_SOURCE_DIR);
  gate::Baseline baseline;
  std::vector<std::string> errors;
  ASSERT_TRUE(gate::read_baseline(src / "goldens/baselines/lavapipe-22.3.6.csv", baseline, errors)) << errors.front();
  ASSERT_GE(baseline.entries.size(), 9u);
  std::ifstream doc(src / "docs/known-failures.md");
  std::stringstream text;
  text << doc.rdbuf();
  const bool lavapipe = t->name().find("llvmpipe") != std::string::npos;
  for (const auto& [name, entry] : baseline.entries) {
    SCOPED_TRACE(name);
    ASSERT_FALSE(entry.known_failure.empty()) << "no `# known failure: ID` comment";
    std::string ids = entry.known_failure + " + ";
    for (std::size_t p; (p = ids.find(" + ")) != std::string::npos; ids.erase(0, p + 3))
      EXPECT_NE(text.str().find("## " + ids.substr(0, p) + " "), std::string::npos)
          << "'" << ids.substr(0, p) << "' is not an entry of docs/known-failures.md";
    expect_known_failure(*t, src / "goldens" / (name + ".json"), lavapipe, entry.known_failure);
  }
  if (t->name() != "reference" && !lavapipe) GTEST_SKIP() << "the baseline is lavapipe's; target " << t->name();
}

}  // namespace
}  // namespace rasterproof::properties
