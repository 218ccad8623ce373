// The bump-map oracle: what a bump map may make of a fragment's normal (docs/scene-format.md
// "bump", docs/pipeline.md "Bump maps", docs/oracles.md, docs/tolerances.md).
//
// Implements:
// - per vertex, the world tangent a device's vertex shader passes on: normalize(model's 3x3 * T)
//   for object draws, normalize(T) for clip draws, computed in double, widened by the profile's
//   transform error (the normal's budget, lighting.hpp vertex_inputs) and rounded to float either
//   way (tangent_inputs);
// - per fragment, the four heights of the central differences: the red channel of
//   sample_envelope at lambda = 0 (the base level, the magnification filter; textures.adoc
//   §Texel Filtering, §LOD Operation) at (s +- step, t) and (s, t +- step), each coordinate one
//   shader addition of the float texel step (scene::texel_step) (bump_heights). The tilted normal
//   from them is lighting.hpp's bump_normal_iv.
//
// Does not implement: a bump sampler that could reach another level (validation admits mip
// none, lod_bias 0, min_lod 0, anisotropy 1 only).
#pragma once

#include <array>
#include <vector>

#include "oracles/lighting.hpp"
#include "oracles/texture_envelope.hpp"

namespace rasterproof::oracles {

// The world tangent of every vertex of a bump-mapped draw (empty without vertices/tangent).
std::vector<Iv3> tangent_inputs(const scene::Draw& d, const PrecisionProfile& p);

// The heights at s + step, s - step, t + step, t - step (lighting.hpp bump_normal_iv's h).
std::array<Iv, 4> bump_heights(const TextureDraw& td, Iv s, Iv t, const std::array<float, 2>& step,
                               const PrecisionProfile& p, const ShaderPrecision& pr);

}  // namespace rasterproof::oracles
