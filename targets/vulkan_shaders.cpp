#include "targets/vulkan_shaders.hpp"

#include <shaderc/shaderc.hpp>

namespace rasterproof::targets::vk {

std::vector<std::uint32_t> compile_glsl(const std::string& source, bool vertex_stage, const std::string& name,
                                        std::string& error) {
  static thread_local shaderc::Compiler compiler;
  shaderc::CompileOptions opt;
  opt.SetTargetEnvironment(shaderc_target_env_vulkan, shaderc_env_version_vulkan_1_1);
  opt.SetOptimizationLevel(shaderc_optimization_level_zero);
  const auto r = compiler.CompileGlslToSpv(source, vertex_stage ? shaderc_vertex_shader : shaderc_fragment_shader,
                                           name.c_str(), opt);
  if (r.GetCompilationStatus() != shaderc_compilation_status_success) {
    error = "shader " + name + " does not compile: " + r.GetErrorMessage();
    return {};
  }
  return {r.cbegin(), r.cend()};
}

}  // namespace rasterproof::targets::vk
