// Semantic validation of a structurally valid scene.
//
// Implements: the checks that need the whole scene: attribute arrays one entry per vertex,
// indices in range, whole primitives for the topology, names of materials/textures/samplers
// that resolve, lighting and texture projectors that have the attributes they need, file
// textures that open and match their declared size, sizes within the limits of scene.hpp.
// Each problem is a Diagnostic with the JSON Pointer of the value responsible.
//
// Does not implement: JSON type/key/range checks of single values (scene/json.cpp does those
// while reading).
#pragma once

#include <filesystem>
#include <vector>

#include "scene/json.hpp"
#include "scene/scene.hpp"

namespace rasterproof::scene {

std::vector<Diagnostic> validate(const Scene& s, const std::filesystem::path& base_dir = {});

}  // namespace rasterproof::scene
