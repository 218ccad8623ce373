// What the oracle must conclude on the hard cases (goldens/hard, docs/gate.md "The hard
// cases"): each manifest entry's `expect`, checked against the oracle's own per-sample coverage
// verdicts (classify over SceneOracle::prims, the framebuffer's pixel centres).
//
// - `coverage` (scenes whose triangles lie in the view volume, with exact binary32 window
//   positions): under the reference profile the number of (triangle, pixel) pairs that MUST be
//   covered equals `must` and those that MAY equals `may` (or, for triangles the oracle clips
//   at its guard band, the model's count `covered` lies between MUST and MUST + MAY, with at most
//   `may_at_most` MAY) (counts from the generator's own exact
//   model, scripts/make-golden-hard.py `coverage_model`: snapping to 1/256 px with round half to
//   even and the top-left rule, docs/tolerances.md); no pixel gets more than `max_per_pixel`
//   triangles; in the rectangle `exactly_once` [x0, y0, x1, y1) each pixel is covered by exactly
//   one triangle (primsrast.adoc §Basic Polygon Rasterization: a sample on a shared edge goes to
//   exactly one), and under the spec profile by at most one MUST and at least one MUST or MAY.
//   Under the spec profile every pixel's reference count lies between its MUST count and its
//   MUST + MAY count (the reference pipeline is one conformant device: docs/oracles.md).
// - `wild`: some primitive is wild (MAY everywhere, any value: NaN / Inf positions,
//   docs/spec-rules.md §0; w too small to clip in binary32, docs/tolerances.md
//   kIndeterminateClipW), under both profiles.
// - `reference`, `lavapipe`: "pass", or "known failure: ID" with ID a docs/known-failures.md
//   entry (the gate tests check those against the baseline); `catches`: {profile: [fault]} with
//   known profiles (gate_hard.sh injects the faults).
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "oracles/envelope.hpp"
#include "oracles/geometry.hpp"
#include "oracles/profile.hpp"
#include "scene/json.hpp"

namespace {

namespace fs = std::filesystem;
using namespace rasterproof;

const fs::path kHard = fs::path(RASTERPROOF_SOURCE_DIR) / "goldens" / "hard";

nlohmann::json manifest() {
  std::ifstream in(kHard / "manifest.json");
  return nlohmann::json::parse(in);
}

struct Counts {
  std::uint32_t w = 0, h = 0;
  std::vector<int> must, may;  // per pixel
  bool wild = false;
  int at(const std::vector<int>& v, int x, int y) const { return v[std::size_t(y) * w + std::size_t(x)]; }
};

Counts count(const scene::Scene& s, const oracles::PrecisionProfile& p) {
  oracles::SceneOracle o(s, p);
  Counts c;
  c.w = s.framebuffer.width, c.h = s.framebuffer.height;
  c.must.assign(std::size_t(c.w) * c.h, 0);
  c.may.assign(std::size_t(c.w) * c.h, 0);
  oracles::CoverageStats st;
  for (const oracles::Prim& t : o.prims()) {
    c.wild = c.wild || t.wild;
    const oracles::PixelBox b = t.bbox.meet({0, 0, std::int32_t(c.w), std::int32_t(c.h)});
    for (std::int32_t y = b.y0; y < b.y1; ++y)
      for (std::int32_t x = b.x0; x < b.x1; ++x) {
        const oracles::Cover v = oracles::classify(t, x, y, p, st).cover;
        if (v == oracles::Cover::must) ++c.must[std::size_t(y) * c.w + std::size_t(x)];
        if (v == oracles::Cover::may) ++c.may[std::size_t(y) * c.w + std::size_t(x)];
      }
  }
  return c;
}

long sum(const std::vector<int>& v) {
  long n = 0;
  for (int k : v) n += k;
  return n;
}

TEST(HardCorpus, ManifestNamesAFamilyAndAnExpectationForEveryScene) {
  const nlohmann::json m = manifest();
  ASSERT_TRUE(m.contains("scenes"));
  std::map<std::string, int> families;
  for (const auto& [name, e] : m["scenes"].items()) {
    SCOPED_TRACE(name);
    EXPECT_TRUE(fs::exists(kHard / (name + ".json")));
    ASSERT_TRUE(e.contains("family") && e["family"].is_string() && !e["family"].get<std::string>().empty());
    ++families[e["family"].get<std::string>()];
    ASSERT_TRUE(e.contains("expect") && e["expect"].is_object());
    for (const char* target : {"reference", "lavapipe"}) {
      ASSERT_TRUE(e["expect"].contains(target));
      const std::string v = e["expect"][target].get<std::string>();
      EXPECT_TRUE(v == "pass" || v.rfind("known failure: ", 0) == 0) << target << ": " << v;
    }
    EXPECT_EQ(e["expect"]["reference"], "pass");  // the reference pipeline is conformant
    if (e["expect"].contains("catches"))
      for (const auto& [profile, faults] : e["expect"]["catches"].items()) {
        oracles::PrecisionProfile p;
        EXPECT_TRUE(oracles::profile_by_name(profile, 8, p)) << "expect.catches: unknown profile " << profile;
        EXPECT_TRUE(faults.is_array() && !faults.empty()) << profile;
      }
    const scene::LoadResult r = scene::load_scene_file(kHard / (name + ".json"));
    EXPECT_TRUE(r.ok()) << (r.errors.empty() ? "" : r.errors.front().str());
  }
  // The families, each with at least one scene.
  for (const char* f : {"needle", "fixed-point-range", "bbox-32-64-switch", "pixel-centres", "subpixel-boundaries",
                        "fan", "near-collinear", "w-near-zero", "z-fighting", "near-far-range", "texcoord-range",
                        "texcoord-boundaries", "lighting-extremes", "alpha-extremes", "nonfinite"})
    EXPECT_GE(families[f], 1) << f;
}

TEST(HardCorpus, OracleCoverageIsWhatTheExactModelSays) {
  const nlohmann::json m = manifest();
  int checked = 0;
  for (const auto& [name, e] : m["scenes"].items()) {
    if (!e["expect"].contains("coverage")) continue;
    SCOPED_TRACE(name);
    const nlohmann::json& x = e["expect"]["coverage"];
    const scene::LoadResult r = scene::load_scene_file(kHard / (name + ".json"));
    ASSERT_TRUE(r.ok());
    const Counts ref = count(*r.scene, oracles::reference_profile());
    const Counts spec = count(*r.scene, oracles::spec_profile());
    if (x.contains("must")) {
      EXPECT_EQ(sum(ref.must), x["must"].get<long>());
      EXPECT_EQ(sum(ref.may), x["may"].get<long>());
    } else {  // clipped at the oracle's guard band: its new vertices' snapping latitude
      EXPECT_LE(sum(ref.must), x["covered"].get<long>());
      EXPECT_GE(sum(ref.must) + sum(ref.may), x["covered"].get<long>());
      EXPECT_LE(sum(ref.may), x["may_at_most"].get<long>());
    }
    EXPECT_LE(*std::max_element(ref.must.begin(), ref.must.end()), x["max_per_pixel"].get<int>());
    int outside = 0;
    for (std::uint32_t y = 0; y < ref.h; ++y)
      for (std::uint32_t xx = 0; xx < ref.w; ++xx) {
        const int n = ref.at(ref.must, int(xx), int(y));
        const int lo = spec.at(spec.must, int(xx), int(y)), hi = lo + spec.at(spec.may, int(xx), int(y));
        if (n < lo || n > hi) {
          if (outside++ < 5)
            ADD_FAILURE() << "pixel (" << xx << "," << y << "): reference " << n << " not in the spec's [" << lo << ", "
                          << hi << "]";
        }
      }
    EXPECT_EQ(outside, 0);
    if (x.contains("exactly_once")) {
      const auto q = x["exactly_once"].get<std::vector<int>>();
      ASSERT_EQ(q.size(), 4u);
      int bad = 0;
      for (int y = q[1]; y < q[3]; ++y)
        for (int xx = q[0]; xx < q[2]; ++xx) {
          const bool ref_once = ref.at(ref.must, xx, y) == 1 && ref.at(ref.may, xx, y) == 0;
          const int sm = spec.at(spec.must, xx, y), sy = spec.at(spec.may, xx, y);
          if (!ref_once || sm > 1 || sm + sy < 1) {
            if (bad++ < 5)
              ADD_FAILURE() << "pixel (" << xx << "," << y << "): reference MUST " << ref.at(ref.must, xx, y) << " MAY "
                            << ref.at(ref.may, xx, y) << ", spec MUST " << sm << " MAY " << sy;
          }
        }
      EXPECT_EQ(bad, 0);
    }
    ++checked;
  }
  EXPECT_GE(checked, 20);
}

TEST(HardCorpus, WildPrimitivesWhereExpected) {
  const nlohmann::json m = manifest();
  int checked = 0;
  for (const auto& [name, e] : m["scenes"].items()) {
    if (!e["expect"].value("wild", false)) continue;
    SCOPED_TRACE(name);
    const scene::LoadResult r = scene::load_scene_file(kHard / (name + ".json"));
    ASSERT_TRUE(r.ok());
    for (const oracles::PrecisionProfile& p : {oracles::reference_profile(), oracles::spec_profile()}) {
      const Counts c = count(*r.scene, p);
      EXPECT_TRUE(c.wild);
      // wild: MAY at every pixel
      EXPECT_EQ(*std::min_element(c.may.begin(), c.may.end()) > 0, true);
    }
    ++checked;
  }
  EXPECT_GE(checked, 2);
}

}  // namespace
