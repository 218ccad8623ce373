#include "targets/target.hpp"

#include <cstdlib>
#include <exception>

#include "pipeline/render.hpp"
#include "targets/exec_target.hpp"
#include "targets/gl_target.hpp"
#include "targets/pass_chain.hpp"
#include "targets/vulkan_target.hpp"

namespace rasterproof::targets {

std::string_view to_string(RenderStatus s) {
  switch (s) {
    case RenderStatus::ok: return "ok";
    case RenderStatus::skip: return "skip";
    case RenderStatus::crash: return "crash";
    case RenderStatus::timeout: return "timeout";
    case RenderStatus::target_error: return "target_error";
  }
  return "?";
}

std::optional<scene::Feature> feature_from_name(std::string_view name) {
  for (std::size_t i = 0; i < scene::kFeatureCount; ++i) {
    const auto f = static_cast<scene::Feature>(i);
    if (scene::to_string(f) == name) return f;
  }
  return std::nullopt;
}

scene::FeatureSet all_features() {
  scene::FeatureSet s;
  for (std::size_t i = 0; i < scene::kFeatureCount; ++i) s.add(static_cast<scene::Feature>(i));
  return s;
}

std::optional<std::string> missing_feature(const scene::Scene& s, const scene::FeatureSet& supported) {
  for (scene::Feature f : scene::features(s).list())
    if (!supported.has(f)) return "feature '" + std::string(scene::to_string(f)) + "' not supported";
  return std::nullopt;
}

std::optional<std::string> Target::unsupported(const scene::Scene& s) const {
  return missing_feature(s, supported_features());
}

std::vector<RenderResult> Target::render_many(std::span<const scene::Scene> scenes) {
  std::vector<RenderResult> out;
  out.reserve(scenes.size());
  for (const scene::Scene& s : scenes) out.push_back(render(s));
  return out;
}

scene::FeatureSet ReferenceTarget::supported_features() const {
  // Everything (multisampling: 1, 2, 4 or 8 samples, pipeline/render.hpp).
  scene::FeatureSet all;
  for (std::size_t i = 0; i < scene::kFeatureCount; ++i) all.add(static_cast<scene::Feature>(i));
  return all;
}

RenderResult ReferenceTarget::render(const scene::Scene& s) {
  RenderResult r;
  if (auto why = unsupported(s)) {
    r.status = RenderStatus::skip;
    r.message = *why;
    return r;
  }
  pipeline::RenderOptions opt;
  opt.faults = faults_;
  try {
    r.fb = pipeline::render(s, opt);
  } catch (const pipeline::Unsupported& e) {
    r.status = RenderStatus::skip;
    r.message = e.what();
  } catch (const std::exception& e) {
    r.status = RenderStatus::target_error;
    r.message = e.what();
  }
  return r;
}

std::unique_ptr<Target> make_target(std::string_view spec, const pipeline::FaultSet& inject, std::string& error,
                                    bool* target_error) {
  TargetOptions opt;
  opt.inject = inject;
  return make_target(spec, opt, error, target_error);
}

std::unique_ptr<Target> make_target(std::string_view spec, const TargetOptions& opt, std::string& error,
                                    bool* target_error) {
  if (target_error) *target_error = false;
  if (spec == "reference") return std::make_unique<ReferenceTarget>(opt.inject);
  if (!opt.inject.empty()) {
    error = "--inject applies to the reference target only (target '" + std::string(spec) + "')";
    return nullptr;
  }
  if (spec == "vulkan" || spec.starts_with("vulkan:")) {
    VulkanOptions vo;
    if (spec.size() > 7) vo.device = std::string(spec.substr(7));
    vo.validation = opt.vulkan_validation;
    auto t = make_vulkan_target(vo, error);
    if (!t && target_error) *target_error = true;
    return with_passes(std::move(t));
  }
  if (spec == "gl" || spec.starts_with("gl:")) {
    GlOptions go;
    if (spec.size() > 3) go.driver = std::string(spec.substr(3));
    auto t = make_gl_target(go, error);
    if (!t && target_error) *target_error = true;
    return with_passes(std::move(t));
  }
  if (spec.starts_with("exec:")) {
    ExecOptions eo;
    eo.command = std::string(spec.substr(5));
    eo.timeout_s = opt.exec_timeout_s;
    if (eo.command.empty()) {
      error = "exec: needs a command (exec:COMMAND)";
      return nullptr;
    }
    auto t = make_exec_target(eo, error);
    if (!t && target_error) *target_error = true;
    return with_passes(std::move(t));
  }
  error = "unknown target '" + std::string(spec) +
          "' (available: reference, vulkan, vulkan:NAME, gl, gl:softpipe, gl:llvmpipe, gl:zink, exec:COMMAND)";
  return nullptr;
}

}  // namespace rasterproof::targets
