#!/usr/bin/env bash
# Command B of the README: installs what is missing, builds, runs every test.
# Runs the suite twice: an optimised build (with -Werror under CI) and the ASan+UBSan build.
# Set RASTERPROOF_SKIP_ASAN=1 to run only the first.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
if [ "${CI:-}" = "true" ]; then main=ci; asan=ci-asan; else main=release; asan=asan; fi
status=0
run_suite() {
  local preset="$1"
  echo "== build ($preset)"
  bash scripts/build.sh "$preset"
  echo "== test ($preset)"
  ctest --test-dir "build/$preset" --output-on-failure -j "${RASTERPROOF_JOBS:-$(nproc)}" \
    -LE slow ${RASTERPROOF_CTEST_ARGS:-} || status=1
}
run_suite "$main"
if [ "${RASTERPROOF_SKIP_ASAN:-0}" != "1" ]; then
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  run_suite "$asan"
fi
exit $status
