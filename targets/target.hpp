// Targets: rasterizers under test behind one interface (docs/targets.md).
//
// Implements: the Target interface (render a Scene to colour, and depth and stencil where the
// target can; report a precision profile and the features it supports), the per-render status
// (RenderStatus: ok, skip, crash, timeout, target_error — verdict-level statuses such as Pass or
// Fail belong to the gate, docs/gate.md "Statuses"), and make_target(), which builds a target from its
// command-line spelling:
//   reference          the reference pipeline (pipeline/render.hpp); --inject applies here only;
//                      without a fault its image is the reference (Target::image_is_reference)
//   vulkan             the Vulkan device of Mesa lavapipe (targets/vulkan_target.hpp)
//   vulkan:NAME        the Vulkan device whose name, driver name or index matches NAME
//   gl                 OpenGL on Mesa llvmpipe through EGL, headless (targets/gl_target.hpp)
//   gl:DRIVER          OpenGL on the Gallium software driver DRIVER: softpipe, llvmpipe, zink
//   exec:COMMAND       an external program speaking docs/exec-protocol.md (targets/exec_target.hpp)
// An unsupported feature is a skip with a reason, never a failure; a target that fails to render
// (device lost, out of memory, a missing format, a shader that does not compile) reports
// target_error with the reason, never crashes the caller.
//
// Does not implement: judging (oracles/judge.hpp), baselines or expectations (gate/).
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "oracles/profile.hpp"
#include "pipeline/faults.hpp"
#include "scene/features.hpp"
#include "scene/image.hpp"
#include "scene/scene.hpp"

namespace rasterproof::targets {

enum class RenderStatus : unsigned char { ok, skip, crash, timeout, target_error };
std::string_view to_string(RenderStatus s);

struct RenderResult {
  RenderStatus status = RenderStatus::ok;
  image::Framebuffer fb;  // valid when status == ok
  std::string message;    // skip reason, error reason, or the tail of the program's stderr
  bool ok() const { return status == RenderStatus::ok; }
};

class Target {
 public:
  virtual ~Target() = default;
  virtual std::string name() const = 0;
  virtual oracles::PrecisionProfile profile() const = 0;
  virtual scene::FeatureSet supported_features() const = 0;
  // Why this target cannot render `s` (a skip reason), or nullopt. The default names the first
  // feature of the scene that is not in supported_features().
  virtual std::optional<std::string> unsupported(const scene::Scene& s) const;
  // Renders one scene. Never throws for a target-side failure (see RenderStatus).
  virtual RenderResult render(const scene::Scene& s) = 0;
  // Renders many scenes, batched where the target can (one submission for many scenes).
  // The default renders one at a time. Results are in the order of `scenes`.
  virtual std::vector<RenderResult> render_many(std::span<const scene::Scene> scenes);
  // True when render_many() renders many scenes together (the Vulkan target: one submission);
  // false when it renders them one at a time (the default).
  virtual bool batches() const { return false; }
  // True when render() gives exactly the reference pipeline's image of every scene it renders,
  // pipeline::render(s, pipeline::RenderOptions{}): the reference target without injected
  // faults. A caller that judges against the reference then takes the target's image as the
  // reference instead of rendering the scene again. The default is false.
  virtual bool image_is_reference() const { return false; }
  // Messages about the target's own use of its API since the last call, cleared by the call:
  // the Vulkan target's validation-layer messages with RASTERPROOF_VK_VALIDATION=1. Any message
  // makes the scene just rendered a target error (its API use, not its image, is wrong). The
  // default has none.
  virtual std::vector<std::string> take_usage_messages() { return {}; }
};

struct TargetOptions {
  pipeline::FaultSet inject;       // reference target only
  double exec_timeout_s = 10;      // exec target: time limit per scene (--timeout), reading its outputs included
  bool vulkan_validation = false;  // vulkan target: enable VK_LAYER_KHRONOS_validation
                                   // (also on when RASTERPROOF_VK_VALIDATION=1)
};

// Builds a target from its spelling (see above). On failure returns nullptr and sets `error`:
// bad usage (an unknown spelling, faults given to a target other than reference) or, with
// `*target_error` set, a target that exists but cannot start (its describe fails, no such
// Vulkan device): the commands' exit codes 2 and 3.
std::unique_ptr<Target> make_target(std::string_view spec, const pipeline::FaultSet& inject, std::string& error,
                                    bool* target_error = nullptr);
std::unique_ptr<Target> make_target(std::string_view spec, const TargetOptions& opt, std::string& error,
                                    bool* target_error = nullptr);

// The features of `s` that `supported` lacks; the skip reason for the first one, or nullopt.
std::optional<std::string> missing_feature(const scene::Scene& s, const scene::FeatureSet& supported);
// Feature by its name (scene::to_string(Feature)); nullopt when unknown.
std::optional<scene::Feature> feature_from_name(std::string_view name);
// Every feature (what the reference pipeline supports, less `multisample`).
scene::FeatureSet all_features();

// The reference pipeline as a target.
class ReferenceTarget final : public Target {
 public:
  explicit ReferenceTarget(pipeline::FaultSet faults = {}) : faults_(faults) {}
  std::string name() const override { return "reference"; }
  oracles::PrecisionProfile profile() const override { return oracles::reference_profile(); }
  scene::FeatureSet supported_features() const override;
  RenderResult render(const scene::Scene& s) override;
  bool image_is_reference() const override { return faults_.empty(); }

 private:
  pipeline::FaultSet faults_;
};

}  // namespace rasterproof::targets
