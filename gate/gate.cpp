#include "gate/gate.hpp"

#include <array>
#include <chrono>
#include <cstdio>
#include <set>

#include "gate/pool.hpp"
#include "gate/suite.hpp"
#include "gate/worker.hpp"
#include "reports/html.hpp"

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

// The shard's scenes while they are judged: the workers, what is known of each scene, and the
// steps from submitting the scenes to collecting their results.
struct Judging {
  const GateOptions& o;
  const Expectations& ex;
  const std::vector<SuiteCase>& cases;
  std::vector<reports::CaseResult> finished;
  std::vector<bool> is_done;
  std::vector<Pending> pending;
  WorkerPool pool;
  std::size_t to_run = 0, done_count = 0;
  Counts counts{};  // the statuses of the finished scenes, for the progress line

  Judging(const GateOptions& options, const Expectations& expectations, const std::vector<SuiteCase>& scenes)
      : o(options),
        ex(expectations),
        cases(scenes),
        finished(scenes.size()),
        is_done(scenes.size(), false),
        pending(scenes.size()),
        pool(worker_argv(options), std::max(1, std::min<int>(options.jobs, int(scenes.size()))), options.timeout_s, 120,
             options.env) {}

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
      pool.submit(job(i));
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
    pool.submit(job(i));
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
      pool.submit(job(i));
    }
    if (final_result && final_result->attempts < p.attempts) final_result->attempts = p.attempts;
    return final_result;
  }

  // Judges the submitted scenes until none is left (or the run is interrupted).
  void judge(std::ostream& progress_out) {
    done_count = cases.size() - to_run;
    for (std::size_t i = 0; i < cases.size(); ++i)
      if (is_done[i]) ++counts[std::size_t(finished[i].status)];
    while (auto f = pool.next()) {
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
bool start_workers(const GateOptions& o, Judging& j, GateRun& run) {
  reports::RunResults& r = run.results;
  std::string error;
  if (j.to_run && !j.pool.start(error)) {
    run.errors.push_back("target " + o.target + ": " + error);
    run.interrupted = j.pool.interrupted();
    run.exit_code = run.interrupted ? 130 : 2;
    return false;
  }
  if (j.to_run) {
    r.target_name = j.pool.hello().value("target", o.target);
    r.profile = j.pool.hello().value("profile", o.profile);
  } else {
    r.target_name = o.target;
  }
  return true;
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
  reports::RunResults& r = run.results;
  record_options(o, r);

  Suite suite;
  Expectations ex;
  const bool suite_ok = load_suite(o.suite, suite, run.errors);
  if (!load_expectations(o, ex, run.errors) || !suite_ok) {
    run.exit_code = 2;
    return run;
  }
  const std::vector<SuiteCase> cases = shard(suite.cases, o.shard_index, o.shard_count);
  if (o.shard_count == 1) warn_baseline_not_in_suite(cases, ex.baseline, r.warnings);

  Judging j(o, ex, cases);
  j.submit_or_skip();
  if (!start_workers(o, j, run)) return run;
  j.judge(progress_out);
  if (o.progress) progress_out << "\n";

  run.interrupted = j.pool.interrupted();
  std::vector<std::string> worker_problems;
  if (!run.interrupted) worker_problems = j.pool.finish();
  j.pool.stop();
  for (const std::string& p : worker_problems) r.warnings.push_back(p);
  j.collect(r.cases);
  if (run.interrupted)
    r.warnings.push_back("interrupted after " + std::to_string(j.done_count) + " of " + std::to_string(cases.size()) +
                         " scenes");
  r.wall_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  run.exit_code = run.interrupted            ? 130
                  : r.any_bad_input()        ? 2
                  : r.regressions()          ? 1
                  : !worker_problems.empty() ? 3
                                             : 0;
  return run;
}

}  // namespace rasterproof::gate
