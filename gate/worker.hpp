// The gate's worker process (`rasterproof gate-worker`, started by the gate, not by users): it
// builds the target once, says hello, then judges one scene for each request it reads.
//
// Protocol (docs/gate.md, "Worker processes"), one JSON document a line:
//   worker -> gate, on file descriptor 3: {"hello": true, "target": NAME, "profile": NAME}, or
//     {"hello": false, "error": WHY} (and exit 2) when the target or profile cannot be made;
//     then for each request {"id": N, "result": CaseResult} (reports::to_json).
//   gate -> worker, on standard input: {"id": N, "name": NAME, "path": FILE}, or for a generated
//     case (fuzzing campaigns) {"id": N, "name": NAME, "generate": {"seed": S, "dist": D}}: the
//     scene is fuzz::campaign_scene(S, D), judged without the reference render (gate/run_case.hpp),
//     and the result carries "generate_seconds";
//     {"id": N, "batch": [{"seed": S, "dist": D, "name": NAME}, ...]}: many generated cases in
//     one submission, answered {"id": N, "results": [CaseResult, ...]};
//     {"id": N, "name": NAME, "reduce": {"seed": S, "dist": D | "path": FILE, "signature": SIG,
//     "max_tests": K, "max_seconds": T[, "images": DIR]}}: the case reduced (gate/reduce_case.hpp;
//     with "images", DIR/{scene,minimal}-{target,reference}.png are written too), answered
//     {"id": N, "result": ..., "reduced": SCENE, "reduce": {"tests", "accepted", "seconds",
//     "budget_exhausted", "size_before", "size_after"}}.
//   A path or generate request with "artifacts": DIR also writes the case's report folder there
//   (reports/case_artifacts.hpp).
// The worker exits 0 at the end of its input. Its standard output is not used (drivers may write
// there); its standard error is kept by the gate and shown when the worker dies.
#pragma once

#include <string>
#include <vector>

namespace rasterproof::gate {

struct WorkerConfig {
  std::string target = "reference";
  std::vector<std::string> inject;
  std::string profile = "target";
  double timeout_s = 60;  // also the exec target's own limit per scene
};

// The argv of the gate-worker subcommand for `config` after the program and subcommand names.
std::vector<std::string> worker_arguments(const WorkerConfig& config);

// The worker's main loop; returns its exit code.
int worker_main(const WorkerConfig& config, int result_fd = 3);

}  // namespace rasterproof::gate
