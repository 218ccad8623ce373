// The known failures of docs/known-failures.md: each minimal scene passes on the reference, and
// on the device it was found on (lavapipe) it still fails and is recognised by its own matcher
// (known_failure(), which the differential property uses to tag instead of failing). A scene that
// starts passing on a newer lavapipe fails this test: the entry is then out of date. Also: the
// scenes of properties/tests/scenes (our bugs found on lavapipe, fixed) stay clean.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "oracles/judge.hpp"
#include "properties/harness.hpp"
#include "properties/props.hpp"
#include "scene/json.hpp"

namespace rasterproof::properties {
namespace {

std::vector<std::filesystem::path> scenes_in(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> v;
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(RASTERPROOF_SOURCE_DIR) / dir))
    if (e.path().extension() == ".json") v.push_back(e.path());
  std::sort(v.begin(), v.end());
  return v;
}

// A known-failure scene on the target under test: clean on the reference; on lavapipe still a
// violation, tagged with exactly `ids` by the differential property's matchers.
void expect_known_failure(targets::Target& t, const std::filesystem::path& path, bool lavapipe, const std::string& ids) {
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

TEST(KnownFailures, EachSceneFailsOnItsDeviceAndIsMatchedByItsId) {
  std::string why;
  targets::Target* t = target_under_test(&why);
  if (!t) GTEST_SKIP() << "target " << target_spelling() << " unavailable: " << why;
  const auto files = scenes_in("docs/known-failures");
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
  const auto files = scenes_in("properties/tests/known-failure-combinations");
  ASSERT_EQ(files.size(), expected.size());
  const bool lavapipe = t->name().find("llvmpipe") != std::string::npos;
  for (const auto& [name, ids] : expected) {
    SCOPED_TRACE(name);
    expect_known_failure(*t, std::filesystem::path(RASTERPROOF_SOURCE_DIR) / "properties/tests/known-failure-combinations" / name,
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
  const auto files = scenes_in("properties/tests/scenes");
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

}  // namespace
}  // namespace rasterproof::properties
