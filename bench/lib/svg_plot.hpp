// SVG plots of `rasterproof bench`: each series' points as markers (joined by a line where the
// series says so), labelled points, axes with ticks (linear or logarithmic), a legend.
// On a logarithmic axis, a value at or below zero (a mode with no error at all) is drawn as a
// downward triangle on the axis' lower edge, so a perfect score stays visible (labelled in its
// tooltip only; the legend says what the triangle means).
#pragma once

#include <string>

#include "bench/lib/bench_report.hpp"

namespace rasterproof::bench {

// The whole SVG document of `p` (self-contained; no scripts, no external fonts).
std::string svg_plot(const Plot& p);

}  // namespace rasterproof::bench
