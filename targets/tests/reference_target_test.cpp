#include <gtest/gtest.h>

#include "pipeline/render.hpp"
#include "targets/target.hpp"
#include "targets/tests/test_util.hpp"

namespace rasterproof::targets {
namespace {

TEST(ReferenceTarget, RendersLikeThePipeline) {
  scene::Scene s = test::base_scene();
  s.draws.push_back(test::rect(s, 2, 2, 10, 12, {1, 0, 0, 1}));
  std::string err;
  auto t = make_target("reference", pipeline::FaultSet{}, err);
  ASSERT_TRUE(t) << err;
  EXPECT_EQ(t->name(), "reference");
  const RenderResult r = t->render(s);
  ASSERT_EQ(r.status, RenderStatus::ok) << r.message;
  EXPECT_EQ(r.fb, pipeline::render(s));
  EXPECT_EQ(t->profile().name, oracles::reference_profile().name);
}

TEST(ReferenceTarget, InjectedFaultChangesTheImage) {
  scene::Scene s = test::base_scene();
  scene::Draw d = test::rect(s, 2, 2, 10, 12, {0.5f, 0.25f, 0, 1});
  s.draws.push_back(d);
  std::string err;
  auto t = make_target("reference", pipeline::FaultSet{pipeline::Fault::unorm_truncate}, err);
  ASSERT_TRUE(t) << err;
  const RenderResult r = t->render(s);
  ASSERT_TRUE(r.ok());
  EXPECT_NE(r.fb, pipeline::render(s));
}

TEST(ReferenceTarget, SixteenSamplesAreASkipWithAReason) {
  scene::Scene s = test::base_scene();
  s.framebuffer.samples = 16;
  s.draws.push_back(test::rect(s, 2, 2, 10, 12, {1, 0, 0, 1}));
  ReferenceTarget t;
  const RenderResult r = t.render(s);
  EXPECT_EQ(r.status, RenderStatus::skip);
  EXPECT_NE(r.message.find("multisampling"), std::string::npos) << r.message;
}

TEST(MakeTarget, UnknownSpellingAndInjectElsewhereAreErrors) {
  std::string err;
  EXPECT_FALSE(make_target("nonsense", pipeline::FaultSet{}, err));
  EXPECT_NE(err.find("unknown target"), std::string::npos);
  err.clear();
  EXPECT_FALSE(make_target("vulkan", pipeline::FaultSet{pipeline::Fault::ties_both}, err));
  EXPECT_NE(err.find("reference target only"), std::string::npos) << err;
  err.clear();
  EXPECT_FALSE(make_target("exec:", pipeline::FaultSet{}, err));
  EXPECT_FALSE(err.empty());
}

TEST(Features, NamesRoundTrip) {
  for (scene::Feature f : all_features().list()) {
    const auto g = feature_from_name(scene::to_string(f));
    ASSERT_TRUE(g);
    EXPECT_EQ(*g, f);
  }
  EXPECT_FALSE(feature_from_name("no_such_feature"));
}

}  // namespace
}  // namespace rasterproof::targets
