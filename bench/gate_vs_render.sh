#!/usr/bin/env bash
# The gate's wall time over a suite against the bare render of the same scenes on the same
# target, measured back to back in one run (this machine is shared: quote the ratio, not the
# seconds). Usage: bench/gate_vs_render.sh [BUILD_DIR] [TARGET] [BASELINE] [SKIP-REGEX]
# e.g. bench/gate_vs_render.sh build/release vulkan goldens/baselines/lavapipe-22.3.6.csv
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build/release}" target="${2:-vulkan}" baseline="${3:-}" skip="${4:-}"
args=(gate --suite goldens --target "$target" --retries 0)
[ -n "$baseline" ] && args+=(--baseline "$baseline")
skips=()
if [ -n "$skip" ]; then printf '%s\n' "$skip" >"${TMPDIR:-/tmp}/gate-bench-skips.txt"; skips=(--skips "${TMPDIR:-/tmp}/gate-bench-skips.txt"); fi
now() { date +%s.%N; }
t0=$(now); "$build/bench/render_suite" goldens "$target" "$skip"; t1=$(now)
for jobs in 1 2; do
  s=$(now); "$build/cli/rasterproof" "${args[@]}" "${skips[@]}" --jobs "$jobs" >/dev/null || true; e=$(now)
  awk -v j="$jobs" -v g="$(echo "$s $e" | awk '{print $2 - $1}')" -v r="$(echo "$t0 $t1" | awk '{print $2 - $1}')" \
    'BEGIN { printf "gate --jobs %d: %.1f s, %.2fx the bare render (%.1f s, whole command)\n", j, g, g / r, r }'

done
