// The experiments of `rasterproof bench`: each measures time against error for one choice a
// rasterizer or an oracle makes, on scenes built for it (or the goldens), and returns one
// Section (bench_report.hpp). docs/bench.md describes each one and records the full run.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "bench/lib/bench_report.hpp"
#include "bench/lib/measure.hpp"

namespace rasterproof::bench {

struct Options {
  bool quick = false;               // smaller scenes and budgets: the whole run in under 2 minutes
  std::string goldens = "goldens";  // the goldens folder (judge cost, oracle modes)
  std::string program;              // how the command was invoked, for the reproduce lines
  std::function<bool()> stopped;    // asked between sections: true stops the run (SIGINT, SIGTERM)
  Budget budget() const { return quick ? Budget{0.08, 3} : Budget{0.4, 5}; }
  // Per scene of a suite (many measurements in one section).
  Budget scene_budget() const { return quick ? Budget{0.02, 1} : Budget{0.15, 3}; }
  // The reproduce line of one section.
  std::string command(const std::string& id) const {
    return program + " bench" + (quick ? " --quick" : "") + " --only " + id + " --out DIR";
  }
};

struct Experiment {
  std::string id, title;
  std::function<Section(const Options&)> run;
};

// Every experiment, in report order.
const std::vector<Experiment>& experiments();

Section raster_precision(const Options& o);       // exp_raster_precision.cpp
Section shading_error(const Options& o);          // exp_shading.cpp
Section texture_error(const Options& o);          // exp_texturing.cpp
Section oracle_modes(const Options& o);           // exp_oracle_modes.cpp
Section depth_formats(const Options& o);          // exp_depth_formats.cpp
Section specialisation(const Options& o);         // exp_specialisation.cpp
Section reference_vs_lavapipe(const Options& o);  // exp_lavapipe.cpp
Section judge_cost(const Options& o);             // exp_judge_cost.cpp

}  // namespace rasterproof::bench
