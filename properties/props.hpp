// The property groups (each in its own file), collected by all_properties() (harness.hpp).
#pragma once

#include <vector>

#include "properties/harness.hpp"

namespace rasterproof::properties {

std::vector<Property> coverage_properties();     // coverage_props.cpp
std::vector<Property> fragment_properties();     // fragment_props.cpp: depth, stencil, blend, alpha
std::vector<Property> attribute_properties();    // attribute_props.cpp: interpolation, shading, texturing
std::vector<Property> differential_properties();  // differential_props.cpp: judged by the oracle

}  // namespace rasterproof::properties
