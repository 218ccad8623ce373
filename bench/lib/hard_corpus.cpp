#include "bench/lib/hard_corpus.hpp"

#include <fstream>
#include <nlohmann/json.hpp>

namespace rasterproof::bench {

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
