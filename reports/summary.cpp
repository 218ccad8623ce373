#include "reports/summary.hpp"

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

namespace rasterproof::reports {

namespace {

std::string fixed(double v, int decimals) {
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

void print_case_line(const CaseResult& c, std::ostream& out) {
  out << "  " << to_string(c.status) << "  " << c.name;
  if (c.expected) out << " (baseline " << to_string(*c.expected) << ")";
  if (!c.explained_by.empty()) out << " [explained by known failure " << c.explained_by << "]";
  if (!c.violations.empty()) {
    const ViolationNote& v = c.violations.front();
    out << ": " << c.violation << " violation(s), first (" << v.x << "," << v.y << ") " << v.reason << " draw "
        << v.draw << " primitive " << v.primitive << ": " << v.bound;
  } else if (!c.message.empty()) {
    out << ": " << c.message;
  }
  out << "\n";
}

}  // namespace

void print_tightness(const RunResults& r, std::ostream& out) {
  const Tightness t = tightness(r.cases);
  if (t.by_family.empty()) return;
  out << "== envelope: " << tightness_line(t.all.covered, t.all.tight) << "\n";
  for (const auto& [family, c] : t.by_family)
    out << "  " << family << ": " << tightness_line(c.covered, c.tight) << "\n";
}

std::string tightness_line(std::uint64_t covered, std::uint64_t tight) {
  if (!covered) return "no covered pixels";
  return fixed(100.0 * double(tight) / double(covered), 1) + "% of " + std::to_string(covered) +
         " covered pixels within 1 LSB of the format's quantisation";
}

void print_summary(const RunResults& r, std::ostream& out, std::size_t slowest) {
  const auto n = r.counts();
  out << "== " << r.cases.size() << " scene(s) of " << r.suite << " on " << r.target_name << " (profile " << r.profile;
  for (const auto& f : r.inject) out << ", +" << f;
  for (const auto& e : r.env) out << ", " << e;
  if (r.shard_count > 1) out << ", shard " << r.shard_index << "/" << r.shard_count;
  out << ") in " << fixed(r.wall_seconds, 1) << " s with " << r.jobs << " job(s)\n";
  for (std::size_t i = 0; i < kStatusCount; ++i)
    if (n[i]) out << "  " << to_string(static_cast<Status>(i)) << ": " << n[i] << "\n";
  const std::size_t regressions = r.regressions();
  if (regressions) {
    out << "== " << regressions << " regression(s)\n";
    for (const CaseResult& c : r.cases)
      if (is_regression(c.status)) print_case_line(c, out);
  }
  bool any_expected = false;
  for (const CaseResult& c : r.cases) {
    if (c.status != Status::expected_fail && c.status != Status::flake) continue;
    if (!any_expected) out << "== expected failures and flakes\n";
    any_expected = true;
    out << "  " << to_string(c.status) << "  " << c.name;
    if (!c.known_failure.empty()) out << " [" << c.known_failure << "]";
    out << "\n";
  }
  std::vector<const CaseResult*> by_time;
  for (const CaseResult& c : r.cases)
    if (c.attempts > 0) by_time.push_back(&c);
  std::sort(by_time.begin(), by_time.end(),
            [](const CaseResult* a, const CaseResult* b) { return a->seconds > b->seconds; });
  if (!by_time.empty() && slowest) {
    out << "== slowest\n";
    for (std::size_t i = 0; i < std::min(slowest, by_time.size()); ++i)
      out << "  " << fixed(by_time[i]->seconds * 1e3, 1) << " ms  " << by_time[i]->name << " (render "
          << fixed(by_time[i]->render_seconds * 1e3, 1) << " ms, judge " << fixed(by_time[i]->judge_seconds * 1e3, 1)
          << " ms)\n";
  }
  print_tightness(r, out);
  for (const std::string& w : r.warnings) out << "warning: " << w << "\n";
}

}  // namespace rasterproof::reports
