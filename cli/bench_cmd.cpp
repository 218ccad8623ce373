// `rasterproof bench [--quick] --out DIR [--only ID[,ID...]] [--goldens DIR]`: speed against
// error (bench/lib/runner.hpp, docs/bench.md): every section measured in this run on this
// machine, written as DIR/bench.json, DIR/bench.md and one SVG per plot.
// SIGINT / SIGTERM: the section being measured finishes, the sections measured are written, exit 130.
// Exit codes: 0 written; 2 bad usage (an unknown section, a missing goldens folder); 3 the
// output cannot be written or an experiment failed.
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "bench/lib/runner.hpp"
#include "cli/commands.hpp"
#include "gate/pool.hpp"

namespace rasterproof::cli {

namespace {

std::vector<std::string> split_ids(const std::vector<std::string>& v) {
  std::vector<std::string> out;
  for (const auto& s : v) {
    std::stringstream ss(s);
    std::string id;
    while (std::getline(ss, id, ','))
      if (!id.empty()) out.push_back(id);
  }
  return out;
}

}  // namespace

void register_bench(CLI::App& app, int& exit_code) {
  struct Opts {
    bool quick = false;
    std::string out, goldens = "goldens";
    std::vector<std::string> only;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* sub = app.add_subcommand("bench", "Speed against error: tables and SVG plots of time against error");
  sub->add_flag("--quick", o->quick, "Smaller scenes and budgets (the whole run in under 2 minutes)");
  sub->add_option("-o,--out", o->out, "Output folder (bench.json, bench.md, *.svg)")->required();
  sub->add_option("--only", o->only, "Sections to run (comma-separated ids; default: all)");
  sub->add_option("--goldens", o->goldens, "The goldens folder (scenes of the judge's cost)")->capture_default_str();
  sub->callback([o, &exit_code] {
    bench::Options b;
    b.quick = o->quick;
    b.goldens = o->goldens;
    b.program = "rasterproof";
    gate::install_stop_handlers();
    b.stopped = [] { return gate::stop_requested(); };
    if (!std::filesystem::is_directory(b.goldens)) {
      std::cerr << "rasterproof bench: no goldens folder at " << b.goldens << " (--goldens DIR)\n";
      exit_code = 2;
      return;
    }
    bench::Run r;
    try {
      r = bench::run_bench(b, split_ids(o->only), std::cerr);
    } catch (const std::invalid_argument& e) {
      std::cerr << "rasterproof bench: " << e.what() << "\n";
      exit_code = 2;
      return;
    } catch (const std::exception& e) {
      std::cerr << "rasterproof bench: " << e.what() << "\n";
      exit_code = 3;
      return;
    }
    r.version = RASTERPROOF_VERSION;
    try {
      bench::write_run(r, o->out);
    } catch (const std::exception& e) {
      std::cerr << "rasterproof bench: " << e.what() << "\n";
      exit_code = 3;
      return;
    }
    std::cerr << "rasterproof bench: wrote " << o->out << "/index.html (" << r.sections.size() << " sections, "
              << bench::format_number(r.seconds) << " s)\n";
    exit_code = r.interrupted ? 130 : 0;
  });
}

}  // namespace rasterproof::cli
