// Scenes the benchmarks share (bench/pipeline_bench.cpp, `rasterproof bench`), built in code.
//
// - small_gouraud: 64x64 rgba8 + d24, 8 overlapping Gouraud-coloured, depth-tested triangles
//   around the centre, each about a quarter of the framebuffer;
// - fill_1080p: 1920x1080 rgba8 + d24, two full-screen triangles with per-vertex colours and
//   depth test (less);
// - lit_sphere: a unit sphere at the origin tessellated into stacks x 2 stacks quads (normals =
//   positions), seen from (0, 0, 3) through a perspective of kSphereFovyDeg, an ambient (0.1)
//   and a directional light (0.9, travelling (-0.5, -0.6, -0.6)), material "m" (diffuse
//   (0.8, 0.4, 0.2), specular 0.5, shininess 32), Phong reflection, d24, with the given shading
//   model and framebuffer size.
#pragma once

#include <cstdint>

#include "scene/scene.hpp"

namespace rasterproof::bench {

inline constexpr float kSphereFovyDeg = 40;

scene::Scene small_gouraud();
scene::Scene fill_1080p();
scene::Scene lit_sphere(scene::ShadingModel model, int stacks, std::uint32_t width, std::uint32_t height);

}  // namespace rasterproof::bench
