// The exec target: any rasterizer program, in any language, behind docs/exec-protocol.md.
//
// Implements: `COMMAND describe` (stdout: a JSON object with the precision profile and the
// supported features, parsed by parse_describe) and `COMMAND render SCENE.json OUTDIR` (writes
// OUTDIR/color.png, or color.exr for an rgba32f framebuffer, and optionally depth.exr and
// stencil.png, then exits 0). COMMAND is a simple shell command: a program and its arguments, run as
// /bin/sh -c 'exec COMMAND "$@"' (so the program itself is the process watched). Each run gets its own process group;
// past the time limit the whole group gets SIGKILL -> Timeout. A non-zero exit or a signal -> Crash with the tail of
// stderr kept (the last kStderrTail bytes); exit status 77 -> Skip with stderr as the reason; missing or malformed
// output -> Crash with the reason. Scenes are written to a fresh temporary folder with texture file paths made
// absolute.
//
// Does not implement: keeping a program alive across scenes (one process a scene), sandboxing.
#pragma once

#include <memory>
#include <string>

#include "targets/target.hpp"

namespace rasterproof::targets {

inline constexpr std::size_t kStderrTail = 4096;  // bytes of stderr kept in a Crash message
inline constexpr int kExecSkipStatus = 77;        // exit status meaning "skip" (automake's)

struct ExecOptions {
  std::string command;
  double timeout_s = 10;  // per render (describe: the same limit)
};

struct ProcessResult {
  bool started = false;
  bool timed_out = false;
  int exit_code = -1;    // when exited normally
  int signal = 0;        // when killed by a signal
  std::string out;       // stdout (describe)
  std::string err_tail;  // last kStderrTail bytes of stderr
  std::string error;     // why it did not start
};
// Runs /bin/sh -c 'exec COMMAND "$@"' sh ARGS... in its own process group, with a time limit.
ProcessResult run_process(const std::string& command, const std::vector<std::string>& args, double timeout_s);

struct Description {
  std::string name;
  oracles::PrecisionProfile profile;
  scene::FeatureSet features;
};
// Parses a describe document; false and `error` set when malformed.
bool parse_describe(const std::string& json_text, Description& out, std::string& error);
// The describe document of a target (what `rasterproof exec-adapter describe` prints).
std::string describe_json(const std::string& name, const oracles::PrecisionProfile& p,
                          const scene::FeatureSet& features);

class ExecTarget final : public Target {
 public:
  ExecTarget(ExecOptions opt, Description d) : opt_(std::move(opt)), desc_(std::move(d)) {}
  std::string name() const override { return "exec:" + opt_.command; }
  oracles::PrecisionProfile profile() const override { return desc_.profile; }
  scene::FeatureSet supported_features() const override { return desc_.features; }
  RenderResult render(const scene::Scene& s) override;

 private:
  ExecOptions opt_;
  Description desc_;
};

// Runs `COMMAND describe`; nullptr and `error` set when it fails or prints a malformed document.
std::unique_ptr<ExecTarget> make_exec_target(const ExecOptions& opt, std::string& error);

}  // namespace rasterproof::targets
