#include "fuzz/campaign_scene.hpp"

#include <stdexcept>
#include <vector>

namespace rasterproof::fuzz {

namespace {
// Of the sound mixture's seeds, those divisible by this are `pairs` cases.
constexpr std::uint64_t kPairsEvery = 4;

// The generator options of campaign cases: the differential property's (small framebuffers);
// a `pairs` case takes row seed / kPairsEvery of the covering array, so that the sound mixture's
// pairs cases take consecutive rows (and a case's scene depends on its seed and distribution
// alone).
SceneGenOptions campaign_options(std::uint64_t seed) {
  SceneGenOptions o;
  o.max_size = 24;
  o.pairs_row = seed / kPairsEvery;
  return o;
}
// RapidCheck's size parameter of every case (sample_generated's default).
constexpr int kCampaignSize = 50;
}  // namespace

std::optional<Distribution> campaign_distribution(std::uint64_t seed, std::string_view dist) {
  if (dist.empty() || dist == kSoundMixture) {
    // Every kPairsEvery-th seed walks the covering array (campaign_options); the others spread
    // over the rest of the sound mixture.
    if (seed % kPairsEvery == 0) return Distribution::pairs;
    std::vector<Distribution> from = sound_mixture_distributions();
    std::erase(from, Distribution::pairs);
    // splitmix64 of the seed: neighbouring seeds spread over the distributions.
    std::uint64_t z = seed + 0x9e3779b97f4a7c15ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    z ^= z >> 31;
    return from[std::size_t(z % from.size())];
  }
  return distribution_by_name(dist);
}

scene::Scene campaign_scene(std::uint64_t seed, std::string_view dist) {
  const auto d = campaign_distribution(seed, dist);
  if (!d) throw std::invalid_argument("unknown distribution '" + std::string(dist) + "'");
  return sample_generated(seed, *d, campaign_options(seed), kCampaignSize).scene;
}

rc::Shrinkable<GeneratedScene> campaign_shrinkable(std::uint64_t seed, std::string_view dist) {
  const auto d = campaign_distribution(seed, dist);
  if (!d) throw std::invalid_argument("unknown distribution '" + std::string(dist) + "'");
  return gen_generated(*d, campaign_options(seed))(rc::Random(seed), kCampaignSize);
}

}  // namespace rasterproof::fuzz
