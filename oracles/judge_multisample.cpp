// The judge of a multisampled scene (judge.hpp; docs/oracles.md "Multisampling"): every pixel of
// the resolved image against the resolved envelope of its samples (multisample.hpp), each pixel in
// full. A violation's reason comes from relaxing every sample's envelope: depth tests free
// (wrong_depth_winner) or the depth alone (depth_value), the stencil (stencil_value), every
// coverage MAY (missing_coverage when the value lies nearer the clear colour than the envelope's
// middle, else unexpected_coverage), textures their hulls (texel_out_of_bounds), else
// shading_out_of_bounds; the draw and primitive named are those of the last fragment of the first
// sample that has one.
#include <algorithm>
#include <cmath>

#include "oracles/judge.hpp"
#include "oracles/judge_pixels.hpp"
#include "oracles/multisample.hpp"

namespace rasterproof::oracles {

namespace {

bool color_in(const PixelEnvelope& r, const image::Framebuffer& fb, std::size_t i) {
  for (int c = 0; c < 4; ++c)
    if (!value_inside(r.color[std::size_t(c)].lo, r.color[std::size_t(c)].hi, stored_color(fb, i, c))) return false;
  return true;
}
bool depth_in(const PixelEnvelope& r, const image::Framebuffer& fb, std::size_t i) {
  return !has_depth(fb) || value_inside(r.depth.lo, r.depth.hi, stored_depth(fb, i));
}
bool stencil_in(const PixelEnvelope& r, const image::Framebuffer& fb, std::size_t i) {
  return fb.stencil.empty() || r.stencil.test(fb.stencil[i]);
}

// The draw and primitive of the last fragment any sample of (x, y) has (in sample order): the
// primitive drawn over the pixel last, which a violation names.
void name_top_fragment(MultisampleOracle& mj, std::int32_t x, std::int32_t y, Violation& v) {
  PixelEnvelope e;
  for (std::size_t k = 0; k < mj.samples(); ++k) {
    SceneOracle& o = mj.sample(k);
    o.evaluate(x, y, {}, e);
    const auto& frags = o.evaluated_fragments();
    if (frags.empty()) continue;
    const Prim& p = o.prims()[std::size_t(frags.back().prim)];
    v.draw = p.draw, v.primitive = p.prim;
    return;
  }
}

// The violation of pixel (x, y) whose resolve `r` does not hold the target's value.
Violation explain_resolved(MultisampleOracle& mj, const PixelEnvelope& r, const image::Framebuffer& fb, std::int32_t x,
                           std::int32_t y) {
  Violation v;
  v.x = x, v.y = y;
  name_top_fragment(mj, x, y, v);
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
    v.reason =
        std::abs(got - clear) < std::abs(bound.mid() - clear) ? Reason::missing_coverage : Reason::unexpected_coverage;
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
  MultisampleOracle mj(s, p);
  const bool unorm8 = s.framebuffer.color == scene::ColorFormat::rgba8;
  for (std::uint32_t y = 0; y < v.height; ++y)
    for (std::uint32_t x = 0; x < v.width; ++x) {
      const std::size_t i = target.index(x, y);
      const PixelEnvelope r = mj.resolve(std::int32_t(x), std::int32_t(y), Relax{});
      double w = 0;
      for (const Iv& c : r.color) w = std::max(w, unorm8 ? c.width() : c.width() * 255);
      const int bucket = width_bucket_of(w);
      ++v.width_histogram[std::size_t(bucket)];
      if (mj.covered()) {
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
