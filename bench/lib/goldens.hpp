// The goldens as the bench's sections read them: the scenes of a suite (gate/suite.hpp) that the
// reference pipeline renders, and the hard-case corpus's families (goldens/hard/manifest.json:
// each scene's `family`).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "scene/scene.hpp"

namespace rasterproof::bench {

struct GoldenScene {
  std::string name;  // the suite's name of the case ("demos/pipeline-zbuffer")
  std::string stem;  // its file name without ".json"
  scene::Scene scene;
};

// The scenes of the suite under `dir`, in the suite's order, that load and have one sample (what
// the reference pipeline renders). False with `why` (the first problem) when the suite does not
// load.
bool golden_scenes(const std::string& dir, std::vector<GoldenScene>& out, std::string& why);

// Scene file stem -> family, for every scene the manifest under `goldens`/hard lists; empty
// when there is no such manifest (or it cannot be read).
std::map<std::string, std::string> hard_families(const std::string& goldens);

}  // namespace rasterproof::bench
