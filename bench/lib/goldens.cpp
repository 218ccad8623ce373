#include "bench/lib/goldens.hpp"

#include "gate/suite.hpp"
#include "scene/json.hpp"

#include <fstream>
#include <nlohmann/json.hpp>

namespace rasterproof::bench {

bool golden_scenes(const std::string& dir, std::vector<GoldenScene>& out, std::string& why) {
  gate::Suite suite;
  std::vector<std::string> errors;
  if (!gate::load_suite(dir, suite, errors)) {
    why = "the goldens at " + dir + " do not load: " + (errors.empty() ? std::string("no scenes") : errors.front());
    return false;
  }
  for (const auto& c : suite.cases) {
    scene::LoadResult r = scene::load_scene_file(c.path);
    if (r.ok() && r.scene->framebuffer.samples == 1)
      out.push_back({c.name, c.path.stem().string(), std::move(*r.scene)});
  }
  return true;
}

std::map<std::string, std::string> hard_families(const std::string& goldens) {
  std::map<std::string, std::string> out;
  std::ifstream f(goldens + "/hard/manifest.json");
  if (!f) return out;
  const nlohmann::json m = nlohmann::json::parse(f, nullptr, false);
  if (!m.is_object() || !m.contains("scenes") || !m["scenes"].is_object()) return out;
  for (const auto& [name, entry] : m["scenes"].items())
    if (entry.is_object() && entry.contains("family") && entry["family"].is_string())
      out[name] = entry["family"].get<std::string>();
  return out;
}

}  // namespace rasterproof::bench
