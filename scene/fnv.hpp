// FNV-1a, 64 bits: the digests of the goldens' reference images (gate/reference_images.hpp), of a
// fuzzing campaign's failure signatures (fuzz/campaign.hpp) and the names of the Vulkan target's
// cached SPIR-V (targets/vulkan_disk_cache.hpp). A change detector and a file name, not a
// cryptographic hash.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace rasterproof {

struct Fnv1a {
  std::uint64_t h = 0xcbf29ce484222325ull;
  void bytes(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 0x100000001b3ull;
  }
  template <class T>
  void value(T v) {
    bytes(&v, sizeof v);
  }
};

// 16 lowercase hex digits.
inline std::string hex_digest(std::uint64_t v) {
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(v));
  return b;
}

inline std::string hex_digest(std::string_view s) {
  Fnv1a f;
  f.bytes(s.data(), s.size());
  return hex_digest(f.h);
}

}  // namespace rasterproof
