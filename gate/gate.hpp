// `rasterproof gate`: a suite of scenes judged on a target and compared with what the target is
// expected to do (docs/gate.md).
//
// The steps, in order: load the suite (gate/suite.hpp) and the expectation files
// (gate/expectations.hpp); keep this shard's scenes; give Skip to those the skips list names;
// judge the rest in worker processes (gate/pool.hpp); give each scene its status from its raw
// outcome and the baseline (classify()); rerun an unexpected failure up to `retries` times,
// a pass on a rerun making it a Flake; and say what regressed.
//
// Two ways to judge: run_gate(options, out) builds the target `options.target` names in worker
// processes (gate/pool.hpp), so a target that crashes or hangs costs one scene its status;
// run_gate(options, target, out) judges on a target the caller made, in the calling process, one
// scene at a time (a rasterizer that links the toolkit gates itself this way, docs/in-process.md).
// Both share every other step: the suite, the expectations, the shard, the statuses and reruns.
#pragma once

#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "gate/expectations.hpp"
#include "reports/results.hpp"

namespace rasterproof::targets {
class Target;
}

namespace rasterproof::gate {

struct GateOptions {
  std::filesystem::path suite;
  std::string target = "reference", profile = "target";
  std::vector<std::string> inject;
  std::optional<std::filesystem::path> baseline, flakes, skips;
  int shard_index = 1, shard_count = 1;
  int jobs = 1;
  double timeout_s = 60;         // per scene
  int retries = 2;               // reruns of an unexpected failure
  std::vector<std::string> env;  // NAME=VALUE for the target (the workers' environment)
  bool progress = false;         // a progress line on `progress_out` (a terminal)
  std::string command;           // the command line, recorded in the results
  std::string program;           // this program's path: workers run `program gate-worker ...`
  // With a report: each scene's worker writes its report folder, REPORT/cases/SLUG
  // (reports/case_artifacts.hpp, reports::case_slug).
  std::optional<std::filesystem::path> report_dir;
};

struct GateRun {
  reports::RunResults results;
  std::vector<std::string> errors;  // bad usage or input found before any scene ran
  bool interrupted = false;
  // 0 nothing regressed, 1 regressions, 2 bad usage or input, 3 harness error (also: a worker
  // that did not end cleanly, e.g. a sanitizer's report at its exit), 130 interrupted.
  int exit_code = 0;
};

GateRun run_gate(const GateOptions& options, std::ostream& progress_out);

// The same run on `target`, in this process: each scene is loaded, rendered on `target`, judged
// (gate/run_case.hpp) and given its status here, one after another. `options.profile` is
// "target" (target.profile()), "spec" or "reference". The results name target.name() as the
// target. Used from the options: suite, profile, baseline, flakes, skips, shard, retries,
// progress, command and report_dir (each case's folder; the caller writes the report itself,
// gate/report.hpp). Not used: target, inject, jobs, env, program, and timeout_s: nothing here
// can stop a render that does not return, and a target that crashes ends the caller. A render
// that throws is a Crash with the exception's message (Target::render should not throw).
// After install_stop_handlers() (gate/pool.hpp), SIGINT or SIGTERM ends the run after the scene
// being judged (exit code 130).
GateRun run_gate(const GateOptions& options, targets::Target& target, std::ostream& progress_out);

// The status of a scene from its first outcome (Pass, Fail, Skip, Crash or Timeout), its
// baseline entry and whether the flakes list names it; nullopt when it is an unexpected failure
// that a rerun must decide.
std::optional<reports::Status> classify(reports::Status outcome, const BaselineEntry* expected, bool listed_flaky);

}  // namespace rasterproof::gate
