// Texturing stage: projector, corresponder (wrapping), obtain value (filtering, mipmapping),
// texture functions — the seeds' texturing pipeline with Vulkan's texel rules.
//
// Implements:
// - projectors (the parameter-space (s,t) of a fragment): `uv` (the interpolated attribute),
//   and, from an object-space position or normal p = (a, b, c) with c along the projector axis
//   (axis z: (x, y, z); y: (z, x, y); x: (y, z, x)): planar (s, t) = (a, b); cylindrical
//   s = psi / 2pi, t = c; spherical s = psi / 2pi, t = (pi - theta) / pi (seed 000), psi =
//   atan2(b, a) in [0, 2pi), theta = acos(c / |p|); cube: Vulkan's face selection
//   (textures.adoc §Cube Map Face Selection, ties to x then y then z) onto a 2-D texture that
//   holds the six faces side by side in Vulkan's order +X, -X, +Y, -Y, +Z, -Z.
// - wrapping on integer texel coordinates exactly as textures.adoc §Wrapping Operation:
//   repeat, mirrored_repeat, clamp_to_edge, clamp_to_border (border colour), mirror_clamp_to_edge.
// - obtain value: nearest i = floor(u); linear i0 = floor(u - 1/2), alpha = frac(u - 1/2), with
//   u - 1/2 rounded to nearest on a grid of 2^-subtexel_bits (subTexelPrecisionBits, 8 here);
//   bilinear tau = sum w_i w_j tau_ij (§Texel Linear Filtering).
// - LOD (§Scale Factor Operation, §LOD Operation): from the screen-space derivatives of (s, t)
//   (the fragment stage takes them from 2x2 quads), m_ux = |ds/dx| w_base etc., rho_x =
//   sqrt(m_ux^2 + m_vx^2) (OpenGL's form, inside the spec's bounds), rho_y likewise; eta =
//   min(rho_max / rho_min, max anisotropy) when anisotropy > 1 (eta = 1 when rho_max = 0, and
//   the maximum when only rho_min = 0), lambda_base = log2(rho_max / eta), lambda = clamp(
//   lambda_base + clamp(lod_bias, +-16), min_lod, max_lod); lambda <= 0 magnifies, > 0 minifies.
// - mip selection (§Texel Mipmap Filtering): none: level 0; nearest: d = ceil(d' + 1/2) - 1 with
//   d' = clamp(lambda, 0, q); linear: d_hi = floor(d'), d_lo = min(d_hi + 1, q), delta = frac
//   rounded to 2^-mipmap_bits (mipmapPrecisionBits), tau = (1 - delta) tau_hi + delta tau_lo.
// - anisotropic filtering: the spec's example (§Texel Anisotropic Filtering): N = ceil(eta)
//   taps at (s, t) + (-1/2 + i/(N+1)) * d(s, t) along the major axis, i = 1..N, each filtered
//   with lambda, averaged. The footprint is the derivative of the major axis (rho_x >= rho_y:
//   x). Loose but within the spec, which leaves the scheme to the implementation.
// - texture functions (fixed function, RGBA): replace C = Ct, A = At; modulate C = Cf Ct,
//   A = Af At; decal C = Cf (1 - At) + Ct At, A = Af; add C = Cf + Ct, A = Af At.
// Faults (resolved into SamplerState; sample() takes the resolved values): mirror-off-by-one,
// clamp-edge-as-border, texel-center-missing, bilinear-truncated-weights, lod-bias-ignored,
// mip-floor, cube-face-swap, wrap-precision-float.
//
// Does not implement: 1-D, 3-D, array and real cube images (the cube projector maps into a 2-D
// strip), compressed or sRGB formats, depth compare, gather, explicit LOD or gradients from the
// scene, seamless cube filtering.
#pragma once

#include <array>
#include <cstdint>

#include "scene/scene.hpp"
#include "scene/texture.hpp"

namespace rasterproof::pipeline {

inline constexpr int kSubTexelBits = 8;           // subTexelPrecisionBits of the reference
inline constexpr int kMipmapBits = 8;             // mipmapPrecisionBits of the reference
inline constexpr double kMaxSamplerLodBias = 16;  // maxSamplerLodBias of the reference

using Vec4d = std::array<double, 4>;

struct SamplerState {
  std::array<scene::AddressMode, 2> address{scene::AddressMode::repeat, scene::AddressMode::repeat};
  Vec4d border{0, 0, 0, 1};
  scene::Filter mag = scene::Filter::nearest, min = scene::Filter::nearest;
  scene::MipMode mip = scene::MipMode::none;
  double lod_bias = 0, min_lod = 0, max_lod = 1000;
  double max_anisotropy = 1;
  int subtexel_bits = kSubTexelBits;
  int mipmap_bits = kMipmapBits;
  // faults, resolved
  double texel_offset = 0.5;      // texel-center-missing: 0
  bool truncate_weights = false;  // bilinear-truncated-weights: alpha truncated to 4 bits
  bool mip_floor = false;         // mip-floor: d = floor(d')
  bool mirror_off_by_one = false;
  bool wrap_in_float = false;  // wrap-precision-float: u = s * size rounded to float
};

struct SamplerFaults {
  bool mirror_off_by_one = false, clamp_edge_as_border = false, texel_center_missing = false;
  bool bilinear_truncated_weights = false, lod_bias_ignored = false, mip_floor = false;
  bool wrap_precision_float = false;
};

SamplerState make_sampler_state(const scene::Sampler& s, const SamplerFaults& f = {});

// Texel index after wrapping, or -1 for the border (clamp_to_border outside [0, size)).
std::int64_t wrap(scene::AddressMode mode, std::int64_t i, std::int64_t size, bool mirror_off_by_one = false);

struct Derivatives {
  double dsdx = 0, dtdx = 0, dsdy = 0, dtdy = 0;
};

struct Lod {
  double lambda = -1e300;  // -inf-like when the footprint is empty
  double eta = 1;
  int taps = 1;
  bool major_x = true;
};
Lod compute_lod(const SamplerState& s, std::uint32_t base_width, std::uint32_t base_height, const Derivatives& d);

// Filters one level at (s, t) (normalised coordinates).
Vec4d sample_level(const scene::TextureImage& img, std::size_t level, scene::Filter filter, const SamplerState& st,
                   double s, double t);
// The whole sampling operation: LOD, mip selection, filtering, anisotropy.
Vec4d sample(const scene::TextureImage& img, const SamplerState& st, double s, double t, const Derivatives& d);

struct ProjectorState {
  scene::ProjectorType type = scene::ProjectorType::uv;
  scene::Axis axis = scene::Axis::z;
  bool cube_face_swap = false;  // fault: +Z and -Z faces exchanged
};
// (s, t) from a projector input (object position or normal, or a reflection vector). For `uv`
// returns (p[0], p[1]); `sphere_map`: (a / m + 1/2, b / m + 1/2) with m = 2 |(a, b, c + 1)| of
// the input in the axis's order (a, b, c) (c the viewing axis).
std::array<double, 2> project(const ProjectorState& p, const std::array<double, 3>& in);

Vec4d apply_texture_function(scene::TextureFunction f, const Vec4d& tex, const Vec4d& frag);

}  // namespace rasterproof::pipeline
