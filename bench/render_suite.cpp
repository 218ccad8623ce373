// The bare render of a suite: every scene of SUITE (gate/suite.hpp) rendered once on TARGET in
// this one process, one target for all (no judging, no reference render, no worker processes),
// timed from the target's creation to the last image. The baseline of the gate's cost
// (bench/gate_vs_render.sh): `render_suite SUITE TARGET [SKIP-REGEX]` prints
// "render_suite: N scenes, S s".
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "gate/expectations.hpp"
#include "gate/suite.hpp"
#include "scene/json.hpp"
#include "targets/target.hpp"

int main(int argc, char** argv) {
  using namespace rasterproof;
  if (argc < 3) {
    std::fprintf(stderr, "usage: render_suite SUITE TARGET [SKIP-REGEX]\n");
    return 2;
  }
  gate::Suite suite;
  std::vector<std::string> errors;
  std::string error;
  if (!gate::load_suite(argv[1], suite, errors)) {
    for (const auto& e : errors) std::fprintf(stderr, "render_suite: %s\n", e.c_str());
    return 2;
  }
  gate::RegexList skip;
  if (argc > 3 && *argv[3] && !skip.add(argv[3], error)) {
    std::fprintf(stderr, "render_suite: bad regular expression '%s': %s\n", argv[3], error.c_str());
    return 2;
  }
  std::vector<scene::Scene> scenes;
  for (const gate::SuiteCase& c : suite.cases) {
    if (skip.matches(c.name)) continue;
    scene::LoadResult lr = scene::load_scene_file(c.path);
    if (!lr.ok()) {
      std::fprintf(stderr, "render_suite: %s: %s\n", c.path.c_str(), lr.errors.front().str().c_str());
      return 2;
    }
    scenes.push_back(std::move(*lr.scene));
  }
  const auto t0 = std::chrono::steady_clock::now();
  auto target = targets::make_target(argv[2], pipeline::FaultSet{}, error);
  if (!target) {
    std::fprintf(stderr, "render_suite: %s\n", error.c_str());
    return 2;
  }
  std::size_t ok = 0;
  for (const scene::Scene& s : scenes) ok += target->render(s).ok() ? 1 : 0;
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("render_suite: %zu scenes (%zu rendered), %.2f s\n", scenes.size(), ok, secs);
  return 0;
}
