// The Vulkan target's shaders: the GLSL of targets/shader_source.hpp (Vulkan dialect) compiled to
// SPIR-V with shaderc at run time, and the generator's names in the target's namespace.
//
// Does not implement: the GLSL itself (targets/shader_source.hpp), caching (the Vulkan target
// caches modules by ShaderKey::str(), SPIR-V on disk in targets/vulkan_disk_cache.hpp).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "targets/shader_source.hpp"

namespace rasterproof::targets::vk {

using shader::descriptor_layout;
using shader::DrawUniforms;
using shader::generate_glsl;
using shader::GpuLight;
using shader::kMaxShaderLights;
using shader::kVertexStride;
using shader::LightKey;
using shader::Lit;
using shader::ShaderKey;
using shader::ShaderSources;
using shader::uniform_bytes;

// GLSL -> SPIR-V (Vulkan 1.1 environment). Empty result and `error` set on failure.
std::vector<std::uint32_t> compile_glsl(const std::string& source, bool vertex_stage, const std::string& name,
                                        std::string& error);

}  // namespace rasterproof::targets::vk
