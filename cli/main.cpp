// The `rasterproof` command: one subcommand a use (validate, render, faults, ...).
#include <exception>
#include <iostream>

#include "cli/commands.hpp"

#ifndef RASTERPROOF_VERSION
#define RASTERPROOF_VERSION "0.0.0"
#endif

int main(int argc, char** argv) {
  CLI::App app{"rasterproof: judges a rasterizer's output pixel by pixel against exact, "
               "spec-derived oracles"};
  app.set_version_flag("--version", std::string("rasterproof ") + RASTERPROOF_VERSION);
  app.require_subcommand(1);
  int exit_code = 0;
  rasterproof::cli::register_validate(app, exit_code);
#ifdef RASTERPROOF_HAVE_PIPELINE
  rasterproof::cli::register_render(app, exit_code);
  rasterproof::cli::register_faults(app, exit_code);
#endif
#ifdef RASTERPROOF_HAVE_ORACLES
  rasterproof::cli::register_check(app, exit_code);
#endif
#ifdef RASTERPROOF_HAVE_TARGETS
  rasterproof::cli::register_targets(app, exit_code);
  rasterproof::cli::register_exec_adapter(app, exit_code);
  rasterproof::cli::register_gate(app, exit_code);
  rasterproof::cli::register_gate_worker(app, exit_code);
  rasterproof::cli::register_goldens(app, exit_code);
  rasterproof::cli::register_fuzz(app, exit_code);
  rasterproof::cli::register_merge(app, exit_code);
  rasterproof::cli::register_reduce(app, exit_code);
  rasterproof::cli::register_report(app, exit_code);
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
