// Hand-worked cases of the texture envelope (texture_envelope.hpp): exact wrap, candidate
// texels on a texel boundary, bilinear weight bounds per profile, candidate levels at a level
// boundary, and the two texture faults that only the reference profile can see.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "oracles/judge.hpp"
#include "oracles/tests/test_scenes.hpp"
#include "oracles/texture_envelope.hpp"
#include "pipeline/faults.hpp"
#include "pipeline/render.hpp"

namespace rasterproof::oracles {
namespace {

using scene::AddressMode;

scene::Scene one_texture(std::vector<float> grey, scene::Sampler sm,
                         scene::MipmapSource mips = scene::MipmapSource::none) {
  scene::Scene s = test::make_scene(4, 4);
  scene::Texture t;
  t.width = std::uint32_t(grey.size()), t.height = 1;
  scene::TexelData d;
  for (float g : grey) d.texels.push_back({g, g, g, 1});
  t.source = d;
  t.mipmaps = mips;
  s.textures["t"] = t;
  s.samplers["s"] = sm;
  return s;
}

TextureDraw prepared(const scene::Scene& s) {
  scene::TextureBinding b;
  b.texture = "t", b.sampler = "s";
  auto td = prepare_texture(s, b);
  EXPECT_TRUE(td.has_value());
  return *td;
}

TEST(TextureEnvelope, WrapIsExact) {
  // size 4: repeat, mirrored_repeat (period 8: 0 1 2 3 3 2 1 0), clamp, border, mirror clamp.
  EXPECT_EQ(wrap_index(AddressMode::repeat, -1, 4), 3);
  EXPECT_EQ(wrap_index(AddressMode::repeat, 9, 4), 1);
  EXPECT_EQ(wrap_index(AddressMode::mirrored_repeat, -1, 4), 0);
  EXPECT_EQ(wrap_index(AddressMode::mirrored_repeat, -5, 4), 3);
  EXPECT_EQ(wrap_index(AddressMode::mirrored_repeat, 4, 4), 3);
  EXPECT_EQ(wrap_index(AddressMode::mirrored_repeat, 7, 4), 0);
  EXPECT_EQ(wrap_index(AddressMode::mirrored_repeat, 8, 4), 0);
  EXPECT_EQ(wrap_index(AddressMode::clamp_to_edge, -3, 4), 0);
  EXPECT_EQ(wrap_index(AddressMode::clamp_to_edge, 7, 4), 3);
  EXPECT_EQ(wrap_index(AddressMode::clamp_to_border, -1, 4), -1);
  EXPECT_EQ(wrap_index(AddressMode::clamp_to_border, 4, 4), -1);
  EXPECT_EQ(wrap_index(AddressMode::clamp_to_border, 3, 4), 3);
  EXPECT_EQ(wrap_index(AddressMode::mirror_clamp_to_edge, -1, 4), 0);
  EXPECT_EQ(wrap_index(AddressMode::mirror_clamp_to_edge, -3, 4), 2);
  EXPECT_EQ(wrap_index(AddressMode::mirror_clamp_to_edge, -9, 4), 3);
}

TEST(TextureEnvelope, NearestOnATexelBoundaryAdmitsBothTexels) {
  scene::Sampler sm;
  sm.address = {AddressMode::clamp_to_edge, AddressMode::clamp_to_edge};
  const TextureDraw td = prepared(one_texture({0, 1}, sm));
  // u = 0.5 * 2 = 1 exactly: texel 0 or 1 (either side of the boundary).
  const auto b = sample_envelope(td, Iv(0.5), Iv(0.5), reference_profile());
  EXPECT_LE(b[0].lo, 0.0);
  EXPECT_GE(b[0].hi, 1.0);
  // u = 0.5: texel 0 only.
  const auto one = sample_envelope(td, Iv(0.25), Iv(0.5), reference_profile());
  EXPECT_LT(one[0].hi, 0.01);
  EXPECT_LE(one[0].lo, 0.0);
}

TEST(TextureEnvelope, BilinearWeightsWithinSubTexelBits) {
  scene::Sampler sm;
  sm.address = {AddressMode::clamp_to_edge, AddressMode::clamp_to_edge};
  sm.mag = sm.min = scene::Filter::linear;
  const TextureDraw td = prepared(one_texture({0, 1}, sm));
  // u = 0.75: i0 = 0, alpha = 1/4. Reference: 8 bits rounded (exact here); spec: 4 bits, either.
  const auto r = sample_envelope(td, Iv(0.375), Iv(0.5), reference_profile());
  EXPECT_LE(r[0].lo, 0.25);
  EXPECT_GE(r[0].hi, 0.25);
  EXPECT_LT(r[0].hi - r[0].lo, 0x1p-8 + 4 * kFilterSlack);
  const auto sp = sample_envelope(td, Iv(0.375), Iv(0.5), spec_profile());
  EXPECT_LE(sp[0].lo, 0.25 - 0.0625);
  EXPECT_GE(sp[0].hi, 0.25 + 0.0625);
  EXPECT_LT(sp[0].hi, 0.75);  // texel-center-missing's 3/4 stays out
}

TEST(TextureEnvelope, LodOnALevelBoundaryAdmitsBothLevels) {
  // lambda pinned to 1.5 (min_lod = max_lod): nearest mip d = ceil(1.5 + 1/2) - 1 = 1 or
  // floor(1.5 + 1/2) = 2 (docs/spec-rules.md §8): both levels are candidates.
  scene::Sampler sm;
  sm.mip = scene::MipMode::nearest;
  sm.min_lod = sm.max_lod = 1.5f;
  scene::Scene s = one_texture({0, 0.25f, 0.5f, 0.75f, 1, 1, 1, 1}, sm, scene::MipmapSource::generate);
  const TextureDraw td = prepared(s);
  EXPECT_LE(td.level_lo, 1);
  EXPECT_GE(td.level_hi, 2);
  EXPECT_EQ(td.img.levels.size(), 4u);
}

// The weakest profile of the two reference-only kill rows (faults_kill_test.cpp): the spec
// profile must not catch them (they are conformant under the spec's latitude).
scene::Scene textured(std::uint32_t w, scene::Texture t, scene::Sampler sm, std::vector<scene::Vec2> uv) {
  scene::Scene s = test::make_scene(w, 4);
  s.framebuffer.clear.color = {0, 0, 1, 1};
  auto& d = test::full(s, 0.5f, {1, 1, 1, 1});
  d.vertices.uv = std::move(uv);
  s.textures["t"] = std::move(t);
  s.samplers["s"] = sm;
  scene::TextureBinding b;
  b.texture = "t", b.sampler = "s", b.function = scene::TextureFunction::replace;
  d.texture = b;
  return s;
}

void expect_reference_only(const scene::Scene& s, pipeline::Fault f) {
  const image::Framebuffer clean = pipeline::render(s);
  pipeline::RenderOptions opt;
  opt.faults.add(f);
  const image::Framebuffer faulty = pipeline::render(s, opt);
  EXPECT_GT(judge(s, faulty, &clean, reference_profile()).violation, 0u);
  EXPECT_EQ(judge(s, faulty, &clean, spec_profile()).violation, 0u);
}

TEST(TextureEnvelope, ReferenceOnlyFaults) {
  scene::Sampler lin;
  lin.address = {AddressMode::clamp_to_edge, AddressMode::clamp_to_edge};
  lin.mag = lin.min = scene::Filter::linear;
  scene::Scene a = one_texture({0, 1}, lin);
  a = textured(10, a.textures["t"], lin, {{-1, 0.5f}, {3, 0.5f}, {-1, 0.5f}});
  expect_reference_only(a, pipeline::Fault::bilinear_truncated_weights);
  scene::Texture g;
  g.width = 100, g.height = 1;
  g.source = scene::Gradient{{0, 0, 0, 1}, {1, 1, 1, 1}, scene::Axis::x};
  const scene::Vec2 c{300000.3125f, 0.5f};
  expect_reference_only(textured(4, g, scene::Sampler{}, {c, c, c}), pipeline::Fault::wrap_precision_float);
}

// Lit draws with smooth interpolation carry the texture input beside the lighting inputs
// (geometry.hpp kTexSlot), so their texels are bounded per sample as for unlit draws. A Gouraud
// and a Phong full-screen triangle (normal (0, 0, 1) towards a light travelling along -z, white
// material: lit colour 1/2 ambient + 1/2 diffuse = 1 everywhere) modulate a black/white pair
// magnified over 8 pixels (s = clip x, clamp_to_edge, linear): pixel 5 has u = 0.75, which
// blends 1/4 white (64); texel-center-missing drops the -1/2 and gives 3/4 (191). The draw's
// texel hull [0, 1] (its bound before, with the draw listed in unmodelled_draws) admits both.
scene::Scene lit_textured(scene::ShadingModel model) {
  scene::Scene s = textured(8, one_texture({0, 1}, scene::Sampler{}).textures["t"], scene::Sampler{},
                            {{-1, 0.5f}, {3, 0.5f}, {-1, 0.5f}});
  scene::Sampler& sm = s.samplers["s"];
  sm.address = {AddressMode::clamp_to_edge, AddressMode::clamp_to_edge};
  sm.mag = sm.min = scene::Filter::linear;
  scene::Draw& d = s.draws[0];
  d.texture->function = scene::TextureFunction::modulate;
  d.vertices.normal = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  d.vertices.world_position = {{-1, -1, 0}, {3, -1, 0}, {-1, 3, 0}};
  d.vertices.color.clear();
  scene::Shading sh;
  sh.model = model;
  d.shading = sh;
  scene::Light amb;
  amb.color = {0.5f, 0.5f, 0.5f};
  scene::Light dir;
  dir.type = scene::LightType::directional;
  dir.color = {0.5f, 0.5f, 0.5f};
  dir.direction = {0, 0, -1};
  s.lights = {amb, dir};
  return s;
}

TEST(TextureEnvelope, LitSmoothDrawsAreBoundedPerSample) {
  for (const scene::ShadingModel model : {scene::ShadingModel::gouraud, scene::ShadingModel::phong}) {
    const scene::Scene s = lit_textured(model);
    const image::Framebuffer clean = pipeline::render(s);
    for (const PrecisionProfile& p : {spec_profile(), reference_profile()}) {
      const Verdict v = judge(s, clean, &clean, p);
      EXPECT_TRUE(v.clean()) << p.name;
      EXPECT_TRUE(v.unmodelled_draws.empty()) << p.name << ": texturing judged per sample";
    }
    pipeline::RenderOptions opt;
    opt.faults.add(pipeline::Fault::texel_center_missing);
    const image::Framebuffer faulty = pipeline::render(s, opt);
    const Verdict v = judge(s, faulty, &clean, spec_profile());
    ASSERT_GT(v.violation, 0u) << int(model);
    EXPECT_EQ(v.violations.front().reason, Reason::texel_out_of_bounds);
    EXPECT_EQ(v.violations.front().draw, 0);
  }
}

// A 16-texel row with a full chain (16, 8, 4, 2, 1), level l all grey value level_grey[l].
scene::Scene mip_texture(std::vector<float> level_grey, scene::Sampler sm) {
  scene::Scene s = one_texture(std::vector<float>(16, level_grey[0]), sm);
  scene::Texture& t = s.textures["t"];
  t.mipmaps = scene::MipmapSource::levels;
  for (std::size_t l = 1; l < level_grey.size(); ++l) {
    const float g = level_grey[l];
    t.levels.push_back(scene::TexelData{std::vector<scene::Vec4>(std::size_t(16) >> l, scene::Vec4{g, g, g, 1})});
  }
  return s;
}

double grey(const TextureDraw& td, std::size_t level) { return td.img.levels[level].texels[0][0]; }

TEST(TextureLod, NearestOnALevelBoundaryAdmitsBothLevels) {
  // d' = 1.5: ceil(2) - 1 = 1 (preferred) or floor(2) = 2 (allowed), docs/spec-rules.md §8.
  scene::Sampler sm;
  sm.mip = scene::MipMode::nearest;
  const TextureDraw td = prepared(mip_texture({0, 0.25f, 0.5f, 0.75f, 1}, sm));
  for (const PrecisionProfile& p : {reference_profile(), spec_profile()}) {
    const LevelChoice b = lod_levels(td, Iv(1.5), p);
    EXPECT_EQ(b.lo, 1);
    EXPECT_EQ(b.hi, 2);
    const LevelChoice below = lod_levels(td, Iv(1.4375), p);
    EXPECT_EQ(below.lo, 1);
    EXPECT_EQ(below.hi, 1);
    const LevelChoice above = lod_levels(td, Iv(1.5625), p);
    EXPECT_EQ(above.lo, 2);
    EXPECT_EQ(above.hi, 2);
  }
  // The sampled value at lambda = 1.5 spans both levels' greys (64/255 and 128/255 as stored),
  // not level 0 or 3.
  const auto e = sample_envelope(td, Iv(0.3), Iv(0.5), reference_profile(), Iv(1.5));
  EXPECT_LE(e[0].lo, grey(td, 1));
  EXPECT_GE(e[0].hi, grey(td, 2));
  EXPECT_GT(e[0].lo, 0.2);
  EXPECT_LT(e[0].hi, 0.55);
}

TEST(TextureLod, LinearOnALevelBoundaryBlendsWithinMipmapBits) {
  // d' = 1 exactly: d_hi = 1 and delta = d' - d_hi = 0 lies on the mipmapPrecisionBits grid, so
  // it is 0 under either rounding (reference: nearest at 8 bits; spec: either neighbour at 4).
  scene::Sampler sm;
  sm.mip = scene::MipMode::linear;
  const TextureDraw td = prepared(mip_texture({0, 0.25f, 0.5f, 0.75f, 1}, sm));
  const LevelChoice r = lod_levels(td, Iv(1), reference_profile());
  EXPECT_TRUE(r.blend);
  EXPECT_EQ(r.lo, 1);
  EXPECT_EQ(r.hi, 2);
  EXPECT_EQ(r.dlo, 0);
  EXPECT_EQ(r.dhi, 0);
  const auto e = sample_envelope(td, Iv(0.3), Iv(0.5), reference_profile(), Iv(1));
  const double g1 = grey(td, 1), g2 = grey(td, 2);
  EXPECT_LE(e[0].lo, g1);
  EXPECT_GE(e[0].hi, g1);
  EXPECT_LT(e[0].hi, g1 + 4 * kFilterSlack);
  EXPECT_LT(e[0].hi, g1 + (g2 - g1) * 0x1p-8);  // no share of level 2's grey
  const LevelChoice sp = lod_levels(td, Iv(1), spec_profile());
  EXPECT_EQ(sp.dlo, 0);
  EXPECT_EQ(sp.dhi, 0);
  // d' = 1 + 0.3 / 256, off the grid: the reference rounds 0.3 / 256 to 0 at 8 bits; the spec
  // profile admits either neighbour at 4 bits, 0 or 1/16.
  const Iv off(1 + 0.3 / 256);
  const LevelChoice r2 = lod_levels(td, off, reference_profile());
  EXPECT_EQ(r2.dlo, 0);
  EXPECT_EQ(r2.dhi, 0);
  const LevelChoice sp2 = lod_levels(td, off, spec_profile());
  EXPECT_EQ(sp2.dlo, 0);
  EXPECT_EQ(sp2.dhi, 0x1p-4);
}

TEST(TextureLod, TwiceMinifiedRequiresLevelOneAndBiasShiftsIt) {
  // 16 texels, ds/dx = 2/16 per pixel: m_u = 2 texels per pixel, rho = 2, lambda = 1.
  scene::Sampler sm;
  sm.mip = scene::MipMode::nearest;
  scene::Scene s = mip_texture({0, 0.25f, 0.5f, 0.75f, 1}, sm);
  TextureDraw td = prepared(s);
  const TexDerivatives d{Iv(2.0 / 16), Iv(0), Iv(0), Iv(0)};
  const Iv l = lod_interval(td, d, reference_profile());
  EXPECT_NEAR(l.lo, 1, 1e-9);
  EXPECT_NEAR(l.hi, 1, 1e-9);
  LevelChoice c = lod_levels(td, l, reference_profile());
  EXPECT_EQ(c.lo, 1);
  EXPECT_EQ(c.hi, 1);
  auto e = sample_envelope(td, Iv(0.3), Iv(0.5), reference_profile(), l);
  EXPECT_NEAR(e[0].lo, grey(td, 1), 2 * kFilterSlack);
  EXPECT_NEAR(e[0].hi, grey(td, 1), 2 * kFilterSlack);
  // The spec: rho in [2, 2 sqrt 2] (m_v = 0), log2 within 2^-4: lambda in [0.94, 1.56];
  // levels 1 and 2, never 0 (magnification) or 3.
  const Iv ls = lod_interval(td, d, spec_profile());
  EXPECT_NEAR(ls.lo, 1 - 0x1p-4, 1e-9);
  EXPECT_NEAR(ls.hi, 1.5 + 0x1p-4, 1e-9);
  c = lod_levels(td, ls, spec_profile());
  EXPECT_EQ(c.lo, 1);
  EXPECT_EQ(c.hi, 2);
  e = sample_envelope(td, Iv(0.3), Iv(0.5), spec_profile(), ls);
  EXPECT_GT(e[0].lo, 0.2);
  EXPECT_LT(e[0].hi, 0.55);
  // Bias +1: lambda = 2, level 2 only (reference).
  s.samplers["s"].lod_bias = 1;
  td = prepared(s);
  const Iv lb = lod_interval(td, d, reference_profile());
  EXPECT_NEAR(lb.lo, 2, 1e-9);
  c = lod_levels(td, lb, reference_profile());
  EXPECT_EQ(c.lo, 2);
  EXPECT_EQ(c.hi, 2);
  // Bias beyond the spec's minimum maxSamplerLodBias (2): any clamp in [2, bias] is admitted.
  s.samplers["s"].lod_bias = 3;
  td = prepared(s);
  const Iv lc = lod_interval(td, d, spec_profile());
  EXPECT_NEAR(lc.lo, 3 - 0x1p-4, 1e-9);
  EXPECT_NEAR(lc.hi, 4 + 0.5 + 0x1p-4, 1e-9);
  // Magnification (rho = 1/2, lambda_base = -1, clamped to min_lod = 0): level 0 only.
  s.samplers["s"].lod_bias = 0;
  td = prepared(s);
  const Iv lm = lod_interval(td, {Iv(0.5 / 16), Iv(0), Iv(0), Iv(0)}, reference_profile());
  EXPECT_EQ(lm.lo, 0);
  EXPECT_EQ(lm.hi, 0);
  e = sample_envelope(td, Iv(0.3), Iv(0.5), reference_profile(), lm);
  EXPECT_NEAR(e[0].lo, 0, 0.01);
  EXPECT_NEAR(e[0].hi, 0, 0.01);
  // min_lod clamps: a zero footprint (flat inputs) gives lambda = min_lod.
  s.samplers["s"].min_lod = 3;
  td = prepared(s);
  const Iv lz = lod_interval(td, {Iv(0), Iv(0), Iv(0), Iv(0)}, spec_profile());
  EXPECT_EQ(lz.lo, 3);
  EXPECT_EQ(lz.hi, 3);
}

TEST(TextureProjector, CubeTieAdmitsBothFaces) {
  // |x| = |y| > |z|: +X (x first in the pipeline's order) or +Y (another tie order).
  std::array<TexCoordBox, 6> b;
  const int n = project_iv(scene::ProjectorType::cube, scene::Axis::z, {Iv(1), Iv(1), Iv(0.5)}, spec_profile(), b);
  bool x = false, y = false;
  for (int i = 0; i < n; ++i) {
    const Iv s = b[std::size_t(i)].s;
    x = x || (s.lo >= 0 && s.hi <= 1.0 / 6 + 1e-6);
    y = y || (s.lo >= 2.0 / 6 - 1e-6 && s.hi <= 3.0 / 6 + 1e-6);
    EXPECT_FALSE(s.lo < 4.0 / 6 && s.hi > 4.0 / 6 + 1e-3) << "+Z is not a candidate";
  }
  EXPECT_TRUE(x);
  EXPECT_TRUE(y);
  // Off the tie: +Z only, (s, t) = ((4 + 0.5 (0.25 + 1)) / 6, 0.5 (-0.5 + 1)).
  const int m =
      project_iv(scene::ProjectorType::cube, scene::Axis::z, {Iv(0.25), Iv(0.5), Iv(1)}, reference_profile(), b);
  ASSERT_EQ(m, 1);
  EXPECT_NEAR(b[0].s.mid(), (4 + 0.625) / 6, 1e-12);
  EXPECT_NEAR(b[0].t.mid(), 0.25, 1e-12);
}

TEST(TextureProjector, CylindricalCutAndSpherical) {
  std::array<TexCoordBox, 6> b;
  // psi = atan2(1, 1) = pi / 4: s = 1/8; t = c.
  ASSERT_EQ(project_iv(scene::ProjectorType::cylindrical, scene::Axis::z, {Iv(1), Iv(1), Iv(0.3)}, spec_profile(), b),
            1);
  EXPECT_TRUE(b[0].s.contains(0.125));
  EXPECT_LT(b[0].s.width(), 1e-3);
  EXPECT_TRUE(b[0].t.contains(0.3));
  // A box across the cut b = 0, a > 0: s near 0 or near 1, so [0, 1].
  project_iv(scene::ProjectorType::cylindrical, scene::Axis::z, {Iv(1), Iv(-0.01, 0.01), Iv(0)}, spec_profile(), b);
  EXPECT_LE(b[0].s.lo, 0);
  EXPECT_GE(b[0].s.hi, 1);
  // Spherical at the pole direction (0, 0, 1): theta = 0, t = 1; on the equator t = 1/2.
  project_iv(scene::ProjectorType::spherical, scene::Axis::z, {Iv(1), Iv(0.5), Iv(0)}, spec_profile(), b);
  EXPECT_TRUE(b[0].t.contains(0.5));
  project_iv(scene::ProjectorType::spherical, scene::Axis::z, {Iv(0.6), Iv(0), Iv(0.8)}, reference_profile(), b);
  EXPECT_TRUE(b[0].t.contains((std::numbers::pi - std::acos(0.8)) / std::numbers::pi));
  EXPECT_LT(b[0].t.width(), 1e-9);
  // Sphere map: (1, 0, 0) to s = 1 / (2 sqrt 2) + 1/2, t = 1/2, within the fp32 budget; a box
  // that may hold (0, 0, -1) (m = 0) is unbounded.
  ASSERT_EQ(project_iv(scene::ProjectorType::sphere_map, scene::Axis::z, {Iv(1), Iv(0), Iv(0)}, spec_profile(), b), 1);
  EXPECT_TRUE(b[0].s.contains(0.5 + 1 / (2 * std::sqrt(2.0))));
  EXPECT_LT(b[0].s.width(), 1e-5);
  EXPECT_TRUE(b[0].t.contains(0.5));
  EXPECT_EQ(
      project_iv(scene::ProjectorType::sphere_map, scene::Axis::z, {Iv(-0.01, 0.01), Iv(0), Iv(-1)}, spec_profile(), b),
      0);
}

// Nearest filtering returns one texel (textures.adoc §Texel Filtering: VK_FILTER_NEAREST
// selects a texel), so an rgba8 texel is widened by kFilterSlack only; the profile's
// filter_unorm8_lsb applies where a lerp happens (a linear filter or a linear level blend), and
// never beyond the hull of the texels the filter reads (a rounded lerp stays between its inputs).
TEST(TextureEnvelope, NearestRgba8IsOneTexelWithoutFilterLsb) {
  scene::Sampler sm;
  sm.address = {AddressMode::clamp_to_edge, AddressMode::clamp_to_edge};
  const TextureDraw td = prepared(one_texture({0.4f, 0.8f}, sm));
  const double k = td.img.levels[0].texels[1][0];
  ASSERT_EQ(td.img.format, scene::TextureFormat::rgba8);
  ASSERT_GT(spec_profile().filter_unorm8_lsb, 0);
  // u = 1.5: inside texel 1, far from its edges.
  const auto e = sample_envelope(td, Iv(0.75), Iv(0.5), spec_profile());
  EXPECT_NEAR(e[0].lo, k - kFilterSlack, 1e-12);
  EXPECT_NEAR(e[0].hi, k + kFilterSlack, 1e-12);
  EXPECT_LE(e[0].width(), 2 * kFilterSlack + 1e-12);
  // Linear at u = 1.8 (s = 0.9): u' = 1.3, texel 1 and the clamped texel 2 (texel 1 again),
  // every read the same texel: its value, the lerps' LSBs clipped away.
  scene::Sampler lin = sm;
  lin.mag = lin.min = scene::Filter::linear;
  const TextureDraw tl = prepared(one_texture({0.4f, 0.8f}, lin));
  const auto l = sample_envelope(tl, Iv(0.9), Iv(0.5), spec_profile());
  EXPECT_NEAR(l[0].lo, k - kFilterSlack, 1e-12);
  EXPECT_NEAR(l[0].hi, k + kFilterSlack, 1e-12);
  // Halfway between texels 0 and 1 (s = 0.5: u' = 0.5): the blend 0.6 widened by the lerps' LSBs,
  // inside the texels' hull.
  const double k0 = tl.img.levels[0].texels[0][0];
  const auto m = sample_envelope(tl, Iv(0.5), Iv(0.5), spec_profile());
  const double blend = (k0 + k) / 2, lsb = spec_profile().filter_unorm8_lsb / 255;
  EXPECT_LE(m[0].lo, blend - lsb);
  EXPECT_GE(m[0].hi, blend + lsb);
  EXPECT_GE(m[0].lo, k0 - kFilterSlack);
  EXPECT_LE(m[0].hi, k + kFilterSlack);
}

TEST(TextureLod, NearestFilterWithLinearLevelBlendKeepsFilterLsb) {
  // lambda = 1: nearest texels at levels 1 and 2 blended by delta (mipmapPrecisionBits): a lerp.
  scene::Sampler sm;
  sm.mip = scene::MipMode::linear;
  const TextureDraw td = prepared(mip_texture({0, 0.25f, 0.5f, 0.75f, 1}, sm));
  const PrecisionProfile p = spec_profile();
  const auto e = sample_envelope(td, Iv(0.3), Iv(0.5), p, Iv(1));
  // delta = 0 on the grid: the blend's low end is level 1's texel, the hull's end (a lerp never
  // rounds below its lower input); delta's grid step above: the LSBs beyond the exact blend.
  EXPECT_NEAR(e[0].lo, grey(td, 1) - kFilterSlack, 1e-12);
  EXPECT_GT(e[0].hi, grey(td, 1) + p.filter_unorm8_lsb / 255);
  EXPECT_LE(e[0].hi, grey(td, 2) + kFilterSlack);
  // Nearest mip selection at lambda = 1 (level 1 only): the texel itself.
  sm.mip = scene::MipMode::nearest;
  const TextureDraw tn = prepared(mip_texture({0, 0.25f, 0.5f, 0.75f, 1}, sm));
  const auto n = sample_envelope(tn, Iv(0.3), Iv(0.5), p, Iv(1));
  EXPECT_NEAR(n[0].lo, grey(tn, 1) - kFilterSlack, 1e-12);
  EXPECT_NEAR(n[0].hi, grey(tn, 1) + kFilterSlack, 1e-12);
}

// A nearest-magnified rgba8 texture (texels 102 and 204) over 8 pixels with each texture
// function (white vertex colour, black for add: every function returns the texel's RGB). Pixel 6
// lies inside texel 1: its envelope is the texel 204 under the reference profile (decal 203..205),
// and 203..205 under the spec profile (the shader's float output may convert to either neighbouring UNORM value,
// docs/tolerances.md); with the 1.5 LSB filter widening it was 202..206. The clean render is
// judged clean.
TEST(TextureEnvelope, NearestMagnifiedPixelIsItsTexel) {
  scene::Sampler sm;
  sm.address = {AddressMode::clamp_to_edge, AddressMode::clamp_to_edge};
  for (const auto f : {scene::TextureFunction::replace, scene::TextureFunction::modulate, scene::TextureFunction::decal,
                       scene::TextureFunction::add}) {
    scene::Scene s = textured(8, one_texture({0.4f, 0.8f}, sm).textures["t"], sm, {{-1, 0.5f}, {3, 0.5f}, {-1, 0.5f}});
    s.draws[0].texture->function = f;
    if (f == scene::TextureFunction::add) s.draws[0].vertices.color.assign(3, {0, 0, 0, 1});
    // Decal's alpha enters twice (c (1 - a) + t a): kFilterSlack on a = 1 costs 0.7 LSB there.
    const bool decal = f == scene::TextureFunction::decal;
    const PixelEnvelope ref = SceneOracle(s, reference_profile()).evaluate(6, 1);
    EXPECT_EQ(ref.color[0].lo, decal ? 203 : 204) << int(f);
    EXPECT_EQ(ref.color[0].hi, decal ? 205 : 204) << int(f);
    const PixelEnvelope spec = SceneOracle(s, spec_profile()).evaluate(6, 1);
    EXPECT_EQ(spec.color[0].lo, 203) << int(f);
    EXPECT_EQ(spec.color[0].hi, 205) << int(f);
    const image::Framebuffer clean = pipeline::render(s);
    for (const PrecisionProfile& p : {spec_profile(), reference_profile()})
      EXPECT_TRUE(judge(s, clean, &clean, p).clean()) << p.name << " " << int(f);
  }
}

// Points and lines are textured per sample: a point's fragments take its vertex's (s, t), a
// line's the value at its parameter t in [0, 1]. A black/white pair, nearest, replace: a 3 px
// point at s = 0.25 (texel 0) and a horizontal line whose s runs 0 .. 1 over x = 0 .. 16. The
// point's pixels and the line's pixels at x 2..5 (s < 0.4) are black within one LSB (spec) or
// exactly (reference); the draw's texel hull (before) admitted white. A point's quad shares its
// input, so its LOD is that of a zero footprint; a line's is any. Clean renders are clean.
TEST(TextureEnvelope, PointsAndLinesAreBoundedPerSample) {
  scene::Sampler sm;
  sm.address = {AddressMode::clamp_to_edge, AddressMode::clamp_to_edge};
  const scene::Texture tex = one_texture({0, 1}, sm).textures["t"];
  scene::Scene pt = textured(16, tex, sm, {{0.25f, 0.5f}});
  pt.draws[0].topology = scene::Topology::point_list;
  pt.draws[0].vertices.position = {test::at(pt, 8, 2)};
  pt.draws[0].vertices.color.resize(1);
  pt.draws[0].state.point_size = 3;
  scene::Scene ln = textured(16, tex, sm, {{0, 0.5f}, {1, 0.5f}});
  ln.draws[0].topology = scene::Topology::line_list;
  ln.draws[0].vertices.position = {test::at(ln, 0, 2), test::at(ln, 16, 2)};
  ln.draws[0].vertices.color.resize(2);
  for (const PrecisionProfile& p : {spec_profile(), reference_profile()}) {
    const double black = p.name == "spec" ? 1 : 0;
    for (const std::int32_t x : {7, 8}) EXPECT_LE(SceneOracle(pt, p).evaluate(x, 1).color[0].hi, black) << p.name;
    SceneOracle lo(ln, p);
    for (std::int32_t x = 2; x <= 5; ++x) EXPECT_LE(lo.evaluate(x, 1).color[0].hi, black) << p.name << " " << x;
    for (const scene::Scene* s : {&pt, &ln}) {
      const image::Framebuffer clean = pipeline::render(*s);
      const Verdict v = judge(*s, clean, &clean, p);
      EXPECT_TRUE(v.clean()) << p.name;
      EXPECT_EQ(v.unmodelled_draws.empty(), s == &pt) << p.name << ": lines are listed";
    }
  }
}

}  // namespace
}  // namespace rasterproof::oracles
