// Shading and texturing through the whole pipeline: pixel values derived by hand from the
// seeds' lighting equations and Vulkan's texel rules (values in LSB of rgba8: round(255 v)).
#include <gtest/gtest.h>

#include <cmath>

#include "pipeline/tests/shading_scenes.hpp"
#include "scene/texture.hpp"

namespace rasterproof::pipeline {
namespace {

using namespace test;
using scene::LightType;
using scene::Reflection;
using scene::ShadingModel;

scene::Light directional(scene::Vec3 dir, scene::Vec3 color = {1, 1, 1}) {
  scene::Light l = light(LightType::directional, color);
  l.direction = dir;
  return l;
}

int red(const image::Framebuffer& fb, std::uint32_t x, std::uint32_t y) { return rgba8(fb, x, y)[0]; }

TEST(ShadingRender, LambertQuadIsTheSameUnderEveryModel) {
  // I = k_a I_a + k_d (N.L) = 0.1 + 0.5 -> 153 everywhere, flat, Gouraud or Phong.
  for (ShadingModel m : {ShadingModel::flat, ShadingModel::gouraud, ShadingModel::phong}) {
    scene::Scene s = make_scene(8, 8);
    s.lights = {light(LightType::ambient, {0.1f, 0.1f, 0.1f}), directional({0, 0, -1})};
    s.materials["m"] = material({1, 1, 1}, {0.5f, 0.5f, 0.5f});
    quad(s, m);
    const image::Framebuffer fb = render_scene(s);
    for (std::uint32_t y = 0; y < 8; ++y)
      for (std::uint32_t x = 0; x < 8; ++x)
        ASSERT_EQ(rgba8(fb, x, y), (std::array<int, 4>{153, 153, 153, 255})) << int(m) << " " << x << "," << y;
  }
}

TEST(ShadingRender, AmbientOnlyAndColoredLights) {
  scene::Scene s = make_scene(4, 4);
  s.lights = {light(LightType::ambient, {0.5f, 0.5f, 0.5f})};
  s.materials["m"] = material({0.4f, 0.4f, 0.4f}, {1, 1, 1});
  quad(s, ShadingModel::gouraud);
  EXPECT_EQ(red(render_scene(s), 1, 1), 51);  // 0.4 * 0.5 = 0.2
  // Red and green directional lights on k_d = 0.4: (102, 102, 0); the vertex colour, when
  // present, replaces k_d.
  scene::Scene c = make_scene(4, 4);
  c.lights = {directional({0, 0, -1}, {1, 0, 0}), directional({0, 0, -1}, {0, 1, 0})};
  c.materials["m"] = material({0, 0, 0}, {0.4f, 0.4f, 0.4f});
  quad(c, ShadingModel::phong);
  EXPECT_EQ(rgba8(render_scene(c), 2, 2), (std::array<int, 4>{102, 102, 0, 255}));
  c.draws[0].vertices.color = {{1, 1, 1, 1}, {1, 1, 1, 1}, {1, 1, 1, 1}, {1, 1, 1, 1}};
  EXPECT_EQ(rgba8(render_scene(c), 2, 2), (std::array<int, 4>{255, 255, 0, 255}));
}

TEST(ShadingRender, PointLightPhongAndGouraudAtTheCentre) {
  // Pixel (32, 32) lies at P = (1/64, 1/64, 0): d^2 = 1/16 + 2/64^2, f = 1 / (1 + d^2),
  // N.L = 0.25 / d: I = 0.93709 -> 239. Gouraud lights the corners (d^2 = 2.0625):
  // I = 0.25 / (3.0625 * 1.43614) = 0.05684 at every vertex -> 14 everywhere.
  EXPECT_EQ(red(render_scene(point_light_scene(ShadingModel::phong)), 32, 32), 239);
  EXPECT_EQ(red(render_scene(point_light_scene(ShadingModel::gouraud)), 32, 32), 14);
}

TEST(ShadingRender, PhongHighlightsAtShininess1_8_64) {
  // Light at 45 degrees, no camera (V = (0,0,1)): (R.V)^n = 2^(-n/2) -> 180, 16, 0.
  const float c = float(std::sqrt(0.5));
  const std::pair<float, int> cases[] = {{1, 180}, {8, 16}, {64, 0}};
  for (auto [n, want] : cases) {
    scene::Scene s = make_scene(4, 4);
    s.lights = {directional({-c, 0, -c})};
    s.materials["m"] = material({0, 0, 0}, {0, 0, 0}, {1, 1, 1}, n);
    quad(s, ShadingModel::phong, Reflection::phong);
    EXPECT_EQ(red(render_scene(s), 1, 2), want) << "n = " << n;
  }
  // Blinn-Phong, n = 8: cos^8(22.5) = 0.5308 -> 135.
  scene::Scene b = make_scene(4, 4);
  b.lights = {directional({-c, 0, -c})};
  b.materials["m"] = material({0, 0, 0}, {0, 0, 0}, {1, 1, 1}, 8);
  quad(b, ShadingModel::phong, Reflection::blinn_phong);
  EXPECT_EQ(red(render_scene(b), 1, 2), 135);
}

TEST(ShadingRender, SpotConeAndExponent) {
  // Spot at (0,0,1) pointing down, cone 30 degrees, exponent 2, k_d = 1. Pixel (46, 32):
  // P = (0.453125, 1/64, 0), cos = 1/d = 0.91076 (inside): cos^2 * N.L = cos^3 -> 193.
  // Pixel (60, 32) is 41.7 degrees off the axis: outside, 0.
  const scene::Scene s = spot_scene();
  const image::Framebuffer fb = render_scene(s);
  EXPECT_EQ(red(fb, 46, 32), 193);
  EXPECT_EQ(red(fb, 60, 32), 0);
}

TEST(ShadingRender, FlatShadingUsesTheFaceNormal) {
  // World triangle (0,0,0), (1,0,0), (0,1,1): face normal (0,-1,1)/sqrt 2; light along -z:
  // N.L = 1/sqrt 2 -> 180 (no vertex normals).
  scene::Scene s = make_scene(8, 8);
  s.lights = {directional({0, 0, -1})};
  s.materials["m"] = material({0, 0, 0}, {1, 1, 1});
  scene::Draw& d = add_draw(s, scene::Topology::triangle_list, {at(s, 0, 0), at(s, 8, 0), at(s, 0, 8)});
  d.vertices.world_position = {{0, 0, 0}, {1, 0, 0}, {0, 1, 1}};
  d.shading = scene::Shading{ShadingModel::flat, Reflection::lambert, "m", scene::NormalSource::given};
  EXPECT_EQ(red(render_scene(s), 1, 1), 180);
}

TEST(ShadingRender, NormalMatrixOfANonUniformScale) {
  // Object draw, model = scale(2, 1, 1), normals (1,1,0): N = normalize(0.5, 1, 0), light
  // along +x: N.L = 0.4472 -> 114.
  const scene::Scene s = scaled_normal_scene();
  EXPECT_EQ(red(render_scene(s), 1, 1), 114);
}

TEST(ShadingRender, AveragedNormalsOfACoplanarQuad) {
  scene::Scene s = make_scene(8, 8);
  s.lights = {light(LightType::ambient, {0.1f, 0.1f, 0.1f}), directional({0, 0, -1})};
  s.materials["m"] = material({1, 1, 1}, {0.5f, 0.5f, 0.5f});
  scene::Draw& d = quad(s, ShadingModel::gouraud);
  d.vertices.normal.clear();
  d.shading->normals = scene::NormalSource::average;
  EXPECT_EQ(red(render_scene(s), 3, 5), 153);
}

TEST(TextureRender, NearestTexelIdsOneToOne) {
  scene::Scene s = make_scene(8, 8);
  textured_quad(s, texel_ids(8, 8), sampler());
  const image::Framebuffer fb = render_scene(s);
  for (std::uint32_t y = 0; y < 8; ++y)
    for (std::uint32_t x = 0; x < 8; ++x) {
      const auto p = rgba8(fb, x, y);
      ASSERT_EQ(p[0], int(x));
      ASSERT_EQ(p[1], int(y));
    }
}

TEST(TextureRender, EachAddressModeOverTwoPeriods) {
  // 16 pixels over s in [0, 2] of an 8-texel row: pixel x reads texel u = x + 1/2 -> i = x.
  using scene::AddressMode;
  const std::pair<AddressMode, std::array<int, 16>> cases[] = {
      {AddressMode::repeat, {0, 1, 2, 3, 4, 5, 6, 7, 0, 1, 2, 3, 4, 5, 6, 7}},
      {AddressMode::mirrored_repeat, {0, 1, 2, 3, 4, 5, 6, 7, 7, 6, 5, 4, 3, 2, 1, 0}},
      {AddressMode::clamp_to_edge, {0, 1, 2, 3, 4, 5, 6, 7, 7, 7, 7, 7, 7, 7, 7, 7}},
      {AddressMode::clamp_to_border, {0, 1, 2, 3, 4, 5, 6, 7, -1, -1, -1, -1, -1, -1, -1, -1}},
      {AddressMode::mirror_clamp_to_edge, {0, 1, 2, 3, 4, 5, 6, 7, 7, 7, 7, 7, 7, 7, 7, 7}},
  };
  for (const auto& [mode, want] : cases) {
    scene::Scene s = make_scene(16, 1);
    scene::Sampler sm = sampler(mode);
    sm.border = {0, 0, 0, 0};
    textured_quad(s, texel_ids(8, 1), sm, {0, 0}, {2, 1});
    const image::Framebuffer fb = render_scene(s);
    for (std::uint32_t x = 0; x < 16; ++x) {
      const auto p = rgba8(fb, x, 0);
      ASSERT_EQ(p[3] == 0 ? -1 : p[0], want[x]) << int(mode) << " x=" << x;
    }
  }
}

TEST(TextureRender, MinificationWithAndWithoutMipmaps) {
  // 16x16 texel_ids on 4x4 pixels: 4 texels a pixel, lambda = 2. With nearest mipmaps: level 2
  // (B = 16 * 2 = 32), texel x; without: level 0, texel floor(4x + 2).
  scene::Scene s = make_scene(4, 4);
  scene::Sampler sm = sampler();
  sm.mip = scene::MipMode::nearest;
  textured_quad(s, texel_ids(16, 16, true), sm);
  image::Framebuffer fb = render_scene(s);
  EXPECT_EQ(rgba8(fb, 1, 2)[2], 32);
  EXPECT_EQ(rgba8(fb, 1, 2)[0], 1);
  s.samplers["s"].mip = scene::MipMode::none;
  fb = render_scene(s);
  EXPECT_EQ(rgba8(fb, 1, 2)[2], 0);
  EXPECT_EQ(rgba8(fb, 1, 2)[0], 6);
  // Trilinear at lambda = 2.5 (bias 0.5): B = (32 + 48) / 2 = 40.
  s.samplers["s"].mip = scene::MipMode::linear;
  s.samplers["s"].lod_bias = 0.5f;
  EXPECT_EQ(rgba8(render_scene(s), 1, 2)[2], 40);
}

TEST(TextureRender, AnisotropyKeepsTheSharperLevel) {
  // 16 pixels x 4 rows over a 16x16 texture: rho_x = 1, rho_y = 4. Isotropic: lambda = 2
  // (level 2, B = 32); anisotropy 4: eta = 4, lambda = 0 (level 0, B = 0).
  scene::Scene s = make_scene(16, 4);
  scene::Sampler sm = sampler();
  sm.mip = scene::MipMode::nearest;
  textured_quad(s, texel_ids(16, 16, true), sm);
  EXPECT_EQ(rgba8(render_scene(s), 5, 1)[2], 32);
  s.samplers["s"].anisotropy = 4;
  EXPECT_EQ(rgba8(render_scene(s), 5, 1)[2], 0);
}

TEST(TextureRender, ModulateWithLitColorAndOneTexelTexture) {
  // A 1x1 texture is constant: modulate 0.5 grey by the Lambert 153 quad -> round(0.6 * 0.5 * 255).
  scene::Scene s = make_scene(8, 8);
  s.lights = {light(LightType::ambient, {0.1f, 0.1f, 0.1f}), directional({0, 0, -1})};
  s.materials["m"] = material({1, 1, 1}, {0.5f, 0.5f, 0.5f});
  scene::Draw& d = quad(s, ShadingModel::phong);
  s.textures["t"] = data_texture(1, 1, {{0.5f, 0.5f, 0.5f, 1}});
  s.samplers["s"] = sampler(scene::AddressMode::repeat, scene::Filter::linear);
  d.texture = scene::TextureBinding{"t", "s", scene::TextureFunction::modulate, {}};
  // rgba8 texel 0.5 is stored as 128/255; 0.6 * 128/255 * 255 = 76.8 -> 77 at every pixel.
  const image::Framebuffer fb = render_scene(s);
  for (std::uint32_t y = 0; y < 8; ++y)
    for (std::uint32_t x = 0; x < 8; ++x) ASSERT_EQ(red(fb, x, y), 77);
}

}  // namespace
}  // namespace rasterproof::pipeline
