// What the Vulkan target keeps on disk between runs, so that a campaign's workers, a restarted
// worker and the next run do not compile again what an earlier one compiled:
//   - SPIR-V of the generated shaders, one file a source: spirv/<FNV-1a of the GLSL and stage>.spv
//     (shaderc's output is a function of its input; a file that is not whole SPIR-V is ignored);
//   - the device's VkPipelineCache data, one file a device and driver:
//     vk-pipeline-cache-<vendorID>-<deviceID>-<driverVersion>-<pipelineCacheUUID>.bin, given back
//     to vkCreatePipelineCache (the Vulkan spec, "Pipeline Cache": the implementation checks the
//     header and ignores data it cannot use).
// Folder: RASTERPROOF_CACHE_DIR; else $XDG_CACHE_HOME/rasterproof; else $HOME/.cache/rasterproof.
// RASTERPROOF_CACHE_DIR=off keeps nothing. Files are written whole (a temporary file renamed), so
// workers writing at once never leave a torn file. A cache that cannot be read or written is
// skipped silently: it only costs time.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

namespace rasterproof::targets::vk {

// The cache folder, or nullopt when caching is off or there is no home.
std::optional<std::filesystem::path> cache_dir();

// The SPIR-V compiled earlier from `glsl` for the stage, or nullopt.
std::optional<std::vector<std::uint32_t>> load_spirv(const std::string& glsl, bool vertex_stage);
void store_spirv(const std::string& glsl, bool vertex_stage, const std::vector<std::uint32_t>& spirv);

// The pipeline cache data saved for this device and driver (empty when none).
std::vector<char> load_pipeline_cache(const VkPhysicalDeviceProperties& props);
void store_pipeline_cache(const VkPhysicalDeviceProperties& props, const std::vector<char>& data);

}  // namespace rasterproof::targets::vk
