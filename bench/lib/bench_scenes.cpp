#include "bench/lib/bench_scenes.hpp"

#include <cmath>
#include <numbers>

namespace rasterproof::bench {

scene::Scene small_gouraud() {
  scene::Scene s;
  s.framebuffer.depth = scene::DepthFormat::d24;  // 64x64
  scene::Draw d;
  d.state.depth = scene::DepthState{};
  for (int i = 0; i < 8; ++i) {
    const float a = float(i) * 0.785398f, cx = 0.3f * std::cos(a), cy = 0.3f * std::sin(a), z = 0.1f + 0.1f * float(i);
    d.vertices.position.insert(
        d.vertices.position.end(),
        {{cx - 0.5f, cy - 0.4f, z, 1}, {cx + 0.5f, cy - 0.3f, z + 0.05f, 1}, {cx, cy + 0.6f, z - 0.05f, 1}});
    d.vertices.color.insert(d.vertices.color.end(), {{1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1}});
  }
  s.draws.push_back(d);
  return s;
}

scene::Scene fill_1080p() {
  scene::Scene s;
  s.framebuffer.width = 1920, s.framebuffer.height = 1080;
  s.framebuffer.depth = scene::DepthFormat::d24;
  scene::Draw d;
  d.state.depth = scene::DepthState{};
  d.vertices.position = {{-1, -1, 0.5f, 1}, {1, -1, 0.4f, 1}, {1, 1, 0.3f, 1},
                         {-1, -1, 0.5f, 1}, {1, 1, 0.3f, 1},  {-1, 1, 0.4f, 1}};
  d.vertices.color = {{1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1}, {1, 0, 0, 1}, {0, 0, 1, 1}, {1, 1, 0, 1}};
  s.draws.push_back(d);
  return s;
}

namespace {

void add_lights(scene::Scene& s) {
  scene::Light amb, dir;
  amb.type = scene::LightType::ambient, amb.color = {0.1f, 0.1f, 0.1f};
  dir.type = scene::LightType::directional, dir.color = {0.9f, 0.9f, 0.9f}, dir.direction = {-0.5f, -0.6f, -0.6f};
  s.lights = {amb, dir};
  scene::Material m;
  m.diffuse = {0.8f, 0.4f, 0.2f}, m.specular = {0.5f, 0.5f, 0.5f}, m.shininess = 32;
  s.materials["m"] = m;
}

scene::Draw sphere_draw(int stacks) {
  scene::Draw d;
  d.space = scene::Space::object;
  const int slices = 2 * stacks;
  for (int i = 0; i <= stacks; ++i)
    for (int j = 0; j <= slices; ++j) {
      const double th = std::numbers::pi * i / stacks, ph = 2 * std::numbers::pi * j / slices;
      const float x = float(std::sin(th) * std::cos(ph)), y = float(std::cos(th)),
                  z = float(std::sin(th) * std::sin(ph));
      d.vertices.position.push_back({x, y, z, 1});
      d.vertices.normal.push_back({x, y, z});
    }
  std::vector<std::uint32_t> idx;
  for (int i = 0; i < stacks; ++i)
    for (int j = 0; j < slices; ++j) {
      const auto a = std::uint32_t(i * (slices + 1) + j), b = a + 1, c = a + std::uint32_t(slices + 1), e = c + 1;
      idx.insert(idx.end(), {a, c, b, b, c, e});
    }
  d.indices = idx;
  d.state.depth = scene::DepthState{};
  return d;
}

}  // namespace

scene::Scene lit_sphere(scene::ShadingModel model, int stacks, std::uint32_t width, std::uint32_t height) {
  scene::Scene s;
  s.framebuffer.width = width, s.framebuffer.height = height;
  s.framebuffer.depth = scene::DepthFormat::d24;
  scene::Perspective p;
  p.fovy_deg = kSphereFovyDeg, p.aspect = float(width) / float(height), p.near = 0.5f, p.far = 10;
  s.camera = scene::Camera{scene::LookAt{}, p};  // eye (0, 0, 3) looking at the origin
  add_lights(s);
  scene::Draw d = sphere_draw(stacks);
  d.shading = scene::Shading{model, scene::Reflection::phong, "m", scene::NormalSource::given};
  s.draws.push_back(d);
  return s;
}

}  // namespace rasterproof::bench
