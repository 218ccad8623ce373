// The reference render: a Scene in, an image::Framebuffer out.
//
// Implements: the whole pipeline of this folder, draw by draw in scene order, onto a
// framebuffer cleared to the scene's clear values: vertex -> assemble -> clip -> viewport
// (divide, transform, snap) -> setup (facing, cull) -> raster -> interpolate -> fragment_ops.
// Each draw is resolved once (resolve_draw in render.cpp): the faults in RenderOptions are
// applied to its state there, and the fragment program and interpolator are picked for the
// features it uses, so nothing per pixel depends on a disabled stage or on a fault flag.
// Polygon mode line/point draws a culled-and-clipped polygon's edges with the line rasterizer
// and its vertices with the point rasterizer (the facing and depth bias stay the polygon's).
// A scene with passes (scene/passes.hpp) renders each pass first, as a scene of its own, and
// substitutes its colour for the textures that name it (fault pass-output-stale: the pass as
// cleared). Pure: no I/O, no globals; deterministic. A large frame is split into row bands rendered on
// threads of their own (RenderOptions::threads, pipeline/bands.hpp), each running every draw in
// scene order over its band; the image is bit for bit the one-thread image.
//
// Lighting and texturing are the draw's shader (pipeline/shader.hpp): per-vertex outputs after
// the vertex stage, the fragment function before the fragment operations. The covered runs of
// an unlit, untextured triangle (no alpha test, no stencil) go through the fused span kernel
// (pipeline/span_kernel.hpp) instead of batches, Phong-lit fragments through the Phong kernel
// (pipeline/phong_kernel.hpp): the same images (RenderOptions::kernels).
// Multisampled scenes render sample by sample and resolve (scene/multisample.hpp; render.cpp
// render_multisampled).
// Does not implement: 16 samples (throws Unsupported), anything fragment_ops.hpp lists.
// NaN/Inf and huge inputs: a primitive with a non-finite clip position is discarded (clip.hpp);
// a primitive with a vertex outside the snapping range after clipping is discarded
// (viewport.hpp); non-finite colours write 0 to rgba8 and are stored as is in rgba32f; a
// non-finite or non-positive point size draws size 1, line width likewise; depth is finite by
// construction (z/w clamped, then [0, 1]); no input makes a loop run longer than the pixels of
// the framebuffer allow.
#pragma once

#include <stdexcept>

#include "pipeline/faults.hpp"
#include "pipeline/lanes.hpp"
#include "pipeline/raster.hpp"
#include "pipeline/viewport.hpp"
#include "scene/image.hpp"
#include "scene/scene.hpp"

namespace rasterproof::pipeline {

// A valid scene that the reference pipeline does not render (e.g. samples > 1).
struct Unsupported : std::runtime_error {
  using std::runtime_error::runtime_error;
};

inline constexpr float kMaxPointSize = 2048;  // pixels (pointSizeRange upper bound we model)
inline constexpr int kMaxLineWidth = 64;      // fragments (lineWidthRange upper bound we model)

struct RenderOptions {
  int subpixel_bits = kDefaultSubpixelBits;  // 1..kMaxSubpixelBits; else std::invalid_argument
  FillRule fill_rule = FillRule::top_left;
  SnapRule snap = SnapRule::nearest_even;
  // Varyings interpolated in float (binary32) instead of double (interpolate.hpp); a conformant
  // device's arithmetic, off by default.
  bool binary32_attributes = false;
  // Colour float -> UNORM8 by truncation (the lower of the two neighbours) instead of round to
  // nearest: the spec allows either (fundamentals.adoc §Conversion from Floating-Point to
  // Normalized Fixed-Point), so this is a conformant device's choice, off by default (the fault
  // unorm-truncate does the same to a render judged under the reference's own profile).
  bool truncate_unorm = false;
  // Row bands rendered on threads of their own (pipeline/bands.hpp): 0 the default (one a
  // hardware thread, at most kMaxRenderThreads, for a framebuffer of at least kBandedMinPixels;
  // one below), n > 0: n (at most kMaxRenderThreads, at most one a row). The image is the same
  // for every value. Negative: std::invalid_argument.
  int threads = 0;
  // The lane kernels (pipeline/lanes.hpp: unlit triangles' covered runs, Phong-lit fragments)
  // in the widest form the CPU runs (the default), in their baseline form, or off (the scalar
  // code alone). The image is the same for every value.
  Kernels kernels = Kernels::best;
  FaultSet faults;
};

image::Framebuffer render(const scene::Scene& s, const RenderOptions& opt = {});
// The same render into `fb`, reusing its planes' storage (no allocation when the formats and
// size are unchanged: what a benchmark or a fuzzing loop wants).
void render_into(const scene::Scene& s, const RenderOptions& opt, image::Framebuffer& fb);
// Renders one draw of `s` onto `fb` (which has the scene's formats and size), on the calling thread.
void render_draw(const scene::Scene& s, const scene::Draw& d, const RenderOptions& opt, image::Framebuffer& fb);

}  // namespace rasterproof::pipeline
