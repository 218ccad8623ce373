// The goldens as the bench's sections read them: the whole suite (gate/suite.hpp), and the
// hard-case corpus's families (goldens/hard/manifest.json: each scene's `family`).
#pragma once

#include <map>
#include <string>

#include "gate/suite.hpp"

namespace rasterproof::bench {

// The suite under `goldens`; false with `why` (the first problem) when it does not load.
bool load_goldens(const std::string& goldens, gate::Suite& suite, std::string& why);

// Scene file stem -> family, for every scene the manifest under `goldens`/hard lists; empty
// when there is no such manifest (or it cannot be read).
std::map<std::string, std::string> hard_families(const std::string& goldens);

}  // namespace rasterproof::bench
