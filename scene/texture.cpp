#include "scene/texture.hpp"

#include <algorithm>
#include <cmath>

#include "scene/image.hpp"

namespace rasterproof::scene {

float store_channel(TextureFormat f, float v) {
  if (f == TextureFormat::rgba32f) return v;
  return float(image::float_to_unorm(v, 8)) / 255.0f;
}

std::uint32_t full_mip_count(std::uint32_t w, std::uint32_t h) {
  std::uint32_t n = 1;
  for (std::uint32_t m = std::max(w, h); m > 1; m >>= 1) ++n;
  return n;
}

std::uint64_t declared_levels(const Texture& t) {
  switch (t.mipmaps) {
    case MipmapSource::none: return 1;
    case MipmapSource::generate: return full_mip_count(t.width, t.height);
    case MipmapSource::levels: return 1 + t.levels.size();
  }
  return 1;
}

std::uint64_t declared_texels(const Texture& t) {
  std::uint64_t total = 0;
  for (std::uint64_t l = 0; l < declared_levels(t); ++l)
    total += std::max<std::uint64_t>(1, t.width >> l) * std::max<std::uint64_t>(1, t.height >> l);
  return total;
}

Vec4 texel_id(TextureFormat f, std::uint32_t x, std::uint32_t y, std::uint32_t level) {
  if (f == TextureFormat::rgba32f) return {float(x), float(y), float(level), 1.0f};
  const std::uint32_t b = 16 * level + 4 * (x >> 8) + (y >> 8);
  return {float(x & 255) / 255.0f, float(y & 255) / 255.0f, float(b) / 255.0f, 1.0f};
}

std::optional<TexelId> decode_texel_id(TextureFormat f, const Vec4& v) {
  if (f == TextureFormat::rgba32f) {
    if (v[3] != 1.0f || v[0] < 0 || v[1] < 0 || v[2] < 0 || v[0] != std::floor(v[0]) || v[1] != std::floor(v[1]) ||
        v[2] != std::floor(v[2]))
      return std::nullopt;
    return TexelId{std::uint32_t(v[0]), std::uint32_t(v[1]), std::uint32_t(v[2])};
  }
  std::uint32_t k[4];
  for (int c = 0; c < 4; ++c) {
    const float s = v[c] * 255.0f;
    if (!(s >= 0 && s <= 255) || std::fabs(s - std::round(s)) > 1e-3f) return std::nullopt;
    k[c] = std::uint32_t(std::lround(s));
  }
  if (k[3] != 255) return std::nullopt;
  return TexelId{k[0] + 256 * ((k[2] >> 2) & 3), k[1] + 256 * (k[2] & 3), k[2] >> 4};
}

namespace {

MipLevel make_level(std::uint32_t w, std::uint32_t h) {
  MipLevel l;
  l.width = w;
  l.height = h;
  l.texels.resize(std::size_t(w) * h);
  return l;
}

MipLevel base_level(const Texture& t, const std::filesystem::path& base_dir) {
  MipLevel l = make_level(t.width, t.height);
  std::visit(
      [&](const auto& src) {
        using T = std::decay_t<decltype(src)>;
        if constexpr (std::is_same_v<T, Checker>) {
          for (std::uint32_t y = 0; y < t.height; ++y)
            for (std::uint32_t x = 0; x < t.width; ++x)
              l.texels[std::size_t(y) * t.width + x] = ((x / src.size + y / src.size) % 2 == 0) ? src.a : src.b;
        } else if constexpr (std::is_same_v<T, Gradient>) {
          const std::uint32_t n = src.axis == Axis::y ? t.height : t.width;
          for (std::uint32_t y = 0; y < t.height; ++y)
            for (std::uint32_t x = 0; x < t.width; ++x) {
              const std::uint32_t k = src.axis == Axis::y ? y : x;
              const float s = n > 1 ? float(k) / float(n - 1) : 0.0f;
              Vec4 v;
              for (int c = 0; c < 4; ++c) v[c] = src.from[c] + (src.to[c] - src.from[c]) * s;
              l.texels[std::size_t(y) * t.width + x] = v;
            }
        } else if constexpr (std::is_same_v<T, TexelIds>) {
          for (std::uint32_t y = 0; y < t.height; ++y)
            for (std::uint32_t x = 0; x < t.width; ++x)
              l.texels[std::size_t(y) * t.width + x] = texel_id(t.format, x, y, 0);
        } else if constexpr (std::is_same_v<T, TexelData>) {
          if (src.texels.size() != l.texels.size())
            throw TextureError("texture data has " + std::to_string(src.texels.size()) + " texels, expected " +
                               std::to_string(l.texels.size()));
          l.texels = src.texels;
        } else if constexpr (std::is_same_v<T, PassOutput>) {
          throw TextureError("the output of pass \"" + src.pass + "\" is known only once that pass has rendered");
        } else {
          image::RgbaImage img;
          try {
            img = image::read_rgba(base_dir / src.path, std::pair{t.width, t.height});
          } catch (const image::ImageError& e) {
            throw TextureError(e.what());
          }
          if (img.width != t.width || img.height != t.height)
            throw TextureError(src.path + ": image is " + std::to_string(img.width) + "x" + std::to_string(img.height) +
                               ", texture declares " + std::to_string(t.width) + "x" + std::to_string(t.height));
          for (std::size_t i = 0; i < l.texels.size(); ++i)
            for (int c = 0; c < 4; ++c) l.texels[i][c] = img.rgba[i * 4 + c];
        }
      },
      t.source);
  for (auto& v : l.texels)
    for (float& c : v) c = store_channel(t.format, c);
  return l;
}

MipLevel box_down(const MipLevel& a, TextureFormat f) {
  MipLevel l = make_level(std::max(1u, a.width / 2), std::max(1u, a.height / 2));
  for (std::uint32_t y = 0; y < l.height; ++y)
    for (std::uint32_t x = 0; x < l.width; ++x) {
      const std::uint32_t x0 = std::min(2 * x, a.width - 1), x1 = std::min(2 * x + 1, a.width - 1);
      const std::uint32_t y0 = std::min(2 * y, a.height - 1), y1 = std::min(2 * y + 1, a.height - 1);
      Vec4 v;
      for (int c = 0; c < 4; ++c) {
        const double sum = double(a.at(x0, y0)[c]) + a.at(x1, y0)[c] + a.at(x0, y1)[c] + a.at(x1, y1)[c];
        v[c] = store_channel(f, float(sum / 4.0));
      }
      l.texels[std::size_t(y) * l.width + x] = v;
    }
  return l;
}

}  // namespace

TextureImage build_texture(const Texture& t, const std::filesystem::path& base_dir) {
  if (t.width == 0 || t.height == 0) throw TextureError("texture has no size");
  TextureImage img;
  img.format = t.format;
  img.levels.push_back(base_level(t, base_dir));
  if (t.mipmaps == MipmapSource::generate) {
    const std::uint32_t n = full_mip_count(t.width, t.height);
    for (std::uint32_t lv = 1; lv < n; ++lv) {
      if (std::holds_alternative<TexelIds>(t.source)) {
        MipLevel l = make_level(std::max(1u, t.width >> lv), std::max(1u, t.height >> lv));
        for (std::uint32_t y = 0; y < l.height; ++y)
          for (std::uint32_t x = 0; x < l.width; ++x)
            l.texels[std::size_t(y) * l.width + x] = texel_id(t.format, x, y, lv);
        img.levels.push_back(std::move(l));
      } else {
        img.levels.push_back(box_down(img.levels.back(), t.format));
      }
    }
  } else if (t.mipmaps == MipmapSource::levels) {
    for (std::size_t i = 0; i < t.levels.size(); ++i) {
      const std::uint32_t lv = std::uint32_t(i + 1);
      MipLevel l = make_level(std::max(1u, t.width >> lv), std::max(1u, t.height >> lv));
      if (t.levels[i].texels.size() != l.texels.size())
        throw TextureError("mip level " + std::to_string(lv) + " has " + std::to_string(t.levels[i].texels.size()) +
                           " texels, expected " + std::to_string(l.texels.size()));
      l.texels = t.levels[i].texels;
      for (auto& v : l.texels)
        for (float& c : v) c = store_channel(t.format, c);
      img.levels.push_back(std::move(l));
    }
  }
  return img;
}

}  // namespace rasterproof::scene
