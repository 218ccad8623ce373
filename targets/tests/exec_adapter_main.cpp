// Test-only stand-in for `rasterproof exec-adapter ...` and `rasterproof targets` (the CLI wires
// the same functions).
#include <CLI/CLI.hpp>

namespace rasterproof::cli {
void register_exec_adapter(CLI::App& app, int& exit_code);
void register_targets(CLI::App& app, int& exit_code);
}  // namespace rasterproof::cli

int main(int argc, char** argv) {
  CLI::App app{"rasterproof exec adapter (test build)"};
  app.require_subcommand(1);
  int exit_code = 0;
  rasterproof::cli::register_exec_adapter(app, exit_code);
  rasterproof::cli::register_targets(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  return exit_code;
}
