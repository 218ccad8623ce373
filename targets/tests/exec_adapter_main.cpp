// Test-only stand-in for `rasterproof exec-adapter ...` (the CLI wires the same function).
#include <CLI/CLI.hpp>

namespace rasterproof::cli {
void register_exec_adapter(CLI::App& app, int& exit_code);
}

int main(int argc, char** argv) {
  CLI::App app{"rasterproof exec adapter (test build)"};
  app.require_subcommand(1);
  int exit_code = 0;
  rasterproof::cli::register_exec_adapter(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  return exit_code;
}
