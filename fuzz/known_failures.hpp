// The known failures of targets (docs/known-failures.md), each a matcher that says whether a
// judged rendering's violations are explained by that defect: the differential property tags a
// case with its ID instead of failing it (properties/differential_props.cpp), the gate marks a
// failing scene with the IDs that explain it, and fuzzing campaigns count such cases under
// their IDs.
//
// A case with violations of several classes is tagged with each ("a + b") when the polygon-mode
// stencil substitution and then the per-pixel matchers, one violation at a time, explain every
// violation (docs/known-failures.md).
#pragma once

#include <string>
#include <string_view>

#include "oracles/judge.hpp"
#include "oracles/profile.hpp"
#include "scene/image.hpp"
#include "scene/scene.hpp"

namespace rasterproof::fuzz {

// The known failure(s) of the target named `target_name` (a matcher applies to targets whose
// name starts with its prefix: "vulkan" for lavapipe's) that explain every violation of `v`,
// the verdict under `profile` on `fb`, the target's render of `s`: the ID or IDs joined by
// " + ", or "" when none does.
std::string known_failure(std::string_view target_name, const oracles::PrecisionProfile& profile,
                          const scene::Scene& s, const image::Framebuffer& fb, const oracles::Verdict& v);

}  // namespace rasterproof::fuzz
