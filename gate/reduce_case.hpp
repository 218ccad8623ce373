// Reduction of a failing case on a target (fuzz/reduce.hpp): the candidate scenes are rendered
// on the target and judged like any case (gate/run_case.hpp), and a candidate is kept when its
// result has the same signature (reports::signature: the violation reasons, the feature set and
// the known failures that explain it). Used by the campaigns' workers and `rasterproof reduce`.
// Reduces failures (Fail); a Crash or Timeout is not reduced here (a candidate that crashes
// would take the reducer down with it).
#pragma once

#include <optional>
#include <string>

#include "fuzz/generators/scene_gen.hpp"
#include "fuzz/reduce.hpp"
#include "oracles/profile.hpp"
#include "reports/results.hpp"
#include "scene/scene.hpp"
#include "targets/target.hpp"

namespace rasterproof::gate {

struct Reduction {
  scene::Scene scene;          // the smallest scene found with the signature
  reports::CaseResult result;  // its result
  fuzz::ReduceStats stats;
};

// `s` fails with `signature`; `generated`, when given, is its generator's shrink tree (a
// campaign's case), tried first.
Reduction reduce_case(targets::Target& target, const oracles::PrecisionProfile& profile, const std::string& name,
                      const scene::Scene& s, const std::string& signature, const fuzz::ReduceBudget& budget,
                      const std::optional<rc::Shrinkable<fuzz::GeneratedScene>>& generated = std::nullopt);

}  // namespace rasterproof::gate
