// The `rasterproof` command: one subcommand a use (validate, render, faults, ...).
#include <malloc.h>

#include <cstdlib>
#include <exception>
#include <iostream>
#include <string>
#include <string_view>
#include <vector>

#include "cli/commands.hpp"
#include "scene/limits.hpp"

#ifndef RASTERPROOF_VERSION
#define RASTERPROOF_VERSION "0.0.0"
#endif

namespace {

// --limit NAME=VALUE anywhere on the command line (docs/scene-format.md, "Limits"), applied
// before any scene is read, and passed on to worker processes through RASTERPROOF_LIMITS.
bool apply_limits(int argc, char** argv) {
  std::string spec = std::getenv("RASTERPROOF_LIMITS") ? std::getenv("RASTERPROOF_LIMITS") : "";
  std::string error;
  if (!rasterproof::scene::set_limits("", error)) {
    std::cerr << "rasterproof: RASTERPROOF_LIMITS: " << error << "\n";
    return false;
  }
  for (int i = 1; i < argc; ++i) {
    std::string_view a = argv[i];
    std::string value;
    if (a == "--limit" && i + 1 < argc)
      value = argv[i + 1];
    else if (a.starts_with("--limit="))
      value = std::string(a.substr(8));
    else
      continue;
    if (!rasterproof::scene::set_limits(value, error)) {
      std::cerr << "rasterproof: " << error << "\n";
      return false;
    }
    spec += (spec.empty() ? "" : ",") + value;
  }
  if (!spec.empty()) ::setenv("RASTERPROOF_LIMITS", spec.c_str(), 1);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  // Framebuffers of large scenes stay in the heap between scenes instead of coming back as fresh
  // pages each time (docs/decisions.md, "The CLI keeps its allocations in the heap").
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  CLI::App app{
      "rasterproof: judges a rasterizer's output pixel by pixel against exact, "
      "spec-derived oracles"};
  app.set_version_flag("--version", std::string("rasterproof ") + RASTERPROOF_VERSION);
  app.require_subcommand(1);
  app.fallthrough();                     // --limit after the subcommand too
  std::vector<std::string> limit_specs;  // applied by apply_limits(), listed here for --help
  std::string names;
  for (std::string_view n : rasterproof::scene::limit_names()) names += (names.empty() ? "" : ", ") + std::string(n);
  app.add_option(
         "--limit", limit_specs,
         "Raise or lower a resource limit, NAME=VALUE (repeatable; " + names + "; docs/scene-format.md, Limits)")
      ->allow_extra_args(false);
  if (!apply_limits(argc, argv)) return 2;
  int exit_code = 0;
  rasterproof::cli::register_validate(app, exit_code);
#ifdef RASTERPROOF_HAVE_PIPELINE
  rasterproof::cli::register_render(app, exit_code);
  rasterproof::cli::register_faults(app, exit_code);
#endif
#ifdef RASTERPROOF_HAVE_TARGETS
  rasterproof::cli::register_check(app, exit_code);
  rasterproof::cli::register_targets(app, exit_code);
  rasterproof::cli::register_exec_adapter(app, exit_code);
  rasterproof::cli::register_gate(app, exit_code);
  rasterproof::cli::register_gate_worker(app, exit_code);
  rasterproof::cli::register_goldens(app, exit_code);
  rasterproof::cli::register_fuzz(app, exit_code);
  rasterproof::cli::register_merge(app, exit_code);
  rasterproof::cli::register_reduce(app, exit_code);
  rasterproof::cli::register_report(app, exit_code);
  rasterproof::cli::register_bench(app, exit_code);
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    // --help and --version exit 0; every usage error is exit code 2 (README.md, exit codes).
    return rc == 0 ? 0 : 2;
  } catch (const std::exception& e) {
    std::cerr << "rasterproof: internal error: " << e.what() << "\n";
    return 3;
  }
  return exit_code;
}
