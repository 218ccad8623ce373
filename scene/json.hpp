// Scene files: JSON text <-> Scene, with validation.
//
// Implements: parsing a scene document (nlohmann_json) into scene::Scene with a diagnostic for
// every malformed part, each naming its JSON Pointer path and what was expected
// (`/draws/0/vertices/position/1: expected 4 numbers, got 3`), followed by the semantic checks
// of scene/validate.hpp; writing a Scene back so that every float reads back bit-identical
// (NaN as "nan", infinities as "inf"/"-inf"; a NaN's sign and payload are not kept).
// Never throws on bad input and never recurses deeper than kMaxJsonDepth.
//
// Does not implement: texel generation or file texture decoding (scene/texture.hpp).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "scene/scene.hpp"

namespace rasterproof::scene {

struct Diagnostic {
  std::string path;     // JSON Pointer of the offending value ("" = the document)
  std::string message;  // what was expected / what is wrong
  std::string str() const { return path.empty() ? message : path + ": " + message; }
  bool operator==(const Diagnostic&) const = default;
};

struct LoadResult {
  std::optional<Scene> scene;  // set only when there are no errors
  std::vector<Diagnostic> errors;
  bool ok() const { return scene.has_value(); }
};

// Parses and validates a scene. `base_dir` resolves relative texture file paths.
LoadResult parse_scene(std::string_view text, const std::filesystem::path& base_dir = {});
// Reads, parses and validates a scene file (errors for unreadable/oversized files too).
LoadResult load_scene_file(const std::filesystem::path& path);

nlohmann::json to_json(const Scene& s);
std::string to_json_string(const Scene& s, int indent = 2);
// Writes the scene; throws std::runtime_error with the path on I/O failure.
void save_scene_file(const Scene& s, const std::filesystem::path& path);

// A float as the number written to JSON: the shortest decimal that reads back as the same float.
// Non-finite values are written as the strings "nan", "inf", "-inf".
nlohmann::json float_to_json(float f);

}  // namespace rasterproof::scene
