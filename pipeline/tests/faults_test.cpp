// The fault catalogue: names, lookup, and that every fault changes a hand-derived outcome.
// The stage tests check each fault's exact faulty value; this file makes sure none is missed:
// a fault added to the catalogue without a killing scenario here fails CatalogueIsCovered.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <string>

#include "pipeline/faults.hpp"
#include "pipeline/tests/shading_scenes.hpp"
#include "pipeline/tests/test_util.hpp"

namespace rasterproof::pipeline {
namespace {

using scene::CompareOp;
using scene::Topology;
using namespace test;

TEST(Faults, CatalogueHasUniqueNamesAndLookup) {
  const auto& cat = fault_catalogue();
  EXPECT_GE(cat.size(), 15u);
  EXPECT_EQ(cat.size(), kFaultCount);
  std::set<std::string_view> names;
  for (std::size_t i = 0; i < cat.size(); ++i) {
    EXPECT_EQ(static_cast<std::size_t>(cat[i].fault), i);
    EXPECT_TRUE(names.insert(cat[i].name).second) << cat[i].name;
    EXPECT_FALSE(cat[i].description.empty());
    EXPECT_EQ(fault_from_name(cat[i].name), cat[i].fault);
    EXPECT_EQ(fault_name(cat[i].fault), cat[i].name);
  }
  for (const char* n :
       {"fill-bottom-right", "ties-both", "subpixel-4", "snap-truncate", "no-perspective", "provoking-last",
        "depth-lequal-as-less", "d24-truncate", "depth-bias-sign", "stencil-wrap-as-clamp", "cull-flipped",
        "no-near-clip", "blend-factors-swapped", "unorm-truncate", "alpha-test-strict"})
    EXPECT_TRUE(fault_from_name(n).has_value()) << n;
  EXPECT_FALSE(fault_from_name("no-such-fault").has_value());
}

scene::Draw& full(scene::Scene& s, float z, scene::Vec4 c) {
  return add_draw(s, Topology::triangle_list, {{-1, -1, z, 1}, {3, -1, z, 1}, {-1, 3, z, 1}}, {c, c, c});
}

// Each scenario: a scene and the pixel value (as a string) that tells normal from faulty, with
// the hand-derived normal and faulty values.
struct Scenario {
  std::function<scene::Scene()> build;
  std::function<std::string(const image::Framebuffer&)> probe;
  std::string normal, faulty;
};

std::string px(const image::Framebuffer& fb, std::uint32_t x, std::uint32_t y) {
  const auto p = rgba8(fb, x, y);
  return std::to_string(p[0]) + "," + std::to_string(p[1]) + "," + std::to_string(p[2]) + "," + std::to_string(p[3]);
}

scene::Light dir_light(scene::Vec3 dir) {
  scene::Light l = light(scene::LightType::directional);
  l.direction = dir;
  return l;
}

// Lighting faults (values derived in shading_render_test.cpp and shade_test.cpp).
void add_shading_scenarios(std::map<Fault, Scenario>& m) {
  using scene::Reflection;
  using scene::ShadingModel;
  auto point_scene = [](ShadingModel model) { return [model] { return point_light_scene(model); }; };
  auto centre = [](const image::Framebuffer& fb) { return px(fb, 32, 32); };
  // Phong 239 at the centre; lit per vertex it is 14 (the corners are far from the light).
  m[Fault::phong_as_gouraud] = {point_scene(ShadingModel::phong), centre, "239,239,239,255", "14,14,14,255"};
  // Without attenuation only N.L = 0.996 remains: 254.
  m[Fault::attenuation_ignored] = {point_scene(ShadingModel::phong), centre, "239,239,239,255", "254,254,254,255"};
  const float c = float(std::sqrt(0.5));
  // Blinn-Phong n = 8 at 45 degrees: 135; with H = L + V unnormalised, N.H > 1 saturates.
  m[Fault::blinn_unnormalized_h] = {[c] {
                                      scene::Scene s = make_scene(4, 4);
                                      s.lights = {dir_light({-c, 0, -c})};
                                      s.materials["m"] = material({0, 0, 0}, {0, 0, 0}, {1, 1, 1}, 8);
                                      quad(s, ShadingModel::phong, Reflection::blinn_phong);
                                      return s;
                                    },
                                    [](const image::Framebuffer& fb) { return px(fb, 1, 2); }, "135,135,135,255",
                                    "255,255,255,255"};
  // Light below the surface (N.L = -0.6), N.H = 0.447 > 0: specular only without the guard.
  m[Fault::specular_no_ndotl_guard] = {[] {
                                         scene::Scene s = make_scene(4, 4);
                                         s.lights = {dir_light({-0.8f, 0, 0.6f})};
                                         s.materials["m"] = material({0, 0, 0}, {0, 0, 0}, {1, 1, 1}, 1);
                                         quad(s, ShadingModel::phong, Reflection::blinn_phong);
                                         return s;
                                       },
                                       [](const image::Framebuffer& fb) { return px(fb, 1, 2); }, "0,0,0,255",
                                       "114,114,114,255"};
  // Spot exponent 2 at 24.4 degrees off axis: cos^3 -> 193; ignored: cos -> 232.
  m[Fault::spot_exponent_ignored] = {spot_scene, [](const image::Framebuffer& fb) { return px(fb, 46, 32); },
                                     "193,193,193,255", "232,232,232,255"};
  // model = scale(2,1,1), normal (1,1,0), light along +x: 0.447 -> 114; by the model: 0.894 -> 228.
  m[Fault::normal_matrix_is_model] = {scaled_normal_scene, [](const image::Framebuffer& fb) { return px(fb, 1, 1); },
                                      "114,114,114,255", "228,228,228,255"};
}

// Texturing faults (values derived in texture_test.cpp's unit cases, at pixel centres).
void add_texture_scenarios(std::map<Fault, Scenario>& m) {
  using scene::AddressMode;
  using scene::Filter;
  auto black_white = [](std::uint32_t width) {
    return [width] {
      scene::Scene s = make_scene(width, 1);
      textured_quad(s, data_texture(2, 1, {{0, 0, 0, 1}, {1, 1, 1, 1}}),
                    sampler(AddressMode::clamp_to_edge, Filter::linear));
      return s;
    };
  };
  // 4 pixels over a black/white pair: pixel 1 at u = 0.75: alpha = 0.25 -> 64; without the
  // -1/2, alpha = 0.75 -> 191.
  m[Fault::texel_center_missing] = {black_white(4), [](const image::Framebuffer& fb) { return px(fb, 1, 0); },
                                    "64,64,64,255", "191,191,191,255"};
  // 5 pixels: pixel 1 at u = 0.6: alpha = 0.1 -> 26/256 -> 26; truncated to 4 bits 1/16 -> 16.
  m[Fault::bilinear_truncated_weights] = {black_white(5), [](const image::Framebuffer& fb) { return px(fb, 1, 0); },
                                          "26,26,26,255", "16,16,16,255"};
  // s in [0, 2] over a white 4-texel row: pixel 7 is beyond the edge: edge white, or the border.
  m[Fault::clamp_edge_as_border] = {
      [] {
        scene::Scene s = make_scene(8, 1);
        textured_quad(s, data_texture(4, 1, {{1, 1, 1, 1}, {1, 1, 1, 1}, {1, 1, 1, 1}, {1, 1, 1, 1}}),
                      sampler(AddressMode::clamp_to_edge), {0, 0}, {2, 1});
        return s;
      },
      [](const image::Framebuffer& fb) { return px(fb, 7, 0); }, "255,255,255,255", "0,0,0,255"};
  // mirrored_repeat, texel_ids row of 4, pixel 1 reads i = 1: texel 1; off by one: texel 0.
  m[Fault::mirror_off_by_one] = {
      [] {
        scene::Scene s = make_scene(8, 1);
        textured_quad(s, texel_ids(4, 1), sampler(AddressMode::mirrored_repeat), {0, 0}, {2, 1});
        return s;
      },
      [](const image::Framebuffer& fb) { return px(fb, 1, 0); }, "1,0,0,255", "0,0,0,255"};
  auto biased = [](float bias) {
    return [bias] {
      scene::Scene s = make_scene(8, 8);
      scene::Sampler sm = sampler();
      sm.mip = scene::MipMode::nearest;
      sm.lod_bias = bias;
      textured_quad(s, texel_ids(8, 8, true), sm);
      return s;
    };
  };
  // 1:1 mapping, lambda = 0; bias 2 -> level 2 (B = 32) unless ignored (level 0).
  m[Fault::lod_bias_ignored] = {biased(2), [](const image::Framebuffer& fb) { return px(fb, 0, 0); }, "0,0,32,255",
                                "0,0,0,255"};
  // bias 1.9: nearest level ceil(2.4) - 1 = 2 (B = 32); floor(1.9) = 1 (B = 16).
  m[Fault::mip_floor] = {biased(1.9f), [](const image::Framebuffer& fb) { return px(fb, 0, 0); }, "0,0,32,255",
                         "0,0,16,255"};
  // Cube projector from the normal (0,0,-1): face -Z (5) of a 6-texel strip; swapped: +Z (4).
  m[Fault::cube_face_swap] = {
      [] {
        scene::Scene s = make_scene(4, 4);
        scene::Draw& d = textured_quad(s, texel_ids(6, 1), sampler());
        d.vertices.normal = {{0, 0, -1}, {0, 0, -1}, {0, 0, -1}, {0, 0, -1}};
        d.texture->projector = {scene::ProjectorType::cube, scene::ProjectorInput::normal, scene::Axis::z};
        return s;
      },
      [](const image::Framebuffer& fb) { return px(fb, 1, 1); }, "5,0,0,255", "4,0,0,255"};
  // Environment map (cube, reflection vector) on the plane z = 0 with vertex normals (1, 0, 1):
  // R = 2 (N.V) N - V = (1, 0, 0) for V = (0, 0, 1), face +X (0); about the face normal (0, 0, 1):
  // R = (0, 0, 1), face +Z (4).
  m[Fault::reflection_face_normal] = {
      [] {
        scene::Scene s = make_scene(4, 4);
        scene::Draw& d = textured_quad(s, texel_ids(6, 1), sampler());
        d.vertices.normal.assign(d.vertices.position.size(), {1, 0, 1});
        d.vertices.world_position.clear();
        for (const scene::Vec4& p : d.vertices.position) d.vertices.world_position.push_back({p[0], p[1], 0});
        d.texture->projector = {scene::ProjectorType::cube, scene::ProjectorInput::reflection, scene::Axis::z};
        return s;
      },
      [](const image::Framebuffer& fb) { return px(fb, 1, 1); }, "0,0,0,255", "4,0,0,255"};
  // A quad over x in [-1, 0] (object space = clip space without a camera) with normals (1, 0, 0),
  // displaced by 0.5 * 1 (a one-texel height map of 1): x in [-0.5, 0.5] covers pixel 2 of 4 (its
  // centre at x = 0.25); moved inward, x in [-1.5, -0.5] does not.
  m[Fault::displacement_inward] = {
      [] {
        scene::Scene s = make_scene(4, 4);
        scene::Draw& d = add_draw(s, Topology::triangle_strip,
                                  {{-1, -1, 0.5f, 1}, {0, -1, 0.5f, 1}, {-1, 1, 0.5f, 1}, {0, 1, 0.5f, 1}},
                                  {{1, 1, 1, 1}, {1, 1, 1, 1}, {1, 1, 1, 1}, {1, 1, 1, 1}});
        d.space = scene::Space::object;
        d.vertices.normal.assign(4, {1, 0, 0});
        d.vertices.uv.assign(4, {0.5f, 0.5f});
        s.textures["h"] = data_texture(1, 1, {{1, 0, 0, 1}});
        s.samplers["n"] = sampler();
        d.displacement = scene::Displacement{"h", "n", 0.5f};
        return s;
      },
      [](const image::Framebuffer& fb) { return px(fb, 2, 1); }, "255,255,255,255", "0,0,0,255"};
  // A Phong quad facing +z (tangent +x) lit from L = (1, 0, 1) / sqrt 2, bump-mapped by a 3-texel
  // ramp 0, 1/2, 1 in s (nearest, scale 2): at pixel 1 (s = 0.375, the middle texel; s +- 1/3
  // reads texels 2 and 0) hs = 1/2, so N' = normalize((0, 0, 1) - (1, 0, 0)) is perpendicular to L:
  // black; uphill N' = normalize(1, 0, 1) = L: white.
  m[Fault::bump_uphill] = {[] {
                             scene::Scene s = make_scene(4, 4);
                             scene::Light l = light(scene::LightType::directional);
                             l.direction = {-1, 0, -1};
                             s.lights.push_back(l);
                             s.materials["m"] = material({0, 0, 0}, {1, 1, 1});
                             scene::Draw& d = quad(s);
                             d.vertices.tangent.assign(d.vertices.position.size(), {1, 0, 0});
                             s.textures["h"] = data_texture(3, 1, {{0, 0, 0, 1}, {0.5f, 0, 0, 1}, {1, 0, 0, 1}});
                             s.samplers["n"] = sampler(AddressMode::clamp_to_edge);
                             d.bump = scene::HeightMap{"h", "n", 2.0f};
                             return s;
                           },
                           [](const image::Framebuffer& fb) { return px(fb, 1, 1); }, "0,0,0,255", "255,255,255,255"};
  // A Phong quad at world z = 0 lit head-on (white), shadow-mapped through the identity matrix
  // (light depth 0) by a 1-texel map of depth 0.1 with bias 0.25: lit; the bias added
  // (0.25 > 0.1): in shadow, black.
  m[Fault::shadow_bias_sign] = {[] {
                                  scene::Scene s = make_scene(4, 4);
                                  s.lights.push_back(light(scene::LightType::directional));
                                  s.materials["m"] = material({0, 0, 0}, {1, 1, 1});
                                  scene::Draw& d = quad(s);
                                  scene::Texture sm = data_texture(1, 1, {{0.1f, 0, 0, 1}});
                                  sm.format = scene::TextureFormat::rgba32f;
                                  s.textures["sm"] = sm;
                                  s.samplers["n"] = sampler();
                                  d.shadow = scene::Shadow{"sm", "n", 0, 0.25f, scene::kIdentity};
                                  return s;
                                },
                                [](const image::Framebuffer& fb) { return px(fb, 1, 1); }, "255,255,255,255",
                                "0,0,0,255"};
  // 4 samples; a white rectangle over x in [0, 1.3125]: in pixel column 1 one standard location
  // (x = 0.125) lies left of 0.3125, the resolve is 1/4 white (64); shifted by 1/8 two do
  // (0 and 0.25): 128.
  m[Fault::sample_locations_shifted] = {[] {
                                          scene::Scene s = make_scene(4, 4);
                                          s.framebuffer.samples = 4;
                                          scene::test::add_rect(s, 0, 0, 1.3125, 4, {1, 1, 1, 1});
                                          return s;
                                        },
                                        [](const image::Framebuffer& fb) { return px(fb, 1, 1); }, "64,64,64,255",
                                        "128,128,128,255"};
  // A pass clears a 2x2 framebuffer to black and fills it white; the scene shows its output: white,
  // or the pass as cleared (black) when its output is read stale.
  m[Fault::pass_output_stale] = {[] {
                                   scene::Scene s = make_scene(4, 4);
                                   scene::Pass ps;
                                   ps.name = "p";
                                   ps.framebuffer.width = ps.framebuffer.height = 2;
                                   ps.framebuffer.clear.color = {0, 0, 0, 1};
                                   scene::Scene inner = make_scene(2, 2);
                                   add_draw(inner, Topology::triangle_strip,
                                            {{-1, -1, 0.5f, 1}, {1, -1, 0.5f, 1}, {-1, 1, 0.5f, 1}, {1, 1, 0.5f, 1}},
                                            {{1, 1, 1, 1}, {1, 1, 1, 1}, {1, 1, 1, 1}, {1, 1, 1, 1}});
                                   ps.draws = inner.draws;
                                   s.passes.push_back(ps);
                                   scene::Texture t;
                                   t.width = t.height = 2;
                                   t.source = scene::PassOutput{"p"};
                                   textured_quad(s, t, sampler());
                                   return s;
                                 },
                                 [](const image::Framebuffer& fb) { return px(fb, 1, 1); }, "255,255,255,255",
                                 "0,0,0,255"};
  // Flat s = 300000.3125 on a 100-texel row: u = 30000031.25 -> texel 31; in float 30000032.
  m[Fault::wrap_precision_float] = {[] {
                                      scene::Scene s = make_scene(4, 4);
                                      scene::Draw& d = textured_quad(s, texel_ids(100, 1), sampler(AddressMode::repeat),
                                                                     {300000.3125f, 0.5f}, {300000.3125f, 0.5f});
                                      d.state.interpolation = scene::Interpolation::flat;
                                      return s;
                                    },
                                    [](const image::Framebuffer& fb) { return px(fb, 1, 1); }, "31,0,0,255",
                                    "32,0,0,255"};
}

std::map<Fault, Scenario> scenarios() {
  std::map<Fault, Scenario> m;
  // Square [0,4]^2 split on its diagonal; the diagonal's centre (1.5,1.5) belongs to the
  // upper-right (red) triangle under top-left, to the green one under bottom-right.
  auto split = [] {
    scene::Scene s = make_scene(4, 4);
    add_draw(s, Topology::triangle_list, {at(s, 0, 0), at(s, 4, 0), at(s, 4, 4)},
             {{1, 0, 0, 1}, {1, 0, 0, 1}, {1, 0, 0, 1}});
    add_draw(s, Topology::triangle_list, {at(s, 0, 0), at(s, 4, 4), at(s, 0, 4)},
             {{0, 1, 0, 1}, {0, 1, 0, 1}, {0, 1, 0, 1}});
    for (auto& d : s.draws)
      d.state.blend = scene::Blend{{scene::BlendFactor::one, scene::BlendFactor::one, scene::BlendOp::add},
                                   {scene::BlendFactor::one, scene::BlendFactor::zero, scene::BlendOp::add},
                                   {0, 0, 0, 0}};
    return s;
  };
  auto diag = [](const image::Framebuffer& fb) { return px(fb, 1, 1); };
  m[Fault::fill_bottom_right] = {split, diag, "255,0,0,255", "0,255,0,255"};
  m[Fault::ties_both] = {split, diag, "255,0,0,255", "255,255,0,255"};
  // Left edge at 2.5 + 1/64: column 2 out at 8 bits, in at 4 (the edge snaps onto the centre).
  m[Fault::subpixel_4] = {[] {
                            scene::Scene s = make_scene(8, 8);
                            const double x = 2.5 + 1.0 / 64;
                            add_draw(s, Topology::triangle_list, {at(s, x, 0), at(s, 8, 0), at(s, x, 8)});
                            return s;
                          },
                          [](const image::Framebuffer& fb) { return px(fb, 2, 0); }, "0,0,0,255", "255,255,255,255"};
  // Right edge at 2.5 + .75/256: column 2 in when rounded (641), out when truncated (640).
  m[Fault::snap_truncate] = {[] {
                               scene::Scene s = make_scene(8, 8);
                               const double x = 2.5 + 0.75 / 256;
                               add_draw(s, Topology::triangle_list, {at(s, 0, 0), at(s, x, 0), at(s, x, 8)});
                               return s;
                             },
                             [](const image::Framebuffer& fb) { return px(fb, 2, 7); }, "255,255,255,255", "0,0,0,255"};
  // w = 3 at one vertex: 108 perspective-correct vs 175 affine (geometry_test.cpp derives it).
  m[Fault::no_perspective] = {[] {
                                scene::Scene s = make_scene(8, 8);
                                add_draw(s, Topology::triangle_list,
                                         {at(s, 0, 0, 0.5, 1), at(s, 8, 0, 0.5, 3), at(s, 0, 8, 0.5, 1)},
                                         {{0, 0, 0, 1}, {1, 0, 0, 1}, {0, 0, 0, 1}});
                                return s;
                              },
                              [](const image::Framebuffer& fb) { return px(fb, 5, 0); }, "108,0,0,255", "175,0,0,255"};
  m[Fault::provoking_last] = {[] {
                                scene::Scene s = make_scene(4, 4);
                                full(s, 0.5f, {1, 1, 1, 1}).vertices.color = {{1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1}};
                                s.draws[0].state.interpolation = scene::Interpolation::flat;
                                return s;
                              },
                              [](const image::Framebuffer& fb) { return px(fb, 1, 1); }, "255,0,0,255", "0,0,255,255"};
  m[Fault::depth_lequal_as_less] = {[] {
                                      scene::Scene s = make_scene(4, 4, scene::DepthFormat::d24);
                                      scene::DepthState d;
                                      d.compare = CompareOp::less_or_equal;
                                      full(s, 0.5f, {1, 0, 0, 1}).state.depth = d;
                                      full(s, 0.5f, {0, 1, 0, 1}).state.depth = d;
                                      return s;
                                    },
                                    [](const image::Framebuffer& fb) { return px(fb, 0, 0); }, "0,255,0,255",
                                    "255,0,0,255"};
  auto depth_probe = [](const image::Framebuffer& fb) { return std::to_string(fb.depth[0]); };
  m[Fault::d24_truncate] = {[] {
                              scene::Scene s = make_scene(4, 4, scene::DepthFormat::d24);
                              full(s, 0.5f, {1, 1, 1, 1}).state.depth = scene::DepthState{};
                              return s;
                            },
                            depth_probe, "8388608", "8388607"};
  m[Fault::depth_bias_sign] = {[] {
                                 scene::Scene s = make_scene(4, 4, scene::DepthFormat::d24);
                                 scene::DepthState d;
                                 d.bias = scene::DepthBias{4, 0, 0};
                                 full(s, 0.25f, {1, 1, 1, 1}).state.depth = d;
                                 return s;
                               },
                               depth_probe, "4194308", "4194300"};
  m[Fault::stencil_wrap_as_clamp] = {[] {
                                       scene::Scene s = make_scene(4, 4, scene::DepthFormat::none, true);
                                       s.framebuffer.clear.stencil = 255;
                                       scene::StencilFace f;
                                       f.pass = scene::StencilOp::increment_and_wrap;
                                       full(s, 0.5f, {1, 1, 1, 1}).state.stencil = scene::StencilState{f, f};
                                       return s;
                                     },
                                     [](const image::Framebuffer& fb) { return std::to_string(fb.stencil[0]); }, "0",
                                     "255"};
  m[Fault::cull_flipped] = {[] {
                              // fullscreen triangle is clockwise on screen: back-facing (ccw front).
                              scene::Scene s = make_scene(4, 4);
                              full(s, 0.5f, {1, 1, 1, 1}).state.cull = scene::CullMode::front;
                              return s;
                            },
                            [](const image::Framebuffer& fb) { return px(fb, 0, 0); }, "255,255,255,255", "0,0,0,255"};
  m[Fault::no_near_clip] = {
      [] {
        scene::Scene s = make_scene(16, 16);
        add_draw(s, Topology::triangle_list, {at(s, 0, 0, -1), at(s, 16, 0, 1), at(s, 0, 16, -1)});
        return s;
      },
      [](const image::Framebuffer& fb) { return std::to_string(count_lit(fb)); }, "28", "120"};
  m[Fault::blend_factors_swapped] = {
      [] {
        scene::Scene s = make_scene(4, 4);
        s.framebuffer.clear.color = {0, 0, 1, 1};
        full(s, 0.5f, {1, 0, 0, 0.25f}).state.blend =
            scene::Blend{{scene::BlendFactor::src_alpha, scene::BlendFactor::one_minus_src_alpha, scene::BlendOp::add},
                         {scene::BlendFactor::one, scene::BlendFactor::zero, scene::BlendOp::add},
                         {0, 0, 0, 0}};
        return s;
      },
      [](const image::Framebuffer& fb) { return px(fb, 1, 1); }, "64,0,191,64", "191,0,64,255"};
  m[Fault::unorm_truncate] = {[] {
                                scene::Scene s = make_scene(4, 4);
                                full(s, 0.5f, {0.5f, 0.25f, 1, 1});
                                return s;
                              },
                              [](const image::Framebuffer& fb) { return px(fb, 1, 1); }, "128,64,255,255",
                              "127,63,255,255"};
  m[Fault::alpha_test_strict] = {
      [] {
        scene::Scene s = make_scene(4, 4);
        full(s, 0.5f, {1, 1, 1, 0.5f}).state.alpha_test = scene::AlphaTest{CompareOp::greater_or_equal, 0.5f};
        return s;
      },
      [](const image::Framebuffer& fb) { return px(fb, 1, 1); }, "255,255,255,128", "0,0,0,255"};
  // A point of size 3 on the centre of pixel (4, 4) (a 3x3 square) and a line from (2.5, 10.5)
  // to (13.5, 10.5) through the centres of row 10 (columns 2..12: 11 fragments): 20 pixels lit.
  m[Fault::lines_points_dropped] = {[] {
                                      scene::Scene s = make_scene(16, 16);
                                      add_draw(s, Topology::point_list, {at(s, 4.5, 4.5)}).state.point_size = 3;
                                      add_draw(s, Topology::line_list, {at(s, 2.5, 10.5), at(s, 13.5, 10.5)});
                                      return s;
                                    },
                                    [](const image::Framebuffer& fb) { return std::to_string(count_lit(fb)); }, "20",
                                    "0"};
  add_shading_scenarios(m);
  add_texture_scenarios(m);
  return m;
}

TEST(Faults, CatalogueIsCovered) {
  const auto m = scenarios();
  for (const FaultInfo& f : fault_catalogue())
    EXPECT_TRUE(m.count(f.fault)) << "fault " << f.name << " has no killing scenario";
}

TEST(Faults, EachFaultChangesItsHandDerivedOutcome) {
  for (const auto& [fault, sc] : scenarios()) {
    const scene::Scene s = sc.build();
    EXPECT_EQ(sc.probe(render_scene(s)), sc.normal) << fault_name(fault) << " (normal)";
    EXPECT_EQ(sc.probe(render_scene(s, with_fault(fault))), sc.faulty) << fault_name(fault);
  }
}

TEST(Faults, FaultsLeaveUnrelatedScenesAlone) {
  // A fault only changes what its bug touches: the flat-shaded split square is the same under
  // d24-truncate, depth-bias-sign and stencil-wrap-as-clamp (no depth, no stencil).
  const scene::Scene s = scenarios().at(Fault::fill_bottom_right).build();
  const image::Framebuffer ref = render_scene(s);
  for (Fault f : {Fault::d24_truncate, Fault::depth_bias_sign, Fault::stencil_wrap_as_clamp, Fault::alpha_test_strict,
                  Fault::no_near_clip})
    EXPECT_EQ(render_scene(s, with_fault(f)), ref) << fault_name(f);
}

}  // namespace
}  // namespace rasterproof::pipeline
