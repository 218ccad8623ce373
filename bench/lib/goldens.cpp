#include "bench/lib/goldens.hpp"

#include <fstream>
#include <nlohmann/json.hpp>

namespace rasterproof::bench {

bool load_goldens(const std::string& goldens, gate::Suite& suite, std::string& why) {
  std::vector<std::string> errors;
  if (gate::load_suite(goldens, suite, errors)) return true;
  why = "the goldens at " + goldens + " do not load: " + (errors.empty() ? std::string("no scenes") : errors.front());
  return false;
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
