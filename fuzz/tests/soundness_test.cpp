// Oracle soundness over the named distributions: the clean reference render of a generated
// scene is never judged a violation, under the `reference` and the `spec` profile. One test per
// distribution (RASTERPROOF_SOUNDNESS_CASES scenes each: 2000 in the default suite, 20000 in the
// `slow` one, the mixture 2000 / 100000; the mixture and the skipped distributions: see gen_for).
// A failure prints the seed and the scene; with
// RASTERPROOF_SHRINK_OUT=DIR it also shrinks the scene (RapidCheck's shrink tree, keeping a
// candidate while it still is a violation) and writes DIR/<distribution>-<seed>.json.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>

#include "fuzz/generators/scene_gen.hpp"
#include "oracles/judge.hpp"
#include "pipeline/render.hpp"
#include "scene/json.hpp"
#include "scene/validate.hpp"

#ifndef RASTERPROOF_SOUNDNESS_CASES
#define RASTERPROOF_SOUNDNESS_CASES 2000
#endif
#ifndef RASTERPROOF_SOUNDNESS_MIXTURE_CASES
#define RASTERPROOF_SOUNDNESS_MIXTURE_CASES 2000
#endif

namespace rasterproof::fuzz {
namespace {

// The mixture here is the sound one (fuzz::sound_mixture_distributions()); the distributions
// with open findings are skipped unless RASTERPROOF_SOUNDNESS_ALL is set.
rc::Gen<GeneratedScene> gen_for(Distribution d) {
  return d == Distribution::mixture ? gen_mixture(sound_mixture_distributions()) : gen_generated(d);
}

bool has_open_finding(Distribution d) {
  const auto& v = distributions_with_open_findings();
  return std::find(v.begin(), v.end(), d) != v.end();
}

int cases_for(Distribution d) {
  if (const char* c = std::getenv("RASTERPROOF_SOUNDNESS_CASES"); c && std::atoi(c) > 0) return std::atoi(c);
  return d == Distribution::mixture ? RASTERPROOF_SOUNDNESS_MIXTURE_CASES : RASTERPROOF_SOUNDNESS_CASES;
}

// Whether the clean render is a violation under either profile (the verdict in *out).
bool violated(const scene::Scene& s, oracles::Verdict* out = nullptr) {
  if (!scene::validate(s).empty()) return false;
  const image::Framebuffer fb = pipeline::render(s);
  for (const oracles::PrecisionProfile& p : {oracles::reference_profile(), oracles::spec_profile()}) {
    oracles::Verdict v = oracles::judge(s, fb, &fb, p);
    if (v.violation) {
      if (out) *out = std::move(v);
      return true;
    }
  }
  return false;
}

// The same failure: a violation under the same profile with the same first reason.
struct Signature {
  std::string profile;
  oracles::Reason reason;
};

bool same_failure(const scene::Scene& s, const Signature& sig) {
  oracles::Verdict v;
  return violated(s, &v) && v.profile == sig.profile && v.violations.front().reason == sig.reason;
}

// A draw as a non-indexed list of its primitives (strip and fan order kept, provoking vertex
// first), so single primitives can be removed.
scene::Draw as_list(const scene::Draw& d) {
  std::vector<std::uint32_t> refs;
  if (d.indices) refs = *d.indices;
  else
    for (std::uint32_t k = 0; k < d.vertices.position.size(); ++k) refs.push_back(k);
  std::vector<std::uint32_t> order;
  const std::size_t n = refs.size();
  switch (d.topology) {
    case scene::Topology::triangle_strip:
      for (std::size_t i = 0; i + 2 < n; ++i)
        order.insert(order.end(), {refs[i], refs[i + 1 + i % 2], refs[i + 2 - i % 2]});
      break;
    case scene::Topology::triangle_fan:
      for (std::size_t i = 1; i + 1 < n; ++i) order.insert(order.end(), {refs[i], refs[i + 1], refs[0]});
      break;
    case scene::Topology::line_strip:
      for (std::size_t i = 0; i + 1 < n; ++i) order.insert(order.end(), {refs[i], refs[i + 1]});
      break;
    default: order = refs;
  }
  scene::Draw out = d;
  out.indices.reset();
  if (scene::is_triangle(d.topology)) out.topology = scene::Topology::triangle_list;
  else if (scene::is_line(d.topology)) out.topology = scene::Topology::line_list;
  auto pick = [&](auto& dst, const auto& src) {
    dst.clear();
    if (!src.empty())
      for (auto r : order) dst.push_back(src[r]);
  };
  pick(out.vertices.position, d.vertices.position), pick(out.vertices.color, d.vertices.color);
  pick(out.vertices.normal, d.vertices.normal), pick(out.vertices.uv, d.vertices.uv);
  pick(out.vertices.world_position, d.vertices.world_position);
  return out;
}

template <class V>
void erase_range(V& v, std::size_t at, std::size_t n) {
  if (v.size() >= at + n) v.erase(v.begin() + std::ptrdiff_t(at), v.begin() + std::ptrdiff_t(at + n));
}

// Shrinks a failing scene: RapidCheck's shrink tree first, then structural passes (drop draws,
// expand to lists and drop primitives, drop lights and state blocks) while the failure stays.
scene::Scene shrink_violation(std::uint64_t seed, Distribution d, const Signature& sig) {
  rc::Shrinkable<GeneratedScene> cur = gen_for(d)(rc::Random(seed), 50);
  for (bool progress = true; progress;) {
    progress = false;
    auto shrinks = cur.shrinks();
    for (auto next = shrinks.next(); next; next = shrinks.next())
      if (same_failure(next->value().scene, sig)) {
        cur = *next, progress = true;
        break;
      }
  }
  scene::Scene s = cur.value().scene;
  auto attempt = [&](scene::Scene t) {
    if (!same_failure(t, sig)) return false;
    s = std::move(t);
    return true;
  };
  for (bool progress = true; progress;) {
    progress = false;
    for (std::size_t i = 0; i < s.draws.size() && s.draws.size() > 1; ++i) {
      scene::Scene t = s;
      t.draws.erase(t.draws.begin() + std::ptrdiff_t(i));
      if (attempt(std::move(t))) progress = true, --i;
    }
    for (std::size_t i = 0; i < s.draws.size(); ++i) {
      if (s.draws[i].indices || s.draws[i].topology != scene::Topology::triangle_list) {
        scene::Scene t = s;
        t.draws[i] = as_list(s.draws[i]);
        if (t.draws[i].topology == scene::Topology::point_list || t.draws[i].topology == scene::Topology::line_list ||
            t.draws[i].topology == scene::Topology::triangle_list)
          progress = attempt(std::move(t)) || progress;
      }
      const scene::Draw& dr = s.draws[i];
      if (dr.indices) continue;
      const std::size_t per = std::size_t(scene::vertices_per_primitive(dr.topology));
      if ((dr.topology != scene::Topology::triangle_list && dr.topology != scene::Topology::line_list &&
           dr.topology != scene::Topology::point_list))
        continue;
      for (std::size_t k = 0; s.draws[i].vertices.position.size() > per && k * per < s.draws[i].vertices.position.size(); ++k) {
        scene::Scene t = s;
        scene::Vertices& v = t.draws[i].vertices;
        erase_range(v.position, k * per, per), erase_range(v.color, k * per, per), erase_range(v.normal, k * per, per);
        erase_range(v.uv, k * per, per), erase_range(v.world_position, k * per, per);
        if (attempt(std::move(t))) progress = true, --k;
      }
    }
    for (std::size_t i = 0; i < s.lights.size() && s.lights.size() > 1; ++i) {
      scene::Scene t = s;
      t.lights.erase(t.lights.begin() + std::ptrdiff_t(i));
      if (attempt(std::move(t))) progress = true, --i;
    }
    for (std::size_t i = 0; i < s.draws.size(); ++i) {
      const auto edits = std::array<void (*)(scene::Draw&), 8>{
          [](scene::Draw& x) { x.state.blend.reset(); },
          [](scene::Draw& x) { x.state.stencil.reset(); },
          [](scene::Draw& x) { x.state.alpha_test.reset(); },
          [](scene::Draw& x) { x.state.depth.reset(); },
          [](scene::Draw& x) { x.texture.reset(); },
          [](scene::Draw& x) { x.shading.reset(); },
          [](scene::Draw& x) { x.vertices.color.clear(); },
          [](scene::Draw& x) { x.state.write_mask = {}; }};
      for (auto edit : edits) {
        scene::Scene t = s;
        edit(t.draws[i]);
        if (!(t == s)) progress = attempt(std::move(t)) || progress;
      }
    }
    for (int k = 0; k < 2; ++k) {
      scene::Scene t = s;
      if (k == 0) t.scissor.reset();
      else t.viewport.reset();
      if (!(t == s)) progress = attempt(std::move(t)) || progress;
    }
  }
  // Tidy: what no draw refers to any more.
  {
    scene::Scene t = s;
    std::set<std::string> tex, smp, mat;
    bool lit = false;
    for (scene::Draw& dr : t.draws) {
      if (dr.texture) tex.insert(dr.texture->texture), smp.insert(dr.texture->sampler);
      if (dr.shading) mat.insert(dr.shading->material), lit = lit || dr.shading->model != scene::ShadingModel::unlit;
      const bool positional = dr.texture && dr.texture->projector.type != scene::ProjectorType::uv;
      if (!dr.shading && !positional) dr.vertices.world_position.clear(), dr.vertices.normal.clear();
      if (!dr.texture) dr.vertices.uv.clear();
    }
    std::erase_if(t.textures, [&](const auto& e) { return !tex.count(e.first); });
    std::erase_if(t.samplers, [&](const auto& e) { return !smp.count(e.first); });
    std::erase_if(t.materials, [&](const auto& e) { return !mat.count(e.first); });
    if (!lit) t.lights.clear();
    attempt(std::move(t));
  }
  s.name = "soundness-" + std::string(distribution_name(d)) + "-" + std::to_string(seed);
  return s;
}

class Soundness : public ::testing::TestWithParam<Distribution> {};

TEST_P(Soundness, CleanReferenceIsNeverAViolation) {
  const Distribution dist = GetParam();
  if (has_open_finding(dist) && !std::getenv("RASTERPROOF_SOUNDNESS_ALL"))
    GTEST_SKIP() << distribution_name(dist) << " has open oracle findings (docs/properties.md, \"Known open findings\"); "
                 << "RASTERPROOF_SOUNDNESS_ALL=1 runs it";
  const int n = cases_for(dist);
  const auto t0 = std::chrono::steady_clock::now();
  int failures = 0, judged = 0;
  for (std::uint64_t seed = 1; seed <= std::uint64_t(n) && failures < 3; ++seed) {
    const GeneratedScene g = gen_for(dist)(rc::Random(seed), 50).value();
    ASSERT_TRUE(scene::validate(g.scene).empty()) << seed;
    ++judged;
    oracles::Verdict v;
    if (violated(g.scene, &v)) {
      ++failures;
      const oracles::Violation& x = v.violations.front();
      std::string where;
      if (const char* dir = std::getenv("RASTERPROOF_SHRINK_OUT")) {
        std::filesystem::create_directories(dir);
        where = std::string(dir) + "/" + std::string(distribution_name(dist)) + "-" + std::to_string(seed) + ".json";
        std::ofstream(where) << scene::to_json_string(shrink_violation(seed, dist, {v.profile, x.reason})) << "\n";
      }
      ADD_FAILURE() << distribution_name(dist) << " seed " << seed << " (drawn by "
                    << distribution_name(g.distribution) << ") profile " << v.profile << ": " << v.violation
                    << " violations, first (" << x.x << "," << x.y << ") " << oracles::reason_name(x.reason)
                    << " draw " << x.draw << " prim " << x.primitive << ": " << x.bound
                    << (where.empty() ? "" : "\n  shrunk scene: " + where) << "\n"
                    << scene::to_json_string(g.scene);
    }
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "[ soundness ] " << distribution_name(dist) << ": " << judged << " scenes, " << failures
            << " violations, " << s << " s\n";
  EXPECT_EQ(judged, failures ? judged : n);
}

// Scenes the distributions once found judged a violation of the clean reference and that the
// oracle's regression set (goldens/regressions/oracle-soundness) does not hold: they stay clean.
TEST(RecordedScenes, StayClean) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::string(RASTERPROOF_SOURCE_DIR) + "/goldens/regressions/fuzz-findings")) {
    if (e.path().extension() != ".json" || e.path().filename() == "manifest.json") continue;
    const auto r = scene::load_scene_file(e.path());
    ASSERT_TRUE(r.ok()) << e.path();
    oracles::Verdict v;
    EXPECT_FALSE(violated(*r.scene, &v)) << e.path() << ": " << v.violation << " violations under " << v.profile;
    ++n;
  }
  EXPECT_GE(n, 3);
}

INSTANTIATE_TEST_SUITE_P(All, Soundness, ::testing::ValuesIn(all_distributions()),
                         [](const ::testing::TestParamInfo<Distribution>& i) {
                           return std::string(distribution_name(i.param));
                         });

}  // namespace
}  // namespace rasterproof::fuzz
