// Multisampled framebuffers (docs/scene-format.md "framebuffer", `samples`): every renderer and the
// oracle take a scene of `samples` > 1 as its samples, each a single-sample scene of its own.
//
// Implements: the standard sample locations (primsrast.adoc §Multisampling, "Standard sample
// locations": 1, 2, 4 and 8 samples, in the table's order, offsets from the pixel's top-left
// corner), and the decomposition every renderer shares: sample k of a scene is the scene with one
// sample whose viewport is moved by (0.5 - x_k, 0.5 - y_k) pixels (`sample_stage`), so that the
// pixel centres of the moved scene sit where sample k sits in the original: coverage, depth and
// stencil at the sample's position. The locations are multiples of 1/16 pixel, so a vertex snapped
// to 8 subpixel bits moves by exactly the offset.
//
// Does not implement: 16 or more samples, custom sample locations (VK_EXT_sample_locations),
// sample masks, alpha to coverage, sample shading.
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "scene/scene.hpp"

namespace rasterproof::scene {

// The standard locations of `samples` (1, 2, 4 or 8; else empty), (x, y) in [0, 1).
std::span<const std::array<float, 2>> standard_sample_locations(std::uint32_t samples);

// The scene of the sample at `where` (an offset from the pixel's top-left corner): `s` with one
// sample and its viewport moved by (0.5 - where.x, 0.5 - where.y); passes untouched (each pass
// has its own framebuffer).
Scene sample_stage(const Scene& s, std::array<float, 2> where);

}  // namespace rasterproof::scene
