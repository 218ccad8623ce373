// The state space (fuzz/generators/state_space.hpp): the covering array holds every feasible
// pair, each `pairs` scene realises its row, and the campaign's cases reach every pair within
// their first 4 x rows cases (docs/fuzzing.md, "Coverage of the state space").
#include <gtest/gtest.h>

#include <iostream>

#include "fuzz/campaign_scene.hpp"
#include "fuzz/generators/scene_gen.hpp"
#include "fuzz/generators/state_space.hpp"
#include "scene/validate.hpp"

namespace rasterproof::fuzz {
namespace {

TEST(StateSpace, PairsNeedBothVariablesToExist) {
  const int depth_write = state_variable("depth_write"), depth_format = state_variable("depth_format");
  const int reflection = state_variable("reflection"), shading = state_variable("shading");
  ASSERT_GE(depth_write, 0);
  EXPECT_LT(pair_index(depth_format, 0, depth_write, 1), 0);  // no depth buffer, no depth write
  EXPECT_GE(pair_index(depth_format, 1, depth_write, 1), 0);
  EXPECT_LT(pair_index(shading, 0, reflection, 2), 0);  // unlit: no reflection
  EXPECT_GE(pair_index(shading, 3, reflection, 2), 0);
  std::cout << "[ state space ] " << state_variables().size() << " variables, " << feasible_pairs().size()
            << " feasible pairs, " << covering_rows().size() << " covering rows\n";
}

TEST(StateSpace, CoveringRowsHoldEveryFeasiblePair) {
  std::vector<char> covered(feasible_pairs().size(), 0);
  for (const StateRow& row : covering_rows()) {
    DrawState d(row.size(), 0);
    for (std::size_t v = 0; v < row.size(); ++v)
      if (row[v] >= 0) d[v] = 1u << row[v];
    for_each_pair(d, [&](std::size_t i) { covered[i] = 1; });
  }
  for (std::size_t i = 0; i < covered.size(); ++i) EXPECT_TRUE(covered[i]) << feasible_pairs()[i].str();
  EXPECT_LT(covering_rows().size(), 200u);
}

TEST(StateSpace, PairsScenesRealiseTheirRow) {
  const auto& rows = covering_rows();
  for (std::size_t r = 0; r < rows.size(); ++r) {
    SceneGenOptions o;
    o.max_size = 24;
    o.pairs_row = r;
    const GeneratedScene g = sample_generated(r + 1, Distribution::pairs, o);
    ASSERT_TRUE(scene::validate(g.scene).empty()) << "row " << r;
    const DrawState d = draw_states(g.scene).at(0);
    for (std::size_t v = 0; v < rows[r].size(); ++v) {
      if (rows[r][v] < 0) continue;
      EXPECT_TRUE(d[v] >> rows[r][v] & 1u) << "row " << r << ": " << state_variables()[v].name << " should be "
                                           << state_variables()[v].values[std::size_t(rows[r][v])];
    }
  }
}

TEST(StateSpace, CampaignCasesReachEveryPairEarly) {
  std::vector<char> covered(feasible_pairs().size(), 0);
  std::size_t left = covered.size(), seed = 1;
  const std::size_t limit = 4 * (covering_rows().size() + 1);
  for (; seed <= limit && left > 0; ++seed)
    for (const DrawState& d : draw_states(campaign_scene(seed, kSoundMixture)))
      for_each_pair(d, [&](std::size_t i) { left -= !covered[i], covered[i] = 1; });
  for (std::size_t i = 0; i < covered.size(); ++i) EXPECT_TRUE(covered[i]) << feasible_pairs()[i].str();
  std::cout << "[ state space ] every pair after " << seed - 1 << " cases of the sound mixture\n";
}

}  // namespace
}  // namespace rasterproof::fuzz
