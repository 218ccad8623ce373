// Viewport transform and snapping to the subpixel grid.
//
// Implements: perspective division (x_d, y_d, z_d) = (x_c, y_c, z_c) / w_c and the viewport
// transform of vertexpostproc.adoc §Controlling the Viewport:
//   x_f = (width/2) x_d + (x + width/2),  y_f = (height/2) y_d + (y + height/2)  (height may be
//   negative: y flips), z_f = (max_depth - min_depth) z_d + min_depth,
// all in double, and the snap of x_f, y_f to a grid of 2^-bits pixel (subPixelPrecisionBits,
// default 8, allowed 1..kMaxSubpixelBits).
// Fixed-point format: a snapped coordinate X is an int64 holding x_f * 2^bits, i.e. `bits`
// fractional bits (Q(63-bits).bits); the pixel centre of pixel i is (i << bits) + (1 << (bits-1)).
// Rounding rule: round to nearest, ties to even (std::nearbyint under the default rounding
// mode). It is what lavapipe's cvtps2dq does (docs/lavapipe-numerics.md §2); the spec leaves the mode
// open (docs/spec-rules.md §2), so the oracles admit either neighbour. SnapRule::truncate (fault
// snap-truncate) truncates towards zero instead, as an `(int64_t)` cast would.
// Range: |X| must stay below kMaxSnappedMagnitude = 2^29 so that edge functions (products of
// two coordinate differences, each < 2^30) fit int64 with room to spare; the clip stage's guard
// band keeps every clipped vertex inside, and a vertex outside anyway (a viewport placed far
// outside the framebuffer, NaN from 0/0) makes to_screen fail, and the render then discards its
// primitive whole.
// z_f is kept unsnapped in double; 1/w_c is kept for perspective-correct interpolation.
//
// Does not implement: viewportSubPixelBits (viewport bounds are taken as given floats),
// negativeOneToOne depth, multiple viewports, line-specific subpixel bits (lines use the same
// grid as triangles).
#pragma once

#include <cstdint>

#include "pipeline/clip.hpp"
#include "scene/scene.hpp"

namespace rasterproof::pipeline {

inline constexpr int kDefaultSubpixelBits = 8;
inline constexpr int kMaxSubpixelBits = 12;
inline constexpr std::int64_t kMaxSnappedMagnitude = std::int64_t(1) << 29;

enum class SnapRule : std::uint8_t { nearest_even, truncate };

struct ViewportTransform {
  double scale_x = 1, scale_y = 1, scale_z = 1;  // width/2, height/2, max-min
  double offset_x = 0, offset_y = 0, offset_z = 0;
  int subpixel_bits = kDefaultSubpixelBits;
  SnapRule snap = SnapRule::nearest_even;
};

ViewportTransform make_viewport_transform(const scene::Viewport& vp, int subpixel_bits, SnapRule snap);

// Largest guard band factor g (clip.hpp) that keeps every window coordinate within half of
// the snapped range for this viewport (at least 1: the band always contains the viewport).
double guard_band(double viewport_extent, int subpixel_bits);

struct ScreenVertex {
  std::int64_t x = 0, y = 0;  // snapped window coordinates, `subpixel_bits` fractional bits
  double xf = 0, yf = 0;      // the unsnapped window coordinates (pixels)
  double z = 0;               // z_f, unsnapped
  double inv_w = 1;           // 1 / w_c
};

// Snaps one window coordinate (pixels) to the grid; false when out of range or not finite.
bool snap(double window, int subpixel_bits, SnapRule rule, std::int64_t& out);
// Divides, transforms and snaps; false when the vertex is out of the snapped range.
bool to_screen(const ClippedVertex& v, const ViewportTransform& t, ScreenVertex& out);

}  // namespace rasterproof::pipeline
