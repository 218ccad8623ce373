// Scenes for the shading and texturing tests: a full-framebuffer quad in clip space whose world
// position equals its clip (x, y) at z = 0, facing +z, with texture coordinates (0,0) at the
// top-left corner and (1,1) at the bottom-right.
#pragma once

#include "pipeline/tests/test_util.hpp"

namespace rasterproof::pipeline::test {

inline scene::Draw& quad(scene::Scene& s, scene::ShadingModel model = scene::ShadingModel::phong,
                         scene::Reflection refl = scene::Reflection::lambert, scene::Vec2 uv0 = {0, 0},
                         scene::Vec2 uv1 = {1, 1}) {
  scene::Draw d;
  d.topology = scene::Topology::triangle_list;
  d.vertices.position = {{-1, -1, 0.5f, 1}, {1, -1, 0.5f, 1}, {1, 1, 0.5f, 1}, {-1, 1, 0.5f, 1}};
  d.vertices.world_position = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
  d.vertices.normal = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  d.vertices.uv = {{uv0[0], uv0[1]}, {uv1[0], uv0[1]}, {uv1[0], uv1[1]}, {uv0[0], uv1[1]}};
  d.indices = std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3};
  if (model != scene::ShadingModel::unlit || !s.lights.empty()) {
    scene::Shading sh;
    sh.model = model;
    sh.reflection = refl;
    sh.material = s.materials.count("m") ? "m" : "";
    d.shading = sh;
  }
  s.draws.push_back(std::move(d));
  return s.draws.back();
}

inline scene::Light light(scene::LightType t, scene::Vec3 color = {1, 1, 1}) {
  scene::Light l;
  l.type = t;
  l.color = color;
  return l;
}

inline scene::Material material(scene::Vec3 ka, scene::Vec3 kd, scene::Vec3 ks = {0, 0, 0}, float n = 1) {
  scene::Material m;
  m.ambient = ka;
  m.diffuse = kd;
  m.specular = ks;
  m.shininess = n;
  return m;
}

// A textured unlit quad (function replace) over the whole framebuffer.
inline scene::Draw& textured_quad(scene::Scene& s, const scene::Texture& t, const scene::Sampler& sm,
                                  scene::Vec2 uv0 = {0, 0}, scene::Vec2 uv1 = {1, 1}) {
  s.textures["t"] = t;
  s.samplers["s"] = sm;
  scene::Draw& d = quad(s, scene::ShadingModel::unlit, scene::Reflection::lambert, uv0, uv1);
  d.shading.reset();
  scene::TextureBinding tb;
  tb.texture = "t";
  tb.sampler = "s";
  tb.function = scene::TextureFunction::replace;
  d.texture = tb;
  return d;
}

inline scene::Texture texel_ids(std::uint32_t w, std::uint32_t h, bool mips = false) {
  scene::Texture t;
  t.width = w;
  t.height = h;
  t.source = scene::TexelIds{};
  t.mipmaps = mips ? scene::MipmapSource::generate : scene::MipmapSource::none;
  return t;
}

inline scene::Texture data_texture(std::uint32_t w, std::uint32_t h, std::vector<scene::Vec4> texels) {
  scene::Texture t;
  t.width = w;
  t.height = h;
  t.source = scene::TexelData{std::move(texels)};
  return t;
}

inline scene::Sampler sampler(scene::AddressMode a = scene::AddressMode::clamp_to_edge,
                              scene::Filter f = scene::Filter::nearest) {
  scene::Sampler sm;
  sm.address = {a, a};
  sm.mag = sm.min = f;
  return sm;
}

// The hand-worked lighting scenes shared by shading_render_test.cpp and faults_test.cpp.

// 64x64, point light 0.25 above the quad's centre, attenuation [1, 0, 1], k_d = 1.
inline scene::Scene point_light_scene(scene::ShadingModel m) {
  scene::Scene s = make_scene(64, 64);
  scene::Light l = light(scene::LightType::point);
  l.position = {0, 0, 0.25f};
  l.attenuation = scene::Vec3{1, 0, 1};
  s.lights = {l};
  s.materials["m"] = material({0, 0, 0}, {1, 1, 1});
  quad(s, m);
  return s;
}

// 64x64, spot at (0,0,1) pointing down, cone 30 degrees, exponent 2, k_d = 1, Phong.
inline scene::Scene spot_scene() {
  scene::Scene s = make_scene(64, 64);
  scene::Light l = light(scene::LightType::spot);
  l.position = {0, 0, 1};
  l.direction = {0, 0, -1};
  l.exponent = 2;
  l.cutoff_deg = 30;
  s.lights = {l};
  s.materials["m"] = material({0, 0, 0}, {1, 1, 1});
  quad(s, scene::ShadingModel::phong);
  return s;
}

// 4x4 object draw, model = scale(2, 1, 1), normals (1,1,0), light along +x, Gouraud, k_d = 1.
inline scene::Scene scaled_normal_scene() {
  scene::Scene s = make_scene(4, 4);
  scene::Light l = light(scene::LightType::directional);
  l.direction = {-1, 0, 0};
  s.lights = {l};
  s.materials["m"] = material({0, 0, 0}, {1, 1, 1});
  scene::Draw d;
  d.space = scene::Space::object;
  scene::Mat4 model = scene::kIdentity;
  model[0][0] = 2;
  d.model = model;
  d.vertices.position = {{-0.5f, -1, 0.5f, 1}, {0.5f, -1, 0.5f, 1}, {0.5f, 1, 0.5f, 1}, {-0.5f, 1, 0.5f, 1}};
  d.vertices.normal = {{1, 1, 0}, {1, 1, 0}, {1, 1, 0}, {1, 1, 0}};
  d.indices = std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3};
  d.shading = scene::Shading{scene::ShadingModel::gouraud, scene::Reflection::lambert, "m", scene::NormalSource::given};
  s.draws.push_back(d);
  return s;
}

}  // namespace rasterproof::pipeline::test
