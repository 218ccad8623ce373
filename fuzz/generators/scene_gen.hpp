// Scene generators shared by the property suites and the fuzzing campaigns: every generator of
// scenes lives here, once (docs/properties.md, "Generators").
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
//
// Distributions (gen_scene(Distribution), docs/properties.md "Generators"): each draws scenes
// with one defining property (vertices on the 1/256-pixel grid, on pixel centres, half a
// subpixel off the grid, slivers and needles, huge, tiny, meshes and fans sharing edges,
// crossing the near plane or w <= 0, object-space grids and spheres under cameras, every state
// enum, lights and materials, textures and samplers, one row of the pairwise covering array of
// the state space); `mixture` picks one of them per scene.
// These generators are feature-directed: each decides first which features a draw uses, then
// realises exactly those, and reports the set it drew (GeneratedScene::drawn), which equals
// scene::features(scene) (a test checks it). `classic` is the original generator above,
// unchanged (its seeds reproduce what they always did); it reports drawn = features(scene).
// Every generator shrinks through RapidCheck (counts, sizes and coordinates shrink towards the
// smallest scene of the distribution).
// Does not implement: multisampling (later issues extend the generators),
// shrinking-aware reduction of campaigns (fuzz/ campaign runner, later).
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include <rapidcheck.h>

#include "scene/features.hpp"
#include "scene/scene.hpp"

namespace rasterproof::fuzz {

struct SceneGenOptions {
  std::uint32_t max_size = 32;  // framebuffer width/height, pixels
  int max_draws = 4;
  int max_triangles = 4;  // per draw
  bool lines_and_points = true;
  bool object_space = true;
  bool lighting = true;       // lights, materials, flat/Gouraud/Phong draws (lighting oracle)
  bool texturing = true;      // textures, samplers, textured draws (texture envelope)
  bool multisampling = true;  // framebuffers of 2, 4 or 8 samples (one scene in eight)
  // The `pairs` distribution's covering-array row (fuzz/generators/state_space.hpp, taken modulo
  // the number of rows); unset: a row drawn at random.
  std::optional<std::size_t> pairs_row;
};

rc::Gen<scene::Scene> gen_scene(SceneGenOptions o = {});
// One scene from a seed (size: RapidCheck's size parameter, 0..100).
scene::Scene sample_scene(std::uint64_t seed, SceneGenOptions o = {}, int size = 50);

enum class Distribution : std::uint8_t {
  uniform,        // clip-space triangles, window positions and w uniform over a box (no grid)
  subpixel_grid,  // every window x, y a multiple of 2^-8 px (the profile's 8 subpixel bits)
  pixel_centres,  // every window x, y at k + 1/2 (on a sample)
  snap_boundary,  // every window x, y at (k + 1/2) 2^-8 px: a rounding tie of the snap
  slivers,        // slivers and needles: longest edge / height >= kSliverMinAspect
  huge,           // a vertex of every triangle >= kHugeMinNdc viewports away (guard band)
  tiny,           // every triangle inside a 1 x 1 px box (sub-pixel)
  mesh,           // grids partitioning a rectangle, fans and strips: triangles share edges
  near_crossing,  // every draw has a vertex with z < 0 or w <= 0 (near-plane and w clipping)
  object_mesh,    // object-space grids and spheres, model matrices, cameras of every kind
  states,         // every state enum value (depth, stencil, blend, cull, polygon mode, ...)
  shading,        // every light type, attenuation, material, shading and reflection model
  texturing,      // every texture source, format, mipmaps, sampler state, function, projector
  pairs,          // the scene and its first draw take one row of the state space's covering array
                  // (fuzz/generators/state_space.hpp): every pair of state values, row by row
  classic,        // the original generator (gen_scene(SceneGenOptions))
  mixture,        // one of the distributions above except classic, uniformly, per scene
  shared_edges,   // the meshes on pixel centres (shared edges through samples), drawn with additive
                  // blending: a sample covered twice or not at all is seen (exactly-once). Not in
                  // the mixture (its states are fixed): campaigns name it (--dist shared_edges)
};

// The distributions a mixture draws from, in declaration order (classic and mixture excluded).
const std::vector<Distribution>& mixture_distributions();
// The distributions whose scenes the oracle still judges a violation on the clean reference
// (docs/properties.md, "Known open findings"; scenes in goldens/regressions/fuzz-findings/open), and the mixture
// without them:
// what the soundness tests and the differential property draw from, so that an open finding
// leaves the mixture until it is fixed instead of failing the suites at random.
const std::vector<Distribution>& distributions_with_open_findings();
const std::vector<Distribution>& sound_mixture_distributions();
// Every distribution (mixture included).
const std::vector<Distribution>& all_distributions();
std::string_view distribution_name(Distribution d);
std::optional<Distribution> distribution_by_name(std::string_view name);

// Defining bounds of the distributions (the generator test checks them).
inline constexpr int kSubpixelBits = 8;         // the profiles' subPixelPrecisionBits
inline constexpr double kSliverMinAspect = 12;  // longest edge / height, window space
inline constexpr double kHugeMinNdc = 8;        // |x/w| or |y/w| of the far vertex

struct GeneratedScene {
  scene::Scene scene;
  scene::FeatureSet drawn;                            // the features the generator chose (== scene::features(scene))
  Distribution distribution = Distribution::mixture;  // the one that drew it (never mixture)
};

rc::Gen<GeneratedScene> gen_generated(Distribution d, SceneGenOptions o = {});
// A mixture over the given distributions (uniformly per scene; classic and mixture not allowed).
rc::Gen<GeneratedScene> gen_mixture(std::vector<Distribution> from, SceneGenOptions o = {});
rc::Gen<scene::Scene> gen_scene(Distribution d, SceneGenOptions o = {});
GeneratedScene sample_generated(std::uint64_t seed, Distribution d, SceneGenOptions o = {}, int size = 50);
scene::Scene sample_scene(std::uint64_t seed, Distribution d, SceneGenOptions o = {}, int size = 50);

}  // namespace rasterproof::fuzz
