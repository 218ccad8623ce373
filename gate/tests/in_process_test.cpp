// gate::run_gate on a caller's target in this process (gate/gate.hpp): statuses, reruns and
// the target errors a caller's own target can make, on a shard of the demo goldens.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>

#include "gate/gate.hpp"
#include "pipeline/faults.hpp"
#include "scene/json.hpp"
#include "targets/target.hpp"

namespace rasterproof {
namespace {

using reports::Status;

gate::GateOptions demos_shard() {
  gate::GateOptions o;
  o.suite = std::string(RASTERPROOF_SOURCE_DIR) + "/goldens/demos";
  o.shard_index = 1;
  o.shard_count = 4;
  o.retries = 1;
  return o;
}

std::size_t count(const gate::GateRun& run, Status s) {
  return std::size_t(std::count_if(run.results.cases.begin(), run.results.cases.end(),
                                   [&](const reports::CaseResult& c) { return c.status == s; }));
}

// The reference pipeline, with the image of each render changed by `change` first.
class Changed : public targets::Target {
 public:
  std::string name() const override { return "changed"; }
  oracles::PrecisionProfile profile() const override { return oracles::reference_profile(); }
  scene::FeatureSet supported_features() const override { return targets::all_features(); }
  targets::RenderResult render(const scene::Scene& s) override {
    targets::RenderResult r = reference_.render(s);
    if (r.ok()) change(s, r.fb);
    return r;
  }
  virtual void change(const scene::Scene&, image::Framebuffer&) {}

 private:
  targets::ReferenceTarget reference_;
};

TEST(InProcessGate, TheReferencePassesAndIsNamed) {
  targets::ReferenceTarget t;
  std::ostringstream progress;
  const gate::GateRun run = gate::run_gate(demos_shard(), t, progress);
  EXPECT_TRUE(run.errors.empty());
  EXPECT_EQ(run.exit_code, 0);
  ASSERT_GT(run.results.cases.size(), 5u);
  EXPECT_EQ(count(run, Status::pass), run.results.cases.size());
  EXPECT_EQ(run.results.target_name, "reference");
  EXPECT_EQ(run.results.profile, "reference");
}

TEST(InProcessGate, AFaultFailsAfterItsReruns) {
  targets::ReferenceTarget t(pipeline::FaultSet{pipeline::Fault::ties_both});
  gate::GateOptions o = demos_shard();
  o.shard_count = 1;
  std::ostringstream progress;
  const gate::GateRun run = gate::run_gate(o, t, progress);
  EXPECT_EQ(run.exit_code, 1);
  const auto it = std::find_if(run.results.cases.begin(), run.results.cases.end(),
                               [](const reports::CaseResult& c) { return c.name == "pipeline-split-square"; });
  ASSERT_NE(it, run.results.cases.end());
  EXPECT_EQ(it->status, Status::fail);
  EXPECT_EQ(it->attempts, 2);
  EXPECT_GT(it->violation, 0u);
}

// Wrong on each scene's first render (its colours inverted), right from then on: each scene
// that the inversion breaks is a Flake.
class FirstRenderWrong final : public Changed {
  void change(const scene::Scene& s, image::Framebuffer& fb) override {
    if (!seen_.insert(scene::to_json_string(s)).second) return;
    for (std::uint8_t& v : fb.color8) v = std::uint8_t(255 - v);
    for (float& v : fb.color32f) v = 1 - v;
  }
  std::set<std::string> seen_;
};

TEST(InProcessGate, APassOnTheRerunIsAFlake) {
  FirstRenderWrong t;
  std::ostringstream progress;
  const gate::GateRun run = gate::run_gate(demos_shard(), t, progress);
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_GT(count(run, Status::flake), 0u);
  EXPECT_EQ(count(run, Status::flake) + count(run, Status::pass), run.results.cases.size());
}

class WrongSize final : public Changed {
  void change(const scene::Scene&, image::Framebuffer& fb) override { fb.width += 1; }
};

TEST(InProcessGate, AnImageOfAnotherSizeIsACrashThatSaysSo) {
  WrongSize t;
  std::ostringstream progress;
  const gate::GateRun run = gate::run_gate(demos_shard(), t, progress);
  EXPECT_EQ(run.exit_code, 1);
  ASSERT_FALSE(run.results.cases.empty());
  for (const reports::CaseResult& c : run.results.cases) {
    EXPECT_EQ(c.status, Status::crash) << c.name;
    EXPECT_NE(c.message.find("the scene's framebuffer is"), std::string::npos) << c.message;
  }
}

class ShortPlane final : public Changed {
  void change(const scene::Scene&, image::Framebuffer& fb) override {
    fb.color8.resize(fb.color8.size() / 2);
    fb.color32f.resize(fb.color32f.size() / 2);
  }
};

TEST(InProcessGate, APlaneOfAnotherLengthIsACrash) {
  ShortPlane t;
  std::ostringstream progress;
  const gate::GateRun run = gate::run_gate(demos_shard(), t, progress);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_EQ(count(run, Status::crash), run.results.cases.size());
}

class Throws final : public Changed {
  void change(const scene::Scene&, image::Framebuffer&) override { throw std::runtime_error("out of command buffers"); }
};

TEST(InProcessGate, ARenderThatThrowsIsACrashWithItsMessage) {
  Throws t;
  std::ostringstream progress;
  const gate::GateRun run = gate::run_gate(demos_shard(), t, progress);
  EXPECT_EQ(run.exit_code, 1);
  ASSERT_FALSE(run.results.cases.empty());
  EXPECT_EQ(count(run, Status::crash), run.results.cases.size());
  EXPECT_NE(run.results.cases.front().message.find("out of command buffers"), std::string::npos);
}

TEST(InProcessGate, AnUnknownProfileOrSuiteIsBadUsage) {
  targets::ReferenceTarget t;
  std::ostringstream progress;
  gate::GateOptions o = demos_shard();
  o.profile = "no-such-profile";
  gate::GateRun run = gate::run_gate(o, t, progress);
  EXPECT_EQ(run.exit_code, 2);
  ASSERT_FALSE(run.errors.empty());
  EXPECT_NE(run.errors.front().find("no-such-profile"), std::string::npos);
  o = demos_shard();
  o.suite = "/nonexistent/suite";
  run = gate::run_gate(o, t, progress);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_FALSE(run.errors.empty());
}

}  // namespace
}  // namespace rasterproof
