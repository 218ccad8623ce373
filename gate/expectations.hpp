// What a target is expected to do on a suite (docs/gate.md): a baseline of expected failures in
// deqp-runner's `name,Status` form, and regex lists of known flakes and of scenes to skip.
//
// Baseline: one `name,Status` a line (Status: Fail, Crash or Timeout); blank lines and lines
// starting with '#' are ignored, except that a comment `# known failure: ID` names the
// known-failure ID (docs/known-failures.md) of every entry after it up to the next such comment
// or blank line. Regex files: one ECMAScript regular expression a line, matched against the
// whole scene name; blank lines and '#' comments ignored.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <regex>
#include <string>
#include <vector>

#include "reports/results.hpp"

namespace rasterproof::gate {

struct BaselineEntry {
  reports::Status status = reports::Status::fail;
  std::string known_failure;  // the ID, or empty
  int line = 0;
};

struct Baseline {
  std::map<std::string, BaselineEntry> entries;
  const BaselineEntry* find(const std::string& name) const;
};

struct RegexList {
  std::vector<std::pair<std::string, std::regex>> patterns;
  bool matches(const std::string& name) const;
  // Adds one pattern; false with the reason when it is not a valid regular expression.
  bool add(const std::string& pattern, std::string& error);
};

// Each returns false with "FILE:LINE: what" messages in `errors` on a malformed file.
bool read_baseline(const std::filesystem::path& file, Baseline& out, std::vector<std::string>& errors);
bool read_regex_list(const std::filesystem::path& file, RegexList& out, std::vector<std::string>& errors);

}  // namespace rasterproof::gate
