// The envelope's tightness per feature family (docs/oracles.md, "Envelope width") over a set of
// scenes judged on a target: `envelope_width TARGET PROFILE SET`. SET is a suite folder (every
// scene under it, gate/suite.hpp) or `generated:DIST:N[:SEED]` (a campaign's cases SEED ..
// SEED + N - 1 of distribution DIST, fuzz/campaign_scene.hpp); PROFILE is `target` (the
// target's own), `spec` or `reference`. Each scene is rendered once and judged twice, with the
// widths the judge records and with every pixel's envelope evaluated (oracles::EnvelopeWidths).
// Prints a line per family and one for all, tab-separated: family, covered pixels, tight
// pixels (recorded), tight pixels (full), and the covered pixels the recorded widths measure
// (the covered pixels less those decided from an instance's own codes, which are unmeasured:
// docs/oracles.md); then "# scenes N judged J skipped K". With `--scenes` (a fifth argument)
// each judged scene's own line comes first: "scene", its name, its family and the same four
// counts, so the scenes that keep a family wide can be found.
#include <cstdio>
#include <exception>
#include <map>
#include <string>
#include <vector>

#include "bench/target_args.hpp"
#include "fuzz/campaign_scene.hpp"
#include "gate/suite.hpp"
#include "oracles/judge.hpp"
#include "scene/json.hpp"
#include "targets/target.hpp"

namespace {

using namespace rasterproof;

struct Count {
  std::uint64_t covered = 0, tight_recorded = 0, tight_full = 0, measured = 0;
};

struct Tally {
  std::map<std::string, Count> by_family;
  std::size_t scenes = 0, judged = 0, skipped = 0;
  bool per_scene = false;

  void add(targets::Target& t, const oracles::PrecisionProfile& p, const scene::Scene& s) {
    ++scenes;
    targets::RenderResult rr;
    try {
      rr = t.render(s);
    } catch (const std::exception& e) {
      rr.status = targets::RenderStatus::target_error;
    }
    if (!rr.ok()) {
      ++skipped;
      return;
    }
    const oracles::Verdict rec = oracles::judge(s, rr.fb, nullptr, p);
    const oracles::Verdict full = oracles::judge(s, rr.fb, nullptr, p, oracles::EnvelopeWidths::full);
    ++judged;
    for (const char* f : {"all", ""}) {
      Count& c = by_family[*f ? f : std::string(oracles::family_name(rec.family))];
      c.covered += full.covered, c.tight_recorded += rec.tight, c.tight_full += full.tight;
      c.measured += rec.covered;
    }
    if (per_scene)
      std::printf("scene\t%s\t%s\t%llu\t%llu\t%llu\t%llu\n", s.name.c_str(),
                  std::string(oracles::family_name(rec.family)).c_str(), (unsigned long long)full.covered,
                  (unsigned long long)rec.tight, (unsigned long long)full.tight, (unsigned long long)rec.covered);
  }
};

// The scenes of a suite folder, each loaded and added; one that does not load counts as skipped.
bool add_suite(const std::string& root, targets::Target& t, const oracles::PrecisionProfile& p, Tally& tally) {
  gate::Suite suite;
  std::vector<std::string> errors;
  if (!gate::load_suite(root, suite, errors)) {
    for (const std::string& e : errors) std::fprintf(stderr, "envelope_width: %s\n", e.c_str());
    return false;
  }
  for (const gate::SuiteCase& c : suite.cases) {
    scene::LoadResult lr = scene::load_scene_file(c.path);
    if (lr.ok())
      tally.add(t, p, *lr.scene);
    else
      ++tally.scenes, ++tally.skipped;
  }
  return true;
}

// `generated:DIST:N[:SEED]`: the campaign's cases of DIST from SEED (default 1).
bool add_generated(const std::string& spec, targets::Target& t, const oracles::PrecisionProfile& p, Tally& tally) {
  const std::size_t a = spec.find(':'), b = spec.find(':', a + 1), c = spec.find(':', b + 1);
  if (b == std::string::npos) return false;
  const std::string dist = spec.substr(a + 1, b - a - 1);
  const std::uint64_t n = std::stoull(spec.substr(b + 1, c - b - 1));
  const std::uint64_t seed = c == std::string::npos ? 1 : std::stoull(spec.substr(c + 1));
  for (std::uint64_t k = 0; k < n; ++k) {
    scene::Scene s = fuzz::campaign_scene(seed + k, dist);
    s.name = "generated:" + dist + ":" + std::to_string(seed + k) + " (" + s.name + ")";
    tally.add(t, p, s);
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  const bool per_scene = argc == 5 && std::string(argv[4]) == "--scenes";
  if (argc != 4 && !per_scene) {
    std::fprintf(stderr,
                 "usage: envelope_width TARGET target|spec|reference SUITE-DIR|generated:DIST:N[:SEED] [--scenes]\n");
    return 2;
  }
  std::unique_ptr<targets::Target> t;
  oracles::PrecisionProfile p;
  if (const int rc = bench::target_and_profile("envelope_width", argv[1], argv[2], t, p)) return rc;
  Tally tally;
  tally.per_scene = per_scene;
  const std::string set = argv[3];
  const bool ok = set.rfind("generated:", 0) == 0 ? add_generated(set, *t, p, tally) : add_suite(set, *t, p, tally);
  if (!ok) {
    std::fprintf(stderr, "envelope_width: cannot read the set %s\n", set.c_str());
    return 2;
  }
  for (const auto& [family, c] : tally.by_family)
    std::printf("%s\t%llu\t%llu\t%llu\t%llu\n", family.c_str(), (unsigned long long)c.covered,
                (unsigned long long)c.tight_recorded, (unsigned long long)c.tight_full, (unsigned long long)c.measured);
  std::printf("# scenes %zu judged %zu skipped %zu\n", tally.scenes, tally.judged, tally.skipped);
  return 0;
}
