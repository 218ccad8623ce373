// Fault catalogue: named, realistic rasterizer bugs that can be switched on at run time in the
// reference pipeline, so that a judge can be shown to catch them ("kill rate").
//
// Implements: the closed list of faults (RP_FAULTS below: name, description), lookup by name, a
// FaultSet, and the catalogue `rasterproof faults` prints. Each fault is a wrong turn in the real
// code path, taken when the render resolves a draw's state (render.cpp, resolve_draw): it swaps a
// rounding constant, a fill rule, a compare op, a mapping of ops or factors, or skips a clip
// plane, so a faulty render costs what a correct one costs and no pixel checks a fault flag.
// Extending: add one X(...) line (later issues add shading and texturing faults) and handle it
// where the draw is resolved; the tests require each fault to change some test's outcome.
//
// Does not implement: random or probabilistic faults, faults in the oracles or targets.
#pragma once

#include <bitset>
#include <optional>
#include <string_view>
#include <vector>

namespace rasterproof::pipeline {

#define RP_FAULTS(X)                                                                                                  \
  X(fill_bottom_right, "fill-bottom-right",                                                                           \
    "tie rule mirrored: samples on bottom and right edges are covered, top and left are not")                         \
  X(ties_both, "ties-both", "no tie rule: a sample on an edge is covered by both triangles")                          \
  X(subpixel_4, "subpixel-4", "vertices snapped to 4 subpixel bits instead of 8")                                     \
  X(snap_truncate, "snap-truncate", "snapping truncates towards zero instead of rounding")                            \
  X(no_perspective, "no-perspective", "attributes interpolated affinely in screen space")                             \
  X(provoking_last, "provoking-last", "flat attributes taken from the last vertex, not the first")                    \
  X(depth_lequal_as_less, "depth-lequal-as-less", "depth compare less_or_equal treated as less")                      \
  X(d24_truncate, "d24-truncate", "D24 depth quantised by truncation instead of rounding")                            \
  X(depth_bias_sign, "depth-bias-sign", "depth bias subtracted instead of added")                                     \
  X(stencil_wrap_as_clamp, "stencil-wrap-as-clamp",                                                                   \
    "stencil increment/decrement_and_wrap saturate instead of wrapping")                                              \
  X(cull_flipped, "cull-flipped", "culling uses the opposite facing (front culls back faces)")                        \
  X(no_near_clip, "no-near-clip", "no clipping against the near plane z = 0")                                         \
  X(blend_factors_swapped, "blend-factors-swapped", "source and destination blend factors swapped")                   \
  X(unorm_truncate, "unorm-truncate", "colour float -> UNORM8 conversion truncates instead of rounding")              \
  X(alpha_test_strict, "alpha-test-strict", "alpha test greater_or_equal/less_or_equal behave as greater/less")       \
  X(phong_as_gouraud, "phong-as-gouraud", "Phong shading lit per vertex and interpolated (Gouraud)")                  \
  X(blinn_unnormalized_h, "blinn-unnormalized-h", "Blinn-Phong half vector L+V not normalised")                       \
  X(specular_no_ndotl_guard, "specular-no-ndotl-guard",                                                               \
    "specular term also where N.L <= 0 (light behind the surface)")                                                   \
  X(attenuation_ignored, "attenuation-ignored", "point and spot light attenuation ignored")                           \
  X(spot_exponent_ignored, "spot-exponent-ignored", "spot light exponent ignored (factor 1 inside the cone)")         \
  X(normal_matrix_is_model, "normal-matrix-is-model",                                                                 \
    "normals transformed by the model's 3x3 instead of its inverse transpose")                                        \
  X(mirror_off_by_one, "mirror-off-by-one", "mirror(n) = -n instead of -(1+n) for negative n")                        \
  X(clamp_edge_as_border, "clamp-edge-as-border", "clamp_to_edge samples the border colour outside the texture")      \
  X(texel_center_missing, "texel-center-missing", "linear filtering without the -1/2 texel centre offset")            \
  X(bilinear_truncated_weights, "bilinear-truncated-weights",                                                         \
    "bilinear weights truncated to 4 fraction bits instead of rounded to subTexelPrecisionBits")                      \
  X(lod_bias_ignored, "lod-bias-ignored", "sampler LOD bias ignored")                                                 \
  X(mip_floor, "mip-floor", "nearest mip level floor(lambda) instead of rounding")                                    \
  X(cube_face_swap, "cube-face-swap", "cube projector exchanges the +Z and -Z faces")                                 \
  X(reflection_face_normal, "reflection-face-normal",                                                                 \
    "environment maps reflect about the triangle's face normal, not the interpolated normal")                         \
  X(displacement_inward, "displacement-inward", "displacement maps move vertices against their normal, not along it") \
  X(bump_uphill, "bump-uphill",                                                                                       \
    "bump maps tilt the normal up the height's gradient, not down it (bumps shade as dents)")                         \
  X(shadow_bias_sign, "shadow-bias-sign",                                                                             \
    "shadow maps add the bias to the fragment's light depth instead of subtracting it (acne)")                        \
  X(pass_output_stale, "pass-output-stale",                                                                           \
    "a pass's output is sampled as its framebuffer was cleared (before the pass rendered: a missing barrier)")        \
  X(sample_locations_shifted, "sample-locations-shifted",                                                             \
    "multisampled coverage, depth and stencil taken 1/8 pixel right and down of the standard sample locations")       \
  X(wrap_precision_float, "wrap-precision-float",                                                                     \
    "texel coordinate s*size rounded to float before wrapping, losing texels on large s")                             \
  X(lines_points_dropped, "lines-points-dropped", "line segments and points produce no fragments")

enum class Fault : unsigned {
#define RP_X(id, name, desc) id,
  RP_FAULTS(RP_X)
#undef RP_X
      count_
};

inline constexpr std::size_t kFaultCount = static_cast<std::size_t>(Fault::count_);

struct FaultInfo {
  Fault fault;
  std::string_view name;
  std::string_view description;
};

const std::vector<FaultInfo>& fault_catalogue();
std::optional<Fault> fault_from_name(std::string_view name);
std::string_view fault_name(Fault f);

class FaultSet {
 public:
  FaultSet() = default;
  FaultSet(std::initializer_list<Fault> fs) {
    for (Fault f : fs) add(f);
  }
  FaultSet& add(Fault f) {
    bits_.set(static_cast<std::size_t>(f));
    return *this;
  }
  bool has(Fault f) const { return bits_.test(static_cast<std::size_t>(f)); }
  bool empty() const { return bits_.none(); }
  bool operator==(const FaultSet&) const = default;

 private:
  std::bitset<kFaultCount> bits_;
};

}  // namespace rasterproof::pipeline
