// A pass's shadow matrix sends world space to the pass's pixels and depth, stages carry it, and a
// pass's depth becomes its depth texture's texels.
#include <gtest/gtest.h>

#include "scene/image.hpp"
#include "scene/passes.hpp"

using namespace rasterproof;
using namespace rasterproof::scene;

namespace {

// A scene whose pass "a" (16x16, d24, no camera: clip space is world space) has the viewport
// x 2, y 4, 8x8, depth [0.25, 0.75], and one draw shadow-mapped by its depth.
Scene depth_pass_scene() {
  Scene s;
  Pass ps;
  ps.name = "a";
  ps.framebuffer.width = ps.framebuffer.height = 16;
  ps.framebuffer.depth = DepthFormat::d24;
  ps.viewport = Viewport{2, 4, 8, 8, 0.25f, 0.75f};
  s.passes.push_back(ps);
  Texture t;
  t.format = TextureFormat::rgba32f;
  t.width = t.height = 16;
  t.source = PassOutput{"a", PassAspect::depth};
  s.textures["sm"] = t;
  Draw d;
  d.shadow = Shadow{"sm", "n", 0, 0, std::nullopt};
  s.draws.push_back(d);
  return s;
}

std::array<double, 4> apply(const Mat4& m, std::array<double, 3> p) {
  std::array<double, 4> c{};
  for (std::size_t r = 0; r < 4; ++r) c[r] = m[r][0] * p[0] + m[r][1] * p[1] + m[r][2] * p[2] + m[r][3];
  return c;
}

}  // namespace

TEST(Passes, ShadowMatrixSendsWorldToThePassPixelsAndDepth) {
  const Scene s = depth_pass_scene();
  const Mat4 m = shadow_matrix(s, 0);
  // NDC (0, 0, 0) is the viewport's centre (6, 8) at its min depth; (1, 1, 1) its far corner.
  const auto c0 = apply(m, {0, 0, 0}), c1 = apply(m, {1, 1, 1});
  EXPECT_NEAR(c0[0] / c0[3], 6.0 / 16, 1e-7);
  EXPECT_NEAR(c0[1] / c0[3], 8.0 / 16, 1e-7);
  EXPECT_NEAR(c0[2] / c0[3], 0.25, 1e-7);
  EXPECT_NEAR(c1[0] / c1[3], 10.0 / 16, 1e-7);
  EXPECT_NEAR(c1[1] / c1[3], 12.0 / 16, 1e-7);
  EXPECT_NEAR(c1[2] / c1[3], 0.75, 1e-7);
  EXPECT_EQ(shadow_matrix_of(s, *s.draws[0].shadow), m);
}

TEST(Passes, StagesCarryTheShadowMatrixAndTheDepthBecomesTexels) {
  Scene s = depth_pass_scene();
  EXPECT_EQ(stage(s, 1).draws[0].shadow->matrix, shadow_matrix(s, 0));
  image::Framebuffer fb = image::Framebuffer::cleared(s.passes[0].framebuffer);
  fb.depth[fb.index(3, 5)] = (1u << 23);  // d24 code 2^23
  resolve_pass(s, "a", fb);
  // Resolved, the texture is data and the matrix stays with the draw.
  ASSERT_TRUE(std::holds_alternative<TexelData>(s.textures.at("sm").source));
  EXPECT_EQ(s.draws[0].shadow->matrix, shadow_matrix(depth_pass_scene(), 0));
  const auto& texels = std::get<TexelData>(s.textures.at("sm").source).texels;
  EXPECT_EQ(texels[5 * 16 + 3], (Vec4{float(double(1u << 23) / double((1u << 24) - 1)), 0, 0, 1}));
  EXPECT_EQ(texels[0], (Vec4{1, 0, 0, 1}));  // the clear depth 1
}

TEST(Passes, ADepthTextureOfAFramebufferWithoutDepthIsAnError) {
  Scene s = depth_pass_scene();
  image::Framebuffer fb = image::Framebuffer::cleared(s.passes[0].framebuffer);
  fb.depth.clear();
  EXPECT_THROW(resolve_pass(s, "a", fb), std::invalid_argument);
}
