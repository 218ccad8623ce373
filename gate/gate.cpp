#include "gate/gate.hpp"

#include <array>
#include <chrono>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <optional>
#include <set>

#include "gate/pool.hpp"
#include "gate/run_case.hpp"
#include "gate/suite.hpp"
#include "gate/worker.hpp"
#include "oracles/profile.hpp"
#include "pipeline/viewport.hpp"
#include "reports/html.hpp"
#include "targets/target.hpp"

namespace rasterproof::gate {

namespace {

using reports::Status;
using Clock = std::chrono::steady_clock;

// What the run knows of one scene while it runs.
struct Pending {
  reports::CaseResult first;  // the first attempt's result (its details are the report's)
  int attempts = 0;
};

struct Expectations {
  Baseline baseline;
  RegexList flakes, skips;
};

bool load_expectations(const GateOptions& o, Expectations& e, std::vector<std::string>& errors) {
  bool ok = true;
  if (o.baseline) ok = read_baseline(*o.baseline, e.baseline, errors) && ok;
  if (o.flakes) ok = read_regex_list(*o.flakes, e.flakes, errors) && ok;
  if (o.skips) ok = read_regex_list(*o.skips, e.skips, errors) && ok;
  return ok;
}

using Counts = std::array<std::size_t, reports::kStatusCount>;

// `n`: the finished scenes' statuses, `done` of `total`; `last`: the scene just finished.
void print_progress(std::ostream& out, const Counts& n, std::size_t done, std::size_t total, const std::string& last) {
  std::size_t bad = 0;
  for (std::size_t i = 0; i < reports::kStatusCount; ++i)
    if (reports::is_regression(Status(i))) bad += n[i];
  char line[160];
  std::snprintf(line, sizeof line, "\r[%zu/%zu] %zu pass, %zu expected, %zu skip, %zu regressed  %-40.40s", done, total,
                n[std::size_t(Status::pass)] + n[std::size_t(Status::flake)], n[std::size_t(Status::expected_fail)],
                n[std::size_t(Status::skip)], bad, last.c_str());
  out << line << std::flush;
}

// Gives the final status to a scene whose rerun decided it: a pass on any rerun is a Flake,
// otherwise the first outcome stands.
reports::CaseResult decided_by_rerun(Pending& p, bool passed) {
  reports::CaseResult c = std::move(p.first);
  c.attempts = p.attempts;
  if (passed) {
    c.message = std::string(reports::to_string(c.status)) + " on the first attempt, passed on attempt " +
                std::to_string(p.attempts) + (c.message.empty() ? "" : "; first: " + c.message);
    c.status = Status::flake;
  }
  return c;
}

// The fields of the results that the options decide.
void record_options(const GateOptions& o, reports::RunResults& r) {
  r.command = o.command;
  r.suite = o.suite.string();
  r.target = o.target;
  r.profile = o.profile;
  r.inject = o.inject;
  r.env = o.env;
  r.shard_index = o.shard_index;
  r.shard_count = o.shard_count;
  r.jobs = o.jobs;
}

// A warning for each baseline entry that names no scene of `cases`.
void warn_baseline_not_in_suite(const std::vector<SuiteCase>& cases, const Baseline& baseline,
                                std::vector<std::string>& warnings) {
  std::set<std::string> names;
  for (const SuiteCase& c : cases) names.insert(c.name);
  for (const auto& [name, e] : baseline.entries)
    if (!names.count(name))
      warnings.push_back("baseline line " + std::to_string(e.line) + ": '" + name + "' is not in the suite");
}

// The workers' command line: this program's gate-worker for the gate's target.
std::vector<std::string> worker_argv(const GateOptions& o) {
  WorkerConfig wc{o.target, o.inject, o.profile, o.timeout_s};
  std::vector<std::string> argv = {o.program, "gate-worker"};
  for (std::string& a : worker_arguments(wc)) argv.push_back(std::move(a));
  return argv;
}

// Where the scenes are judged: jobs go in, results come out in the order they finish.
class Judges {
 public:
  virtual ~Judges() = default;
  virtual void submit(Job job) = 0;
  // The next finished job; nullopt when none is left or the run was interrupted.
  virtual std::optional<Finished> next() = 0;
  virtual bool interrupted() const = 0;
};

// Worker processes (gate/pool.hpp) that build the target the options name.
class WorkerJudges final : public Judges {
 public:
  WorkerJudges(const GateOptions& o, std::size_t scenes)
      : pool(worker_argv(o), std::max(1, std::min<int>(o.jobs, int(scenes))), o.timeout_s, 120, o.env) {}
  void submit(Job job) override { pool.submit(std::move(job)); }
  std::optional<Finished> next() override { return pool.next(); }
  bool interrupted() const override { return pool.interrupted(); }
  WorkerPool pool;
};

// The caller's target in this process: one job at a time, when the next result is asked for.
class InProcessJudges final : public Judges {
 public:
  InProcessJudges(targets::Target& t, oracles::PrecisionProfile p) : target_(t), profile_(std::move(p)) {}
  void submit(Job job) override { queue_.push_back(std::move(job)); }
  std::optional<Finished> next() override {
    if (queue_.empty()) return std::nullopt;
    if (stop_requested()) {
      interrupted_ = true;
      return std::nullopt;
    }
    Job job = std::move(queue_.front());
    queue_.pop_front();
    const std::filesystem::path artifacts =
        job.request.is_object() ? job.request.value("artifacts", std::string()) : std::string();
    Finished f;
    f.id = job.id;
    f.result = run_case(target_, profile_, job.name, job.path, 5, artifacts.empty() ? nullptr : &artifacts);
    return f;
  }
  bool interrupted() const override { return interrupted_; }

 private:
  targets::Target& target_;
  oracles::PrecisionProfile profile_;
  std::deque<Job> queue_;
  bool interrupted_ = false;
};

// The shard's scenes while they are judged: what is known of each scene, and the steps from
// submitting the scenes to collecting their results.
struct Judging {
  const GateOptions& o;
  const Expectations& ex;
  const std::vector<SuiteCase>& cases;
  std::vector<reports::CaseResult> finished;
  std::vector<bool> is_done;
  std::vector<Pending> pending;
  Judges& judges;
  std::size_t to_run = 0, done_count = 0;
  Counts counts{};  // the statuses of the finished scenes, for the progress line

  Judging(const GateOptions& options, const Expectations& expectations, const std::vector<SuiteCase>& scenes,
          Judges& where)
      : o(options),
        ex(expectations),
        cases(scenes),
        finished(scenes.size()),
        is_done(scenes.size(), false),
        pending(scenes.size()),
        judges(where) {}

  // A scene's job; with a report, its worker writes the case's folder too.
  Job job(std::size_t i) const {
    Job j{i, cases[i].name, cases[i].path.string(), {}};
    if (o.report_dir) {
      j.request["artifacts"] = (*o.report_dir / "cases" / reports::case_slug(cases[i].name)).string();
      // The folder evaluates every pixel's envelope in full, about as long again as the judge
      // (docs/reports.md, "Size and speed"): a scene keeps its own limit for the rest.
      j.timeout_s = 2 * o.timeout_s;
    }
    return j;
  }

  // The scenes to run are submitted; those the skips list names are Skip.
  void submit_or_skip() {
    for (std::size_t i = 0; i < cases.size(); ++i) {
      if (ex.skips.matches(cases[i].name)) {
        reports::CaseResult& c = finished[i];
        c.name = cases[i].name;
        c.path = cases[i].path.string();
        c.status = Status::skip;
        c.message = "listed in " + o.skips->string();
        is_done[i] = true;
        continue;
      }
      judges.submit(job(i));
      ++to_run;
    }
  }

  // The status of a scene's first outcome, with its baseline entry's expectation; nullopt when
  // a rerun must decide it (it is submitted again).
  std::optional<reports::CaseResult> first_attempt(std::size_t i, reports::CaseResult res) {
    const BaselineEntry* e = ex.baseline.find(cases[i].name);
    const std::optional<Status> st =
        res.bad_input ? std::optional<Status>(Status::fail) : classify(res.status, e, ex.flakes.matches(cases[i].name));
    if (e) {
      res.expected = e->status;
      res.known_failure = e->known_failure;
    }
    if (st || o.retries == 0) {
      if (st) res.status = *st;
      return res;
    }
    pending[i].first = std::move(res);
    judges.submit(job(i));
    return std::nullopt;
  }

  // A scene's final result from its latest attempt, or nullopt when it is submitted again.
  std::optional<reports::CaseResult> decide(std::size_t i, reports::CaseResult res) {
    Pending& p = pending[i];
    ++p.attempts;
    res.tests = cases[i].tests;
    res.rule = cases[i].rule;
    std::optional<reports::CaseResult> final_result;
    if (p.attempts == 1) {
      final_result = first_attempt(i, std::move(res));
    } else if (res.status == Status::pass || p.attempts > o.retries) {
      final_result = decided_by_rerun(p, res.status == Status::pass);
    } else {
      judges.submit(job(i));
    }
    if (final_result && final_result->attempts < p.attempts) final_result->attempts = p.attempts;
    return final_result;
  }

  // Judges the submitted scenes until none is left (or the run is interrupted).
  void judge(std::ostream& progress_out) {
    done_count = cases.size() - to_run;
    for (std::size_t i = 0; i < cases.size(); ++i)
      if (is_done[i]) ++counts[std::size_t(finished[i].status)];
    while (auto f = judges.next()) {
      const std::size_t i = f->id;
      std::optional<reports::CaseResult> final_result = decide(i, std::move(f->result));
      if (!final_result) continue;
      finished[i] = std::move(*final_result);
      is_done[i] = true;
      ++done_count;
      ++counts[std::size_t(finished[i].status)];
      if (o.progress) print_progress(progress_out, counts, done_count, cases.size(), cases[i].name);
    }
  }

  // Every scene's result in suite order; a scene the interruption left unjudged is Skip.
  void collect(std::vector<reports::CaseResult>& out) {
    for (std::size_t i = 0; i < cases.size(); ++i) {
      if (is_done[i]) {
        out.push_back(std::move(finished[i]));
      } else {
        reports::CaseResult c;
        c.name = cases[i].name;
        c.path = cases[i].path.string();
        c.status = Status::skip;
        c.message = "not run: the gate was interrupted";
        out.push_back(std::move(c));
      }
    }
  }
};

// Starts the workers when there is a scene to run and records the target's name and profile;
// false when they cannot start (the error and exit code in `run`).
bool start_workers(const GateOptions& o, const Judging& j, WorkerPool& pool, GateRun& run) {
  reports::RunResults& r = run.results;
  std::string error;
  if (j.to_run && !pool.start(error)) {
    run.errors.push_back("target " + o.target + ": " + error);
    run.interrupted = pool.interrupted();
    run.exit_code = run.interrupted ? 130 : 2;
    return false;
  }
  if (j.to_run) {
    r.target_name = pool.hello().value("target", o.target);
    r.profile = pool.hello().value("profile", o.profile);
  } else {
    r.target_name = o.target;
  }
  return true;
}

// The suite's shard and the expectation files, loaded; false (errors and exit code 2 in `run`)
// when one is malformed.
bool load_run(const GateOptions& o, GateRun& run, Expectations& ex, std::vector<SuiteCase>& cases) {
  Suite suite;
  const bool suite_ok = load_suite(o.suite, suite, run.errors);
  if (!load_expectations(o, ex, run.errors) || !suite_ok) {
    run.exit_code = 2;
    return false;
  }
  cases = shard(suite.cases, o.shard_index, o.shard_count);
  if (o.shard_count == 1) warn_baseline_not_in_suite(cases, ex.baseline, run.results.warnings);
  return true;
}

// The end of a run: every scene's result, the interruption's warning, the wall time and the exit
// code (`harness_problems`: lines about workers that did not end cleanly, exit code 3).
void end_run(Judging& j, const std::vector<std::string>& harness_problems, Clock::time_point t0, GateRun& run) {
  reports::RunResults& r = run.results;
  for (const std::string& p : harness_problems) r.warnings.push_back(p);
  j.collect(r.cases);
  if (run.interrupted)
    r.warnings.push_back("interrupted after " + std::to_string(j.done_count) + " of " + std::to_string(j.cases.size()) +
                         " scenes");
  r.wall_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  run.exit_code = run.interrupted             ? 130
                  : r.any_bad_input()         ? 2
                  : r.regressions()           ? 1
                  : !harness_problems.empty() ? 3
                                              : 0;
}

}  // namespace

std::optional<Status> classify(Status outcome, const BaselineEntry* expected, bool listed_flaky) {
  if (outcome == Status::skip) return Status::skip;
  if (expected) {
    if (outcome == Status::pass) return Status::unexpected_pass;
    if (outcome == expected->status) return Status::expected_fail;
    return outcome;  // a failure of another kind than the baseline's
  }
  if (outcome == Status::pass) return Status::pass;
  if (listed_flaky) return Status::flake;
  return std::nullopt;
}

GateRun run_gate(const GateOptions& o, std::ostream& progress_out) {
  GateRun run;
  const auto t0 = Clock::now();
  record_options(o, run.results);
  Expectations ex;
  std::vector<SuiteCase> cases;
  if (!load_run(o, run, ex, cases)) return run;

  WorkerJudges workers(o, cases.size());
  Judging j(o, ex, cases, workers);
  j.submit_or_skip();
  if (!start_workers(o, j, workers.pool, run)) return run;
  j.judge(progress_out);
  if (o.progress) progress_out << "\n";

  run.interrupted = workers.interrupted();
  std::vector<std::string> worker_problems;
  if (!run.interrupted) worker_problems = workers.pool.finish();
  workers.pool.stop();
  end_run(j, worker_problems, t0, run);
  return run;
}

GateRun run_gate(const GateOptions& o, targets::Target& target, std::ostream& progress_out) {
  GateRun run;
  const auto t0 = Clock::now();
  reports::RunResults& r = run.results;
  record_options(o, r);
  r.target = r.target_name = target.name();
  r.inject.clear();
  r.env.clear();
  r.jobs = 1;
  oracles::PrecisionProfile profile;
  if (o.profile == "target") {
    profile = target.profile();
  } else if (!oracles::profile_by_name(o.profile, pipeline::kDefaultSubpixelBits, profile)) {
    run.errors.push_back("unknown profile '" + o.profile +
                         "' (available: target, reference, spec[+binary32][+triangulated])");
    run.exit_code = 2;
    return run;
  }
  r.profile = profile.name;
  Expectations ex;
  std::vector<SuiteCase> cases;
  if (!load_run(o, run, ex, cases)) return run;

  InProcessJudges here(target, profile);
  Judging j(o, ex, cases, here);
  j.submit_or_skip();
  j.judge(progress_out);
  if (o.progress) progress_out << "\n";
  run.interrupted = here.interrupted();
  end_run(j, {}, t0, run);
  return run;
}

}  // namespace rasterproof::gate
