// The text summary a run ends with: the counts per status, every regression with its first
// violation (or its crash / timeout message), the expected failures with their known-failure
// IDs, the slowest scenes, and the envelope's tightness in all and per family.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>

#include "reports/results.hpp"

namespace rasterproof::reports {

void print_summary(const RunResults& r, std::ostream& out, std::size_t slowest = 5);

// "93.1% of 812 covered pixels within 1 LSB of the format's quantisation" (docs/oracles.md,
// "Envelope width"), or "no covered pixels".
std::string tightness_line(std::uint64_t covered, std::uint64_t tight);
// "== envelope: LINE" over the judged cases, then a line per family; nothing when none was judged.
void print_tightness(const RunResults& r, std::ostream& out);

}  // namespace rasterproof::reports
