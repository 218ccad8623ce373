// Hand-worked cases of the texture envelope (texture_envelope.hpp): exact wrap, candidate
// texels on a texel boundary, bilinear weight bounds per profile, candidate levels at a level
// boundary, and the two texture faults that only the reference profile can see.
#include <gtest/gtest.h>

#include "oracles/judge.hpp"
#include "oracles/tests/test_scenes.hpp"
#include "oracles/texture_envelope.hpp"
#include "pipeline/faults.hpp"
#include "pipeline/render.hpp"

namespace rasterproof::oracles {
namespace {

using scene::AddressMode;

scene::Scene one_texture(std::vector<float> grey, scene::Sampler sm, scene::MipmapSource mips = scene::MipmapSource::none) {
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
  // floor(1.5 + 1/2) = 2 (SPEC-NOTES §8): both levels are candidates.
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

}  // namespace
}  // namespace rasterproof::oracles
