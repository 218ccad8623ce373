#include "fuzz/campaign_scene.hpp"

#include <stdexcept>

namespace rasterproof::fuzz {

namespace {
// The generator options of campaign cases: the differential property's (small framebuffers).
SceneGenOptions campaign_options() {
  SceneGenOptions o;
  o.max_size = 24;
  return o;
}
// RapidCheck's size parameter of every case (sample_generated's default).
constexpr int kCampaignSize = 50;
}  // namespace

std::optional<Distribution> campaign_distribution(std::uint64_t seed, std::string_view dist) {
  if (dist.empty() || dist == kSoundMixture) {
    const auto& from = sound_mixture_distributions();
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
  return sample_generated(seed, *d, campaign_options(), kCampaignSize).scene;
}

rc::Shrinkable<GeneratedScene> campaign_shrinkable(std::uint64_t seed, std::string_view dist) {
  const auto d = campaign_distribution(seed, dist);
  if (!d) throw std::invalid_argument("unknown distribution '" + std::string(dist) + "'");
  return gen_generated(*d, campaign_options())(rc::Random(seed), kCampaignSize);
}

}  // namespace rasterproof::fuzz
