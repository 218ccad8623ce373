// Phong-lit fragments in lanes: the fragment function of shader.hpp for Phong-lit, untextured
// draws, several fragments at a time.
//
// Implements, for each fragment of a batch, phong_fragment_color (shader.hpp) lane by lane: the
// renormalised normal, the viewer, every light (directional, point, spot; attenuation; the spot
// cone's power by std::pow per lane), the Phong or Blinn-Phong specular power bracketed as
// specular_power_bounds does (binary powering, the same products) or std::pow per lane where
// that gives no bracket, the colour at both ends and the clamp (shade.cpp lit_bounds); then, per
// fragment, shade_float's decision: the float where both ends give the same non-zero float, else
// phong_fragment_color itself. A lane kernel (lanes.hpp): two fragments an SSE2 instruction,
// four with AVX2; `LaneKernels` tests compare both forms with the scalar code bit for bit.
//
// Does not implement: textured draws, flat and Gouraud lighting (the scalar fragment functions).
#pragma once

#include "pipeline/lanes.hpp"
#include "pipeline/shader.hpp"

namespace rasterproof::pipeline {

// The lane form of the Phong fragment function, or nullptr (Kernels::off, or no SSE2).
FragmentShaderFn select_phong_kernel(Kernels kernels);

}  // namespace rasterproof::pipeline
