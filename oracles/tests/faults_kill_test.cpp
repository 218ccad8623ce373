// Fault kill table: every fault of the reference pipeline's catalogue is judged a violation on a
// hand-made scene, with the reason code and the responsible draw the fault broke, under the
// weakest profile that can see it. `spec`: the Vulkan spec's promises alone catch it; `reference`:
// the fault is conformant behaviour (a rounding mode, a tie rule, a truncation the spec allows),
// so only the target's own tighter profile can catch it.
// A fault added to the catalogue without a row here fails CatalogueIsCovered.
#include <gtest/gtest.h>

#include <functional>
#include <map>
#include <optional>
#include <set>

#include "oracles/judge.hpp"
#include "oracles/tests/test_scenes.hpp"
#include "pipeline/faults.hpp"
#include "pipeline/render.hpp"
#include "scene/json.hpp"

namespace rasterproof::oracles {
namespace {

using pipeline::Fault;
using test::at;
using test::full;

struct Kill {
  std::function<scene::Scene()> build;
  std::string profile;       // weakest profile that catches the fault
  std::set<Reason> reasons;  // admissible reason codes of the first violation
  std::set<int> draws;       // admissible responsible draws
};

scene::Scene split_edge(bool blend) {
  scene::Scene s = test::make_scene(8, 8);
  const scene::Vec4 a{0.25f, 0, 0, 1}, b{0.5f, 0, 0, 1};
  test::add_tri(s, {at(s, 3.5, 0), at(s, 8, 4), at(s, 3.5, 8)}, {a, a, a});
  test::add_tri(s, {at(s, 3.5, 0), at(s, 3.5, 8), at(s, 0, 4)}, {b, b, b});
  if (blend) {  // by index: the second add_tri may have moved the first draw
    scene::Blend add;
    add.color = {scene::BlendFactor::one, scene::BlendFactor::one, scene::BlendOp::add};
    add.alpha = add.color;
    s.draws[0].state.blend = add;
    s.draws[1].state.blend = add;
  }
  return s;
}

// A full-screen triangle textured with `t` through sampler `sm` (replace): s = k * clip x,
// t = 0.5 (a 1-texel-high texture is constant along t), white vertex colour.
scene::Scene textured_full(std::uint32_t w, scene::Texture t, scene::Sampler sm, float k,
                           std::optional<scene::Vec2> constant_uv = {}) {
  scene::Scene s = test::make_scene(w, 4);
  s.framebuffer.clear.color = {0, 0, 1, 1};  // no grey: a wrong texel is no missing fragment
  auto& d = full(s, 0.5f, {1, 1, 1, 1});
  d.vertices.uv = {{-k, 0.5f}, {3 * k, 0.5f}, {-k, 0.5f}};
  if (constant_uv) d.vertices.uv = {*constant_uv, *constant_uv, *constant_uv};
  s.textures["t"] = std::move(t);
  s.samplers["s"] = sm;
  scene::TextureBinding b;
  b.texture = "t", b.sampler = "s", b.function = scene::TextureFunction::replace;
  d.texture = b;
  return s;
}

scene::Texture data_row(std::vector<float> grey) {
  scene::Texture t;
  t.width = std::uint32_t(grey.size()), t.height = 1;
  scene::TexelData d;
  for (float g : grey) d.texels.push_back({g, g, g, 1});
  t.source = d;
  return t;
}

// A 16 x 1 texture with a full chain (16, 8, 4, 2, 1 texels), each level one grey value.
scene::Texture mip_row(std::vector<float> level_grey) {
  scene::Texture t = data_row(std::vector<float>(16, level_grey[0]));
  t.mipmaps = scene::MipmapSource::levels;
  for (std::size_t l = 1; l < level_grey.size(); ++l) {
    const float g = level_grey[l];
    t.levels.push_back(scene::TexelData{std::vector<scene::Vec4>(std::size_t(16) >> l, scene::Vec4{g, g, g, 1})});
  }
  return t;
}

// A full-screen triangle lit in world space: world positions equal to its clip x, y at z = 0,
// normal (0, 0, 1), white material; no camera (V = (0, 0, 1)).
scene::Scene lit_full(std::uint32_t size, scene::ShadingModel model, scene::Reflection refl, scene::Light light,
                      scene::Vec3 specular = {0, 0, 0}, float shininess = 1) {
  scene::Scene s = test::make_scene(size, size);
  auto& d = full(s, 0.5f, {1, 1, 1, 1});
  d.vertices.color.clear();
  d.vertices.normal = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  d.vertices.world_position = {{-1, -1, 0}, {3, -1, 0}, {-1, 3, 0}};
  scene::Material mat;
  mat.ambient = {0, 0, 0};
  mat.diffuse = specular == scene::Vec3{0, 0, 0} ? scene::Vec3{1, 1, 1} : scene::Vec3{0, 0, 0};
  mat.specular = specular;
  mat.shininess = shininess;
  s.materials["m"] = mat;
  s.lights = {light};
  d.shading = scene::Shading{model, refl, "m", scene::NormalSource::given};
  return s;
}

scene::Light make_light(scene::LightType type, scene::Vec3 position, scene::Vec3 direction) {
  scene::Light l;
  l.type = type;
  l.position = position;
  l.direction = direction;
  return l;
}

std::map<Fault, Kill> kills() {
  std::map<Fault, Kill> m;
  using scene::LightType;
  using scene::Reflection;
  using scene::ShadingModel;
  // Point light 0.2 above the plane's centre: per fragment N.L = 1 under it (255); lit at the
  // far vertices (N.L = 0.2 / |(1, 1, 0.2)| = 0.14 and 0.06) and interpolated: about 25.
  m[Fault::phong_as_gouraud] = {[] {
                                  return lit_full(8, ShadingModel::phong, Reflection::lambert,
                                                  make_light(LightType::point, {0, 0, 0.2f}, {0, 0, -1}));
                                },
                                "spec",
                                {Reason::shading_out_of_bounds},
                                {0}};
  // L = (c, 0, c), V = (0, 0, 1): N.H = 0.924, ^8 = 0.53 (135); H unnormalised: 1.707^8 -> 255.
  m[Fault::blinn_unnormalized_h] = {[] {
                                      const float c = 0.70710678f;
                                      return lit_full(4, ShadingModel::phong, Reflection::blinn_phong,
                                                      make_light(LightType::directional, {}, {-c, 0, -c}), {1, 1, 1},
                                                      8);
                                    },
                                    "spec",
                                    {Reason::shading_out_of_bounds},
                                    {0}};
  // Light below the surface (N.L = -0.6) with N.H = 0.447 > 0: no specular (0); without the
  // guard 0.447 (114).
  m[Fault::specular_no_ndotl_guard] = {[] {
                                         return lit_full(4, ShadingModel::phong, Reflection::blinn_phong,
                                                         make_light(LightType::directional, {}, {-0.8f, 0, 0.6f}),
                                                         {1, 1, 1}, 1);
                                       },
                                       "spec",
                                       {Reason::shading_out_of_bounds},
                                       {0}};
  // Constant attenuation 4: f_att = 1/4 (64 under the light); ignored: 255.
  m[Fault::attenuation_ignored] = {[] {
                                     scene::Light l = make_light(LightType::point, {0, 0, 1}, {0, 0, -1});
                                     l.attenuation = scene::Vec3{4, 0, 0};
                                     return lit_full(8, ShadingModel::phong, Reflection::lambert, l);
                                   },
                                   "spec",
                                   {Reason::shading_out_of_bounds},
                                   {0}};
  // Spot at (0, 0, 1) pointing down, exponent 8, cut-off 60 degrees: at (0.5, 0, 0),
  // -L.D = 0.894, ^8 = 0.41, times N.L = 0.894: 93; exponent ignored: 228.
  m[Fault::spot_exponent_ignored] = {[] {
                                       scene::Light l = make_light(LightType::spot, {0, 0, 1}, {0, 0, -1});
                                       l.exponent = 8;
                                       l.cutoff_deg = 60;
                                       return lit_full(8, ShadingModel::phong, Reflection::lambert, l);
                                     },
                                     "spec",
                                     {Reason::shading_out_of_bounds},
                                     {0}};
  // model = scale(2, 1, 1), normal (1, 1, 0), light along +x: the normal matrix gives
  // N = (0.5, 1, 0)/|.|, N.L = 0.447 (114); the model itself (2, 1, 0)/|.|: 0.894 (228).
  m[Fault::normal_matrix_is_model] = {
      [] {
        scene::Scene s = test::make_scene(4, 4);
        s.lights = {make_light(LightType::directional, {}, {-1, 0, 0})};
        scene::Material mat;
        mat.ambient = {0, 0, 0};
        s.materials["m"] = mat;
        scene::Draw d;
        d.space = scene::Space::object;
        scene::Mat4 model = scene::kIdentity;
        model[0][0] = 2;
        d.model = model;
        // One triangle over the framebuffer (x scaled by 2).
        d.vertices.position = {{-0.5f, -1, 0.5f, 1}, {1.5f, -1, 0.5f, 1}, {-0.5f, 3, 0.5f, 1}};
        d.vertices.normal = {{1, 1, 0}, {1, 1, 0}, {1, 1, 0}};
        d.shading = scene::Shading{ShadingModel::gouraud, Reflection::lambert, "m", scene::NormalSource::given};
        s.draws.push_back(d);
        return s;
      },
      "spec",
      {Reason::shading_out_of_bounds},
      {0}};
  // Left edge through the centres of column 3: top-left covers it; bottom-right does not.
  m[Fault::fill_bottom_right] = {
      [] { return split_edge(false); }, "reference", {Reason::missing_coverage, Reason::unexpected_coverage}, {0, 1}};
  // Both triangles cover the shared edge: with additive blending 0.25 + 0.5 is covered twice,
  // which the exactly-once rule forbids even under the spec.
  m[Fault::ties_both] = {[] { return split_edge(true); }, "spec", {Reason::unexpected_coverage}, {0, 1}};
  // Right edge at 10.5 + 1/32: 8 subpixels right of the centre of column 10 (covered); at 4
  // bits it snaps to 10.5 (168.5 -> 168, even) and the centre is on the exclusive right edge.
  m[Fault::subpixel_4] = {[] {
                            scene::Scene s = test::make_scene(32, 32);
                            const double x = 10.5 + 1.0 / 32;
                            test::add_tri(s, {at(s, x, 2), at(s, x, 30), at(s, 1, 16)});
                            return s;
                          },
                          "spec",
                          {Reason::missing_coverage},
                          {0}};
  // Right edge at 2688.75/256: nearest gives 2689 (centre inside), truncation 2688 (on the
  // exclusive edge). Truncation is a rounding the spec allows: reference profile.
  m[Fault::snap_truncate] = {[] {
                               scene::Scene s = test::make_scene(32, 32);
                               const double x = 2688.75 / 256;
                               test::add_tri(s, {at(s, x, 2), at(s, x, 30), at(s, 1, 16)});
                               return s;
                             },
                             "reference",
                             {Reason::missing_coverage},
                             {0}};
  // w = 1, 1, 4 with colour 0, 0, 1: affine interpolation is far from perspective-correct.
  m[Fault::no_perspective] = {[] {
                                scene::Scene s = test::make_scene(16, 16);
                                test::add_tri(s, {at(s, 0, 0, 0.5, 1), at(s, 16, 0, 0.5, 1), at(s, 0, 16, 0.5, 4)},
                                              {{0, 0, 0, 1}, {0, 0, 0, 1}, {1, 1, 1, 1}});
                                return s;
                              },
                              "spec",
                              {Reason::shading_out_of_bounds},
                              {0}};
  m[Fault::provoking_last] = {[] {
                                scene::Scene s = test::make_scene(8, 8);
                                full(s, 0.5f, {1, 0, 0, 1}).vertices.color = {{1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1}};
                                s.draws[0].state.interpolation = scene::Interpolation::flat;
                                return s;
                              },
                              "spec",
                              {Reason::shading_out_of_bounds},
                              {0}};
  // Equal depths with less_or_equal: the second must pass. Equal depths are z-fighting (MAY)
  // under the spec's budget; the reference computes both identically: reference profile.
  // z = 0.3f: 0.3000000119 * (2^24 - 1) = 5033164.70, far from a rounding boundary, so both
  // store exactly 5033165 (at 0.5 the product is a tie and either k is admissible).
  m[Fault::depth_lequal_as_less] = {[] {
                                      scene::Scene s = test::make_scene(4, 4, scene::DepthFormat::d24);
                                      scene::DepthState d;
                                      d.compare = scene::CompareOp::less_or_equal;
                                      full(s, 0.3f, {1, 0, 0, 1}).state.depth = d;
                                      full(s, 0.3f, {0, 1, 0, 1}).state.depth = d;
                                      return s;
                                    },
                                    "reference",
                                    {Reason::wrong_depth_winner},
                                    {0, 1}};
  // Truncating D24 is one of the two neighbours the spec allows: reference profile.
  m[Fault::d24_truncate] = {[] {
                              scene::Scene s = test::make_scene(4, 4, scene::DepthFormat::d24);
                              full(s, 0.3f, {1, 1, 1, 1}).state.depth = scene::DepthState{};
                              return s;
                            },
                            "reference",
                            {Reason::depth_value},
                            {0}};
  // Bias -64 LSB pulls green in front of red (equal planes); subtracted, it sinks behind.
  m[Fault::depth_bias_sign] = {[] {
                                 scene::Scene s = test::make_scene(4, 4, scene::DepthFormat::d24);
                                 full(s, 0.5f, {1, 0, 0, 1}).state.depth = scene::DepthState{};
                                 scene::DepthState d;
                                 d.bias = scene::DepthBias{-64, 0, 0};
                                 full(s, 0.5f, {0, 1, 0, 1}).state.depth = d;
                                 return s;
                               },
                               // 64 LSB of d24 is below the spec's own 1 part in 10^5 of z_f
                               // (8e-5: 1342 LSB), not below binary32's.
                               "spec+binary32",
                               {Reason::wrong_depth_winner},
                               {0, 1}};
  m[Fault::stencil_wrap_as_clamp] = {[] {
                                       scene::Scene s = test::make_scene(4, 4, scene::DepthFormat::none, true);
                                       s.framebuffer.clear.stencil = 255;
                                       scene::StencilFace f;
                                       f.pass = scene::StencilOp::increment_and_wrap;
                                       full(s, 0.5f, {1, 1, 1, 1}).state.stencil = scene::StencilState{f, f};
                                       return s;
                                     },
                                     "spec",
                                     {Reason::stencil_value},
                                     {0}};
  // The full-screen triangle is clockwise on screen: back-facing; cull front keeps it.
  m[Fault::cull_flipped] = {[] {
                              scene::Scene s = test::make_scene(4, 4);
                              full(s, 0.5f, {1, 1, 1, 1}).state.cull = scene::CullMode::front;
                              return s;
                            },
                            "spec",
                            {Reason::missing_coverage},
                            {0}};
  m[Fault::no_near_clip] = {[] {
                              scene::Scene s = test::make_scene(16, 16);
                              test::add_tri(s, {at(s, 0, 0, -1), at(s, 16, 0, 1), at(s, 0, 16, -1)});
                              return s;
                            },
                            "spec",
                            {Reason::unexpected_coverage},
                            {0}};
  m[Fault::blend_factors_swapped] = {
      [] {
        scene::Scene s = test::make_scene(4, 4);
        s.framebuffer.clear.color = {0, 0, 1, 1};
        scene::Blend b;
        b.color = {scene::BlendFactor::src_alpha, scene::BlendFactor::one_minus_src_alpha, scene::BlendOp::add};
        b.alpha = {scene::BlendFactor::one, scene::BlendFactor::zero, scene::BlendOp::add};
        full(s, 0.5f, {1, 0, 0, 0.25f}).state.blend = b;
        return s;
      },
      "spec",
      {Reason::blend_out_of_bounds},
      {0}};
  // 0.6 * 255 = 153 exactly? no: 152.99999... in binary; use 0.5: 127.5 -> 128, truncated 127,
  // which the spec's either-neighbour rule admits: reference profile.
  m[Fault::unorm_truncate] = {[] {
                                scene::Scene s = test::make_scene(4, 4);
                                full(s, 0.5f, {0.5f, 0.5f, 0.5f, 1});
                                return s;
                              },
                              "reference",
                              {Reason::shading_out_of_bounds},
                              {0}};
  // alpha == reference == 0.5 with >=: a tie, MAY under the spec; the reference interpolates a
  // constant exactly: reference profile.
  m[Fault::alpha_test_strict] = {
      [] {
        scene::Scene s = test::make_scene(4, 4);
        full(s, 0.5f, {1, 1, 1, 0.5f}).state.alpha_test = scene::AlphaTest{scene::CompareOp::greater_or_equal, 0.5f};
        return s;
      },
      "reference",
      {Reason::alpha_test},
      {0}};
  // Texturing (texture_envelope.hpp): clamp_to_edge beyond the edge must repeat the white edge
  // texel; the border (opaque black) is outside every texel.
  m[Fault::clamp_edge_as_border] = {
      [] {
        scene::Sampler sm;
        sm.address = {scene::AddressMode::clamp_to_edge, scene::AddressMode::clamp_to_edge};
        return textured_full(8, data_row({1, 1}), sm, 1);
      },
      "spec",
      {Reason::shading_out_of_bounds},
      {0}};
  // mirrored_repeat, nearest, u in (-8, 8) on 4 texels 0, 1/3, 2/3, 1: texel -5 mirrors to 3,
  // the fault reads 2.
  m[Fault::mirror_off_by_one] = {
      [] {
        scene::Sampler sm;
        sm.address = {scene::AddressMode::mirrored_repeat, scene::AddressMode::mirrored_repeat};
        return textured_full(16, data_row({0, 1.0f / 3, 2.0f / 3, 1}), sm, 2);
      },
      "spec",
      {Reason::texel_out_of_bounds},
      {0}};
  // Linear magnification of a black/white pair: u = 0.75 blends 1/4 white (64), without the
  // -1/2 3/4 (191); 4-bit weights (the spec's minimum) cannot explain it.
  m[Fault::texel_center_missing] = {
      [] {
        scene::Sampler sm;
        sm.address = {scene::AddressMode::clamp_to_edge, scene::AddressMode::clamp_to_edge};
        sm.mag = sm.min = scene::Filter::linear;
        return textured_full(8, data_row({0, 1}), sm, 1);
      },
      "spec",
      {Reason::texel_out_of_bounds},
      {0}};
  // Weights truncated to 4 bits: conformant for a device with subTexelPrecisionBits 4 (the
  // spec's minimum), so only the reference profile's 8 bits rounded to nearest catch it.
  // Pixel centres of a 10-wide framebuffer give fractions in tenths.
  m[Fault::bilinear_truncated_weights] = {
      [] {
        scene::Sampler sm;
        sm.address = {scene::AddressMode::clamp_to_edge, scene::AddressMode::clamp_to_edge};
        sm.mag = sm.min = scene::Filter::linear;
        return textured_full(10, data_row({0, 1}), sm, 1);
      },
      "reference",
      {Reason::texel_out_of_bounds},
      {0}};
  // s = 300000.3125 on 100 texels: u = 30000031.25 (texel 31); in float 30000032 (texel 32).
  // The spec lets u be a float product and the interpolated s err by ulps of 300000: only the
  // reference (double u, s exact) catches it.
  // A point of size 3 on the centre of pixel (4, 4): the square [3, 6]^2 covers the centres of
  // pixels 3..5 on both axes, the middle one with a margin of 1 pixel, beyond the spec's size
  // latitude (pointSizeGranularity <= 1: side >= 2.5) and its edge and snapping latitude: MUST
  // under the spec. Dropped: missing coverage at the point (draw 0). The line is MUST under the
  // reference (diamond-exit interior) only.
  m[Fault::lines_points_dropped] = {[] {
                                      scene::Scene s = test::make_scene(16, 16);
                                      scene::Draw pt;
                                      pt.topology = scene::Topology::point_list;
                                      pt.vertices.position = {at(s, 4.5, 4.5)};
                                      pt.state.point_size = 3;
                                      s.draws.push_back(pt);
                                      scene::Draw ln;
                                      ln.topology = scene::Topology::line_list;
                                      ln.vertices.position = {at(s, 2.5, 10.5), at(s, 13.5, 10.5)};
                                      s.draws.push_back(ln);
                                      return s;
                                    },
                                    "spec",
                                    {Reason::missing_coverage},
                                    {0, 1}};
  m[Fault::wrap_precision_float] = {[] {
                                      scene::Texture t;
                                      t.width = 100, t.height = 1;
                                      t.source = scene::Gradient{{0, 0, 0, 1}, {1, 1, 1, 1}, scene::Axis::x};
                                      return textured_full(4, t, scene::Sampler{}, 1, scene::Vec2{300000.3125f, 0.5f});
                                    },
                                    "reference",
                                    {Reason::texel_out_of_bounds},
                                    {0}};
  // LOD (texture_envelope.hpp lod_interval): 16 texels on 8 pixels at s = k * clip x give
  // ds/dx = 2k / 8, m_u = 4k texels per pixel (t constant: m_v = 0). Levels 0 and 1 black, 2..4
  // white, nearest mip. Bias 2 at k = 1/4 (rho = 1): lambda = 2, level 2 (white); the spec
  // admits rho in [1, sqrt 2] and a 2^-4 log2 error, lambda in [1.94, 2.56]: levels 2, 3.
  // Ignored: lambda = 0, level 0 (black).
  m[Fault::lod_bias_ignored] = {[] {
                                  scene::Sampler sm;
                                  sm.mip = scene::MipMode::nearest;
                                  sm.lod_bias = 2;
                                  return textured_full(8, mip_row({0, 0, 1, 1, 1}), sm, 0.25f);
                                },
                                "spec",
                                {Reason::texel_out_of_bounds},
                                {0}};
  // rho = 2^1.75 (k = 2^1.75 / 4): lambda = 1.75 rounds to level 2 (white); the spec admits
  // [1.69, 2.31] (rho >= max(m_u, m_v) = m_u, the log2 error), still level 2 only. mip-floor
  // takes floor(1.75) = 1 (black).
  m[Fault::mip_floor] = {[] {
                           scene::Sampler sm;
                           sm.mip = scene::MipMode::nearest;
                           return textured_full(8, mip_row({0, 0, 1, 1, 1}), sm, 0.84089642f);
                         },
                         "spec",
                         {Reason::texel_out_of_bounds},
                         {0}};
  // Cube projector from world positions (x, y, 1) with |x|, |y| < 1 on screen: the +Z face,
  // texel 4 (0.8) of a 6-texel strip of faces; swapped: -Z, texel 5 (1.0).
  m[Fault::cube_face_swap] = {
      [] {
        scene::Scene s = textured_full(8, data_row({0, 0.2f, 0.4f, 0.6f, 0.8f, 1}), scene::Sampler{}, 1);
        scene::Draw& d = s.draws[0];
        d.vertices.world_position = {{-1, -1, 1}, {3, -1, 1}, {-1, 3, 1}};
        d.texture->projector.type = scene::ProjectorType::cube;
        return s;
      },
      "spec",
      {Reason::texel_out_of_bounds},
      {0}};
  // An environment map (cube, the reflection vector) on a plane z = 0 whose vertex normals are
  // (1, 0, 1): R = 2 (N.V) N - V = (1, 0, 0) with V = (0, 0, 1), face +X, texel 0 (0); about the
  // face normal (0, 0, 1) R = (0, 0, 1), face +Z, texel 4 (0.8).
  m[Fault::reflection_face_normal] = {
      [] {
        scene::Scene s = textured_full(8, data_row({0, 0.2f, 0.4f, 0.6f, 0.8f, 1}), scene::Sampler{}, 1);
        scene::Draw& d = s.draws[0];
        d.vertices.world_position = {{-1, -1, 0}, {3, -1, 0}, {-1, 3, 0}};
        d.vertices.normal = {{1, 0, 1}, {1, 0, 1}, {1, 0, 1}};
        d.texture->projector = {scene::ProjectorType::cube, scene::ProjectorInput::reflection, scene::Axis::z};
        return s;
      },
      "spec",
      {Reason::texel_out_of_bounds},
      {0}};
  // A quad over x in [0, 1] with normals (-1, 0, 0) displaced by 0.5 (a one-texel height map of
  // 1): every position the oracle admits has x in [-0.5, 0.5], pixels 2..5 of 8; moved inward
  // (x in [0.5, 1.5]) the first of them, (2, 0) in the first triangle, is missing.
  m[Fault::displacement_inward] = {[] {
                                     scene::Scene s = test::make_scene(8, 4);
                                     s.framebuffer.clear.color = {0, 0, 1, 1};
                                     auto& d = scene::test::add_draw(
                                         s, scene::Topology::triangle_strip,
                                         {{0, -1, 0.5f, 1}, {1, -1, 0.5f, 1}, {0, 1, 0.5f, 1}, {1, 1, 0.5f, 1}},
                                         {{1, 1, 1, 1}, {1, 1, 1, 1}, {1, 1, 1, 1}, {1, 1, 1, 1}});
                                     d.space = scene::Space::object;
                                     d.vertices.normal.assign(4, {-1, 0, 0});
                                     d.vertices.uv.assign(4, {0.5f, 0.5f});
                                     s.textures["h"] = data_row({1});
                                     s.samplers["n"] = scene::Sampler{};
                                     d.displacement = scene::Displacement{"h", "n", 0.5f};
                                     return s;
                                   },
                                   "spec",
                                   {Reason::missing_coverage},
                                   {0}};
  // A pass fills a 2x2 framebuffer grey (0.6) over a black clear; the scene shows it through a
  // nearest-sampled full quad: the oracle admits the pass's grey (153 +- 1); read stale, black.
  m[Fault::pass_output_stale] = {[] {
                                   scene::Scene inner = test::make_scene(2, 2);
                                   full(inner, 0.5f, {0.6f, 0.6f, 0.6f, 1});
                                   scene::Pass ps;
                                   ps.name = "p";
                                   ps.framebuffer = inner.framebuffer;
                                   ps.framebuffer.clear.color = {0, 0, 0, 1};
                                   ps.draws = inner.draws;
                                   scene::Texture t;
                                   t.width = t.height = 2;
                                   t.source = scene::PassOutput{"p"};
                                   scene::Scene s = textured_full(8, t, scene::Sampler{}, 1);
                                   s.passes.push_back(ps);
                                   return s;
                                 },
                                 "spec",
                                 {Reason::texel_out_of_bounds, Reason::shading_out_of_bounds},
                                 {0}};
  // A Phong plane facing +z (tangent +x) lit from L = (1, 0, 1) / sqrt 2, bump-mapped by a 3-texel
  // ramp 0, 1/2, 1 in s = (x + 1) / 2 (nearest, scale 2): over the middle texel (pixels 2 and 3 of
  // 6) s +- 1/3 reads texels 0 and 2, hs = 1/2, N' = normalize(-1, 0, 1) is perpendicular to L and
  // the oracle admits black only; uphill N' = L gives white.
  m[Fault::bump_uphill] = {[] {
                             scene::Scene s = lit_full(6, ShadingModel::phong, Reflection::lambert,
                                                       make_light(LightType::directional, {}, {-1, 0, -1}));
                             scene::Draw& d = s.draws[0];
                             d.vertices.uv = {{0, 0}, {2, 0}, {0, 2}};
                             d.vertices.tangent.assign(3, {1, 0, 0});
                             scene::Texture h;
                             h.width = 3, h.height = 1;
                             h.source = scene::TexelData{{{0, 0, 0, 1}, {0.5f, 0, 0, 1}, {1, 0, 0, 1}}};
                             s.textures["h"] = h;
                             scene::Sampler n;
                             n.address = {scene::AddressMode::clamp_to_edge, scene::AddressMode::clamp_to_edge};
                             s.samplers["n"] = n;
                             d.bump = scene::HeightMap{"h", "n", 2.0f};
                             return s;
                           },
                           "spec",
                           {Reason::shading_out_of_bounds},
                           {0}};
  // 4 samples; a white rectangle over x in [0, 1.3125]: in pixel column 1 only the standard
  // location x = 0.125 is covered (the others lie 0.0625 px or more right of the edge), so the
  // oracle admits the resolve 1/4 (63 or 64); shifted by 1/8 two locations are: 128.
  m[Fault::sample_locations_shifted] = {[] {
                                          scene::Scene s = test::make_scene(4, 4);
                                          s.framebuffer.samples = 4;
                                          scene::test::add_rect(s, 0, 0, 1.3125, 4, {1, 1, 1, 1});
                                          return s;
                                        },
                                        "spec",
                                        {Reason::unexpected_coverage},
                                        {0}};
  // A Phong plane at world z = 0 facing +z, lit head-on (N.L = 1: white), shadow-mapped through the
  // identity matrix (light depth z = 0) by a 1-texel map of depth 0.1 with bias 0.25: -0.25 <= 0.1
  // is lit and the oracle admits white only; the bias added, 0.25 > 0.1 is in shadow: black (over
  // a blue clear, which no missing coverage explains).
  m[Fault::shadow_bias_sign] = {[] {
                                  scene::Scene s = lit_full(6, ShadingModel::phong, Reflection::lambert,
                                                            make_light(LightType::directional, {}, {0, 0, -1}));
                                  s.framebuffer.clear.color = {0, 0, 1, 1};
                                  scene::Texture sm;
                                  sm.format = scene::TextureFormat::rgba32f;
                                  sm.source = scene::TexelData{{{0.1f, 0, 0, 1}}};
                                  s.textures["sm"] = sm;
                                  s.samplers["n"] = scene::Sampler{};
                                  s.draws[0].shadow = scene::Shadow{"sm", "n", 0, 0.25f, scene::kIdentity};
                                  return s;
                                },
                                "spec",
                                {Reason::shading_out_of_bounds},
                                {0}};
  return m;
}

// Faults the envelope cannot see yet (none at present); a fault listed here needs no row.
bool awaits_lighting_or_texture_oracle(std::string_view name) {
  static const std::set<std::string_view> kNames = {};
  return kNames.count(name) > 0;
}

// A shading fault on the docs' perspective scene (a clipped ground with a triangle in front):
// the violations are blamed on shading, not on coverage by a neighbouring primitive whose
// colour, extrapolated far from where it may cover, happens to match (judge_explain.cpp,
// kBlameReachPx). Before that rule three quarters of them read unexpected_coverage.
TEST(FaultKill, ShadingFaultIsNotBlamedOnFarCoverage) {
  const auto r =
      scene::load_scene_file(std::string(RASTERPROOF_SOURCE_DIR) + "/goldens/demos/pipeline-perspective.json");
  ASSERT_TRUE(r.scene.has_value());
  const scene::Scene& s = *r.scene;
  const image::Framebuffer clean = pipeline::render(s);
  pipeline::RenderOptions opt;
  opt.faults.add(pipeline::Fault::no_perspective);
  const image::Framebuffer faulty = pipeline::render(s, opt);
  const Verdict v = judge(s, faulty, &clean, reference_profile());
  ASSERT_GT(v.violation, 1000u);
  const std::size_t shading = v.by_reason[static_cast<std::size_t>(Reason::shading_out_of_bounds)];
  const std::size_t coverage = v.by_reason[static_cast<std::size_t>(Reason::unexpected_coverage)];
  EXPECT_GT(shading, v.violation * 9 / 10) << coverage << " unexpected_coverage";
  // Those still read as coverage lie within a pixel of where the blamed primitive may cover.
  for (const Violation& vi : v.violations) {
    if (vi.reason != Reason::unexpected_coverage || vi.draw < 0) continue;
    SceneOracle o(s, reference_profile());
    bool near = false;
    for (const Prim& t : o.prims()) {
      if (t.draw != vi.draw || t.prim != vi.primitive) continue;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          CoverageStats st;
          near = near || classify(t, vi.x + dx, vi.y + dy, o.profile(), st).cover != Cover::must_not;
        }
    }
    EXPECT_TRUE(near) << "(" << vi.x << "," << vi.y << ") draw " << vi.draw << " primitive " << vi.primitive;
    break;  // one is enough: the rule is the same for all
  }
}

TEST(FaultKill, CatalogueIsCovered) {
  const auto m = kills();
  for (const auto& f : pipeline::fault_catalogue())
    EXPECT_TRUE(m.count(f.fault) || awaits_lighting_or_texture_oracle(f.name)) << f.name << ": add a kill scenario";
}

TEST(FaultKill, EveryFaultIsJudgedAViolation) {
  for (const auto& [fault, k] : kills()) {
    const std::string name(pipeline::fault_name(fault));
    const scene::Scene s = k.build();
    PrecisionProfile p;
    ASSERT_TRUE(profile_by_name(k.profile, 8, p));
    const image::Framebuffer clean = pipeline::render(s);
    pipeline::RenderOptions opt;
    opt.faults.add(fault);
    const image::Framebuffer faulty = pipeline::render(s, opt);
    // The clean render is judged clean under both profiles (soundness on this scene) ...
    EXPECT_TRUE(judge(s, clean, &clean, spec_profile()).clean()) << name;
    EXPECT_TRUE(judge(s, clean, &clean, reference_profile()).clean()) << name;
    // ... and the faulty one a violation, for the reason the fault breaks.
    const Verdict v = judge(s, faulty, &clean, p);
    ASSERT_GT(v.violation, 0u) << name << " not killed under " << k.profile;
    const Violation& first = v.violations.front();
    EXPECT_TRUE(k.reasons.count(first.reason)) << name << ": reason " << reason_name(first.reason) << " at (" << first.x
                                               << "," << first.y << ") " << first.bound;
    EXPECT_TRUE(k.draws.count(first.draw)) << name << ": draw " << first.draw;
    EXPECT_EQ(first.primitive, 0) << name;
    // A fault that the spec profile catches is caught by the tighter reference profile too.
    if (k.profile == "spec") {
      EXPECT_GT(judge(s, faulty, &clean, reference_profile()).violation, 0u) << name;
    }
  }
}

}  // namespace
}  // namespace rasterproof::oracles
