#include "oracles/profile.hpp"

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
  p.point_clipping = PointClipping::all_clip_planes;  // pipeline/clip.cpp discards such points
  p.border_clip_snap = false;                         // pipeline/clip.cpp: a guard band of 2^19 px at 8 bits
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
  return p;
}

bool profile_by_name(const std::string& name, int bits, PrecisionProfile& out) {
  if (name == "spec") {
    out = spec_profile(bits);
    return true;
  }
  if (name == "spec+binary32") {
    out = with_binary32(spec_profile(bits));
    return true;
  }
  if (name == "reference") {
    out = reference_profile(bits);
    return true;
  }
  return false;
}

}  // namespace rasterproof::oracles
