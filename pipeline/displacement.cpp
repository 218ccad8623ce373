// Displacement maps in the vertex stage (displacement.hpp).
#include "pipeline/displacement.hpp"

#include <cmath>
#include <filesystem>

#include "pipeline/shader.hpp"
#include "pipeline/texture.hpp"
#include "scene/texture.hpp"

namespace rasterproof::pipeline {

scene::Draw displaced_draw(const scene::Scene& s, const scene::Draw& d, const FaultSet& faults) {
  if (!d.displacement) return d;
  const scene::Displacement& m = *d.displacement;
  const scene::TextureImage img = scene::build_texture(s.textures.at(m.texture), std::filesystem::path(s.base_dir));
  const SamplerState st = make_sampler_state(s.samplers.at(m.sampler), sampler_faults(faults));
  const double sign = faults.has(Fault::displacement_inward) ? -1.0 : 1.0;
  scene::Draw out = d;
  for (std::size_t i = 0; i < out.vertices.position.size(); ++i) {
    scene::Vec4& p = out.vertices.position[i];
    const scene::Vec3& n = d.vertices.normal[i];
    const scene::Vec2& uv = d.vertices.uv[i];
    const double len = std::sqrt(double(n[0]) * n[0] + double(n[1]) * n[1] + double(n[2]) * n[2]);
    if (!(len > 0)) continue;
    // Step 1: the height at the vertex's uv, level 0, the magnification filter.
    const double h = sample_level(img, 0, st.mag, st, uv[0], uv[1])[0];
    // Step 2: along the unit normal, in the point's own homogeneous scale.
    const double k = sign * double(p[3]) * double(m.scale) * h / len;
    for (int c = 0; c < 3; ++c) p[c] = float(double(p[c]) + k * double(n[c]));
  }
  return out;
}

}  // namespace rasterproof::pipeline
