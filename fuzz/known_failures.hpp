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
#include <vector>

#include "oracles/judge.hpp"
#include "oracles/profile.hpp"
#include "scene/image.hpp"
#include "scene/scene.hpp"

namespace rasterproof::fuzz {

// The known failure(s) of the target named `target_name` (a matcher applies to the targets whose
// name starts with one of its prefixes: "vulkan" for lavapipe's, "gl:llvmpipe" and the other
// OpenGL drivers where the same Mesa code shows the defect, docs/known-failures.md) that explain every violation of
// `v`, the verdict under `profile` on `fb`, the target's render of `s`: the ID or IDs joined by " + ", or "" when none
// does.
std::string known_failure(std::string_view target_name, const oracles::PrecisionProfile& profile, const scene::Scene& s,
                          const image::Framebuffer& fb, const oracles::Verdict& v);

// The known failure that explains a Crash (or a Timeout) of the target named `target_name` run
// with the environment `env` (NAME=VALUE settings over this process's own): the ID, or "". It is
// explained only where a known failure corrupts the whole process under a setting, with its
// evidence (docs/known-failures.md): lavapipe with LP_NATIVE_VECTOR_WIDTH=128 and the Mesa shader
// cache on (lavapipe-vector-width-shader-cache-overflow: glibc aborts, a segfault, or a process
// left waiting on a heap lock the corruption broke).
std::string known_crash(std::string_view target_name, const std::vector<std::string>& env);

// The known failure that explains a Timeout of the target named `target_name` on scene `s`: the
// ID, or "". On lavapipe, gl:llvmpipe and gl:zink a textured draw (of the scene or a pass) with
// anisotropic filtering (a sampler anisotropy above 1) explains it: their anisotropic filtering
// scans a footprint without bound, 10 to 70 s for a small scene
// (lavapipe-anisotropic-unbounded-footprint, docs/known-failures.md).
std::string known_timeout(std::string_view target_name, const scene::Scene& s);

}  // namespace rasterproof::fuzz
