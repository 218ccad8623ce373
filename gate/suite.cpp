#include "gate/suite.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

namespace rasterproof::gate {

namespace fs = std::filesystem;

namespace {

std::string case_name(const fs::path& root, const fs::path& file) {
  fs::path rel = fs::relative(file, root);
  rel.replace_extension();
  return rel.generic_string();
}

// The scene files directly in `dir` (not its subfolders), manifest.json excluded.
std::vector<fs::path> scene_files(const fs::path& dir) {
  std::vector<fs::path> v;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ".json" && e.path().filename() != "manifest.json")
      v.push_back(e.path());
  std::sort(v.begin(), v.end());
  return v;
}

// Reads `dir`/manifest.json into `entries` (stem -> tests, rule); false with errors if malformed.
bool read_manifest(const fs::path& dir, std::map<std::string, std::pair<std::string, std::string>>& entries,
                   std::string& about, std::vector<std::string>& errors) {
  const fs::path file = dir / "manifest.json";
  std::ifstream in(file);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    errors.push_back(file.string() + ": not valid JSON: " + e.what());
    return false;
  }
  if (!j.is_object() || !j.contains("scenes") || !j["scenes"].is_object()) {
    errors.push_back(file.string() + ": expected an object with \"scenes\": {stem: {tests, rule}}");
    return false;
  }
  about = j.value("about", "");
  bool ok = true;
  for (const auto& [stem, e] : j["scenes"].items()) {
    if (!e.is_object() || !e.contains("tests") || !e["tests"].is_string() || e["tests"].get<std::string>().empty()) {
      errors.push_back(file.string() + ": /scenes/" + stem + ": needs a non-empty \"tests\" string");
      ok = false;
      continue;
    }
    entries[stem] = {e["tests"].get<std::string>(), e.value("rule", "")};
  }
  return ok;
}

// Adds the cases of one folder.
void add_folder(const fs::path& root, const fs::path& dir, Suite& suite, std::vector<std::string>& errors) {
  const std::vector<fs::path> files = scene_files(dir);
  if (!fs::exists(dir / "manifest.json")) {
    for (const fs::path& f : files) suite.cases.push_back({case_name(root, f), f, "", ""});
    return;
  }
  std::map<std::string, std::pair<std::string, std::string>> entries;
  std::string about;
  if (!read_manifest(dir, entries, about, errors)) return;
  suite.groups.push_back(fs::relative(dir, root).generic_string() + ": " + about);
  std::set<std::string> seen;
  for (const fs::path& f : files) {
    const std::string stem = f.stem().string();
    const auto it = entries.find(stem);
    if (it == entries.end()) {
      errors.push_back(f.string() + ": not in " + (dir / "manifest.json").string() +
                       " (every scene of a folder with a manifest needs an entry)");
      continue;
    }
    seen.insert(stem);
    suite.cases.push_back({case_name(root, f), f, it->second.first, it->second.second});
  }
  for (const auto& [stem, e] : entries)
    if (!seen.count(stem))
      errors.push_back((dir / "manifest.json").string() + ": /scenes/" + stem + ": no file " +
                       (dir / (stem + ".json")).string());
}

}  // namespace

bool load_suite(const fs::path& root, Suite& suite, std::vector<std::string>& errors) {
  suite = Suite{};
  suite.root = root;
  std::error_code ec;
  if (!fs::is_directory(root, ec)) {
    errors.push_back(root.string() + ": not a folder");
    return false;
  }
  const std::size_t errors_before = errors.size();
  std::vector<fs::path> dirs = {root};
  for (auto it = fs::recursive_directory_iterator(root, fs::directory_options::skip_permission_denied, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
    if (it->is_directory()) dirs.push_back(it->path());
  if (ec) errors.push_back(root.string() + ": " + ec.message());
  std::sort(dirs.begin(), dirs.end());
  for (const fs::path& d : dirs) add_folder(root, d, suite, errors);
  std::sort(suite.cases.begin(), suite.cases.end(),
            [](const SuiteCase& a, const SuiteCase& b) { return a.name < b.name; });
  if (suite.cases.empty() && errors.size() == errors_before)
    errors.push_back(root.string() + ": no scene files (*.json) found");
  return errors.size() == errors_before;
}

std::vector<SuiteCase> shard(const std::vector<SuiteCase>& cases, int index, int count) {
  std::vector<SuiteCase> out;
  for (std::size_t k = 0; k < cases.size(); ++k)
    if (int(k % std::size_t(count)) + 1 == index) out.push_back(cases[k]);
  return out;
}

}  // namespace rasterproof::gate
