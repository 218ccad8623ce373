// Texturing stage: wrap tables, filtering weights, LOD and mip selection, projectors, texture
// functions, each against values worked out by hand from the Vulkan formulas.
#include <gtest/gtest.h>

#include <cmath>

#include "pipeline/texture.hpp"

using namespace rasterproof;
using namespace rasterproof::pipeline;
using scene::AddressMode;

namespace {
scene::TextureImage ids(std::uint32_t w, std::uint32_t h, bool mips = false) {
  scene::Texture t;
  t.width = w;
  t.height = h;
  t.format = scene::TextureFormat::rgba32f;
  t.source = scene::TexelIds{};
  t.mipmaps = mips ? scene::MipmapSource::generate : scene::MipmapSource::none;
  return scene::build_texture(t);
}
// x index of the texel a nearest sample at (s, 0.5) fetched, -1 for the border.
int nearest_x(const scene::TextureImage& img, AddressMode m, double s) {
  scene::Sampler sm;
  sm.address = {m, AddressMode::clamp_to_edge};
  sm.border = {0.5f, 0.5f, 0.5f, 0};
  const Vec4d v = sample_level(img, 0, scene::Filter::nearest, make_sampler_state(sm), s, 0.5);
  if (v[3] == 0) return -1;
  return int(v[0]);
}
}  // namespace

TEST(TextureWrap, IntegerTablesForSize4) {
  // i = -8 .. 7, by hand from textures.adoc §Wrapping Operation.
  const int rep[16] = {0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3};
  const int mir[16] = {0, 1, 2, 3, 3, 2, 1, 0, 0, 1, 2, 3, 3, 2, 1, 0};
  const int edge[16] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 2, 3, 3, 3, 3, 3};
  const int border[16] = {-1, -1, -1, -1, -1, -1, -1, -1, 0, 1, 2, 3, -1, -1, -1, -1};
  const int mce[16] = {3, 3, 3, 3, 3, 2, 1, 0, 0, 1, 2, 3, 3, 3, 3, 3};
  for (int k = 0; k < 16; ++k) {
    const int i = k - 8;
    EXPECT_EQ(wrap(AddressMode::repeat, i, 4), rep[k]) << i;
    EXPECT_EQ(wrap(AddressMode::mirrored_repeat, i, 4), mir[k]) << i;
    EXPECT_EQ(wrap(AddressMode::clamp_to_edge, i, 4), edge[k]) << i;
    EXPECT_EQ(wrap(AddressMode::clamp_to_border, i, 4), border[k]) << i;
    EXPECT_EQ(wrap(AddressMode::mirror_clamp_to_edge, i, 4), mce[k]) << i;
  }
  // Fault mirror-off-by-one: mirror(n) = -n for n < 0, so i = -1 reads texel 1, not 0.
  EXPECT_EQ(wrap(AddressMode::mirror_clamp_to_edge, -1, 4, true), 1);
  // mirrored_repeat at i = 1: (1 mod 8) - 4 = -3, mirror -> 3 instead of 2: texel 0, not 1.
  EXPECT_EQ(wrap(AddressMode::mirrored_repeat, 1, 4, true), 0);
}

TEST(TextureWrap, NearestOnTexelIdsForUFromMinus2_5To2_5) {
  // A 4-texel texel_ids row sampled at s = -2.5 .. 2.5 in steps of 0.5 (u = 4 s):
  // u = -10, -8, -6, -4, -2, 0, 2, 4, 6, 8, 10.
  const auto img = ids(4, 1);
  const double s[11] = {-2.5, -2, -1.5, -1, -0.5, 0, 0.5, 1, 1.5, 2, 2.5};
  const int rep[11] = {2, 0, 2, 0, 2, 0, 2, 0, 2, 0, 2};
  const int mir[11] = {1, 0, 2, 3, 1, 0, 2, 3, 1, 0, 2};
  const int edge[11] = {0, 0, 0, 0, 0, 0, 2, 3, 3, 3, 3};
  const int border[11] = {-1, -1, -1, -1, -1, 0, 2, -1, -1, -1, -1};
  const int mce[11] = {3, 3, 3, 3, 1, 0, 2, 3, 3, 3, 3};
  for (int k = 0; k < 11; ++k) {
    EXPECT_EQ(nearest_x(img, AddressMode::repeat, s[k]), rep[k]) << s[k];
    EXPECT_EQ(nearest_x(img, AddressMode::mirrored_repeat, s[k]), mir[k]) << s[k];
    EXPECT_EQ(nearest_x(img, AddressMode::clamp_to_edge, s[k]), edge[k]) << s[k];
    EXPECT_EQ(nearest_x(img, AddressMode::clamp_to_border, s[k]), border[k]) << s[k];
    EXPECT_EQ(nearest_x(img, AddressMode::mirror_clamp_to_edge, s[k]), mce[k]) << s[k];
  }
  // Fault clamp-edge-as-border: beyond the edge the border appears instead of the edge texel.
  scene::Sampler sm;
  sm.address = {AddressMode::clamp_to_edge, AddressMode::clamp_to_edge};
  sm.border = {0.5f, 0.5f, 0.5f, 0};
  SamplerFaults f;
  f.clamp_edge_as_border = true;
  EXPECT_EQ(sample_level(img, 0, scene::Filter::nearest, make_sampler_state(sm, f), 1.5, 0.5)[3], 0.0);
}

TEST(TextureFilter, BilinearWeights) {
  // A 2x1 texture, red 0 and 1; linear, clamp to edge. u = 2s, x = u - 1/2, alpha = frac(x).
  scene::Texture t;
  t.width = 2;
  t.height = 1;
  t.format = scene::TextureFormat::rgba32f;
  t.source = scene::TexelData{{{0, 0, 0, 1}, {1, 0, 0, 1}}};
  const auto img = scene::build_texture(t);
  scene::Sampler sm;
  sm.address = {AddressMode::clamp_to_edge, AddressMode::clamp_to_edge};
  const SamplerState st = make_sampler_state(sm);
  auto red = [&](const SamplerState& s, double x) { return sample_level(img, 0, scene::Filter::linear, s, x, 0.5)[0]; };
  EXPECT_EQ(red(st, 0.5), 0.5);     // x = 0.5
  EXPECT_EQ(red(st, 0.375), 0.25);  // x = 0.25
  EXPECT_EQ(red(st, 0.25), 0.0);    // x = 0: texel 0 exactly
  EXPECT_EQ(red(st, 0.75), 1.0);    // x = 1: texel 1 exactly
  // x = 0.1 has 8 fraction bits: 0.1 * 256 = 25.6 -> 26/256.
  EXPECT_EQ(red(st, 0.3), 26.0 / 256.0);
  // Fault bilinear-truncated-weights: 4 bits, truncated: floor(1.6) / 16.
  SamplerFaults f;
  f.bilinear_truncated_weights = true;
  EXPECT_EQ(red(make_sampler_state(sm, f), 0.3), 1.0 / 16.0);
  // Fault texel-center-missing: i0 = floor(u), alpha = frac(u): s = 0.375 gives 0.75.
  SamplerFaults g;
  g.texel_center_missing = true;
  EXPECT_EQ(red(make_sampler_state(sm, g), 0.375), 0.75);
}

TEST(TextureLod, KnownMinificationFactors) {
  scene::Sampler sm;
  const SamplerState st = make_sampler_state(sm);
  // 64x64: 2 texels per pixel along x -> rho = 2 -> lambda = 1; 4 -> 2; 1 -> 0.
  EXPECT_DOUBLE_EQ(compute_lod(st, 64, 64, {2.0 / 64, 0, 0, 0}).lambda, 1.0);
  EXPECT_DOUBLE_EQ(compute_lod(st, 64, 64, {0, 0, 0, 4.0 / 64}).lambda, 2.0);
  EXPECT_DOUBLE_EQ(compute_lod(st, 64, 64, {1.0 / 64, 0, 0, 0}).lambda, 0.0);
  // rho = sqrt(m_u^2 + m_v^2): (3, 4) texels per pixel -> 5 -> log2 5.
  EXPECT_DOUBLE_EQ(compute_lod(st, 64, 64, {3.0 / 64, 4.0 / 64, 0, 0}).lambda, std::log2(5.0));
  // Bias and clamp; fault lod-bias-ignored.
  sm.lod_bias = 1;
  EXPECT_DOUBLE_EQ(compute_lod(make_sampler_state(sm), 64, 64, {2.0 / 64, 0, 0, 0}).lambda, 2.0);
  SamplerFaults f;
  f.lod_bias_ignored = true;
  EXPECT_DOUBLE_EQ(compute_lod(make_sampler_state(sm, f), 64, 64, {2.0 / 64, 0, 0, 0}).lambda, 1.0);
  sm.lod_bias = 0;
  sm.max_lod = 1.5f;
  EXPECT_DOUBLE_EQ(compute_lod(make_sampler_state(sm), 64, 64, {8.0 / 64, 0, 0, 0}).lambda, 1.5);
  // Anisotropy: rho_x = 4, rho_y = 1 -> eta = 4, lambda = log2(4 / 4) = 0, 4 taps along x.
  sm.max_lod = 1000;
  sm.anisotropy = 16;
  const Lod a = compute_lod(make_sampler_state(sm), 64, 64, {4.0 / 64, 0, 0, 1.0 / 64});
  EXPECT_DOUBLE_EQ(a.eta, 4.0);
  EXPECT_EQ(a.taps, 4);
  EXPECT_DOUBLE_EQ(a.lambda, 0.0);
  EXPECT_TRUE(a.major_x);
  // ... capped by the sampler's maximum.
  sm.anisotropy = 2;
  const Lod b = compute_lod(make_sampler_state(sm), 64, 64, {4.0 / 64, 0, 0, 1.0 / 64});
  EXPECT_DOUBLE_EQ(b.eta, 2.0);
  EXPECT_DOUBLE_EQ(b.lambda, 1.0);
}

TEST(TextureMip, NearestLevelAtBoundariesAndTrilinear) {
  // 8x8 texel_ids with a full chain: B holds the level index.
  const auto img = ids(8, 8, true);
  ASSERT_EQ(img.levels.size(), 4u);
  scene::Sampler sm;
  sm.mip = scene::MipMode::nearest;
  auto level_at = [&](const SamplerState& st, double rho) {
    return int(sample(img, st, 0.5, 0.5, {rho / 8, 0, 0, 0})[2]);
  };
  const SamplerState st = make_sampler_state(sm);
  EXPECT_EQ(level_at(st, 2), 1);                 // lambda = 1
  EXPECT_EQ(level_at(st, std::pow(2, 1.5)), 1);  // lambda = 1.5 exactly: ceil(2) - 1 = 1 (rounds down)
  EXPECT_EQ(level_at(st, std::pow(2, 1.6)), 2);
  EXPECT_EQ(level_at(st, std::pow(2, 1.9)), 2);
  EXPECT_EQ(level_at(st, 64), 3);  // clamped to the last level
  EXPECT_EQ(level_at(st, 1), 0);   // lambda = 0: magnification
  SamplerFaults f;
  f.mip_floor = true;
  EXPECT_EQ(level_at(make_sampler_state(sm, f), std::pow(2, 1.9)), 1);  // floor(1.9)
  // Trilinear: lambda = 1.25 mixes levels 1 and 2 with delta = 1/4 -> B = 1.25.
  sm.mip = scene::MipMode::linear;
  const Vec4d v = sample(img, make_sampler_state(sm), 0.5, 0.5, {std::pow(2, 1.25) / 8, 0, 0, 0});
  EXPECT_DOUBLE_EQ(v[2], 1.25);
  // Without mipmaps the base level is used whatever the footprint.
  sm.mip = scene::MipMode::none;
  EXPECT_EQ(level_at(make_sampler_state(sm), 16), 0);
}

TEST(TextureWrap, PrecisionOfLargeCoordinates) {
  // s = 300000.3125 on a 100-texel row: u = 30000031.25 -> texel 31 (u in double is exact);
  // rounded to float first (fault wrap-precision-float) u = 30000032 -> texel 32.
  const auto img = ids(100, 1);
  scene::Sampler sm;
  const double s = double(300000.3125f);
  ASSERT_EQ(s, 300000.3125);
  EXPECT_EQ(int(sample_level(img, 0, scene::Filter::nearest, make_sampler_state(sm), s, 0.5)[0]), 31);
  SamplerFaults f;
  f.wrap_precision_float = true;
  EXPECT_EQ(int(sample_level(img, 0, scene::Filter::nearest, make_sampler_state(sm, f), s, 0.5)[0]), 32);
}

TEST(TextureProjector, SphericalCylindricalPlanarCube) {
  ProjectorState p;
  p.type = scene::ProjectorType::spherical;
  auto st = project(p, {1, 0, 0});  // psi = 0, theta = pi/2
  EXPECT_NEAR(st[0], 0.0, 1e-15);
  EXPECT_NEAR(st[1], 0.5, 1e-15);
  st = project(p, {0, 1, 0});  // psi = pi/2
  EXPECT_NEAR(st[0], 0.25, 1e-15);
  st = project(p, {0, 0, 3});  // theta = 0 -> v = 1
  EXPECT_NEAR(st[1], 1.0, 1e-15);
  p.type = scene::ProjectorType::cylindrical;
  st = project(p, {0, -1, 3});  // psi = 3pi/2, height 3
  EXPECT_NEAR(st[0], 0.75, 1e-15);
  EXPECT_EQ(st[1], 3.0);
  p.type = scene::ProjectorType::planar;
  p.axis = scene::Axis::x;  // (a, b) = (y, z)
  st = project(p, {7, 2, 5});
  EXPECT_EQ(st[0], 2.0);
  EXPECT_EQ(st[1], 5.0);
  p.type = scene::ProjectorType::cube;
  st = project(p, {1, 0.5, 0.25});  // +X: sc = -z, tc = -y -> (0.375, 0.25) on face 0
  EXPECT_DOUBLE_EQ(st[0], 0.375 / 6);
  EXPECT_DOUBLE_EQ(st[1], 0.25);
  st = project(p, {0, 0, -2});  // -Z: face 5, centre
  EXPECT_DOUBLE_EQ(st[0], 5.5 / 6);
  p.cube_face_swap = true;
  st = project(p, {0, 0, -2});
  EXPECT_DOUBLE_EQ(st[0], 4.5 / 6);
  // Sphere map (axis z): (0, 0, 1) at the centre; (1, 0, 0): m = 2 sqrt 2, s = 1 / m + 1/2; the
  // direction (0, 0, -1) (m = 0) at the centre too.
  p = ProjectorState{};
  p.type = scene::ProjectorType::sphere_map;
  st = project(p, {0, 0, 1});
  EXPECT_EQ(st[0], 0.5);
  EXPECT_EQ(st[1], 0.5);
  st = project(p, {1, 0, 0});
  EXPECT_NEAR(st[0], 0.5 + 1 / (2 * std::sqrt(2.0)), 1e-15);
  EXPECT_EQ(st[1], 0.5);
  st = project(p, {0, 0, -1});
  EXPECT_EQ(st[0], 0.5);
}

TEST(TextureFunction, ReplaceModulateDecalAdd) {
  const Vec4d tex{0.5, 1, 0, 0.25}, frag{0.5, 0.5, 1, 0.8};
  EXPECT_EQ(apply_texture_function(scene::TextureFunction::replace, tex, frag), tex);
  EXPECT_EQ(apply_texture_function(scene::TextureFunction::modulate, tex, frag), (Vec4d{0.25, 0.5, 0, 0.2}));
  EXPECT_EQ(apply_texture_function(scene::TextureFunction::decal, tex, frag),
            (Vec4d{0.5 * 0.75 + 0.5 * 0.25, 0.5 * 0.75 + 0.25, 0.75, 0.8}));
  EXPECT_EQ(apply_texture_function(scene::TextureFunction::add, tex, frag), (Vec4d{1, 1, 1, 0.2}));
}

TEST(TextureFilter, OneTexelTextureIsConstant) {
  scene::Texture t;
  t.width = 1;
  t.height = 1;
  t.format = scene::TextureFormat::rgba32f;
  t.source = scene::TexelData{{{0.25f, 0.5f, 0.75f, 1}}};
  const auto img = scene::build_texture(t);
  scene::Sampler sm;
  sm.mag = sm.min = scene::Filter::linear;
  for (AddressMode m : {AddressMode::repeat, AddressMode::mirrored_repeat, AddressMode::clamp_to_edge,
                        AddressMode::mirror_clamp_to_edge}) {
    sm.address = {m, m};
    for (double s : {-3.7, -0.5, 0.0, 0.3, 0.99, 12.25}) {
      const Vec4d v = sample(img, make_sampler_state(sm), s, s * 0.5, {0.01, 0, 0, 0.02});
      const Vec4d want{0.25, 0.5, 0.75, 1};
      for (int c = 0; c < 4; ++c) EXPECT_NEAR(v[c], want[c], 1e-15);  // weights sum to 1 in double
    }
  }
}
