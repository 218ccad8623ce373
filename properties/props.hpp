// The property groups (each in its own file), collected by all_properties() (harness.hpp).
#pragma once

#include <string>
#include <vector>

#include "oracles/judge.hpp"

#include "properties/harness.hpp"

namespace rasterproof::properties {

std::vector<Property> coverage_properties();      // coverage_props.cpp
std::vector<Property> fragment_properties();      // fragment_props.cpp: depth, stencil, blend, alpha
std::vector<Property> attribute_properties();     // attribute_props.cpp: interpolation, shading, texturing
std::vector<Property> differential_properties();  // differential_props.cpp: judged by the oracle

// Fails the case (RC_FAIL, naming `what` and the first violating pixel) unless the oracle judges
// `fb`, t's render of `s`, inside the envelope of `s` under t's own precision profile (what
// `rasterproof check` decides): the properties that rest on the spec use it instead of exact
// 8-bit codes, which only the reference's profile pins down (differential_props.cpp).
void assert_permitted(const targets::Target& t, const scene::Scene& s, const image::Framebuffer& fb,
                      const std::string& what);

// The known failure of target `t` (docs/known-failures.md) that explains every violation of `v`,
// the verdict on `fb` (t's render of `s`): its id, or "" when none does (differential_props.cpp).
std::string known_failure(const targets::Target& t, const scene::Scene& s, const image::Framebuffer& fb,
                          const oracles::Verdict& v);

}  // namespace rasterproof::properties
