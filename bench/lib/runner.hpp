// `rasterproof bench`: runs the chosen experiments in order and writes the output folder:
//   bench.json  every section's tables and plots' data (bench_report.hpp's to_json)
//   bench.md    the same as Markdown, with the plots as images
//   index.html  the same as a web page (bench_html.hpp)
//   *.svg       one file per plot
// Progress (the section being measured and its time) goes to `log`. When Options::stopped says
// so between two sections, the run ends there and keeps the sections measured (Run::interrupted).
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "bench/lib/experiments.hpp"

namespace rasterproof::bench {

// The process keeps its allocations in the heap from then on (mallopt), as the project's
// benchmarks do. Unknown ids in `only` are refused (std::invalid_argument naming the known ones); empty: all.
Run run_bench(const Options& o, const std::vector<std::string>& only, std::ostream& log);
// Writes bench.json, bench.md, index.html and the plots into `dir` (created); std::runtime_error on failure.
void write_run(const Run& r, const std::string& dir);

}  // namespace rasterproof::bench
