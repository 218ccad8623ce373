#include "scene/scene.hpp"

namespace rasterproof::scene {

TextureBinding height_map_binding(const HeightMap& m) {
  TextureBinding b;
  b.texture = m.texture;
  b.sampler = m.sampler;
  return b;
}

TextureBinding shadow_binding(const Shadow& m) {
  TextureBinding b;
  b.texture = m.texture;
  b.sampler = m.sampler;
  b.function = TextureFunction::replace;
  return b;
}

std::size_t non_ambient_index(const Scene& s, std::uint32_t light) {
  std::size_t k = 0;
  for (std::size_t i = 0; i < light && i < s.lights.size(); ++i)
    if (s.lights[i].type != LightType::ambient) ++k;
  return k;
}

std::array<float, 2> texel_step(const Texture& t) {
  return {float(1.0 / double(t.width)), float(1.0 / double(t.height))};
}

Viewport effective_viewport(const Scene& s) {
  if (s.viewport) return *s.viewport;
  Viewport v;
  v.width = static_cast<float>(s.framebuffer.width);
  v.height = static_cast<float>(s.framebuffer.height);
  return v;
}

Scissor effective_scissor(const Scene& s) {
  if (s.scissor) return *s.scissor;
  return Scissor{0, 0, s.framebuffer.width, s.framebuffer.height};
}

bool is_triangle(Topology t) {
  return t == Topology::triangle_list || t == Topology::triangle_strip || t == Topology::triangle_fan;
}

bool is_line(Topology t) { return t == Topology::line_list || t == Topology::line_strip; }

int vertices_per_primitive(Topology t) {
  if (is_triangle(t)) return 3;
  if (is_line(t)) return 2;
  return 1;
}

std::size_t primitive_count(Topology t, std::size_t n) {
  switch (t) {
    case Topology::point_list: return n;
    case Topology::line_list: return n / 2;
    case Topology::line_strip: return n >= 2 ? n - 1 : 0;
    case Topology::triangle_list: return n / 3;
    case Topology::triangle_strip:
    case Topology::triangle_fan: return n >= 3 ? n - 2 : 0;
  }
  return 0;
}

}  // namespace rasterproof::scene
