// The judge of a multisampled scene (judge.hpp; docs/oracles.md "Multisampling"): every pixel of
// the resolved image against the resolve of its samples' envelopes.
//
// Each standard sample location k (scene/multisample.hpp) is a single-sample scene of its own,
// `sample_stage`, whose pixel centres sit where sample k sits; its oracle (with the attribute
// latitude of the pixel's extent from the sample: a fragment's inputs may be interpolated anywhere
// within the pixel,
// shaders.adoc §Interpolation Decorations) bounds sample k's colour, depth and stencil. The
// resolved colour is the mean of the samples (VK_RESOLVE_MODE_AVERAGE_BIT): per channel the mean
// of the samples' envelopes (their hulls, so the samples are taken as independent: sound, looser
// than their joint history), converted to the format as a fragment write is (rgba8 either
// neighbour, or nearest for the reference profile; rgba32f the mean within N float roundings);
// depth and stencil are sample 0's (VK_RESOLVE_MODE_SAMPLE_ZERO_BIT). A violation's reason comes
// from relaxing every sample's envelope: depth tests free (wrong_depth_winner) or the depth alone
// (depth_value), the stencil (stencil_value), every coverage MAY (missing_coverage when the value
// lies towards the clear colour, else unexpected_coverage), textures their hulls
// (texel_out_of_bounds), else shading_out_of_bounds; the draw and primitive are not named.
#include <algorithm>
#include <cmath>
#include <deque>
#include <memory>

#include "oracles/interval_fragment_ops.hpp"
#include "oracles/judge.hpp"
#include "oracles/judge_pixels.hpp"
#include "scene/multisample.hpp"

namespace rasterproof::oracles {

namespace {

// The resolved envelope of one pixel: colour per channel (stored units), sample 0's depth and
// stencil, and whether any sample may hold more than the clear state.
struct Resolved {
  std::array<Iv, 4> color;
  Iv depth;
  std::bitset<256> stencil;
  bool covered = false;
};

class MultisampleJudge {
 public:
  MultisampleJudge(const scene::Scene& s, const PrecisionProfile& p) : p_(p), unorm8_(s.framebuffer.color == scene::ColorFormat::rgba8) {
    for (const auto& at : scene::standard_sample_locations(s.framebuffer.samples)) {
      stages_.push_back(scene::sample_stage(s, at));
      // Anywhere within the pixel: up to max(x, 1 - x, y, 1 - y) from the sample along an axis.
      const double reach = std::max({at[0], 1 - at[0], at[1], 1 - at[1]});
      oracles_.push_back(std::make_unique<SceneOracle>(stages_.back(), p, nullptr, reach));
    }
  }
  std::size_t samples() const { return oracles_.size(); }
  SceneOracle& sample(std::size_t k) { return *oracles_[k]; }

  Resolved resolve(std::int32_t x, std::int32_t y, const Relax& relax) {
    Resolved r;
    std::array<Iv, 4> sum{Iv(0), Iv(0), Iv(0), Iv(0)};
    for (std::size_t k = 0; k < oracles_.size(); ++k) {
      oracles_[k]->evaluate(x, y, relax, e_);
      for (std::size_t c = 0; c < 4; ++c) sum[c] = sum[c] + e_.color[c];
      r.covered = r.covered || !envelope_is(e_, oracles_[k]->clear_state());
      if (k == 0) r.depth = e_.depth, r.stencil = e_.stencil;
    }
    const double n = double(oracles_.size());
    for (std::size_t c = 0; c < 4; ++c) {
      const Iv mean(sum[c].lo / n, sum[c].hi / n);
      if (unorm8_)
        r.color[c] = mean.finite() ? to_unorm(Iv(mean.lo / 255, mean.hi / 255), 8, p_.unorm) : Iv(0, 255);
      else
        r.color[c] = mean.finite() ? widen(mean, n * 0x1p-23 * mean.mag()) : mean;
    }
    return r;
  }

 private:
  const PrecisionProfile& p_;
  bool unorm8_;
  std::deque<scene::Scene> stages_;  // the oracles keep references: a deque does not move them
  std::vector<std::unique_ptr<SceneOracle>> oracles_;
  PixelEnvelope e_;
};

bool color_in(const Resolved& r, const image::Framebuffer& fb, std::size_t i) {
  for (int c = 0; c < 4; ++c)
    if (!value_inside(r.color[std::size_t(c)].lo, r.color[std::size_t(c)].hi, stored_color(fb, i, c))) return false;
  return true;
}
bool depth_in(const Resolved& r, const image::Framebuffer& fb, std::size_t i) {
  return !has_depth(fb) || value_inside(r.depth.lo, r.depth.hi, stored_depth(fb, i));
}
bool stencil_in(const Resolved& r, const image::Framebuffer& fb, std::size_t i) {
  return fb.stencil.empty() || r.stencil.test(fb.stencil[i]);
}

// The violation of pixel (x, y) whose resolve `r` does not hold the target's value.
Violation explain_resolved(MultisampleJudge& mj, const Resolved& r, const image::Framebuffer& fb, std::int32_t x,
                           std::int32_t y) {
  Violation v;
  v.x = x, v.y = y;
  const std::size_t i = fb.index(std::uint32_t(x), std::uint32_t(y));
  if (!depth_in(r, fb, i)) {
    Relax depth_free;
    depth_free.depth_may = true;
    v.reason = depth_in(mj.resolve(x, y, depth_free), fb, i) ? Reason::wrong_depth_winner : Reason::depth_value;
    v.bound = "sample 0 depth: " + std::to_string(stored_depth(fb, i)) + " not in [" + std::to_string(r.depth.lo) +
              ", " + std::to_string(r.depth.hi) + "]";
    return v;
  }
  if (!stencil_in(r, fb, i)) {
    v.reason = Reason::stencil_value;
    v.bound = "sample 0 stencil " + std::to_string(fb.stencil[i]) + " not admitted";
    return v;
  }
  int c = 0;
  while (c < 3 && value_inside(r.color[std::size_t(c)].lo, r.color[std::size_t(c)].hi, stored_color(fb, i, c))) ++c;
  const Iv& bound = r.color[std::size_t(c)];
  const double got = stored_color(fb, i, c);
  v.bound = "colour channel " + std::string(1, "rgba"[c]) + " (the mean of " + std::to_string(mj.samples()) +
            " samples): " + std::to_string(got) + " not in [" + std::to_string(bound.lo) + ", " +
            std::to_string(bound.hi) + "]";
  Relax coverage_free;
  coverage_free.all_coverage_may = true;
  if (color_in(mj.resolve(x, y, coverage_free), fb, i)) {
    const double clear = mj.sample(0).clear_state().color[std::size_t(c)].mid();
    v.reason = std::abs(got - clear) < std::abs(bound.mid() - clear) ? Reason::missing_coverage
                                                                     : Reason::unexpected_coverage;
    return v;
  }
  Relax hull;
  hull.texture_hull = true;
  v.reason = color_in(mj.resolve(x, y, hull), fb, i) ? Reason::texel_out_of_bounds : Reason::shading_out_of_bounds;
  return v;
}

}  // namespace

Verdict judge_multisample(const scene::Scene& s, const image::Framebuffer& target, const image::Framebuffer* reference,
                          const PrecisionProfile& p) {
  Verdict v;
  v.profile = p.name;
  v.width = s.framebuffer.width;
  v.height = s.framebuffer.height;
  v.quantisation = quantisation_lsb(p, s.framebuffer.color);
  v.family = family_of(s);
  v.widths = EnvelopeWidths::full;
  v.classes.assign(std::size_t(v.width) * v.height, PixelClass::permitted);
  MultisampleJudge mj(s, p);
  const bool unorm8 = s.framebuffer.color == scene::ColorFormat::rgba8;
  for (std::uint32_t y = 0; y < v.height; ++y)
    for (std::uint32_t x = 0; x < v.width; ++x) {
      const std::size_t i = target.index(x, y);
      const Resolved r = mj.resolve(std::int32_t(x), std::int32_t(y), Relax{});
      double w = 0;
      for (const Iv& c : r.color) w = std::max(w, unorm8 ? c.width() : c.width() * 255);
      const int bucket = width_bucket_of(w);
      ++v.width_histogram[std::size_t(bucket)];
      if (r.covered) {
        ++v.covered;
        if (w <= v.quantisation + kTightSlackLsb) ++v.tight;
      }
      if (!(color_in(r, target, i) && depth_in(r, target, i) && stencil_in(r, target, i))) {
        v.classes[i] = PixelClass::violation;
        ++v.violation;
        Violation vi = explain_resolved(mj, r, target, std::int32_t(x), std::int32_t(y));
        ++v.by_reason[static_cast<std::size_t>(vi.reason)];
        v.violations.push_back(std::move(vi));
        continue;
      }
      const bool same = reference && same_as_reference(target, *reference, i);
      v.classes[i] = same ? PixelClass::exact : PixelClass::permitted;
      ++(same ? v.exact : v.permitted);
    }
  for (std::size_t k = 0; k < mj.samples(); ++k) {
    const SceneOracle& o = mj.sample(k);
    v.coverage.samples_fast += o.coverage_stats.samples_fast;
    v.coverage.samples_exact += o.coverage_stats.samples_exact;
    v.envelope.fragments += o.envelope_stats.fragments;
    v.envelope.pairs += o.envelope_stats.pairs;
    v.envelope.scenario_merges += o.envelope_stats.scenario_merges;
  }
  return v;
}

}  // namespace rasterproof::oracles
