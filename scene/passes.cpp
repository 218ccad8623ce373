// Multi-pass scenes (passes.hpp).
#include "scene/passes.hpp"

#include <variant>

namespace rasterproof::scene {

Scene stage(const Scene& s, std::size_t i) {
  Scene out;
  out.lights = s.lights;
  out.materials = s.materials;
  out.samplers = s.samplers;
  out.base_dir = s.base_dir;
  out.textures = s.textures;
  if (i >= s.passes.size()) {
    out.name = s.name;
    out.framebuffer = s.framebuffer;
    out.viewport = s.viewport, out.scissor = s.scissor, out.camera = s.camera;
    out.draws = s.draws;
    return out;
  }
  const Pass& ps = s.passes[i];
  out.name = s.name + "/" + ps.name;
  out.framebuffer = ps.framebuffer;
  out.viewport = ps.viewport, out.scissor = ps.scissor, out.camera = ps.camera;
  out.draws = ps.draws;
  return out;
}

void resolve_pass(Scene& s, const std::string& name, const image::Framebuffer& fb) {
  for (auto& [key, t] : s.textures) {
    const auto* po = std::get_if<PassOutput>(&t.source);
    if (!po || po->pass != name) continue;
    TexelData d;
    d.texels.reserve(fb.pixels());
    for (std::uint32_t y = 0; y < fb.height; ++y)
      for (std::uint32_t x = 0; x < fb.width; ++x) d.texels.push_back(fb.color(x, y));
    t.width = fb.width, t.height = fb.height;
    t.source = std::move(d);
  }
}

}  // namespace rasterproof::scene
