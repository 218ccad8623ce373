// "Model only what a scene needs": the judge specialised to a scene's features against the
// judge that models every pixel's whole envelope.
//
// The specialised judge (oracles/judge.hpp, EnvelopeWidths::recorded) runs the fast pass: the
// primitives' single histories per block (Phong-lit and textured ones as the instance where it
// holds the target's value), the rgba8 loop on stored integers,
// and the full envelope only where those cannot decide. The general judge
// (EnvelopeWidths::full) evaluates every covered pixel's envelope over every feature the
// scene's draws use (colour, depth, stencil, lighting, texturing) -- what a judge without the
// specialisation costs. Both must reach the same verdict on every scene; the section reports
// any difference. Scenes: the demo and feature goldens, rendered by the reference pipeline,
// grouped by feature family (unlit, lit, textured); the spec profile.
#include <algorithm>
#include <map>

#include "bench/lib/experiments.hpp"
#include "bench/lib/goldens.hpp"
#include "oracles/judge.hpp"
#include "pipeline/render.hpp"

namespace rasterproof::bench {

Section specialisation(const Options& o) {
  Section s;
  s.id = "specialisation";
  s.title = "Model only what a scene needs: the specialised judge against the general one";
  s.command = o.command(s.id);
  std::vector<GoldenScene> goldens;
  if (!golden_scenes(o.goldens, goldens, s.skipped)) return s;
  const Budget b = o.scene_budget();
  const oracles::PrecisionProfile p = oracles::spec_profile();
  struct Sum {
    std::size_t scenes = 0, differ = 0;
    double render = 0, specialised = 0, general = 0;
    std::vector<double> ratios;
  };
  std::map<std::string, Sum> fam;
  Plot pl;
  pl.file = "specialisation.svg";
  pl.title = "Judge time per golden: specialised against general (every pixel's envelope)";
  pl.x_label = "specialised judge (ms)";
  pl.y_label = "general judge (ms)";
  pl.log_x = pl.log_y = true;
  std::map<std::string, Series> series;
  double lo = 1e300, hi = 0;
  for (const auto& g : goldens) {
    if (g.name.rfind("demos/", 0) != 0 && g.name.rfind("features/", 0) != 0) continue;
    const scene::Scene& sc = g.scene;
    const image::Framebuffer fb = pipeline::render(sc);
    oracles::Verdict vs, vg;
    const double ms_s = median_ms([&] { vs = oracles::judge(sc, fb, &fb, p, oracles::EnvelopeWidths::recorded); }, b);
    const double ms_g = median_ms([&] { vg = oracles::judge(sc, fb, &fb, p, oracles::EnvelopeWidths::full); }, b);
    const double ms_r = median_ms([&] { (void)pipeline::render(sc); }, b);
    const std::string f(oracles::family_name(vs.family));
    Sum& sum = fam[f];
    ++sum.scenes;
    sum.differ += vs.violation != vg.violation || vs.exact != vg.exact;
    sum.render += ms_r, sum.specialised += ms_s, sum.general += ms_g;
    sum.ratios.push_back(ms_g / ms_s);
    auto& sr = series[f];
    sr.name = f, sr.joined = false;
    sr.points.push_back({ms_s, ms_g, ""});
    lo = std::min(lo, ms_s), hi = std::max(hi, ms_s);
  }
  s.about =
      "The demo and feature goldens under the spec profile, each rendered by the reference pipeline and judged "
      "twice: specialised (the fast pass's histories, Phong-lit and textured fragments as the instance where "
      "it holds the target's value, the rgba8 loop, the full envelope only where they cannot decide) and general "
      "(every covered pixel's whole envelope, every feature the scene's "
      "draws use). Both must give the same verdict. Times: the median of repeated runs; per feature family.";
  Table t;
  t.title = "Specialised and general judge, per feature family";
  t.columns = {"family",
               "scenes",
               "render, total (ms)",
               "specialised judge, total (ms)",
               "general judge, total (ms)",
               "general / specialised, total",
               "general / specialised, median scene",
               "verdicts that differ"};
  for (auto& [f, sum] : fam) {
    t.rows.push_back({f, std::uint64_t(sum.scenes), sum.render, sum.specialised, sum.general,
                      sum.general / sum.specialised, median(sum.ratios), std::uint64_t(sum.differ)});
    if (sum.differ)
      s.findings.push_back(f + ": the specialised and the general judge differ on " + std::to_string(sum.differ) +
                           " scenes (a defect of the specialisation)");
  }
  for (auto& [f, sr] : series) pl.series.push_back(sr);
  if (hi > 0) pl.series.push_back({"equal time", {{lo, lo, ""}, {hi, hi, ""}}, true});
  s.tables.push_back(t);
  s.plots.push_back(pl);
  return s;
}

}  // namespace rasterproof::bench
