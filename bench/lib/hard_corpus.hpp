// The hard-case corpus's families (goldens/hard/manifest.json: each scene's `family`), for the
// sections that report the oracle per family.
#pragma once

#include <map>
#include <string>

namespace rasterproof::bench {

// Scene file stem -> family, for every scene the manifest under `goldens`/hard lists; empty
// when there is no such manifest (or it cannot be read).
std::map<std::string, std::string> hard_families(const std::string& goldens);

}  // namespace rasterproof::bench
