// Exec target tests: helper programs (shell scripts in a temporary folder) that crash, hang,
// write garbage or nothing, exit non-zero with stderr text, or skip; and the end-to-end run
// through `rasterproof exec-adapter`, which must reproduce the reference pipeline exactly.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "pipeline/render.hpp"
#include "scene/json.hpp"
#include "targets/exec_target.hpp"
#include "targets/pass_chain.hpp"
#include "targets/tests/test_util.hpp"

namespace rasterproof::targets {
namespace {

namespace fs = std::filesystem;

const char* kDescribe =
    R"(if [ "$1" = describe ]; then echo '{"rasterproof_exec": 1, "name": "helper", "features": ["all"]}'; exit 0; fi)";

class ExecTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("rp-exec-test-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  // A script whose `describe` answers the standard document and whose `render` runs `body`.
  std::string script(const std::string& name, const std::string& body) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << "#!/bin/sh\n" << kDescribe << "\n" << body << "\n";
    ::chmod(p.c_str(), 0755);
    return p.string();
  }
  std::unique_ptr<ExecTarget> target(const std::string& command, double timeout = 10) {
    std::string err;
    ExecOptions o;
    o.command = command;
    o.timeout_s = timeout;
    auto t = make_exec_target(o, err);
    EXPECT_TRUE(t) << err;
    return t;
  }
  static scene::Scene simple() {
    scene::Scene s = test::base_scene();
    s.draws.push_back(test::rect(s, 2, 2, 10, 12, {1, 0, 0, 1}));
    return s;
  }
  fs::path dir_;
};

TEST_F(ExecTest, CrashBySignalKeepsStderrTail) {
  auto t = target(script("segv.sh", "echo 'about to fault' >&2; kill -SEGV $$"));
  ASSERT_TRUE(t);
  const RenderResult r = t->render(simple());
  EXPECT_EQ(r.status, RenderStatus::crash);
  EXPECT_NE(r.message.find("signal 11"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("about to fault"), std::string::npos) << r.message;
}

TEST_F(ExecTest, HangIsATimeoutAndTheGroupIsKilled) {
  auto t = target(script("hang.sh", "sleep 30 & sleep 30"), 1.0);
  ASSERT_TRUE(t);
  const auto t0 = std::chrono::steady_clock::now();
  const RenderResult r = t->render(simple());
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.status, RenderStatus::timeout) << r.message;
  EXPECT_LT(secs, 5.0);
}

TEST_F(ExecTest, GarbagePngIsACrashWithTheReason) {
  auto t = target(script("garbage.sh", "echo 'not a png' > \"$3/color.png\"; exit 0"));
  ASSERT_TRUE(t);
  const RenderResult r = t->render(simple());
  EXPECT_EQ(r.status, RenderStatus::crash);
  EXPECT_NE(r.message.find("bad output"), std::string::npos) << r.message;
}

TEST_F(ExecTest, NoOutputIsACrashWithTheReason) {
  auto t = target(script("nothing.sh", "exit 0"));
  ASSERT_TRUE(t);
  const RenderResult r = t->render(simple());
  EXPECT_EQ(r.status, RenderStatus::crash);
  EXPECT_NE(r.message.find("no color.png"), std::string::npos) << r.message;
}

TEST_F(ExecTest, NonZeroExitKeepsOnlyTheTailOfStderr) {
  // 10000 lines of noise, then the line that matters: only the last 4 KiB are kept.
  auto t = target(script("fail.sh",
                         "i=0; while [ $i -lt 10000 ]; do echo noise-$i >&2; i=$((i+1)); done;"
                         " echo 'assertion failed: edge < 0' >&2; exit 3"));
  ASSERT_TRUE(t);
  const RenderResult r = t->render(simple());
  EXPECT_EQ(r.status, RenderStatus::crash);
  EXPECT_NE(r.message.find("exit status 3"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("assertion failed: edge < 0"), std::string::npos);
  EXPECT_EQ(r.message.find("noise-0\n"), std::string::npos);
  EXPECT_LE(r.message.size(), kStderrTail + 200);
}

TEST_F(ExecTest, Exit77IsASkip) {
  auto t = target(script("skip.sh", "echo 'no wide lines here' >&2; exit 77"));
  ASSERT_TRUE(t);
  const RenderResult r = t->render(simple());
  EXPECT_EQ(r.status, RenderStatus::skip);
  EXPECT_EQ(r.message, "no wide lines here");
}

TEST_F(ExecTest, UnsupportedFeatureFromDescribeIsASkip) {
  const fs::path p = dir_ / "narrow.sh";
  std::ofstream(p) << "#!/bin/sh\necho '{\"rasterproof_exec\": 1, \"features\": [\"triangles\"]}'\n";
  ::chmod(p.c_str(), 0755);
  auto t = target(p.string());
  ASSERT_TRUE(t);
  scene::Scene s = simple();
  s.framebuffer.depth = scene::DepthFormat::d24;
  const RenderResult r = t->render(s);
  EXPECT_EQ(r.status, RenderStatus::skip);
  EXPECT_NE(r.message.find("depth_d24"), std::string::npos) << r.message;
}

TEST_F(ExecTest, MalformedDescribeIsAnError) {
  const fs::path p = dir_ / "bad.sh";
  std::ofstream(p) << "#!/bin/sh\necho '{\"rasterproof_exec\": 1, \"profile\": {\"snap\": \"sideways\"}}'\n";
  ::chmod(p.c_str(), 0755);
  std::string err;
  ExecOptions o;
  o.command = p.string();
  EXPECT_FALSE(make_exec_target(o, err));
  EXPECT_NE(err.find("sideways"), std::string::npos) << err;
  o.command = (dir_ / "does-not-exist").string();
  EXPECT_FALSE(make_exec_target(o, err));
}

TEST(ExecDescribe, ProfileRoundTrips) {
  oracles::PrecisionProfile p = oracles::reference_profile();
  scene::FeatureSet f;
  f.add(scene::Feature::triangles);
  f.add(scene::Feature::blend);
  Description d;
  std::string err;
  ASSERT_TRUE(parse_describe(describe_json("x", p, f), d, err)) << err;
  EXPECT_EQ(d.features, f);
  EXPECT_EQ(d.profile.subpixel_bits, p.subpixel_bits);
  EXPECT_EQ(d.profile.snap, p.snap);
  EXPECT_EQ(d.profile.ties, p.ties);
  EXPECT_EQ(d.profile.unorm, p.unorm);
  EXPECT_EQ(d.profile.positions, p.positions);
  EXPECT_EQ(d.profile.depth_bias_exact, p.depth_bias_exact);
}

// The arithmetic and coverage keys: the spec's 1 part in 10^5 by default, binary32 named; float
// coverage judged on a 16-bit grid either way with its edge functions' error.
TEST(ExecDescribe, ArithmeticAndFloatCoverage) {
  Description d;
  std::string err;
  ASSERT_TRUE(parse_describe(R"({"rasterproof_exec": 1, "profile": {}})", d, err)) << err;
  EXPECT_EQ(d.profile.float_op_error, oracles::spec_profile().float_op_error);
  EXPECT_EQ(d.profile.coverage_rel_error, 0);
  ASSERT_TRUE(
      parse_describe(R"({"rasterproof_exec": 1, "profile": {"arithmetic": "binary32", "coverage": "float"}})", d, err))
      << err;
  EXPECT_EQ(d.profile.window_rel_error, oracles::with_binary32(oracles::spec_profile()).window_rel_error);
  EXPECT_EQ(d.profile.subpixel_bits, 16);
  EXPECT_EQ(d.profile.snap, oracles::SnapRounding::either);
  EXPECT_EQ(d.profile.coverage_rel_error, 16 * 0x1p-24);
  EXPECT_FALSE(parse_describe(R"({"rasterproof_exec": 1, "profile": {"coverage": "floating"}})", d, err));
  EXPECT_NE(err.find("coverage"), std::string::npos) << err;
  ASSERT_TRUE(parse_describe(R"({"rasterproof_exec": 1, "profile": {"clip_epsilon": 0.001}})", d, err)) << err;
  EXPECT_EQ(d.profile.clip_epsilon, 0.001);
  EXPECT_FALSE(parse_describe(R"({"rasterproof_exec": 1, "profile": {"clip_epsilon": 2}})", d, err));
  // Round trip.
  Description back;
  ASSERT_TRUE(parse_describe(describe_json("x", d.profile, {}), back, err)) << err;
  EXPECT_EQ(back.profile.coverage_rel_error, d.profile.coverage_rel_error);
  EXPECT_EQ(back.profile.clip_epsilon, d.profile.clip_epsilon);
}

// End to end: the reference pipeline behind the protocol reproduces the reference exactly
// (colour, depth, stencil) on every demo scene.
TEST(ExecAdapter, ReproducesTheReferenceOnTheDocsScenes) {
  std::string err;
  ExecOptions o;
  o.command = std::string("'") + RASTERPROOF_EXEC_ADAPTER + "' exec-adapter";
  auto t = make_exec_target(o, err);
  ASSERT_TRUE(t) << err;
  EXPECT_EQ(t->profile().ties, oracles::reference_profile().ties);
  const fs::path dir = fs::path(RASTERPROOF_SOURCE_DIR) / "goldens" / "demos";
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    // The pipeline demo scenes (every plane: colour, depth, stencil) and one of each other kind;
    // each costs a process start, so not all of them.
    const std::string fname = e.path().filename().string();
    if (e.path().extension() != ".json" || !(fname.starts_with("pipeline-") || fname == "shading-sphere-phong.json" ||
                                             fname == "texture-trilinear.json" || fname == "design-example.json"))
      continue;
    SCOPED_TRACE(e.path().filename().string());
    auto lr = scene::load_scene_file(e.path());
    ASSERT_TRUE(lr.ok());
    const RenderResult r = t->render(*lr.scene);
    ASSERT_EQ(r.status, RenderStatus::ok) << r.message;
    EXPECT_EQ(r.fb, pipeline::render(*lr.scene));
    ++n;
  }
  EXPECT_GT(n, 10);
  // A multisampled scene goes through the protocol as any other: the resolve comes back.
  scene::Scene s = test::base_scene();
  s.framebuffer.samples = 4;
  s.draws.push_back(test::rect(s, 1.5, 1, 5, 5, {1, 1, 1, 1}));
  auto t2 = make_exec_target(o, err);
  ASSERT_TRUE(t2);
  const RenderResult r = t2->render(s);
  ASSERT_EQ(r.status, RenderStatus::ok) << r.message;
  EXPECT_EQ(r.fb, pipeline::render(s));
}

// A scene with passes reaches the program as its stages (targets/pass_chain.hpp): each a valid
// scene of its own, each pass's colour the next stage's texture data; the result is the
// reference's image of the whole scene.
TEST(ExecAdapter, PassScenesArriveAsStagesAndReproduceTheReference) {
  std::string err;
  ExecOptions o;
  o.command = std::string("'") + RASTERPROOF_EXEC_ADAPTER + "' exec-adapter";
  const auto t = with_passes(make_exec_target(o, err));
  ASSERT_TRUE(t) << err;
  int n = 0;
  for (const char* name : {"pass-render-to-texture", "pass-light-map", "pass-chain-downsample"}) {
    SCOPED_TRACE(name);
    auto lr = scene::load_scene_file(fs::path(RASTERPROOF_SOURCE_DIR) / "goldens" / "features" /
                                     (std::string(name) + ".json"));
    ASSERT_TRUE(lr.ok());
    ASSERT_FALSE(lr.scene->passes.empty());
    EXPECT_FALSE(t->unsupported(*lr.scene)) << *t->unsupported(*lr.scene);
    const RenderResult r = t->render(*lr.scene);
    ASSERT_EQ(r.status, RenderStatus::ok) << r.message;
    EXPECT_EQ(r.fb, pipeline::render(*lr.scene));
    ++n;
  }
  EXPECT_EQ(n, 3);
}

}  // namespace
}  // namespace rasterproof::targets
