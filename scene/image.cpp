#include "scene/image.hpp"

#include <dlfcn.h>
#include <link.h>
#include <sys/stat.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <optional>

#include "scene/image_io_module.hpp"

#ifndef RASTERPROOF_IMAGE_IO_MODULE_NAME
#define RASTERPROOF_IMAGE_IO_MODULE_NAME "librasterproof_image_io.so"
#endif

namespace rasterproof::image {

namespace {

// One place to look for the module: loads it into `m` or adds why not to m.error.
bool try_load(const std::string& path, ImageIoModule& m) {
  m.tried.push_back(path);
  auto why = [&](std::string reason) {
    // dlerror() starts with the path itself; the message names it once.
    if (reason.starts_with(path + ": ")) reason.erase(0, path.size() + 2);
    m.error += (m.error.empty() ? "" : "; ") + path + " (" + reason + ")";
    return false;
  };
  void* h = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!h) {
    const char* e = ::dlerror();
    return why(e ? e : "cannot be loaded");
  }
  auto entry = reinterpret_cast<RpImageIoEntry>(::dlsym(h, RASTERPROOF_IMAGE_IO_ENTRY));
  if (!entry) {
    ::dlclose(h);
    return why("no symbol " RASTERPROOF_IMAGE_IO_ENTRY ": not the image I/O module");
  }
  const RpImageIo* io = entry();
  if (!io || io->abi != RASTERPROOF_IMAGE_IO_ABI) {
    ::dlclose(h);
    return why("interface version " + std::to_string(io ? io->abi : 0) + ", this program needs " +
               std::to_string(RASTERPROOF_IMAGE_IO_ABI));
  }
  m.io = io;  // never unloaded: OpenImageIO keeps state until the process ends
  m.path = path;
  // A bare name was found by the dynamic loader's search: keep the file it found.
  if (const link_map* lm = nullptr;
      path.find('/') == std::string::npos && ::dlinfo(h, RTLD_DI_LINKMAP, &lm) == 0 && lm && lm->l_name && *lm->l_name)
    m.path = lm->l_name;
  return true;
}

ImageIoModule load_module() {
  ImageIoModule m;
  if (const char* env = std::getenv("RASTERPROOF_IMAGE_IO_MODULE"); env && *env) {
    try_load(env, m);
    return m;
  }
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec && try_load((exe.parent_path() / RASTERPROOF_IMAGE_IO_MODULE_NAME).string(), m)) return m;
#ifdef RASTERPROOF_IMAGE_IO_MODULE_FROM_BINDIR
  const std::filesystem::path installed =
      exe.parent_path() / RASTERPROOF_IMAGE_IO_MODULE_FROM_BINDIR / RASTERPROOF_IMAGE_IO_MODULE_NAME;
  if (!ec && try_load(installed.lexically_normal().string(), m)) return m;
#endif
  // Then where the dynamic loader looks: an installed package gives the programs that link it its
  // module folder as their RUNPATH (docs/in-process.md, "The image I/O module").
  if (try_load(RASTERPROOF_IMAGE_IO_MODULE_NAME, m)) return m;
#ifdef RASTERPROOF_IMAGE_IO_MODULE_BUILD_PATH
  if (std::find(m.tried.begin(), m.tried.end(), RASTERPROOF_IMAGE_IO_MODULE_BUILD_PATH) == m.tried.end())
    try_load(RASTERPROOF_IMAGE_IO_MODULE_BUILD_PATH, m);
#endif
  return m;
}

// The module's table, or an ImageError about `path` naming every place tried and why it failed.
const RpImageIo& io_for(const std::filesystem::path& path, const char* verb) {
  const ImageIoModule& m = image_io_module();
  if (!m.io)
    throw ImageModuleError(path.string() + ": cannot " + verb +
                           " image: the image I/O module (OpenImageIO) did not load; tried " + m.error +
                           " (it belongs next to the rasterproof binary, or RASTERPROOF_IMAGE_IO_MODULE names it;"
                           " README.md, \"Image I/O module\")");
  return *m.io;
}

// The callback that keeps the module's error message.
void keep_error(void* ctx, const char* message) { *static_cast<std::string*>(ctx) = message; }

using Size = std::pair<std::uint32_t, std::uint32_t>;

std::uint8_t unorm8(float v) { return static_cast<std::uint8_t>(float_to_unorm(v, 8)); }

void write_pixels(const std::filesystem::path& path, int w, int h, int channels, RpPixelType type, const void* data) {
  const RpImageIo& io = io_for(path, "write");
  std::string error;
  if (io.write(path.c_str(), w, h, channels, type, data, keep_error, &error) != 0) throw ImageError(error);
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

// An open image file (the module's handle, closed with the object) and its header.
class Input {
 public:
  Input(const std::filesystem::path& path, std::optional<Size> expect) {
    require_regular_file(path, expect);
    io_ = &io_for(path, "read");
    std::string error;
    in_ = io_->open(path.c_str(), &width, &height, &channels, keep_error, &error);
    if (!in_) throw ImageError(error);
  }
  Input(const Input&) = delete;
  Input& operator=(const Input&) = delete;
  ~Input() { io_->close(in_); }
  void read(int nchannels, RpPixelType type, void* data) {
    std::string error;
    if (io_->read(in_, nchannels, type, data, keep_error, &error) != 0) throw ImageError(error);
  }
  int width = 0, height = 0, channels = 0;

 private:
  const RpImageIo* io_ = nullptr;
  RpImageInput* in_ = nullptr;
};

// The header's size against the expected one, before a pixel is decoded.
void check_header(const Input& in, std::optional<Size> expect, const std::filesystem::path& path) {
  if (in.width <= 0 || in.height <= 0 || in.width > int(scene::kMaxTextureDim) ||
      in.height > int(scene::kMaxTextureDim) || in.channels <= 0)
    throw ImageError(path.string() + ": unsupported image size " + std::to_string(in.width) + "x" +
                     std::to_string(in.height));
  if (expect && (std::uint32_t(in.width) != expect->first || std::uint32_t(in.height) != expect->second))
    throw ImageError(path.string() + ": image is " + std::to_string(in.width) + "x" + std::to_string(in.height) +
                     ", expected " + std::to_string(expect->first) + "x" + std::to_string(expect->second));
}

Raw read_raw(const std::filesystem::path& path, std::optional<Size> expect) {
  Input in(path, expect);
  check_header(in, expect, path);
  Raw r{in.width, in.height, std::min(in.channels, 4), {}};
  r.px.resize(std::size_t(r.w) * r.h * r.channels);
  in.read(r.channels, rp_pixel_float, r.px.data());
  return r;
}

Size size_of(const Framebuffer& fb) { return {fb.width, fb.height}; }
}  // namespace

const ImageIoModule& image_io_module() {
  static const ImageIoModule m = load_module();  // thread-safe, once
  return m;
}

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
    write_pixels(path, int(fb.width), int(fb.height), 4, rp_pixel_uint8, data);
  } else if (e == ".exr") {
    std::vector<float> f;
    const float* data = fb.color32f.data();
    if (fb.color_format == scene::ColorFormat::rgba8) {
      f.resize(fb.pixels() * 4);
      for (std::size_t i = 0; i < f.size(); ++i) f[i] = fb.color8[i] / 255.0f;
      data = f.data();
    }
    write_pixels(path, int(fb.width), int(fb.height), 4, rp_pixel_float, data);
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
  write_pixels(path, int(fb.width), int(fb.height), 1, rp_pixel_float, v.data());
}

void write_stencil(const Framebuffer& fb, const std::filesystem::path& path) {
  if (!fb.has_stencil) throw ImageError(path.string() + ": the framebuffer has no stencil plane");
  if (ext_of(path) != ".png") throw ImageError(path.string() + ": stencil is written as .png");
  write_pixels(path, int(fb.width), int(fb.height), 1, rp_pixel_uint8, fb.stencil.data());
}

std::pair<std::uint32_t, std::uint32_t> probe_size(const std::filesystem::path& path) {
  Input in(path, std::nullopt);
  if (in.width <= 0 || in.height <= 0) throw ImageError(path.string() + ": image has no pixels");
  return {std::uint32_t(in.width), std::uint32_t(in.height)};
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
  Input in(path, size_of(fb));
  check_header(in, size_of(fb), path);
  fb.stencil.resize(fb.pixels());
  in.read(1, rp_pixel_uint8, fb.stencil.data());
}

}  // namespace rasterproof::image
