// Multi-pass scenes (docs/scene-format.md "passes"): a scene's passes render, in order, into
// framebuffers of their own before the scene's draws; a pass's colour attachment is the texture
// of every texture whose source is that pass (PassOutput).
//
// Implements the unrolling every renderer and the oracle share: the scene of one pass alone, or of
// the scene's own draws alone (`stage`), and the substitution of a pass's rendered colour for the
// textures that name it (`resolve_pass`), so a renderer without passes renders each stage as an
// ordinary scene: stage 0 .. passes - 1 are the passes, stage `passes.size()` the scene's draws.
//
// A pass's depth attachment is a texture too (PassOutput aspect depth: texels (d, 0, 0, 1)), and a
// shadow map on such a texture takes its pass's light matrix (shadow_matrix), which stage() and
// resolve_pass write into the draws so that a stage needs no passes to know it.
//
// Does not implement: a pass's stencil as a texture.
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

// Pass i's shadow matrix: world space to (s w, t w, z w, w) of its depth attachment: the pass
// camera's projection * view, then the viewport transform (vertex.adoc §Coordinate
// Transformations: x_f = (p_x / 2) x_d + o_x, likewise y; z_f = p_z z_d + o_z) divided by the
// framebuffer's size, so that (s, t) are normalised texture coordinates of the pass's pixels and
// z its depth; composed in double, rounded to float once.
Mat4 shadow_matrix(const Scene& s, std::size_t i);

// A shadow map's matrix: its own, or its depth texture's pass's (identity for neither, which
// validation rejects).
Mat4 shadow_matrix_of(const Scene& s, const Shadow& m);

// Every texture of `s` whose source is pass `name`'s output takes `fb`'s colour as its texels
// (rgba8: k / 255; rgba32f: the floats), and every texture whose source is its depth takes `fb`'s
// depth (d, 0, 0, 1) (d16/d24: float(k / (2^n - 1)); d32f: the float). Shadow maps on its depth
// keep its matrix. Throws std::invalid_argument when a texture samples the depth and `fb` has no
// depth plane.
void resolve_pass(Scene& s, const std::string& name, const image::Framebuffer& fb);

}  // namespace rasterproof::scene
