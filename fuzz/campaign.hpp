// `rasterproof fuzz`: a fuzzing campaign (docs/fuzzing.md). Generated cases (case k has seed
// SEED + k; fuzz/campaign_scene.hpp) are rendered on the target and judged in the gate's worker
// processes, a batch of cases a request (gate/pool.hpp: a crash or hang costs one case its
// status; a batch that crashes is sent again case by case); each outcome is appended to
// OUT/cases.jsonl as one JSON line, so a campaign killed at any point resumes (--resume) losing
// at most the batches in flight. A failing case gets a signature: its violation reasons, its
// feature set and the known failures that explain it (a Crash: its status and features, or the
// known failure of the target's environment that explains it). A case explained by a known
// failure is counted under its ID; the first case of every other signature is saved in
// OUT/failures/DIGEST/ (scene.json, result.json, signature.txt) and, for a Fail, reduced in a
// worker (fuzz/reduce.hpp: minimal.json, minimal-result.json, reduction.json, the images).
// OUT/results.json sums the campaign: statuses, known failures, signatures with their
// reductions, the coverage of features, state values and pairs of them
// (fuzz/generators/state_space.hpp), cases per second, the time split.
//
// Does not implement (docs/fuzzing.md, "Not yet"): reduction of Crash and Timeout cases.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace rasterproof::fuzz {

struct CampaignOptions {
  std::string target = "reference", profile = "target", dist = "sound";
  std::vector<std::string> inject, env;
  std::uint64_t seed = 1;
  std::optional<std::uint64_t> cases;     // stop after this many cases (of this shard)
  std::optional<double> duration_s;       // or after this long
  std::optional<std::size_t> stop_after;  // or once this many new signatures are found
  int jobs = 1, shard_index = 1, shard_count = 1;
  int batch = 8;               // cases a worker renders in one submission
  bool reduce = true;          // reduce the first case of each new signature
  double reduce_seconds = 60;  // time a reduction may take
  bool resume = false, progress = false;
  double timeout_s = 60;
  std::filesystem::path out;
  std::string program;  // this program: workers run `program gate-worker ...`
  std::string command;  // the command line, recorded
};

// Runs the campaign; returns the exit code: 0 no unexplained failure, 1 new failures (a
// signature no known failure explains, or a Crash or Timeout), 2 bad usage or input, 3 harness
// error, 130 interrupted (what was judged is kept).
int run_campaign(const CampaignOptions& o, std::ostream& progress, std::ostream& out);

// `rasterproof merge DIR... --out DIR`: the shards (or any campaigns of one seed, distribution
// and target) as one campaign: their cases (each case once, by number), the folders of their
// new signatures, and results.json recomputed. Returns 0, or 2 with a message when the inputs
// are not of one campaign or cannot be read.
int merge_campaigns(const std::vector<std::filesystem::path>& in, const std::filesystem::path& out, std::ostream& msg);

}  // namespace rasterproof::fuzz
