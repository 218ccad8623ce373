// Resource limits (docs/scene-format.md, "Limits"): what a scene may ask of memory and work,
// checked from its declaration when it is loaded, before a framebuffer, texture or primitive is
// allocated. Defaults keep one `rasterproof check` of a scene within about 4 GiB and a minute on
// a 2-core machine; a user who means more raises a limit with `--limit NAME=VALUE` (any
// command, repeatable) or RASTERPROOF_LIMITS="NAME=VALUE,..." (the gate's and the campaign's
// worker processes inherit it). A scene over a limit is bad input (exit 2) and the error names
// the limit.
//
// These are working limits below the format's own (scene.hpp: kMaxFramebufferDim and the rest),
// which no flag raises.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "scene/json.hpp"
#include "scene/scene.hpp"

namespace rasterproof::scene {

struct Limits {
  std::uint64_t pixels = 4096ull * 4096;  // framebuffer area
  std::uint64_t draws = 4096;
  std::uint64_t vertices = 1000000;          // over all draws
  std::uint64_t primitives = 250000;         // assembled points, lines and triangles, all draws
  std::uint64_t texture_size = 8192;         // texels a side, any texture
  std::uint64_t texels = 1ull << 26;         // over all textures and their mip levels
  std::uint64_t mip_levels = 14;             // levels of a texture (8192 down to 1)
  std::uint64_t scene_bytes = 128ull << 20;  // the scene file's JSON text
  std::uint64_t memory_mib = 4096;           // estimated peak of a check (estimate_memory)
};

// The limits' names as --limit spells them, in the order above.
std::vector<std::string_view> limit_names();

// The limits in effect: the defaults with RASTERPROOF_LIMITS applied (read once).
const Limits& limits();
// Applies "NAME=VALUE[,NAME=VALUE...]" to the limits in effect; false with `error` on an unknown
// name or a value that is not a positive integer.
bool set_limits(std::string_view spec, std::string& error);

// What a check of `s` is estimated to hold at its peak, in bytes: the process itself, the
// target's and the reference's framebuffers and the judge's per-pixel classes, about 4 KiB per
// primitive in the oracle, 16 bytes per texel (floats), the vertices' attributes. Measured on
// this project's own scenes (docs/scene-format.md, "Limits").
std::uint64_t estimate_memory(const Scene& s);
std::uint64_t primitive_count(const Draw& d);

// Every limit `s` exceeds, each at the JSON Pointer of what exceeds it.
std::vector<Diagnostic> check_limits(const Scene& s, const Limits& l = limits());

}  // namespace rasterproof::scene
