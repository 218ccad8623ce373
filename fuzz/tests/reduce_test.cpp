// The reducer (fuzz/reduce.hpp) on predicates whose minimal scenes are known: it keeps the
// failure, only ever tests valid scenes, reaches one draw and one primitive when one suffices,
// moves coordinates to simpler values, and stops at its budget.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "fuzz/generators/scene_gen.hpp"
#include "fuzz/reduce.hpp"
#include "scene/json.hpp"
#include "scene/validate.hpp"

namespace rasterproof::fuzz {
namespace {

// "Fails": some draw has a vertex with clip x above 0.25.
bool has_right_vertex(const scene::Scene& s) {
  for (const scene::Draw& d : s.draws)
    for (const scene::Vec4& p : d.vertices.position)
      if (p[0] > 0.25f) return true;
  return false;
}

// A mesh-distribution scene that fails, with several draws and primitives.
scene::Scene failing_scene(std::uint64_t& seed) {
  for (seed = 1;; ++seed) {
    scene::Scene s = sample_scene(seed, Distribution::states);
    if (has_right_vertex(s) && scene_size(s).primitives >= 4) return s;
  }
}

TEST(Reduce, KeepsTheFailureAndTestsOnlyValidScenes) {
  std::uint64_t seed = 0;
  const scene::Scene s = failing_scene(seed);
  std::size_t invalid = 0, calls = 0;
  ReduceStats st;
  const scene::Scene r = reduce_scene(
      s,
      [&](const scene::Scene& c) {
        ++calls;
        invalid += scene::validate(c).empty() ? 0 : 1;
        return has_right_vertex(c);
      },
      {}, &st);
  EXPECT_EQ(invalid, 0u);
  EXPECT_EQ(calls, st.tests);
  EXPECT_TRUE(has_right_vertex(r));
  EXPECT_TRUE(scene::validate(r).empty());
  EXPECT_FALSE(st.budget_exhausted);
  // One draw of one primitive is enough to fail, and nothing else is needed.
  const SceneSize z = scene_size(r);
  EXPECT_EQ(z.draws, 1u) << "seed " << seed;
  EXPECT_EQ(z.primitives, 1u) << "seed " << seed;
  EXPECT_LT(z.json_bytes, scene_size(s).json_bytes);
  EXPECT_FALSE(r.draws[0].state.blend || r.draws[0].state.stencil || r.draws[0].state.depth || r.draws[0].texture);
  // Coordinates moved to values with at most two decimal digits.
  for (const scene::Vec4& p : r.draws[0].vertices.position)
    for (float c : p) EXPECT_NEAR(c * 100, std::round(c * 100), 1e-3) << c;
}

// A pass whose texture the failing draw does not sample goes; one it samples stays, with what
// its own draws sample (the golden pass-chain-downsample's chain: scene -> pass b -> pass a ->
// texture c).
TEST(Reduce, DropsPassesNothingShowsAndKeepsTheChainThatIs) {
  auto lr = scene::load_scene_file(std::filesystem::path(RASTERPROOF_SOURCE_DIR) / "goldens" / "features" /
                                   "pass-chain-downsample.json");
  ASSERT_TRUE(lr.ok());
  scene::Scene s = *lr.scene;
  // An unused third pass and its texture.
  scene::Pass extra = s.passes[0];
  extra.name = "unused";
  s.passes.push_back(extra);
  scene::Texture t = s.textures.at("a");
  t.source = scene::PassOutput{"unused"};
  s.textures["u"] = t;
  ASSERT_TRUE(scene::validate(s).empty());
  const scene::Scene r = reduce_scene(s, [](const scene::Scene& c) { return !c.draws.empty() && c.draws[0].texture; });
  EXPECT_TRUE(scene::validate(r).empty());
  ASSERT_EQ(r.passes.size(), 2u);
  EXPECT_EQ(r.passes[0].name, "a");
  EXPECT_EQ(r.passes[1].name, "b");
  EXPECT_FALSE(r.textures.count("u"));
  EXPECT_TRUE(r.textures.count("a") && r.textures.count("b") && r.textures.count("c"));
}

TEST(Reduce, StopsAtItsBudget) {
  std::uint64_t seed = 0;
  const scene::Scene s = failing_scene(seed);
  ReduceStats st;
  ReduceBudget b;
  b.max_tests = 5;
  const scene::Scene r = reduce_scene(s, has_right_vertex, b, &st);
  EXPECT_EQ(st.tests, 5u);
  EXPECT_TRUE(st.budget_exhausted);
  EXPECT_TRUE(has_right_vertex(r));
}

TEST(Reduce, NeverAcceptsWhatNoLongerFails) {
  std::uint64_t seed = 0;
  const scene::Scene s = failing_scene(seed);
  ReduceStats st;
  const scene::Scene r = reduce_scene(
      s, [](const scene::Scene&) { return false; }, {}, &st);
  EXPECT_EQ(st.accepted, 0u);
  EXPECT_TRUE(r == s);
}

TEST(Reduce, FollowsTheGeneratorsShrinkTreeFirst) {
  SceneGenOptions o;
  o.max_size = 24;
  for (std::uint64_t seed = 1; seed < 50; ++seed) {
    const auto tree = gen_generated(Distribution::mesh, o)(rc::Random(seed), 50);
    if (!has_right_vertex(tree.value().scene)) continue;
    ReduceStats st;
    const scene::Scene r = reduce_generated(tree, has_right_vertex, {}, &st);
    EXPECT_TRUE(has_right_vertex(r));
    EXPECT_EQ(scene_size(r).primitives, 1u) << seed;
    EXPECT_LE(r.framebuffer.width, tree.value().scene.framebuffer.width);
    return;
  }
  FAIL() << "no mesh scene with a vertex right of x = 0.25";
}

}  // namespace
}  // namespace rasterproof::fuzz
