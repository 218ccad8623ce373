// The text summary a run ends with: the counts per status, every regression with its first
// violation (or its crash / timeout message), the expected failures with their known-failure
// IDs, and the slowest scenes.
#pragma once

#include <ostream>

#include "reports/results.hpp"

namespace rasterproof::reports {

void print_summary(const RunResults& r, std::ostream& out, std::size_t slowest = 5);

}  // namespace rasterproof::reports
