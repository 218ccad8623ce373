// Displacement maps: the vertex stage's first step for a draw with `displacement`
// (docs/scene-format.md, "displacement"; docs/pipeline.md).
//
// Implements: each vertex of an object draw moves along its unit object-space normal by scale * h,
// h the red channel of the displacement texture sampled at the vertex's uv at level of detail 0
// (the sampler's magnification filter on the base level, its address modes and border:
// textures.adoc §Texel Filtering, lambda <= 0 selects the magnification filter):
// (x, y, z) += w * scale * h * normalize(n), w unchanged, so the point (x, y, z) / w moves by
// scale * h * normalize(n). A zero normal does not move the vertex. Everything after the vertex
// stage (the clip position, the world position lighting and projectors read) sees the moved
// position; the normal is not recomputed. Computed in double, each coordinate rounded to float
// once. Fault displacement-inward: the vertex moves against its normal.
//
// Does not implement: tessellation (a displaced surface is as fine as its vertices), normals
// from the displaced surface.
#pragma once

#include "pipeline/faults.hpp"
#include "scene/scene.hpp"

namespace rasterproof::pipeline {

// The draw with its positions displaced (a copy of `d`; `d` itself when it has no displacement).
scene::Draw displaced_draw(const scene::Scene& s, const scene::Draw& d, const FaultSet& faults);

}  // namespace rasterproof::pipeline
