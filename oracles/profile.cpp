#include "oracles/profile.hpp"

#include <algorithm>

namespace rasterproof::oracles {

PrecisionProfile spec_profile(int bits) {
  PrecisionProfile p;
  p.name = "spec";
  p.subpixel_bits = bits;
  return p;
}

PrecisionProfile with_binary32(PrecisionProfile p) {
  p.float_op_error = 0x1p-24;
  p.window_rel_error = 0x1p-21;
  p.clip_weight_error = 0x1p-19;
  p.name += "+binary32";
  return p;
}

PrecisionProfile with_triangulated(PrecisionProfile p) {
  p.clipped_polygons = ClippedPolygonValues::triangulated;
  p.name += "+triangulated";
  return p;
}

PrecisionProfile reference_profile(int bits) {
  PrecisionProfile p;
  p.name = "reference";
  p.subpixel_bits = bits;
  p.snap = SnapRounding::nearest_even;
  p.ties = TieRule::top_left;
  p.unorm = UnormRounding::nearest;
  p.positions = InterpolationPositions::snapped;
  p.depth_bias_exact = true;
  p.depth_bias_slope_exact = true;
  p.depth_clamps_out_of_range = true;
  p.point_clipping = PointClipping::all_clip_planes;        // pipeline/clip.cpp discards such points
  p.clipped_polygons = ClippedPolygonValues::triangulated;  // pipeline/clip.cpp: a fan of the polygon
  p.border_clip_snap = false;                               // pipeline/clip.cpp: a guard band of 2^19 px at 8 bits
  // raster.hpp: Bresenham lines by a DDA that is diamond-exit except at the end fragments;
  // points of exactly the scene's size (half of it rounded to the subpixel grid).
  p.strict_lines = false;
  p.nonstrict_lines = NonStrictLines::diamond_exit;
  p.line_width_granularity = 0;
  p.point_size_granularity = 0;
  // The reference computes in double (53-bit) and rounds to float where it stores: a few ULP
  // of double on the terms.
  // The oracle evaluates the reference's own expressions (x / w * scale + offset) in outward-
  // rounded intervals, which enclose both the exact value and the reference's double result:
  // no further error.
  p.float_op_error = 0x1p-53;
  p.window_rel_error = 0;
  p.window_abs_error = 0;
  p.clip_weight_error = 0x1p-45;    // the reference clips in double
  p.transform_rel_error = 0x1p-48;  // plus the final rounding of clip positions to float
  p.attribute_ulps = 0x1p-24;       // i.e. 2^-48 relative: double arithmetic
  p.attribute_abs_error = 0x1p-60;
  p.attribute_rounds_to_float = true;
  p.subtexel_bits = 8;  // pipeline::kSubTexelBits
  p.subtexel_nearest = true;
  p.texcoord_rel_error = 0x1p-52;
  p.mipmap_bits = 8;  // pipeline::kMipmapBits
  p.mipmap_nearest = true;
  p.rho_euclidean = true;
  p.lod_abs_error = 0x1p-40;                   // std::log2 in double
  p.max_lod_bias_lo = p.max_lod_bias_hi = 16;  // pipeline::kMaxSamplerLodBias
  p.filter_unorm8_lsb = 0;
  p.depth_ulps = 0x1p-24;
  p.depth_lsb_error = 0;
  p.blend_lsb_error = 0x1p-30;
  p.blend_flushes_denormals = false;
  return p;
}

bool profile_by_name(const std::string& name, int bits, PrecisionProfile& out) {
  if (name == "reference") {
    out = reference_profile(bits);
    return true;
  }
  if (name.rfind("spec", 0) != 0) return false;
  PrecisionProfile p = spec_profile(bits);
  bool binary32 = false, triangulated = false;
  for (std::size_t at = 4; at < name.size();) {
    if (name[at] != '+') return false;
    const std::size_t end = std::min(name.find('+', at + 1), name.size());
    const std::string t = name.substr(at + 1, end - at - 1);
    bool& seen = t == "binary32" ? binary32 : triangulated;
    if ((t != "binary32" && t != "triangulated") || seen) return false;
    seen = true;
    at = end;
  }
  if (binary32) p = with_binary32(p);
  if (triangulated) p = with_triangulated(p);
  out = p;
  return true;
}

}  // namespace rasterproof::oracles
