#!/usr/bin/env bash
# A short fuzzing campaign on lavapipe (docs/fuzzing.md): the first 256 cases of the sound
# mixture in batches of 16 on the real Vulkan target. Every failure must be one of lavapipe's
# known failures (docs/known-failures.md): a new signature fails the test with its folder (a
# lavapipe defect to prove, or an oracle that is wrong). Also: the campaign is deterministic on
# lavapipe (a second run, one case a batch, gives the same statuses: batching changes nothing)
# and its coverage is measured. Exits 77 (CTest: skipped) with the reason when no lavapipe ICD
# is installed.
# Usage: campaign_lavapipe_test.sh RASTERPROOF SOURCE_DIR
set -uo pipefail
rp="$1"
src="$2"
if ! ls /usr/share/vulkan/icd.d/lvp_icd.*.json >/dev/null 2>&1; then
  echo "SKIP: no lavapipe ICD in /usr/share/vulkan/icd.d (apt-get install mesa-vulkan-drivers)"
  exit 77
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# shellcheck source=../../cli/tests/check.sh
. "$src/cli/tests/check.sh"
statuses() { jq -r '"\(.case) \(.status) \(.explained_by // "")"' "$1/cases.jsonl" | sort -n; }

"$rp" fuzz --target vulkan --cases 256 --batch 16 --out "$tmp/a" >"$tmp/a.txt" 2>&1
rc=$?
cat "$tmp/a.txt"
expect "256 cases on lavapipe, no new signature (exit $rc)" test "$rc" = 0 -a "$(jq .cases "$tmp/a/results.json")" = 256
unexplained=$(jq -s '[.[] | select((.status == "Fail" or .status == "Crash" or .status == "Timeout") and (.explained_by // "") == "")] | length' "$tmp/a/cases.jsonl")
expect "every failure is a known failure ($unexplained not)" test "$unexplained" = 0
expect "coverage measured: pairs of state values" test "$(jq '.coverage.pairs.covered > 1000 and .coverage.pairs.total == 5484' "$tmp/a/results.json")" = true
"$rp" fuzz --target vulkan --cases 256 --batch 1 --out "$tmp/b" >/dev/null 2>&1
expect "the same cases one a batch: the same statuses" test "$(statuses "$tmp/a")" = "$(statuses "$tmp/b")"

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
