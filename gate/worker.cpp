#include "gate/worker.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "fuzz/campaign_scene.hpp"
#include "gate/fd_io.hpp"
#include "gate/reduce_case.hpp"
#include "gate/run_case.hpp"
#include "oracles/profile.hpp"
#include "pipeline/faults.hpp"
#include "pipeline/render.hpp"
#include "pipeline/viewport.hpp"
#include "scene/image.hpp"
#include "scene/json.hpp"
#include "targets/target.hpp"

namespace rasterproof::gate {

namespace {

// Writes one line to `fd` in full; false when the gate has gone.
bool write_line(int fd, const nlohmann::json& j) {
  return write_all(fd, j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
}

// Builds the target and the profile the config names; on failure says why.
std::unique_ptr<targets::Target> make(const WorkerConfig& c, oracles::PrecisionProfile& profile, std::string& error) {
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
    error = "unknown profile '" + c.profile + "' (available: target, reference, spec[+binary32][+triangulated])";
    return nullptr;
  }
  return t;
}

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// {"generate": {"seed": S, "dist": D}}: the campaign's case S.
reports::CaseResult run_generated(targets::Target& target, const oracles::PrecisionProfile& profile,
                                  const std::string& name, const nlohmann::json& g,
                                  const std::filesystem::path* artifacts) {
  const auto t0 = Clock::now();
  const scene::Scene s = fuzz::campaign_scene(g.value("seed", std::uint64_t{0}), g.value("dist", ""));
  const double gen_s = since(t0);
  reports::CaseResult r = run_scene(target, profile, name, s, 5, false, artifacts);  // as a batch's cases
  r.generate_seconds = gen_s;
  return r;
}

// {"batch": [{"seed": S, "dist": D, "name": N}, ...]}: many generated cases rendered in one
// submission (Target::render_many), each judged without the reference's exact / permitted split
// (gate/run_case.hpp); their results in order.
nlohmann::json run_batch(targets::Target& target, const oracles::PrecisionProfile& profile,
                         const nlohmann::json& batch) {
  const auto t0 = Clock::now();
  std::vector<scene::Scene> scenes;
  std::vector<std::string> names;
  for (const nlohmann::json& g : batch) {
    scenes.push_back(fuzz::campaign_scene(g.value("seed", std::uint64_t{0}), g.value("dist", "")));
    names.push_back(g.value("name", ""));
  }
  const double gen_each = since(t0) / double(std::max<std::size_t>(1, scenes.size()));
  nlohmann::json out = nlohmann::json::array();
  for (reports::CaseResult& r : run_scenes(target, profile, names, scenes, false)) {
    r.generate_seconds = gen_each;
    out.push_back(reports::to_json(r));
  }
  return out;
}

// PREFIX-target.png and PREFIX-reference.png: the scene's colour image on the target and on the
// reference (a target that cannot render it writes no image).
void write_images(targets::Target& target, const scene::Scene& s, const std::filesystem::path& prefix) {
  try {
    const targets::RenderResult rr = target.render(s);
    if (rr.ok()) image::write_color(rr.fb, prefix.string() + "-target.png");
    if (rr.ok() && target.image_is_reference())
      image::write_color(rr.fb, prefix.string() + "-reference.png");
    else
      image::write_color(pipeline::render(s, pipeline::RenderOptions{}), prefix.string() + "-reference.png");
  } catch (const std::exception& e) {
    std::cerr << "gate-worker: cannot write " << prefix.string() << "-*.png: " << e.what() << "\n";
  }
}

// {"reduce": {"seed": S, "dist": D | "path": FILE, "signature": SIG, "max_tests": N,
// "max_seconds": T}}: the case reduced to a smaller scene with the same signature
// (gate/reduce_case.hpp); the reply carries the reduced scene and the reducer's figures.
nlohmann::json run_reduce(targets::Target& target, const oracles::PrecisionProfile& profile, const std::string& name,
                          const nlohmann::json& q) {
  const auto t0 = Clock::now();
  fuzz::ReduceBudget budget;
  budget.max_tests = q.value("max_tests", budget.max_tests);
  budget.max_seconds = q.value("max_seconds", budget.max_seconds);
  std::optional<rc::Shrinkable<fuzz::GeneratedScene>> tree;
  scene::Scene s;
  if (q.contains("path")) {
    scene::LoadResult lr = scene::load_scene_file(q["path"].get<std::string>());
    if (!lr.ok()) return {{"result", reports::to_json(run_case(target, profile, name, q["path"].get<std::string>()))}};
    s = std::move(*lr.scene);
  } else {
    tree = fuzz::campaign_shrinkable(q.value("seed", std::uint64_t{0}), q.value("dist", ""));
    s = tree->value().scene;
  }
  const Reduction r = reduce_case(target, profile, name, s, q.value("signature", ""), budget, tree);
  if (q.contains("images")) {
    const std::filesystem::path dir = q["images"].get<std::string>();
    write_images(target, s, dir / "scene");
    if (budget.max_tests > 0) write_images(target, r.scene, dir / "minimal");
  }
  return {{"result", reports::to_json(r.result)},
          {"reduced", nlohmann::json::parse(scene::to_json_string(r.scene))},
          {"reduce",
           {{"tests", r.stats.tests},
            {"accepted", r.stats.accepted},
            {"seconds", since(t0)},
            {"budget_exhausted", r.stats.budget_exhausted},
            {"size_before", fuzz::scene_size(s).str()},
            {"size_after", fuzz::scene_size(r.scene).str()}}}};
}

}  // namespace

std::vector<std::string> worker_arguments(const WorkerConfig& c) {
  std::vector<std::string> a = {"--target", c.target, "--profile", c.profile, "--timeout", std::to_string(c.timeout_s)};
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
  if (!write_line(result_fd, {{"hello", true}, {"target", target->name()}, {"profile", profile.name}})) return 3;
  std::string line;
  while (std::getline(std::cin, line)) {
    if (line.empty()) continue;
    const nlohmann::json req = nlohmann::json::parse(line, nullptr, false);
    if (req.is_discarded() || !req.contains("id")) {
      std::cerr << "gate-worker: malformed request: " << line << "\n";
      return 3;
    }
    nlohmann::json reply;
    const std::filesystem::path dir = req.value("artifacts", "");
    const std::filesystem::path* artifacts = dir.empty() ? nullptr : &dir;
    if (req.contains("batch"))
      reply = {{"results", run_batch(*target, profile, req["batch"])}};
    else if (req.contains("reduce"))
      reply = run_reduce(*target, profile, req.value("name", ""), req["reduce"]);
    else if (req.contains("generate"))
      reply = {{"result",
                reports::to_json(run_generated(*target, profile, req.value("name", ""), req["generate"], artifacts))}};
    else
      reply = {{"result", reports::to_json(
                              run_case(*target, profile, req.value("name", ""), req.value("path", ""), 5, artifacts))}};
    reply["id"] = req["id"];
    if (!write_line(result_fd, reply)) return 3;
  }
  return 0;
}

}  // namespace rasterproof::gate
