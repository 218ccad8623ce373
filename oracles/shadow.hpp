// The shadow-map oracle: what a shadow map's compare may decide at a fragment
// (docs/scene-format.md "shadow", docs/pipeline.md "Shadow maps", docs/oracles.md).
//
// Implements: from the fragment's world position P (an interval per component), the shader's
// steps with its precision (lighting.hpp ShaderPrecision): c = M (P, 1) (each component
// M[r][0] P.x + M[r][1] P.y + M[r][2] P.z + M[r][3], a multiply and an add per term), (s, t, z)
// = c.xyz / c.w (OpFDiv), z - bias (OpFSub); the stored depth: the red channel of
// sample_envelope at (s, t), lambda 0 (a pass's depth: its texels are intervals, the pass
// oracle's depth envelope); the compare z - bias <= stored: lit (1) where it holds for every
// admissible value, in shadow (0) where it fails for every one, else either (ties and
// undecided compares MAY go both ways). Inputs not bounded (a c.w interval through 0, a texture
// not prepared): either.
//
// Does not implement: percentage-closer filtering (the compare of one filtered depth, not the
// filter of compares), a comparison sampler (VkSamplerCreateInfo::compareEnable).
#pragma once

#include <optional>

#include "oracles/lighting.hpp"
#include "oracles/texture_envelope.hpp"

namespace rasterproof::oracles {

// A shadow-mapped draw's depth texture, matrix and bias, set up once.
struct ShadowDraw {
  TextureDraw depth;
  scene::Mat4 matrix{};
  double bias = 0;
};

// The visibility of world position P: [1, 1] lit, [0, 0] in shadow, [0, 1] either.
Iv shadow_visibility_iv(const ShadowDraw& sd, const Iv3& P, const PrecisionProfile& p, const ShaderPrecision& pr);

}  // namespace rasterproof::oracles
