// Multi-pass scenes on a target (docs/scene-format.md "passes", docs/targets.md): a decorator
// that renders each stage of a scene (scene/passes.hpp: its passes in order, then its own draws)
// as an ordinary scene on the target it wraps, and substitutes each pass's rendered colour and
// depth, read back from the target, for the textures that name it before the next stage.
//
// Implements: Target over another target (make_target wraps the Vulkan, OpenGL and exec targets;
// the reference target renders passes itself, pipeline/render.hpp), with the features
// multi_pass and pass_texture added (shadow maps on a pass's depth too); a stage the target skips or fails is the
// scene's result, its message naming the pass; render_many batches the scenes without passes.
//
// Does not implement: a pass's output kept on the device (every pass is read back and its colour
// uploaded as the next stage's texture data: the same texels, through the host).
#pragma once

#include <memory>

#include "targets/target.hpp"

namespace rasterproof::targets {

std::unique_ptr<Target> with_passes(std::unique_ptr<Target> inner);

}  // namespace rasterproof::targets
