// The feature set of a scene: what it needs, derived from the scene alone.
//
// Implements: scene::features(scene) and per-draw draw_features(scene, draw). Every consumer
// specialises on it ("model only what a scene needs"): the reference pipeline instantiates only
// those stages, a target generates shaders with only those terms, the oracles evaluate only those
// envelopes, reports list them. A feature is present only when it changes the result relative to
// the state's default (e.g. `blend` only for a blend block, `depth_test` only with test on).
// Does not implement: any check that a target supports a feature (targets/ does that).
#pragma once

#include <bitset>
#include <string>
#include <string_view>
#include <vector>

#include "scene/scene.hpp"

namespace rasterproof::scene {

// One X-macro list, laid out by hand:
// clang-format off
#define RP_FEATURES(X)                                                                          \
  X(points) X(lines) X(triangles) X(indexed) X(object_space) X(camera)                         \
  X(color_rgba32f) X(depth_d16) X(depth_d24) X(depth_d32f) X(stencil_buffer) X(multisample)    \
  X(custom_viewport) X(negative_viewport_height) X(custom_depth_range) X(scissor)              \
  X(vertex_color) X(cull) X(front_face_cw) X(polygon_mode_line) X(polygon_mode_point)          \
  X(provoking_last) X(noperspective) X(flat_interpolation) X(wide_lines) X(large_points)       \
  X(depth_test) X(depth_write) X(depth_bias) X(depth_bias_clamp) X(depth_clamp)                \
  X(stencil_test) X(alpha_test) X(blend) X(blend_constant) X(blend_min_max) X(write_mask)      \
  X(lighting) X(light_ambient) X(light_directional) X(light_point) X(light_spot)                \
  X(attenuation) X(reflection_lambert) X(reflection_phong) X(reflection_blinn_phong)           \
  X(specular) X(shading_flat) X(shading_gouraud) X(shading_phong) X(average_normals)            \
  X(texture) X(texture_rgba32f) X(texture_file) X(mipmaps) X(filter_linear) X(mip_nearest)      \
  X(mip_linear) X(anisotropy) X(lod_bias) X(address_repeat) X(address_mirrored_repeat)          \
  X(address_clamp_to_edge) X(address_clamp_to_border) X(address_mirror_clamp_to_edge)           \
  X(texfunc_replace) X(texfunc_modulate) X(texfunc_decal) X(texfunc_add) X(projector_uv)        \
  X(projector_planar) X(projector_cylindrical) X(projector_spherical) X(projector_cube)         \
  X(projector_sphere_map) X(environment_map) X(displacement_map) X(bump_map) X(shadow_map)         \
  X(multi_pass) X(pass_texture) X(nonfinite)
// clang-format on

enum class Feature : std::uint8_t {
#define RP_X(f) f,
  RP_FEATURES(RP_X)
#undef RP_X
      count_
};

inline constexpr std::size_t kFeatureCount = static_cast<std::size_t>(Feature::count_);

std::string_view to_string(Feature f);

class FeatureSet {
 public:
  void add(Feature f) { bits_.set(static_cast<std::size_t>(f)); }
  bool has(Feature f) const { return bits_.test(static_cast<std::size_t>(f)); }
  FeatureSet& operator|=(const FeatureSet& o) {
    bits_ |= o.bits_;
    return *this;
  }
  bool empty() const { return bits_.none(); }
  std::size_t size() const { return bits_.count(); }
  std::vector<Feature> list() const;
  std::string to_string() const;  // "triangles depth_test ..." in declaration order
  bool operator==(const FeatureSet&) const = default;

 private:
  std::bitset<kFeatureCount> bits_;
};

// Features of one draw (its state, shading, texture, attributes) within its scene.
FeatureSet draw_features(const Scene& s, const Draw& d);
// Features of the whole scene: framebuffer, viewport, scissor, camera, and every draw's.
FeatureSet features(const Scene& s);

}  // namespace rasterproof::scene
