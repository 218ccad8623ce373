#!/usr/bin/env bash
# Every fault of the reference pipeline's catalogue (`rasterproof faults`) fails at least one
# golden: the gate over goldens/ on the reference with the fault injected exits 1, and the
# scenes it fails are listed. A fault no golden catches means the goldens miss a feature.
# Usage: faults_fail_goldens.sh RASTERPROOF SOURCE_DIR OUTDIR
set -uo pipefail
rp="$1" src="$2" out="$3"
mkdir -p "$out"
missed=0
while read -r fault _; do
  "$rp" gate --suite "$src/goldens" --target reference --inject "$fault" --retries 0 \
    --json "$out/$fault.json" >"$out/$fault.log" 2>&1
  rc=$?
  failed=$(jq -r '[.cases[] | select(.status == "Fail") | .name] | length' "$out/$fault.json" 2>/dev/null || echo 0)
  if [ "$rc" -ne 1 ] || [ "$failed" -eq 0 ]; then
    echo "MISSED $fault: exit $rc, no golden fails"; missed=$((missed + 1))
  else
    echo "caught $fault: $failed golden(s) fail, e.g. $(jq -r '[.cases[] | select(.status == "Fail") | .name][0:3] | join(", ")' "$out/$fault.json")"
  fi
done < <("$rp" faults)
[ "$missed" -eq 0 ]
