#include "gate/worker.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <iostream>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "gate/fd_io.hpp"
#include "fuzz/campaign_scene.hpp"
#include "gate/run_case.hpp"
#include "oracles/profile.hpp"
#include "pipeline/faults.hpp"
#include "pipeline/viewport.hpp"
#include "targets/target.hpp"

namespace rasterproof::gate {

namespace {

// Writes one line to `fd` in full; false when the gate has gone.
bool write_line(int fd, const nlohmann::json& j) { return write_all(fd, j.dump() + "\n"); }

// Builds the target and the profile the config names; on failure says why.
std::unique_ptr<targets::Target> make(const WorkerConfig& c, oracles::PrecisionProfile& profile,
                                      std::string& error) {
  targets::TargetOptions opt;
  for (const std::string& name : c.inject) {
    const auto f = pipeline::fault_from_name(name);
    if (!f) {
      error = "unknown fault '" + name + "' (`rasterproof faults` lists them)";
      return nullptr;
    }
    opt.inject.add(*f);
  }
  opt.exec_timeout_s = c.timeout_s;
  std::unique_ptr<targets::Target> t = targets::make_target(c.target, opt, error);
  if (!t) return nullptr;
  if (c.profile == "target") {
    profile = t->profile();
  } else if (!oracles::profile_by_name(c.profile, pipeline::kDefaultSubpixelBits, profile)) {
    error = "unknown profile '" + c.profile + "' (available: target, spec, reference)";
    return nullptr;
  }
  return t;
}

}  // namespace

std::vector<std::string> worker_arguments(const WorkerConfig& c) {
  std::vector<std::string> a = {"--target", c.target, "--profile", c.profile, "--timeout",
                                std::to_string(c.timeout_s)};
  for (const std::string& f : c.inject) {
    a.push_back("--inject");
    a.push_back(f);
  }
  return a;
}

int worker_main(const WorkerConfig& config, int result_fd) {
  // The result pipe is not for the programs a target starts (an exec adapter, a driver's
  // helper): one that outlives this process must not hold it open.
  ::fcntl(result_fd, F_SETFD, FD_CLOEXEC);
  oracles::PrecisionProfile profile;
  std::string error;
  std::unique_ptr<targets::Target> target = make(config, profile, error);
  if (!target) {
    write_line(result_fd, {{"hello", false}, {"error", error}});
    return 2;
  }
  if (!write_line(result_fd, {{"hello", true}, {"target", target->name()}, {"profile", profile.name}}))
    return 3;
  std::string line;
  while (std::getline(std::cin, line)) {
    if (line.empty()) continue;
    const nlohmann::json req = nlohmann::json::parse(line, nullptr, false);
    if (req.is_discarded() || !req.contains("id")) {
      std::cerr << "gate-worker: malformed request: " << line << "\n";
      return 3;
    }
    reports::CaseResult r;
    if (req.contains("generate")) {
      const auto t0 = std::chrono::steady_clock::now();
      const nlohmann::json& g = req["generate"];
      const scene::Scene s = fuzz::campaign_scene(g.value("seed", std::uint64_t{0}), g.value("dist", ""));
      const double gen_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      r = run_scene(*target, profile, req.value("name", ""), s);
      r.generate_seconds = gen_s;
    } else {
      r = run_case(*target, profile, req.value("name", ""), req.value("path", ""));
    }
    if (!write_line(result_fd, {{"id", req["id"]}, {"result", reports::to_json(r)}})) return 3;
  }
  return 0;
}

}  // namespace rasterproof::gate
