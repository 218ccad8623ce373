// The OpenGL targets: Mesa's Gallium software drivers through EGL, headless (docs/targets.md, "gl").
//
// Implements: `gl:softpipe`, `gl:llvmpipe`, `gl:zink` and `gl` (llvmpipe) on a desktop OpenGL
// core context of the surfaceless EGL platform (targets/gl_context.hpp); the precision profile
// from the context's queries (GL_SUBPIXEL_BITS, the point size range and granularity, the aliased
// line width range) and the rules of the OpenGL 4.6 core specification where they differ from
// Vulkan's (lines, points); the supported features from the version and extensions; rendering of
// every state of the scene model with the scene's Vulkan conventions mapped exactly:
//   clip z in [0, w]       glClipControl(_, GL_ZERO_TO_ONE) (GL 4.5 or ARB_clip_control; without
//                          it every scene is a skip: no exact remap of z exists in binary32);
//   framebuffer y          GL's window coordinates are the scene's framebuffer coordinates: the
//                          viewport, the scissor and the rows read back are the scene's as they
//                          are (row 0 of glReadPixels is the scene's top row), with origin
//                          GL_LOWER_LEFT; a negative viewport height (a y flip, which GL's
//                          glViewport cannot take) is origin GL_UPPER_LEFT with the viewport
//                          (x, y + h, w, -h), whose window y is again the scene's;
//   facing                 GL's polygon area has the opposite sign of Vulkan's for the same
//                          window coordinates with origin GL_LOWER_LEFT, and GL_UPPER_LEFT negates
//                          it again, so the front face is mapped per origin;
//   provoking vertex       glProvokingVertex(GL_FIRST/LAST_VERTEX_CONVENTION) (GL 3.2);
//   depth bias             glPolygonOffset(slope, constant) with GL_POLYGON_OFFSET_FILL/LINE/POINT
//                          for the draw's polygon mode, glPolygonOffsetClamp for its clamp;
//   clears                 glClearBuffer* with the scissor test off and every mask open (load-op
//                          clears are not masked), rgba8 colour as the exact UNORM code.
// Shaders are generated per draw (targets/shader_source.hpp), compiled by the driver and cached by
// key (targets/gl_shaders.hpp); the CPU side of a draw is the Vulkan target's (targets/draw_prep.hpp).
// Read back: colour bytes / floats, depth as the UNORM code (d24 from GL_UNSIGNED_INT_24_8) or the
// float's bits, stencil bytes. Any GL error while rendering makes the scene a target error.
//
// Does not implement: multisampling (skip), a hardware GL driver, GLES, batching (one scene at a
// time: render_many is the default).
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "targets/target.hpp"

namespace rasterproof::targets {

struct GlOptions {
  std::string driver = "llvmpipe";  // softpipe, llvmpipe, zink
};

struct GlInfo {
  std::string driver, version, renderer, glsl_version;
  oracles::PrecisionProfile profile;
  scene::FeatureSet features;
  std::vector<std::pair<std::string, std::string>> limits;  // name, value (for `targets`)
};

class GlTarget final : public Target {
 public:
  struct Impl;
  explicit GlTarget(std::unique_ptr<Impl> impl);
  ~GlTarget() override;
  std::string name() const override;
  oracles::PrecisionProfile profile() const override;
  scene::FeatureSet supported_features() const override;
  std::optional<std::string> unsupported(const scene::Scene& s) const override;
  RenderResult render(const scene::Scene& s) override;

  const GlInfo& info() const;
  std::size_t programs_linked() const;

 private:
  std::unique_ptr<Impl> impl_;
};

// nullptr and `error` set when the driver does not start (no EGL or surfaceless platform, the
// driver's screen fails: zink without a Vulkan device, another driver already running in this
// process).
std::unique_ptr<GlTarget> make_gl_target(const GlOptions& opt, std::string& error);

// Each Gallium driver the OpenGL target names, started in turn: its description, or the reason
// it does not start.
struct GlDriverListing {
  std::string driver;
  std::optional<GlInfo> info;
  std::string error;
};
std::vector<GlDriverListing> list_gl_drivers();

}  // namespace rasterproof::targets
