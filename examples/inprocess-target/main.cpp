// A rasterizer gating itself in-process on the goldens (docs/in-process.md).
//
// MyRasterizer implements the Target interface (targets/target.hpp); gate::run_gate renders
// every scene of a suite on it, judges each image against the envelope and gives it a status,
// as `rasterproof gate` does (docs/gate.md). A real project renders with its own rasterizer in
// render(); this one stands in with the reference pipeline, into which faults of the catalogue
// (`rasterproof faults`) can be injected: without any the gate passes, with one it must find the
// scenes the fault breaks.
//
// Usage: inprocess-target [SUITE] [--inject FAULT]... [--baseline FILE]
//   SUITE defaults to the installed goldens. Prints the gate's summary; the exit code is the
//   gate's: 0 nothing regressed, 1 regressions, 2 bad usage or input.
#include <iostream>
#include <string>
#include <string_view>

#include "gate/gate.hpp"
#include "oracles/profile.hpp"
#include "pipeline/faults.hpp"
#include "pipeline/render.hpp"
#include "reports/summary.hpp"
#include "targets/target.hpp"

namespace rp = rasterproof;

class MyRasterizer final : public rp::targets::Target {
 public:
  explicit MyRasterizer(rp::pipeline::FaultSet faults) : faults_(faults) {}

  std::string name() const override { return "my-rasterizer"; }
  // The precision the judge allows: here the reference pipeline's own (8 subpixel bits, exact
  // arithmetic). A device reports its limits; `oracles::spec_profile` is the spec's minimum.
  rp::oracles::PrecisionProfile profile() const override { return rp::oracles::reference_profile(); }
  // A scene using a feature outside this set is a Skip, not a failure.
  rp::scene::FeatureSet supported_features() const override { return rp::targets::all_features(); }

  // Renders one scene to colour (and depth and stencil where the scene has them). A failure to
  // render is a status with a reason, never an exception.
  rp::targets::RenderResult render(const rp::scene::Scene& s) override {
    rp::targets::RenderResult r;
    if (auto why = unsupported(s)) {
      r.status = rp::targets::RenderStatus::skip;
      r.message = *why;
      return r;
    }
    rp::pipeline::RenderOptions options;
    options.faults = faults_;
    try {
      r.fb = rp::pipeline::render(s, options);
    } catch (const std::exception& e) {
      r.status = rp::targets::RenderStatus::target_error;
      r.message = e.what();
    }
    return r;
  }

 private:
  rp::pipeline::FaultSet faults_;
};

int main(int argc, char** argv) {
  rp::gate::GateOptions options;
  options.suite = RASTERPROOF_GOLDENS;
  rp::pipeline::FaultSet faults;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if ((arg == "--inject" || arg == "--baseline") && i + 1 == argc) {
      std::cerr << "inprocess-target: " << arg << " needs a value\n";
      return 2;
    }
    if (arg == "--inject") {
      const auto fault = rp::pipeline::fault_from_name(argv[++i]);
      if (!fault) {
        std::cerr << "inprocess-target: unknown fault '" << argv[i] << "' (`rasterproof faults` lists them)\n";
        return 2;
      }
      faults.add(*fault);
    } else if (arg == "--baseline") {
      options.baseline = argv[++i];
    } else if (arg.starts_with("-")) {
      std::cerr << "usage: inprocess-target [SUITE] [--inject FAULT]... [--baseline FILE]\n";
      return 2;
    } else {
      options.suite = arg;
    }
  }

  MyRasterizer target(faults);
  const rp::gate::GateRun run = rp::gate::run_gate(options, target, std::cerr);
  for (const std::string& e : run.errors) std::cerr << "inprocess-target: " << e << "\n";
  if (run.errors.empty()) rp::reports::print_summary(run.results, std::cout);
  return run.exit_code;
}
