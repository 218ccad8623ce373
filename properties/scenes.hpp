// Small scene builders (the shared scene/test_scenes.hpp under the suites' names) and
// RapidCheck generators for the property suites, in pixel units.
#pragma once

#include <cstdint>
#include <vector>

#include <rapidcheck.h>

#include "scene/scene.hpp"

namespace rasterproof::properties {

// A W x H rgba8 scene cleared to opaque black.
scene::Scene blank(std::uint32_t w, std::uint32_t h, scene::DepthFormat depth = scene::DepthFormat::none,
                   bool stencil = false);
// Clip-space position (w = 1 unless given) of window position (x, y) pixels in a full viewport.
scene::Vec4 clip_at(const scene::Scene& s, double x, double y, double z = 0.5, double w = 1);
// A triangle list draw of the given window-space triangles, one colour.
scene::Draw& add_triangles(scene::Scene& s, const std::vector<std::array<double, 2>>& pts, scene::Vec4 color,
                           double z = 0.5);
// An axis-aligned rectangle [x0,x1] x [y0,y1] (pixels) as two triangles.
scene::Draw& add_rect(scene::Scene& s, double x0, double y0, double x1, double y1, scene::Vec4 color, double z = 0.5);
// Additive blending (one, one, add) for colour and alpha.
void additive(scene::Draw& d);

// A coordinate on the quarter-pixel grid in [lo, hi] pixels (samples land exactly on edges).
rc::Gen<double> quarter_pixel(int lo, int hi);
// A coordinate on the 1/256-pixel grid in [lo, hi].
rc::Gen<double> fine_pixel(int lo, int hi);
// A non-degenerate window-space triangle (twice-area at least `min_area2` px^2) on the grid.
rc::Gen<std::vector<std::array<double, 2>>> triangle_in(int w, int h, double min_area2 = 4);

// Signed twice-area of a window-space triangle (Vulkan's a, times -2: positive = clockwise on
// screen with y down... see docs/spec-rules.md §2; we return x0(y1-y2)+x1(y2-y0)+x2(y0-y1)).
double twice_area(const std::vector<std::array<double, 2>>& t);

}  // namespace rasterproof::properties
