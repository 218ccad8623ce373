// OpenGL target tests, one instance a Gallium driver (softpipe, llvmpipe, zink): renders through
// EGL compared with the reference pipeline pixel-exactly where the spec makes the result exact
// (constant rectangles with edges on pixel boundaries, depth and stencil values, the flat
// colour of the provoking vertex, culling with both windings and both viewport orientations), the
// 8x8 square split on its diagonal covered exactly once whichever triangle a driver gives the
// diagonal, and demo goldens that the judge permits under the driver's own profile. A driver that
// does not start here skips its tests with the reason.
#include <gtest/gtest.h>

#include <filesystem>

#include "oracles/judge.hpp"
#include "pipeline/render.hpp"
#include "scene/json.hpp"
#include "targets/gl_shaders.hpp"
#include "targets/gl_target.hpp"
#include "targets/tests/test_util.hpp"

namespace rasterproof::targets {
namespace {

using test::base_scene;
using test::rect;

class GlTest : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override {
    GlOptions o;
    o.driver = GetParam();
    std::string err;
    target_ = make_gl_target(o, err);
    if (!target_) GTEST_SKIP() << "gl:" << GetParam() << " does not start here: " << err;
  }
  void TearDown() override { target_.reset(); }
  RenderResult render(const scene::Scene& s) { return target_->render(s); }
  test::Diff compare(const scene::Scene& s) {
    const RenderResult r = render(s);
    EXPECT_EQ(r.status, RenderStatus::ok) << r.message;
    if (!r.ok()) return {~std::size_t(0), 255, 0, 0, r.message};
    return test::diff(r.fb, pipeline::render(s));
  }
  std::string first_violation(const oracles::Verdict& v) {
    if (v.violations.empty()) return "";
    const auto& x = v.violations[0];
    return "(" + std::to_string(x.x) + "," + std::to_string(x.y) + ") " + std::string(oracles::reason_name(x.reason)) +
           " " + x.bound;
  }
  std::unique_ptr<GlTarget> target_;
};

TEST_P(GlTest, ReportsVersionRendererAndProfile) {
  const GlInfo& i = target_->info();
  EXPECT_EQ(target_->name(), std::string("gl:") + GetParam());
  EXPECT_EQ(i.renderer.rfind(GetParam(), 0), 0u) << i.renderer;
  EXPECT_NE(i.version.find("Core Profile"), std::string::npos) << i.version;
  EXPECT_EQ(target_->profile().name, target_->name());
  EXPECT_GE(target_->profile().subpixel_bits, 1);
  EXPECT_FALSE(target_->profile().strict_lines);  // GL's lines are Vulkan's non-strict ones
  EXPECT_EQ(target_->profile().point_clipping, oracles::PointClipping::all_clip_planes);
  EXPECT_TRUE(i.features.has(scene::Feature::triangles));
  EXPECT_FALSE(i.features.has(scene::Feature::multisample));
  std::printf("[ gl ] %s: OpenGL %s, %s, GL_SUBPIXEL_BITS %d\n", GetParam(), i.version.c_str(), i.renderer.c_str(),
              target_->profile().subpixel_bits);
}

TEST_P(GlTest, ConstantRectanglesExactInBothColourFormats) {
  for (auto cf : {scene::ColorFormat::rgba8, scene::ColorFormat::rgba32f}) {
    scene::Scene s = base_scene(16, 12);
    s.framebuffer.color = cf;
    s.framebuffer.clear.color = {0.2f, 0.4f, 0.6f, 1};
    s.draws.push_back(rect(s, 1, 1, 9, 5, {1, 0, 0, 1}));
    s.draws.push_back(rect(s, 4, 3, 15, 11, {0, 1, 0, 0.5f}));
    const auto df = compare(s);
    EXPECT_EQ(df.pixels, 0u) << df.first;
  }
}

TEST_P(GlTest, DepthAndStencilValuesExact) {
  for (auto df : {scene::DepthFormat::d16, scene::DepthFormat::d24, scene::DepthFormat::d32f}) {
    for (bool stencil : {false, true}) {
      scene::Scene s = base_scene();
      s.framebuffer.depth = df;
      s.framebuffer.stencil = stencil;
      s.framebuffer.clear.stencil = 3;
      // Depths 0.25 and 0.75: exact codes in every format away from ties (0.25 * 65535 = 16383.75).
      scene::Draw a = rect(s, 1, 1, 10, 10, {1, 0, 0, 1}, 0.75f);
      scene::Draw b = rect(s, 5, 5, 15, 15, {0, 0, 1, 1}, 0.25f);
      for (scene::Draw* d : {&a, &b}) {
        d->state.depth = scene::DepthState{};
        if (stencil) {
          d->state.stencil = scene::StencilState{};
          d->state.stencil->front.pass = d->state.stencil->back.pass = scene::StencilOp::increment_and_clamp;
        }
        s.draws.push_back(*d);
      }
      const RenderResult r = render(s);
      if (r.status == RenderStatus::skip) {
        std::printf("[ gl ] %s: depth %d stencil %d skipped: %s\n", GetParam(), int(df), int(stencil),
                    r.message.c_str());
        continue;
      }
      ASSERT_EQ(r.status, RenderStatus::ok) << r.message;
      const image::Framebuffer ref = pipeline::render(s);
      const auto d = test::diff(r.fb, ref);
      EXPECT_EQ(d.max_color, 0) << d.first;
      EXPECT_EQ(d.stencil, 0u) << d.first;
      EXPECT_LE(d.max_depth, 1u) << d.first;  // float -> UNORM: either neighbour of a non-tie
      EXPECT_EQ(oracles::judge(s, r.fb, &ref, target_->profile()).violation, 0u);
    }
  }
}

// A rectangle of two flat-shaded triangles of six colours: each triangle takes its provoking vertex's.
// 14 x 11 pixels, so that no pixel centre lies on the shared diagonal (a tie either triangle may
// take, and softpipe takes it from the other side than the reference).
TEST_P(GlTest, ProvokingVertexFlatColourExact) {
  for (auto pv : {scene::ProvokingVertex::first, scene::ProvokingVertex::last}) {
    scene::Scene s = base_scene();
    scene::Draw d = rect(s, 1, 1, 15, 12, {1, 1, 1, 1});
    d.vertices.color = {{1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1}, {1, 1, 0, 1}, {0, 1, 1, 1}, {1, 0, 1, 1}};
    d.state.interpolation = scene::Interpolation::flat;
    d.state.provoking_vertex = pv;
    s.draws.push_back(d);
    const auto df = compare(s);
    EXPECT_EQ(df.pixels, 0u) << "provoking " << int(pv) << ": " << df.first;
  }
}

// Culling with both windings and front faces, with the viewport upright and flipped (a negative
// height: GL's origin GL_UPPER_LEFT), so the facing of each origin is checked.
TEST_P(GlTest, CullingExactForBothViewportOrientations) {
  for (bool flipped : {false, true}) {
    for (auto cull : {scene::CullMode::front, scene::CullMode::back}) {
      for (auto ff : {scene::FrontFace::ccw, scene::FrontFace::cw}) {
        scene::Scene s = base_scene();
        if (flipped) s.viewport = scene::Viewport{0, 16, 16, -16, 0, 1};
        scene::Draw a = rect(s, 1, 1, 8, 8, {1, 0, 0, 1});
        scene::Draw b = rect(s, 8, 8, 15, 15, {0, 1, 0, 1});
        std::swap(b.vertices.position[1], b.vertices.position[2]);
        std::swap(b.vertices.position[4], b.vertices.position[5]);
        for (scene::Draw* d : {&a, &b}) {
          d->state.cull = cull;
          d->state.front_face = ff;
          s.draws.push_back(*d);
        }
        const auto df = compare(s);
        EXPECT_EQ(df.pixels, 0u) << "flipped " << flipped << " cull " << int(cull) << " front " << int(ff) << ": "
                                 << df.first;
      }
    }
  }
}

// The 8x8 square split on its diagonal (two triangles sharing the edge through 8 pixel centres,
// blended additively, one red and one green): every pixel exactly once (primsrast.adoc §Basic
// Polygon Rasterization; OpenGL 4.6 core §Basic Polygon Rasterization: "exactly one of the polygons results in the
// production of the fragment"), the diagonal wholly to one side, and the judge's exactly-once
// rule accepts it under the driver's profile whichever side that is.
TEST_P(GlTest, SplitSquareCoveredExactlyOnce) {
  scene::Scene s = base_scene(8, 8);
  s.framebuffer.clear.color = {0, 0, 0, 1};
  const scene::Vec4 p0{-1, -1, 0.5f, 1}, p1{1, -1, 0.5f, 1}, p2{1, 1, 0.5f, 1}, p3{-1, 1, 0.5f, 1};
  scene::Blend add;
  add.color = {scene::BlendFactor::one, scene::BlendFactor::one, scene::BlendOp::add};
  add.alpha = {scene::BlendFactor::one, scene::BlendFactor::zero, scene::BlendOp::add};
  for (int t = 0; t < 2; ++t) {
    scene::Draw d;
    d.topology = scene::Topology::triangle_list;
    d.vertices.position = t == 0 ? std::vector<scene::Vec4>{p0, p1, p2} : std::vector<scene::Vec4>{p0, p2, p3};
    d.vertices.color.assign(3, t == 0 ? scene::Vec4{1, 0, 0, 1} : scene::Vec4{0, 1, 0, 1});
    d.state.blend = add;
    s.draws.push_back(d);
  }
  const RenderResult r = render(s);
  ASSERT_EQ(r.status, RenderStatus::ok) << r.message;
  int red = 0, green = 0, diagonal_red = 0;
  for (std::uint32_t y = 0; y < 8; ++y)
    for (std::uint32_t x = 0; x < 8; ++x) {
      const std::size_t i = r.fb.index(x, y);
      const bool R = r.fb.color8[i * 4] == 255, G = r.fb.color8[i * 4 + 1] == 255;
      EXPECT_NE(R, G) << "pixel (" << x << "," << y << ") covered " << (R && G ? "twice" : "by neither");
      red += R, green += G;
      if (x == y) diagonal_red += R;
    }
  EXPECT_EQ(red + green, 64);
  EXPECT_TRUE(diagonal_red == 0 || diagonal_red == 8) << diagonal_red << " of the 8 diagonal pixels red";
  EXPECT_TRUE((red == 28 && green == 36) || (red == 36 && green == 28)) << red << "/" << green;
  const oracles::Verdict v = oracles::judge(s, r.fb, nullptr, target_->profile());
  EXPECT_EQ(v.violation, 0u) << first_violation(v);
  std::printf("[ gl ] %s: split square halves %d/%d (red: the triangle above the diagonal, upper right)\n", GetParam(),
              red, green);
}

TEST_P(GlTest, UnsupportedFeatureIsASkip) {
  scene::Scene s = base_scene();
  s.framebuffer.samples = 4;
  s.draws.push_back(rect(s, 1, 1, 8, 8, {1, 0, 0, 1}));
  const RenderResult r = render(s);
  EXPECT_EQ(r.status, RenderStatus::skip);
  EXPECT_NE(r.message.find("multisample"), std::string::npos) << r.message;
}

// A few demo goldens of different families render and pass the judge under the driver's profile.
TEST_P(GlTest, DemoGoldensPassTheJudge) {
  const std::filesystem::path dir = std::filesystem::path(RASTERPROOF_SOURCE_DIR) / "goldens" / "demos";
  for (const char* name :
       {"pipeline-zbuffer", "pipeline-stencil", "pipeline-blend", "pipeline-strip-fan", "pipeline-depth-bias",
        "shading-sphere-phong", "shading-spot", "texture-trilinear", "texture-address-mirrored_repeat"}) {
    SCOPED_TRACE(name);
    auto lr = scene::load_scene_file(dir / (std::string(name) + ".json"));
    ASSERT_TRUE(lr.ok());
    const RenderResult r = render(*lr.scene);
    ASSERT_EQ(r.status, RenderStatus::ok) << r.message;
    const image::Framebuffer ref = pipeline::render(*lr.scene);
    const oracles::Verdict v = oracles::judge(*lr.scene, r.fb, &ref, target_->profile());
    EXPECT_EQ(v.violation, 0u) << name << ": " << v.violation << " violation(s); first " << first_violation(v);
  }
}

// More shader keys than the target keeps linked (alpha test ops, colour formats, interpolations,
// points or triangles): the linked programs stay at gl::Programs::kMaxPrograms, and the first
// scene, whose program was deleted since, renders the same again.
TEST_P(GlTest, LinkedProgramsStayBounded) {
  std::vector<scene::Scene> scenes;
  for (auto interp :
       {scene::Interpolation::perspective, scene::Interpolation::noperspective, scene::Interpolation::flat})
    for (int op = -1; op < 8; ++op)
      for (auto cf : {scene::ColorFormat::rgba8, scene::ColorFormat::rgba32f})
        for (bool points : {false, true}) {
          scene::Scene s = base_scene(8, 8);
          s.framebuffer.color = cf;
          scene::Draw d = rect(s, 1, 1, 7, 7, {1, 0, 0, 0.75f});
          if (points) d.topology = scene::Topology::point_list;
          d.state.interpolation = interp;
          if (op >= 0) d.state.alpha_test = scene::AlphaTest{scene::CompareOp(op), 0.5f};
          s.draws.push_back(d);
          scenes.push_back(s);
        }
  const RenderResult first = render(scenes[0]);
  ASSERT_EQ(first.status, RenderStatus::ok) << first.message;
  for (std::size_t i = 1; i < scenes.size(); ++i) ASSERT_EQ(render(scenes[i]).status, RenderStatus::ok) << i;
  EXPECT_EQ(target_->programs_linked(), gl::Programs::kMaxPrograms);
  const RenderResult again = render(scenes[0]);
  ASSERT_EQ(again.status, RenderStatus::ok) << again.message;
  EXPECT_TRUE(again.fb == first.fb);
}

INSTANTIATE_TEST_SUITE_P(Drivers, GlTest, ::testing::Values("softpipe", "llvmpipe", "zink"),
                         [](const ::testing::TestParamInfo<const char*>& i) { return std::string(i.param); });

TEST(GlTargetSpelling, UnknownDriverIsAnErrorWithTheChoices) {
  GlOptions o;
  o.driver = "swrast";
  std::string err;
  EXPECT_EQ(make_gl_target(o, err), nullptr);
  EXPECT_NE(err.find("softpipe, llvmpipe, zink"), std::string::npos) << err;
}

}  // namespace
}  // namespace rasterproof::targets
