// The displacement oracle: where a displacement map may put each vertex of a draw
// (docs/scene-format.md "displacement", docs/oracles.md, docs/tolerances.md).
//
// Implements: per vertex, the object-space position P' = P + w * scale * h * normalize(n) as an
// interval box, for every evaluation a device may make of the vertex shader's
// `textureLod(disp, uv, 0.0).r` and its arithmetic: h from sample_envelope at the vertex's uv
// with lambda = 0 (the base level, the magnification filter; textures.adoc §Texel Filtering,
// §LOD Operation), normalize with the shader's precision (normalize_iv), each multiply and add
// correctly rounded with either neighbour (the profile's ShaderPrecision), then the box rounded
// to float (either neighbour). A zero normal leaves the vertex where it is. The boxes replace the
// draw's positions in every later step: the clip position (vertex_setup.cpp clip_positions), the
// world position lighting reads (vertex_inputs) and the position projector's input
// (texture_input).
//
// Does not implement: a displacement sampler that could reach another level (validation admits
// mip none, lod_bias 0, min_lod 0, anisotropy 1 only).
#pragma once

#include <array>
#include <vector>

#include "oracles/interval.hpp"
#include "oracles/profile.hpp"
#include "scene/scene.hpp"

namespace rasterproof::oracles {

// Object-space (x, y, z, w) boxes, one per vertex; empty for a draw without a displacement map.
using ObjectPositions = std::vector<std::array<Iv, 4>>;

ObjectPositions displaced_positions(const scene::Scene& s, const scene::Draw& d, const PrecisionProfile& p);

// The hull of a box's coordinates' rounding to float, either neighbour (a device's vertex
// shader stores the moved position in fp32 registers).
Iv float_either(Iv v);

}  // namespace rasterproof::oracles
