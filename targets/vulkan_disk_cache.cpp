#include "targets/vulkan_disk_cache.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string_view>

#include "scene/fnv.hpp"

namespace rasterproof::targets::vk {

namespace fs = std::filesystem;

namespace {

constexpr std::uint32_t kSpirvMagic = 0x07230203;

std::vector<char> read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Writes `p` whole: a temporary file of this process, then a rename over `p`.
void write_file(const fs::path& p, const void* data, std::size_t n) {
  std::error_code ec;
  fs::create_directories(p.parent_path(), ec);
  const fs::path tmp = p.string() + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return;
    out.write(static_cast<const char*>(data), std::streamsize(n));
    if (!out) {
      out.close();
      fs::remove(tmp, ec);
      return;
    }
  }
  fs::rename(tmp, p, ec);
  if (ec) fs::remove(tmp, ec);
}

fs::path spirv_path(const fs::path& dir, const std::string& glsl, bool vertex_stage) {
  // The source, the stage and compile_glsl's settings (targets/vulkan_shaders.hpp) name the file.
  static constexpr std::string_view kSettings = "shaderc vulkan1.1 O0";
  Fnv1a f;
  f.bytes(kSettings.data(), kSettings.size());
  f.bytes(glsl.data(), glsl.size());
  f.value(vertex_stage);
  return dir / "spirv" / (hex_digest(f.h) + (vertex_stage ? ".vert.spv" : ".frag.spv"));
}

fs::path pipeline_cache_path(const fs::path& dir, const VkPhysicalDeviceProperties& p) {
  std::string uuid;
  for (std::uint8_t b : p.pipelineCacheUUID) {
    char h[3];
    std::snprintf(h, sizeof h, "%02x", b);
    uuid += h;
  }
  return dir / ("vk-pipeline-cache-" + std::to_string(p.vendorID) + "-" + std::to_string(p.deviceID) + "-" +
                std::to_string(p.driverVersion) + "-" + uuid + ".bin");
}

}  // namespace

std::optional<fs::path> cache_dir() {
  if (const char* d = std::getenv("RASTERPROOF_CACHE_DIR")) {
    const std::string s = d;
    if (s.empty() || s == "off") return std::nullopt;
    return fs::path(s);
  }
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return fs::path(x) / "rasterproof";
  if (const char* h = std::getenv("HOME"); h && *h) return fs::path(h) / ".cache" / "rasterproof";
  return std::nullopt;
}

std::optional<std::vector<std::uint32_t>> load_spirv(const std::string& glsl, bool vertex_stage) {
  const auto dir = cache_dir();
  if (!dir) return std::nullopt;
  const std::vector<char> b = read_file(spirv_path(*dir, glsl, vertex_stage));
  if (b.size() < 20 || b.size() % 4 != 0) return std::nullopt;
  std::vector<std::uint32_t> words(b.size() / 4);
  std::copy(b.begin(), b.end(), reinterpret_cast<char*>(words.data()));
  if (words[0] != kSpirvMagic) return std::nullopt;
  return words;
}

void store_spirv(const std::string& glsl, bool vertex_stage, const std::vector<std::uint32_t>& spirv) {
  if (const auto dir = cache_dir()) write_file(spirv_path(*dir, glsl, vertex_stage), spirv.data(), spirv.size() * 4);
}

std::vector<char> load_pipeline_cache(const VkPhysicalDeviceProperties& props) {
  const auto dir = cache_dir();
  return dir ? read_file(pipeline_cache_path(*dir, props)) : std::vector<char>{};
}

void store_pipeline_cache(const VkPhysicalDeviceProperties& props, const std::vector<char>& data) {
  if (data.empty()) return;
  if (const auto dir = cache_dir()) write_file(pipeline_cache_path(*dir, props), data.data(), data.size());
}

}  // namespace rasterproof::targets::vk
