// Property-suite harness: the target under test, rendering inside a property, counterexamples.
//
// Implements: the target the suites run against (environment RASTERPROOF_TARGET, any spelling
// make_target accepts; default `reference`; RASTERPROOF_INJECT=NAME[,NAME] injects catalogue
// faults into the reference target), the property table (name, the spec rule it rests on, and
// whether the spec requires it: a property the spec does not require never fails a device, it
// is reported as an observation), running a property with RapidCheck for a number of cases, and
// writing the shrunk counterexample as a scene file whose path the failure message prints (a
// property with `still_fails` has it reduced by the campaigns' reducer first).
//
// Does not implement: the properties themselves (properties/*_props.cpp) or judging with the
// oracle (the differential property uses oracles/judge.hpp).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <rapidcheck.h>

#include "scene/image.hpp"
#include "scene/scene.hpp"
#include "targets/target.hpp"

namespace rasterproof::properties {

// Where a property stands with respect to the Vulkan spec.
enum class Requirement {
  spec,            // the spec requires it: a violation on any target is a failure
  reference_only,  // a law of the reference pipeline (fixed point, top-left, round to nearest),
                   // not required by Vulkan: on other targets an observation, never a failure
};

struct Property {
  std::string name;
  std::string rule;  // the spec section (or the reference's documented rule) it rests on
  Requirement requirement = Requirement::spec;
  std::function<void(targets::Target&)> check;  // one case: draws values with *gen, RC_ASSERTs
  // For a property whose case is a scene alone (the differential one): whether a scene still
  // fails it. When set, the shrunk counterexample is reduced further (fuzz/reduce.hpp) before
  // it is written.
  std::function<bool(targets::Target&, const scene::Scene&)> still_fails = nullptr;
};

// All properties of the suites, in a stable order.
const std::vector<Property>& all_properties();
const Property* find_property(const std::string& name);

// The target under test (created once from the environment; nullptr + reason when unavailable).
targets::Target* target_under_test(std::string* why_not = nullptr);
std::string target_spelling();

// Renders inside a property: a skip (unsupported feature) discards the case (RC_DISCARD), any
// other failure to render fails the property with the target's message.
image::Framebuffer render_case(targets::Target& t, const scene::Scene& s);

// Records the case's scene; when the case fails, the last recorded scene of the failing run is
// the shrunk counterexample (RapidCheck's last failing evaluation is the minimal one).
void record_case(const std::string& property, const scene::Scene& s);
// A new path for a counterexample of `property` on `target`, in $RASTERPROOF_PROPERTY_OUT (default:
// the temp folder's rasterproof-counterexamples): PROPERTY--TARGET--TIME-PID[-N].json, never an
// existing file's.
std::string counterexample_path(const std::string& property, const std::string& target);

struct RunResult {
  bool passed = true;
  // Not applicable: RapidCheck gave up, every case it discarded being a scene the target skips (a
  // feature it lacks); `message` says how many and the target's reason.
  bool skipped = false;
  int cases = 0;
  std::string message;  // RapidCheck's report when it failed, with the counterexample path
};
// Runs `p` against `t` for at least `cases` successful cases.
RunResult run_property(const Property& p, targets::Target& t, int cases);

// Pixel helpers.
std::array<int, 4> rgba8_at(const image::Framebuffer& fb, std::uint32_t x, std::uint32_t y);

}  // namespace rasterproof::properties
