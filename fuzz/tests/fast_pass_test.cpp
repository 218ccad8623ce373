// The judge's fast pass (SceneOracle::fast_band, docs/oracles.md "Speed") against the full
// evaluation, on generated scenes of every distribution: where the pass follows a pixel, its
// single history lies inside one state of evaluate()'s envelope (every channel, depth), so a
// value it accepts the full envelope accepts, and the judge's verdicts are the full judge's.
// It must also follow most pixels of simple scenes, or it is no fast path.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "fuzz/generators/scene_gen.hpp"
#include "oracles/envelope.hpp"
#include "oracles/judge.hpp"
#include "pipeline/render.hpp"
#include "scene/json.hpp"
#include "scene/validate.hpp"

namespace rasterproof::fuzz {
namespace {

int cases() {
  if (const char* c = std::getenv("RASTERPROOF_FAST_PASS_CASES"); c && std::atoi(c) > 0) return std::atoi(c);
  return 150;
}

bool contained(const oracles::FastPixel& f, const oracles::PixelState& s) {
  for (int k = 0; k < 4; ++k)
    if (!(s.color[std::size_t(k)].lo <= f.color(k).lo && f.color(k).hi <= s.color[std::size_t(k)].hi)) return false;
  return s.depth.lo <= f.depth().lo && f.depth().hi <= s.depth.hi;
}

struct Counts {
  std::uint64_t pixels = 0, single = 0, pending = 0, pending2 = 0, alternatives = 0, outside = 0, differ = 0;
  std::uint64_t lit_instances = 0;  // EnvelopeStats::fast_lit_instances of the first kernel's passes
  std::uint64_t tex_instances = 0;  // ... fast_tex_instances
  std::uint64_t cut_fragments = 0;  // ... fast_cut_fragments
};

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_pixel(const oracles::FastPixel& a, const oracles::FastPixel& b) {
  if (a.single != b.single || !a.same_bookkeeping(b)) return false;
  if (!a.single && a.pending() == 0) return true;  // evaluate() decides it: the history is not used
  for (int k = 0; k < 4; ++k)
    if (!same_bits(a.clo[std::size_t(k)], b.clo[std::size_t(k)]) ||
        !same_bits(a.chi[std::size_t(k)], b.chi[std::size_t(k)]))
      return false;
  return same_bits(a.zlo, b.zlo) && same_bits(a.zhi, b.zhi);
}

std::string describe(const oracles::FastPixel& f) {
  std::ostringstream o;
  o << (f.single ? "" : f.pending() == 2 ? "two pending MAY " : f.pending() == 1 ? "pending MAY " : "not followed ");
  for (int k = 0; k < 4; ++k) o << "rgba"[k] << " [" << f.clo[std::size_t(k)] << ", " << f.chi[std::size_t(k)] << "] ";
  o << "depth [" << f.zlo << ", " << f.zhi << "]";
  return o.str();
}

// The kernels this CPU runs (envelope.hpp, KernelIsa): the baseline, and AVX2 where it has it.
std::vector<oracles::KernelIsa> kernels() {
  std::vector<oracles::KernelIsa> k{oracles::KernelIsa::baseline};
  if (oracles::kernel_isa_available(oracles::KernelIsa::avx2)) k.push_back(oracles::KernelIsa::avx2);
  return k;
}

// Restores the kernel in use at the end of a scope.
struct KernelScope {
  oracles::KernelIsa saved = oracles::kernel_isa();
  ~KernelScope() { oracles::set_kernel_isa(saved); }
};

// Every followed pixel of scene s under profile p; the first offender is reported. The pass
// runs with every kernel this CPU has: the first one's histories are checked against the
// envelope, every other's must be the first's, bit for bit. `hint`: the target colours the pass
// aims at (SceneOracle::set_fast_hint), or none.
void check_scene(const scene::Scene& s, const oracles::PrecisionProfile& p, Counts& n, const std::string& what,
                 const std::uint8_t* hint = nullptr) {
  KernelScope keep;
  oracles::SceneOracle o(s, p);
  o.set_fast_hint(hint);
  std::vector<oracles::FastPixel> band, other;
  const std::int32_t W = std::int32_t(s.framebuffer.width), H = std::int32_t(s.framebuffer.height);
  const std::vector<oracles::KernelIsa> isas = kernels();
  for (std::int32_t y0 = 0; y0 < H; y0 += oracles::kEnvelopeTile) {
    oracles::set_kernel_isa(isas[0]);
    const std::uint64_t lit = o.envelope_stats.fast_lit_instances, tex = o.envelope_stats.fast_tex_instances,
                        cut = o.envelope_stats.fast_cut_fragments;
    o.fast_band(y0, band);
    n.lit_instances += o.envelope_stats.fast_lit_instances - lit;
    n.tex_instances += o.envelope_stats.fast_tex_instances - tex;
    n.cut_fragments += o.envelope_stats.fast_cut_fragments - cut;
    for (std::size_t k = 1; k < isas.size(); ++k) {
      oracles::set_kernel_isa(isas[k]);
      o.fast_band(y0, other);
      for (std::size_t i = 0; i < band.size() && i < other.size(); ++i)
        if (!same_pixel(band[i], other[i]) && n.differ++ == 0)
          ADD_FAILURE() << what << " profile " << p.name << ": pixel (" << i % std::size_t(W) << ","
                        << std::size_t(y0) + i / std::size_t(W)
                        << "): the AVX2 kernel's history differs from the baseline's (" << describe(other[i])
                        << " against " << describe(band[i]) << ")";
    }
    for (std::int32_t y = y0; y < std::min(H, y0 + oracles::kEnvelopeTile); ++y)
      for (std::int32_t x = 0; x < W; ++x) {
        ++n.pixels;
        const oracles::FastPixel& f = band[std::size_t(y - y0) * std::size_t(W) + std::size_t(x)];
        // Followed, or stopped at pending MAY fragments: then every history the judge tries
        // (SceneOracle::fast_histories: without and with one pending fragment; at two pending
        // ones, each alone) must lie inside the envelope.
        oracles::FastPixel scratch[2];
        const oracles::FastPixel* hist[2] = {nullptr, nullptr};
        const int pending = f.single ? 0 : f.pending();
        if (!f.single && pending == 0) continue;
        const int nh = pending ? o.fast_histories(f, x, y, scratch, hist) : 0;
        ++(f.single ? n.single : n.pending);
        n.pending2 += pending == 2;
        n.alternatives += pending == 2 ? std::uint64_t(nh) : std::uint64_t(nh > 0);
        const oracles::PixelEnvelope e = o.evaluate(x, y);
        const auto check = [&](const oracles::FastPixel& h, const char* which) {
          bool in = false;
          for (const auto& st : e.states) in = in || contained(h, st);
          if (!in && n.outside++ == 0) {
            std::ostringstream states;
            for (const auto& st : e.states) {
              states << " {";
              for (std::size_t k = 0; k < 4; ++k)
                states << "rgba"[k] << " [" << st.color[k].lo << ", " << st.color[k].hi << "] ";
              states << "depth [" << st.depth.lo << ", " << st.depth.hi << "]}";
            }
            ADD_FAILURE() << what << " profile " << p.name << ": pixel (" << x << "," << y << ") " << which << " "
                          << describe(h) << " not inside any state of the envelope:" << states.str();
          }
        };
        if (f.single) check(f, "fast history");
        for (int h = 0; h < nh; ++h)
          check(*hist[h], pending == 2    ? "history with one of two pending MAY fragments alone"
                          : hist[h] == &f ? "history without the pending MAY fragment"
                                          : "history with the pending MAY fragment");
      }
  }
}

class FastPass : public ::testing::TestWithParam<Distribution> {};

// The reference pipeline's colours with every fifth pixel's channels moved by one step (up or
// down by the pixel's parity): a hint the instance's codes hold at most pixels and miss at some,
// so that both of the pass's ways of lighting a Phong fragment are checked.
std::vector<std::uint8_t> perturbed_render(const scene::Scene& s) {
  image::Framebuffer fb = pipeline::render(s);
  if (fb.color_format != scene::ColorFormat::rgba8) return {};
  for (std::size_t i = 0; i < fb.pixels(); i += 5)
    for (std::size_t k = 0; k < 4; ++k) {
      std::uint8_t& c = fb.color8[4 * i + k];
      c = (i / 5) % 2 ? std::uint8_t(c == 255 ? 254 : c + 1) : std::uint8_t(c == 0 ? 1 : c - 1);
    }
  return fb.color8;
}

TEST_P(FastPass, HistoriesLieInsideTheEnvelope) {
  const Distribution dist = GetParam();
  Counts n;
  for (std::uint64_t seed = 1; seed <= std::uint64_t(cases()) && n.outside == 0; ++seed) {
    const GeneratedScene g = gen_generated(dist)(rc::Random(seed), 50).value();
    if (!scene::validate(g.scene).empty()) continue;
    // Even seeds: with a hint (the reference's colours, some moved), odd ones without.
    const std::vector<std::uint8_t> hint = seed % 2 == 0 ? perturbed_render(g.scene) : std::vector<std::uint8_t>{};
    for (const auto& p : {oracles::reference_profile(), oracles::spec_profile()})
      check_scene(g.scene, p, n, std::string(distribution_name(dist)) + " seed " + std::to_string(seed),
                  hint.empty() ? nullptr : hint.data());
  }
  std::cout << "[ fast pass ] " << distribution_name(dist) << ": " << n.single << " of " << n.pixels
            << " pixels followed, " << n.pending << " stopped at a MAY fragment (" << n.alternatives
            << " with both histories; " << n.pending2 << " at two), " << n.lit_instances << " Phong fragments lit and "
            << n.tex_instances << " textured ones sampled as the instance"
            << (kernels().size() > 1 ? "; the AVX2 kernel agrees with the baseline's"
                                     : "; AVX2 kernel not checked: this CPU (or build) has no AVX2")
            << "\n";
  EXPECT_EQ(n.outside, 0u);
  EXPECT_EQ(n.differ, 0u);
}

INSTANTIATE_TEST_SUITE_P(Distributions, FastPass, ::testing::ValuesIn(all_distributions()),
                         [](const auto& info) { return std::string(distribution_name(info.param)); });

// A plain Gouraud mesh with depth (the judge benchmark's hard case, smaller): the pass follows
// every pixel a single primitive covers surely, and the verdict is clean with most pixels
// decided by it.
TEST(FastPass, FollowsAPlainMesh) {
  scene::Scene s;
  s.framebuffer.width = s.framebuffer.height = 64;
  s.framebuffer.depth = scene::DepthFormat::d24;
  scene::Draw d;
  const int m = 4;
  for (int j = 0; j <= m; ++j)
    for (int i = 0; i <= m; ++i) {
      d.vertices.position.push_back({float(2.0 * i / m - 1), float(2.0 * j / m - 1), 0.25f + 0.1f * float(i), 1});
      d.vertices.color.push_back({float(i) / m, float(j) / m, 0.5f, 1});
    }
  std::vector<std::uint32_t> idx;
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < m; ++i) {
      const std::uint32_t a = std::uint32_t(j * (m + 1) + i), b = a + 1, c = a + std::uint32_t(m + 1), e = c + 1;
      idx.insert(idx.end(), {a, b, c, c, b, e});
    }
  d.indices = idx;
  d.state.depth = scene::DepthState{};
  s.draws.push_back(d);
  const image::Framebuffer fb = pipeline::render(s);
  for (const auto& p : {oracles::reference_profile(), oracles::spec_profile()}) {
    const oracles::Verdict v = oracles::judge(s, fb, &fb, p);
    EXPECT_EQ(v.violation, 0u) << p.name;
    EXPECT_GT(v.fast_pixels, 64u * 64u * 3 / 4) << p.name;  // edges through pixel centres: evaluate()
    Counts n;
    check_scene(s, p, n, "mesh");
    EXPECT_EQ(n.outside, 0u);
    EXPECT_EQ(n.differ, 0u);
  }
}

// Phong-lit demos (per-sample lighting: point, spot and attenuated lights, Phong and Blinn-Phong
// highlights, a sphere): the pass follows the lit triangles' MUST pixels (FastSetup mode 4,
// FastVaryings), their histories lie inside the envelope, and the judge decides most pixels from
// them with a clean verdict. With the target's colours as the hint, every profile: the
// instance's own codes (fast_phong_point). Without a hint, the spec profiles alone: their
// narrowed varyings lit in intervals (the reference profile's interpolation budget, 2^-48 of
// the values, is below the pass's rounding bound of a double evaluation: evaluate() lights its
// pixels then).
TEST(FastPass, FollowsPhongLitTriangles) {
  for (const char* name : {"shading-phong-n8", "shading-blinn-phong-n32", "shading-spot",
                           "shading-attenuation-quadratic", "shading-sphere-phong", "shading-multiple-lights"}) {
    scene::LoadResult lr =
        scene::load_scene_file(std::string(RASTERPROOF_SOURCE_DIR) + "/goldens/demos/" + name + ".json");
    ASSERT_TRUE(lr.ok()) << name;
    const scene::Scene& s = *lr.scene;
    const image::Framebuffer fb = pipeline::render(s);
    for (const auto& p :
         {oracles::spec_profile(), oracles::with_binary32(oracles::spec_profile()), oracles::reference_profile()}) {
      SCOPED_TRACE(std::string(name) + " " + p.name);
      const oracles::Verdict v = oracles::judge(s, fb, &fb, p);
      EXPECT_EQ(v.violation, 0u);
      EXPECT_GT(v.fast_pixels, fb.pixels() * 3 / 4);
      EXPECT_LT(v.envelope.fragments, fb.pixels() / 4);  // the pixels evaluate() still lights
      const bool narrows = p.name != oracles::reference_profile().name;
      for (const std::uint8_t* hint : {fb.color8.data(), static_cast<const std::uint8_t*>(nullptr)}) {
        if (!hint && !narrows) continue;
        SCOPED_TRACE(hint ? "hint" : "no hint");
        Counts n;
        check_scene(s, p, n, name, hint);
        EXPECT_GT(n.single, fb.pixels() * 3 / 4);
        if (hint) {
          EXPECT_GT(n.lit_instances, fb.pixels() / 3);  // the sphere covers about half the frame
        }
        EXPECT_EQ(n.outside, 0u);
        EXPECT_EQ(n.differ, 0u);
      }
    }
  }
}

// The hard corpus's lighting (shininess 1e4, grazing N.L, a point light on the surface,
// unnormalised, zero and non-finite normals) and every Phong-lit demo, with the reference's
// colours as the hint, some moved: every instance the pass lights lies inside the envelope.
TEST(FastPass, LitInstancesOfHardLightingLieInsideTheEnvelope) {
  std::vector<std::string> names{"hard/light-grazing",
                                 "hard/light-point-on-surface",
                                 "hard/light-shininess-1e4-phong",
                                 "hard/light-unnormalised-normals-phong",
                                 "hard/light-zero-normals",
                                 "hard/nonfinite-uv-normal"};
  for (const auto& f : std::filesystem::directory_iterator(std::string(RASTERPROOF_SOURCE_DIR) + "/goldens/demos"))
    if (f.path().filename().string().rfind("shading-", 0) == 0) names.push_back("demos/" + f.path().stem().string());
  std::uint64_t lit = 0;
  for (const std::string& name : names) {
    scene::LoadResult lr = scene::load_scene_file(std::string(RASTERPROOF_SOURCE_DIR) + "/goldens/" + name + ".json");
    ASSERT_TRUE(lr.ok()) << name;
    const std::vector<std::uint8_t> hint = perturbed_render(*lr.scene);
    for (const auto& p : {oracles::reference_profile(), oracles::spec_profile()}) {
      Counts n;
      check_scene(*lr.scene, p, n, name, hint.data());
      EXPECT_EQ(n.outside, 0u) << name << " " << p.name;
      lit += n.lit_instances;
    }
  }
  EXPECT_GT(lit, 10000u);
}

// Every textured golden (demos, features, the hard corpus's texture coordinates at +-1e6 and on
// texel and mirror boundaries) with the reference's colours as the hint, some moved: every
// instance the pass samples (sample_point: magnified, minified, mipmapped, trilinear) lies inside
// the envelope, and the pass samples most pixels of the demos' magnified quads and many of the
// trilinear ground's.
TEST(FastPass, TexturedInstancesLieInsideTheEnvelope) {
  std::vector<std::string> names;
  for (const char* dir : {"demos", "features", "hard"})
    for (const auto& f : std::filesystem::directory_iterator(std::string(RASTERPROOF_SOURCE_DIR) + "/goldens/" + dir)) {
      const std::string stem = f.path().stem().string();
      if (f.path().extension() == ".json" && (stem.rfind("texture", 0) == 0 || stem.rfind("texcoord", 0) == 0))
        names.push_back(std::string(dir) + "/" + stem);
    }
  ASSERT_GT(names.size(), 20u);
  std::uint64_t sampled = 0, magnified = 0, trilinear = 0;
  for (const std::string& name : names) {
    scene::LoadResult lr = scene::load_scene_file(std::string(RASTERPROOF_SOURCE_DIR) + "/goldens/" + name + ".json");
    ASSERT_TRUE(lr.ok()) << name;
    if (lr.scene->framebuffer.samples > 1) continue;
    const std::vector<std::uint8_t> hint = perturbed_render(*lr.scene);
    if (hint.empty()) continue;
    for (const auto& p : {oracles::reference_profile(), oracles::spec_profile()}) {
      Counts n;
      check_scene(*lr.scene, p, n, name, hint.data());
      EXPECT_EQ(n.outside, 0u) << name << " " << p.name;
      sampled += n.tex_instances;
      if (name == "demos/texture-magnify-linear" || name == "demos/texture-magnify-nearest")
        magnified += n.tex_instances;
      if (name == "demos/texture-trilinear") trilinear += n.tex_instances;
    }
  }
  std::cout << "[ fast pass ] " << names.size() << " textured goldens: " << sampled
            << " fragments sampled as the instance\n";
  // The magnified quads: 64 x 64 pixels, every fifth one's hint moved, two demos, two profiles.
  EXPECT_GT(magnified, 4u * 64 * 64 * 3 / 4);
  // Of 128 x 96 pixels about 8000 are covered; the spec profile's two codes hold the reference's
  // value at most of them (the reference profile's one code less often: its weights round to
  // the 2^-8 grid from the reference's float u, the instance's from the exact one).
  EXPECT_GT(trilinear, 3000u);
}

// Pieces that take their primitive's values (Prim::cut_index: pipeline-perspective's ground cut
// by the near plane, texture-trilinear's cut by the guard band and the near plane): the pass
// follows them with the primitive's weights (FastSetup::cut), their histories lie inside the
// envelope, and the judge decides nearly every pixel from them with a clean verdict, under the
// reference profile and lavapipe's kind (binary32, triangulated polygons).
// The third: pipeline-perspective's ground Phong-lit (shading-phong-n8's light and material, the
// ground's normal up).
TEST(FastPass, FollowsPiecesThatTakeTheirPrimitivesValues) {
  const oracles::PrecisionProfile profiles[] = {
      oracles::reference_profile(), oracles::with_triangulated(oracles::with_binary32(oracles::spec_profile()))};
  const auto demo = [](const std::string& n) {
    return scene::load_scene_file(std::string(RASTERPROOF_SOURCE_DIR) + "/goldens/demos/" + n + ".json");
  };
  for (const std::string name : {"pipeline-perspective", "texture-trilinear", "lit ground"}) {
    scene::LoadResult lr = demo(name == "lit ground" ? "pipeline-perspective" : name);
    ASSERT_TRUE(lr.ok()) << name;
    if (name == "lit ground") {
      const scene::LoadResult lit = demo("shading-phong-n8");
      ASSERT_TRUE(lit.ok());
      lr.scene->lights = lit.scene->lights, lr.scene->materials = lit.scene->materials;
      for (scene::Draw& d : lr.scene->draws) {
        d.shading = lit.scene->draws[0].shading;
        d.vertices.normal.assign(d.vertices.position.size(), {0, 1, 0});
      }
    }
    const image::Framebuffer fb = pipeline::render(*lr.scene);
    const std::vector<std::uint8_t> hint = perturbed_render(*lr.scene);
    ASSERT_FALSE(hint.empty()) << name;
    for (const auto& p : profiles) {
      const oracles::Verdict v = oracles::judge(*lr.scene, fb, &fb, p);
      EXPECT_EQ(v.violation, 0u) << name << " " << p.name;
      Counts n;
      check_scene(*lr.scene, p, n, name, hint.data());
      EXPECT_EQ(n.outside, 0u) << name << " " << p.name;
      EXPECT_EQ(n.differ, 0u) << name << " " << p.name;
      // The ground covers about half of the 64 x 64 (pipeline-perspective) or 128 x 96 pixels.
      EXPECT_GT(n.cut_fragments, 1500u) << name << " " << p.name;
      if (name == "pipeline-perspective") {
        EXPECT_GT(v.fast_pixels, 64u * 64u * 9 / 10) << p.name;
      }
      if (name == "lit ground") {
        EXPECT_GT(n.lit_instances, 1500u) << p.name;
      }
    }
  }
}

// An alpha test (pipeline-alpha-test: alpha from 0 to 1 across the screen, "greater 0.5") is
// decided in the pass for unlit colours: a fragment whose alpha surely fails keeps the pixel's
// state, one whose alpha surely passes is written, the few at 0.5 go to evaluate().
TEST(FastPass, DecidesTheAlphaTest) {
  scene::LoadResult lr =
      scene::load_scene_file(std::string(RASTERPROOF_SOURCE_DIR) + "/goldens/demos/pipeline-alpha-test.json");
  ASSERT_TRUE(lr.ok());
  const image::Framebuffer fb = pipeline::render(*lr.scene);
  for (const auto& p : {oracles::reference_profile(), oracles::spec_profile()}) {
    const oracles::Verdict v = oracles::judge(*lr.scene, fb, &fb, p);
    EXPECT_EQ(v.violation, 0u) << p.name;
    EXPECT_GT(v.fast_pixels, 64u * 64u * 9 / 10) << p.name;
    Counts n;
    check_scene(*lr.scene, p, n, "pipeline-alpha-test");
    EXPECT_EQ(n.outside, 0u) << p.name;
    EXPECT_GT(n.single, 64u * 64u * 9 / 10) << p.name;
  }
}

// A hint the instance's codes miss everywhere (every channel of the reference's colours moved by
// 3 steps, beyond any lit pixel's codes here) falls back to the interval lighting where it
// narrows (the spec profile): the pass follows as many pixels as with no hint, inside the
// envelope.
TEST(FastPass, AMissedHintFallsBackToIntervals) {
  scene::LoadResult lr =
      scene::load_scene_file(std::string(RASTERPROOF_SOURCE_DIR) + "/goldens/demos/shading-sphere-phong.json");
  ASSERT_TRUE(lr.ok());
  const scene::Scene& s = *lr.scene;
  const image::Framebuffer fb = pipeline::render(s);
  std::vector<std::uint8_t> moved = fb.color8;
  for (std::uint8_t& c : moved) c = std::uint8_t(c >= 128 ? c - 3 : c + 3);
  const oracles::PrecisionProfile p = oracles::spec_profile();
  Counts with, without;
  check_scene(s, p, with, "moved hint", moved.data());
  check_scene(s, p, without, "no hint");
  EXPECT_EQ(with.single, without.single);
  EXPECT_EQ(with.lit_instances, 0u);
  EXPECT_EQ(with.outside, 0u);
}

}  // namespace
}  // namespace rasterproof::fuzz
