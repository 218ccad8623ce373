// A suite: the scenes under one folder, each with a name and, where its folder has a
// manifest.json, the statement of what it tests and the rule it rests on (docs/gate.md).
//
// A folder with a manifest lists every scene of the folder: a scene file without an entry, or
// an entry without a file, is an error. A folder without one contributes every *.json in it
// (a user's own scenes need no manifest). The name of a scene is its path relative to the
// suite root without ".json" ("demos/pipeline-zbuffer"); cases are sorted by name, so shards and
// reports are deterministic.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace rasterproof::gate {

struct SuiteCase {
  std::string name;
  std::filesystem::path path;
  std::string tests, rule;  // from the manifest, empty without one
};

struct Suite {
  std::filesystem::path root;
  std::vector<SuiteCase> cases;     // sorted by name
  std::vector<std::string> groups;  // the folders with a manifest, with their "about" line
};

// Loads the suite under `root`; returns false with one message a problem in `errors`.
bool load_suite(const std::filesystem::path& root, Suite& suite, std::vector<std::string>& errors);

// Cases of shard `index` (1-based) of `count`: the k-th case by name goes to shard
// (k mod count) + 1.
std::vector<SuiteCase> shard(const std::vector<SuiteCase>& cases, int index, int count);

}  // namespace rasterproof::gate
