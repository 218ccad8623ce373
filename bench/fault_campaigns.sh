#!/usr/bin/env bash
# Every catalogue fault injected into the reference, one fuzzing campaign each: the time to the
# first failure (seconds since the campaign started), the cases until then, and the failures
# and signatures found. Usage: bench/fault_campaigns.sh [SECONDS-PER-FAULT] [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
secs="${1:-60}" build="${2:-build/release}"
rp="$build/cli/rasterproof"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
printf '| fault | first failure (s) | cases before it | failures / cases | signatures |\n|---|---|---|---|---|\n'
"$rp" faults | while read -r fault _; do
  "$rp" fuzz --target reference --inject "$fault" --duration "$secs" --out "$out/$fault" >/dev/null 2>&1 || true
  first=$(jq -s '[.[] | select(.status == "Fail")] | min_by(.t) // empty | "\(.t * 100 | round / 100) \(.case)"' -r "$out/$fault/cases.jsonl")
  fails=$(jq -s '[.[] | select(.status == "Fail")] | length' "$out/$fault/cases.jsonl")
  total=$(wc -l <"$out/$fault/cases.jsonl")
  sigs=$(jq '.failures | length' "$out/$fault/results.json")
  printf '| %s | %s | %s | %s / %s | %s |\n' "$fault" "${first% *}" "${first#* }" "$fails" "$total" "$sigs"
done
