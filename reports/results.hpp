// The results model: what a run of scenes on a target found, one CaseResult a scene, in the
// statuses of deqp-runner (Pass, Fail, ExpectedFail, UnexpectedPass, Flake, Skip, Crash,
// Timeout; docs/gate.md). One model feeds every output: the text summary (reports/summary.cpp),
// JSON (here: to_json / from_json, so a saved run can be read back) and JUnit (reports/junit.cpp).
// Tightness sums the envelope's tightness over cases, per feature family.
//
// Depends on nothing but the JSON library: the gate (gate/) and later producers fill it in.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace rasterproof::reports {

enum class Status : unsigned char { pass, fail, expected_fail, unexpected_pass, flake, skip, crash, timeout, count_ };
inline constexpr std::size_t kStatusCount = static_cast<std::size_t>(Status::count_);

std::string_view to_string(Status s);                          // "Pass", "ExpectedFail", ...
std::optional<Status> status_from_string(std::string_view s);  // the same spellings
// A status that fails the run: a new failure, crash or timeout, or a pass the baseline does
// not expect (the baseline is then out of date).
bool is_regression(Status s);

// One violating pixel, as the judge explained it.
struct ViolationNote {
  int x = 0, y = 0, draw = -1, primitive = -1;
  std::string reason, bound;
};

struct CaseResult {
  std::string name;         // suite-relative name, e.g. "demos/pipeline-zbuffer"
  std::string path;         // the scene file
  std::string tests, rule;  // the manifest's statement (empty when the folder has none)
  Status status = Status::pass;
  std::optional<Status> expected;  // the baseline's status for this scene
  std::string known_failure;       // the baseline entry's known-failure ID
  std::string explained_by;        // the known failures whose matchers explain its violations
  std::string message;             // skip reason, crash or timeout detail, bad input
  std::string stderr_tail;         // the last lines the worker wrote to stderr (crashes)
  bool bad_input = false;          // the scene itself is malformed
  int attempts = 0;                // renders tried (reruns of unexpected failures included)
  double seconds = 0;              // first attempt: render + judge, in the worker
  double render_seconds = 0, judge_seconds = 0, generate_seconds = 0;
  std::uint64_t exact = 0, permitted = 0, violation = 0;
  std::vector<ViolationNote> violations;  // the first few, in scan order
  std::vector<std::string> reasons;       // every reason among all the violations
  std::vector<std::string> features;
  // The envelope's tightness (oracles/judge.hpp, docs/oracles.md "Envelope width"): the scene's
  // family ("unlit", "lit", "textured"; empty: not judged), its covered pixels and the tight ones.
  std::string family;
  std::uint64_t covered = 0, tight = 0;
};

// Covered and tight pixels summed over cases, in all and per family (the cases' `family`).
struct Tightness {
  struct Count {
    std::uint64_t covered = 0, tight = 0;
    double share() const { return covered ? double(tight) / double(covered) : 0.0; }  // 0: none covered
  };
  Count all;
  std::map<std::string, Count> by_family;
  void add(const std::string& family, std::uint64_t covered, std::uint64_t tight);
  // {"covered_pixels", "tight_pixels", "tight_share" (null: none covered), "by_family": {F: the same}}
  nlohmann::json to_json() const;
};
// The judged cases' tightness.
Tightness tightness(const std::vector<CaseResult>& cases);

struct RunResults {
  std::string command;  // the command line that produced the run
  std::string suite, target, target_name, profile;
  std::vector<std::string> inject;
  std::vector<std::string> env;  // NAME=VALUE settings the target ran with
  int shard_index = 1, shard_count = 1, jobs = 1;
  double wall_seconds = 0;
  std::vector<CaseResult> cases;  // in the suite's order (by name)
  std::vector<std::string> warnings;

  std::array<std::size_t, kStatusCount> counts() const;
  std::size_t regressions() const;
  bool any_bad_input() const;
};

// The signature of a case that did not pass (fuzzing campaigns deduplicate by it, docs/fuzzing.md
// "Signatures"): a Fail's "reasons: a,b | features: x,y" plus " | known: ID" when a known failure
// explains it; a Crash's or Timeout's "status: Crash | features: x,y". Empty for any other status.
std::string signature(const CaseResult& c);

nlohmann::json to_json(const CaseResult& c);
nlohmann::json to_json(const RunResults& r);
CaseResult case_from_json(const nlohmann::json& j);
// Reads a run written by to_json; throws nlohmann::json::exception on a malformed document.
RunResults run_from_json(const nlohmann::json& j);

}  // namespace rasterproof::reports
