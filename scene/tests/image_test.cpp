// Framebuffer planes and their files: exact round trips and clear errors.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <filesystem>

#include "scene/image.hpp"
#include "scene/image_io_module.hpp"

using namespace rasterproof;
using image::Framebuffer;

namespace {
std::filesystem::path tmp(const char* name) {
  return std::filesystem::temp_directory_path() / (std::string("rp_image_test_") + name);
}
}  // namespace

TEST(Image, UnormConversionRoundsToNearest) {
  EXPECT_EQ(image::float_to_unorm(0.0, 8), 0u);
  EXPECT_EQ(image::float_to_unorm(1.0, 8), 255u);
  EXPECT_EQ(image::float_to_unorm(0.5, 8), 128u);  // 127.5 -> 128
  EXPECT_EQ(image::float_to_unorm(0.5 - 1e-9, 8), 127u);
  EXPECT_EQ(image::float_to_unorm(-3.0, 8), 0u);
  EXPECT_EQ(image::float_to_unorm(7.0, 8), 255u);
  EXPECT_EQ(image::float_to_unorm(std::nan(""), 8), 0u);
  EXPECT_EQ(image::float_to_unorm(1.0, 24), 16777215u);
  EXPECT_EQ(image::float_to_unorm(0.5, 16), 32768u);  // 32767.5 -> 32768
}

TEST(Image, ClearedFramebufferHoldsClearValues) {
  scene::Framebuffer d;
  d.width = 3;
  d.height = 2;
  d.depth = scene::DepthFormat::d16;
  d.stencil = true;
  d.clear.color = {1, 0.5f, 0, 1};
  d.clear.depth = 0.25f;
  d.clear.stencil = 9;
  Framebuffer fb = Framebuffer::cleared(d);
  EXPECT_EQ(fb.color8.size(), 24u);
  EXPECT_EQ(fb.color8[1], 128);
  EXPECT_EQ(fb.depth[5], 16384u);  // 0.25 * 65535 = 16383.75 -> 16384
  EXPECT_EQ(fb.stencil[3], 9);
  EXPECT_EQ(fb.color(2, 1), (scene::Vec4{1, 128 / 255.0f, 0, 1}));
  EXPECT_DOUBLE_EQ(fb.depth_value(0, 0), 16384.0 / 65535.0);
}

TEST(Image, PngAndExrRoundTripExactly) {
  scene::Framebuffer d;
  d.width = 4;
  d.height = 3;
  Framebuffer a = Framebuffer::cleared(d);
  for (std::size_t i = 0; i < a.color8.size(); ++i) a.color8[i] = std::uint8_t(i * 21);
  image::write_color(a, tmp("c.png"));
  Framebuffer b = Framebuffer::cleared(d);
  image::read_color_into(b, tmp("c.png"));
  EXPECT_EQ(a.color8, b.color8);

  d.color = scene::ColorFormat::rgba32f;
  Framebuffer f = Framebuffer::cleared(d);
  for (std::size_t i = 0; i < f.color32f.size(); ++i)
    f.color32f[i] = std::bit_cast<float>(0x3e000001u + std::uint32_t(i) * 977);
  image::write_color(f, tmp("c.exr"));
  Framebuffer g = Framebuffer::cleared(d);
  image::read_color_into(g, tmp("c.exr"));
  EXPECT_EQ(f.color32f, g.color32f);
}

TEST(Image, DepthExrRecoversEveryUnormCode) {
  for (auto fmt : {scene::DepthFormat::d16, scene::DepthFormat::d24, scene::DepthFormat::d32f}) {
    scene::Framebuffer d;
    d.width = 8;
    d.height = 1;
    d.depth = fmt;
    Framebuffer a = Framebuffer::cleared(d);
    const int bits = image::depth_unorm_bits(fmt);
    const std::uint32_t maxk = bits ? (1u << bits) - 1 : 0;
    if (bits)
      a.depth = {0, 1, 2, maxk / 2, maxk / 2 + 1, maxk - 2, maxk - 1, maxk};
    else
      for (std::size_t i = 0; i < 8; ++i) a.depth[i] = std::bit_cast<std::uint32_t>(float(i) / 7.0f);
    image::write_depth(a, tmp("d.exr"));
    Framebuffer b = Framebuffer::cleared(d);
    image::read_depth_into(b, tmp("d.exr"));
    EXPECT_EQ(a.depth, b.depth) << int(fmt);
  }
}

TEST(Image, StencilPngRoundTrip) {
  scene::Framebuffer d;
  d.width = 5;
  d.height = 2;
  d.stencil = true;
  Framebuffer a = Framebuffer::cleared(d);
  for (std::size_t i = 0; i < a.stencil.size(); ++i) a.stencil[i] = std::uint8_t(i * 29);
  image::write_stencil(a, tmp("s.png"));
  Framebuffer b = Framebuffer::cleared(d);
  image::read_stencil_into(b, tmp("s.png"));
  EXPECT_EQ(a.stencil, b.stencil);
}

TEST(Image, ErrorsNameTheFile) {
  scene::Framebuffer d;
  Framebuffer fb = Framebuffer::cleared(d);
  EXPECT_THROW(image::write_color(fb, tmp("c.bmpx")), image::ImageError);
  EXPECT_THROW(image::write_depth(fb, tmp("d.exr")), image::ImageError);  // no depth plane
  try {
    image::read_rgba(tmp("does-not-exist.png"));
    FAIL();
  } catch (const image::ImageError& e) {
    EXPECT_NE(std::string(e.what()).find("does-not-exist.png"), std::string::npos);
  }
  scene::Framebuffer other;
  other.width = 2;
  other.height = 2;
  Framebuffer small = Framebuffer::cleared(other);
  image::write_color(small, tmp("small.png"));
  EXPECT_THROW(image::read_color_into(fb, tmp("small.png")), image::ImageError);  // size mismatch
}

TEST(Image, ClearInPlaceEqualsAFreshClear) {
  // A framebuffer of other formats and size, cleared in place, is exactly a fresh clear.
  scene::Framebuffer a;
  a.width = 7;
  a.height = 2;
  a.color = scene::ColorFormat::rgba32f;
  a.depth = scene::DepthFormat::d32f;
  a.stencil = true;
  a.clear = {{0.1f, 0.5f, 1.5f, -1}, 0.3f, 0x1ff};
  Framebuffer fb = Framebuffer::cleared(a);
  for (auto cf : {scene::ColorFormat::rgba8, scene::ColorFormat::rgba32f})
    for (auto df : {scene::DepthFormat::none, scene::DepthFormat::d16, scene::DepthFormat::d24}) {
      scene::Framebuffer d;
      d.width = 5, d.height = 3, d.color = cf, d.depth = df, d.stencil = df != scene::DepthFormat::none;
      d.clear = {{0.25f, 0.5f, 1, 0}, 0.75f, 3};
      fb.clear(d);
      EXPECT_EQ(fb, Framebuffer::cleared(d));
      EXPECT_EQ(fb.color(4, 2)[1], cf == scene::ColorFormat::rgba8 ? 128 / 255.0f : 0.5f);
    }
}

TEST(Image, FilesGoThroughTheLoadedModule) {
  // The module is the build tree's (the test program's folder holds none), loaded once and kept.
  scene::Framebuffer d;
  d.width = 2;
  d.height = 2;
  image::write_color(Framebuffer::cleared(d), tmp("m.png"));
  const image::ImageIoModule& m = image::image_io_module();
  ASSERT_NE(m.io, nullptr) << m.error;
  EXPECT_EQ(m.io->abi, RASTERPROOF_IMAGE_IO_ABI);
  EXPECT_EQ(std::filesystem::path(m.path).filename(), "librasterproof_image_io.so");
  ASSERT_FALSE(m.tried.empty());
  EXPECT_EQ(m.tried.back(), m.path);
  EXPECT_EQ(&image::image_io_module(), &m);
  EXPECT_EQ(image::probe_size(tmp("m.png")), (std::pair<std::uint32_t, std::uint32_t>{2, 2}));
}
