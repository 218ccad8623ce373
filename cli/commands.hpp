// Subcommands of the `rasterproof` program. Each register_* adds one CLI11 subcommand whose
// callback stores its exit code in `exit_code` (README.md, exit codes: 0 clean, 1 verification failure,
// 2 bad usage or bad input, 3 internal or target error).
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace rasterproof::cli {

// A time limit in seconds: a number in [0.001, 86400] (NaN, infinities and words refused).
inline CLI::Validator seconds_limit() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        double v = 0;
        std::size_t used = 0;
        try {
          v = std::stod(s, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used != s.size() || !(v >= 0.001 && v <= 86400))
          return "expected seconds in [0.001, 86400], got '" + s + "'";
        return "";
      },
      "SECONDS");
}

void register_validate(CLI::App& app, int& exit_code);
void register_render(CLI::App& app, int& exit_code);        // cli/render_cmd.cpp
void register_faults(CLI::App& app, int& exit_code);        // cli/render_cmd.cpp
void register_check(CLI::App& app, int& exit_code);         // cli/check_cmd.cpp
void register_targets(CLI::App& app, int& exit_code);       // cli/targets_cmd.cpp
void register_exec_adapter(CLI::App& app, int& exit_code);  // cli/exec_adapter_cmd.cpp
void register_gate(CLI::App& app, int& exit_code);          // cli/gate_cmd.cpp
void register_gate_worker(CLI::App& app, int& exit_code);   // cli/gate_cmd.cpp
void register_goldens(CLI::App& app, int& exit_code);       // cli/goldens_cmd.cpp
void register_fuzz(CLI::App& app, int& exit_code);          // cli/fuzz_cmd.cpp
void register_merge(CLI::App& app, int& exit_code);         // cli/fuzz_cmd.cpp
void register_reduce(CLI::App& app, int& exit_code);        // cli/reduce_cmd.cpp
void register_report(CLI::App& app, int& exit_code);        // cli/report_cmd.cpp
void register_bench(CLI::App& app, int& exit_code);         // cli/bench_cmd.cpp

}  // namespace rasterproof::cli
