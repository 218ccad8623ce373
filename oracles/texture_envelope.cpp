#include "oracles/texture_envelope.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "oracles/profile.hpp"

namespace rasterproof::oracles {

namespace {

std::array<Iv, 4> point4(const scene::Vec4& v) {
  return {Iv(double(v[0])), Iv(double(v[1])), Iv(double(v[2])), Iv(double(v[3]))};
}
void hull4(std::array<Iv, 4>& a, const std::array<Iv, 4>& b, bool& any) {
  for (int c = 0; c < 4; ++c) a[std::size_t(c)] = any ? hull(a[std::size_t(c)], b[std::size_t(c)]) : b[std::size_t(c)];
  any = true;
}

std::int64_t floor_mod(std::int64_t a, std::int64_t m) {
  const std::int64_t r = a % m;
  return r < 0 ? r + m : r;
}
std::int64_t mirror(std::int64_t n) { return n >= 0 ? n : -(1 + n); }

}  // namespace

std::int64_t wrap_index(scene::AddressMode mode, std::int64_t i, std::int64_t size) {
  switch (mode) {
    case scene::AddressMode::repeat: return floor_mod(i, size);
    case scene::AddressMode::mirrored_repeat:
      return std::clamp<std::int64_t>((size - 1) - mirror(floor_mod(i, 2 * size) - size), 0, size - 1);
    case scene::AddressMode::clamp_to_edge: return std::clamp<std::int64_t>(i, 0, size - 1);
    case scene::AddressMode::clamp_to_border: return (i < 0 || i >= size) ? -1 : i;
    case scene::AddressMode::mirror_clamp_to_edge: return std::clamp<std::int64_t>(mirror(i), 0, size - 1);
  }
  return 0;
}

std::optional<TextureDraw> prepare_texture(const scene::Scene& s, const scene::TextureBinding& b) {
  const auto ti = s.textures.find(b.texture);
  const auto si = s.samplers.find(b.sampler);
  if (ti == s.textures.end() || si == s.samplers.end()) return std::nullopt;
  TextureDraw td;
  try {
    td.img = scene::build_texture(ti->second, std::filesystem::path(s.base_dir));
  } catch (...) {
    return std::nullopt;
  }
  if (td.img.levels.empty()) return std::nullopt;
  td.sampler = si->second;
  const scene::Sampler& sm = td.sampler;
  const int q = int(td.img.levels.size()) - 1;
  if (sm.mip != scene::MipMode::none && q > 0) {
    const double mn = std::isfinite(sm.min_lod) ? double(sm.min_lod) : 0.0;
    const double mx = std::isfinite(sm.max_lod) ? double(sm.max_lod) : double(q);
    td.level_lo = int(std::clamp(std::floor(mn) - 1, 0.0, double(q)));
    td.level_hi = int(std::clamp(std::ceil(mx) + 1, 0.0, double(q)));
    if (!(mn == mn) || !(mx == mx) || mx < mn) td.level_lo = 0, td.level_hi = q;
  }
  td.border = sm.address[0] == scene::AddressMode::clamp_to_border ||
              sm.address[1] == scene::AddressMode::clamp_to_border;
  td.level_hull.resize(td.img.levels.size());
  for (std::size_t l = 0; l < td.img.levels.size(); ++l) {
    bool any = false;
    for (const scene::Vec4& v : td.img.levels[l].texels) hull4(td.level_hull[l], point4(v), any);
    if (td.border) hull4(td.level_hull[l], point4(sm.border), any);
    if (!any) return std::nullopt;
    for (const Iv& c : td.level_hull[l])
      if (!c.finite()) return std::nullopt;
  }
  td.hull = td.level_hull[0];
  bool any = true;
  for (int l = std::max(td.level_lo, 1); l <= td.level_hi; ++l) hull4(td.hull, td.level_hull[std::size_t(l)], any);
  for (Iv& c : td.hull) c = widen(c, kFilterSlack);
  return td;
}

std::optional<std::array<Iv, 4>> texel_hull(const scene::Scene& s, const scene::TextureBinding& b) {
  const auto td = prepare_texture(s, b);
  if (!td) return std::nullopt;
  return td->hull;
}

namespace {

constexpr int kMaxCandidates = 4;
constexpr double kMaxIndex = 1e15;  // beyond: the level's hull

// The texel (or border) value at integer indices of a level.
std::array<Iv, 4> fetch(const TextureDraw& td, const scene::MipLevel& l, std::int64_t i, std::int64_t j) {
  const std::int64_t x = wrap_index(td.sampler.address[0], i, l.width);
  const std::int64_t y = wrap_index(td.sampler.address[1], j, l.height);
  if (x < 0 || y < 0) return point4(td.sampler.border);
  return point4(l.at(std::uint32_t(x), std::uint32_t(y)));
}

// u = s * size, widened by the coordinate error; false when not usable (NaN, huge).
bool texel_coord(Iv s, std::uint32_t size, const PrecisionProfile& p, Iv& u) {
  if (!s.finite()) return false;
  u = s * Iv(double(size));
  u = widen(u, p.texcoord_rel_error * u.mag() + 0x1p-60);
  return u.finite() && u.mag() < kMaxIndex;
}

std::array<Iv, 4> level_envelope(const TextureDraw& td, std::size_t level, scene::Filter f, Iv s, Iv t,
                                 const PrecisionProfile& p) {
  const scene::MipLevel& l = td.img.levels[level];
  Iv u, v;
  if (!texel_coord(s, l.width, p, u) || !texel_coord(t, l.height, p, v)) return td.level_hull[level];
  std::array<Iv, 4> r;
  bool any = false;
  if (f == scene::Filter::nearest) {
    // A device may quantise u to subtexel_bits before the floor (the spec profile); the
    // reference floors the double u.
    if (!p.subtexel_nearest) u = widen(u, std::ldexp(1.0, -p.subtexel_bits)), v = widen(v, std::ldexp(1.0, -p.subtexel_bits));
    const double i0 = std::floor(u.lo), i1 = std::floor(u.hi), j0 = std::floor(v.lo), j1 = std::floor(v.hi);
    if (i1 - i0 >= kMaxCandidates || j1 - j0 >= kMaxCandidates) return td.level_hull[level];
    for (double i = i0; i <= i1; ++i)
      for (double j = j0; j <= j1; ++j) hull4(r, fetch(td, l, std::int64_t(i), std::int64_t(j)), any);
    return r;
  }
  // Linear: u' = u - 1/2 quantised to subtexel_bits (either neighbour, or nearest).
  const double q = std::ldexp(1.0, -p.subtexel_bits) * (p.subtexel_nearest ? 0.5 : 1.0);
  const Iv up = widen(u - Iv(0.5), q), vp = widen(v - Iv(0.5), q);
  const double i0 = std::floor(up.lo), i1 = std::floor(up.hi), j0 = std::floor(vp.lo), j1 = std::floor(vp.hi);
  if (i1 - i0 >= kMaxCandidates || j1 - j0 >= kMaxCandidates) return td.level_hull[level];
  for (double i = i0; i <= i1; ++i) {
    const double alo = std::clamp((up - Iv(i)).lo, 0.0, 1.0), ahi = std::clamp((up - Iv(i)).hi, 0.0, 1.0);
    const auto A = std::array<double, 2>{alo, ahi};
    for (double j = j0; j <= j1; ++j) {
      const double blo = std::clamp((vp - Iv(j)).lo, 0.0, 1.0), bhi = std::clamp((vp - Iv(j)).hi, 0.0, 1.0);
      const auto B = std::array<double, 2>{blo, bhi};
      const auto t00 = fetch(td, l, std::int64_t(i), std::int64_t(j));
      const auto t10 = fetch(td, l, std::int64_t(i) + 1, std::int64_t(j));
      const auto t01 = fetch(td, l, std::int64_t(i), std::int64_t(j) + 1);
      const auto t11 = fetch(td, l, std::int64_t(i) + 1, std::int64_t(j) + 1);
      // Bilinear in (a, b): extremes at the corners of the weight box.
      for (double a : A)
        for (double b : B) {
          std::array<Iv, 4> c;
          for (std::size_t k = 0; k < 4; ++k)
            c[k] = (Iv(1) - Iv(a)) * (Iv(1) - Iv(b)) * t00[k] + Iv(a) * (Iv(1) - Iv(b)) * t10[k] +
                   (Iv(1) - Iv(a)) * Iv(b) * t01[k] + Iv(a) * Iv(b) * t11[k];
          hull4(r, c, any);
        }
    }
  }
  return r;
}

}  // namespace

std::array<Iv, 4> sample_envelope(const TextureDraw& td, Iv s, Iv t, const PrecisionProfile& p) {
  const scene::Sampler& sm = td.sampler;
  if (sm.anisotropy > 1) return td.hull;
  std::array<Iv, 4> r;
  bool any = false;
  // Level 0: magnification (mag filter), or minification at level 0 (min filter).
  hull4(r, level_envelope(td, 0, sm.mag, s, t, p), any);
  if (sm.min != sm.mag) hull4(r, level_envelope(td, 0, sm.min, s, t, p), any);
  for (int l = std::max(td.level_lo, 1); l <= td.level_hi; ++l)
    hull4(r, level_envelope(td, std::size_t(l), sm.min, s, t, p), any);
  for (Iv& c : r) c = widen(c, kFilterSlack);
  return r;
}

std::array<Iv, 4> apply_texture_function_iv(scene::TextureFunction f, const std::array<Iv, 4>& t,
                                            const std::array<Iv, 4>& c) {
  std::array<Iv, 4> r;
  switch (f) {
    case scene::TextureFunction::replace: return t;
    case scene::TextureFunction::modulate:
      for (std::size_t k = 0; k < 4; ++k) r[k] = c[k] * t[k];
      return r;
    case scene::TextureFunction::decal:
      for (std::size_t k = 0; k < 3; ++k) r[k] = c[k] * (Iv(1) - t[3]) + t[k] * t[3];
      r[3] = c[3];
      return r;
    case scene::TextureFunction::add:
      for (std::size_t k = 0; k < 3; ++k) r[k] = min(Iv(1), c[k] + t[k]);
      r[3] = c[3] * t[3];
      return r;
  }
  return c;
}

}  // namespace rasterproof::oracles
