// The texture envelope: every colour a conformant device may produce for a textured fragment.
//
// Implements (DESIGN.md §5, SPEC-NOTES §8):
// - per textured draw (prepare_texture): the texel image, the candidate levels (level 0 always:
//   magnification; `mip: none` only level 0, as a Vulkan sampler with maxLod 0.25; with
//   mipmaps, levels floor(min_lod) - 1 .. ceil(max_lod) + 1 clamped to the chain, a superset of
//   what nearest (either rounding of SPEC-NOTES §8) and linear mip selection pick for any lambda
//   in [min_lod, max_lod]) and the hull of their texels, plus the border colour when an address
//   mode is clamp_to_border. Every filter is a convex combination of texels (nearest, bilinear
//   at any weight precision, the mip blend at any delta, anisotropic averages at any
//   footprint), so its result lies in that hull whatever (s, t), LOD, projector and wrap;
// - per sample, where (s, t) is bounded (unlit triangles, uv projector, SceneOracle::
//   tex_coords): sample_envelope below (candidate texels, bilinear weight boxes, exact wrap);
// - the texture function (replace, modulate, decal, add) in interval arithmetic with the
//   fragment's (lit or vertex) colour interval (apply_texture_function_iv).
// Values are widened by kFilterSlack for the device's filter arithmetic.
//
// Does not implement (yet): LOD bounds from quad derivatives (every candidate level is
// admitted: lod-bias-ignored and mip-floor are not caught), per-sample (s, t) for lit draws,
// lines, points, flat interpolation and non-uv projectors (the draw's hull: cube-face-swap is
// not caught), anisotropic footprints (the draw's hull).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "oracles/interval.hpp"
#include "scene/scene.hpp"
#include "scene/texture.hpp"

namespace rasterproof::oracles {

// Absolute slack on filtered texel values (device filter arithmetic: fixed-point weights and
// products; lavapipe filters rgba8 in 8-bit fixed point). Far below one rgba8 step (1/255).
inline constexpr double kFilterSlack = 0x1p-10;

// The hull of the values a draw's sampler can return (RGBA), or nullopt when the texture cannot
// be built (the colour stays unbounded).
std::optional<std::array<Iv, 4>> texel_hull(const scene::Scene& s, const scene::TextureBinding& b);

// A textured draw's sampling, prepared once: the image, the sampler, the candidate levels and
// their texel hulls.
struct TextureDraw {
  scene::TextureImage img;
  scene::Sampler sampler;
  int level_lo = 0, level_hi = 0;         // candidate levels besides level 0
  std::array<Iv, 4> hull;                 // every reachable value (texel_hull), widened
  std::vector<std::array<Iv, 4>> level_hull;  // per level: all its texels (+ border), unwidened
  bool border = false;                    // an address mode is clamp_to_border
};
std::optional<TextureDraw> prepare_texture(const scene::Scene& s, const scene::TextureBinding& b);

// Exact wrap of an integer texel index (textures.adoc §Wrapping Operation); -1: the border.
std::int64_t wrap_index(scene::AddressMode m, std::int64_t i, std::int64_t size);

// The values the sampler may return at a sample whose (s, t) lie in the intervals given, for
// any derivatives (every candidate level, magnification and minification filter): per level,
// the candidate texels of nearest (floor(u) over the u interval, u = s * size widened by the
// profile's texcoord_rel_error: a u on a texel boundary admits both texels), and for linear the
// candidate i0 = floor(u - 1/2) with the weight interval alpha = u - 1/2 - i0 widened by
// 2^-subtexel_bits (half of it when rounded to nearest); a bilinear value over a box of weights
// has its extremes at the box corners. Exact wrap on the integer indices (all five modes, the
// border colour). More than 4 candidate indices on an axis, or anisotropy > 1 (a footprint the
// oracle does not bound): the level's whole hull. Mip blending and anisotropic averaging are
// convex combinations: the hull over the candidate levels. Widened by kFilterSlack.
std::array<Iv, 4> sample_envelope(const TextureDraw& td, Iv s, Iv t, const struct PrecisionProfile& p);

// The texture function applied to the texel hull `tex` and the fragment colour `frag` (each
// channel an interval), fixed-function formulas of pipeline/texture.hpp.
std::array<Iv, 4> apply_texture_function_iv(scene::TextureFunction f, const std::array<Iv, 4>& tex,
                                            const std::array<Iv, 4>& frag);

}  // namespace rasterproof::oracles
