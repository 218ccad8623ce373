#!/usr/bin/env bash
# End-to-end tests of `rasterproof fuzz` (docs/fuzzing.md): determinism by seed, failures saved
# by signature and reproducible from their saved scene, reduced (and `rasterproof reduce`), kill -9
# then --resume, shards and merge, usage.
# Usage: campaign_test.sh RASTERPROOF SOURCE_DIR [RESUME_CASES (4000)]
# RESUME_CASES: the kill-and-resume campaign's size (the sanitizer build passes a smaller one: its
# cases are slower, and the campaign still runs past the 300 cases at which it is killed).
set -uo pipefail
rp="$1"
src="$2"
resume_cases="${3:-4000}"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
CHECK_GREP=-E
# shellcheck source=../../cli/tests/check.sh
. "$src/cli/tests/check.sh"
outcomes() { jq -r '"\(.case) \(.seed) \(.dist) \(.status) \(.signature // "")"' "$1/cases.jsonl" | sort -n; }

check "a clean campaign on the reference" 0 "Pass: 300" -- "$rp" fuzz --target reference --cases 300 --seed 7 --out "$tmp/a"
expect "one line a case" test "$(wc -l <"$tmp/a/cases.jsonl")" = 300
expect "results.json counts them" test "$(jq .cases "$tmp/a/results.json")" = 300
check "the same seed again" 0 "" -- "$rp" fuzz --target reference --cases 300 --seed 7 --jobs 1 --out "$tmp/b"
expect "the same seed gives the same cases" test "$(outcomes "$tmp/a")" = "$(outcomes "$tmp/b")"

check "an injected fault is found" 1 "NEW failures/" -- \
  "$rp" fuzz --target reference --inject ties-both --cases 150 --out "$tmp/f"
n=0
for d in "$tmp"/f/failures/*/; do
  n=$((n + 1))
  [ -s "$d/signature.txt" ] && [ -s "$d/result.json" ] || { echo "FAIL $d lacks its files"; fail=$((fail + 1)); }
  "$rp" check "$d/scene.json" --inject ties-both >/dev/null
  a=$?
  "$rp" check "$d/scene.json" >/dev/null
  b=$?
  [ "$a" = 1 ] && [ "$b" = 0 ] || { echo "FAIL $d: saved scene with the fault exit $a, without $b"; fail=$((fail + 1)); }
done
expect "failures are saved, one folder a signature" test "$n" = "$(jq '.failures | length' "$tmp/f/results.json")"
expect "each saved scene fails with the fault and passes without it" test "$n" -gt 0

# Each new failure is reduced: a smaller scene with the same signature that fails with the fault
# and passes without it, with the images of both scenes.
prims() { jq '[.draws[] | (.indices // .vertices.position) | length] | add' "$1"; }
bad=0
for d in "$tmp"/f/failures/*/; do
  for f in minimal.json minimal-result.json reduction.json scene-target.png scene-reference.png minimal-target.png minimal-reference.png; do
    [ -s "$d/$f" ] || { echo "  $d lacks $f"; bad=1; }
  done
  [ "$(jq .same_signature "$d/reduction.json")" = true ] || { echo "  $d: the reduced scene's signature differs"; bad=1; }
  [ "$(prims "$d/minimal.json")" -le "$(prims "$d/scene.json")" ] || { echo "  $d: the reduced scene has more vertices"; bad=1; }
  "$rp" check "$d/minimal.json" --inject ties-both >/dev/null
  a=$?
  "$rp" check "$d/minimal.json" >/dev/null
  b=$?
  [ "$a" = 1 ] && [ "$b" = 0 ] || { echo "  $d: the reduced scene with the fault exit $a, without $b"; bad=1; }
done
expect "each new failure is reduced to a scene that fails the same way" test "$bad" = 0
smaller=$(for d in "$tmp"/f/failures/*/; do [ "$(prims "$d/minimal.json")" -lt "$(prims "$d/scene.json")" ] && echo y; done | wc -l)
expect "reduction makes scenes smaller ($smaller of $n)" test "$smaller" -gt 0
expect "results.json has the time spent reducing" test "$(jq '.seconds.reduce > 0' "$tmp/f/results.json")" = true
check "--no-reduce saves failures unreduced" 1 "NEW failures/" -- \
  "$rp" fuzz --target reference --inject ties-both --cases 150 --no-reduce --out "$tmp/fn"
expect "... with their images and no minimal scene" test "$(ls "$tmp"/fn/failures/*/minimal.json 2>/dev/null | wc -l)" = 0 -a \
  "$(ls "$tmp"/fn/failures/*/scene-target.png | wc -l)" -gt 0

# rasterproof reduce: one scene, in a worker.
d=$(ls -d "$tmp"/f/failures/*/ | head -1)
check "rasterproof reduce" 0 "bytes -> " -- "$rp" reduce "$d/scene.json" --inject ties-both -o "$tmp/min.json"
"$rp" check "$tmp/min.json" --inject ties-both >/dev/null
expect "its output fails the same way" test $? = 1 -a "$(prims "$tmp/min.json")" -le "$(prims "$d/scene.json")"
check "reduce: a scene that passes has nothing to reduce" 1 "nothing to reduce" -- "$rp" reduce "$d/scene.json" -o "$tmp/min2.json"
echo '{"framebuffer": 3}' >"$tmp/bad.json"
check "reduce: a malformed scene" 2 "bad scene" -- "$rp" reduce "$tmp/bad.json" -o "$tmp/min3.json"
check "reduce: an unknown target" 3 "unknown target" -- "$rp" reduce "$d/scene.json" --target nope -o "$tmp/min4.json"

# kill -9 mid-campaign, then --resume: every case once, the same outcomes as a run in one go.
"$rp" fuzz --target reference --cases "$resume_cases" --seed 3 --jobs 2 --out "$tmp/r" >/dev/null 2>&1 &
pid=$!
for _ in $(seq 200); do [ "$( { wc -l <"$tmp/r/cases.jsonl"; } 2>/dev/null || echo 0)" -ge 300 ] && break; sleep 0.05; done
kill -9 "$pid"
wait "$pid" 2>/dev/null
killed_at=$(wc -l <"$tmp/r/cases.jsonl")
expect "killed mid-campaign ($killed_at cases written)" test "$killed_at" -lt "$resume_cases"
check "existing results need --resume" 2 "resume" -- "$rp" fuzz --target reference --cases "$resume_cases" --seed 3 --out "$tmp/r"
check "--resume finishes the campaign" 0 "$resume_cases case" -- "$rp" fuzz --target reference --cases "$resume_cases" --seed 3 --resume --out "$tmp/r"
expect "no case twice" test "$(jq -r .case "$tmp/r/cases.jsonl" | sort | uniq -d | wc -l)" = 0
check "the same campaign in one go" 0 "" -- "$rp" fuzz --target reference --cases "$resume_cases" --seed 3 --out "$tmp/r1"
expect "resumed = uninterrupted" test "$(outcomes "$tmp/r")" = "$(outcomes "$tmp/r1")"

# Shards: 1/2 and 2/2 of 100 cases each are the 200 cases of one run.
for i in 1 2; do check "shard $i/2" 0 "" -- "$rp" fuzz --target reference --cases 100 --seed 5 --shard "$i/2" --out "$tmp/s$i"; done
check "one run of 200" 0 "" -- "$rp" fuzz --target reference --cases 200 --seed 5 --out "$tmp/s"
expect "shards together = one run" test "$(cat "$tmp/s1/cases.jsonl" "$tmp/s2/cases.jsonl" | jq -r '"\(.case) \(.seed) \(.status)"' | sort -n)" = \
  "$(jq -r '"\(.case) \(.seed) \(.status)"' "$tmp/s/cases.jsonl" | sort -n)"

check "merge the shards" 0 "200 case" -- "$rp" merge "$tmp/s1" "$tmp/s2" --out "$tmp/m"
expect "merged = one run (cases)" test "$(outcomes "$tmp/m")" = "$(outcomes "$tmp/s")"
expect "merged = one run (results)" test "$(jq -c '[.cases, .statuses, .failures]' "$tmp/m/results.json")" = \
  "$(jq -c '[.cases, .statuses, .failures]' "$tmp/s/results.json")"
for i in 1 2; do "$rp" fuzz --target reference --inject ties-both --cases 60 --seed 9 --shard "$i/2" --out "$tmp/fs$i" >/dev/null; done
"$rp" fuzz --target reference --inject ties-both --cases 120 --seed 9 --out "$tmp/fs" >/dev/null
check "merge shards with failures" 0 "" -- "$rp" merge "$tmp/fs1" "$tmp/fs2" --out "$tmp/fm"
# (Each reduction is the one its shard made, from the shard's first case of the signature.)
expect "merged failures = one run's" test "$(jq -c '[.failures[] | del(.reduction)]' "$tmp/fm/results.json")" = \
  "$(jq -c '[.failures[] | del(.reduction)]' "$tmp/fs/results.json")"
expect "merged failures keep their reductions" test "$(jq '[.failures[] | select(.reduction.same_signature)] | length' "$tmp/fm/results.json")" = \
  "$(jq '.failures | length' "$tmp/fm/results.json")"
expect "their folders are there" test "$(ls "$tmp/fm/failures" | sort)" = "$(ls "$tmp/fs/failures" | sort)"
same_scenes=0
for d in "$tmp"/fs/failures/*/; do
  n=$(basename "$d")
  cmp -s "$d/scene.json" "$tmp/fm/failures/$n/scene.json" && cmp -s "$d/signature.txt" "$tmp/fm/failures/$n/signature.txt" ||
    same_scenes=1
done
expect "each signature's saved scene is its first case's, merged or not" test "$same_scenes" = 0
check "merge refuses two campaigns" 2 "another campaign" -- "$rp" merge "$tmp/s1" "$tmp/a" --out "$tmp/m2"
check "a duration instead of a count" 0 "Pass" -- "$rp" fuzz --target reference --duration 1 --out "$tmp/d"
check "needs --cases or --duration" 2 "--cases N or --duration S" -- "$rp" fuzz --target reference --out "$tmp/x"
check "unknown distribution" 2 "unknown distribution" -- "$rp" fuzz --dist nope --cases 1 --out "$tmp/y"
check "unknown target" 2 "unknown target" -- "$rp" fuzz --target nope --cases 1 --out "$tmp/z"

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
