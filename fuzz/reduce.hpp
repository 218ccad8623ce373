// Reduction of a failing scene to a small one that fails the same way (docs/fuzzing.md,
// "Reduction"). One reducer for the campaigns (`rasterproof fuzz` reduces the first case of every
// new signature), `rasterproof reduce SCENE --target T`, and the soundness suite's shrinking.
//
// The caller says what "fails the same way" means (StillFails: for a campaign, the same
// signature: violation reasons, feature set and known failures); the reducer only proposes
// smaller scenes and keeps each one the predicate accepts:
//   1. the generator's shrink tree (RapidCheck's shrinks of a generated case: counts, sizes and
//      coordinates towards the smallest scene of its distribution), greedily, when the scene
//      was generated;
//   2. scene-level delta debugging until nothing more is accepted: drop draws (halves, then
//      one at a time), expand strips, fans and indices to lists, drop primitives (halves, then
//      one at a time), drop lights, reset state blocks and draw features to their defaults
//      (blend, stencil, alpha test, depth, texture, shading, vertex colours, write mask, cull,
//      polygon mode, ...), drop the scene's scissor and viewport, and move every vertex
//      attribute to simpler values (fewer decimal digits, all of a vertex at once, then each
//      component);
//   3. a tidy pass: textures, samplers, materials and lights no draw refers to any more.
// Every candidate is a valid scene (scene::validate); an invalid one is never tested.
// A budget (tests and seconds) bounds the work; the best scene so far is returned when it runs out.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

#include "fuzz/generators/scene_gen.hpp"
#include "scene/scene.hpp"

namespace rasterproof::fuzz {

// Whether a candidate still fails the way the original did.
using StillFails = std::function<bool(const scene::Scene&)>;

struct ReduceBudget {
  std::size_t max_tests = 3000;  // predicate evaluations
  double max_seconds = 120;      // wall clock
};

struct ReduceStats {
  std::size_t tests = 0, accepted = 0;
  double seconds = 0;
  bool budget_exhausted = false;
};

// How large a scene is, for reports: draws, primitives (after index expansion), lights and the
// bytes of its JSON text.
struct SceneSize {
  std::size_t draws = 0, primitives = 0, lights = 0, json_bytes = 0;
  std::string str() const;  // "2 draws, 3 primitives, 1 light, 812 bytes"
};
SceneSize scene_size(const scene::Scene& s);

// Scene-level delta debugging of a scene that fails (steps 2 and 3 above).
scene::Scene reduce_scene(scene::Scene s, const StillFails& still_fails, const ReduceBudget& budget = {},
                          ReduceStats* stats = nullptr);

// A generated scene: its generator's shrink tree first (step 1), then reduce_scene.
scene::Scene reduce_generated(const rc::Shrinkable<GeneratedScene>& generated, const StillFails& still_fails,
                              const ReduceBudget& budget = {}, ReduceStats* stats = nullptr);

}  // namespace rasterproof::fuzz
