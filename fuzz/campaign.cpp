#include "fuzz/campaign.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "fuzz/campaign_scene.hpp"
#include "fuzz/generators/state_space.hpp"
#include "fuzz/known_failures.hpp"
#include "gate/fd_io.hpp"
#include "gate/pool.hpp"
#include "gate/worker.hpp"
#include "scene/features.hpp"
#include "scene/fnv.hpp"
#include "scene/json.hpp"

namespace rasterproof::fuzz {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;
using reports::Status;

// The campaign's record of one case: the line appended to cases.jsonl.
nlohmann::json case_line(std::uint64_t k, std::uint64_t seed, const std::string& dist, const reports::CaseResult& r) {
  nlohmann::json j = {{"case", k},
                      {"seed", seed},
                      {"dist", dist},
                      {"status", reports::to_string(r.status)},
                      {"seconds", r.seconds},
                      {"generate_seconds", r.generate_seconds},
                      {"render_seconds", r.render_seconds},
                      {"judge_seconds", r.judge_seconds}};
  if (r.status == Status::fail || r.status == Status::crash || r.status == Status::timeout) {
    j["signature"] = reports::signature(r);
    if (!r.explained_by.empty()) j["explained_by"] = r.explained_by;
    j["violation"] = r.violation;
    if (!r.violations.empty()) j["first_violation"] = reports::to_json(r)["violations"][0];
  }
  if (!r.message.empty()) j["message"] = r.message;
  if (!r.family.empty())
    j["envelope"] = {{"family", r.family}, {"covered_pixels", r.covered}, {"tight_pixels", r.tight}};
  return j;
}

// What the campaign's cases have exercised (docs/fuzzing.md, "Coverage of the state space"):
// features, state values and feasible pairs of values (fuzz/generators/state_space.hpp), from
// each case's scene.
struct Coverage {
  std::map<std::string, std::size_t> features;
  std::vector<std::vector<std::size_t>> values = [] {
    std::vector<std::vector<std::size_t>> v;
    for (const StateVariable& x : state_variables()) v.emplace_back(x.values.size(), 0);
    return v;
  }();
  std::vector<char> pairs = std::vector<char>(feasible_pairs().size(), 0);
  std::size_t pairs_covered = 0;

  void add(const scene::Scene& s) {
    for (scene::Feature f : scene::features(s).list()) ++features[std::string(scene::to_string(f))];
    for (const DrawState& d : draw_states(s)) {
      for (std::size_t x = 0; x < d.size(); ++x)
        for (std::size_t v = 0; v < values[x].size(); ++v) values[x][v] += d[x] >> v & 1u;
      for_each_pair(d, [&](std::size_t i) { pairs_covered += !pairs[i], pairs[i] = 1; });
    }
  }
  nlohmann::json to_json() const {
    std::size_t values_total = 0, values_seen = 0;
    nlohmann::json vals = nlohmann::json::object(), missing = nlohmann::json::array();
    for (std::size_t x = 0; x < values.size(); ++x) {
      const StateVariable& var = state_variables()[x];
      for (std::size_t v = 0; v < values[x].size(); ++v) {
        ++values_total, values_seen += values[x][v] > 0;
        vals[std::string(var.name) + "=" + std::string(var.values[v])] = values[x][v];
      }
    }
    for (std::size_t i = 0; i < pairs.size() && missing.size() < 50; ++i)
      if (!pairs[i]) missing.push_back(feasible_pairs()[i].str());
    return {{"features", features},
            {"values", {{"covered", values_seen}, {"total", values_total}, {"cases", vals}}},
            {"pairs", {{"covered", pairs_covered}, {"total", pairs.size()}, {"missing_first_50", missing}}}};
  }
};

// What the campaign has done so far (this run and any it resumes).
struct Tally {
  Coverage coverage;
  std::set<std::uint64_t> done;
  std::map<std::string, std::size_t> statuses, known;
  struct Sig {
    std::size_t count = 0;
    std::uint64_t first_case = 0, first_seed = 0;
    std::string dir, dist;
  };
  std::map<std::string, Sig> signatures;  // unexplained failures, crashes and timeouts
  double generate = 0, render = 0, judge = 0;
  reports::Tightness tightness;  // the judged cases' envelope tightness, per family
  // Adds a case; true when it is now the first (lowest-numbered) case of a new signature, so
  // the signature's saved folder does not depend on the order cases finished in.
  bool add(const nlohmann::json& j) {
    done.insert(j.value("case", std::uint64_t{0}));
    if (const auto d = distribution_by_name(j.value("dist", ""))) {
      try {
        coverage.add(campaign_scene(j.value("seed", std::uint64_t{0}), distribution_name(*d)));
      } catch (const std::exception&) {}
    }
    ++statuses[j.value("status", "?")];
    generate += j.value("generate_seconds", 0.0);
    render += j.value("render_seconds", 0.0);
    judge += j.value("judge_seconds", 0.0);
    if (const auto e = j.find("envelope"); e != j.end() && e->is_object())
      tightness.add(e->value("family", ""), e->value("covered_pixels", std::uint64_t{0}),
                    e->value("tight_pixels", std::uint64_t{0}));
    if (j.contains("explained_by")) {
      ++known[j["explained_by"].get<std::string>()];
      return false;
    }
    if (!j.contains("signature")) return false;
    Sig& s = signatures[j["signature"].get<std::string>()];
    const std::uint64_t k = j.value("case", std::uint64_t{0});
    if (s.count++ > 0 && k >= s.first_case) return false;
    s.first_case = k;
    s.first_seed = j.value("seed", std::uint64_t{0});
    s.dist = j.value("dist", "");
    s.dir = "failures/" + hex_digest(j["signature"].get<std::string>());
    return true;
  }
};

// Reads the cases a previous run appended; a torn last line (kill -9 mid-write) is dropped.
void resume_from(const fs::path& file, Tally& t) {
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (!j.is_discarded() && j.contains("case")) t.add(j);
  }
}

// Saves the first case of a new signature: its scene, its result line and the signature.
void save_failure(const fs::path& out, const Tally::Sig& s, const std::string& signature, const nlohmann::json& line) {
  const fs::path dir = out / s.dir;
  fs::create_directories(dir);
  scene::save_scene_file(campaign_scene(s.first_seed, s.dist), dir / "scene.json");
  std::ofstream(dir / "result.json") << line.dump(1, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  std::ofstream(dir / "signature.txt") << signature << "\n";
}

// A signature folder's reduction.json (written when its reduction ended), or null.
nlohmann::json reduction_of(const fs::path& dir) {
  std::ifstream in(dir / "reduction.json");
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  return j.is_discarded() ? nlohmann::json() : j;
}

nlohmann::json results_json(const CampaignOptions& o, const Tally& t, double wall_s, std::size_t run_cases) {
  nlohmann::json sigs = nlohmann::json::array();
  double reduce_s = 0;
  for (const auto& [sig, s] : t.signatures) {
    nlohmann::json e = {{"signature", sig},     {"count", s.count}, {"first_case", s.first_case},
                        {"seed", s.first_seed}, {"dist", s.dist},   {"dir", s.dir}};
    if (nlohmann::json r = reduction_of(o.out / s.dir); !r.is_null()) {
      reduce_s += r.value("seconds", 0.0);
      e["reduction"] = std::move(r);
    }
    sigs.push_back(std::move(e));
  }
  return {{"rasterproof_campaign", 1},
          {"command", o.command},
          {"target", o.target},
          {"profile", o.profile},
          {"inject", o.inject},
          {"env", o.env},
          {"dist", o.dist},
          {"seed", o.seed},
          {"shard", std::to_string(o.shard_index) + "/" + std::to_string(o.shard_count)},
          {"cases", t.done.size()},
          {"statuses", t.statuses},
          {"known_failures", t.known},
          {"failures", sigs},
          {"this_run",
           {{"cases", run_cases},
            {"wall_seconds", wall_s},
            {"cases_per_second", wall_s > 0 ? double(run_cases) / wall_s : 0.0}}},
          {"coverage", t.coverage.to_json()},
          {"envelope", t.tightness.to_json()},
          {"seconds", {{"generate", t.generate}, {"render", t.render}, {"judge", t.judge}, {"reduce", reduce_s}}}};
}

void print_progress(std::ostream& out, const Tally& t, std::size_t run_cases, double elapsed, double left,
                    std::size_t reducing) {
  char line[220];
  std::snprintf(
      line, sizeof line, "\r[%zu cases] %.1f/s, pairs %.1f%%, %zu new signature(s), %zu known, %.0f s%s%s",
      t.done.size(), elapsed > 0 ? double(run_cases) / elapsed : 0.0,
      100.0 * double(t.coverage.pairs_covered) / double(std::max<std::size_t>(1, t.coverage.pairs.size())),
      t.signatures.size(),
      [&] {
        std::size_t n = 0;
        for (const auto& [id, c] : t.known) n += c;
        return n;
      }(),
      elapsed, left >= 0 ? (", " + std::to_string(int(std::max(0.0, left))) + " s left").c_str() : "",
      reducing ? (", reducing " + std::to_string(reducing)).c_str() : "");
  out << line << std::flush;
}

// The campaign a folder holds, from its results.json: the keys that must agree to merge.
nlohmann::json campaign_identity(const fs::path& dir) {
  std::ifstream in(dir / "results.json");
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return nullptr;
  return {{"target", j.value("target", "")},
          {"profile", j.value("profile", "")},
          {"dist", j.value("dist", "")},
          {"seed", j.value("seed", std::uint64_t{0})},
          {"inject", j.value("inject", nlohmann::json::array())},
          {"env", j.value("env", nlohmann::json::array())}};
}

// The reduction of a signature folder (its minimal scene, result, figures and images) from the
// first of the merged folders that has one.
void copy_reduction(const std::vector<fs::path>& in, const fs::path& out, const std::string& dir) {
  for (const fs::path& from : in) {
    if (!fs::exists(from / dir / "reduction.json")) continue;
    for (const auto& e : fs::directory_iterator(from / dir)) {
      const std::string n = e.path().filename().string();
      if (n != "scene.json" && n != "result.json" && n != "signature.txt")
        fs::copy_file(e.path(), out / dir / n, fs::copy_options::overwrite_existing);
    }
    return;
  }
}

}  // namespace

int merge_campaigns(const std::vector<fs::path>& in, const fs::path& out, std::ostream& msg) {
  nlohmann::json identity;
  std::map<std::uint64_t, nlohmann::json> cases;
  for (const fs::path& dir : in) {
    const nlohmann::json id = campaign_identity(dir);
    if (id.is_null()) {
      msg << "rasterproof merge: " << (dir / "results.json").string() << ": missing or not a campaign's results\n";
      return 2;
    }
    if (identity.is_null())
      identity = id;
    else if (id != identity) {
      msg << "rasterproof merge: " << dir.string() << " is another campaign (" << id.dump() << " vs " << identity.dump()
          << ")\n";
      return 2;
    }
    std::ifstream cin(dir / "cases.jsonl");
    std::string line;
    while (std::getline(cin, line)) {
      const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
      if (j.is_discarded() || !j.contains("case")) continue;
      cases.emplace(j["case"].get<std::uint64_t>(), j);
    }
  }
  fs::create_directories(out / "failures");
  Tally t;
  {
    std::ofstream o(out / "cases.jsonl");
    for (const auto& [k, j] : cases) {
      o << j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
      t.add(j);
    }
  }
  // Each signature's folder, from its first case (the scene is regenerated from its seed).
  for (const auto& [sig, sg] : t.signatures) {
    save_failure(out, sg, sig, cases.at(sg.first_case));
    copy_reduction(in, out, sg.dir);
  }
  CampaignOptions o;
  o.out = out;
  o.command = "rasterproof merge";
  for (const fs::path& d : in) o.command += " " + d.string();
  o.command += " --out " + out.string();
  o.target = identity["target"];
  o.profile = identity["profile"];
  o.dist = identity["dist"];
  o.seed = identity["seed"];
  o.inject = identity["inject"].get<std::vector<std::string>>();
  o.env = identity["env"].get<std::vector<std::string>>();
  std::ofstream(out / "results.json")
      << results_json(o, t, 0, 0).dump(1, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  msg << "== merged " << in.size() << " folder(s): " << t.done.size() << " case(s), " << t.signatures.size()
      << " new signature(s) -> " << out.string() << "\n";
  return 0;
}

namespace {

// Cases to judge: case number, distribution.
using CaseList = std::vector<std::pair<std::uint64_t, std::string>>;

// A job the campaign has in the pool: a batch of cases (one case: a "generate" request), or the
// reduction of a new signature's first case.
struct Pending {
  CaseList cases;         // case number, distribution
  std::string signature;  // a reduction's
};

// Saves a reduction's reply in the signature's folder: minimal.json (the reduced scene) and
// minimal-result.json (its result) when it was reduced, and reduction.json (the reducer's figures).
void save_reduction(const fs::path& dir, const std::string& signature, const gate::Finished& f, bool reduced) {
  nlohmann::json figures =
      f.reply.is_object() ? f.reply.value("reduce", nlohmann::json::object()) : nlohmann::json::object();
  if (!f.reply.is_object() || !f.reply.contains("reduced")) {
    figures["error"] =
        "the reduction ended " + std::string(reports::to_string(f.result.status)) + ": " + f.result.message;
  } else if (reduced) {
    std::ofstream(dir / "minimal.json") << f.reply["reduced"].dump(2) << "\n";
    std::ofstream(dir / "minimal-result.json")
        << f.reply["result"].dump(1, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    figures["same_signature"] = reports::signature(f.result) == signature;
  }
  std::ofstream(dir / "reduction.json") << figures.dump(1, ' ', false, nlohmann::json::error_handler_t::replace)
                                        << "\n";
}

// Opens OUT/cases.jsonl to append to (`fd`), `t` holding the cases of the run it resumes.
// Returns 0, or the exit code with its message on `out`: 2 when the file exists without
// --resume, 3 when it cannot be written.
int open_cases_file(const CampaignOptions& o, const fs::path& cases_file, Tally& t, std::ostream& out, int& fd) {
  fs::create_directories(o.out);
  if (o.resume)
    resume_from(cases_file, t);
  else if (fs::exists(cases_file)) {
    out << "rasterproof fuzz: " << cases_file.string() << " exists: --resume to continue it, or another --out\n";
    return 2;
  }
  fd = ::open(cases_file.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) {
    out << "rasterproof fuzz: cannot write " << cases_file.string() << "\n";
    return 3;
  }
  return 0;
}

// The workers' command line: this program's gate-worker for the campaign's target.
std::vector<std::string> worker_argv(const CampaignOptions& o) {
  gate::WorkerConfig wc{o.target, o.inject, o.profile, o.timeout_s};
  std::vector<std::string> argv = {o.program, "gate-worker"};
  for (std::string& a : gate::worker_arguments(wc)) argv.push_back(std::move(a));
  return argv;
}

// This run of the campaign once its workers are up: what it has in the pool, what it has
// recorded, and the steps that submit work and record what comes back.
struct Campaign {
  const CampaignOptions& o;
  Tally& t;
  gate::WorkerPool& pool;
  const int fd;  // cases.jsonl, appended to
  const Clock::time_point t0 = Clock::now();
  const std::string target_name = pool.hello().value("target", o.target);
  std::uint64_t next_k = 0, submitted = 0, run_cases = 0;
  std::size_t cases_in_flight = 0, case_jobs = 0, reductions = 0;
  std::map<std::size_t, Pending> in_flight;  // job id -> what it is
  std::set<std::string> reduction_submitted;

  Campaign(const CampaignOptions& options, Tally& tally, gate::WorkerPool& workers, int cases_fd)
      : o(options), t(tally), pool(workers), fd(cases_fd) {}

  double elapsed() const { return std::chrono::duration<double>(Clock::now() - t0).count(); }

  // Whether to start another case, `filling` more being already taken for the batch in hand.
  bool want_more(std::size_t filling = 0) const {
    if (o.cases && t.done.size() + cases_in_flight + filling >= *o.cases) return false;
    if (o.duration_s && elapsed() >= *o.duration_s) return false;
    if (o.stop_after && t.signatures.size() >= *o.stop_after) return false;
    return true;
  }

  void submit_cases(CaseList cs) {
    nlohmann::json req;
    if (cs.size() == 1) {
      req = {{"generate", {{"seed", o.seed + cs[0].first}, {"dist", cs[0].second}}}};
    } else {
      req = {{"batch", nlohmann::json::array()}};
      for (const auto& [k, dist] : cs)
        req["batch"].push_back({{"seed", o.seed + k}, {"dist", dist}, {"name", "case-" + std::to_string(k)}});
    }
    cases_in_flight += cs.size();
    ++case_jobs;
    const std::string name = "case-" + std::to_string(cs[0].first);
    in_flight[submitted] = {std::move(cs), ""};
    pool.submit({submitted++, name, "", std::move(req)});
  }

  // The next batch of this shard's cases not yet done.
  void submit_next() {
    CaseList cs;
    while (cs.size() < std::size_t(std::max(1, o.batch)) && want_more(cs.size())) {
      while (t.done.count(next_k) || next_k % std::uint64_t(o.shard_count) != std::uint64_t(o.shard_index - 1))
        ++next_k;
      const std::uint64_t k = next_k++;
      cs.emplace_back(k, std::string(distribution_name(*campaign_distribution(o.seed + k, o.dist))));
    }
    if (!cs.empty()) submit_cases(std::move(cs));
  }

  void submit_reduction(const std::string& sig) {
    reduction_submitted.insert(sig);
    const Tally::Sig& sg = t.signatures.at(sig);
    fs::create_directories(o.out / sg.dir);
    nlohmann::json q = {{"seed", sg.first_seed},
                        {"dist", sg.dist},
                        {"signature", sig},
                        {"max_tests", o.reduce ? std::size_t(100000) : std::size_t(0)},
                        {"max_seconds", o.reduce_seconds},
                        {"images", (o.out / sg.dir).string()}};
    in_flight[submitted] = {{}, sig};
    ++reductions;
    pool.submit({submitted++,
                 "reduce-" + std::to_string(sg.first_case),
                 "",
                 {{"reduce", q}},
                 o.reduce_seconds + 4 * o.timeout_s});
  }

  // A Fail of a new signature is reduced (and its images written) once.
  bool needs_reduction(const std::string& sig) const {
    return sig.rfind("reasons:", 0) == 0 && !reduction_submitted.count(sig) &&
           !fs::exists(o.out / t.signatures.at(sig).dir / "reduction.json");
  }

  // The known failure that explains case k's Timeout (its scene from its seed), or "".
  std::string timeout_explained(std::uint64_t k, const std::string& dist) const {
    try {
      return known_timeout(target_name, campaign_scene(o.seed + k, dist));
    } catch (const std::exception&) {
      return "";
    }
  }

  // Appends a finished case to cases.jsonl and the tally; the first case of a new signature is
  // saved (and a Fail's reduction submitted). False when the line cannot be appended.
  bool record(std::uint64_t k, const std::string& dist, reports::CaseResult r) {
    // A crash (or a hang: a corrupted heap can leave the process waiting on malloc's lock) that a
    // known failure of the target's environment explains is counted under its ID.
    if ((r.status == Status::crash || r.status == Status::timeout) && r.explained_by.empty())
      r.explained_by = known_crash(target_name, o.env);
    // A timeout that a known performance defect of the target explains (its scene regenerated from
    // the case's seed) is counted under its ID too.
    if (r.status == Status::timeout && r.explained_by.empty()) r.explained_by = timeout_explained(k, dist);
    nlohmann::json line = case_line(k, o.seed + k, dist, r);
    line["t"] = elapsed();  // seconds since this run started
    const bool first_of_signature = t.add(line);
    ++run_cases;
    if (!gate::write_all(fd, line.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n")) return false;
    if (first_of_signature) {
      const std::string sig = line["signature"].get<std::string>();
      save_failure(o.out, t.signatures.at(sig), sig, line);
      if (needs_reduction(sig)) submit_reduction(sig);
    }
    return true;
  }

  // A finished batch of cases: each case recorded, or, when the batch crashed or ran out of
  // time, each of its cases again on its own, so that the one that did it gets the status and
  // the others their own results. False when a case cannot be appended.
  bool cases_finished(const Pending& p, gate::Finished& f) {
    cases_in_flight -= p.cases.size();
    --case_jobs;
    const nlohmann::json* results = f.reply.is_object() && f.reply.contains("results") ? &f.reply["results"] : nullptr;
    if (p.cases.size() > 1 && !(results && results->size() == p.cases.size())) {
      for (const auto& c : p.cases) submit_cases({c});
      return true;
    }
    for (std::size_t i = 0; i < p.cases.size(); ++i)
      if (!record(p.cases[i].first, p.cases[i].second, results ? reports::case_from_json((*results)[i]) : f.result))
        return false;
    return true;
  }

  // A finished job: a reduction's reply saved, or a batch's cases recorded.
  bool finished(gate::Finished& f) {
    Pending p = std::move(in_flight.at(f.id));
    in_flight.erase(f.id);
    if (p.signature.empty()) return cases_finished(p, f);
    --reductions;
    const Tally::Sig& sg = t.signatures.at(p.signature);
    save_reduction(o.out / sg.dir, p.signature, f, o.reduce);
    return true;
  }

  // Submits the reductions a resumed run left to do and the first batches, then records what
  // finishes and keeps two batches a worker in flight until the campaign is done (or
  // interrupted). False when a case cannot be appended.
  bool run(std::ostream& progress) {
    for (const auto& [sig, sg] : t.signatures)
      if (needs_reduction(sig)) submit_reduction(sig);
    for (int i = 0; i < 2 * o.jobs && want_more(); ++i) submit_next();
    while (auto f = pool.next()) {
      if (!finished(*f)) return false;
      if (o.progress)
        print_progress(progress, t, run_cases, elapsed(), o.duration_s ? *o.duration_s - elapsed() : -1, reductions);
      while (case_jobs < std::size_t(2 * o.jobs) && want_more()) submit_next();
    }
    return true;
  }
};

// A new signature's line of the summary, with its reduction's figures when it was reduced.
void print_signature(std::ostream& out, const CampaignOptions& o, const nlohmann::json& sg) {
  out << "  NEW " << sg["dir"].get<std::string>() << " (" << sg["count"] << " case(s), first: case " << sg["first_case"]
      << ", seed " << sg["seed"] << ", " << sg["dist"].get<std::string>() << "): " << sg["signature"].get<std::string>()
      << "\n";
  if (o.reduce && sg.contains("reduction") && sg["reduction"].contains("size_after"))
    out << "      reduced: " << sg["reduction"].value("size_before", "") << " -> "
        << sg["reduction"].value("size_after", "") << " (" << sg["reduction"].value("tests", 0) << " tests, "
        << sg["reduction"].value("seconds", 0.0)
        << " s): " << (o.out / sg["dir"].get<std::string>() / "minimal.json").string() << "\n";
}

// The campaign's summary: cases, statuses, coverage, known failures and new signatures.
void print_summary(std::ostream& out, const CampaignOptions& o, const Tally& t, const nlohmann::json& res,
                   const std::string& target, std::uint64_t run_cases) {
  out << "== " << t.done.size() << " case(s) on " << target << " in " << o.out.string() << " (" << run_cases
      << " this run, " << res["this_run"]["cases_per_second"].get<double>() << " cases/s)\n";
  for (const auto& [st, n] : t.statuses) out << "  " << st << ": " << n << "\n";
  const nlohmann::json& cov = res["coverage"];
  out << "  coverage: " << cov["features"].size() << " features, " << cov["values"]["covered"] << " of "
      << cov["values"]["total"] << " state values, " << cov["pairs"]["covered"] << " of " << cov["pairs"]["total"]
      << " pairs of state values\n";
  for (const auto& [id, n] : t.known) out << "  known failure " << id << ": " << n << "\n";
  for (const nlohmann::json& sg : res["failures"]) print_signature(out, o, sg);
}

}  // namespace

int run_campaign(const CampaignOptions& o, std::ostream& progress, std::ostream& out) {
  if (!campaign_distribution(o.seed, o.dist)) {
    out << "rasterproof fuzz: unknown distribution '" << o.dist << "'\n";
    return 2;
  }
  const fs::path cases_file = o.out / "cases.jsonl";
  Tally t;
  int fd = -1;
  if (const int rc = open_cases_file(o, cases_file, t, out, fd)) return rc;
  gate::WorkerPool pool(worker_argv(o), o.jobs, o.timeout_s, 120, o.env);
  std::string error;
  if (!pool.start(error)) {
    ::close(fd);
    out << "rasterproof fuzz: target " << o.target << ": " << error << "\n";
    return pool.interrupted() ? 130 : 2;
  }
  Campaign c(o, t, pool, fd);
  if (!c.run(progress)) {
    out << "rasterproof fuzz: cannot append to " << cases_file.string() << "\n";
    ::close(fd);
    return 3;
  }
  if (o.progress) progress << "\n";
  const bool interrupted = pool.interrupted();
  if (!interrupted) pool.finish();
  pool.stop();
  ::close(fd);
  const nlohmann::json res = results_json(o, t, c.elapsed(), c.run_cases);
  std::ofstream(o.out / "results.json") << res.dump(1, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  print_summary(out, o, t, res, pool.hello().value("target", o.target), c.run_cases);
  if (interrupted) return 130;
  return t.signatures.empty() ? 0 : 1;
}

}  // namespace rasterproof::fuzz
