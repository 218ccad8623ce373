// Procedural textures, data, files and mip chains, against values worked out by hand.
#include <gtest/gtest.h>

#include <filesystem>

#include "scene/image.hpp"
#include "scene/texture.hpp"

using namespace rasterproof::scene;

TEST(SceneTexture, CheckerFollowsTheDesignDefinition) {
  // texel (x,y) is a when x/size + y/size (integer division) is even, else b.
  Texture t;
  t.width = 6;
  t.height = 4;
  t.source = Checker{2, {1, 1, 1, 1}, {0, 0, 0, 1}};
  TextureImage img = build_texture(t);
  ASSERT_EQ(img.levels.size(), 1u);
  const MipLevel& l = img.levels[0];
  EXPECT_EQ(l.at(0, 0)[0], 1.0f);  // 0/2 + 0/2 = 0
  EXPECT_EQ(l.at(1, 1)[0], 1.0f);  // 0 + 0
  EXPECT_EQ(l.at(2, 0)[0], 0.0f);  // 1 + 0
  EXPECT_EQ(l.at(3, 2)[0], 1.0f);  // 1 + 1
  EXPECT_EQ(l.at(5, 3)[0], 0.0f);  // 2 + 1
  EXPECT_EQ(l.at(4, 1)[0], 1.0f);  // 2 + 0
}

TEST(SceneTexture, GradientEndsAndRgba8Quantisation) {
  Texture t;
  t.width = 4;
  t.height = 1;
  t.source = Gradient{{0, 0, 0, 1}, {1, 0.5f, 0, 1}, Axis::x};
  const MipLevel l = build_texture(t).levels[0];
  EXPECT_EQ(l.at(0, 0)[0], 0.0f);
  EXPECT_EQ(l.at(3, 0)[0], 1.0f);
  // x = 1: t = 1/3, r = 0.3333 -> round(85.0) = 85; g = 0.16667*255 = 42.5 -> 43 (ties up).
  EXPECT_EQ(l.at(1, 0)[0], 85.0f / 255.0f);
  EXPECT_EQ(l.at(1, 0)[1], 43.0f / 255.0f);
  t.format = TextureFormat::rgba32f;
  EXPECT_EQ(build_texture(t).levels[0].at(1, 0)[0], 1.0f / 3.0f);
}

TEST(SceneTexture, TexelIdsEncodeAndDecodeEveryTexel) {
  for (TextureFormat f : {TextureFormat::rgba8, TextureFormat::rgba32f}) {
    for (std::uint32_t level : {0u, 3u, 15u})
      for (std::uint32_t y = 0; y < 1024; y += 37)
        for (std::uint32_t x = 0; x < 1024; x += 1) {
          const Vec4 v = texel_id(f, x, y, level);
          for (float c : v) ASSERT_EQ(store_channel(f, c), c);  // representable as stored
          auto id = decode_texel_id(f, v);
          ASSERT_TRUE(id);
          ASSERT_EQ(*id, (TexelId{x, y, level}));
        }
  }
  EXPECT_EQ(texel_id(TextureFormat::rgba8, 300, 5, 2), (Vec4{44 / 255.0f, 5 / 255.0f, 36 / 255.0f, 1}));
  EXPECT_FALSE(decode_texel_id(TextureFormat::rgba8, {0.5f, 0, 0, 1}));
}

TEST(SceneTexture, GeneratedMipChainHalvesAndBoxFilters) {
  Texture t;
  t.width = 4;
  t.height = 2;
  t.format = TextureFormat::rgba32f;
  t.source = TexelData{
      {{0, 0, 0, 1}, {1, 0, 0, 1}, {0, 0, 0, 1}, {0, 0, 0, 1}, {1, 1, 0, 1}, {1, 0, 0, 1}, {0, 0, 1, 1}, {0, 0, 1, 1}}};
  t.mipmaps = MipmapSource::generate;
  TextureImage img = build_texture(t);
  ASSERT_EQ(img.levels.size(), 3u);  // 4x2, 2x1, 1x1
  EXPECT_EQ(img.levels[1].width, 2u);
  EXPECT_EQ(img.levels[1].height, 1u);
  EXPECT_EQ(img.levels[2].width, 1u);
  // Level 1 texel 0 = mean of (0,0),(1,0),(0,1),(1,1): r = (0+1+1+1)/4, g = 1/4.
  EXPECT_EQ(img.levels[1].at(0, 0), (Vec4{0.75f, 0.25f, 0, 1}));
  EXPECT_EQ(img.levels[1].at(1, 0), (Vec4{0, 0, 0.5f, 1}));
  // Level 2 (1x1) from a 2x1 level: the block clamps to the one row.
  EXPECT_EQ(img.levels[2].at(0, 0), (Vec4{0.375f, 0.125f, 0.25f, 1}));
  EXPECT_EQ(full_mip_count(4, 2), 3u);
  EXPECT_EQ(full_mip_count(1, 1), 1u);
  EXPECT_EQ(full_mip_count(5, 3), 3u);
}

TEST(SceneTexture, TexelIdMipLevelsCarryTheirLevel) {
  Texture t;
  t.width = 8;
  t.height = 8;
  t.source = TexelIds{};
  t.mipmaps = MipmapSource::generate;
  TextureImage img = build_texture(t);
  ASSERT_EQ(img.levels.size(), 4u);
  EXPECT_EQ(*decode_texel_id(t.format, img.levels[2].at(1, 0)), (TexelId{1, 0, 2}));
}

TEST(SceneTexture, FileTextureThroughOpenImageIO) {
  rasterproof::image::Framebuffer fb;
  fb.width = 3;
  fb.height = 2;
  fb.color8 = {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 110, 120};
  const auto dir = std::filesystem::temp_directory_path() / "rp_texture_test";
  std::filesystem::create_directories(dir);
  rasterproof::image::write_color(fb, dir / "t.png");
  Texture t;
  t.width = 3;
  t.height = 2;
  t.source = TexelFile{"t.png"};
  TextureImage img = build_texture(t, dir);
  EXPECT_EQ(img.levels[0].at(0, 0), (Vec4{1, 0, 0, 1}));
  EXPECT_EQ(img.levels[0].at(1, 1), (Vec4{50 / 255.0f, 60 / 255.0f, 70 / 255.0f, 80 / 255.0f}));
  t.width = 4;
  EXPECT_THROW(build_texture(t, dir), TextureError);
  t.source = TexelFile{"missing.png"};
  EXPECT_THROW(build_texture(t, dir), TextureError);
  std::filesystem::remove_all(dir);
}
