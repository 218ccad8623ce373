// One scene on one target, judged: load the scene, render it on the target, render the
// reference (unless the target's image is the reference: the reference target without faults,
// Target::image_is_reference), judge the target's image against the envelope under the profile,
// and say what happened as a CaseResult whose status is the raw outcome (Pass, Fail, Skip or
// Crash; a target's own timeout is Timeout). A render that throws, or whose image has another
// size, format or plane length than the scene's framebuffer, is a Crash that says so. A failure
// carries the known failures that explain it (fuzz/known_failures.hpp), if any. The gate's
// worker processes run this for every scene; the baseline's expectations are applied afterwards
// by the gate (gate/gate.hpp).
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "oracles/judge.hpp"
#include "oracles/profile.hpp"
#include "reports/results.hpp"
#include "scene/scene.hpp"
#include "targets/target.hpp"

namespace rasterproof::gate {

// The same for a scene already in memory (a generated case): `name` names it in the result.
// `exact_split` false skips the reference render (as run_scenes below). With `artifacts`, the
// case's report folder is written there too (reports/case_artifacts.hpp; the reference is then
// rendered whatever `exact_split` says).
reports::CaseResult run_scene(targets::Target& target, const oracles::PrecisionProfile& profile,
                              const std::string& name, const scene::Scene& s, std::size_t max_violations = 5,
                              bool exact_split = true, const std::filesystem::path* artifacts = nullptr);

// Many scenes rendered together (Target::render_many: one submission on the Vulkan target), then
// each judged; results in the scenes' order, each with an equal share of the render time.
// `exact_split` false (campaigns) skips the reference render: the verdict is the same, but every
// passing pixel counts as permitted (CaseResult::exact is 0).
std::vector<reports::CaseResult> run_scenes(targets::Target& target, const oracles::PrecisionProfile& profile,
                                            const std::vector<std::string>& names, std::span<const scene::Scene> scenes,
                                            bool exact_split = true, std::size_t max_violations = 5);

// The verdict in the result: pixel counts, Pass or Fail, every reason, the first
// `max_violations` violations, the envelope's tightness (family, covered and tight pixels).
void record_verdict(const oracles::Verdict& v, std::size_t max_violations, reports::CaseResult& c);

// The first `max_violations` violations are kept in the result.
reports::CaseResult run_case(targets::Target& target, const oracles::PrecisionProfile& profile, const std::string& name,
                             const std::filesystem::path& scene_file, std::size_t max_violations = 5,
                             const std::filesystem::path* artifacts = nullptr);

}  // namespace rasterproof::gate
