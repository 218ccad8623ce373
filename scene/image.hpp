// Framebuffer planes and image files.
//
// Implements: image::Framebuffer, the result of a render: a colour plane in the scene's colour
// format (rgba8 as bytes, rgba32f as floats), an optional depth plane in the scene's depth format
// (d16/d24 as the stored unsigned integer k, meaning k / (2^n - 1); d32f as the float's bits) and
// an optional 8-bit stencil plane; reading and writing them with OpenImageIO: PNG for rgba8 colour
// and for stencil, EXR (32-bit float) for rgba32f colour and for depth (as its float value).
// OpenImageIO is reached through the module librasterproof_image_io.so, loaded on the first read
// or write (scene/image_io_module.hpp); a program that touches no image file never loads it.
//
// Does not implement: multisampled planes (one value per pixel; resolve happens before), sRGB.
#pragma once

#include <bit>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "scene/scene.hpp"

namespace rasterproof::image {

struct Framebuffer {
  std::uint32_t width = 0, height = 0;
  scene::ColorFormat color_format = scene::ColorFormat::rgba8;
  scene::DepthFormat depth_format = scene::DepthFormat::none;
  bool has_stencil = false;
  std::vector<std::uint8_t> color8;  // rgba8: 4 bytes a pixel, row-major, top row first
  std::vector<float> color32f;       // rgba32f: 4 floats a pixel
  std::vector<std::uint32_t> depth;  // d16/d24: integer k; d32f: bit pattern of the float
  std::vector<std::uint8_t> stencil;

  // A framebuffer of the scene's formats and size, cleared to its clear values (colour cleared
  // with the same float -> UNORM conversion as a fragment write: round to nearest).
  static Framebuffer cleared(const scene::Framebuffer& desc);
  // The same, in place: reuses the planes' storage (no allocation when the formats and size are
  // unchanged, as a render loop wants).
  void clear(const scene::Framebuffer& desc);
  // clear() in two steps: the planes sized for the scene's formats and size (contents left as
  // they were, new pixels zero), then rows [y0, y1) cleared to the clear values (bands of a frame
  // cleared by threads of their own).
  void reshape(const scene::Framebuffer& desc);
  void clear_rows(const scene::Framebuffer& desc, std::uint32_t y0, std::uint32_t y1);

  std::size_t pixels() const { return std::size_t(width) * height; }
  std::size_t index(std::uint32_t x, std::uint32_t y) const { return std::size_t(y) * width + x; }
  // Colour of a pixel as float RGBA (rgba8: k / 255).
  scene::Vec4 color(std::uint32_t x, std::uint32_t y) const;
  // Depth of a pixel as a value in depth units (d16/d24: k / (2^n - 1); d32f: the float).
  double depth_value(std::uint32_t x, std::uint32_t y) const;
  bool operator==(const Framebuffer&) const = default;
};

// Pixel i's channel c and depth in the attachment's stored units (what the oracles bound):
// rgba8 the integer 0..255, rgba32f the float; d16/d24 the integer k, d32f the float.
inline double stored_color(const Framebuffer& fb, std::size_t i, int c) {
  return fb.color_format == scene::ColorFormat::rgba8 ? double(fb.color8[i * 4 + std::size_t(c)])
                                                      : double(fb.color32f[i * 4 + std::size_t(c)]);
}
inline double stored_depth(const Framebuffer& fb, std::size_t i) {
  if (fb.depth_format == scene::DepthFormat::d32f) return double(std::bit_cast<float>(fb.depth[i]));
  return double(fb.depth[i]);
}

// Bits of a UNORM depth format (16, 24), 0 for d32f/none.
int depth_unorm_bits(scene::DepthFormat f);
// Float -> UNORM with round to nearest (ties up), after clamping to [0, 1]; NaN -> 0.
std::uint32_t float_to_unorm(double v, int bits);
std::uint32_t depth_encode(scene::DepthFormat f, double value);  // clear values, writes

// Errors carry the file and what went wrong (missing, unreadable, unsupported channels).
struct ImageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// The image I/O module could not be loaded: the message names the file, every path tried and the
// loader's reason for each. An ImageError, so every caller that reports a bad image reports this.
struct ImageModuleError : ImageError {
  using ImageError::ImageError;
};

// Plain RGBA float image (texture files, comparisons).
struct RgbaImage {
  std::uint32_t width = 0, height = 0;
  std::vector<float> rgba;  // 4 floats a pixel, row-major, top row first
};

void write_color(const Framebuffer& fb, const std::filesystem::path& path);    // .png or .exr
void write_depth(const Framebuffer& fb, const std::filesystem::path& path);    // .exr
void write_stencil(const Framebuffer& fb, const std::filesystem::path& path);  // .png
// Reads an image into RGBA float (1..4 channels; grey expands, missing alpha = 1). Throws
// ImageError.
// With `expect`, the image must have that size: its header is checked before any pixel is
// decoded. Every read takes regular files only (not a FIFO or a device), of a bounded size
// (kMaxImageFileBytes, or 64 MiB plus 32 bytes a pixel of the expected size).
RgbaImage read_rgba(const std::filesystem::path& path,
                    std::optional<std::pair<std::uint32_t, std::uint32_t>> expect = std::nullopt);
inline constexpr std::uint64_t kMaxImageFileBytes = 4ull << 30;
// Width and height of an image file without decoding it. Throws ImageError.
std::pair<std::uint32_t, std::uint32_t> probe_size(const std::filesystem::path& path);
// Reads a colour file into a framebuffer's colour plane of the given format; sizes must match.
void read_color_into(Framebuffer& fb, const std::filesystem::path& path);
void read_depth_into(Framebuffer& fb, const std::filesystem::path& path);
void read_stencil_into(Framebuffer& fb, const std::filesystem::path& path);

}  // namespace rasterproof::image
