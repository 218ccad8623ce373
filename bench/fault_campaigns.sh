#!/usr/bin/env bash
# Every catalogue fault injected into the reference, one fuzzing campaign each, stopped at its
# first new failure (--stop-after 1) or after SECONDS: the time to the first failure (seconds
# since the campaign started), the cases until then, and the size of the failing case before and
# after reduction (fuzz/reduce.hpp). Usage: bench/fault_campaigns.sh [SECONDS-PER-FAULT] [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
secs="${1:-60}" build="${2:-build/release}"
rp="$build/cli/rasterproof"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
printf '| fault | first failure (s) | cases before it | failing case | reduced to | reduction |\n|---|---|---|---|---|---|\n'
"$rp" faults | while read -r fault _; do
  "$rp" fuzz --target reference --inject "$fault" --duration "$secs" --stop-after 1 --out "$out/$fault" >/dev/null 2>&1 || true
  first=$(jq -s '[.[] | select(.status == "Fail")] | min_by(.t) // empty | "\(.t * 100 | round / 100) \(.case)"' -r "$out/$fault/cases.jsonl")
  red=$(jq -r '.failures[0].reduction // empty | "\(.size_before)|\(.size_after)|\(.tests) tests, \(.seconds * 10 | round / 10) s"' "$out/$fault/results.json")
  if [ -z "$first" ]; then
    printf '| %s | none in %s s | %s | | | |\n' "$fault" "$secs" "$(wc -l <"$out/$fault/cases.jsonl")"
  else
    printf '| %s | %s | %s | %s | %s | %s |\n' "$fault" "${first% *}" "${first#* }" "${red%%|*}" \
      "$(echo "$red" | cut -d'|' -f2)" "${red##*|}"
  fi
done
