// The spec device: `rasterproof exec-adapter --binary32-attributes --unorm-truncate` behind the
// exec protocol, a conformant device that describes the spec profile. Its perspective
// interpolation can return a constant 1/255 one float ULP low, which truncation stores as code 0
// where the reference stores 1; the oracle under the target's own (spec) profile permits that,
// under the reference's profile it is a violation. The property suite's run against this target
// is properties/tests/spec_device_suite.sh.
#include <gtest/gtest.h>

#include <cmath>

#include "oracles/judge.hpp"
#include "properties/scenes.hpp"
#include "targets/exec_target.hpp"
#include "targets/target.hpp"

namespace rasterproof::properties {
namespace {

std::unique_ptr<targets::Target> spec_device() {
  std::string error;
  targets::TargetOptions opt;
  opt.exec_timeout_s = 60;  // one process a scene, on a machine shared with builds
  auto t = targets::make_target(
      std::string("exec:'") + RASTERPROOF_CLI_PATH + "' exec-adapter --binary32-attributes --unorm-truncate", opt,
      error);
  EXPECT_NE(t, nullptr) << error;
  return t;
}

// A 16 x 16 triangle of colour 1/255 with w = 1, 3, 7 at its vertices.
scene::Scene one_code_triangle() {
  scene::Scene s = blank(16, 16);
  scene::Draw& d = add_triangles(s, {{0.25, 0.25}, {15.75, 0.25}, {0.25, 15.75}}, {1.0f / 255, 0, 0, 1});
  d.vertices.position = {clip_at(s, 0.25, 0.25, 0.5, 1), clip_at(s, 15.75, 0.25, 0.5, 3),
                         clip_at(s, 0.25, 15.75, 0.5, 7)};
  return s;
}

TEST(SpecDevice, DescribesTheSpecProfile) {
  const auto t = spec_device();
  ASSERT_NE(t, nullptr);
  const oracles::PrecisionProfile p = t->profile();
  EXPECT_EQ(p.name, "spec");
  EXPECT_EQ(p.unorm, oracles::UnormRounding::either_neighbour);
  EXPECT_EQ(p.ties, oracles::TieRule::shared_exactly_once);
  EXPECT_FALSE(p.attribute_rounds_to_float);
  EXPECT_EQ(p.attribute_ulps, oracles::spec_profile(8).attribute_ulps);
}

TEST(SpecDevice, TruncatesTheOneUlpLowConstantAndTheJudgePermitsIt) {
  const auto t = spec_device();
  ASSERT_NE(t, nullptr);
  const scene::Scene s = one_code_triangle();
  const targets::RenderResult r = t->render(s);
  ASSERT_TRUE(r.ok()) << r.message;
  const image::Framebuffer ref = targets::ReferenceTarget().render(s).fb;
  // Red 1/255 and alpha 1, each one ULP low at some pixels, truncate one code low: red 0, alpha 254.
  int truncated = 0, covered = 0, differing = 0;
  for (std::uint32_t i = 0; i < ref.pixels(); ++i) {
    covered += ref.color8[4 * i] == 1;
    truncated += ref.color8[4 * i] == 1 && r.fb.color8[4 * i] == 0;
    bool differs = false;
    for (std::uint32_t c = 0; c < 4; ++c) {
      const int got = r.fb.color8[4 * i + c], want = ref.color8[4 * i + c];
      EXPECT_TRUE(got == want || got == want - 1) << "pixel " << i << " channel " << c << ": " << got << " vs " << want;
      differs = differs || got != want;
    }
    differing += differs;
  }
  EXPECT_GT(truncated, 0);
  EXPECT_LT(truncated, covered);
  // What `rasterproof check` decides under the target's profile: permitted.
  const oracles::Verdict spec = oracles::judge(s, r.fb, &ref, t->profile());
  EXPECT_TRUE(spec.clean()) << spec.violation << " violations, first: " << spec.violations.front().bound;
  EXPECT_EQ(spec.permitted, std::uint64_t(differing));
  // Under the reference's own profile (round to nearest, double arithmetic) the same pixels
  // are violations: the exact-code laws belong to that profile.
  const oracles::Verdict strict = oracles::judge(s, r.fb, &ref, oracles::reference_profile());
  EXPECT_EQ(strict.violation, std::uint64_t(differing));
}

}  // namespace
}  // namespace rasterproof::properties
