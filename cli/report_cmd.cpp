// `rasterproof report RESULTS -o DIR [--render failing|all|none] [--jobs N] [--timeout S]
// [--env NAME=VALUE]...`: the HTML report of saved results (gate/report.hpp, docs/reports.md):
// RESULTS is a gate's JSON (gate --json, or a report's results.json) or a campaign folder (or
// its results.json). Case folders next to the results are reused; the cases that did not pass
// and have none are rendered again on the run's target (--render).
// Exit codes: 0 written; 2 bad usage or unreadable results; 3 the report cannot be written.
#include <iostream>
#include <memory>
#include <string>
#include <thread>

#include "cli/commands.hpp"
#include "cli/report_options.hpp"
#include "gate/pool.hpp"
#include "gate/report.hpp"

namespace rasterproof::cli {

std::string self_program() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("rasterproof") : p.string();
}

bool parse_render(const std::string& s, gate::ReportRender& r) {
  if (s == "failing")
    r = gate::ReportRender::failing;
  else if (s == "all")
    r = gate::ReportRender::all;
  else if (s == "none")
    r = gate::ReportRender::none;
  else
    return false;
  return true;
}

void register_report(CLI::App& app, int& exit_code) {
  struct Opts {
    std::filesystem::path results;
    gate::ReportOptions r;
    std::string render = "failing";
  };
  auto o = std::make_shared<Opts>();
  o->r.jobs = int(std::max(1u, std::thread::hardware_concurrency()));
  CLI::App* sub = app.add_subcommand("report", "Write the HTML report of saved results (a gate's JSON or a campaign)");
  sub->add_option("results", o->results, "A gate's results JSON, or a campaign folder or its results.json")->required();
  sub->add_option("-o,--out", o->r.out, "Report folder (open DIR/index.html)")->required();
  sub->add_option("--render", o->render, "Cases without saved images to render again: failing, all or none")
      ->capture_default_str();
  sub->add_option("--jobs", o->r.jobs, "Worker processes rendering images");
  sub->add_option("--timeout", o->r.timeout_s, "Seconds a case may take to render")
      ->check(seconds_limit())
      ->capture_default_str();
  sub->add_option("--env", o->r.env, "NAME=VALUE for the target's environment (repeatable)")->allow_extra_args(false);
  sub->callback([o, &exit_code] {
    gate::ReportOptions r = o->r;
    if (!parse_render(o->render, r.render) || r.jobs < 1 || r.timeout_s <= 0) {
      std::cerr << "rasterproof report: --render failing|all|none, --jobs >= 1, --timeout > 0\n";
      exit_code = 2;
      return;
    }
    r.program = self_program();
    gate::install_stop_handlers();
    exit_code = gate::report_from_saved(o->results, r, std::cerr);
  });
}

}  // namespace rasterproof::cli
