#include "pipeline/viewport.hpp"

#include <algorithm>
#include <cmath>

namespace rasterproof::pipeline {

namespace {
constexpr double kMaxDepthNdc = 0x1p64;
}

ViewportTransform make_viewport_transform(const scene::Viewport& vp, int bits, SnapRule snap) {
  ViewportTransform t;
  t.scale_x = double(vp.width) / 2;
  t.scale_y = double(vp.height) / 2;
  t.scale_z = double(vp.max_depth) - double(vp.min_depth);
  t.offset_x = double(vp.x) + double(vp.width) / 2;
  t.offset_y = double(vp.y) + double(vp.height) / 2;
  t.offset_z = vp.min_depth;
  t.subpixel_bits = bits;
  t.snap = snap;
  return t;
}

double guard_band(double extent, int bits) {
  const double half_range = std::ldexp(double(kMaxSnappedMagnitude), -bits) / 4;  // pixels
  const double half_extent = std::abs(extent) / 2;
  if (!(half_extent > 0)) return 1;
  const double g = half_range / half_extent;
  return g > 1 ? g : 1;
}

bool snap(double window, int bits, SnapRule rule, std::int64_t& out) {
  const double scaled = std::ldexp(window, bits);
  if (!(std::abs(scaled) < double(kMaxSnappedMagnitude))) return false;  // also NaN
  out = static_cast<std::int64_t>(rule == SnapRule::truncate ? std::trunc(scaled) : std::nearbyint(scaled));
  return true;
}

bool to_screen(const ClippedVertex& v, const ViewportTransform& t, ScreenVertex& out) {
  const double w = v.position[3];
  out.inv_w = 1.0 / w;
  out.xf = t.scale_x * (v.position[0] / w) + t.offset_x;
  out.yf = t.scale_y * (v.position[1] / w) + t.offset_y;
  // With depth clipping off z/w is unbounded: keep it finite (the fragment stage clamps it).
  const double zd = std::clamp(v.position[2] / w, -kMaxDepthNdc, kMaxDepthNdc);
  out.z = t.scale_z * zd + t.offset_z;
  return snap(out.xf, t.subpixel_bits, t.snap, out.x) && snap(out.yf, t.subpixel_bits, t.snap, out.y) &&
         std::isfinite(out.inv_w);
}

}  // namespace rasterproof::pipeline
