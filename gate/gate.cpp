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
  r.command = o.command;
  r.suite = o.suite.string();
  r.target = o.target;
  r.profile = o.profile;
  r.inject = o.inject;
  r.env = o.env;
  r.shard_index = o.shard_index;
  r.shard_count = o.shard_count;
  r.jobs = o.jobs;

  Suite suite;
  Expectations ex;
  const bool suite_ok = load_suite(o.suite, suite, run.errors);
  if (!load_expectations(o, ex, run.errors) || !suite_ok) {
    run.exit_code = 2;
    return run;
  }
  const std::vector<SuiteCase> cases = shard(suite.cases, o.shard_index, o.shard_count);
  if (o.shard_count == 1) {
    std::set<std::string> names;
    for (const SuiteCase& c : cases) names.insert(c.name);
    for (const auto& [name, e] : ex.baseline.entries)
      if (!names.count(name))
        r.warnings.push_back("baseline line " + std::to_string(e.line) + ": '" + name + "' is not in the suite");
  }

  // The scenes to run, and those the skips list names.
  std::vector<reports::CaseResult> finished(cases.size());
  std::vector<bool> is_done(cases.size(), false);
  std::vector<Pending> pending(cases.size());
  WorkerConfig wc{o.target, o.inject, o.profile, o.timeout_s};
  std::vector<std::string> argv = {o.program, "gate-worker"};
  for (std::string& a : worker_arguments(wc)) argv.push_back(std::move(a));
  WorkerPool pool(argv, std::max(1, std::min<int>(o.jobs, int(cases.size()))), o.timeout_s, 120, o.env);
  // A scene's job; with a report, its worker writes the case's folder too.
  const auto job = [&](std::size_t i) {
    Job j{i, cases[i].name, cases[i].path.string(), {}};
    if (o.report_dir) {
      j.request["artifacts"] = (*o.report_dir / "cases" / reports::case_slug(cases[i].name)).string();
      // The folder evaluates every pixel's envelope in full, about as long again as the judge
      // (docs/reports.md, "Size and speed"): a scene keeps its own limit for the rest.
      j.timeout_s = 2 * o.timeout_s;
    }
    return j;
  };
  std::size_t to_run = 0;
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

  std::string error;
  if (to_run && !pool.start(error)) {
    run.errors.push_back("target " + o.target + ": " + error);
    run.interrupted = pool.interrupted();
    run.exit_code = run.interrupted ? 130 : 2;
    return run;
  }
  if (to_run) {
    r.target_name = pool.hello().value("target", o.target);
    r.profile = pool.hello().value("profile", o.profile);
  } else {
    r.target_name = o.target;
  }

  std::size_t done_count = cases.size() - to_run;
  Counts counts{};  // the statuses of the finished scenes, for the progress line
  for (std::size_t i = 0; i < cases.size(); ++i)
    if (is_done[i]) ++counts[std::size_t(finished[i].status)];
  while (auto f = pool.next()) {
    const std::size_t i = f->id;
    Pending& p = pending[i];
    ++p.attempts;
    reports::CaseResult res = std::move(f->result);
    res.tests = cases[i].tests;
    res.rule = cases[i].rule;
    std::optional<reports::CaseResult> final_result;
    if (p.attempts == 1) {
      const BaselineEntry* e = ex.baseline.find(cases[i].name);
      const std::optional<Status> st = res.bad_input ? std::optional<Status>(Status::fail)
                                                     : classify(res.status, e, ex.flakes.matches(cases[i].name));
      if (e) {
        res.expected = e->status;
        res.known_failure = e->known_failure;
      }
      if (st || o.retries == 0) {
        if (st) res.status = *st;
        final_result = std::move(res);
      } else {
        p.first = std::move(res);
        pool.submit(job(i));
      }
    } else if (res.status == Status::pass || p.attempts > o.retries) {
      final_result = decided_by_rerun(p, res.status == Status::pass);
    } else {
      pool.submit(job(i));
    }
    if (!final_result) continue;
    if (final_result->attempts < p.attempts) final_result->attempts = p.attempts;
    finished[i] = std::move(*final_result);
    is_done[i] = true;
    ++done_count;
    ++counts[std::size_t(finished[i].status)];
    if (o.progress) print_progress(progress_out, counts, done_count, cases.size(), cases[i].name);
  }
  if (o.progress) progress_out << "\n";
  run.interrupted = pool.interrupted();
  std::vector<std::string> worker_problems;
  if (!run.interrupted) worker_problems = pool.finish();
  pool.stop();
  for (const std::string& p : worker_problems) r.warnings.push_back(p);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    if (is_done[i]) {
      r.cases.push_back(std::move(finished[i]));
    } else {
      reports::CaseResult c;
      c.name = cases[i].name;
      c.path = cases[i].path.string();
      c.status = Status::skip;
      c.message = "not run: the gate was interrupted";
      r.cases.push_back(std::move(c));
    }
  }
  if (run.interrupted)
    r.warnings.push_back("interrupted after " + std::to_string(done_count) + " of " + std::to_string(cases.size()) +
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
