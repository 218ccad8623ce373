// The judge's cost as a ratio to the reference render, scene by scene over the goldens.
//
// For every golden scene (gate/suite.hpp; grouped by its top folder: demos and features are the
// typical scenes, hard the hard-case corpus, regressions the scenes of fixed bugs), the
// reference pipeline's render time and the judge's time on that render (oracles/judge.hpp,
// under the reference and the spec profile), each the median of repeated runs in this process.
// The goals (docs/bench.md): the judge at most 2x the render on typical scenes, at most 20x on
// the hard corpus.
#include <algorithm>
#include <map>

#include "bench/lib/experiments.hpp"
#include "bench/lib/goldens.hpp"
#include "oracles/judge.hpp"
#include "pipeline/render.hpp"

namespace rasterproof::bench {

namespace {

struct Timing {
  std::string name;
  double render_ms = 0, judge_ref_ms = 0, judge_spec_ms = 0;
  std::uint64_t samples = 0, exact = 0;  // the spec judge's coverage decisions, and its exact fallbacks
};

std::string group_of(const std::string& name) { return name.substr(0, name.find('/')); }

// The hard corpus per family: scenes, judge time (spec) and its ratio to the render, exact
// fallback share.
Table hard_table(const std::vector<Timing>& ts, const std::map<std::string, std::string>& families) {
  struct Sum {
    std::size_t scenes = 0;
    double render = 0, judge = 0, worst = 0;
    std::uint64_t samples = 0, exact = 0;
  };
  std::map<std::string, Sum> by;
  for (const auto& x : ts) {
    const std::string stem = x.name.substr(x.name.rfind('/') + 1);
    const auto f = families.find(stem);
    Sum& s = by[f == families.end() ? std::string("other") : f->second];
    ++s.scenes, s.render += x.render_ms, s.judge += x.judge_spec_ms;
    s.worst = std::max(s.worst, x.judge_spec_ms / x.render_ms);
    s.samples += x.samples, s.exact += x.exact;
  }
  Table t;
  t.title = "The hard corpus per family (spec profile)";
  t.columns = {"family",
               "scenes",
               "judge, total (ms)",
               "judge / render, total",
               "judge / render, worst scene",
               "exact fallback share"};
  for (const auto& [f, s] : by)
    t.rows.push_back({f, std::uint64_t(s.scenes), s.judge, s.judge / s.render, s.worst,
                      s.samples ? double(s.exact) / double(s.samples) : 0.0});
  return t;
}

}  // namespace

Section judge_cost(const Options& o) {
  Section s;
  s.id = "judge_cost";
  s.title = "The judge's cost against the reference render";
  s.command = o.command(s.id);
  std::vector<GoldenScene> goldens;
  if (!golden_scenes(o.goldens, goldens, s.skipped)) return s;
  const Budget b = o.scene_budget();
  const oracles::PrecisionProfile ref = oracles::reference_profile(), spec = oracles::spec_profile();
  std::map<std::string, std::vector<Timing>> groups;
  for (const auto& g : goldens) {
    const scene::Scene& sc = g.scene;
    Timing t;
    t.name = g.name;
    image::Framebuffer fb;
    t.render_ms = median_ms([&] { fb = pipeline::render(sc); }, b);
    t.judge_ref_ms = median_ms([&] { (void)oracles::judge(sc, fb, &fb, ref); }, b);
    oracles::Verdict v;
    t.judge_spec_ms = median_ms([&] { v = oracles::judge(sc, fb, &fb, spec); }, b);
    t.samples = v.coverage.samples_fast + v.coverage.samples_exact, t.exact = v.coverage.samples_exact;
    groups[group_of(g.name)].push_back(t);
  }
  s.about =
      "Every golden scene (" + std::to_string(goldens.size()) +
      " of them; multisampled ones left out): the reference render's time and the judge's time on that render "
      "under the reference and the spec profile, the median of repeated runs each. Ratios are judge / render of "
      "the same scene in this run. Goals: at most 2x on typical scenes (demos, features), at most 20x on the "
      "hard corpus. The exact fallback share: the spec judge's coverage decisions (sample, primitive) that needed "
      "the exact evaluation, of all it made.";
  Table t;
  t.title = "Judge time / render time, per group of goldens";
  t.columns = {
      "group",         "scenes",     "render, median (ms)", "judge / render, median (reference)", "max (reference)",
      "median (spec)", "max (spec)", "worst scene (spec)",  "exact fallback share (spec)"};
  Plot p;
  p.file = "judge_cost.svg";
  p.title = "Judge (spec profile) against render, per golden scene";
  p.x_label = "reference render (ms)";
  p.y_label = "judge, spec profile (ms)";
  p.log_x = p.log_y = true;
  for (const auto& [g, ts] : groups) {
    std::vector<double> rr, rs, rm;
    std::uint64_t samples = 0, exact = 0;
    const Timing* worst = &ts.front();
    for (const auto& x : ts) {
      samples += x.samples, exact += x.exact;
      rr.push_back(x.judge_ref_ms / x.render_ms), rs.push_back(x.judge_spec_ms / x.render_ms),
          rm.push_back(x.render_ms);
      if (x.judge_spec_ms / x.render_ms > worst->judge_spec_ms / worst->render_ms) worst = &x;
    }
    t.rows.push_back({g, std::uint64_t(ts.size()), median(rm), median(rr), *std::max_element(rr.begin(), rr.end()),
                      median(rs), *std::max_element(rs.begin(), rs.end()), worst->name,
                      samples ? double(exact) / double(samples) : 0.0});
    Series sr{g, {}, false};
    for (const auto& x : ts) sr.points.push_back({x.render_ms, x.judge_spec_ms, ""});
    p.series.push_back(sr);
  }
  double lo = 1e300, hi = 0;
  for (const auto& [g, ts] : groups)
    for (const auto& x : ts) lo = std::min(lo, x.render_ms), hi = std::max(hi, x.render_ms);
  if (hi > 0)
    for (double k : {2.0, 20.0})
      p.series.push_back({"judge = " + format_number(k) + " x render", {{lo, k * lo, ""}, {hi, k * hi, ""}}, true});
  s.tables.push_back(t);
  if (groups.count("hard")) s.tables.push_back(hard_table(groups["hard"], hard_families(o.goldens)));
  Table each;
  each.title = "Every scene";
  each.columns = {"scene",        "render (ms)", "judge, reference (ms)", "judge, spec (ms)", "reference / render",
                  "spec / render"};
  for (const auto& [g, ts] : groups)
    for (const auto& x : ts)
      each.rows.push_back({x.name, x.render_ms, x.judge_ref_ms, x.judge_spec_ms, x.judge_ref_ms / x.render_ms,
                           x.judge_spec_ms / x.render_ms});
  s.tables.push_back(each);
  s.plots.push_back(p);
  return s;
}

}  // namespace rasterproof::bench
