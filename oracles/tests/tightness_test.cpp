// The envelope's tightness statistic (judge.hpp Verdict::covered / tight, docs/oracles.md
// "Envelope width"): hand-worked scenes with a known envelope, in the rgba8 loop and the
// generic one; both width modes against every pixel's envelope on demo scenes; the family rule;
// the verdict JSON's fields.
#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "oracles/judge.hpp"
#include "oracles/tests/test_scenes.hpp"
#include "pipeline/render.hpp"
#include "scene/features.hpp"
#include "scene/json.hpp"

namespace rasterproof::oracles {
namespace {

// An 8 x 8 pixel square (two triangles on integer coordinates: no pixel centre on an edge) of one
// colour in a 16 x 16 black framebuffer: 64 covered pixels, 192 background. With a stencil
// plane the judge takes its generic loop, without one the rgba8 loop.
scene::Scene flat_square(scene::Vec4 color, bool stencil) {
  scene::Scene s = test::make_scene(16, 16, scene::DepthFormat::none, stencil);
  scene::test::add_rect(s, 4, 4, 12, 12, color);
  return s;
}

TEST(JudgeTightness, QuantisationOfTheFormats) {
  EXPECT_EQ(quantisation_lsb(spec_profile(), scene::ColorFormat::rgba8), 1);
  EXPECT_EQ(quantisation_lsb(reference_profile(), scene::ColorFormat::rgba8), 0);
  EXPECT_EQ(quantisation_lsb(spec_profile(), scene::ColorFormat::rgba32f), 0);
}

// One exact colour: the reference's envelope is the point it rounds to (width 0), the spec's the
// two neighbours of 127.5 (width 1) and the constant's interpolation latitude keeps it there:
// every covered pixel is tight under either profile, in either loop.
TEST(JudgeTightness, FlatSquareIsTightEverywhere) {
  for (bool stencil : {false, true}) {
    const scene::Scene s = flat_square({0.5f, 0.2f, 0.6f, 1}, stencil);
    const image::Framebuffer fb = pipeline::render(s);
    for (const PrecisionProfile& p : {reference_profile(), spec_profile()}) {
      SCOPED_TRACE(p.name + (stencil ? " generic loop" : " rgba8 loop"));
      const Verdict v = judge(s, fb, &fb, p);
      EXPECT_EQ(v.violation, 0u);
      EXPECT_EQ(v.covered, 64u);
      EXPECT_EQ(v.tight, 64u);
      EXPECT_EQ(v.tight_share(), 1.0);
      EXPECT_EQ(v.family, Family::unlit);
      EXPECT_EQ(v.quantisation, quantisation_lsb(p, scene::ColorFormat::rgba8));
    }
  }
}

// Pixels no primitive may cover, or whose fragment leaves exactly the clear value (a square of
// the clear colour under the reference profile), are background: none covered.
TEST(JudgeTightness, BackgroundIsNotCovered) {
  scene::Scene empty = test::make_scene(8, 8);
  const Verdict e = judge(empty, pipeline::render(empty), nullptr, spec_profile());
  EXPECT_EQ(e.covered, 0u);
  EXPECT_EQ(e.tight_share(), 0.0);
  EXPECT_TRUE(to_json(e)["envelope"]["tight_share"].is_null());
  const scene::Scene same = flat_square({0, 0, 0, 1}, false);
  EXPECT_EQ(judge(same, pipeline::render(same), nullptr, reference_profile()).covered, 0u);
}

// A black / white pair of texels magnified over 8 pixels, linear filtering: the spec's 4
// subtexel bits (weights within 1/16) and 1.5 LSB of filter arithmetic make the interior
// pixels' envelope about 16 LSB wide, far above 1 + 1 LSB. Textured family.
// A full-screen triangle of a w x h scene textured by `texels` (a row) with the texture
// coordinates `uv` at its vertices, `replace`, under sampler `sm`.
scene::Scene textured_row(std::uint32_t w, std::uint32_t h, std::vector<scene::Vec4> texels,
                          std::vector<scene::Vec2> uv, const scene::Sampler& sm, bool mipmaps = false) {
  scene::Scene s = test::make_scene(w, h);
  auto& d = test::full(s, 0.5f, {1, 1, 1, 1});
  d.vertices.uv = std::move(uv);
  scene::Texture t;
  t.width = std::uint32_t(texels.size()), t.height = 1;
  scene::TexelData data;
  data.texels = std::move(texels);
  t.source = data;
  if (mipmaps) t.mipmaps = scene::MipmapSource::generate;
  s.textures["t"] = t;
  s.samplers["s"] = sm;
  scene::TextureBinding b;
  b.texture = "t", b.sampler = "s", b.function = scene::TextureFunction::replace;
  d.texture = b;
  return s;
}

scene::Sampler sampler_of(scene::AddressMode a, scene::Filter f, scene::MipMode mip = scene::MipMode::none) {
  scene::Sampler sm;
  sm.address = {a, a};
  sm.mag = sm.min = f;
  sm.mip = mip;
  return sm;
}

scene::Scene linear_ramp() {
  return textured_row(8, 4, {{0, 0, 0, 1}, {1, 1, 1, 1}}, {{-1, 0.5f}, {3, 0.5f}, {-1, 0.5f}},
                      sampler_of(scene::AddressMode::clamp_to_edge, scene::Filter::linear));
}

TEST(JudgeTightness, LinearFilteringUnderTheSpecIsNotTight) {
  const scene::Scene s = linear_ramp();
  const image::Framebuffer fb = pipeline::render(s);
  const Verdict v = judge(s, fb, &fb, spec_profile());
  EXPECT_EQ(v.violation, 0u);
  EXPECT_EQ(v.family, Family::textured);
  EXPECT_EQ(v.covered, 32u);
  EXPECT_LT(v.tight, v.covered);
  EXPECT_GT(v.width_histogram[5] + v.width_histogram[6], 0u);  // 9-16 or 17-64 LSB
}

// A red and a blue triangle sharing the diagonal of an 8 x 8 square, which passes through the
// centres of its 8 pixels: under the spec the snapping latitude leaves the tie undecided there,
// and the tie rule gives the sample to exactly one of them, red or blue (two states, each
// exact), no value between. The width counted is the widest state's, so those pixels are as
// tight as the rest although their hull is 255 LSB wide. (The reference profile decides the tie:
// one state.)
TEST(JudgeTightness, DiscreteStatesCountTheirOwnWidth) {
  scene::Scene s = test::make_scene(16, 16);
  scene::test::add_triangles(s, {{4, 4}, {12, 4}, {12, 12}}, {1, 0, 0, 1});
  scene::test::add_triangles(s, {{4, 4}, {12, 12}, {4, 12}}, {0, 0, 1, 1});
  image::Framebuffer fb = pipeline::render(s);
  for (const PrecisionProfile& p : {reference_profile(), spec_profile()})
    for (const EnvelopeWidths w : {EnvelopeWidths::recorded, EnvelopeWidths::full}) {
      SCOPED_TRACE(p.name + (w == EnvelopeWidths::full ? " full" : " recorded"));
      SceneOracle o(s, p);
      const PixelEnvelope e = o.evaluate(7, 7);
      const bool spec = p.name == spec_profile().name;
      EXPECT_EQ(e.states.size(), spec ? 2u : 1u);
      EXPECT_EQ(e.color[0].width(), spec ? 255 : 0);
      const Verdict v = judge(s, fb, &fb, p, w);
      EXPECT_EQ(v.violation, 0u);
      EXPECT_EQ(v.covered, 64u);
      EXPECT_EQ(v.tight, 64u);
    }
  // A value between the two states (their hull's middle) is a violation.
  const std::size_t i = fb.index(7, 7);
  fb.color8[4 * i + 0] = fb.color8[4 * i + 2] = 128;
  EXPECT_EQ(judge(s, fb, nullptr, spec_profile()).violation, 1u);
}

// Nearest filtering with every pixel centre on a texel boundary of alternating black and white
// texels (u = (x + 1/2) / 8 on 16 texels): each pixel is texel 2x or 2x + 1 (the spec admits
// either where u is on a boundary), so its envelope is two exact states, tight, and a grey
// between them is a violation. With a linear level blend the value is a blend: not discrete.
scene::Scene boundary_checker(scene::MipMode mip) {
  std::vector<scene::Vec4> texels;
  for (int i = 0; i < 16; ++i) texels.push_back(i % 2 ? scene::Vec4{1, 1, 1, 1} : scene::Vec4{0, 0, 0, 1});
  return textured_row(8, 2, std::move(texels), {{0, 0.5f}, {2, 0.5f}, {0, 0.5f}},
                      sampler_of(scene::AddressMode::repeat, scene::Filter::nearest, mip), mip != scene::MipMode::none);
}

TEST(JudgeTightness, NearestTexelAlternativesStayDiscrete) {
  const scene::Scene s = boundary_checker(scene::MipMode::none);
  image::Framebuffer fb = pipeline::render(s);
  const PrecisionProfile p = spec_profile();
  SceneOracle o(s, p);
  const PixelEnvelope e = o.evaluate(3, 1);
  ASSERT_EQ(e.states.size(), 2u);
  EXPECT_EQ(e.color[0].width(), 255);
  const Verdict v = judge(s, fb, &fb, p, EnvelopeWidths::full);
  EXPECT_EQ(v.violation, 0u);
  EXPECT_EQ(v.tight, v.covered);
  // Black and white are each admitted; grey is not.
  const std::size_t i = fb.index(3, 1);
  for (std::uint8_t k : {std::uint8_t(0), std::uint8_t(255)}) {
    fb.color8[4 * i] = fb.color8[4 * i + 1] = fb.color8[4 * i + 2] = k;
    EXPECT_EQ(judge(s, fb, nullptr, p).violation, 0u) << int(k);
  }
  fb.color8[4 * i] = fb.color8[4 * i + 1] = fb.color8[4 * i + 2] = 128;
  EXPECT_EQ(judge(s, fb, nullptr, p).violation, 1u);
  // A linear level blend (lambda near 1: the quad's u steps by 2 texels a pixel) mixes levels:
  // one state, grey admitted where the levels' values span it.
  const scene::Scene blend = boundary_checker(scene::MipMode::linear);
  SceneOracle ob(blend, p);
  EXPECT_EQ(ob.evaluate(3, 1).states.size(), 1u);
}

TEST(JudgeTightness, FamilyOfALitDraw) {
  scene::Scene s = flat_square({1, 1, 1, 1}, false);
  for (scene::Draw& d : s.draws) {
    scene::Shading sh;
    sh.model = scene::ShadingModel::gouraud;
    d.shading = sh;
    d.vertices.normal.assign(d.vertices.position.size(), {0, 0, 1});
  }
  s.lights = {scene::Light{}};
  EXPECT_EQ(family_of(s), Family::lit);
  EXPECT_EQ(family_name(Family::lit), "lit");
  EXPECT_EQ(family_of(linear_ramp()), Family::textured);
  EXPECT_EQ(family_of(test::make_scene(4, 4)), Family::unlit);
}

// Every pixel's envelope evaluated here, independently of the judge: covered where it is not
// the clear state alone, tight where its widest state's widest channel is at most
// quantisation + 1 LSB.
Verdict by_every_envelope(const scene::Scene& s, const PrecisionProfile& p) {
  Verdict v;
  SceneOracle o(s, p);
  const double tight_max = quantisation_lsb(p, s.framebuffer.color) + kTightSlackLsb;
  for (std::int32_t y = 0; y < std::int32_t(s.framebuffer.height); ++y)
    for (std::int32_t x = 0; x < std::int32_t(s.framebuffer.width); ++x) {
      const PixelEnvelope e = o.evaluate(x, y);
      const PixelState& c = o.clear_state();
      bool clear = e.depth.lo == c.depth.lo && e.depth.hi == c.depth.hi && e.stencil == c.stencil;
      const double unit = s.framebuffer.color == scene::ColorFormat::rgba8 ? 1 : 255;
      double w = 0;
      for (std::size_t k = 0; k < 4; ++k) clear &= e.color[k].lo == c.color[k].lo && e.color[k].hi == c.color[k].hi;
      for (const PixelState& st : e.states)
        for (const Iv& ch : st.color) w = std::max(w, ch.width() * unit);
      v.covered += !clear;
      v.tight += !clear && w <= tight_max;
    }
  return v;
}

// Demo scenes (depth, blending, perspective, lighting, texturing, stencil) on the reference's
// image: both width modes count the covered pixels every envelope says, the recorded mode less
// those it decided from an instance's own codes (unmeasured: the magnified texture's, every
// pixel); the full mode's tight pixels are every envelope's, the recorded mode's (fast-pass
// histories: narrower) at least as many among the measured. On the perspective demo under the
// spec the two differ (snapping latitude the fast pass's box-centre histories leave out).
TEST(JudgeTightness, WidthModesAgainstEveryEnvelope) {
  bool differ = false;
  for (const char* name : {"pipeline-zbuffer", "pipeline-blend", "pipeline-perspective", "shading-sphere-gouraud",
                           "texture-magnify-nearest", "pipeline-stencil"}) {
    scene::LoadResult lr =
        scene::load_scene_file(std::string(RASTERPROOF_SOURCE_DIR) + "/goldens/demos/" + name + ".json");
    ASSERT_TRUE(lr.ok()) << name;
    const scene::Scene& s = *lr.scene;
    const image::Framebuffer fb = pipeline::render(s);
    for (const PrecisionProfile& p : {reference_profile(), spec_profile()}) {
      SCOPED_TRACE(std::string(name) + " " + p.name);
      const Verdict want = by_every_envelope(s, p);
      const Verdict full = judge(s, fb, &fb, p, EnvelopeWidths::full);
      const Verdict rec = judge(s, fb, &fb, p);
      EXPECT_GT(want.covered, 0u);
      EXPECT_EQ(full.covered, want.covered);
      EXPECT_EQ(full.tight, want.tight);
      EXPECT_EQ(rec.covered + rec.unmeasured, want.covered);
      EXPECT_EQ(full.unmeasured, 0u);
      if (std::string(name) == "texture-magnify-nearest") {
        EXPECT_EQ(rec.unmeasured, want.covered);
      }
      EXPECT_GE(rec.tight + rec.unmeasured, full.tight);
      EXPECT_EQ(full.exact, rec.exact);
      EXPECT_EQ(full.violation, 0u);
      EXPECT_EQ(to_json(full)["envelope"]["widths"], "full");
      differ |= rec.tight != full.tight;
    }
  }
  EXPECT_TRUE(differ);
}

// family_of follows the scene's features (scene::features: `texture`, `lighting`) on every demo.
TEST(JudgeTightness, FamilyFollowsTheFeaturesOnEveryDemo) {
  std::set<Family> seen;
  for (const auto& f : std::filesystem::directory_iterator(std::string(RASTERPROOF_SOURCE_DIR) + "/goldens/demos")) {
    if (f.path().extension() != ".json" || f.path().filename() == "manifest.json") continue;
    scene::LoadResult lr = scene::load_scene_file(f.path());
    ASSERT_TRUE(lr.ok()) << f.path();
    const scene::FeatureSet fs = scene::features(*lr.scene);
    const Family want = fs.has(scene::Feature::texture)    ? Family::textured
                        : fs.has(scene::Feature::lighting) ? Family::lit
                                                           : Family::unlit;
    EXPECT_EQ(family_of(*lr.scene), want) << f.path();
    seen.insert(want);
  }
  EXPECT_EQ(seen.size(), 3u);
}

TEST(JudgeTightness, JsonCarriesTheFields) {
  const scene::Scene s = flat_square({0.5f, 0.2f, 0.6f, 1}, false);
  const image::Framebuffer fb = pipeline::render(s);
  const auto j = to_json(judge(s, fb, &fb, spec_profile()))["envelope"];
  EXPECT_EQ(j["family"], "unlit");
  EXPECT_EQ(j["covered_pixels"], 64);
  EXPECT_EQ(j["tight_pixels"], 64);
  EXPECT_EQ(j["tight_share"], 1.0);
  EXPECT_EQ(j["quantisation_lsb"], 1.0);
  EXPECT_EQ(j["tight_max_width_lsb"], 2.0);
  EXPECT_EQ(j["widths"], "recorded");
}

}  // namespace
}  // namespace rasterproof::oracles
