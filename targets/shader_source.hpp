// GLSL for one draw of a scene, generated with only the terms the draw uses, for the Vulkan target
// (compiled to SPIR-V, targets/vulkan_shaders.hpp) and the OpenGL targets (compiled by the driver,
// targets/gl_shaders.hpp).
//
// Implements: ShaderKey (the features of a draw that change its shaders: space, lighting model,
// reflection, the list of lights with their attenuation and cone, texturing with its projector
// and function, interpolation decoration, alpha test, point size), the vertex and fragment GLSL
// for a key (docs/pipeline.md "Shading" and "Texturing" are what they reproduce: lit colour
// clamped to [0, 1], V = normalize(eye - P) or (0, 0, 1), flat = lit once at the provoking vertex
// (a `flat` output of the per-vertex lighting), Gouraud per vertex, Phong per fragment, the
// uv/planar/cylindrical/spherical/cube projectors, replace/modulate/decal/add, alpha test by
// discard), and the uniform block both share (DrawUniforms, std140). The dialect (GlslDialect)
// changes only the version line and the resource layout qualifiers: Vulkan GLSL names descriptor
// set 0 (binding 0: the uniforms, 1: the sampler, 2: the displacement map's sampler, read in the
// vertex stage, 3: the bump map's, 4: the shadow map's); OpenGL GLSL names bindings alone (GLSL 4.50, or
// 3.30 with ARB_shading_language_420pack and ARB_separate_shader_objects for `binding` and the
// outputs' `location`). Every term of a shader is the same in both.
// Vertex input (binding 0, 80 bytes a vertex): location 0 position vec4 @0, 1 colour vec4 @16,
// 2 normal vec3 @32, 3 uv vec2 @44, 4 world position vec3 @52, 5 projector input vec3 @64 (the
// object-space position or normal, or world_position / normal on clip draws; a bump-mapped draw's
// tangent, whose texture if any uses the uv projector). Normals arrive in world space
// after `normal_matrix` (object draws: the inverse transpose of model's 3x3; face normals and
// averaged normals are computed on the CPU in world space and get the identity).
//
// Does not implement: compilation or caching (the targets compile and cache by key().str()),
// anything the scene model does not have (two-sided lighting, emission, explicit LOD).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "scene/scene.hpp"

namespace rasterproof::targets::shader {

enum class Lit : unsigned char { none, flat, gouraud, phong };

struct LightKey {
  scene::LightType type = scene::LightType::directional;  // never ambient (summed on the CPU)
  bool attenuated = false;
  bool cone = false;      // spot with a cutoff below 180 degrees
  bool shadowed = false;  // a shadow map's light: its terms times shadow_visibility(P)
  bool operator==(const LightKey&) const = default;
};

struct ShaderKey {
  bool object = false;  // object-space positions (mvp, model) vs clip-space pass-through
  Lit lit = Lit::none;
  scene::Reflection reflection = scene::Reflection::lambert;
  bool specular = false;
  bool local_viewer = false;
  bool vertex_color = false;  // a vertex colour replaces k_a and k_d
  std::vector<LightKey> lights;
  bool textured = false;
  scene::ProjectorType projector = scene::ProjectorType::uv;
  scene::Axis axis = scene::Axis::z;
  scene::TextureFunction function = scene::TextureFunction::modulate;
  // The projector's input is the reflection vector (an environment map): R = 2 (N.V) N - V of the
  // interpolated world normal, V = normalize(eye - P) with a camera (env_local_viewer), else
  // (0, 0, 1).
  bool env_reflection = false, env_local_viewer = false;
  scene::Interpolation interpolation = scene::Interpolation::perspective;
  std::optional<scene::CompareOp> alpha_test;  // absent: no test
  // The alpha test on the alpha clamped to [0, 1] (a UNORM colour target: GL clamps a fragment's
  // colour for a fixed-point buffer before the alpha test, the scene format's semantics).
  bool alpha_clamp = false;
  bool point_size = false;  // writes gl_PointSize (points, polygon mode point)
  // A displacement map (object draws): the vertex shader moves the position along the unit
  // object normal by misc.z * textureLod(disp, a_uv, 0).r times w, the sampler at binding 2;
  // `displaced_texin`: the projector's input is that moved object position.
  bool displaced = false, displaced_texin = false;
  // A bump map (Phong): the fragment tilts its unit normal N to normalize(N - bump.z (ds T + dt B))
  // with T the renormalised tangent varying (the vertex's a_texin: object draws through model's
  // 3x3), B = cross(N, T), ds, dt half the differences of textureLod(bump, uv +- one texel step
  // (bump.xy), 0).r; the sampler at binding 3.
  bool bumped = false;
  // A shadow map (Phong): the shadowed light's f times shadow_visibility(P): c = u.shadow * (P, 1),
  // q = c.xyz / c.w, 1 where q.z - shadow_params.x <= textureLod(shadow_map, q.xy, 0).r, else 0;
  // the sampler at binding 4.
  bool shadowed = false;
  std::string str() const;  // unique per key: the cache key
};

// The descriptor set layout a key's shaders use: bit 0 the texture (binding 1), bit 1 the
// displacement map (binding 2), bit 2 the bump map (binding 3), bit 3 the shadow map (binding 4).
inline int descriptor_layout(const ShaderKey& k) {
  return (k.textured ? 1 : 0) | (k.displaced ? 2 : 0) | (k.bumped ? 4 : 0) | (k.shadowed ? 8 : 0);
}
inline constexpr int kDescriptorLayouts = 16;
inline constexpr int kSampledBindings = 4;  // bindings 1 .. 4

inline constexpr std::uint32_t kVertexStride = 80;  // bytes
inline constexpr int kMaxShaderLights = 64;

// std140 layout of the uniform block (set 0, binding 0), matrices column-major.
struct GpuLight {
  float color[4];      // rgb
  float position[4];   // xyz (point, spot)
  float direction[4];  // directional: L (unit, towards the light); spot: D (unit), w = exponent
  float params[4];     // c1, c2, c3, cos(cutoff)
};
struct DrawUniforms {
  float mvp[16];
  float model[16];
  float normal_matrix[16];  // 3x3 in the upper-left of a mat4
  float eye[4];
  float ka_alpha[4];  // material ambient rgb, material alpha
  float kd[4];
  float ks_n[4];           // specular rgb, shininess
  float ambient[4];        // sum of the ambient lights
  float misc[4];           // alpha-test reference, point size, displacement scale
  float bump[4];           // a bump map's texel step (s, t) and scale
  float shadow[16];        // a shadow map's matrix (world to s w, t w, z w, w)
  float shadow_params[4];  // its bias
  GpuLight lights[kMaxShaderLights];
};
// Bytes of DrawUniforms a draw with n lights uses.
std::size_t uniform_bytes(std::size_t lights);

struct ShaderSources {
  std::string vertex, fragment;
};
// Which GLSL: Vulkan (#version 450, descriptor set 0), OpenGL 4.50 core, or OpenGL 3.30 core with
// ARB_shading_language_420pack and ARB_separate_shader_objects.
enum class GlslDialect : unsigned char { vulkan, gl450, gl330 };
ShaderSources generate_glsl(const ShaderKey& key, GlslDialect dialect = GlslDialect::vulkan);

}  // namespace rasterproof::targets::shader
