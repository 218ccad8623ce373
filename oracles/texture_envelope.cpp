#include "oracles/texture_envelope.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "oracles/lighting.hpp"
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

namespace {

// A pass's output as an image: the texels' intervals per level, their midpoints as the levels
// (their sizes for every step that reads one); false when the pass's texels are not known. A
// generated chain (mipmaps generate) is the texture's own box filter and storage rounding of the
// lower ends and of the upper ends: each level is monotone in the level above it.
bool pass_image(const scene::Texture& t, const scene::PassOutput& po, const PassTexels* passes, TextureDraw& td) {
  if (!passes) return false;
  const auto it = passes->find(po.pass);
  if (it == passes->end()) return false;
  const std::vector<std::array<Iv, 4>>& texels =
      po.aspect == scene::PassAspect::depth ? it->second.depth : it->second.color;
  if (texels.size() != std::size_t(t.width) * t.height) return false;
  scene::Texture lo = t, hi = t;
  scene::TexelData dlo, dhi;
  for (const auto& v : texels) {
    dlo.texels.push_back({float(v[0].lo), float(v[1].lo), float(v[2].lo), float(v[3].lo)});
    dhi.texels.push_back({float(v[0].hi), float(v[1].hi), float(v[2].hi), float(v[3].hi)});
    for (const Iv& c : v)
      if (!c.finite()) return false;
  }
  lo.source = std::move(dlo), hi.source = std::move(dhi);
  scene::TextureImage ilo, ihi;
  try {
    ilo = scene::build_texture(lo, {}), ihi = scene::build_texture(hi, {});
  } catch (...) {
    return false;
  }
  td.img = ilo;
  td.iv_levels.resize(ilo.levels.size());
  for (std::size_t l = 0; l < ilo.levels.size(); ++l) {
    auto& out = td.iv_levels[l];
    for (std::size_t k = 0; k < ilo.levels[l].texels.size(); ++k) {
      std::array<Iv, 4> v;
      for (std::size_t c = 0; c < 4; ++c)
        v[c] = l == 0 ? texels[k][c] : hull(Iv(ilo.levels[l].texels[k][c]), Iv(ihi.levels[l].texels[k][c]));
      out.push_back(v);
      for (std::size_t c = 0; c < 4; ++c) td.img.levels[l].texels[k][c] = float(v[c].mid());
    }
  }
  return true;
}

}  // namespace

std::optional<TextureDraw> prepare_texture(const scene::Scene& s, const scene::TextureBinding& b,
                                           const PassTexels* passes) {
  const auto ti = s.textures.find(b.texture);
  const auto si = s.samplers.find(b.sampler);
  if (ti == s.textures.end() || si == s.samplers.end()) return std::nullopt;
  TextureDraw td;
  if (const auto* po = std::get_if<scene::PassOutput>(&ti->second.source)) {
    if (!pass_image(ti->second, *po, passes, td)) return std::nullopt;
  } else {
    try {
      td.img = scene::build_texture(ti->second, std::filesystem::path(s.base_dir));
    } catch (...) {
      return std::nullopt;
    }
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
  td.border =
      sm.address[0] == scene::AddressMode::clamp_to_border || sm.address[1] == scene::AddressMode::clamp_to_border;
  td.level_hull.resize(td.img.levels.size());
  for (std::size_t l = 0; l < td.img.levels.size(); ++l) {
    bool any = false;
    if (l < td.iv_levels.size())
      for (const auto& v : td.iv_levels[l]) hull4(td.level_hull[l], v, any);
    else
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
  // Anisotropic sampling: "the particular scheme for anisotropic texture filtering is
  // implementation-dependent" (textures.adoc §Texel Anisotropic Filtering, docs/spec-rules.md §8), so
  // nothing but the format bounds the result: [0, 1] for UNORM8, any value for float textures.
  // Not a convex combination of the texels on lavapipe (EWA: a constant 0.5 texture filtered to
  // 1, docs/tolerances.md).
  if (sm.anisotropy > 1)
    for (Iv& c : td.hull) c = ti->second.format == scene::TextureFormat::rgba8 ? Iv(0, 1) : Iv::entire();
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
  // A pass's output: its texel intervals.
  if (!td.iv_levels.empty()) {
    const std::size_t level = std::size_t(&l - td.img.levels.data());
    return td.iv_levels[level][std::size_t(y) * l.width + std::size_t(x)];
  }
  return point4(l.at(std::uint32_t(x), std::uint32_t(y)));
}

// u = s * size, widened by the coordinate error; false when not usable (NaN, huge).
bool texel_coord(Iv s, std::uint32_t size, const PrecisionProfile& p, Iv& u) {
  if (!s.finite()) return false;
  u = s * Iv(double(size));
  u = widen(u, p.texcoord_rel_error * u.mag() + 0x1p-60);
  return u.finite() && u.mag() < kMaxIndex;
}

// x quantised to the 2^-bits grid, as an interval of grid values: either neighbour of every
// value in x (a device's rounding unknown: floor or ceil), or the nearest one (ties both ways).
Iv quantise(Iv x, int bits, bool nearest) {
  const double N = std::ldexp(1.0, bits);
  if (nearest) return Iv(std::ceil(x.lo * N - 0.5) / N, std::floor(x.hi * N + 0.5) / N);
  return Iv(std::floor(x.lo * N) / N, std::ceil(x.hi * N) / N);
}

// Under the emulation of softpipe-mirror-repeat-texel-centre (PrecisionProfile::
// defect_mirror_texel_centre): on a mirrored_repeat axis, where u' = u - 1/2 may be an integer k in
// an odd period (k div size odd), softpipe gives all the weight to the index k - 1 (the next
// texel in the mirrored direction); the other axis blends as usual over its candidates.
void mirror_centre_readings(const TextureDraw& td, const scene::MipLevel& l, Iv up, Iv vp, double i0, double i1,
                            double j0, double j1, std::array<Iv, 4>& r, std::array<Iv, 4>& texels, bool& any,
                            bool& any_texel) {
  for (int axis = 0; axis < 2; ++axis) {
    if (td.sampler.address[std::size_t(axis)] != scene::AddressMode::mirrored_repeat) continue;
    const Iv c = axis == 0 ? up : vp;
    const double last = axis == 0 ? i1 : j1, o0 = axis == 0 ? j0 : i0, o1 = axis == 0 ? j1 : i1;
    const std::int64_t size = axis == 0 ? l.width : l.height;
    for (double k = std::ceil(c.lo); k <= c.hi && k <= last + 1; ++k) {
      if (floor_mod(std::int64_t(k), 2 * size) < size) continue;  // an even period
      for (double o = o0; o <= o1 + 1; ++o) {
        const std::int64_t mk = std::int64_t(k) - 1, ok = std::int64_t(o);
        const auto t = axis == 0 ? fetch(td, l, mk, ok) : fetch(td, l, ok, mk);
        hull4(r, t, any), hull4(texels, t, any_texel);
      }
    }
  }
}

// The values one level's filter may return at (s, t): nearest the candidate texels themselves,
// linear the bilinear blends over the weight box (unwidened: sample_envelope adds the filter
// arithmetic's slack). `texels` gains the hull of every texel the filter may read.
std::array<Iv, 4> level_envelope(const TextureDraw& td, std::size_t level, scene::Filter f, Iv s, Iv t,
                                 const PrecisionProfile& p, std::array<Iv, 4>& texels, bool& any_texel,
                                 TexelCandidates* cands) {
  const scene::MipLevel& l = td.img.levels[level];
  Iv u, v;
  if (!texel_coord(s, l.width, p, u) || !texel_coord(t, l.height, p, v)) {
    hull4(texels, td.level_hull[level], any_texel);
    if (cands) cands->discrete = false;
    return td.level_hull[level];
  }
  std::array<Iv, 4> r;
  bool any = false;
  if (f == scene::Filter::nearest) {
    // A device may quantise u to subtexel_bits before the floor (the spec profile); the
    // reference floors the double u.
    if (!p.subtexel_nearest) u = quantise(u, p.subtexel_bits, false), v = quantise(v, p.subtexel_bits, false);
    const double i0 = std::floor(u.lo), i1 = std::floor(u.hi), j0 = std::floor(v.lo), j1 = std::floor(v.hi);
    if (i1 - i0 >= kMaxCandidates || j1 - j0 >= kMaxCandidates) {
      hull4(texels, td.level_hull[level], any_texel);
      if (cands) cands->discrete = false;
      return td.level_hull[level];
    }
    for (double i = i0; i <= i1; ++i)
      for (double j = j0; j <= j1; ++j) {
        const auto texel = fetch(td, l, std::int64_t(i), std::int64_t(j));
        hull4(r, texel, any);
        if (cands) cands->add(texel);
      }
    hull4(texels, r, any_texel);
    return r;
  }
  if (cands) cands->discrete = false;  // a blend of texels
  // Linear: u' = u - 1/2 quantised to subtexel_bits (either neighbour, or nearest).
  const Iv up = quantise(u - Iv(0.5), p.subtexel_bits, p.subtexel_nearest);
  const Iv vp = quantise(v - Iv(0.5), p.subtexel_bits, p.subtexel_nearest);
  const double i0 = std::floor(up.lo), i1 = std::floor(up.hi), j0 = std::floor(vp.lo), j1 = std::floor(vp.hi);
  if (i1 - i0 >= kMaxCandidates || j1 - j0 >= kMaxCandidates) {
    hull4(texels, td.level_hull[level], any_texel);
    return td.level_hull[level];
  }
  const bool intervals = !td.iv_levels.empty();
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
      for (const auto& tx : {t00, t10, t01, t11}) hull4(texels, tx, any_texel);
      // Bilinear in (a, b): extremes at the corners of the weight box (a degenerate side once),
      // each blend in plain doubles: with a, b in [0, 1], the seven roundings of
      // the weights and the four-term sum err by less than 8 2^-53 of sum |w t|; widened by 2^-48
      // of it (kFilterSlack, far larger, follows in sample_envelope).
      for (int ia = 0; ia < (alo == ahi ? 1 : 2); ++ia)
        for (int ib = 0; ib < (blo == bhi ? 1 : 2); ++ib) {
          const double a = A[std::size_t(ia)], b = B[std::size_t(ib)];
          const double w00 = (1 - a) * (1 - b), w10 = a * (1 - b), w01 = (1 - a) * b, w11 = a * b;
          // Interval texels (a pass's output): the weights are >= 0, so the blend of the lower
          // ends bounds it below and of the upper ends above; point texels blend once.
          std::array<Iv, 4> c;
          for (std::size_t k = 0; k < 4; ++k) {
            const auto blend = [&](double a00, double a10, double a01, double a11, double& e) {
              const double p00 = w00 * a00, p10 = w10 * a10, p01 = w01 * a01, p11 = w11 * a11;
              e = 0x1p-48 * (std::abs(p00) + std::abs(p10) + std::abs(p01) + std::abs(p11)) + 0x1p-1000;
              return (p00 + p10) + (p01 + p11);
            };
            double elo = 0, ehi = 0;
            const double lo = blend(t00[k].lo, t10[k].lo, t01[k].lo, t11[k].lo, elo);
            const double hi = intervals ? blend(t00[k].hi, t10[k].hi, t01[k].hi, t11[k].hi, ehi) : lo;
            if (!intervals) ehi = elo;
            c[k] = std::isfinite(lo) && std::isfinite(hi) && std::isfinite(elo) && std::isfinite(ehi)
                       ? Iv(lo - elo, hi + ehi)
                       : Iv::entire();
          }
          hull4(r, c, any);
        }
    }
  }
  if (p.defect_mirror_texel_centre) mirror_centre_readings(td, l, up, vp, i0, i1, j0, j1, r, texels, any, any_texel);
  return r;
}

}  // namespace

namespace {

// [lo, hi] clamped to [a, b] (a <= b).
Iv clamp_to(Iv v, double a, double b) { return {std::clamp(v.lo, a, b), std::clamp(v.hi, a, b)}; }

// The sampler's [min_lod, max_lod], or false when lambda is undefined (NaN, min > max).
bool lod_range(const TextureDraw& td, double& mn, double& mx) {
  mn = double(td.sampler.min_lod), mx = double(td.sampler.max_lod);
  if (!(mn == mn) || !(mx == mx) || mx < mn) return false;
  return true;
}

// lambda' clamped to the sampler's range; `mip: none` also as the Vulkan target's sampler
// (maxLod and minLod at most 0.25, docs/decisions.md): only lambda's sign matters there.
Iv clamp_lambda(const TextureDraw& td, Iv l) {
  double mn, mx;
  if (!lod_range(td, mn, mx)) return Iv::entire();
  Iv r = clamp_to(l, mn, mx);
  if (td.sampler.mip == scene::MipMode::none) r = hull(r, clamp_to(l, std::min(mn, 0.25), std::min(mx, 0.25)));
  return r;
}

}  // namespace

Iv lod_interval(const TextureDraw& td, const TexDerivatives& d, const PrecisionProfile& p) {
  const double W = td.img.levels[0].width, H = td.img.levels[0].height;
  const Iv mux = abs(d.dsdx) * Iv(W), mvx = abs(d.dtdx) * Iv(H);
  const Iv muy = abs(d.dsdy) * Iv(W), mvy = abs(d.dtdy) * Iv(H);
  for (const Iv& m : {mux, mvx, muy, mvy})
    if (!(m.lo <= m.hi) || std::isnan(m.lo) || std::isnan(m.hi)) return Iv::entire();
  const auto rho = [&](Iv mu, Iv mv) {
    if (p.rho_euclidean) return sqrt(mu * mu + mv * mv);
    // Any continuous f monotonic in each m within the spec's bounds (docs/spec-rules.md §8).
    return Iv(std::max(mu.lo, mv.lo), (Iv(up(std::sqrt(2.0))) * (Iv(mu.hi) + Iv(mv.hi))).hi);
  };
  const Iv rmax = max(rho(mux, mvx), rho(muy, mvy));
  constexpr double kLog2Floor = -100;  // lambda_base of a zero footprint, at most
  const double err = p.lod_abs_error + 0x1p-40;
  const double lo = rmax.lo > 0 ? std::log2(rmax.lo) - err : -INFINITY;
  const double hi = !(rmax.hi < INFINITY) ? INFINITY
                    : rmax.hi > 0         ? std::max(std::log2(rmax.hi), kLog2Floor) + err
                                          : kLog2Floor + err;
  // The bias, clamped by the device's maxSamplerLodBias M (any M in the profile's range).
  const double b = double(td.sampler.lod_bias);
  if (!(b == b)) return Iv::entire();
  const Iv bias = hull(Iv(std::clamp(b, -p.max_lod_bias_lo, p.max_lod_bias_lo)),
                       Iv(std::clamp(b, -p.max_lod_bias_hi, p.max_lod_bias_hi)));
  return clamp_lambda(td, Iv(lo, hi) + bias);
}

LevelChoice lod_levels(const TextureDraw& td, Iv lambda, const PrecisionProfile& p) {
  LevelChoice c;
  const int q = int(td.img.levels.size()) - 1;
  if (td.sampler.mip == scene::MipMode::none || q == 0) return c;
  const Iv dp = clamp_to(lambda, 0, double(q));
  if (td.sampler.mip == scene::MipMode::nearest) {
    // ceil(d' + 1/2) - 1 (preferred) or floor(d' + 1/2) (allowed).
    c.lo = int(std::clamp(std::ceil(dp.lo + 0.5) - 1, 0.0, double(q)));
    c.hi = int(std::clamp(std::floor(dp.hi + 0.5), 0.0, double(q)));
    return c;
  }
  const double k0 = std::floor(dp.lo), k1 = std::floor(dp.hi);
  c.lo = int(k0);
  c.hi = std::min(int(k1) + 1, q);
  if (k0 == k1) {
    // One d_hi: delta = d' - d_hi on the mipmapPrecisionBits grid (either neighbour, or nearest).
    const Iv delta = quantise(dp - Iv(k0), p.mipmap_bits, p.mipmap_nearest);
    c.blend = true;
    c.dlo = std::clamp(delta.lo, 0.0, 1.0);
    c.dhi = std::clamp(delta.hi, 0.0, 1.0);
  }
  return c;
}

bool lambda_free(const TextureDraw& td) {
  const scene::Sampler& sm = td.sampler;
  return sm.mag == sm.min && (sm.mip == scene::MipMode::none || td.img.levels.size() == 1);
}

bool samples_at_an_instance(const TextureDraw& td, const PrecisionProfile& p) {
  return td.sampler.anisotropy <= 1 && td.iv_levels.empty() && !td.img.levels.empty() && !p.defect_mirror_texel_centre;
}

namespace {

// u' = u - 1/2 of a linear filter as level_envelope's weight box holds it: exact where the box
// takes either grid neighbour (it holds u' itself), else (weights rounded to nearest,
// subtexel_nearest) u' rounded to the 2^-bits grid, floor(u' 2^bits + 1/2) / 2^bits: false where
// that rounding is left open by the radius.
bool weight_coordinate(Mr& up, const PrecisionProfile& p) {
  if (!p.subtexel_nearest) return true;
  const double N = std::ldexp(1.0, p.subtexel_bits);
  double q;
  if (!mr::floor_decided(mr::add(mr::mul(up, {N, 0}), {0.5, 0}), q)) return false;
  up = {q / N, 0};
  return true;
}

// One level's filter at the exact (s, t) (sample_point): nearest the texel floor(u), linear the
// bilinear blend with the weights of weight_coordinate; false where a texel index is left open.
bool filter_point(const TextureDraw& td, std::size_t level, scene::Filter f, Mr s, Mr t, const PrecisionProfile& p,
                  std::array<Mr, 4>& out) {
  const scene::MipLevel& l = td.img.levels[level];
  const auto texel = [&](double i, double j) {
    const auto v = fetch(td, l, std::int64_t(i), std::int64_t(j));
    return std::array<double, 4>{v[0].lo, v[1].lo, v[2].lo, v[3].lo};
  };
  const bool linear = f == scene::Filter::linear;
  Mr u = mr::mul(s, {double(l.width), 0}), v = mr::mul(t, {double(l.height), 0});
  if (linear) {
    u = mr::sub(u, {0.5, 0}), v = mr::sub(v, {0.5, 0});
    if (!weight_coordinate(u, p) || !weight_coordinate(v, p)) return false;
  }
  double i0, j0;
  if (!finite(u) || !finite(v) || std::abs(u.v) > kMaxIndex || std::abs(v.v) > kMaxIndex || !mr::floor_decided(u, i0) ||
      !mr::floor_decided(v, j0))
    return false;
  if (!linear) {
    const auto t = texel(i0, j0);
    for (std::size_t k = 0; k < 4; ++k) out[k] = {t[k], 0};
    return true;
  }
  // Weights a = u' - i0, b = v' - j0 (exact a, b in [0, 1): floor(u') = i0), the blend
  // (1 - a)(1 - b) t00 + a (1 - b) t10 + (1 - a) b t01 + a b t11 of the exact texels.
  const Mr a = mr::sub(u, {i0, 0}), b = mr::sub(v, {j0, 0});
  const Mr a1 = mr::sub({1, 0}, a), b1 = mr::sub({1, 0}, b);
  const Mr w00 = mr::mul(a1, b1), w10 = mr::mul(a, b1), w01 = mr::mul(a1, b), w11 = mr::mul(a, b);
  const auto t00 = texel(i0, j0), t10 = texel(i0 + 1, j0), t01 = texel(i0, j0 + 1), t11 = texel(i0 + 1, j0 + 1);
  for (std::size_t k = 0; k < 4; ++k)
    out[k] = mr::add(mr::add(mr::scale(w00, t00[k]), mr::scale(w10, t10[k])),
                     mr::add(mr::scale(w01, t01[k]), mr::scale(w11, t11[k])));
  return true;
}

}  // namespace

int sample_point(const TextureDraw& td, Mr s, Mr t, Iv lambda, const PrecisionProfile& p, PointSamples& out) {
  const scene::Sampler& sm = td.sampler;
  out.n = 0;
  out.blend = false;
  if (!samples_at_an_instance(td, p)) return 0;
  // A choice whose texel index is left open is left out (the others are each still admitted).
  const auto add = [&](std::size_t level, scene::Filter f) {
    if (f == scene::Filter::linear) out.blend = true;
    if (out.n < PointSamples::kMax && filter_point(td, level, f, s, t, p, out.value[std::size_t(out.n)])) ++out.n;
  };
  // Every lambda reads level 0 with the one filter: that choice alone.
  if (lambda_free(td)) {
    add(0, sm.mag);
    return out.n;
  }
  // sample_envelope's lambda, then its choices: magnification where lambda <= 0 may hold,
  // minification where lambda > 0 may.
  if (!(lambda.lo <= lambda.hi)) lambda = Iv::entire();
  lambda = clamp_lambda(td, lambda);
  if (lambda.lo <= 0) add(0, sm.mag);
  if (!(lambda.hi > 0)) return out.n;
  const int q = int(td.img.levels.size()) - 1;
  if (sm.mip == scene::MipMode::none || q == 0) {
    add(0, sm.min);
    return out.n;
  }
  const LevelChoice c = lod_levels(td, Iv(std::max(lambda.lo, 0.0), lambda.hi), p);
  if (sm.mip == scene::MipMode::linear) out.blend = true;  // levels blended (minified's lerp)
  if (!c.blend) {
    for (int l = c.lo; l <= c.hi; ++l) add(std::size_t(l), sm.min);
    return out.n;
  }
  // minified's blend (1 - delta) A + delta B at both ends of delta's interval.
  std::array<Mr, 4> A, B;
  if (!filter_point(td, std::size_t(c.lo), sm.min, s, t, p, A) ||
      !filter_point(td, std::size_t(c.hi), sm.min, s, t, p, B) || out.n + 2 > PointSamples::kMax)
    return out.n;
  for (const double dl : {c.dlo, c.dhi}) {
    const Mr d{dl, 0}, d1 = mr::sub({1, 0}, d);
    std::array<Mr, 4>& v = out.value[std::size_t(out.n++)];
    for (std::size_t k = 0; k < 4; ++k) v[k] = mr::add(mr::mul(d1, A[k]), mr::mul(d, B[k]));
  }
  return out.n;
}

namespace {

// A filter's values widened for its arithmetic: kFilterSlack always (the texel's conversion to
// float and the device's filter path), and the profile's filter_unorm8_lsb on UNORM8 textures
// only where a lerp happens (`lerp`: a linear filter or a level blend). A nearest filter with no
// level blend returns one texel itself (textures.adoc §Texel Filtering: VK_FILTER_NEAREST
// selects a texel; §Texel Mipmap Filtering: VK_SAMPLER_MIPMAP_MODE_NEAREST one level). A lerp's
// rounding never leaves the hull of the texels it reads (`texels`): a convex combination of
// values lies between them, and rounding it to the texels' own 8-bit grid, either way, cannot
// pass a grid value at the hull's ends; so the widened value stays within that hull, widened by
// kFilterSlack (a uniform region filters to its texel exactly).
std::array<Iv, 4> filter_widened(const TextureDraw& td, std::array<Iv, 4> v, bool lerp, const PrecisionProfile& p,
                                 const std::array<Iv, 4>& texels) {
  const bool unorm8 = td.img.format == scene::TextureFormat::rgba8;
  const double slack = kFilterSlack + (lerp && unorm8 ? p.filter_unorm8_lsb / 255 : 0);
  for (std::size_t k = 0; k < 4; ++k) {
    const Iv w = widen(v[k], slack), h = widen(texels[k], kFilterSlack);
    v[k] = Iv(std::max(w.lo, h.lo), std::min(w.hi, h.hi));
  }
  return v;
}

// The minification values (lambda > 0 part of `lambda`): the min filter at level 0 without
// mipmaps, else at the candidate levels of lod_levels; a linear level blend of one level pair
// tau = (1 - delta) tau_hi + delta tau_lo is linear in delta, extremes at its ends.
std::array<Iv, 4> minified(const TextureDraw& td, Iv s, Iv t, const PrecisionProfile& p, Iv lambda,
                           TexelCandidates* cands) {
  const scene::Sampler& sm = td.sampler;
  const bool linear = sm.min == scene::Filter::linear;
  const int q = int(td.img.levels.size()) - 1;
  std::array<Iv, 4> texels;
  bool any_texel = false;
  if (sm.mip == scene::MipMode::none || q == 0) {
    const auto v = level_envelope(td, 0, sm.min, s, t, p, texels, any_texel, cands);
    return filter_widened(td, v, linear, p, texels);
  }
  const bool lerp = linear || sm.mip == scene::MipMode::linear;
  if (cands && lerp) cands->discrete = false;  // texels or levels blended: no discrete values
  const LevelChoice c = lod_levels(td, Iv(std::max(lambda.lo, 0.0), lambda.hi), p);
  std::array<Iv, 4> r;
  bool any = false;
  if (c.blend) {
    const auto A = level_envelope(td, std::size_t(c.lo), sm.min, s, t, p, texels, any_texel, nullptr);
    const auto B =
        c.hi == c.lo ? A : level_envelope(td, std::size_t(c.hi), sm.min, s, t, p, texels, any_texel, nullptr);
    for (double dl : {c.dlo, c.dhi}) {
      std::array<Iv, 4> v;
      for (std::size_t k = 0; k < 4; ++k) v[k] = (Iv(1) - Iv(dl)) * A[k] + Iv(dl) * B[k];
      hull4(r, v, any);
    }
  } else {
    for (int l = c.lo; l <= c.hi; ++l)
      hull4(r, level_envelope(td, std::size_t(l), sm.min, s, t, p, texels, any_texel, cands), any);
  }
  return filter_widened(td, r, lerp, p, texels);
}

}  // namespace

void TexelCandidates::add(const std::array<Iv, 4>& v) {
  for (int i = 0; i < n; ++i) {
    bool same = true;
    for (std::size_t k = 0; k < 4; ++k)
      same = same && value[std::size_t(i)][k].lo == v[k].lo && value[std::size_t(i)][k].hi == v[k].hi;
    if (same) return;
  }
  if (n == kMax) {
    discrete = false;
    return;
  }
  value[std::size_t(n++)] = v;
}

std::array<Iv, 4> sample_envelope(const TextureDraw& td, Iv s, Iv t, const PrecisionProfile& p, Iv lambda,
                                  TexelCandidates* cands) {
  const scene::Sampler& sm = td.sampler;
  if (sm.anisotropy > 1) {
    if (cands) cands->discrete = false;
    return td.hull;
  }
  if (!(lambda.lo <= lambda.hi)) lambda = Iv::entire();
  lambda = clamp_lambda(td, lambda);
  std::array<Iv, 4> r;
  bool any = false;
  // lambda <= 0: magnification (mag filter, level 0); lambda > 0: minification.
  if (lambda.lo <= 0) {
    std::array<Iv, 4> texels;
    bool any_texel = false;
    const auto m = level_envelope(td, 0, sm.mag, s, t, p, texels, any_texel, cands);
    hull4(r, filter_widened(td, m, sm.mag == scene::Filter::linear, p, texels), any);
  }
  if (lambda.hi > 0) hull4(r, minified(td, s, t, p, lambda, cands), any);
  if (!any && cands) cands->discrete = false;
  return any ? r : td.hull;
}

namespace {

// GLSL float arithmetic of the projectors (spirvenv.adoc precision table via lighting's
// ShaderPrecision): each result widened by its ULP budget.
struct Fp {
  ShaderPrecision pr;
  Iv rnd(Iv r, double ulps) const {
    if (!(r.lo <= r.hi)) return Iv::entire();
    if (!r.finite()) return r;
    return widen(r, ulps * pr.ulp * r.mag() + pr.flush);
  }
  Iv add(Iv a, Iv b) const { return rnd(a + b, pr.op_ulps); }
  Iv sub(Iv a, Iv b) const { return rnd(a - b, pr.op_ulps); }
  Iv mul(Iv a, Iv b) const { return rnd(a * b, pr.op_ulps); }
  Iv div(Iv a, Iv b) const { return rnd(a / b, pr.div_ulps); }
  Iv constant(double c) const { return widen(Iv(c), pr.constant_rel * std::abs(c)); }
};
constexpr double kAtan2Ulps = 4096;  // atan, atan2 (spirvenv.adoc precision table)

// The angle atan2(y, x) mapped to [0, 2 pi) over a box, with the atan2 budget; [0, 2 pi] when
// the box holds the origin or crosses the cut y = 0, x > 0.
Iv angle_iv(Iv y, Iv x, const Fp& f) {
  const double two_pi = 2 * std::numbers::pi;
  if (!y.finite() || !x.finite()) return Iv(0, up(two_pi));
  if (x.lo <= 0 && x.hi >= 0 && y.lo <= 0 && y.hi >= 0) return Iv(0, up(two_pi));
  if (x.hi > 0 && y.lo < 0 && y.hi >= 0) return Iv(0, up(two_pi));
  double lo = INFINITY, hi = -INFINITY, raw = 0;
  for (double yy : {y.lo, y.hi})
    for (double xx : {x.lo, x.hi}) {
      const double a = std::atan2(yy, xx);
      raw = std::max(raw, std::abs(a));
      const double m = a < 0 ? a + two_pi : a;
      lo = std::min(lo, m), hi = std::max(hi, m);
    }
  // A box in the lower half plane touching y = 0 from below at x < 0: atan2(-0, x) = -pi maps
  // to pi, continuous with the rest. The device's atan2 (4096 ULP of its result), the + 2 pi.
  const double e = kAtan2Ulps * f.pr.ulp * raw + f.pr.flush + 2 * 0x1p-52 * two_pi;
  Iv r = widen(Iv(lo, hi), e);
  if (hi > std::numbers::pi) r = widen(r, f.pr.op_ulps * f.pr.ulp * two_pi);
  return r;
}

}  // namespace

bool texture_inputs_complete(const scene::Draw& d) {
  if (!d.texture) return false;
  const std::size_t n = d.vertices.position.size();
  if (d.texture->projector.type == scene::ProjectorType::uv) return d.vertices.uv.size() == n;
  if (d.texture->projector.input == scene::ProjectorInput::normal ||
      d.texture->projector.input == scene::ProjectorInput::reflection)
    return d.vertices.normal.size() == n;
  return d.space == scene::Space::object || d.vertices.world_position.size() == n;
}

void texture_input(const scene::Draw& d, std::size_t i, std::array<Iv, 3>& in, const ObjectPositions& moved) {
  const auto put = [&](float a, float b, float c) { in = {Iv(double(a)), Iv(double(b)), Iv(double(c))}; };
  if (d.texture->projector.type == scene::ProjectorType::uv) return put(d.vertices.uv[i][0], d.vertices.uv[i][1], 0);
  if (d.texture->projector.input == scene::ProjectorInput::normal) {
    const scene::Vec3& v = d.vertices.normal[i];
    return put(v[0], v[1], v[2]);
  }
  // The reflection vector is a fragment's (SceneOracle::tex_input), from the world position and
  // normal slots.
  if (d.texture->projector.input == scene::ProjectorInput::reflection) return put(0, 0, 0);
  if (d.space == scene::Space::object && i < moved.size()) {
    in = {moved[i][0], moved[i][1], moved[i][2]};
    return;
  }
  if (d.space == scene::Space::object) {
    const scene::Vec4& v = d.vertices.position[i];
    return put(v[0], v[1], v[2]);
  }
  const scene::Vec3& v = d.vertices.world_position[i];
  put(v[0], v[1], v[2]);
}

int project_iv(scene::ProjectorType type, scene::Axis axis, const std::array<Iv, 3>& in, const PrecisionProfile& p,
               std::array<TexCoordBox, 6>& out) {
  using scene::ProjectorType;
  for (const Iv& v : in)
    if (!v.finite() || !(v.lo <= v.hi)) return 0;
  const Fp f{shader_precision(p)};
  const Iv two_pi = f.constant(2 * std::numbers::pi), pi = f.constant(std::numbers::pi);
  if (type == ProjectorType::uv) {
    out[0] = {in[0], in[1]};
    return 1;
  }
  if (type == ProjectorType::cube) {
    const Iv rx = in[0], ry = in[1], rz = in[2];
    const Iv ax = abs(rx), ay = abs(ry), az = abs(rz);
    // Every face whose major axis may be the largest (ties admit each), each sign it may have.
    int n = 0;
    const auto face = [&](int id, Iv major, Iv sc, Iv tc, Iv o1, Iv o2) {
      // Selected only when |major| >= both others: ma >= their lower bounds.
      Iv ma = abs(major);
      ma.lo = std::max({ma.lo, o1.lo, o2.lo});
      if (ma.lo > ma.hi) return;
      TexCoordBox b;
      if (!(ma.lo > 0)) {
        // !(ma > 0): (0, 0) in the shader; or any face coordinate.
        b.s = Iv(0, 1), b.t = Iv(0, 1);
        out[std::size_t(n++)] = b;
        return;
      }
      const Iv one(1), half(0.5), lim(-1 - 4 * f.pr.div_ulps * f.pr.ulp, 1 + 4 * f.pr.div_ulps * f.pr.ulp);
      // |sc|, |tc| <= ma on the selected face: the quotients stay in [-1, 1] but for rounding.
      const auto q = [&](Iv c) {
        Iv v = f.div(c, ma);
        return Iv(std::max(v.lo, lim.lo), std::min(v.hi, lim.hi));
      };
      const Iv fs = f.mul(half, f.add(q(sc), one)), ft = f.mul(half, f.add(q(tc), one));
      b.s = f.div(f.add(Iv(double(id)), fs), Iv(6));
      b.t = ft;
      out[std::size_t(n++)] = b;
    };
    const bool x_may = ax.hi >= ay.lo && ax.hi >= az.lo;
    const bool y_may = ay.hi >= ax.lo && ay.hi >= az.lo;
    const bool z_may = az.hi >= ax.lo && az.hi >= ay.lo;
    const auto pos = [](Iv v) { return Iv(std::max(v.lo, 0.0), v.hi); };
    const auto neg = [](Iv v) { return Iv(v.lo, std::min(v.hi, -0.0)); };
    if (x_may && rx.hi >= 0) {
      const Iv r = pos(rx);
      face(0, r, -rz, -ry, ay, az);
    }
    if (x_may && rx.lo < 0) {
      const Iv r = neg(rx);
      face(1, r, rz, -ry, ay, az);
    }
    if (y_may && ry.hi >= 0) {
      const Iv r = pos(ry);
      face(2, r, rx, rz, ax, az);
    }
    if (y_may && ry.lo < 0) {
      const Iv r = neg(ry);
      face(3, r, rx, -rz, ax, az);
    }
    if (z_may && rz.hi >= 0) {
      const Iv r = pos(rz);
      face(4, r, rx, -ry, ax, ay);
    }
    if (z_may && rz.lo < 0) {
      const Iv r = neg(rz);
      face(5, r, -rx, -ry, ax, ay);
    }
    return n;
  }
  Iv a, b, c;
  switch (axis) {
    case scene::Axis::x: a = in[1], b = in[2], c = in[0]; break;
    case scene::Axis::y: a = in[2], b = in[0], c = in[1]; break;
    default: a = in[0], b = in[1], c = in[2];
  }
  if (type == ProjectorType::planar) {
    out[0] = {a, b};
    return 1;
  }
  if (type == ProjectorType::sphere_map) {
    // m = 2 sqrt(a^2 + b^2 + (c + 1)^2) (sqrt inherited from 1 / inversesqrt), s = a / m + 1/2,
    // t = b / m + 1/2; where m may be 0 the shader's branch (1/2, 1/2) or any quotient: unbounded.
    const Iv c1 = f.add(c, Iv(1));
    const Iv sum = f.add(f.add(f.mul(a, a), f.mul(b, b)), f.mul(c1, c1));
    if (!(sum.lo > 0x1p-60)) return 0;
    const Iv m = f.mul(Iv(2), f.rnd(sqrt(sum), 2 * f.pr.rsqrt_ulps + f.pr.div_ulps + 2));
    out[0] = {f.add(f.div(a, m), Iv(0.5)), f.add(f.div(b, m), Iv(0.5))};
    return out[0].s.finite() && out[0].t.finite() ? 1 : 0;
  }
  const Iv s = f.div(angle_iv(b, a, f), two_pi);
  if (type == ProjectorType::cylindrical) {
    out[0] = {s, c};
    return 1;
  }
  // Spherical: r = length(q) (inherited from sqrt(dot)), theta = acos(clamp(c / r, -1, 1))
  // (inherited from atan2(sqrt(1 - x^2), x)), 0 when r = 0; t = (pi - theta) / pi.
  const Iv dot = f.add(f.add(f.mul(a, a), f.mul(b, b)), f.mul(c, c));
  const Iv r = f.rnd(sqrt(dot), 2 * f.pr.rsqrt_ulps + f.pr.div_ulps + 2);
  // Any angle in [0, pi] within the atan2 budget where r may be 0 (theta = 0 or anything).
  const Iv any_theta(0, up(std::numbers::pi * (1 + kAtan2Ulps * f.pr.ulp)) + f.pr.flush);
  Iv theta = any_theta;
  if (r.lo > 0) {
    const Iv x = clamp_to(f.div(c, r), -1, 1);
    const Iv y = f.rnd(sqrt(max(f.sub(Iv(1), f.mul(x, x)), Iv(0))), 2 * f.pr.rsqrt_ulps + f.pr.div_ulps + 2);
    theta = angle_iv(max(y, Iv(0)), x, f);
  }
  out[0] = {s, f.div(f.sub(pi, theta), pi)};
  return 1;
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
