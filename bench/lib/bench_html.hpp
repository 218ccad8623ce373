// The HTML page of a `rasterproof bench` run (DIR/index.html): each section's description, its
// reproduce command, its tables and its plots (the SVG files beside the page, as images).
// Self-contained: inline CSS, no scripts; every text escaped.
#pragma once

#include <string>

#include "bench/lib/bench_report.hpp"

namespace rasterproof::bench {

std::string to_html(const Run& r);

}  // namespace rasterproof::bench
