// The texture envelope: every colour a conformant device may produce for a textured fragment.
//
// Implements (docs/oracles.md, docs/spec-rules.md §8):
// - per textured draw (prepare_texture): the texel image, the candidate levels (level 0 always:
//   magnification; `mip: none` only level 0, as a Vulkan sampler with maxLod 0.25; with
//   mipmaps, levels floor(min_lod) - 1 .. ceil(max_lod) + 1 clamped to the chain, a superset of
//   what nearest (either rounding of docs/spec-rules.md §8) and linear mip selection pick for any lambda
//   in [min_lod, max_lod]) and the hull of their texels, plus the border colour when an address
//   mode is clamp_to_border. Every filter is a convex combination of texels (nearest, bilinear
//   at any weight precision, the mip blend at any delta, anisotropic averages at any
//   footprint), so its result lies in that hull whatever (s, t), LOD, projector and wrap;
// - per sample, where (s, t) is bounded (filled triangles of any draw, lit or not, any projector
//   and interpolation; points; lines between their ends: SceneOracle::tex_coords):
//   sample_envelope below (candidate levels from the LOD interval, candidate texels, bilinear
//   weight boxes, exact wrap);
// - the texture function (replace, modulate, decal, add) in interval arithmetic with the
//   fragment's (lit or vertex) colour interval (apply_texture_function_iv).
// - LOD bounds (lod_interval, lod_levels) from bounds on the quad derivatives (SceneOracle::
//   tex_lod: the (s, t) boxes at the four pixels of the fragment's 2x2 quad, helpers included);
// - projectors in interval arithmetic (project_iv).
// Values are widened by kFilterSlack for the device's filter arithmetic, plus the profile's
// filter_unorm8_lsb on UNORM8 textures per sample where a lerp happens (a linear filter or a
// linear level blend; a nearest filter without one returns a texel itself), never beyond the
// hull of the texels the filter may read, widened by kFilterSlack: rounding a convex combination
// of k/255 values to the 8-bit grid stays within their hull.
//
// Does not implement: anisotropic footprints (the texture format's range, envelope.hpp), the
// LOD of lines (any lambda in [min_lod, max_lod]), line fragments beyond the ends (the draw's
// hull); alternatives (texel A or B, level l or l + 1) are hulled per channel.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "oracles/displacement.hpp"
#include "oracles/interval.hpp"
#include "oracles/midrad.hpp"
#include "scene/scene.hpp"
#include "scene/texture.hpp"

namespace rasterproof::oracles {

// Absolute slack on filtered texel values (device filter arithmetic: fixed-point weights and
// products; lavapipe filters rgba8 in 8-bit fixed point). Far below one rgba8 step (1/255).
inline constexpr double kFilterSlack = 0x1p-10;

// The hull of the values a draw's sampler can return (RGBA), or nullopt when the texture cannot
// be built (the colour stays unbounded).
std::optional<std::array<Iv, 4>> texel_hull(const scene::Scene& s, const scene::TextureBinding& b);

// The envelope of a pass's colour and depth (scene/passes.hpp), pixel by pixel (row-major, top row
// first), in texel units (rgba8: code / 255; depth (d, 0, 0, 1) with d as the depth texture holds
// it, scene::PassOutput): the texels of a texture whose source is the pass, each an interval
// (SceneOracle computes them from the pass's own envelope). `depth` is empty without a depth
// attachment.
struct PassImage {
  std::vector<std::array<Iv, 4>> color, depth;
};
using PassTexels = std::map<std::string, PassImage>;

// A textured draw's sampling, prepared once: the image, the sampler, the candidate levels and
// their texel hulls.
struct TextureDraw {
  scene::TextureImage img;  // a pass's output: the levels of the texels' midpoints (their sizes)
  // A pass's output: the texels of each level as intervals, else empty.
  std::vector<std::vector<std::array<Iv, 4>>> iv_levels;
  scene::Sampler sampler;
  int level_lo = 0, level_hi = 0;             // candidate levels besides level 0
  std::array<Iv, 4> hull;                     // every reachable value (texel_hull), widened
  std::vector<std::array<Iv, 4>> level_hull;  // per level: all its texels (+ border), unwidened
  bool border = false;                        // an address mode is clamp_to_border
};
// `passes`: the texels of pass textures (nullptr or a pass not in it: such a texture is not
// prepared).
std::optional<TextureDraw> prepare_texture(const scene::Scene& s, const scene::TextureBinding& b,
                                           const PassTexels* passes = nullptr);

// Exact wrap of an integer texel index (textures.adoc §Wrapping Operation); -1: the border.
std::int64_t wrap_index(scene::AddressMode m, std::int64_t i, std::int64_t size);

// The values the sampler may return at a sample whose (s, t) lie in the intervals given and
// whose lambda (after bias and clamp) lies in `lambda`: level 0 with the mag filter where
// lambda <= 0 is possible, the min filter where lambda > 0 is, then the candidate levels of
// lambda's interval (lod_levels; Iv::entire(): any lambda in [min_lod, max_lod]). Per level,
// the candidate texels of nearest (floor(u) over the u interval, u = s * size widened by the
// profile's texcoord_rel_error: a u on a texel boundary admits both texels), and for linear the
// candidate i0 = floor(u - 1/2) with the weight interval alpha = u - 1/2 - i0 widened by
// 2^-subtexel_bits (half of it when rounded to nearest); a bilinear value over a box of weights
// has its extremes at the box corners. Exact wrap on the integer indices (all five modes, the
// border colour). More than 4 candidate indices on an axis, or anisotropy > 1 (a footprint the
// oracle does not bound): the level's whole hull. Mip blending and anisotropic averaging are
// convex combinations: the hull over the candidate levels, or for a linear blend of one level
// pair the blend at both ends of delta's interval. Widened as above: filter_unorm8_lsb only on
// the magnification / minification part whose filter or level blend is linear.
//
// With `cands`, also the sample's discrete values where it has them: where every filter it may
// use is nearest with no level blend and no anisotropy, the device returns one texel (or the
// border colour) of one candidate level itself (textures.adoc §Texel Filtering: NEAREST selects a
// texel; §Texel Mipmap Filtering: MIPMAP_MODE_NEAREST one level), so the sample is one of the
// candidate texels, not any value of their hull. `cands` gains each (distinct) one; it is marked
// not discrete where a linear filter, a level blend, anisotropy or a level's hull may apply, or
// past TexelCandidates::kMax values.
struct TexelCandidates {
  static constexpr int kMax = 8;
  bool discrete = true;
  int n = 0;
  std::array<std::array<Iv, 4>, kMax> value;
  void add(const std::array<Iv, 4>& v);
};
std::array<Iv, 4> sample_envelope(const TextureDraw& td, Iv s, Iv t, const struct PrecisionProfile& p,
                                  Iv lambda = Iv::entire(), TexelCandidates* cands = nullptr);

// The sampler's values at one instance (s, t) (the fast pass's textured pixels, docs/oracles.md
// "Speed"), in midpoint-radius arithmetic (midrad.hpp): sample_envelope's choices at a sample
// whose lambda lies in `lambda` (tex_lod's interval), each at the exact (s, t). Magnification at
// level 0 where lambda <= 0 may hold; minification where lambda > 0 may: the min filter at level
// 0 without mipmaps, at each of lod_levels' candidate levels, or minified's blend of its level
// pair at both ends of delta's interval. Each level's filter at the exact (s, t) (nearest: texel
// floor(u); linear: the bilinear blend with exact weights, or with u - 1/2 rounded to the nearest
// 2^-subtexel_bits where the profile rounds weights so) is one of level_envelope's values: its u
// interval holds the exact s times the size, its weight boxes those weights, and a blend lies in
// the hull of the texels it reads. So each value is one sample_envelope admits; where
// `blend` (a linear filter or a level blend may apply: sample_envelope's colour is their hull,
// not discrete texels), so is every value between them, channel by channel. Returns how many (0:
// samples_at_an_instance does not hold, or a texel index is left open by the radii: u, or u - 1/2
// for linear, within them of an integer).
struct PointSamples {
  static constexpr int kMax = 6;
  int n = 0;
  bool blend = false;
  std::array<std::array<Mr, 4>, kMax> value;
};
int sample_point(const TextureDraw& td, Mr s, Mr t, Iv lambda, const struct PrecisionProfile& p, PointSamples& out);
// Whether every lambda gives the same choice: one filter for magnification and minification and
// one level (mip none, or a chain of one): sample_point then takes level 0 with that filter,
// whatever `lambda`.
bool lambda_free(const TextureDraw& td);
// Whether sample_point models the draw's sampling: no anisotropy (its footprint is not bounded),
// an image's texels (not a pass's intervals), no emulated defect.
bool samples_at_an_instance(const TextureDraw& td, const struct PrecisionProfile& p);

// Bounds on the implicit derivatives of (s, t) (the finite differences across the fragment's
// 2x2 quad, fine or coarse: any of them).
struct TexDerivatives {
  Iv dsdx, dtdx, dsdy, dtdy;
};
// lambda = clamp(lambda_base + clamp(bias, +-maxSamplerLodBias), min_lod, max_lod) over every
// derivative in `d` (textures.adoc §Scale Factor Operation, §LOD Operation): m_ux = |ds/dx| w
// etc. on the base level; rho_x = f_x(m_ux, m_vx) with max(m_ux, m_vx) <= f_x <= sqrt(2)(m_ux +
// m_vx) (the spec's bounds; exactly sqrt(m_ux^2 + m_vx^2) under profile.rho_euclidean),
// rho_max = max(rho_x, rho_y), lambda_base = log2(rho_max) within profile.lod_abs_error
// (rho_max = 0: -inf, taken as at most -100: a log2 of 0 an implementation may return finite),
// the bias clamped by any maxSamplerLodBias in the profile's range. Iv::entire() when the
// derivatives or the sampler's values are not usable (NaN, min_lod > max_lod). Anisotropy is
// not modelled here (sample_envelope gives anisotropic samplers the draw's hull).
Iv lod_interval(const TextureDraw& td, const TexDerivatives& d, const struct PrecisionProfile& p);

// Candidate mip selection for lambda in `lambda` (> 0 part; textures.adoc §Texel Mipmap
// Filtering): d' = clamp(lambda, 0, q); nearest: d = ceil(d' + 1/2) - 1 or floor(d' + 1/2)
// (both roundings admitted: a d' on x.5 gives both levels); linear: d_hi = floor(d'), d_lo =
// min(d_hi + 1, q), delta = d' - d_hi within 2^-mipmap_bits (half of it when rounded to nearest).
// Levels [lo, hi]; with linear and lo + 1 >= hi also the delta interval (else delta in [0, 1]).
struct LevelChoice {
  int lo = 0, hi = 0;
  bool blend = false;  // linear with one d_hi: delta in [dlo, dhi] between levels lo and hi
  double dlo = 0, dhi = 1;
};
LevelChoice lod_levels(const TextureDraw& td, Iv lambda, const struct PrecisionProfile& p);

// The texture input of vertex i of a textured draw, as the pipeline and the Vulkan target pass
// it (pipeline/shader.cpp shade_vertices): uv: (u, v, 0); another projector: the object-space
// normal, or the position (object draws: its x, y, z; clip draws: world_position); the
// reflection vector is a fragment's (SceneOracle::reflection_input), here 0. Every vertex has one
// when texture_inputs_complete (the reflection vector: a normal).
bool texture_inputs_complete(const scene::Draw& d);
// `moved`: a displacement map's object positions (displacement.hpp; empty: the draw's own).
void texture_input(const scene::Draw& d, std::size_t i, std::array<Iv, 3>& in, const ObjectPositions& moved = {});

// A texture coordinate box (s, t).
struct TexCoordBox {
  Iv s, t;
};
// The (s, t) a device's projector may compute from an input in `in` (object position or
// normal, or an environment map's reflection vector; pipeline/texture.hpp formulas, GLSL
// precision of the SPIR-V precision table: spirvenv.adoc §Precision and Operation of SPIR-V
// Instructions): planar exact; cylindrical and
// spherical psi = atan2(b, a) (4096 ULP) mapped to [0, 2 pi) (a box on the cut b = 0, a > 0 gives
// s in [0, 1]), theta = acos(c / |p|) inherited from atan2(sqrt(1 - x^2), x); cube: every face
// the selection may pick (ties |x| = |y| admit both faces; textures.adoc §Cube Map Face
// Selection), each its own box; sphere_map (a / m + 1/2, b / m + 1/2), m = 2 |(a, b, c + 1)|,
// unbounded where m may be 0. Returns the number of boxes (0: unbounded).
int project_iv(scene::ProjectorType type, scene::Axis axis, const std::array<Iv, 3>& in,
               const struct PrecisionProfile& p, std::array<TexCoordBox, 6>& out);

// The texture function applied to the texel hull `tex` and the fragment colour `frag` (each
// channel an interval), fixed-function formulas of pipeline/texture.hpp.
std::array<Iv, 4> apply_texture_function_iv(scene::TextureFunction f, const std::array<Iv, 4>& tex,
                                            const std::array<Iv, 4>& frag);

}  // namespace rasterproof::oracles
