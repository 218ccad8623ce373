// `rasterproof exec-adapter describe` and `rasterproof exec-adapter render SCENE OUTDIR
// [--inject F]...`: the reference pipeline speaking the exec protocol (docs/exec-protocol.md), so
// that `--target exec:"rasterproof exec-adapter"` is tested end to end and serves as the protocol's
// worked example.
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

void register_exec_adapter(CLI::App& app, int& exit_code) {
  struct Opts {
    std::string scene, outdir;
    std::vector<std::string> inject;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* sub =
      app.add_subcommand("exec-adapter", "The reference pipeline behind the exec protocol (docs/exec-protocol.md)");
  sub->require_subcommand(1);
  CLI::App* describe = sub->add_subcommand("describe", "Print the precision profile and features (JSON)");
  describe->callback([&exit_code] {
    targets::ReferenceTarget ref;
    std::cout << targets::describe_json("rasterproof-reference", ref.profile(), ref.supported_features()) << "\n";
    exit_code = 0;
  });
  CLI::App* render = sub->add_subcommand("render", "Render SCENE into OUTDIR/color.png, depth.exr, stencil.png");
  render->add_option("scene", o->scene, "Scene file (JSON)")->required();
  render->add_option("outdir", o->outdir, "Folder to write the images into")->required();
  render->add_option("--inject", o->inject, "Switch on a fault of the reference pipeline (repeatable)");
  render->callback([o, &exit_code] {
    pipeline::FaultSet faults;
    for (const std::string& name : o->inject) {
      const auto f = pipeline::fault_from_name(name);
      if (!f) {
        std::cerr << "rasterproof exec-adapter: unknown fault '" << name << "'\n";
        exit_code = 2;
        return;
      }
      faults.add(*f);
    }
    scene::LoadResult r = scene::load_scene_file(o->scene);
    if (!r.ok()) {
      for (const auto& d : r.errors) std::cerr << o->scene << ": " << d.str() << "\n";
      exit_code = 2;
      return;
    }
    targets::ReferenceTarget ref(faults);
    const targets::RenderResult res = ref.render(*r.scene);
    if (res.status == targets::RenderStatus::skip) {
      std::cerr << res.message << "\n";
      exit_code = targets::kExecSkipStatus;
      return;
    }
    if (!res.ok()) {
      std::cerr << "rasterproof exec-adapter: " << res.message << "\n";
      exit_code = 3;
      return;
    }
    try {
      const std::filesystem::path out(o->outdir);
      std::filesystem::create_directories(out);
      const bool f32 = res.fb.color_format == scene::ColorFormat::rgba32f;
      image::write_color(res.fb, out / (f32 ? "color.exr" : "color.png"));
      if (res.fb.depth_format != scene::DepthFormat::none) image::write_depth(res.fb, out / "depth.exr");
      if (res.fb.has_stencil) image::write_stencil(res.fb, out / "stencil.png");
      exit_code = 0;
    } catch (const std::exception& e) {
      std::cerr << "rasterproof exec-adapter: " << e.what() << "\n";
      exit_code = 3;
    }
  });
}

}  // namespace rasterproof::cli
