// The CPU side of one draw for the targets that run the generated shaders (targets/shader_source.hpp):
// the Vulkan target and the OpenGL targets prepare every draw here, so both draw the same bytes.
//
// Implements: the packed vertices (shader::kVertexStride bytes each: position, colour, normal, uv,
// world position, projector input) and indices of a draw, with the normals the CPU computes in
// world space (averaged normals; flat shading without normals de-indexes the draw so that every
// triangle's vertices carry its face normal, rotated so that the provoking vertex keeps its place);
// the draw's shader key (interpolation, lighting with its lights, texturing, alpha test, point
// size) and uniform block (matrices column-major, material, lights, alpha-test reference, point
// size); texels as bytes of the texture's format (rgba8 as UNORM codes); the clear colour a target
// passes (rgba8: the exact UNORM code the reference clears to, k / 255).
//
// Does not implement: any API call (the targets upload, bind and draw), texture images or samplers.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "pipeline/vertex.hpp"
#include "scene/scene.hpp"
#include "scene/texture.hpp"
#include "targets/shader_source.hpp"

namespace rasterproof::targets::prep {

// One draw's vertices and indices as the shaders read them.
struct PackedDraw {
  std::vector<float> v;  // 20 floats a vertex (shader::kVertexStride bytes)
  std::vector<std::uint32_t> indices;
  scene::Topology topology = scene::Topology::triangle_list;
  bool indexed = false;
  bool world_normals = false;  // normals computed on the CPU in world space
  // Vertices (or indices) to draw.
  std::size_t count() const { return indexed ? indices.size() : v.size() / 20; }
};

// Everything a target needs of one draw but its texture: the packed vertices, the shader key
// (texturing included) and the uniform block with the bytes of it that the draw uses.
struct PreparedDraw {
  PackedDraw packed;
  shader::ShaderKey key;
  shader::DrawUniforms uniforms{};
  std::size_t uniform_bytes = 0;
};

// `d` of `s` under the camera matrix `cam` (pipeline::camera_matrix(s)).
PreparedDraw prepare_draw(const scene::Scene& s, const scene::Draw& d, const pipeline::Mat4d& cam);

// The bytes of one texel of `f` (16 for rgba32f, 4 for rgba8).
std::size_t texel_bytes(scene::TextureFormat f);
// Level `lv` of a texture of format `f` as the API's texel bytes: rgba32f as its floats, rgba8 as
// UNORM codes (image::float_to_unorm); `dst` holds lv.texels.size() * texel_bytes(f) bytes.
void level_bytes(const scene::MipLevel& lv, scene::TextureFormat f, unsigned char* dst);

// The clear colour a target passes: rgba8 as the exact UNORM code the reference clears to (k / 255;
// clears are set-up, not rasterization: the scene's clear must not depend on a driver's rounding),
// rgba32f as the scene gives it.
std::array<float, 4> clear_color(const scene::Framebuffer& fb);

}  // namespace rasterproof::targets::prep
