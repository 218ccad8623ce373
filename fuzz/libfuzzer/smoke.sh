#!/usr/bin/env bash
# CTest libfuzzer_smoke (label fuzz): builds the seed corpora (make_corpus.sh) and runs each
# libFuzzer target for 5 s on a copy of its corpus, on the reference target without faults;
# every run must exit 0 (no crash, no abort, no leak, no timeout). libFuzzer's -seed=1 makes the
# mutations the same from run to run (how many fit in 5 s still depends on the machine).
# Usage: smoke.sh BUILD_DIR WORK_DIR   (WORK_DIR is emptied first)
set -euo pipefail
build=$1 work=$2
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
unset RASTERPROOF_FUZZ_TARGET RASTERPROOF_FUZZ_INJECT RASTERPROOF_FUZZ_PROFILE RASTERPROOF_FUZZ_DIST \
      RASTERPROOF_FUZZ_MUTATIONS RASTERPROOF_FUZZ_WRITE_CORPUS
rm -rf "$work"
mkdir -p "$work"
bash "$here/make_corpus.sh" "$build" "$work/seeds"
status=0
for f in scene_parser differential; do
  dir="$work/$f"
  mkdir -p "$dir/corpus" "$dir/artifacts"
  # New inputs go to the first folder (a scratch copy); the seeds stay as they are. Run in the
  # fuzzer's own folder so nothing lands in the caller's.
  rc=0
  (cd "$dir" && "$build/fuzz/libfuzzer/${f}_fuzzer" -seed=1 -max_total_time=5 -timeout=60 -print_final_stats=1 \
      -artifact_prefix="$dir/artifacts/" corpus "$work/seeds/$f") >"$dir/log.txt" 2>&1 || rc=$?
  if [[ $rc -ne 0 ]]; then
    tail -n 80 "$dir/log.txt"
    echo "libfuzzer_smoke: ${f}_fuzzer exited $rc (log: $dir/log.txt, artifacts: $dir/artifacts)"
    status=1
  else
    grep -E '^(Done |stat::)' "$dir/log.txt" || true
    echo "libfuzzer_smoke: ${f}_fuzzer ok"
  fi
done
exit $status
