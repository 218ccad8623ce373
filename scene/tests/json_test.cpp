// Reading and writing scene documents: defaults, every spelling the format allows, exact floats.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "scene/json.hpp"
#include "scene/walk.hpp"

using namespace rasterproof::scene;

namespace {
Scene parse_ok(const std::string& text) {
  LoadResult r = parse_scene(text);
  std::string all;
  for (const auto& e : r.errors) all += e.str() + "\n";
  EXPECT_TRUE(r.ok()) << all;
  return r.ok() ? *r.scene : Scene{};
}

const char* kMinimal = R"({"rasterproof": 1, "framebuffer": {"width": 8, "height": 4},
  "draws": [{"vertices": {"position": [[-1,-1,0,1],[1,-1,0,1],[0,1,0,1]]}}]})";
}  // namespace

TEST(SceneJson, MinimalSceneTakesDocumentedDefaults) {
  Scene s = parse_ok(kMinimal);
  EXPECT_EQ(s.framebuffer.width, 8u);
  EXPECT_EQ(s.framebuffer.height, 4u);
  EXPECT_EQ(s.framebuffer.color, ColorFormat::rgba8);
  EXPECT_EQ(s.framebuffer.depth, DepthFormat::none);
  EXPECT_FALSE(s.framebuffer.stencil);
  EXPECT_EQ(s.framebuffer.samples, 1u);
  EXPECT_EQ(s.framebuffer.clear.color, (Vec4{0, 0, 0, 1}));
  EXPECT_EQ(s.framebuffer.clear.depth, 1.0f);
  EXPECT_FALSE(s.viewport);
  EXPECT_FALSE(s.scissor);
  ASSERT_EQ(s.draws.size(), 1u);
  const Draw& d = s.draws[0];
  EXPECT_EQ(d.topology, Topology::triangle_list);
  EXPECT_EQ(d.space, Space::clip);
  EXPECT_EQ(d.state.cull, CullMode::none);
  EXPECT_EQ(d.state.front_face, FrontFace::ccw);
  EXPECT_EQ(d.state.provoking_vertex, ProvokingVertex::first);
  EXPECT_FALSE(d.state.depth);
  EXPECT_FALSE(d.state.blend);
  EXPECT_TRUE(d.state.write_mask.all());
  const Viewport v = effective_viewport(s);
  EXPECT_EQ(v.width, 8.0f);
  EXPECT_EQ(v.height, 4.0f);
  EXPECT_EQ(v.max_depth, 1.0f);
  const Scissor c = effective_scissor(s);
  EXPECT_EQ(c.width, 8u);
  EXPECT_EQ(c.height, 4u);
}

TEST(SceneJson, DesignDocumentExampleReads) {
  LoadResult r = load_scene_file(std::filesystem::path(RASTERPROOF_SOURCE_DIR) / "goldens/demos/design-example.json");
  ASSERT_TRUE(r.ok()) << (r.errors.empty() ? "" : r.errors[0].str());
  const Scene& s = *r.scene;
  EXPECT_EQ(s.name, "design-example");
  EXPECT_EQ(s.framebuffer.depth, DepthFormat::d24);
  ASSERT_TRUE(s.camera);
  const auto& la = std::get<LookAt>(s.camera->view);
  EXPECT_EQ(la.eye, (Vec3{0, 0, 3}));
  const auto& p = std::get<Perspective>(s.camera->projection);
  EXPECT_EQ(p.near, 0.1f);
  ASSERT_EQ(s.lights.size(), 2u);
  EXPECT_EQ(s.lights[1].type, LightType::point);
  EXPECT_EQ(*s.lights[1].attenuation, (Vec3{1, 0, 0.1f}));
  const Sampler& sm = s.samplers.at("s");
  EXPECT_EQ(sm.address[0], AddressMode::repeat);
  EXPECT_EQ(sm.address[1], AddressMode::mirrored_repeat);
  EXPECT_EQ(sm.mip, MipMode::nearest);
  const Texture& t = s.textures.at("chk");
  EXPECT_EQ(t.mipmaps, MipmapSource::generate);
  EXPECT_EQ(std::get<Checker>(t.source).size, 1u);
  const Draw& d = s.draws[0];
  ASSERT_TRUE(d.state.blend);
  EXPECT_EQ(d.state.blend->color.src, BlendFactor::src_alpha);
  // One equation given: alpha uses the colour equation.
  EXPECT_EQ(d.state.blend->alpha, d.state.blend->color);
  EXPECT_EQ(d.shading->model, ShadingModel::gouraud);
  EXPECT_EQ(d.texture->projector.type, ProjectorType::uv);
}

TEST(SceneJson, NonFiniteStringsInVertexData) {
  Scene s = parse_ok(R"({"rasterproof": 1, "framebuffer": {"width": 8, "height": 8},
    "draws": [{"topology": "point_list", "vertices": {"position": [["nan", "inf", "-inf", 1]]}}]})");
  const Vec4& p = s.draws[0].vertices.position[0];
  EXPECT_TRUE(std::isnan(p[0]));
  EXPECT_EQ(p[1], std::numeric_limits<float>::infinity());
  EXPECT_EQ(p[2], -std::numeric_limits<float>::infinity());
  const std::string text = to_json_string(s);
  EXPECT_NE(text.find("\"nan\""), std::string::npos);
  EXPECT_NE(text.find("\"-inf\""), std::string::npos);
}

TEST(SceneJson, ObjectPositionsTakeThreeOrFourNumbers) {
  Scene s = parse_ok(R"({"rasterproof": 1, "framebuffer": {"width": 8, "height": 8},
    "draws": [{"space": "object", "topology": "point_list",
               "vertices": {"position": [[1, 2, 3], [4, 5, 6, 0.5]]}}]})");
  EXPECT_EQ(s.draws[0].vertices.position[0], (Vec4{1, 2, 3, 1}));
  EXPECT_EQ(s.draws[0].vertices.position[1], (Vec4{4, 5, 6, 0.5f}));
}

TEST(SceneJson, FloatsAreWrittenShortestAndReadBackExactly) {
  EXPECT_EQ(float_to_json(0.1f).dump(), "0.1");
  EXPECT_EQ(float_to_json(1.0f).dump(), "1.0");
  EXPECT_EQ(float_to_json(-0.0f).dump(), "-0.0");
  EXPECT_EQ(float_to_json(std::numeric_limits<float>::quiet_NaN()), "nan");
  EXPECT_EQ(float_to_json(-std::numeric_limits<float>::infinity()), "-inf");
  // Every float of a sweep over exponents and mantissas reads back bit-identical.
  for (std::uint32_t bits = 0; bits < 0x7f800000u; bits += 0x000fffffu) {
    for (std::uint32_t sign : {0u, 0x80000000u}) {
      const float f = std::bit_cast<float>(bits | sign);
      const std::string text = float_to_json(f).dump();
      const float back = static_cast<float>(nlohmann::json::parse(text).get<double>());
      ASSERT_EQ(std::bit_cast<std::uint32_t>(back), bits | sign) << text;
    }
  }
}

TEST(SceneJson, StencilAndProjectorShorthands) {
  Scene s = parse_ok(R"({"rasterproof": 1, "framebuffer": {"width": 8, "height": 8, "stencil": true},
    "textures": {"t": {"width": 2, "height": 2, "generate": {"texel_ids": {}}}},
    "samplers": {"s": {"address": "clamp_to_border"}},
    "draws": [{"vertices": {"position": [[-1,-1,0,1],[1,-1,0,1],[0,1,0,1]],
                            "uv": [[0,0],[1,0],[0,1]]},
               "state": {"stencil": {"front": {"pass": "replace", "reference": 7}},
                         "write_mask": "ga"},
               "texture": {"texture": "t", "sampler": "s", "projector": "uv", "function": "replace"}}]})");
  const State& st = s.draws[0].state;
  EXPECT_EQ(st.stencil->front.pass, StencilOp::replace);
  EXPECT_EQ(st.stencil->front.reference, 7u);
  EXPECT_EQ(st.stencil->back, st.stencil->front);  // one face given: both faces use it
  EXPECT_EQ(st.write_mask, (ColorWriteMask{false, true, false, true}));
  EXPECT_EQ(s.samplers.at("s").address[1], AddressMode::clamp_to_border);
  EXPECT_EQ(s.draws[0].texture->function, TextureFunction::replace);
}

TEST(SceneJson, WriteThenReadIsIdentityOnTheDesignExample) {
  LoadResult r = load_scene_file(std::filesystem::path(RASTERPROOF_SOURCE_DIR) / "goldens/demos/design-example.json");
  ASSERT_TRUE(r.ok());
  Scene s = *r.scene;
  s.base_dir.clear();
  const std::filesystem::path tmp = std::filesystem::temp_directory_path() / "rp_json_test_scene.json";
  save_scene_file(s, tmp);
  LoadResult back = load_scene_file(tmp);
  ASSERT_TRUE(back.ok());
  back.scene->base_dir.clear();
  EXPECT_TRUE(bit_equal(s, *back.scene));
  std::filesystem::remove(tmp);
}

TEST(SceneJson, ShadowMapsAndDepthTexturesRoundTrip) {
  // The golden's shadow (no matrix: its pass's) and depth texture, then one with its own matrix.
  LoadResult r =
      load_scene_file(std::string(RASTERPROOF_SOURCE_DIR) + "/goldens/features/shadow-directional-ortho.json");
  ASSERT_TRUE(r.ok()) << (r.errors.empty() ? "" : r.errors[0].str());
  Scene s = *r.scene;
  ASSERT_TRUE(s.draws[0].shadow.has_value());
  EXPECT_EQ(s.draws[0].shadow->light, 1u);
  EXPECT_FALSE(s.draws[0].shadow->matrix.has_value());
  EXPECT_EQ(std::get<PassOutput>(s.textures.at("sm").source).aspect, PassAspect::depth);
  s.draws[0].shadow->matrix = Mat4{{{0.5f, 0, 0, 0.5f}, {0, 0.5f, 0, 0.5f}, {0, 0, 1, 0}, {0, 0, 0, 1}}};
  s.draws[0].shadow->bias = -0.125f;
  LoadResult back = parse_scene(to_json_string(s));
  ASSERT_TRUE(back.ok()) << (back.errors.empty() ? "" : back.errors[0].str());
  back.scene->base_dir = s.base_dir;
  EXPECT_EQ(*back.scene, s);
}
