// A pixel's admissible histories (scenarios) and the fragment operations on them, in the
// spec's order (fragops.adoc §Fragment Operations, framebuffer.adoc): coverage (with the
// exactly-once rule of shared-edge pairs, docs/spec-rules.md §2), alpha test, stencil test per
// possible face, depth test, stencil and depth writes, blending, conversion to the attachment's
// stored units, write mask. Each decision the intervals cannot take splits a scenario; the list
// is kept to distinct scenarios and capped by one rule (cap_scenarios).
#pragma once

#include <array>
#include <bitset>
#include <cstdint>
#include <vector>

#include "oracles/envelope.hpp"
#include "oracles/interval.hpp"
#include "oracles/profile.hpp"
#include "scene/scene.hpp"

namespace rasterproof::oracles {

// One admissible history of a pixel so far, in stored units, with which side took each
// shared-edge sample decided so far.
struct Scenario {
  std::array<Iv, 4> color;
  Iv depth;
  std::bitset<256> stencil;
  std::uint32_t decided = 0, value = 0;  // pairs: decided bit, 1 = the first took the sample
};

// The hull of two scenarios (pairs: decided where both decided alike).
Scenario merge(const Scenario& a, const Scenario& b);
bool same_state(const Scenario& a, const Scenario& b);
// Appends s unless an equal scenario is already there.
void add_distinct(std::vector<Scenario>& list, const Scenario& s);
// The cap: while more than kMaxScenarios, the last scenario merges into the one whose hull with
// it is narrowest (the least added width over colour and depth). Sound: a merge only admits
// more. Counted in stats.scenario_merges.
void cap_scenarios(std::vector<Scenario>& list, EnvelopeStats& stats);

// What one fragment brings to the fragment operations at a pixel.
struct FragmentInput {
  const Prim* prim = nullptr;
  const scene::State* state = nullptr;
  // After shading and texturing, before blending (float domain): the candidate colour the
  // fragment operations run on, of the `colors` discrete ones it may have
  // (SceneOracle::fragment_colors: one a texel value of a nearest-filtered sample), each with its
  // own alpha test outcomes below (SceneOracle::take_candidate).
  std::array<Iv, 4> color;
  int colors = 1;
  std::array<std::array<Iv, 4>, TexelCandidates::kMax> color_candidates;
  Iv depth;  // stored units, after bias and clamping (valid with depth_on / write)
  bool depth_on = false, depth_write = false, stencil_on = false;
  bool alpha_pass = true, alpha_fail = false;  // the alpha test's possible outcomes
  // Under the emulation of softpipe-depth-clamp-ignored on D24 with stencil: the unclamped
  // depth's code written reaches the stencil bits, which may then hold any value.
  bool depth_write_any_stencil = false;
};

// The fragment operations on one scenario: appends to `next` every scenario the fragment may
// leave (not covering, discarded, failing a test, written).
void fragment_operations(const FragmentInput& in, const PixelFragment& f, const Relax& relax, bool unorm8,
                         const PrecisionProfile& p, const Scenario& sc, std::vector<Scenario>& next);

}  // namespace rasterproof::oracles
