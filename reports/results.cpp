#include "reports/results.hpp"

namespace rasterproof::reports {

namespace {
constexpr std::array<std::string_view, kStatusCount> kStatusNames = {"Pass",  "Fail", "ExpectedFail", "UnexpectedPass",
                                                                     "Flake", "Skip", "Crash",        "Timeout"};
}  // namespace

std::string_view to_string(Status s) { return kStatusNames[static_cast<std::size_t>(s)]; }

std::optional<Status> status_from_string(std::string_view s) {
  for (std::size_t i = 0; i < kStatusCount; ++i)
    if (kStatusNames[i] == s) return static_cast<Status>(i);
  return std::nullopt;
}

bool is_regression(Status s) {
  return s == Status::fail || s == Status::unexpected_pass || s == Status::crash || s == Status::timeout;
}

std::array<std::size_t, kStatusCount> RunResults::counts() const {
  std::array<std::size_t, kStatusCount> n{};
  for (const CaseResult& c : cases) ++n[static_cast<std::size_t>(c.status)];
  return n;
}

std::size_t RunResults::regressions() const {
  std::size_t n = 0;
  for (const CaseResult& c : cases) n += is_regression(c.status) ? 1 : 0;
  return n;
}

bool RunResults::any_bad_input() const {
  for (const CaseResult& c : cases)
    if (c.bad_input) return true;
  return false;
}

namespace {
std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : ",") + x;
  return s;
}
}  // namespace

std::string signature(const CaseResult& c) {
  if (c.status == Status::fail) {
    std::string s = "reasons: " + joined(c.reasons) + " | features: " + joined(c.features);
    if (!c.explained_by.empty()) s += " | known: " + c.explained_by;
    return s;
  }
  if (c.status == Status::crash || c.status == Status::timeout)
    return "status: " + std::string(to_string(c.status)) + " | features: " + joined(c.features);
  return {};
}

void Tightness::add(const std::string& family, std::uint64_t covered, std::uint64_t tight) {
  all.covered += covered, all.tight += tight;
  Count& f = by_family[family];
  f.covered += covered, f.tight += tight;
}

namespace {
nlohmann::json count_json(const Tightness::Count& c) {
  return {{"covered_pixels", c.covered},
          {"tight_pixels", c.tight},
          {"tight_share", c.covered ? nlohmann::json(c.share()) : nlohmann::json()}};
}
}  // namespace

nlohmann::json Tightness::to_json() const {
  nlohmann::json j = count_json(all), fam = nlohmann::json::object();
  for (const auto& [name, c] : by_family) fam[name] = count_json(c);
  j["by_family"] = std::move(fam);
  return j;
}

Tightness tightness(const std::vector<CaseResult>& cases) {
  Tightness t;
  for (const CaseResult& c : cases)
    if (!c.family.empty()) t.add(c.family, c.covered, c.tight);
  return t;
}

nlohmann::json to_json(const CaseResult& c) {
  nlohmann::json j = {{"name", c.name},
                      {"path", c.path},
                      {"status", to_string(c.status)},
                      {"attempts", c.attempts},
                      {"seconds", c.seconds},
                      {"render_seconds", c.render_seconds},
                      {"judge_seconds", c.judge_seconds},
                      {"exact", c.exact},
                      {"permitted", c.permitted},
                      {"violation", c.violation},
                      {"features", c.features}};
  if (!c.reasons.empty()) j["reasons"] = c.reasons;
  if (c.generate_seconds > 0) j["generate_seconds"] = c.generate_seconds;
  if (!c.tests.empty()) j["tests"] = c.tests;
  if (!c.rule.empty()) j["rule"] = c.rule;
  if (c.expected) j["expected"] = to_string(*c.expected);
  if (!c.known_failure.empty()) j["known_failure"] = c.known_failure;
  if (!c.explained_by.empty()) j["explained_by"] = c.explained_by;
  if (!c.message.empty()) j["message"] = c.message;
  if (!c.stderr_tail.empty()) j["stderr"] = c.stderr_tail;
  if (c.bad_input) j["bad_input"] = true;
  if (!c.family.empty())
    j["envelope"] = {{"family", c.family}, {"covered_pixels", c.covered}, {"tight_pixels", c.tight}};
  nlohmann::json vs = nlohmann::json::array();
  for (const ViolationNote& v : c.violations)
    vs.push_back({{"x", v.x},
                  {"y", v.y},
                  {"reason", v.reason},
                  {"draw", v.draw},
                  {"primitive", v.primitive},
                  {"bound", v.bound}});
  j["violations"] = std::move(vs);
  return j;
}

nlohmann::json to_json(const RunResults& r) {
  nlohmann::json counts = nlohmann::json::object();
  const auto n = r.counts();
  for (std::size_t i = 0; i < kStatusCount; ++i) counts[std::string(kStatusNames[i])] = n[i];
  nlohmann::json cases = nlohmann::json::array();
  for (const CaseResult& c : r.cases) cases.push_back(to_json(c));
  return {{"rasterproof_results", 1},
          {"command", r.command},
          {"suite", r.suite},
          {"target", r.target},
          {"target_name", r.target_name},
          {"profile", r.profile},
          {"inject", r.inject},
          {"env", r.env},
          {"shard", std::to_string(r.shard_index) + "/" + std::to_string(r.shard_count)},
          {"jobs", r.jobs},
          {"wall_seconds", r.wall_seconds},
          {"counts", std::move(counts)},
          {"regressions", r.regressions()},
          {"envelope", tightness(r.cases).to_json()},
          {"warnings", r.warnings},
          {"cases", std::move(cases)}};
}

CaseResult case_from_json(const nlohmann::json& j) {
  CaseResult c;
  c.name = j.at("name").get<std::string>();
  c.path = j.value("path", "");
  const auto st = status_from_string(j.at("status").get<std::string>());
  if (!st) throw std::invalid_argument("unknown status '" + j.at("status").get<std::string>() + "'");
  c.status = *st;
  if (j.contains("expected")) c.expected = status_from_string(j["expected"].get<std::string>());
  c.tests = j.value("tests", "");
  c.rule = j.value("rule", "");
  c.known_failure = j.value("known_failure", "");
  c.explained_by = j.value("explained_by", "");
  c.message = j.value("message", "");
  c.stderr_tail = j.value("stderr", "");
  c.bad_input = j.value("bad_input", false);
  c.attempts = j.value("attempts", 0);
  c.seconds = j.value("seconds", 0.0);
  c.render_seconds = j.value("render_seconds", 0.0);
  c.judge_seconds = j.value("judge_seconds", 0.0);
  c.exact = j.value("exact", std::uint64_t{0});
  c.permitted = j.value("permitted", std::uint64_t{0});
  c.violation = j.value("violation", std::uint64_t{0});
  c.features = j.value("features", std::vector<std::string>{});
  c.reasons = j.value("reasons", std::vector<std::string>{});
  c.generate_seconds = j.value("generate_seconds", 0.0);
  if (const auto e = j.find("envelope"); e != j.end() && e->is_object()) {
    c.family = e->value("family", "");
    c.covered = e->value("covered_pixels", std::uint64_t{0});
    c.tight = e->value("tight_pixels", std::uint64_t{0});
  }
  for (const auto& v : j.value("violations", nlohmann::json::array()))
    c.violations.push_back({v.value("x", 0), v.value("y", 0), v.value("draw", -1), v.value("primitive", -1),
                            v.value("reason", ""), v.value("bound", "")});
  return c;
}

RunResults run_from_json(const nlohmann::json& j) {
  RunResults r;
  r.command = j.value("command", "");
  r.suite = j.value("suite", "");
  r.target = j.value("target", "");
  r.target_name = j.value("target_name", "");
  r.profile = j.value("profile", "");
  r.inject = j.value("inject", std::vector<std::string>{});
  r.env = j.value("env", std::vector<std::string>{});
  const std::string shard = j.value("shard", "1/1");
  const auto slash = shard.find('/');
  if (slash != std::string::npos) {
    r.shard_index = std::stoi(shard.substr(0, slash));
    r.shard_count = std::stoi(shard.substr(slash + 1));
  }
  r.jobs = j.value("jobs", 1);
  r.wall_seconds = j.value("wall_seconds", 0.0);
  r.warnings = j.value("warnings", std::vector<std::string>{});
  for (const auto& c : j.at("cases")) r.cases.push_back(case_from_json(c));
  return r;
}

}  // namespace rasterproof::reports
