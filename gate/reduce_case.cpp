#include "gate/reduce_case.hpp"

#include "gate/run_case.hpp"

namespace rasterproof::gate {

Reduction reduce_case(targets::Target& target, const oracles::PrecisionProfile& profile, const std::string& name,
                      const scene::Scene& s, const std::string& signature, const fuzz::ReduceBudget& budget,
                      const std::optional<rc::Shrinkable<fuzz::GeneratedScene>>& generated) {
  const fuzz::StillFails same_signature = [&](const scene::Scene& candidate) {
    // The signature does not need the reference render's exact / permitted split.
    return reports::signature(run_scene(target, profile, name, candidate, 1, false)) == signature;
  };
  Reduction r;
  r.scene = generated ? fuzz::reduce_generated(*generated, same_signature, budget, &r.stats)
                      : fuzz::reduce_scene(s, same_signature, budget, &r.stats);
  r.scene.name = s.name.empty() ? name + "-reduced" : s.name + "-reduced";
  r.result = run_scene(target, profile, name, r.scene);
  return r;
}

}  // namespace rasterproof::gate
