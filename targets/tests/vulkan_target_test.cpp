// Vulkan target tests: renders on the installed Vulkan device (lavapipe) compared with the
// reference pipeline — pixel-exactly where the spec makes the result exact (axis-aligned
// rectangles with edges on pixel boundaries, constant colours, depth compares, stencil ops,
// blends of exact values, nearest texel_ids sampling away from texel edges, points at pixel
// centres), within +-1 LSB elsewhere — and every test with the validation layer on, asserting
// that it said nothing. Skips (with the reason printed) only when no Vulkan device is present.
#include <gtest/gtest.h>

#include <filesystem>

#include "oracles/envelope.hpp"
#include "oracles/judge.hpp"
#include "pipeline/render.hpp"
#include "scene/json.hpp"
#include "targets/tests/test_util.hpp"
#include "targets/vulkan_target.hpp"

namespace rasterproof::targets {
namespace {

using test::base_scene;
using test::rect;

class VulkanTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    VulkanOptions o;
    o.validation = true;
    std::string err;
    target_ = make_vulkan_target(o, err).release();
    if (!target_) reason_ = err;
  }
  static void TearDownTestSuite() {
    delete target_;
    target_ = nullptr;
  }
  void SetUp() override {
    if (!target_) GTEST_SKIP() << "no Vulkan device: " << reason_;
    target_->clear_validation_messages();
  }
  void TearDown() override {
    if (!target_) return;
    const auto msgs = target_->validation_messages();
    EXPECT_TRUE(msgs.empty()) << msgs.size() << " validation message(s), first: " << msgs.front();
  }
  static RenderResult render(const scene::Scene& s) { return target_->render(s); }
  // Renders on Vulkan and the reference; returns the difference.
  static test::Diff compare(const scene::Scene& s) {
    const RenderResult r = render(s);
    EXPECT_EQ(r.status, RenderStatus::ok) << r.message;
    if (!r.ok()) return {~std::size_t(0), 255, 0, 0, r.message};
    return test::diff(r.fb, pipeline::render(s));
  }
  static VulkanTarget* target_;
  static std::string reason_;
};
VulkanTarget* VulkanTest::target_ = nullptr;
std::string VulkanTest::reason_;

TEST_F(VulkanTest, FindsLavapipeAndReportsItsProfile) {
  const auto& info = target_->device_info();
  EXPECT_TRUE(info.lavapipe) << info.name;
  const auto p = target_->profile();
  EXPECT_EQ(p.subpixel_bits, 8);
  // lavapipe reports strictLines, lineWidthGranularity 1/128, pointSizeGranularity 1/8.
  EXPECT_TRUE(p.strict_lines);
  EXPECT_EQ(p.line_width_granularity, 1.0 / 128);
  EXPECT_EQ(p.point_size_granularity, 1.0 / 8);
  EXPECT_TRUE(target_->validation_enabled());
  EXPECT_TRUE(target_->supported_features().has(scene::Feature::triangles));
  // lavapipe has standardSampleLocations and 4 samples for every attachment.
  EXPECT_TRUE(target_->supported_features().has(scene::Feature::multisample));
}

TEST_F(VulkanTest, ConstantRectanglesExact) {
  scene::Scene s = base_scene(32, 24);
  s.framebuffer.clear.color = {0.2f, 0.4f, 0.6f, 1};
  s.draws.push_back(rect(s, 2, 3, 17, 20, {1, 0, 0, 1}));
  s.draws.push_back(rect(s, 10, 1, 30, 9, {0, 1, 0, 0.5f}));
  const auto d = compare(s);
  EXPECT_EQ(d.pixels, 0u) << d.first;
}

TEST_F(VulkanTest, Rgba32fColorExact) {
  scene::Scene s = base_scene();
  s.framebuffer.color = scene::ColorFormat::rgba32f;
  s.draws.push_back(rect(s, 2, 3, 11, 14, {0.3f, 1.5f, -0.25f, 1}));
  const RenderResult r = render(s);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.fb.color32f, pipeline::render(s).color32f);
}

TEST_F(VulkanTest, DepthCompareAndValuesExactForEveryFormat) {
  for (auto fmt : {scene::DepthFormat::d16, scene::DepthFormat::d24, scene::DepthFormat::d32f}) {
    for (auto op : {scene::CompareOp::less, scene::CompareOp::greater, scene::CompareOp::equal,
                    scene::CompareOp::less_or_equal, scene::CompareOp::not_equal}) {
      scene::Scene s = base_scene();
      s.framebuffer.depth = fmt;
      s.framebuffer.clear.depth = 0.75f;
      scene::DepthState ds;
      ds.compare = op;
      // Depths whose UNORM codes are far from a rounding tie (0.375 * (2^n - 1) = ...625).
      scene::Draw a = rect(s, 1, 1, 10, 10, {1, 0, 0, 1}, 0.375f);
      scene::Draw b = rect(s, 5, 5, 15, 15, {0, 0, 1, 1}, 0.25f);
      scene::Draw c = rect(s, 3, 7, 12, 13, {0, 1, 0, 1}, 0.375f);
      for (scene::Draw* d : {&a, &b, &c}) {
        d->state.depth = ds;
        s.draws.push_back(*d);
      }
      const auto df = compare(s);
      EXPECT_EQ(df.pixels, 0u) << "format " << int(fmt) << " op " << int(op) << ": " << df.first;
    }
  }
}

TEST_F(VulkanTest, StencilOpsExactFrontAndBack) {
  using SO = scene::StencilOp;
  for (SO op : {SO::replace, SO::increment_and_clamp, SO::decrement_and_clamp, SO::invert, SO::increment_and_wrap,
                SO::decrement_and_wrap, SO::zero}) {
    scene::Scene s = base_scene();
    s.framebuffer.stencil = true;
    s.framebuffer.depth = scene::DepthFormat::d24;
    s.framebuffer.clear.stencil = 0xfe;
    scene::StencilState st;
    st.front.pass = op;
    st.front.reference = 0x35;
    st.front.write_mask = 0x7f;
    st.back = st.front;
    st.back.pass = SO::replace;
    st.back.reference = 0x11;
    scene::Draw a = rect(s, 1, 1, 9, 9, {1, 0, 0, 1});
    a.state.stencil = st;
    s.draws.push_back(a);
    scene::Draw b = rect(s, 5, 5, 14, 14, {0, 1, 0, 1});
    std::swap(b.vertices.position[1], b.vertices.position[2]);  // clockwise: back-facing
    std::swap(b.vertices.position[4], b.vertices.position[5]);
    b.state.stencil = st;
    s.draws.push_back(b);
    scene::Draw c = rect(s, 0, 0, 16, 16, {0, 0, 1, 1});
    scene::StencilState eq;
    eq.front.compare = scene::CompareOp::equal;
    eq.front.reference = 0x11;
    eq.back = eq.front;
    c.state.stencil = eq;
    s.draws.push_back(c);
    const auto df = compare(s);
    EXPECT_EQ(df.pixels, 0u) << "op " << int(op) << ": " << df.first;
  }
}

TEST_F(VulkanTest, BlendOfExactValuesAndWriteMask) {
  scene::Scene s = base_scene();
  s.framebuffer.clear.color = {32 / 255.f, 64 / 255.f, 128 / 255.f, 1};
  scene::Draw a = rect(s, 1, 1, 12, 12, {64 / 255.f, 16 / 255.f, 100 / 255.f, 1});
  scene::Blend b;
  b.color = {scene::BlendFactor::one, scene::BlendFactor::one, scene::BlendOp::add};
  b.alpha = {scene::BlendFactor::zero, scene::BlendFactor::one, scene::BlendOp::add};
  a.state.blend = b;
  s.draws.push_back(a);
  scene::Draw m = rect(s, 6, 6, 15, 15, {1, 1, 1, 0});
  m.state.write_mask = {true, false, true, false};
  s.draws.push_back(m);
  scene::Draw mx = rect(s, 0, 10, 16, 16, {200 / 255.f, 0, 50 / 255.f, 1});
  scene::Blend bm;
  bm.color = {scene::BlendFactor::one, scene::BlendFactor::one, scene::BlendOp::max};
  bm.alpha = bm.color;
  mx.state.blend = bm;
  s.draws.push_back(mx);
  const auto df = compare(s);
  EXPECT_EQ(df.pixels, 0u) << df.first;
}

TEST_F(VulkanTest, BlendSrcAlphaWithinOneLsb) {
  scene::Scene s = base_scene();
  s.framebuffer.clear.color = {0.1f, 0.7f, 0.3f, 1};
  scene::Draw a = rect(s, 1, 1, 15, 15, {0.9f, 0.2f, 0.5f, 0.37f});
  scene::Blend b;
  b.color = {scene::BlendFactor::src_alpha, scene::BlendFactor::one_minus_src_alpha, scene::BlendOp::add};
  b.alpha = b.color;
  a.state.blend = b;
  s.draws.push_back(a);
  const auto df = compare(s);
  EXPECT_LE(df.max_color, 1) << df.first;
}

TEST_F(VulkanTest, ScissorAndViewportExact) {
  scene::Scene s = base_scene(32, 32);
  s.scissor = scene::Scissor{3, 5, 20, 11};
  s.viewport = scene::Viewport{4, 4, 16, 16, 0, 1};
  s.draws.push_back(rect(s, 0, 0, 32, 32, {1, 1, 0, 1}));
  auto df = compare(s);
  EXPECT_EQ(df.pixels, 0u) << df.first;
  s.viewport = scene::Viewport{0, 32, 32, -32, 0, 1};  // negative height flips y
  s.draws[0] = rect(s, 2, 2, 12, 20, {0, 1, 1, 1});
  df = compare(s);
  EXPECT_EQ(df.pixels, 0u) << df.first;
}

TEST_F(VulkanTest, GradientTriangleWithinOneLsb) {
  scene::Scene s = base_scene(32, 32);
  scene::Draw d;
  d.vertices.position = {{-0.9f, -0.8f, 0.5f, 1}, {0.7f, -0.95f, 0.5f, 1}, {0.1f, 0.93f, 0.5f, 1}};
  d.vertices.color = {{1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 0.5f}};
  s.draws.push_back(d);
  auto df = compare(s);
  EXPECT_LE(df.max_color, 1) << df.first;
  // Perspective: w differs per vertex.
  s.draws[0].vertices.position = {{-0.9f, -0.8f, 0.5f, 1}, {1.4f, -1.9f, 1.0f, 2}, {0.3f, 2.79f, 1.5f, 3}};
  df = compare(s);
  EXPECT_LE(df.max_color, 1) << df.first;
}

TEST_F(VulkanTest, PointsAtPixelCentresExact) {
  scene::Scene s = base_scene();
  scene::Draw d;
  d.topology = scene::Topology::point_list;
  for (int i = 0; i < 5; ++i) {
    const float x = (2 * (1 + 3 * i) + 1) / 16.0f - 1, y = (2 * (2 + 2 * i) + 1) / 16.0f - 1;
    d.vertices.position.push_back({x, y, 0.5f, 1});
    d.vertices.color.push_back({1, float(i) / 4, 0, 1});
  }
  s.draws.push_back(d);
  auto df = compare(s);
  EXPECT_EQ(df.pixels, 0u) << df.first;
  s.draws[0].state.point_size = 3;  // a 3x3 square around each centre
  df = compare(s);
  EXPECT_EQ(df.pixels, 0u) << df.first;
}

// A wide line (width 3, slope 0.3) and a point of size 4.5: under lavapipe's profile
// (strictLines) the oracle has MUST pixels for both (the rectangle's and the square's interior),
// and lavapipe's render is no violation; dropping either draw's fragments is.
TEST_F(VulkanTest, StrictLinesAndPointsMustCoverage) {
  scene::Scene s = base_scene(32, 32);
  scene::Draw line;
  line.topology = scene::Topology::line_list;
  line.vertices.position = {{-0.8f, -0.5f, 0.5f, 1}, {0.7f, -0.05f, 0.5f, 1}};
  line.vertices.color = {{1, 0, 0, 1}, {1, 0, 0, 1}};
  line.state.line_width = 3;
  scene::Draw point;
  point.topology = scene::Topology::point_list;
  point.vertices.position = {{0.1f, 0.5f, 0.5f, 1}};
  point.vertices.color = {{0, 1, 0, 1}};
  point.state.point_size = 4.5f;
  s.draws = {line, point};
  const RenderResult r = render(s);
  ASSERT_EQ(r.status, RenderStatus::ok) << r.message;
  const oracles::PrecisionProfile p = target_->profile();
  EXPECT_EQ(oracles::judge(s, r.fb, nullptr, p).violation, 0u);
  oracles::SceneOracle o(s, p);
  int must[2] = {0, 0};
  std::vector<oracles::PixelFragment> f;
  for (std::int32_t y = 0; y < 32; ++y)
    for (std::int32_t x = 0; x < 32; ++x) {
      o.fragments(x, y, oracles::Relax{}, f);
      for (const auto& fr : f)
        if (fr.cover == oracles::Cover::must) ++must[o.prims()[std::size_t(fr.prim)].draw];
    }
  EXPECT_GT(must[0], 40);  // ~ 3 x 24 pixels inside the rectangle
  EXPECT_GE(must[1], 9);   // the 4x4 square's inner 3x3 at least
  for (std::size_t drop = 0; drop < 2; ++drop) {
    scene::Scene one = s;
    one.draws.erase(one.draws.begin() + std::ptrdiff_t(drop));
    const RenderResult r1 = render(one);
    ASSERT_EQ(r1.status, RenderStatus::ok) << r1.message;
    EXPECT_GT(oracles::judge(s, r1.fb, nullptr, p).violation, 0u) << "draw " << drop << " dropped";
  }
}

TEST_F(VulkanTest, TexelIdsNearestExact) {
  const std::string json = R"({"rasterproof": 1, "framebuffer": {"width": 16, "height": 16},
    "textures": {"ids": {"width": 8, "height": 8, "generate": {"texel_ids": {}}}},
    "samplers": {"s": {"address": "repeat"}},
    "draws": [{"vertices": {
      "position": [[-1,-1,0.5,1],[-1,1,0.5,1],[1,-1,0.5,1],[1,-1,0.5,1],[-1,1,0.5,1],[1,1,0.5,1]],
      "uv": [[0,0],[0,2],[2,0],[2,0],[0,2],[2,2]]},
      "texture": {"texture": "ids", "sampler": "s", "function": "replace"}}]})";
  const scene::Scene s = test::parse(json);
  const auto df = compare(s);
  EXPECT_EQ(df.pixels, 0u) << df.first;
}

TEST_F(VulkanTest, ProvokingVertexAndFlatInterpolationExact) {
  for (auto pv : {scene::ProvokingVertex::first, scene::ProvokingVertex::last}) {
    scene::Scene s = base_scene();
    scene::Draw d = rect(s, 1, 1, 15, 15, {1, 1, 1, 1});
    d.vertices.color = {{1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1}, {1, 1, 0, 1}, {0, 1, 1, 1}, {1, 0, 1, 1}};
    d.state.interpolation = scene::Interpolation::flat;
    d.state.provoking_vertex = pv;
    s.draws.push_back(d);
    const auto df = compare(s);
    EXPECT_EQ(df.pixels, 0u) << df.first;
  }
}

TEST_F(VulkanTest, CullingExact) {
  for (auto cull : {scene::CullMode::front, scene::CullMode::back}) {
    for (auto ff : {scene::FrontFace::ccw, scene::FrontFace::cw}) {
      scene::Scene s = base_scene();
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
      EXPECT_EQ(df.pixels, 0u) << df.first;
    }
  }
}

TEST_F(VulkanTest, UnsupportedSampleCountIsASkip) {
  // lavapipe's framebuffer sample counts are 1 and 4.
  scene::Scene s = base_scene();
  s.framebuffer.samples = 8;
  s.draws.push_back(rect(s, 1, 1, 8, 8, {1, 0, 0, 1}));
  const RenderResult r = render(s);
  EXPECT_EQ(r.status, RenderStatus::skip);
  EXPECT_NE(r.message.find("8 samples"), std::string::npos) << r.message;
}

TEST_F(VulkanTest, MultisampledSceneIsItsResolve) {
  // A red rectangle over x in [1, 2.5]: column 2 holds two of its four standard locations
  // (x = 0.375, 0.125), so the resolve is half red there (127 or 128), red in column 1, and the
  // image is inside the envelope (judged against the reference's resolve).
  scene::Scene s = base_scene();
  s.framebuffer.samples = 4;
  s.draws.push_back(rect(s, 1, 1, 2.5, 8, {1, 0, 0, 1}));
  const RenderResult r = render(s);
  ASSERT_EQ(r.status, RenderStatus::ok) << r.message;
  EXPECT_EQ(r.fb.color8[r.fb.index(1, 4) * 4], 255);
  const int half = r.fb.color8[r.fb.index(2, 4) * 4];
  EXPECT_TRUE(half == 127 || half == 128) << half;
  EXPECT_EQ(r.fb.color8[r.fb.index(3, 4) * 4], 0);
  const image::Framebuffer ref = pipeline::render(s);
  EXPECT_TRUE(oracles::judge(s, r.fb, &ref, target_->profile()).clean());
}

TEST_F(VulkanTest, RenderManyEqualsRenderOneAndReusesPipelines) {
  std::vector<scene::Scene> scenes;
  for (int i = 0; i < 40; ++i) {
    scene::Scene s = base_scene(16 + (i % 3) * 8, 16);
    s.framebuffer.depth = i % 2 ? scene::DepthFormat::d24 : scene::DepthFormat::none;
    scene::Draw d =
        rect(s, float(i % 5), 1, 12, float(4 + i % 9), {float(i * 6) / 255, 0.5f, 1, 1}, 0.25f + 0.01f * float(i));
    if (i % 2) d.state.depth = scene::DepthState{};
    s.draws.push_back(d);
    scenes.push_back(s);
  }
  const std::size_t before = target_->pipelines_created();
  const auto many = target_->render_many(scenes);
  ASSERT_EQ(many.size(), scenes.size());
  EXPECT_LE(target_->pipelines_created() - before, 2u);
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    ASSERT_TRUE(many[i].ok()) << many[i].message;
    const RenderResult one = render(scenes[i]);
    ASSERT_TRUE(one.ok());
    EXPECT_EQ(many[i].fb, one.fb) << "scene " << i;
    // Colour exact; depth within the 1 LSB of float -> UNORM conversion (z is not a tie-free code).
    const auto df = test::diff(many[i].fb, pipeline::render(scenes[i]));
    EXPECT_EQ(df.max_color, 0) << "scene " << i << ": " << df.first;
    EXPECT_LE(df.max_depth, 1u) << "scene " << i << ": " << df.first;
  }
}

// More pipeline states than the target keeps (every pair of blend factors, with and without
// culling): the cache stays within VulkanTarget::kMaxCachedPipelines plus the batch's own, and a
// scene whose pipeline was destroyed since renders the same again.
TEST_F(VulkanTest, PipelineCacheStaysBounded) {
  std::vector<scene::Scene> scenes;
  for (int src = 0; src < 15; ++src)
    for (int dst = 0; dst < 15; ++dst)
      for (auto cull : {scene::CullMode::none, scene::CullMode::front}) {
        scene::Scene s = base_scene(8, 8);
        scene::Draw d = rect(s, 1, 1, 7, 7, {0.75f, 0.5f, 0.25f, 0.5f});
        d.state.cull = cull;
        scene::Blend b;
        b.color = {scene::BlendFactor(src), scene::BlendFactor(dst), scene::BlendOp::add};
        b.alpha = b.color;
        d.state.blend = b;
        s.draws.push_back(d);
        scenes.push_back(s);
      }
  const RenderResult first = render(scenes[0]);
  ASSERT_TRUE(first.ok()) << first.message;
  std::size_t most = 0;
  for (std::size_t i = 1; i < scenes.size(); ++i) {
    ASSERT_TRUE(render(scenes[i]).ok()) << i;
    most = std::max(most, target_->pipelines_created());
  }
  EXPECT_LE(most, VulkanTarget::kMaxCachedPipelines + 1);
  EXPECT_GE(most, VulkanTarget::kMaxCachedPipelines);
  const RenderResult again = render(scenes[0]);
  ASSERT_TRUE(again.ok()) << again.message;
  EXPECT_EQ(again.fb, first.fb);
}

// Every demo scene in goldens/demos: renders cleanly and the judge, under the device's own
// profile, finds no violation (what `rasterproof check --target vulkan` runs).
TEST_F(VulkanTest, DocsScenesRenderAndPassTheJudge) {
  const std::filesystem::path dir = std::filesystem::path(RASTERPROOF_SOURCE_DIR) / "goldens" / "demos";
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".json" && e.path().filename() != "manifest.json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  ASSERT_FALSE(files.empty());
  for (const auto& f : files) {
    SCOPED_TRACE(f.filename().string());
    auto lr = scene::load_scene_file(f);
    ASSERT_TRUE(lr.ok());
    const RenderResult r = render(*lr.scene);
    ASSERT_EQ(r.status, RenderStatus::ok) << r.message;
    const image::Framebuffer ref = pipeline::render(*lr.scene);
    const oracles::Verdict v = oracles::judge(*lr.scene, r.fb, &ref, target_->profile());
    EXPECT_EQ(v.violation, 0u) << f.filename() << ": " << v.violation << " violation(s); first "
                               << (v.violations.empty()
                                       ? std::string()
                                       : "(" + std::to_string(v.violations[0].x) + "," +
                                             std::to_string(v.violations[0].y) + ") " +
                                             std::string(oracles::reason_name(v.violations[0].reason)) + " " +
                                             v.violations[0].bound);
    const auto df = test::diff(r.fb, ref);
    std::printf(
        "[ docs ] %-45s vulkan vs reference: %zu pixels differ, max %d LSB, max depth %llu; judge %llu exact %llu "
        "permitted %llu violation\n",
        f.filename().string().c_str(), df.pixels == ~std::size_t(0) ? 0 : df.pixels, df.max_color,
        static_cast<unsigned long long>(df.max_depth), static_cast<unsigned long long>(v.exact),
        static_cast<unsigned long long>(v.permitted), static_cast<unsigned long long>(v.violation));
  }
}

}  // namespace
}  // namespace rasterproof::targets
