// Texel images of a scene's textures: procedural generation, inline data, files, mip chains.
//
// Implements: build_texture(texture, base_dir) -> every mip level's texels as stored by the
// texture's format (rgba8 values are k/255 exactly, rgba32f the floats); procedural sources
// (checker as docs/scene-format.md defines it, gradient, texel_ids), inline data, files through
// OpenImageIO (scene/image.hpp: its module, loaded on the first file read); mip chains given in
// the scene or generated: each level a quarter of the area (sizes halve, rounding down, at least
// 1), each texel the box-filtered mean of the 2x2 block above it (blocks clamped at odd edges),
// except texel_ids, whose every level encodes its own texel coordinates and level index.
//
// texel_ids encoding: rgba8: R = x mod 256, G = y mod 256, B = 16*level + 4*(x div 256) +
// (y div 256), A = 255 (so x, y < 1024, level < 16); rgba32f: R = x, G = y, B = level, A = 1.
//
// Does not implement: sampling, filtering, LOD (pipeline/texture does those).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <vector>

#include "scene/scene.hpp"

namespace rasterproof::scene {

struct MipLevel {
  std::uint32_t width = 0, height = 0;
  std::vector<Vec4> texels;  // row-major, top row first
  const Vec4& at(std::uint32_t x, std::uint32_t y) const { return texels[std::size_t(y) * width + x]; }
  bool operator==(const MipLevel&) const = default;
};

struct TextureImage {
  TextureFormat format = TextureFormat::rgba8;
  std::vector<MipLevel> levels;  // level 0 first
  bool operator==(const TextureImage&) const = default;
};

struct TextureError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Quantises a value to the texture format's storage (rgba8: round(clamp(v)*255)/255).
float store_channel(TextureFormat f, float v);

// Number of levels of a full chain for a width x height base level.
std::uint32_t full_mip_count(std::uint32_t width, std::uint32_t height);
// The levels a texture declares (1 without mipmaps, the full chain for `generate`, 1 + the
// given levels) and their texels, every level counted.
std::uint64_t declared_levels(const Texture& t);
std::uint64_t declared_texels(const Texture& t);

TextureImage build_texture(const Texture& t, const std::filesystem::path& base_dir = {});

Vec4 texel_id(TextureFormat f, std::uint32_t x, std::uint32_t y, std::uint32_t level);
struct TexelId {
  std::uint32_t x, y, level;
  bool operator==(const TexelId&) const = default;
};
// Inverse of texel_id for values as stored; nullopt if the value is not a texel id.
std::optional<TexelId> decode_texel_id(TextureFormat f, const Vec4& v);

}  // namespace rasterproof::scene
