// Multisampled framebuffers (multisample.hpp).
#include "scene/multisample.hpp"

namespace rasterproof::scene {

namespace {

constexpr std::array<std::array<float, 2>, 1> k1{{{0.5f, 0.5f}}};
constexpr std::array<std::array<float, 2>, 2> k2{{{0.75f, 0.75f}, {0.25f, 0.25f}}};
constexpr std::array<std::array<float, 2>, 4> k4{
    {{0.375f, 0.125f}, {0.875f, 0.375f}, {0.125f, 0.625f}, {0.625f, 0.875f}}};
constexpr std::array<std::array<float, 2>, 8> k8{{{0.5625f, 0.3125f},
                                                  {0.4375f, 0.6875f},
                                                  {0.8125f, 0.5625f},
                                                  {0.3125f, 0.1875f},
                                                  {0.1875f, 0.8125f},
                                                  {0.0625f, 0.4375f},
                                                  {0.6875f, 0.9375f},
                                                  {0.9375f, 0.0625f}}};

}  // namespace

std::span<const std::array<float, 2>> standard_sample_locations(std::uint32_t samples) {
  switch (samples) {
    case 1: return k1;
    case 2: return k2;
    case 4: return k4;
    case 8: return k8;
    default: return {};
  }
}

Scene sample_stage(const Scene& s, std::array<float, 2> where) {
  Scene out = s;
  Viewport vp = effective_viewport(s);
  vp.x += 0.5f - where[0];
  vp.y += 0.5f - where[1];
  out.viewport = vp;
  out.framebuffer.samples = 1;
  return out;
}

}  // namespace rasterproof::scene
