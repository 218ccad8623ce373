// Scene generators shared by the property suites and the fuzzing campaigns (DESIGN.md §2, STYLE:
// "write scene generators once, in fuzz/generators").
//
// Implements: RapidCheck generators of valid, small clip- and object-space scenes that stress
// the oracles where rasterizers differ: vertices on the quarter-pixel grid (samples exactly on
// edges, vertices exactly on snapping boundaries), quads split into two triangles that share an
// edge (the exactly-once rule), strips and fans, vertices behind the eye or beyond near/far
// (exact clipping), random depth formats and compare ops, depth bias, stencil ops, blending,
// alpha test, write masks, interpolation modes and provoking vertices, culling; lines and points
// sometimes. sample_scene draws one scene from a seed (campaigns: deterministic by seed).
// Every scene passes scene::validate (a test checks it).
//
// Lighting: a third of the scenes get 1-3 lights and a material; half of their draws are lit
// (flat, Gouraud or Phong; Lambert, Phong or Blinn-Phong; given or averaged normals).
// Texturing: a quarter of the scenes get 1-2 small textures and samplers; half of their draws
// are textured (uv projector mostly, else planar/cylindrical/spherical/cube from the position).
// Does not implement: multisampling (later issues extend the generators),
// shrinking-aware reduction of campaigns (fuzz/ campaign runner, later).
#pragma once

#include <cstdint>

#include <rapidcheck.h>

#include "scene/scene.hpp"

namespace rasterproof::fuzz {

struct SceneGenOptions {
  std::uint32_t max_size = 32;  // framebuffer width/height, pixels
  int max_draws = 4;
  int max_triangles = 4;        // per draw
  bool lines_and_points = true;
  bool object_space = true;
  bool lighting = true;         // lights, materials, flat/Gouraud/Phong draws (lighting oracle)
  bool texturing = true;        // textures, samplers, textured draws (texture envelope)
};

rc::Gen<scene::Scene> gen_scene(SceneGenOptions o = {});
// One scene from a seed (size: RapidCheck's size parameter, 0..100).
scene::Scene sample_scene(std::uint64_t seed, SceneGenOptions o = {}, int size = 50);

}  // namespace rasterproof::fuzz
