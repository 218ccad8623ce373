// Multi-pass scenes (docs/scene-format.md "passes"): a scene's passes render, in order, into
// framebuffers of their own before the scene's draws; a pass's colour attachment is the texture
// of every texture whose source is that pass (PassOutput).
//
// Implements the unrolling every renderer and the oracle share: the scene of one pass alone, or of
// the scene's own draws alone (`stage`), and the substitution of a pass's rendered colour for the
// textures that name it (`resolve_pass`), so a renderer without passes renders each stage as an
// ordinary scene: stage 0 .. passes - 1 are the passes, stage `passes.size()` the scene's draws.
//
// Does not implement: a pass's depth or stencil as a texture.
#pragma once

#include <cstddef>
#include <string>

#include "scene/image.hpp"
#include "scene/scene.hpp"

namespace rasterproof::scene {

// Stage i of `s` as a scene without passes: pass i's name ("scene/pass"), framebuffer, viewport,
// scissor, camera and draws (i == s.passes.size(): the scene's own), with the scene's lights,
// materials, samplers and textures (pass textures stay unresolved until resolve_pass; a stage's
// draws sample only earlier passes' outputs: validation).
Scene stage(const Scene& s, std::size_t i);

// Every texture of `s` whose source is pass `name`'s output takes `fb`'s colour as its texels
// (rgba8: k / 255; rgba32f: the floats).
void resolve_pass(Scene& s, const std::string& name, const image::Framebuffer& fb);

}  // namespace rasterproof::scene
