// Precision profile: the numbers a rasterizer reports about itself (docs/targets.md) and the
// latitude the envelope grants from them.
//
// Implements: PrecisionProfile (plain data) and its two stock values:
// - spec(bits): exactly what the Vulkan spec promises a device reporting `bits`
//   subPixelPrecisionBits (docs/spec-rules.md, each field cites its rule), plus the bounds this project
//   chose where the spec names none (attribute and depth interpolation: docs/tolerances.md);
// - reference(): the reference pipeline's own profile (pipeline/viewport.hpp, raster.hpp,
//   fragment_ops.hpp): 8 subpixel bits, round-to-nearest-even snapping, the top-left tie rule,
//   interpolation in double on the snapped vertices, exact round-to-nearest UNORM writes,
//   depthBiasExact. A device profile tightens the spec only where the device reports more.
// Every tolerance has a unit in its name or comment.
//
// Does not implement: reading a profile from a device (targets/ do that) or from a file.
#pragma once

#include <string>

namespace rasterproof::oracles {

// How window coordinates are rounded to the subpixel grid.
enum class SnapRounding : unsigned char {
  either,        // any neighbouring grid point (spec: rounding mode NOT FOUND, docs/spec-rules.md §2)
  nearest_even,  // round to nearest, ties to even (reference, lavapipe's cvtps2dq)
};
// A sample exactly on an edge.
enum class TieRule : unsigned char {
  shared_exactly_once,  // spec: MAY on an unshared edge, exactly one of two sharing polygons
  top_left,             // reference and lavapipe: the top-left rule decides
};
// Float -> UNORM conversion (colour and depth).
enum class UnormRounding : unsigned char {
  either_neighbour,  // spec: one of the two nearest integers (fundamentals.adoc, docs/spec-rules.md §7)
  nearest,           // round to nearest (reference: floor(v (2^n-1) + 1/2))
};
// pointClippingBehavior (VkPhysicalDevicePointClippingProperties; vertexpostproc.adoc §Primitive
// Clipping): whether a point whose vertex lies outside the view volume is discarded.
enum class PointClipping : unsigned char {
  all_clip_planes,        // VK_POINT_CLIPPING_BEHAVIOR_ALL_CLIP_PLANES: discarded
  user_clip_planes_only,  // VK_POINT_CLIPPING_BEHAVIOR_USER_CLIP_PLANES_ONLY: drawn where it projects
  either,                 // the spec profile: a device may report either
};
// Where attribute and depth interpolation evaluate the barycentrics.
enum class InterpolationPositions : unsigned char {
  snapped_or_unsnapped,  // any vertex position between the exact and the snapped one (lavapipe
                         // interpolates from the unsnapped float positions, docs/lavapipe-numerics.md §3)
  snapped,               // the snapped vertices (reference: E_k / D)
};

// Lines when strictLines is false (primsrast.adoc §Line Segments: "a non-strict line" under
// VK_LINE_RASTERIZATION_MODE_DEFAULT).
enum class NonStrictLines : unsigned char {
  // spec: the non-strict parallelogram, or Bresenham (§Basic Line Segment Rasterization), whose
  // §Bresenham Line Segment Rasterization lets "other line segment rasterization algorithms"
  // move every fragment by up to one unit in x or y and add or drop one: no sample is certain.
  parallelogram_or_bresenham,
  // The diamond-exit rule exactly, except at the first and last fragment of the segment
  // (reference: raster.hpp's DDA differs from diamond-exit only at an end point's diamond).
  diamond_exit,
};

// The values of a clipped polygon of more than three vertices (primsrast.adoc §Basic Polygon
// Rasterization).
enum class ClippedPolygonValues : unsigned char {
  any_convex_combination,  // spec: any convex combination of the vertices' values, per fragment
  // The tightening `triangulated` (with_triangulated): the device draws the polygon as triangles
  // of its vertices (any triangulation), each interpolated like a triangle; every vertex the clip
  // makes lies on the primitive's plane, so every triangulation gives the primitive's own values
  // (within the vertices' error and latitude: primitive_setup.cpp, DrawSetup::polygon_values).
  // The reference (pipeline/clip.cpp fans its polygon) and the Vulkan targets.
  triangulated,
};

struct PrecisionProfile {
  std::string name = "spec";
  int subpixel_bits = 8;  // subPixelPrecisionBits (limits.adoc; minimum 4, 8 under Roadmap 2026)
  SnapRounding snap = SnapRounding::either;
  TieRule ties = TieRule::shared_exactly_once;
  UnormRounding unorm = UnormRounding::either_neighbour;
  InterpolationPositions positions = InterpolationPositions::snapped_or_unsnapped;
  bool provoking_first = true;             // provokingVertexModeFirst (vertexpostproc.adoc §Flat Shading)
  bool depth_bias_exact = false;           // depthBiasExact: r = 2^-n exactly (else r <= 2 * 2^-n)
  bool depth_bias_slope_exact = false;     // m = sqrt(dzdx^2+dzdy^2) exactly (else max() allowed)
  bool depth_clamps_out_of_range = false;  // z outside [0,1] on UNORM: clamped (else undefined)
  PointClipping point_clipping = PointClipping::either;  // pointClippingBehavior
  ClippedPolygonValues clipped_polygons = ClippedPolygonValues::any_convex_combination;
  // A device may clip polygons at the view volume's own x / y planes (no guard band: lavapipe,
  // docs/lavapipe-numerics.md §1) and snap the vertices it creates on the viewport's border, which moves an
  // edge entering the viewport by up to one snapping offset less another (primitive_setup.cpp,
  // Prim::edge_slack). The reference clips at its own wide band: false.
  bool border_clip_snap = true;
  // Lines and points (primsrast.adoc §Line Segments, §Points). strictLines (limits.adoc): lines
  // are rectangles of the line width centred on the segment; else `nonstrict_lines`. The width
  // of a rectangular (or parallelogram) line and a point's size are the nearest supported ones
  // (§Line Segments: "the nearest supported width"; §Points likewise), within half the
  // granularity (lineWidthGranularity, pointSizeGranularity: at most 1, limits.adoc), in pixels.
  bool strict_lines = false;
  NonStrictLines nonstrict_lines = NonStrictLines::parallelogram_or_bresenham;
  double line_width_granularity = 1;
  double point_size_granularity = 1;
  // Relative error (unitless) of one floating-point operation of the fixed-function stages
  // (viewport transform, perspective division, clipping): fundamentals.adoc §Floating-Point
  // Computation, "accurate to about 1 part in 10^5" (the spec profile). The tightening
  // `binary32` (with_binary32): 2^-24, IEEE binary32 rounding, which the Vulkan targets assume.
  // The two bounds below derive from it (docs/tolerances.md).
  double float_op_error = 1e-5;
  // Relative error (unitless) of the viewport transform and perspective division, applied to
  // the magnitude of the terms: 8 float_op_error (three operations, rounded up).
  double window_rel_error = 8e-5;
  double window_abs_error = 0x1p-30;  // pixels
  // Relative error (unitless) of a clipped vertex's weights and position as a device computes
  // them (t = d0 / (d0 - d1), then a + t (b - a), a few operations): 32 float_op_error.
  double clip_weight_error = 32e-5;
  // A rasterizer that evaluates coverage in float on unsnapped positions (describe "coverage":
  // "float", docs/exec-protocol.md) has no subpixel grid of its own: it is judged as snapping to
  // subpixel_bits = 16 either way, its edge functions' float error taken as a vertex displacement
  // of coverage_rel_error times the window coordinates' magnitude (16 float_op_error: the
  // products and differences of E = (x2 - x1)(Y - y1) - (y2 - y1)(X - x1), each term within two
  // operations' error of the coordinates, rounded up). 0: a fixed-point rasterizer (primsrast.adoc
  // §Rasterization, subPixelPrecisionBits).
  double coverage_rel_error = 0;
  // A rasterizer that clips only primitives beyond the view volume by more than clip_epsilon w
  // (describe "clip_epsilon"; unitless, relative to w): it draws one that lies within that of the
  // volume unclipped, so pixels within clip_epsilon of the viewport's half sizes beyond its border
  // may be covered, a point whose vertex lies that near the volume may be drawn, and a vertex that
  // near the near or far plane may be left unclipped by it (vertexpostproc.adoc §Primitive
  // Clipping, which clips at the volume: 0, what the spec says).
  double clip_epsilon = 0;
  // Relative error of an object-space transform (per |M| |p| term), unitless.
  double transform_rel_error = 0x1p-20;
  // Attribute interpolation (NOT FOUND in the spec, docs/spec-rules.md §3): error budget in ULP of
  // float32 of the plane-equation terms, plus an absolute floor in attribute units.
  double attribute_ulps = 16;
  double attribute_abs_error = 0x1p-20;
  bool attribute_rounds_to_float = false;  // reference: double result rounded once to float
  // Depth interpolation (NOT FOUND in the spec): ULP of float32 of the plane-equation terms
  // (lavapipe: anchored at pixel (0,0), docs/lavapipe-numerics.md §3) plus depth_lsb_error LSB of a UNORM
  // format (dEQP's budget for unorm depth is 1 LSB).
  double depth_ulps = 4;
  double depth_lsb_error = 1;
  // Blending: extra error in LSB of the destination format before conversion ("blend precision
  // at least the destination format's", framebuffer.adoc §Blending; lavapipe's 8-bit products
  // err by <= 0.502 LSB each, docs/lavapipe-numerics.md §4).
  double blend_lsb_error = 1;
  // Float blending may flush denormal inputs and results to zero (fundamentals.adoc
  // §Floating-Point Computation asks for nothing below the normal range; interval_fragment_ops.hpp
  // blend_iv). The reference blends in double: off.
  bool blend_flushes_denormals = true;
  // Texturing (docs/spec-rules.md §8, texture_envelope.hpp): subTexelPrecisionBits of the bilinear
  // weights (spec minimum 4; the reference 8, rounded to nearest), and the relative error of the
  // texel coordinate u = s * size (a float product: 2^-23; the reference: double).
  int subtexel_bits = 4;
  bool subtexel_nearest = false;  // weights rounded to nearest (else any of the two neighbours)
  double texcoord_rel_error = 0x1p-23;
  // Level of detail (textures.adoc §Scale Factor Operation, §LOD Operation, §Texel Mipmap
  // Filtering; texture_envelope.hpp): mipmapPrecisionBits of the level-blend weight delta (spec
  // minimum 4; the reference 8, rounded to nearest), rho_x = sqrt(m_ux^2 + m_vx^2) exactly (the
  // reference; else any f_x in the spec's bounds max(m_ux, m_vx) <= f_x <= sqrt(2)(m_ux + m_vx)),
  // the absolute error of lambda_base = log2(rho) in LOD units (NOT FOUND in the spec: one step
  // of the minimum mipmapPrecisionBits grid, 2^-4; the reference: double log2), and the range
  // of maxSamplerLodBias (limits.adoc: at least 2; the reference 16) that clamps the bias.
  int mipmap_bits = 4;
  bool mipmap_nearest = false;
  bool rho_euclidean = false;
  double lod_abs_error = 0x1p-4;
  double max_lod_bias_lo = 2, max_lod_bias_hi = 1e30;
  // Filter arithmetic on UNORM8 textures, LSB of the texture format (NOT FOUND in the spec): a
  // device may round each of the up to three lerps (u, v, level) to 8 bits, 0.5 LSB each
  // (lavapipe's AoS sampler, docs/lavapipe-numerics.md §5; measured 0.4 LSB off the exact blend on
  // rgba32f targets). The reference filters in double: 0.
  double filter_unorm8_lsb = 1.5;
  // Emulations of a known defect, set only by the matchers of fuzz/known_failures.cpp on a copy
  // of a target's profile (never a target's own): a triangle's depth bias o applied as any
  // fraction of itself, hull(0, o), or any value between its vertices' clamped sums
  // (softpipe-depth-bias-vertex-clamp: softpipe interpolates the vertex sums clamped to [0, 1]),
  // and a depth-clamped
  // draw's depth left unclamped (softpipe-depth-clamp-ignored).
  bool defect_bias_any_fraction = false;
  bool defect_depth_clamp_skipped = false;
  // softpipe-depth-unorm-unclamped: a depth outside [0, 1] converted to a UNORM code without the
  // conversion's clamp, its code compared as a 32-bit integer (envelope.cpp, stored_depth): it
  // may lie beyond the format's range either way, and on D24 with stencil its write may leave
  // any stencil value. softpipe-depth-clamp-ignored's emulation sets it too.
  bool defect_depth_unorm_unclamped = false;
  // softpipe-wide-line-winding-facing: a line of width 2 or more (a line topology's, or a polygon
  // mode line's edge) takes the stencil state its quad's winding gives, from its direction alone
  // (primitive_setup.cpp, wide_line_winding_faces).
  bool defect_wide_line_winding_facing = false;
  // llvmpipe-line-t-major-axis: a line's t also along its major axis (envelope.cpp,
  // line_parameter).
  bool defect_line_t_major_axis = false;
  // softpipe-mirror-repeat-texel-centre: a linear mirrored_repeat coordinate on a texel centre in
  // an odd period reads the next texel (texture_envelope.cpp, mirror_centre_readings).
  bool defect_mirror_texel_centre = false;
};

// The spec's promises for a device with `subpixel_bits` subPixelPrecisionBits.
PrecisionProfile spec_profile(int subpixel_bits = 8);
// The tightening `binary32`: the fixed-function arithmetic rounds as IEEE binary32 (float_op_error
// 2^-24, window_rel_error 2^-21, clip_weight_error 2^-19), a profile choice beyond the spec's
// "about 1 part in 10^5"; the name gains "+binary32" (`--profile spec+binary32`).
PrecisionProfile with_binary32(PrecisionProfile p);
// The tightening `triangulated`: clipped polygons are drawn as triangles of their vertices
// (ClippedPolygonValues::triangulated); the name gains "+triangulated".
PrecisionProfile with_triangulated(PrecisionProfile p);
// The reference pipeline's profile (pipeline/, RenderOptions defaults).
PrecisionProfile reference_profile(int subpixel_bits = 8);
// By name: "reference", or "spec" followed by tightenings in any order, each "+NAME":
// "+binary32", "+triangulated" (e.g. "spec+binary32+triangulated"); false when unknown.
bool profile_by_name(const std::string& name, int subpixel_bits, PrecisionProfile& out);

}  // namespace rasterproof::oracles
