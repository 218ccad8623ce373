// Oracle soundness over the named distributions: the clean reference render of a generated
// scene is never judged a violation, under the `reference` and the `spec` profile. One test per
// distribution (RASTERPROOF_SOUNDNESS_CASES scenes each: 2000 in the default suite, 20000 in the
// `slow` one, the mixture 2000 / 100000; the mixture and the skipped distributions: see gen_for).
// A failure prints the seed and the scene; with
// RASTERPROOF_SHRINK_OUT=DIR it also reduces the scene (fuzz/reduce.hpp, keeping a candidate
// while it still is the same violation) and writes DIR/<distribution>-<seed>.json.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>

#include "fuzz/generators/scene_gen.hpp"
#include "fuzz/reduce.hpp"
#include "oracles/judge.hpp"
#include "pipeline/render.hpp"
#include "scene/json.hpp"
#include "scene/validate.hpp"

#ifndef RASTERPROOF_SOUNDNESS_CASES
#define RASTERPROOF_SOUNDNESS_CASES 2000
#endif
#ifndef RASTERPROOF_SOUNDNESS_MIXTURE_CASES
#define RASTERPROOF_SOUNDNESS_MIXTURE_CASES 2000
#endif

namespace rasterproof::fuzz {
namespace {

// The mixture here is the sound one (fuzz::sound_mixture_distributions()); the distributions
// with open findings are skipped unless RASTERPROOF_SOUNDNESS_ALL is set.
rc::Gen<GeneratedScene> gen_for(Distribution d) {
  return d == Distribution::mixture ? gen_mixture(sound_mixture_distributions()) : gen_generated(d);
}

bool has_open_finding(Distribution d) {
  const auto& v = distributions_with_open_findings();
  return std::find(v.begin(), v.end(), d) != v.end();
}

int cases_for(Distribution d) {
  if (const char* c = std::getenv("RASTERPROOF_SOUNDNESS_CASES"); c && std::atoi(c) > 0) return std::atoi(c);
  return d == Distribution::mixture ? RASTERPROOF_SOUNDNESS_MIXTURE_CASES : RASTERPROOF_SOUNDNESS_CASES;
}

// Whether the clean render is a violation under either profile (the verdict in *out).
bool violated(const scene::Scene& s, oracles::Verdict* out = nullptr) {
  if (!scene::validate(s).empty()) return false;
  const image::Framebuffer fb = pipeline::render(s);
  for (const oracles::PrecisionProfile& p : {oracles::reference_profile(), oracles::spec_profile()}) {
    oracles::Verdict v = oracles::judge(s, fb, &fb, p);
    if (v.violation) {
      if (out) *out = std::move(v);
      return true;
    }
  }
  return false;
}

// The same failure: a violation under the same profile with the same first reason.
struct Signature {
  std::string profile;
  oracles::Reason reason;
};

bool same_failure(const scene::Scene& s, const Signature& sig) {
  oracles::Verdict v;
  return violated(s, &v) && v.profile == sig.profile && v.violations.front().reason == sig.reason;
}

// Shrinks a failing scene with the campaigns' reducer (fuzz/reduce.hpp): the generator's shrink
// tree, then scene-level delta debugging, while the failure stays the same.
scene::Scene shrink_violation(std::uint64_t seed, Distribution d, const Signature& sig) {
  scene::Scene s =
      reduce_generated(gen_for(d)(rc::Random(seed), 50), [&](const scene::Scene& t) { return same_failure(t, sig); });
  s.name = "soundness-" + std::string(distribution_name(d)) + "-" + std::to_string(seed);
  return s;
}

class Soundness : public ::testing::TestWithParam<Distribution> {};

TEST_P(Soundness, CleanReferenceIsNeverAViolation) {
  const Distribution dist = GetParam();
  if (has_open_finding(dist) && !std::getenv("RASTERPROOF_SOUNDNESS_ALL"))
    GTEST_SKIP() << distribution_name(dist)
                 << " has open oracle findings (docs/properties.md, \"Known open findings\"); "
                 << "RASTERPROOF_SOUNDNESS_ALL=1 runs it";
  const int n = cases_for(dist);
  const auto t0 = std::chrono::steady_clock::now();
  int failures = 0, judged = 0;
  for (std::uint64_t seed = 1; seed <= std::uint64_t(n) && failures < 3; ++seed) {
    const GeneratedScene g = gen_for(dist)(rc::Random(seed), 50).value();
    ASSERT_TRUE(scene::validate(g.scene).empty()) << seed;
    ++judged;
    oracles::Verdict v;
    if (violated(g.scene, &v)) {
      ++failures;
      const oracles::Violation& x = v.violations.front();
      std::string where;
      if (const char* dir = std::getenv("RASTERPROOF_SHRINK_OUT")) {
        std::filesystem::create_directories(dir);
        where = std::string(dir) + "/" + std::string(distribution_name(dist)) + "-" + std::to_string(seed) + ".json";
        std::ofstream(where) << scene::to_json_string(shrink_violation(seed, dist, {v.profile, x.reason})) << "\n";
      }
      ADD_FAILURE() << distribution_name(dist) << " seed " << seed << " (drawn by " << distribution_name(g.distribution)
                    << ") profile " << v.profile << ": " << v.violation << " violations, first (" << x.x << "," << x.y
                    << ") " << oracles::reason_name(x.reason) << " draw " << x.draw << " prim " << x.primitive << ": "
                    << x.bound << (where.empty() ? "" : "\n  shrunk scene: " + where) << "\n"
                    << scene::to_json_string(g.scene);
    }
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "[ soundness ] " << distribution_name(dist) << ": " << judged << " scenes, " << failures
            << " violations, " << s << " s\n";
  EXPECT_EQ(judged, failures ? judged : n);
}

// Scenes the distributions once found judged a violation of the clean reference and that the
// oracle's regression set (goldens/regressions/oracle-soundness) does not hold: they stay clean.
TEST(RecordedScenes, StayClean) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::string(RASTERPROOF_SOURCE_DIR) +
                                                           "/goldens/regressions/fuzz-findings")) {
    if (e.path().extension() != ".json" || e.path().filename() == "manifest.json") continue;
    const auto r = scene::load_scene_file(e.path());
    ASSERT_TRUE(r.ok()) << e.path();
    oracles::Verdict v;
    EXPECT_FALSE(violated(*r.scene, &v)) << e.path() << ": " << v.violation << " violations under " << v.profile;
    ++n;
  }
  EXPECT_GE(n, 3);
}

INSTANTIATE_TEST_SUITE_P(All, Soundness, ::testing::ValuesIn(all_distributions()),
                         [](const ::testing::TestParamInfo<Distribution>& i) {
                           return std::string(distribution_name(i.param));
                         });

}  // namespace
}  // namespace rasterproof::fuzz
