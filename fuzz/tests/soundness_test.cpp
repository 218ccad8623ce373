// Oracle soundness over the named distributions: the clean reference render of a generated
// scene is never judged a violation, under the `reference` and the `spec` profile. One test per
// distribution (RASTERPROOF_SOUNDNESS_CASES scenes each: 300 in the default suite, 20000 in the
// `slow` one, the mixture 2000 / 100000). A failure prints the seed and the scene; with
// RASTERPROOF_SHRINK_OUT=DIR it also shrinks the scene (RapidCheck's shrink tree, keeping a
// candidate while it still is a violation) and writes DIR/<distribution>-<seed>.json.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "fuzz/generators/scene_gen.hpp"
#include "oracles/judge.hpp"
#include "pipeline/render.hpp"
#include "scene/json.hpp"
#include "scene/validate.hpp"

#ifndef RASTERPROOF_SOUNDNESS_CASES
#define RASTERPROOF_SOUNDNESS_CASES 300
#endif
#ifndef RASTERPROOF_SOUNDNESS_MIXTURE_CASES
#define RASTERPROOF_SOUNDNESS_MIXTURE_CASES 2000
#endif

namespace rasterproof::fuzz {
namespace {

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

scene::Scene shrink_violation(std::uint64_t seed, Distribution d) {
  rc::Shrinkable<GeneratedScene> cur = gen_generated(d)(rc::Random(seed), 50);
  for (bool progress = true; progress;) {
    progress = false;
    auto shrinks = cur.shrinks();
    for (auto next = shrinks.next(); next; next = shrinks.next())
      if (violated(next->value().scene)) {
        cur = *next, progress = true;
        break;
      }
  }
  return cur.value().scene;
}

class Soundness : public ::testing::TestWithParam<Distribution> {};

TEST_P(Soundness, CleanReferenceIsNeverAViolation) {
  const Distribution dist = GetParam();
  const int n = cases_for(dist);
  const auto t0 = std::chrono::steady_clock::now();
  int failures = 0, judged = 0;
  for (std::uint64_t seed = 1; seed <= std::uint64_t(n) && failures < 3; ++seed) {
    const GeneratedScene g = sample_generated(seed, dist);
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
        std::ofstream(where) << scene::to_json_string(shrink_violation(seed, dist)) << "\n";
      }
      ADD_FAILURE() << distribution_name(dist) << " seed " << seed << " (drawn by "
                    << distribution_name(g.distribution) << ") profile " << v.profile << ": " << v.violation
                    << " violations, first (" << x.x << "," << x.y << ") " << oracles::reason_name(x.reason)
                    << " draw " << x.draw << " prim " << x.primitive << ": " << x.bound
                    << (where.empty() ? "" : "\n  shrunk scene: " + where) << "\n"
                    << scene::to_json_string(g.scene);
    }
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "[ soundness ] " << distribution_name(dist) << ": " << judged << " scenes, " << failures
            << " violations, " << s << " s\n";
  EXPECT_EQ(judged, failures ? judged : n);
}

INSTANTIATE_TEST_SUITE_P(All, Soundness, ::testing::ValuesIn(all_distributions()),
                         [](const ::testing::TestParamInfo<Distribution>& i) {
                           return std::string(distribution_name(i.param));
                         });

}  // namespace
}  // namespace rasterproof::fuzz
