// The scene of one fuzzing-campaign case, from its seed alone (deterministic: the same seed
// gives the same scene on every machine, in the gate's worker and in the campaign that saves a
// failing case).
//
// `dist`: a distribution's name (fuzz/generators/scene_gen.hpp, distribution_name), or "sound"
// (the default): the sound mixture, the seed choosing its distribution: every fourth seed a
// `pairs` case, which walk the state space's covering array row by row (so a campaign covers every
// pair of state values within its first 4 x covering_rows().size() cases), the others hashed over
// the other distributions.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "fuzz/generators/scene_gen.hpp"
#include "scene/scene.hpp"

namespace rasterproof::fuzz {

inline constexpr std::string_view kSoundMixture = "sound";

// The distribution a case of `dist` with `seed` draws from; nullopt for an unknown name.
std::optional<Distribution> campaign_distribution(std::uint64_t seed, std::string_view dist);
// The case's scene; throws std::invalid_argument for an unknown distribution.
scene::Scene campaign_scene(std::uint64_t seed, std::string_view dist);
// The case as its generator made it, with its shrink tree (fuzz/reduce.hpp reduces along it).
rc::Shrinkable<GeneratedScene> campaign_shrinkable(std::uint64_t seed, std::string_view dist);

}  // namespace rasterproof::fuzz
