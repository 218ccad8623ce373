// The feature set names what a scene needs, and nothing it does not.
#include <gtest/gtest.h>

#include <set>

#include "scene/features.hpp"
#include "scene/json.hpp"

using namespace rasterproof::scene;
using F = Feature;

namespace {
Scene parse(const std::string& t) {
  LoadResult r = parse_scene(t);
  EXPECT_TRUE(r.ok()) << (r.errors.empty() ? "" : r.errors[0].str());
  return r.ok() ? *r.scene : Scene{};
}
}  // namespace

TEST(SceneFeatures, MinimalTriangleNeedsOnlyTriangles) {
  Scene s = parse(R"({"rasterproof": 1, "framebuffer": {"width": 8, "height": 8},
    "draws": [{"vertices": {"position": [[-1,-1,0,1],[1,-1,0,1],[0,1,0,1]]}}]})");
  const FeatureSet f = features(s);
  EXPECT_EQ(f.to_string(), "triangles");
}

TEST(SceneFeatures, DefaultValuedBlocksAddNothing) {
  // A viewport and scissor equal to the framebuffer, an always-pass alpha test, a depth block
  // with test off: none of them change the result, so none is a feature.
  Scene s = parse(R"({"rasterproof": 1, "framebuffer": {"width": 8, "height": 8, "depth": "d16"},
    "viewport": {"x": 0, "y": 0, "width": 8, "height": 8}, "scissor": {"x": 0, "y": 0, "width": 8, "height": 8},
    "draws": [{"vertices": {"position": [[-1,-1,0,1],[1,-1,0,1],[0,1,0,1]]},
               "state": {"alpha_test": {"compare": "always"}, "depth": {"test": false}}}]})");
  const FeatureSet f = features(s);
  EXPECT_FALSE(f.has(F::custom_viewport));
  EXPECT_FALSE(f.has(F::scissor));
  EXPECT_FALSE(f.has(F::alpha_test));
  EXPECT_FALSE(f.has(F::depth_test));
  EXPECT_TRUE(f.has(F::depth_d16));
}

TEST(SceneFeatures, StateBlocksAreFlagged) {
  Scene s = parse(R"({"rasterproof": 1, "framebuffer": {"width": 8, "height": 8, "depth": "d32f", "stencil": true},
    "scissor": {"x": 1, "y": 0, "width": 4, "height": 8},
    "draws": [{"topology": "triangle_strip", "indices": [0,1,2,3],
               "vertices": {"position": [[-1,-1,0,1],[1,-1,0,1],[-1,1,0,1],[1,1,0,1]],
                            "color": [[1,0,0,1],[0,1,0,1],[0,0,1,1],[1,1,1,1]]},
               "state": {"cull": "back", "front_face": "cw", "provoking_vertex": "last",
                         "depth": {"test": true, "write": true, "compare": "greater", "bias": {"constant": 2, "clamp": 0.1}},
                         "stencil": {"front": {"pass": "replace", "reference": 1}},
                         "alpha_test": {"compare": "greater", "reference": 0.5},
                         "blend": {"color": {"src": "constant_color", "dst": "zero", "op": "max"}},
                         "write_mask": "rgb"}},
              {"topology": "line_list", "vertices": {"position": [["nan",0,0,1],[1,1,0,1]]},
               "state": {"line_width": 2}}]})");
  const FeatureSet f = features(s);
  for (F x : {F::triangles,     F::lines,          F::indexed,        F::vertex_color,     F::cull,
              F::front_face_cw, F::provoking_last, F::depth_d32f,     F::stencil_buffer,   F::scissor,
              F::depth_test,    F::depth_write,    F::depth_bias,     F::depth_bias_clamp, F::stencil_test,
              F::alpha_test,    F::blend,          F::blend_constant, F::blend_min_max,    F::write_mask,
              F::wide_lines,    F::nonfinite})
    EXPECT_TRUE(f.has(x)) << to_string(x);
  for (F x : {F::points, F::lighting, F::texture, F::object_space, F::camera, F::depth_clamp, F::multisample,
              F::large_points})
    EXPECT_FALSE(f.has(x)) << to_string(x);
}

TEST(SceneFeatures, LightingAndTexturing) {
  Scene s = parse(R"({"rasterproof": 1, "framebuffer": {"width": 8, "height": 8},
    "camera": {}, "lights": [{"type": "ambient", "color": [0.1,0.1,0.1]}, {"type": "spot", "position": [0,0,2], "direction": [0,0,-1], "exponent": 4, "cutoff_deg": 30, "attenuation": [1,0,0]}],
    "materials": {"shiny": {"specular": [1,1,1], "shininess": 32}},
    "textures": {"t": {"width": 4, "height": 4, "format": "rgba32f", "generate": {"gradient": {}}, "mipmaps": "generate"}},
    "samplers": {"s": {"address": ["mirror_clamp_to_edge", "clamp_to_border"], "min": "linear", "mip": "linear", "anisotropy": 4, "lod_bias": 0.5}},
    "draws": [{"space": "object", "vertices": {"position": [[-1,-1,0],[1,-1,0],[0,1,0]], "uv": [[0,0],[1,0],[0,1]]},
               "shading": {"model": "phong", "reflection": "blinn_phong", "material": "shiny", "normals": "average"},
               "texture": {"texture": "t", "sampler": "s", "function": "decal", "projector": {"type": "spherical", "input": "position"}}}]})");
  const FeatureSet f = features(s);
  for (F x : {F::object_space,
              F::camera,
              F::lighting,
              F::light_ambient,
              F::light_spot,
              F::attenuation,
              F::reflection_lambert,
              F::reflection_blinn_phong,
              F::specular,
              F::shading_phong,
              F::average_normals,
              F::texture,
              F::texture_rgba32f,
              F::mipmaps,
              F::filter_linear,
              F::mip_linear,
              F::anisotropy,
              F::lod_bias,
              F::address_mirror_clamp_to_edge,
              F::address_clamp_to_border,
              F::texfunc_decal,
              F::projector_spherical})
    EXPECT_TRUE(f.has(x)) << to_string(x);
  for (F x : {F::reflection_phong, F::light_point, F::light_directional, F::shading_gouraud, F::address_repeat,
              F::projector_uv, F::texture_file})
    EXPECT_FALSE(f.has(x)) << to_string(x);
}

TEST(SceneFeatures, NamesAreUniqueAndListed) {
  FeatureSet all;
  for (std::size_t i = 0; i < kFeatureCount; ++i) all.add(static_cast<Feature>(i));
  EXPECT_EQ(all.size(), kFeatureCount);
  std::set<std::string> names;
  for (Feature f : all.list()) names.insert(std::string(to_string(f)));
  EXPECT_EQ(names.size(), kFeatureCount);
}
