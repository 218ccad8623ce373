#include "scene/image.hpp"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <memory>
#include <optional>

#include <sys/stat.h>
#include <cerrno>

namespace rasterproof::image {

namespace {
namespace OIIO_ = OIIO;
using Size = std::pair<std::uint32_t, std::uint32_t>;

std::uint8_t unorm8(float v) { return static_cast<std::uint8_t>(float_to_unorm(v, 8)); }

void write_pixels(const std::filesystem::path& path, int w, int h, int channels, OIIO::TypeDesc type,
                  const void* data) {
  auto out = OIIO_::ImageOutput::create(path.string());
  if (!out) throw ImageError(path.string() + ": cannot write: " + OIIO_::geterror());
  OIIO_::ImageSpec spec(w, h, channels, type);
  // Colour and alpha are independent values here, never premultiplied.
  spec.attribute("oiio:UnassociatedAlpha", 1);
  if (!out->open(path.string(), spec))
    throw ImageError(path.string() + ": cannot open for writing: " + out->geterror());
  if (!out->write_image(type, data)) throw ImageError(path.string() + ": write failed: " + out->geterror());
  if (!out->close()) throw ImageError(path.string() + ": close failed: " + out->geterror());
}

std::string ext_of(const std::filesystem::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

struct Raw {
  int w = 0, h = 0, channels = 0;
  std::vector<float> px;
};

// Images are read only from regular files (a FIFO or a device such as /dev/zero never ends),
// at most kMaxImageFileBytes, or 64 MiB plus 32 bytes a pixel of the size the caller expects.
void require_regular_file(const std::filesystem::path& path, std::optional<Size> expect) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw ImageError(path.string() + ": cannot read image: " + std::strerror(errno));
  if (!S_ISREG(st.st_mode))
    throw ImageError(path.string() + ": not a regular file (a FIFO, a device or a folder); images are read from files");
  const std::uint64_t cap = expect ? (64ull << 20) + 32ull * expect->first * expect->second : kMaxImageFileBytes;
  if (std::uint64_t(st.st_size) > cap)
    throw ImageError(path.string() + ": " + std::to_string(st.st_size) + " bytes, more than an image of " +
                     (expect ? std::to_string(expect->first) + "x" + std::to_string(expect->second) + " needs ("
                             : std::string("any size the scene format admits (")) +
                     std::to_string(cap) + " bytes)");
}

std::unique_ptr<OIIO_::ImageInput> open_input(const std::filesystem::path& path, std::optional<Size> expect) {
  require_regular_file(path, expect);
  OIIO_::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);  // keep alpha unassociated (no premultiply)
  auto in = OIIO_::ImageInput::open(path.string(), &config);
  if (!in) throw ImageError(path.string() + ": cannot read image: " + OIIO_::geterror());
  return in;
}

// The header's size against the expected one, before a pixel is decoded.
void check_header(const OIIO_::ImageSpec& spec, std::optional<Size> expect, const std::filesystem::path& path) {
  if (spec.width <= 0 || spec.height <= 0 || spec.width > int(scene::kMaxTextureDim) ||
      spec.height > int(scene::kMaxTextureDim) || spec.nchannels <= 0)
    throw ImageError(path.string() + ": unsupported image size " + std::to_string(spec.width) + "x" +
                     std::to_string(spec.height));
  if (expect && (std::uint32_t(spec.width) != expect->first || std::uint32_t(spec.height) != expect->second))
    throw ImageError(path.string() + ": image is " + std::to_string(spec.width) + "x" + std::to_string(spec.height) +
                     ", expected " + std::to_string(expect->first) + "x" + std::to_string(expect->second));
}

Raw read_raw(const std::filesystem::path& path, std::optional<Size> expect) {
  auto in = open_input(path, expect);
  const OIIO_::ImageSpec& spec = in->spec();
  check_header(spec, expect, path);
  Raw r{spec.width, spec.height, std::min(spec.nchannels, 4), {}};
  r.px.resize(std::size_t(r.w) * r.h * r.channels);
  if (!in->read_image(0, 0, 0, r.channels, OIIO::TypeDesc::FLOAT, r.px.data()))
    throw ImageError(path.string() + ": read failed: " + in->geterror());
  in->close();
  return r;
}

Size size_of(const Framebuffer& fb) { return {fb.width, fb.height}; }
}  // namespace

int depth_unorm_bits(scene::DepthFormat f) {
  switch (f) {
    case scene::DepthFormat::d16: return 16;
    case scene::DepthFormat::d24: return 24;
    default: return 0;
  }
}

std::uint32_t float_to_unorm(double v, int bits) {
  const double maxv = double((std::uint64_t(1) << bits) - 1);
  if (!(v > 0)) return 0;  // also NaN
  if (v >= 1) return std::uint32_t(maxv);
  return std::uint32_t(std::floor(v * maxv + 0.5));
}

std::uint32_t depth_encode(scene::DepthFormat f, double value) {
  if (f == scene::DepthFormat::d32f) return std::bit_cast<std::uint32_t>(float(value));
  return float_to_unorm(value, depth_unorm_bits(f));
}

Framebuffer Framebuffer::cleared(const scene::Framebuffer& d) {
  Framebuffer fb;
  fb.clear(d);
  return fb;
}

namespace {

// Fills dst[0, size) with the `unit` bytes of `pattern` repeated (size a multiple of unit):
// one unit, then copies of what is filled so far, doubling.
void fill_pattern(std::uint8_t* dst, const std::uint8_t* pattern, std::size_t unit, std::size_t size) {
  if (size == 0) return;
  std::memcpy(dst, pattern, unit);
  for (std::size_t done = unit; done < size; done *= 2) std::memcpy(dst + done, dst, std::min(done, size - done));
}

}  // namespace

void Framebuffer::clear(const scene::Framebuffer& d) {
  reshape(d);
  clear_rows(d, 0, height);
}

void Framebuffer::reshape(const scene::Framebuffer& d) {
  width = d.width;
  height = d.height;
  color_format = d.color;
  depth_format = d.depth;
  has_stencil = d.stencil;
  const std::size_t n = pixels();
  color8.resize(d.color == scene::ColorFormat::rgba8 ? n * 4 : 0);
  color32f.resize(d.color == scene::ColorFormat::rgba32f ? n * 4 : 0);
  depth.resize(d.depth != scene::DepthFormat::none ? n : 0);
  stencil.resize(d.stencil ? n : 0);
}

void Framebuffer::clear_rows(const scene::Framebuffer& d, std::uint32_t y0, std::uint32_t y1) {
  const std::size_t from = std::size_t(y0) * width, n = std::size_t(y1 - y0) * width;
  if (!color8.empty()) {
    std::uint8_t px[4];
    for (int c = 0; c < 4; ++c) px[c] = unorm8(d.clear.color[c]);  // converted once
    fill_pattern(color8.data() + from * 4, px, 4, n * 4);
  }
  for (std::size_t i = 0; i < (color32f.empty() ? 0 : n); ++i)
    std::copy_n(d.clear.color.data(), 4, color32f.data() + (from + i) * 4);
  if (!depth.empty()) std::fill_n(depth.data() + from, n, depth_encode(d.depth, d.clear.depth));
  if (!stencil.empty()) std::fill_n(stencil.data() + from, n, std::uint8_t(d.clear.stencil & 0xff));
}

scene::Vec4 Framebuffer::color(std::uint32_t x, std::uint32_t y) const {
  const std::size_t i = index(x, y) * 4;
  if (color_format == scene::ColorFormat::rgba8)
    return {color8[i] / 255.0f, color8[i + 1] / 255.0f, color8[i + 2] / 255.0f, color8[i + 3] / 255.0f};
  return {color32f[i], color32f[i + 1], color32f[i + 2], color32f[i + 3]};
}

double Framebuffer::depth_value(std::uint32_t x, std::uint32_t y) const {
  const std::uint32_t k = depth[index(x, y)];
  if (depth_format == scene::DepthFormat::d32f) return std::bit_cast<float>(k);
  const int bits = depth_unorm_bits(depth_format);
  return double(k) / double((std::uint64_t(1) << bits) - 1);
}

void write_color(const Framebuffer& fb, const std::filesystem::path& path) {
  const std::string e = ext_of(path);
  if (e == ".png") {
    std::vector<std::uint8_t> bytes;
    const std::uint8_t* data = fb.color8.data();
    if (fb.color_format == scene::ColorFormat::rgba32f) {
      bytes.resize(fb.pixels() * 4);
      for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = unorm8(fb.color32f[i]);
      data = bytes.data();
    }
    write_pixels(path, int(fb.width), int(fb.height), 4, OIIO::TypeDesc::UINT8, data);
  } else if (e == ".exr") {
    std::vector<float> f;
    const float* data = fb.color32f.data();
    if (fb.color_format == scene::ColorFormat::rgba8) {
      f.resize(fb.pixels() * 4);
      for (std::size_t i = 0; i < f.size(); ++i) f[i] = fb.color8[i] / 255.0f;
      data = f.data();
    }
    write_pixels(path, int(fb.width), int(fb.height), 4, OIIO::TypeDesc::FLOAT, data);
  } else {
    throw ImageError(path.string() + ": colour images are written as .png (rgba8) or .exr");
  }
}

void write_depth(const Framebuffer& fb, const std::filesystem::path& path) {
  if (fb.depth_format == scene::DepthFormat::none)
    throw ImageError(path.string() + ": the framebuffer has no depth plane");
  if (ext_of(path) != ".exr") throw ImageError(path.string() + ": depth is written as .exr");
  // d16/d24 values k/(2^n-1) are exact in float only up to 24 bits: k itself is kept exactly
  // because k < 2^24 converts to float exactly; the file stores k/(2^n-1) rounded to float and
  // the reader re-quantises with round-to-nearest, which recovers k.
  std::vector<float> v(fb.pixels());
  for (std::uint32_t y = 0; y < fb.height; ++y)
    for (std::uint32_t x = 0; x < fb.width; ++x) v[fb.index(x, y)] = float(fb.depth_value(x, y));
  write_pixels(path, int(fb.width), int(fb.height), 1, OIIO::TypeDesc::FLOAT, v.data());
}

void write_stencil(const Framebuffer& fb, const std::filesystem::path& path) {
  if (!fb.has_stencil) throw ImageError(path.string() + ": the framebuffer has no stencil plane");
  if (ext_of(path) != ".png") throw ImageError(path.string() + ": stencil is written as .png");
  write_pixels(path, int(fb.width), int(fb.height), 1, OIIO::TypeDesc::UINT8, fb.stencil.data());
}

std::pair<std::uint32_t, std::uint32_t> probe_size(const std::filesystem::path& path) {
  auto in = open_input(path, std::nullopt);
  const auto& spec = in->spec();
  if (spec.width <= 0 || spec.height <= 0) throw ImageError(path.string() + ": image has no pixels");
  return {std::uint32_t(spec.width), std::uint32_t(spec.height)};
}

RgbaImage read_rgba(const std::filesystem::path& path, std::optional<Size> expect) {
  Raw r = read_raw(path, expect);
  RgbaImage img{std::uint32_t(r.w), std::uint32_t(r.h), {}};
  img.rgba.resize(std::size_t(r.w) * r.h * 4);
  for (std::size_t i = 0; i < std::size_t(r.w) * r.h; ++i) {
    const float* p = &r.px[i * r.channels];
    float* q = &img.rgba[i * 4];
    if (r.channels <= 2) {
      q[0] = q[1] = q[2] = p[0];
      q[3] = r.channels == 2 ? p[1] : 1.0f;
    } else {
      q[0] = p[0], q[1] = p[1], q[2] = p[2];
      q[3] = r.channels >= 4 ? p[3] : 1.0f;
    }
  }
  return img;
}

void read_color_into(Framebuffer& fb, const std::filesystem::path& path) {
  RgbaImage img = read_rgba(path, size_of(fb));
  if (fb.color_format == scene::ColorFormat::rgba8) {
    fb.color8.resize(img.rgba.size());
    for (std::size_t i = 0; i < img.rgba.size(); ++i) fb.color8[i] = unorm8(img.rgba[i]);
  } else {
    fb.color32f = std::move(img.rgba);
  }
}

void read_depth_into(Framebuffer& fb, const std::filesystem::path& path) {
  if (fb.depth_format == scene::DepthFormat::none)
    throw ImageError(path.string() + ": the framebuffer has no depth plane");
  Raw r = read_raw(path, size_of(fb));
  fb.depth.resize(fb.pixels());
  for (std::size_t i = 0; i < fb.pixels(); ++i) fb.depth[i] = depth_encode(fb.depth_format, r.px[i * r.channels]);
}

void read_stencil_into(Framebuffer& fb, const std::filesystem::path& path) {
  if (!fb.has_stencil) throw ImageError(path.string() + ": the framebuffer has no stencil plane");
  auto in = open_input(path, size_of(fb));
  check_header(in->spec(), size_of(fb), path);
  fb.stencil.resize(fb.pixels());
  if (!in->read_image(0, 0, 0, 1, OIIO::TypeDesc::UINT8, fb.stencil.data()))
    throw ImageError(path.string() + ": read failed: " + in->geterror());
}

}  // namespace rasterproof::image
