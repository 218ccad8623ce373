// `rasterproof render SCENE --target reference [--inject F]... -o color.png [--depth depth.exr]
// [--stencil stencil.png]`: render a scene on a target and write its planes.
// `rasterproof faults`: list the injectable faults of the reference target, one a line
// (name, then a short description).
// Exit codes (README.md, exit codes): 0 written; 2 bad usage or bad input (scene errors with their JSON
// paths, unknown target, unknown fault); 3 render or I/O error (e.g. an unsupported feature).
#include <algorithm>
#include <exception>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "pipeline/faults.hpp"
#include "pipeline/render.hpp"
#include "scene/image.hpp"
#include "scene/json.hpp"
#ifdef RASTERPROOF_HAVE_TARGETS
#include "targets/target.hpp"
#endif

namespace rasterproof::cli {

void register_render(CLI::App& app, int& exit_code) {
  struct Opts {
    std::string scene, target = "reference", color, depth, stencil;
    std::vector<std::string> inject;
    int subpixel_bits = pipeline::kDefaultSubpixelBits;
    double timeout_s = 60;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* sub = app.add_subcommand("render", "Render a scene on a target and write its images");
  sub->add_option("scene", o->scene, "Scene file (JSON)")->required();
  sub->add_option("--target", o->target, "Target to render on: reference, vulkan[:NAME], gl[:DRIVER], exec:COMMAND")
      ->capture_default_str();
  sub->add_option("--inject", o->inject,
                  "Switch on a fault of the reference target (repeatable; see `rasterproof faults`)");
  sub->add_option("-o,--output", o->color, "Colour image to write (.png or .exr)")->required();
  sub->add_option("--depth", o->depth, "Depth image to write (.exr)");
  sub->add_option("--stencil", o->stencil, "Stencil image to write (.png)");
  sub->add_option("--subpixel-bits", o->subpixel_bits, "Subpixel precision bits of the reference")
      ->capture_default_str();
  sub->add_option("--timeout", o->timeout_s, "Seconds an exec target may take, reading its outputs included")
      ->check(seconds_limit())
      ->capture_default_str();
  sub->callback([o, &exit_code] {
    pipeline::RenderOptions opt;
    opt.subpixel_bits = o->subpixel_bits;
    if (opt.subpixel_bits < 1 || opt.subpixel_bits > pipeline::kMaxSubpixelBits) {
      std::cerr << "rasterproof render: --subpixel-bits must be 1.." << pipeline::kMaxSubpixelBits << "\n";
      exit_code = 2;
      return;
    }
    for (const std::string& name : o->inject) {
      const auto f = pipeline::fault_from_name(name);
      if (!f) {
        std::cerr << "rasterproof render: unknown fault '" << name << "' (`rasterproof faults` lists them)\n";
        exit_code = 2;
        return;
      }
      opt.faults.add(*f);
    }
    scene::LoadResult r = scene::load_scene_file(o->scene);
    if (!r.ok()) {
      for (const auto& d : r.errors) std::cerr << o->scene << ": " << d.str() << "\n";
      exit_code = 2;
      return;
    }
    if (!o->depth.empty() && r.scene->framebuffer.depth == scene::DepthFormat::none) {
      std::cerr << "rasterproof render: --depth: the scene's framebuffer has no depth plane\n";
      exit_code = 2;
      return;
    }
    if (!o->stencil.empty() && !r.scene->framebuffer.stencil) {
      std::cerr << "rasterproof render: --stencil: the scene's framebuffer has no stencil plane\n";
      exit_code = 2;
      return;
    }
#ifdef RASTERPROOF_HAVE_TARGETS
    std::unique_ptr<targets::Target> target;
    if (o->target != "reference") {
      std::string error;
      targets::TargetOptions topt;
      topt.inject = opt.faults;
      topt.exec_timeout_s = o->timeout_s;
      bool target_error = false;
      target = targets::make_target(o->target, topt, error, &target_error);
      if (!target) {
        std::cerr << "rasterproof render: " << error << "\n";
        exit_code = target_error ? 3 : 2;
        return;
      }
    }
#else
    if (o->target != "reference") {
      std::cerr << "rasterproof render: unknown target '" << o->target << "' (available: reference)\n";
      exit_code = 2;
      return;
    }
#endif
    try {
      image::Framebuffer fb;
#ifdef RASTERPROOF_HAVE_TARGETS
      if (target) {
        targets::RenderResult rr = target->render(*r.scene);
        if (!rr.ok()) {
          std::cerr << "rasterproof render: " << o->scene << ": target " << target->name() << ": "
                    << targets::to_string(rr.status) << ": " << rr.message << "\n";
          exit_code = 3;
          return;
        }
        fb = std::move(rr.fb);
      } else
#endif
        fb = pipeline::render(*r.scene, opt);
      image::write_color(fb, o->color);
      if (!o->depth.empty()) image::write_depth(fb, o->depth);
      if (!o->stencil.empty()) image::write_stencil(fb, o->stencil);
      exit_code = 0;
    } catch (const std::exception& e) {
      std::cerr << "rasterproof render: " << o->scene << ": " << e.what() << "\n";
      exit_code = 3;
    }
  });
}

void register_faults(CLI::App& app, int& exit_code) {
  CLI::App* sub = app.add_subcommand("faults", "List the faults the reference target can inject");
  sub->callback([&exit_code] {
    std::size_t width = 0;
    for (const auto& f : pipeline::fault_catalogue()) width = std::max(width, f.name.size());
    for (const auto& f : pipeline::fault_catalogue())
      std::cout << f.name << std::string(width + 2 - f.name.size(), ' ') << f.description << "\n";
    exit_code = 0;
  });
}

}  // namespace rasterproof::cli
