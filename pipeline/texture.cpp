#include "pipeline/texture.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace rasterproof::pipeline {

using scene::AddressMode;
using scene::Filter;
using scene::MipMode;

SamplerState make_sampler_state(const scene::Sampler& s, const SamplerFaults& f) {
  SamplerState st;
  st.address = s.address;
  if (f.clamp_edge_as_border)
    for (auto& a : st.address)
      if (a == AddressMode::clamp_to_edge) a = AddressMode::clamp_to_border;
  for (int c = 0; c < 4; ++c) st.border[c] = s.border[c];
  st.mag = s.mag;
  st.min = s.min;
  st.mip = s.mip;
  st.lod_bias = f.lod_bias_ignored ? 0.0 : std::clamp(double(s.lod_bias), -kMaxSamplerLodBias, kMaxSamplerLodBias);
  st.min_lod = s.min_lod;
  st.max_lod = s.max_lod;
  st.max_anisotropy = std::max(1.0, double(s.anisotropy));
  st.texel_offset = f.texel_center_missing ? 0.0 : 0.5;
  st.truncate_weights = f.bilinear_truncated_weights;
  st.mip_floor = f.mip_floor;
  st.mirror_off_by_one = f.mirror_off_by_one;
  st.wrap_in_float = f.wrap_precision_float;
  return st;
}

namespace {
std::int64_t floor_mod(std::int64_t a, std::int64_t m) {
  const std::int64_t r = a % m;
  return r < 0 ? r + m : r;
}
std::int64_t mirror(std::int64_t n, bool off_by_one) {
  if (n >= 0) return n;
  return off_by_one ? -n : -(1 + n);
}
// Texel coordinates beyond this are clamped before wrapping (they are far outside any texture
// and int64 arithmetic must not overflow); wrapping is periodic, so the period is kept.
constexpr double kMaxTexelCoord = 4.0e18;
std::int64_t to_index(double u) {
  if (!(u == u)) return 0;  // NaN
  return std::int64_t(std::clamp(std::floor(u), -kMaxTexelCoord, kMaxTexelCoord));
}
}  // namespace

std::int64_t wrap(AddressMode mode, std::int64_t i, std::int64_t size, bool off_by_one) {
  switch (mode) {
    case AddressMode::repeat: return floor_mod(i, size);
    case AddressMode::mirrored_repeat: {
      const std::int64_t r = (size - 1) - mirror(floor_mod(i, 2 * size) - size, off_by_one);
      return std::clamp<std::int64_t>(r, 0, size - 1);
    }
    case AddressMode::clamp_to_edge: return std::clamp<std::int64_t>(i, 0, size - 1);
    case AddressMode::clamp_to_border: return (i < 0 || i >= size) ? -1 : i;
    case AddressMode::mirror_clamp_to_edge: return std::clamp<std::int64_t>(mirror(i, off_by_one), 0, size - 1);
  }
  return 0;
}

namespace {

Vec4d fetch(const scene::MipLevel& l, const SamplerState& st, std::int64_t i, std::int64_t j) {
  const std::int64_t x = wrap(st.address[0], i, l.width, st.mirror_off_by_one);
  const std::int64_t y = wrap(st.address[1], j, l.height, st.mirror_off_by_one);
  if (x < 0 || y < 0) return st.border;
  const scene::Vec4& v = l.at(std::uint32_t(x), std::uint32_t(y));
  return {v[0], v[1], v[2], v[3]};
}

// The texel-space coordinate u = s * size of a normalised one on a level of `size` texels, in
// double (exact for float s and sizes up to 2^29). With the wrap-precision-float fault the
// product is rounded to float before wrapping, so a large |u| loses whole texels.
double texel_coord(double s, std::uint32_t size, AddressMode, bool in_float) {
  if (in_float) return double(float(s) * float(size));
  return s * double(size);
}

// Fixed-point split of x = u - offset at `bits` fraction bits: (integer part, fraction).
std::pair<std::int64_t, double> split(double x, int bits, bool truncate) {
  const double scale = std::ldexp(1.0, truncate ? 4 : bits);
  double q = truncate ? std::floor(x * scale) : std::floor(x * scale + 0.5);
  q = std::clamp(q, -kMaxTexelCoord, kMaxTexelCoord);
  const double xq = q / scale;
  const double i = std::floor(xq);
  return {std::int64_t(i), xq - i};
}

}  // namespace

Vec4d sample_level(const scene::TextureImage& img, std::size_t level, Filter filter, const SamplerState& st, double s,
                   double t) {
  const scene::MipLevel& l = img.levels[level];
  const double u = texel_coord(s, l.width, st.address[0], st.wrap_in_float);
  const double v = texel_coord(t, l.height, st.address[1], st.wrap_in_float);
  if (filter == Filter::nearest) return fetch(l, st, to_index(u), to_index(v));
  const double ux = std::isfinite(u) ? u : 0.0, vy = std::isfinite(v) ? v : 0.0;
  const auto [i0, a] = split(ux - st.texel_offset, st.subtexel_bits, st.truncate_weights);
  const auto [j0, b] = split(vy - st.texel_offset, st.subtexel_bits, st.truncate_weights);
  const Vec4d t00 = fetch(l, st, i0, j0), t10 = fetch(l, st, i0 + 1, j0);
  const Vec4d t01 = fetch(l, st, i0, j0 + 1), t11 = fetch(l, st, i0 + 1, j0 + 1);
  Vec4d r;
  for (int c = 0; c < 4; ++c)
    r[c] = (1 - a) * (1 - b) * t00[c] + a * (1 - b) * t10[c] + (1 - a) * b * t01[c] + a * b * t11[c];
  return r;
}

Lod compute_lod(const SamplerState& s, std::uint32_t w, std::uint32_t h, const Derivatives& d) {
  Lod out;
  const double mux = std::fabs(d.dsdx) * w, mvx = std::fabs(d.dtdx) * h;
  const double muy = std::fabs(d.dsdy) * w, mvy = std::fabs(d.dtdy) * h;
  const double rx = std::sqrt(mux * mux + mvx * mvx), ry = std::sqrt(muy * muy + mvy * mvy);
  out.major_x = rx >= ry;
  const double rmax = std::max(rx, ry), rmin = std::min(rx, ry);
  if (!std::isfinite(rmax)) {
    out.lambda = 1e300;  // an infinite footprint minifies fully
  } else if (rmax > 0) {
    if (s.max_anisotropy > 1) out.eta = rmin > 0 ? std::min(rmax / rmin, s.max_anisotropy) : s.max_anisotropy;
    out.taps = int(std::ceil(out.eta));
    out.lambda = std::log2(rmax / out.eta);
  }
  out.lambda = std::clamp(out.lambda + s.lod_bias, double(s.min_lod), double(s.max_lod));
  return out;
}

namespace {
Vec4d sample_at_lod(const scene::TextureImage& img, const SamplerState& st, double lambda, double s, double t) {
  if (lambda <= 0) return sample_level(img, 0, st.mag, st, s, t);
  const std::size_t q = img.levels.size() - 1;
  if (st.mip == MipMode::none || q == 0) return sample_level(img, 0, st.min, st, s, t);
  const double dp = std::clamp(lambda, 0.0, double(q));
  if (st.mip == MipMode::nearest) {
    const double d = st.mip_floor ? std::floor(dp) : std::ceil(dp + 0.5) - 1;
    return sample_level(img, std::size_t(std::clamp(d, 0.0, double(q))), st.min, st, s, t);
  }
  const std::size_t hi = std::size_t(std::floor(dp));
  const std::size_t lo = std::min(hi + 1, q);
  const double scale = std::ldexp(1.0, st.mipmap_bits);
  const double delta = std::floor((dp - double(hi)) * scale + 0.5) / scale;
  const Vec4d a = sample_level(img, hi, st.min, st, s, t);
  if (delta == 0) return a;
  const Vec4d b = sample_level(img, lo, st.min, st, s, t);
  Vec4d r;
  for (int c = 0; c < 4; ++c) r[c] = (1 - delta) * a[c] + delta * b[c];
  return r;
}
}  // namespace

Vec4d sample(const scene::TextureImage& img, const SamplerState& st, double s, double t, const Derivatives& d) {
  const Lod lod = compute_lod(st, img.levels[0].width, img.levels[0].height, d);
  if (lod.taps <= 1) return sample_at_lod(img, st, lod.lambda, s, t);
  const double ds = lod.major_x ? d.dsdx : d.dsdy, dt = lod.major_x ? d.dtdx : d.dtdy;
  Vec4d sum{0, 0, 0, 0};
  const int n = std::min(lod.taps, 16);
  for (int i = 1; i <= n; ++i) {
    const double k = -0.5 + double(i) / double(n + 1);
    const Vec4d v = sample_at_lod(img, st, lod.lambda, s + k * ds, t + k * dt);
    for (int c = 0; c < 4; ++c) sum[c] += v[c];
  }
  for (double& c : sum) c /= n;
  return sum;
}

std::array<double, 2> project(const ProjectorState& p, const std::array<double, 3>& in) {
  using scene::ProjectorType;
  if (p.type == ProjectorType::uv) return {in[0], in[1]};
  if (p.type == ProjectorType::cube) {
    const double rx = in[0], ry = in[1], rz = in[2];
    const double ax = std::fabs(rx), ay = std::fabs(ry), az = std::fabs(rz);
    int face;
    double sc, tc, ma;
    if (ax >= ay && ax >= az) {
      face = rx >= 0 ? 0 : 1, ma = ax, sc = rx >= 0 ? -rz : rz, tc = -ry;
    } else if (ay >= az) {
      face = ry >= 0 ? 2 : 3, ma = ay, sc = rx, tc = ry >= 0 ? rz : -rz;
    } else {
      face = rz >= 0 ? 4 : 5, ma = az, sc = rz >= 0 ? rx : -rx, tc = -ry;
    }
    if (p.cube_face_swap && face >= 4) face = 9 - face;
    if (!(ma > 0)) return {0, 0};
    const double fs = 0.5 * (sc / ma + 1), ft = 0.5 * (tc / ma + 1);
    return {(double(face) + fs) / 6.0, ft};
  }
  double a, b, c;
  switch (p.axis) {
    case scene::Axis::x: a = in[1], b = in[2], c = in[0]; break;
    case scene::Axis::y: a = in[2], b = in[0], c = in[1]; break;
    default: a = in[0], b = in[1], c = in[2];
  }
  if (p.type == ProjectorType::planar) return {a, b};
  if (p.type == ProjectorType::sphere_map) {
    // The sphere map of a direction (a, b, c) seen along c: m = 2 |(a, b, c + 1)|, (a / m + 1/2,
    // b / m + 1/2); (1/2, 1/2) where m = 0.
    const double m = 2 * std::sqrt(a * a + b * b + (c + 1) * (c + 1));
    if (!(m > 0)) return {0.5, 0.5};
    return {a / m + 0.5, b / m + 0.5};
  }
  double psi = std::atan2(b, a);
  if (psi < 0) psi += 2 * std::numbers::pi;
  const double s = psi / (2 * std::numbers::pi);
  if (p.type == ProjectorType::cylindrical) return {s, c};
  const double r = std::sqrt(a * a + b * b + c * c);
  const double theta = r > 0 ? std::acos(std::clamp(c / r, -1.0, 1.0)) : 0.0;
  return {s, (std::numbers::pi - theta) / std::numbers::pi};
}

Vec4d apply_texture_function(scene::TextureFunction f, const Vec4d& t, const Vec4d& c) {
  switch (f) {
    case scene::TextureFunction::replace: return t;
    case scene::TextureFunction::modulate: return {c[0] * t[0], c[1] * t[1], c[2] * t[2], c[3] * t[3]};
    case scene::TextureFunction::decal:
      return {c[0] * (1 - t[3]) + t[0] * t[3], c[1] * (1 - t[3]) + t[1] * t[3], c[2] * (1 - t[3]) + t[2] * t[3], c[3]};
    case scene::TextureFunction::add:
      return {std::min(1.0, c[0] + t[0]), std::min(1.0, c[1] + t[1]), std::min(1.0, c[2] + t[2]), c[3] * t[3]};
  }
  return c;
}

}  // namespace rasterproof::pipeline
