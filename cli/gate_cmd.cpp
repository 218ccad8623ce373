// `rasterproof gate --suite DIR --target T [--inject F]... [--profile P] [--baseline FILE]
// [--flakes FILE] [--skips FILE] [--junit FILE] [--json FILE] [--shard I/N] [--jobs N]
// [--timeout S] [--retries N] [--env NAME=VALUE]... [--report DIR]`: judge a suite of scenes on a target in worker
// processes, compare with the target's baseline, print a summary, write JUnit, JSON and the HTML report (docs/gate.md,
// docs/reports.md).
// `rasterproof gate-worker ...`: the worker process the gate starts (not for users).
// Exit codes: 0 nothing regressed; 1 regressions; 2 bad usage or input (a malformed scene,
// manifest, baseline or regex file, an unknown target, fault or profile); 3 harness error (a
// result file cannot be written, a worker cannot be started); 130 interrupted (the results so
// far are still written).
#include <unistd.h>

#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "cli/commands.hpp"
#include "cli/report_options.hpp"
#include "gate/gate.hpp"
#include "gate/pool.hpp"
#include "gate/worker.hpp"
#include "reports/junit.hpp"
#include "reports/summary.hpp"

namespace rasterproof::cli {

namespace {

std::string self_path() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("rasterproof") : p.string();
}

// "I/N" with 1 <= I <= N; false when malformed.
bool parse_shard(const std::string& s, int& index, int& count) {
  const auto slash = s.find('/');
  if (slash == std::string::npos) return false;
  try {
    std::size_t a = 0, b = 0;
    index = std::stoi(s.substr(0, slash), &a);
    count = std::stoi(s.substr(slash + 1), &b);
    return a == slash && b == s.size() - slash - 1 && count >= 1 && index >= 1 && index <= count;
  } catch (const std::exception&) {
    return false;
  }
}

// Writes `write(out)` to `path`; false (with a message) when the file cannot be written.
template <class F>
bool write_file(const std::string& path, F&& write) {
  std::ofstream out(path);
  write(out);
  out.close();
  if (!out) std::cerr << "rasterproof gate: cannot write " << path << "\n";
  return bool(out);
}

}  // namespace

void register_gate(CLI::App& app, int& exit_code) {
  struct Opts {
    gate::GateOptions g;
    std::string baseline, flakes, skips, junit, json, shard = "1/1", report;
  };
  auto o = std::make_shared<Opts>();
  o->g.jobs = int(std::max(1u, std::thread::hardware_concurrency()));
  CLI::App* sub = app.add_subcommand("gate", "Judge a suite of scenes on a target against its baseline (CI gate)");
  sub->add_option("--suite", o->g.suite, "Folder of scenes (e.g. goldens)")->required();
  sub->add_option("--target", o->g.target, "Target: reference, vulkan[:NAME], gl[:DRIVER], exec:COMMAND")
      ->capture_default_str();
  sub->add_option("--inject", o->g.inject, "Fault of the reference target (repeatable; `rasterproof faults`)")
      ->allow_extra_args(false);
  sub->add_option("--profile", o->g.profile,
                  "Precision profile: target, reference, or spec[+binary32][+triangulated] (docs/tolerances.md)")
      ->capture_default_str();
  sub->add_option("--baseline", o->baseline, "Expected failures, `name,Status` a line (deqp-runner's form)");
  sub->add_option("--flakes", o->flakes, "Regular expressions of scenes known to be flaky, one a line");
  sub->add_option("--skips", o->skips, "Regular expressions of scenes not to run, one a line");
  sub->add_option("--junit", o->junit, "Write JUnit XML (one testcase a scene) to this file");
  sub->add_option("--json", o->json, "Write the results as JSON to this file");
  sub->add_option("--report", o->report, "Write the HTML report into this folder (DIR/index.html; docs/reports.md)");
  sub->add_option("--shard", o->shard, "Run shard I of N (1-based; the k-th scene by name is in shard k mod N + 1)")
      ->capture_default_str();
  sub->add_option("--jobs", o->g.jobs, "Worker processes (default: the number of cores)");
  sub->add_option("--timeout", o->g.timeout_s, "Seconds a scene may take before it is a Timeout")
      ->check(seconds_limit())
      ->capture_default_str();
  sub->add_option("--env", o->g.env, "NAME=VALUE for the target's environment (repeatable; e.g. LP_NUM_THREADS=0)")
      ->allow_extra_args(false);
  sub->add_option("--retries", o->g.retries, "Reruns of an unexpected failure (a pass on a rerun is a Flake)")
      ->capture_default_str();
  sub->callback([o, &exit_code] {
    gate::GateOptions g = o->g;
    if (!parse_shard(o->shard, g.shard_index, g.shard_count)) {
      std::cerr << "rasterproof gate: --shard '" << o->shard << "': expected I/N with 1 <= I <= N\n";
      exit_code = 2;
      return;
    }
    if (g.jobs < 1 || g.timeout_s <= 0 || g.retries < 0) {
      std::cerr << "rasterproof gate: --jobs must be >= 1, --timeout > 0, --retries >= 0\n";
      exit_code = 2;
      return;
    }
    for (const std::string& e : g.env)
      if (e.find('=') == std::string::npos || e.front() == '=') {
        std::cerr << "rasterproof gate: --env '" << e << "': expected NAME=VALUE\n";
        exit_code = 2;
        return;
      }
    if (!o->baseline.empty()) g.baseline = o->baseline;
    if (!o->flakes.empty()) g.flakes = o->flakes;
    if (!o->skips.empty()) g.skips = o->skips;
    g.program = self_path();
    if (!o->report.empty()) g.report_dir = std::filesystem::path(o->report);
    g.progress = ::isatty(2) != 0;
    g.command = "rasterproof gate --suite " + g.suite.string() + " --target " + g.target;
    for (const auto& f : g.inject) g.command += " --inject " + f;
    for (const auto& e : g.env) g.command += " --env " + e;
    if (g.profile != "target") g.command += " --profile " + g.profile;
    if (g.shard_count > 1) g.command += " --shard " + o->shard;
    if (!o->baseline.empty()) g.command += " --baseline " + o->baseline;
    if (!o->flakes.empty()) g.command += " --flakes " + o->flakes;
    if (!o->skips.empty()) g.command += " --skips " + o->skips;
    gate::install_stop_handlers();
    gate::GateRun run = gate::run_gate(g, std::cerr);
    for (const std::string& e : run.errors) std::cerr << "rasterproof gate: " << e << "\n";
    if (!run.errors.empty()) {
      exit_code = run.exit_code;
      return;
    }
    reports::print_summary(run.results, std::cout);
    int rc = run.exit_code;
    if (!o->junit.empty() && !write_file(o->junit, [&](std::ostream& out) { reports::write_junit(run.results, out); }))
      rc = rc ? rc : 3;
    if (!o->json.empty() && !write_file(o->json, [&](std::ostream& out) {
          out << reports::to_json(run.results).dump(1, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
        }))
      rc = rc ? rc : 3;
    if (!o->report.empty()) {
      gate::ReportOptions ro;
      ro.out = o->report;
      ro.render = gate::ReportRender::none;  // the workers wrote every case's folder
      ro.program = g.program;
      const int r = gate::write_report(run.results, ro, std::cerr);
      if (r) rc = rc ? rc : r;
    }
    exit_code = rc;
  });
}

void register_gate_worker(CLI::App& app, int& exit_code) {
  auto c = std::make_shared<gate::WorkerConfig>();
  CLI::App* sub = app.add_subcommand("gate-worker", "");  // hidden: started by `gate`
  sub->group("");
  sub->add_option("--target", c->target);
  sub->add_option("--inject", c->inject)->allow_extra_args(false);
  sub->add_option("--profile", c->profile);
  sub->add_option("--timeout", c->timeout_s);
  sub->callback([c, &exit_code] { exit_code = gate::worker_main(*c); });
}

}  // namespace rasterproof::cli
