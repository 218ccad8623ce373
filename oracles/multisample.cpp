// The envelope of a multisampled scene (multisample.hpp).
#include "oracles/multisample.hpp"

#include <algorithm>
#include <cmath>

#include "oracles/interval_fragment_ops.hpp"
#include "oracles/judge_pixels.hpp"
#include "scene/multisample.hpp"

namespace rasterproof::oracles {

MultisampleOracle::MultisampleOracle(const scene::Scene& s, const PrecisionProfile& p)
    : p_(p), unorm8_(s.framebuffer.color == scene::ColorFormat::rgba8) {
  if (!s.passes.empty()) passes_ = pass_envelopes(s, p);
  for (const auto& at : scene::standard_sample_locations(s.framebuffer.samples)) {
    stages_.push_back(scene::sample_stage(s, at));
    // Anywhere within the pixel: up to max(x, 1 - x, y, 1 - y) from the sample along an axis.
    const double reach = std::max({at[0], 1 - at[0], at[1], 1 - at[1]});
    oracles_.push_back(std::make_unique<SceneOracle>(stages_.back(), p, &passes_, reach));
  }
}

// The stored code of a mean of codes: the conversion of the value mean / 255 (v * 255 = mean,
// exactly), either neighbour, or half up for the reference profile (its k = floor(255 v + 1/2)).
Iv MultisampleOracle::resolve_code(Iv mean) const {
  if (p_.unorm == UnormRounding::nearest) return Iv(std::floor(mean.lo + 0.5), std::floor(mean.hi + 0.5));
  return Iv(std::floor(mean.lo), std::ceil(mean.hi));
}

PixelEnvelope MultisampleOracle::resolve(std::int32_t x, std::int32_t y, const Relax& relax) {
  PixelEnvelope r;
  std::array<Iv, 4> sum{Iv(0), Iv(0), Iv(0), Iv(0)};
  covered_ = false;
  for (std::size_t k = 0; k < oracles_.size(); ++k) {
    oracles_[k]->evaluate(x, y, relax, e_);
    for (std::size_t c = 0; c < 4; ++c) sum[c] = sum[c] + e_.color[c];
    covered_ = covered_ || !envelope_is(e_, oracles_[k]->clear_state());
    if (k == 0) r.depth = e_.depth, r.stencil = e_.stencil;
  }
  const double n = double(oracles_.size());
  for (std::size_t c = 0; c < 4; ++c) {
    const Iv mean(sum[c].lo / n, sum[c].hi / n);  // exact: n is a power of two
    if (unorm8_)
      r.color[c] = mean.finite() ? resolve_code(mean) : Iv(0, 255);
    else
      r.color[c] = mean.finite() ? widen(mean, n * 0x1p-23 * mean.mag()) : mean;
  }
  r.states.push_back(PixelState{r.color, r.depth, r.stencil});
  return r;
}

}  // namespace rasterproof::oracles
