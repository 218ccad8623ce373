#include "gate/run_case.hpp"

#include <chrono>
#include <exception>
#include <iostream>
#include <string>

#include "fuzz/known_failures.hpp"
#include "oracles/judge.hpp"
#include "pipeline/render.hpp"
#include "reports/case_artifacts.hpp"
#include "scene/enums.hpp"
#include "scene/features.hpp"
#include "scene/json.hpp"
#include "scene/scene.hpp"

namespace rasterproof::gate {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

reports::Status status_of(targets::RenderStatus s) {
  switch (s) {
    case targets::RenderStatus::ok: return reports::Status::pass;
    case targets::RenderStatus::skip: return reports::Status::skip;
    case targets::RenderStatus::timeout: return reports::Status::timeout;
    case targets::RenderStatus::crash:
    case targets::RenderStatus::target_error: return reports::Status::crash;
  }
  return reports::Status::crash;
}

// Any message about the target's API use (Target::take_usage_messages: the validation layer
// with RASTERPROOF_VK_VALIDATION=1) makes the scene a Crash: the usage, not the rendering, is
// wrong. Returns the first message or "".
std::string validation_message(targets::Target& t) {
  const std::vector<std::string> msgs = t.take_usage_messages();
  return msgs.empty() ? "" : std::to_string(msgs.size()) + " validation message(s), first: " + msgs.front();
}

// "WxH, colour C, depth D, stencil yes|no": a framebuffer's shape, for a message.
std::string shape(std::uint32_t w, std::uint32_t h, scene::ColorFormat c, scene::DepthFormat d, bool stencil) {
  return std::to_string(w) + "x" + std::to_string(h) + ", colour " +
         std::string(scene::to_string<scene::ColorFormat>(c)) + ", depth " +
         std::string(scene::to_string<scene::DepthFormat>(d)) + ", stencil " + (stencil ? "yes" : "no");
}

// Why the target's image cannot be judged against the scene's framebuffer `d` (another size or
// format, or a plane of another length than image::Framebuffer::reshape gives), or "".
std::string shape_mismatch(const scene::Framebuffer& d, const image::Framebuffer& fb) {
  const std::string want = shape(d.width, d.height, d.color, d.depth, d.stencil);
  const std::string got = shape(fb.width, fb.height, fb.color_format, fb.depth_format, fb.has_stencil);
  if (want != got) return "the target's image is " + got + "; the scene's framebuffer is " + want;
  const std::size_t n = fb.pixels();
  const bool planes_ok = fb.color8.size() == (d.color == scene::ColorFormat::rgba8 ? 4 * n : 0) &&
                         fb.color32f.size() == (d.color == scene::ColorFormat::rgba32f ? 4 * n : 0) &&
                         fb.depth.size() == (d.depth != scene::DepthFormat::none ? n : 0) &&
                         fb.stencil.size() == (d.stencil ? n : 0);
  if (!planes_ok)
    return "the target's image has planes of " + std::to_string(fb.color8.size()) + " rgba8 bytes, " +
           std::to_string(fb.color32f.size()) + " rgba32f floats, " + std::to_string(fb.depth.size()) + " depth and " +
           std::to_string(fb.stencil.size()) + " stencil values for " + want + " (image::Framebuffer::reshape)";
  return "";
}

}  // namespace

void record_verdict(const oracles::Verdict& v, std::size_t max_violations, reports::CaseResult& c) {
  c.exact = v.exact;
  c.permitted = v.permitted;
  c.violation = v.violation;
  c.status = v.clean() ? reports::Status::pass : reports::Status::fail;
  c.family = std::string(oracles::family_name(v.family));
  c.covered = v.covered;
  c.tight = v.tight;
  for (std::size_t r = 0; r < oracles::kReasonCount; ++r)
    if (v.by_reason[r]) c.reasons.emplace_back(oracles::reason_name(static_cast<oracles::Reason>(r)));
  for (std::size_t k = 0; k < v.violations.size() && k < max_violations; ++k) {
    const oracles::Violation& x = v.violations[k];
    c.violations.push_back({x.x, x.y, x.draw, x.primitive, std::string(oracles::reason_name(x.reason)), x.bound});
  }
}

reports::CaseResult run_case(targets::Target& target, const oracles::PrecisionProfile& profile, const std::string& name,
                             const std::filesystem::path& scene_file, std::size_t max_violations,
                             const std::filesystem::path* artifacts) {
  const auto t0 = Clock::now();
  scene::LoadResult lr = scene::load_scene_file(scene_file);
  if (!lr.ok()) {
    reports::CaseResult c;
    c.name = name;
    c.path = scene_file.string();
    c.attempts = 1;
    c.status = reports::Status::fail;
    c.bad_input = true;
    c.message = "bad scene: " + lr.errors.front().str();
    if (lr.errors.size() > 1) c.message += " (and " + std::to_string(lr.errors.size() - 1) + " more)";
    return c;
  }
  reports::CaseResult c = run_scene(target, profile, name, *lr.scene, max_violations, true, artifacts);
  c.path = scene_file.string();
  c.seconds = since(t0);
  return c;
}

namespace {

// What a case is before it is rendered: its name, attempt and feature list.
reports::CaseResult new_case(const std::string& name, const scene::Scene& s) {
  reports::CaseResult c;
  c.name = name;
  c.attempts = 1;
  for (scene::Feature f : scene::features(s).list()) c.features.emplace_back(scene::to_string(f));
  return c;
}

// The rest of a case once the target has rendered it: the validation layer's say, the
// reference render (for the exact / permitted split of the passing pixels; without it every
// passing pixel counts as permitted; a target whose image is the reference,
// Target::image_is_reference, is not rendered again), the judge, the known failures, the report
// folder.
void judge_rendered(targets::Target& target, const oracles::PrecisionProfile& profile, const scene::Scene& s,
                    targets::RenderResult& rr, std::size_t max_violations, bool exact_split, reports::CaseResult& c,
                    const std::filesystem::path* artifacts = nullptr) {
  exact_split = exact_split || artifacts != nullptr;
  const bool own_reference = target.image_is_reference();
  image::Framebuffer reference;
  try {
    if (rr.ok()) {
      if (std::string m = validation_message(target); !m.empty()) {
        rr.status = targets::RenderStatus::target_error;
        rr.message = m;
      } else if (std::string why = shape_mismatch(s.framebuffer, rr.fb); !why.empty()) {
        rr.status = targets::RenderStatus::target_error;
        rr.message = why;
      }
    }
    if (rr.ok() && exact_split && !own_reference) reference = pipeline::render(s, pipeline::RenderOptions{});
  } catch (const std::exception& e) {
    rr.status = targets::RenderStatus::target_error;
    rr.message = std::string("target error: ") + e.what();
  }
  if (!rr.ok()) {
    c.status = status_of(rr.status);
    c.message = rr.message;
    return;
  }
  const auto tj = Clock::now();
  const image::Framebuffer* ref = own_reference ? &rr.fb : &reference;
  const oracles::Verdict v = oracles::judge(s, rr.fb, exact_split ? ref : nullptr, profile);
  record_verdict(v, max_violations, c);
  c.judge_seconds = since(tj);
  if (!v.clean()) c.explained_by = fuzz::known_failure(target.name(), profile, s, rr.fb, v);
  if (artifacts) {
    try {
      reports::write_case_artifacts(s, rr.fb, ref, profile, v, *artifacts);
    } catch (const std::exception& e) {
      std::cerr << "rasterproof: cannot write the report folder " << artifacts->string() << ": " << e.what() << "\n";
    }
  }
}

}  // namespace

reports::CaseResult run_scene(targets::Target& target, const oracles::PrecisionProfile& profile,
                              const std::string& name, const scene::Scene& s, std::size_t max_violations,
                              bool exact_split, const std::filesystem::path* artifacts) {
  reports::CaseResult c = new_case(name, s);
  const auto t0 = Clock::now();
  targets::RenderResult rr;
  try {
    rr = target.render(s);
  } catch (const std::exception& e) {
    rr.status = targets::RenderStatus::target_error;
    rr.message = std::string("target error: ") + e.what();
  }
  c.render_seconds = since(t0);
  judge_rendered(target, profile, s, rr, max_violations, exact_split, c, artifacts);
  c.seconds = since(t0);
  return c;
}

std::vector<reports::CaseResult> run_scenes(targets::Target& target, const oracles::PrecisionProfile& profile,
                                            const std::vector<std::string>& names, std::span<const scene::Scene> scenes,
                                            bool exact_split, std::size_t max_violations) {
  const auto t0 = Clock::now();
  std::vector<targets::RenderResult> rr;
  try {
    rr = target.render_many(scenes);
  } catch (const std::exception& e) {
    rr.assign(scenes.size(), {});
    for (targets::RenderResult& r : rr) {
      r.status = targets::RenderStatus::target_error;
      r.message = std::string("target error: ") + e.what();
    }
  }
  const double render_each = since(t0) / double(std::max<std::size_t>(1, scenes.size()));
  std::vector<reports::CaseResult> out;
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    const auto tj = Clock::now();
    reports::CaseResult c = new_case(names[i], scenes[i]);
    c.render_seconds = render_each;
    judge_rendered(target, profile, scenes[i], rr[i], max_violations, exact_split, c);
    c.seconds = render_each + since(tj);
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace rasterproof::gate
