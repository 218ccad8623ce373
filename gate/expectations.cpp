#include "gate/expectations.hpp"

#include <fstream>

namespace rasterproof::gate {

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

bool open_file(const std::filesystem::path& file, std::ifstream& in, std::vector<std::string>& errors) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    errors.push_back(file.string() + ": not a readable file");
    return false;
  }
  in.open(file);
  if (!in) errors.push_back(file.string() + ": cannot be opened");
  return bool(in);
}

}  // namespace

const BaselineEntry* Baseline::find(const std::string& name) const {
  const auto it = entries.find(name);
  return it == entries.end() ? nullptr : &it->second;
}

bool RegexList::matches(const std::string& name) const {
  for (const auto& [text, re] : patterns)
    if (std::regex_match(name, re)) return true;
  return false;
}

bool RegexList::add(const std::string& pattern, std::string& error) {
  try {
    patterns.emplace_back(pattern, std::regex(pattern, std::regex::ECMAScript));
    return true;
  } catch (const std::regex_error& e) {
    error = e.what();
    return false;
  }
}

bool read_baseline(const std::filesystem::path& file, Baseline& out, std::vector<std::string>& errors) {
  std::ifstream in;
  if (!open_file(file, in, errors)) return false;
  const std::size_t before = errors.size();
  const std::string kId = "# known failure:";
  std::string line, id;
  for (int n = 1; std::getline(in, line); ++n) {
    const std::string t = trim(line);
    const std::string where = file.string() + ":" + std::to_string(n) + ": ";
    if (t.empty()) {
      id.clear();
      continue;
    }
    if (t.rfind(kId, 0) == 0) {
      id = trim(t.substr(kId.size()));
      continue;
    }
    if (t[0] == '#') continue;
    const auto comma = t.rfind(',');
    if (comma == std::string::npos || comma == 0) {
      errors.push_back(where + "expected `name,Status`, got '" + t + "'");
      continue;
    }
    const std::string name = trim(t.substr(0, comma)), st = trim(t.substr(comma + 1));
    const auto status = reports::status_from_string(st);
    if (!status || !(*status == reports::Status::fail || *status == reports::Status::crash ||
                     *status == reports::Status::timeout)) {
      errors.push_back(where + "status '" + st + "': a baseline expects Fail, Crash or Timeout");
      continue;
    }
    if (out.entries.count(name)) {
      errors.push_back(where + "'" + name + "' is listed twice (first on line " +
                       std::to_string(out.entries[name].line) + ")");
      continue;
    }
    out.entries[name] = {*status, id, n};
  }
  return errors.size() == before;
}

bool read_regex_list(const std::filesystem::path& file, RegexList& out, std::vector<std::string>& errors) {
  std::ifstream in;
  if (!open_file(file, in, errors)) return false;
  const std::size_t before = errors.size();
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    std::string why;
    if (!out.add(t, why))
      errors.push_back(file.string() + ":" + std::to_string(n) + ": bad regular expression '" + t + "': " + why);
  }
  return errors.size() == before;
}

}  // namespace rasterproof::gate
