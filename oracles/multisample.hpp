// The envelope of a multisampled scene (docs/oracles.md "Multisampling"): the resolve of its
// samples' envelopes, pixel by pixel.
//
// Implements: one SceneOracle per standard sample location (scene/multisample.hpp
// `sample_stage`: a single-sample scene whose pixel centres sit on the sample), each with the
// attribute latitude of the pixel's reach from its sample, max(x, 1 - x, y, 1 - y) (without
// sample shading a fragment's inputs may be interpolated anywhere within the pixel, shaders.adoc
// §Interpolation Decorations: the interpolation weights range over that square);
// a pixel's resolved envelope: colour per channel the mean of the samples' envelopes
// (VK_RESOLVE_MODE_AVERAGE_BIT; their hulls, so the samples count as independent: sound, looser
// than their joint history), converted to the format as a fragment write is (rgba8 either
// neighbour, nearest for the reference profile; rgba32f the mean within one float rounding a
// sample); depth and stencil sample 0's (VK_RESOLVE_MODE_SAMPLE_ZERO_BIT); one state, the hull.
// The scene's passes (single-sampled) are bounded once, for every sample.
//
// Does not implement: the samples' joint histories (shared edges across samples), sample
// masks, alpha to coverage, sample shading.
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <vector>

#include "oracles/envelope.hpp"

namespace rasterproof::oracles {

class MultisampleOracle {
 public:
  MultisampleOracle(const scene::Scene& s, const PrecisionProfile& p);
  std::size_t samples() const { return oracles_.size(); }
  SceneOracle& sample(std::size_t k) { return *oracles_[k]; }
  const SceneOracle& sample(std::size_t k) const { return *oracles_[k]; }
  // The resolved envelope of pixel (x, y) with every sample's envelope relaxed by `relax`.
  PixelEnvelope resolve(std::int32_t x, std::int32_t y, const Relax& relax = {});
  // Whether some sample of (x, y) may hold more than the clear state (after resolve()).
  bool covered() const { return covered_; }

 private:
  Iv resolve_code(Iv mean) const;

  const PrecisionProfile& p_;
  bool unorm8_;
  PassTexels passes_;                // the passes' texels, shared by the samples' oracles
  std::deque<scene::Scene> stages_;  // the oracles keep references: a deque does not move them
  std::vector<std::unique_ptr<SceneOracle>> oracles_;
  PixelEnvelope e_;
  bool covered_ = false;
};

}  // namespace rasterproof::oracles
