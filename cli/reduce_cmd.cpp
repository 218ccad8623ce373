// `rasterproof reduce SCENE --target T [--inject F]... [--profile P] [--env NAME=VALUE]...
// [--max-seconds S] [--max-tests N] [--timeout S] -o MIN.json`: reduces a scene that fails on a
// target to a smaller scene that fails the same way (the same signature: violation reasons,
// feature set, known failures; fuzz/reduce.hpp, docs/fuzzing.md "Reduction"). The scene is judged
// and reduced in a worker process (gate/pool.hpp), so a target that crashes ends the command with
// a message, not a core dump.
// Exit codes: 0 the reduced scene is written; 1 the scene does not fail (nothing to reduce);
// 2 bad usage or bad input; 3 the target crashed, timed out or cannot be made.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>

#include "cli/commands.hpp"
#include "gate/pool.hpp"
#include "gate/worker.hpp"

namespace rasterproof::cli {

namespace {

struct ReduceOpts {
  std::string scene, target = "reference", profile = "target", output;
  std::vector<std::string> inject, env;
  double max_seconds = 300, timeout_s = 60;
  std::size_t max_tests = 100000;
};

// Runs one job on a fresh one-worker pool; nullopt with a message when the worker cannot start.
std::optional<gate::Finished> run_job(const ReduceOpts& o, nlohmann::json request, double timeout_s) {
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  std::vector<std::string> argv = {ec ? std::string("rasterproof") : self.string(), "gate-worker"};
  for (std::string& a : gate::worker_arguments({o.target, o.inject, o.profile, o.timeout_s}))
    argv.push_back(std::move(a));
  gate::WorkerPool pool(argv, 1, o.timeout_s, 120, o.env);
  std::string error;
  if (!pool.start(error)) {
    std::cerr << "rasterproof reduce: target " << o.target << ": " << error << "\n";
    return std::nullopt;
  }
  pool.submit({0, std::filesystem::path(o.scene).stem().string(), o.scene, std::move(request), timeout_s});
  std::optional<gate::Finished> f = pool.next();
  if (!pool.interrupted()) pool.finish();
  pool.stop();
  return f;
}

int reduce(const ReduceOpts& o) {
  // 1. The scene's own signature.
  const std::optional<gate::Finished> first = run_job(o, nlohmann::json::object(), o.timeout_s);
  if (!first) return 3;
  const reports::CaseResult& r = first->result;
  if (r.bad_input) {
    std::cerr << "rasterproof reduce: " << o.scene << ": " << r.message << "\n";
    return 2;
  }
  const std::string sig = reports::signature(r);
  if (r.status != reports::Status::fail) {
    std::cerr << "rasterproof reduce: " << o.scene << " is " << reports::to_string(r.status) << " on " << o.target
              << (r.message.empty() ? "" : ": " + r.message)
              << (sig.empty() ? ": nothing to reduce\n" : " (only failures are reduced)\n");
    return sig.empty() ? 1 : 3;
  }
  std::cerr << "rasterproof reduce: " << o.scene << ": " << sig << "\n";
  // 2. The reduction, in a worker of its own.
  nlohmann::json q = {
      {"path", o.scene}, {"signature", sig}, {"max_tests", o.max_tests}, {"max_seconds", o.max_seconds}};
  const std::optional<gate::Finished> f = run_job(o, {{"reduce", q}}, o.max_seconds + 4 * o.timeout_s);
  if (!f) return 3;
  if (!f->reply.is_object() || !f->reply.contains("reduced")) {
    std::cerr << "rasterproof reduce: the reduction ended " << reports::to_string(f->result.status) << ": "
              << f->result.message << "\n";
    return 3;
  }
  std::ofstream(o.output) << f->reply["reduced"].dump(2) << "\n";
  const nlohmann::json& fig = f->reply["reduce"];
  std::cout << "== " << o.output << ": " << fig.value("size_before", "") << " -> " << fig.value("size_after", "")
            << " (" << fig.value("tests", 0) << " tests, " << fig.value("seconds", 0.0) << " s"
            << (fig.value("budget_exhausted", false) ? ", budget spent" : "") << ")\n"
            << "   " << reports::signature(f->result) << "\n";
  return 0;
}

}  // namespace

void register_reduce(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<ReduceOpts>();
  CLI::App* sub = app.add_subcommand("reduce", "Reduce a failing scene to a smaller one that fails the same way");
  sub->add_option("scene", o->scene, "Scene file (JSON)")->required();
  sub->add_option("--target", o->target, "Target: reference, vulkan[:NAME], gl[:DRIVER], exec:COMMAND")
      ->capture_default_str();
  sub->add_option("--inject", o->inject, "Fault of the reference target (repeatable)")->allow_extra_args(false);
  sub->add_option("--profile", o->profile,
                  "Precision profile: target, reference, or spec[+binary32][+triangulated] (docs/tolerances.md)")
      ->capture_default_str();
  sub->add_option("--env", o->env, "NAME=VALUE for the target's environment (repeatable)")->allow_extra_args(false);
  sub->add_option("--max-seconds", o->max_seconds, "Seconds the reduction may take")->capture_default_str();
  sub->add_option("--max-tests", o->max_tests, "Candidate scenes it may judge")->capture_default_str();
  sub->add_option("--timeout", o->timeout_s, "Seconds one candidate may take")
      ->check(seconds_limit())
      ->capture_default_str();
  sub->add_option("-o,--output", o->output, "Where to write the reduced scene")->required();
  sub->callback([o, &exit_code] {
    if (o->max_seconds < 0 || o->timeout_s <= 0) {
      std::cerr << "rasterproof reduce: --max-seconds >= 0 and --timeout > 0\n";
      exit_code = 2;
      return;
    }
    gate::install_stop_handlers();
    exit_code = reduce(*o);
  });
}

}  // namespace rasterproof::cli
