// `rasterproof exec-adapter [DEVICE FLAGS] describe` and `rasterproof exec-adapter [DEVICE FLAGS]
// render SCENE OUTDIR [--inject F]...`: the reference pipeline speaking the exec protocol
// (docs/exec-protocol.md), so that `--target exec:"rasterproof exec-adapter"` is tested end to end
// and serves as the protocol's worked example.
// Device flags make it another conformant device, one that describes itself with the spec
// profile (oracles/profile.hpp spec_profile(8)) rather than the reference's:
// --binary32-attributes interpolates varyings in float (pipeline/interpolate.hpp),
// --unorm-truncate converts colour to UNORM8 by truncation (pipeline/render.hpp RenderOptions).
// Exit codes (the protocol's): 0 written; 77 skip (reason on stderr, e.g. samples > 1);
// 2 bad usage or bad scene; 3 render or I/O error.
#include <exception>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "pipeline/faults.hpp"
#include "pipeline/render.hpp"
#include "scene/image.hpp"
#include "scene/json.hpp"
#include "targets/exec_target.hpp"
#include "targets/target.hpp"

namespace rasterproof::cli {

namespace {

struct Device {
  bool binary32_attributes = false;
  bool unorm_truncate = false;
  bool reference() const { return !binary32_attributes && !unorm_truncate; }
  // The name and profile `describe` prints: the reference's, or the spec's for a device whose
  // arithmetic the reference profile does not describe.
  std::string name() const {
    std::string n = reference() ? "rasterproof-reference" : "rasterproof-spec-device";
    if (binary32_attributes) n += "+binary32-attributes";
    if (unorm_truncate) n += "+unorm-truncate";
    return n;
  }
  oracles::PrecisionProfile profile() const {
    return reference() ? targets::ReferenceTarget().profile() : oracles::spec_profile(8);
  }
};

// The reference pipeline under `opt`, as ReferenceTarget::render does it: a scene needing a
// feature the pipeline lacks, or one it throws Unsupported for, is a skip.
targets::RenderResult render_scene(const scene::Scene& s, const pipeline::RenderOptions& opt) {
  targets::RenderResult r;
  if (auto why = targets::missing_feature(s, targets::ReferenceTarget().supported_features())) {
    r.status = targets::RenderStatus::skip;
    r.message = *why;
    return r;
  }
  try {
    r.fb = pipeline::render(s, opt);
  } catch (const pipeline::Unsupported& e) {
    r.status = targets::RenderStatus::skip;
    r.message = e.what();
  } catch (const std::exception& e) {
    r.status = targets::RenderStatus::target_error;
    r.message = e.what();
  }
  return r;
}

int write_outputs(const image::Framebuffer& fb, const std::string& outdir) {
  try {
    const std::filesystem::path out(outdir);
    std::filesystem::create_directories(out);
    const bool f32 = fb.color_format == scene::ColorFormat::rgba32f;
    image::write_color(fb, out / (f32 ? "color.exr" : "color.png"));
    if (fb.depth_format != scene::DepthFormat::none) image::write_depth(fb, out / "depth.exr");
    if (fb.has_stencil) image::write_stencil(fb, out / "stencil.png");
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "rasterproof exec-adapter: " << e.what() << "\n";
    return 3;
  }
}

struct RenderArgs {
  std::string scene, outdir;
  std::vector<std::string> inject;
};

int run_render(const RenderArgs& a, const Device& dev) {
  pipeline::RenderOptions opt;
  opt.binary32_attributes = dev.binary32_attributes;
  opt.truncate_unorm = dev.unorm_truncate;
  for (const std::string& name : a.inject) {
    const auto f = pipeline::fault_from_name(name);
    if (!f) {
      std::cerr << "rasterproof exec-adapter: unknown fault '" << name << "'\n";
      return 2;
    }
    opt.faults.add(*f);
  }
  scene::LoadResult r = scene::load_scene_file(a.scene);
  if (!r.ok()) {
    for (const auto& d : r.errors) std::cerr << a.scene << ": " << d.str() << "\n";
    return 2;
  }
  const targets::RenderResult res = render_scene(*r.scene, opt);
  if (res.status == targets::RenderStatus::skip) {
    std::cerr << res.message << "\n";
    return targets::kExecSkipStatus;
  }
  if (!res.ok()) {
    std::cerr << "rasterproof exec-adapter: " << res.message << "\n";
    return 3;
  }
  return write_outputs(res.fb, a.outdir);
}

}  // namespace

void register_exec_adapter(CLI::App& app, int& exit_code) {
  auto dev = std::make_shared<Device>();
  auto args = std::make_shared<RenderArgs>();
  CLI::App* sub =
      app.add_subcommand("exec-adapter", "The reference pipeline behind the exec protocol (docs/exec-protocol.md)");
  sub->require_subcommand(1);
  sub->add_flag("--binary32-attributes", dev->binary32_attributes,
                "Interpolate varyings in float (binary32) instead of double; describes the spec profile");
  sub->add_flag("--unorm-truncate", dev->unorm_truncate,
                "Convert colour to UNORM8 by truncation instead of rounding; describes the spec profile");
  CLI::App* describe = sub->add_subcommand("describe", "Print the precision profile and features (JSON)");
  describe->callback([dev, &exit_code] {
    std::cout << targets::describe_json(dev->name(), dev->profile(), targets::ReferenceTarget().supported_features())
              << "\n";
    exit_code = 0;
  });
  CLI::App* render = sub->add_subcommand("render", "Render SCENE into OUTDIR/color.png, depth.exr, stencil.png");
  render->add_option("scene", args->scene, "Scene file (JSON)")->required();
  render->add_option("outdir", args->outdir, "Folder to write the images into")->required();
  render->add_option("--inject", args->inject, "Switch on a fault of the reference pipeline (repeatable)");
  render->callback([dev, args, &exit_code] { exit_code = run_render(*args, *dev); });
}

}  // namespace rasterproof::cli
