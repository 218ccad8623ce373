#!/usr/bin/env bash
# End-to-end tests of `rasterproof gate` and `rasterproof goldens` (docs/gate.md): every status,
# baselines, flake and skip lists, reruns, JUnit, JSON, shards, bad input, and the goldens'
# reference images. Scenes that crash or hang are real processes: exec adapters (a shell script
# around `rasterproof exec-adapter`) that kill or stop the gate's worker, which is what a driver
# that aborts or deadlocks inside the worker does.
# Usage: gate_test.sh RASTERPROOF SOURCE_DIR
set -uo pipefail
rp="$1"
src="$2"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

CHECK_GREP=-E
# shellcheck source=../../cli/tests/check.sh
. "$src/cli/tests/check.sh"
status_of() {  # status_of RESULTS.json NAME
  jq -r --arg n "$2" '.cases[] | select(.name == $n) | .status' "$1"
}

# A small suite: three demo scenes under new names, in two folders, one with a manifest.
suite="$tmp/suite"
mkdir -p "$suite/a" "$suite/b"
mk() {  # mk FOLDER NAME SOURCE-SCENE
  sed "s/\"name\": \"[^\"]*\"/\"name\": \"$2\"/" "$src/goldens/demos/$3.json" >"$suite/$1/$2.json"
}
mk a square pipeline-split-square
mk a zbuffer pipeline-zbuffer
mk b crash-me pipeline-split-square
mk b hang-me pipeline-zbuffer
mk b flaky pipeline-lines
cat >"$suite/a/manifest.json" <<'JSON'
{"about": "test group", "scenes": {
  "square": {"tests": "the split square", "rule": "primsrast.adoc §Basic Polygon Rasterization"},
  "zbuffer": {"tests": "the z-buffer", "rule": "fragops.adoc §Depth Test"}}}
JSON

# The adapter: the reference, except that it writes to its parent's (the worker's) stderr and
# kills it on crash-me, stops it on hang-me, and fails flaky's first render.
adapter="$tmp/adapter.sh"
cat >"$adapter" <<SH
#!/bin/sh
if [ "\$1" = render ]; then
  if grep -q crash-me "\$2"; then
    echo "<b>driver</b> & co: assertion failed" >/proc/\$PPID/fd/2  # as a driver in the worker would
    kill -SEGV \$PPID; sleep 5
  fi
  if grep -q hang-me "\$2"; then touch "$tmp/hanging"; kill -STOP \$PPID; sleep 5; fi
  if grep -q '"flaky"' "\$2" && [ ! -e "$tmp/flaky-once" ]; then touch "$tmp/flaky-once"; exit 1; fi
fi
exec "$rp" exec-adapter "\$@"
SH
chmod +x "$adapter"

# --- Reference target: everything passes; JUnit and JSON.
check "gate passes on the reference" 0 "Pass: 5" -- \
  "$rp" gate --suite "$suite" --target reference --jobs 2 --junit "$tmp/ref.xml" --json "$tmp/ref.json"
expect "JUnit is well-formed" xmllint --noout "$tmp/ref.xml"
expect "JUnit has one testcase a scene" test "$(xmllint --xpath 'count(//testcase)' "$tmp/ref.xml")" = 5
expect "JSON has one case a scene" test "$(jq '.cases | length' "$tmp/ref.json")" = 5
# The envelope's tightness (docs/oracles.md, "Envelope width"): each case's, summed at the top.
expect "JSON sums the cases' covered pixels" test "$(jq '[.cases[].envelope.covered_pixels] | add' "$tmp/ref.json")" = \
  "$(jq '.envelope.covered_pixels' "$tmp/ref.json")"
expect "... and their tight pixels per family" test "$(jq '[.envelope.by_family[].tight_pixels] | add' "$tmp/ref.json")" = \
  "$(jq '.envelope.tight_pixels' "$tmp/ref.json")"
expect "... the demos here are unlit, some covered" jq -e '.envelope.by_family | keys == ["unlit"] and
  .unlit.covered_pixels > 0 and .unlit.tight_share > 0' "$tmp/ref.json"
expect "the manifest's statement is in the results" \
  test "$(jq -r '.cases[] | select(.name == "a/square") | .tests' "$tmp/ref.json")" = "the split square"

# --- A worker past the memory limit is replaced between jobs (RASTERPROOF_WORKER_MEMORY_MB): with
# a limit of 1 MB every scene gets a fresh worker, and the results are the same.
pids="$tmp/worker-pids"
cat >"$tmp/pid-adapter.sh" <<SH
#!/bin/sh
[ "\$1" = render ] && echo \$PPID >>"$pids"
exec "$rp" exec-adapter "\$@"
SH
chmod +x "$tmp/pid-adapter.sh"
mkdir -p "$tmp/pidsuite"
cp "$suite/a/square.json" "$suite/a/zbuffer.json" "$suite/b/flaky.json" "$tmp/pidsuite/"
check "one worker renders every scene" 0 "Pass: 3" -- \
  "$rp" gate --suite "$tmp/pidsuite" --target "exec:$tmp/pid-adapter.sh" --jobs 1
expect "... one worker process" test "$(sort -u "$pids" | wc -l)" = 1
rm -f "$pids"
check "under a 1-MB limit each scene gets a fresh worker" 0 "Pass: 3" -- \
  env RASTERPROOF_WORKER_MEMORY_MB=1 "$rp" gate --suite "$tmp/pidsuite" --target "exec:$tmp/pid-adapter.sh" --jobs 1
expect "... three worker processes" test "$(sort -u "$pids" | wc -l)" = 3

# --- Every status through the exec adapter. (Under AddressSanitizer the worker's SIGSEGV is
# caught by the sanitizer, which reports and aborts: SIGABRT.)
cat >"$tmp/baseline.csv" <<'CSV'
# known failure: made-up-id
a/zbuffer,Fail
CSV
check "crash, timeout, flake and unexpected pass are told apart" 1 "regression" -- \
  "$rp" gate --suite "$suite" --target "exec:$adapter" --jobs 2 --timeout 10 --retries 1 \
  --baseline "$tmp/baseline.csv" --junit "$tmp/st.xml" --json "$tmp/st.json"
expect "crash-me: Crash" test "$(status_of "$tmp/st.json" b/crash-me)" = Crash
expect "the crash names the signal" \
  grep -qE "SIG(SEGV|ABRT)" <<<"$(jq -r '.cases[] | select(.name == "b/crash-me") | .message' "$tmp/st.json")"
expect "the crash keeps the worker's stderr" \
  grep -q "assertion failed" <<<"$(jq -r '.cases[] | select(.name == "b/crash-me") | .stderr' "$tmp/st.json")"
expect "hang-me: Timeout" test "$(status_of "$tmp/st.json" b/hang-me)" = Timeout
expect "flaky: Flake (failed, then passed on the rerun)" test "$(status_of "$tmp/st.json" b/flaky)" = Flake
expect "zbuffer: UnexpectedPass (the baseline expects Fail)" test "$(status_of "$tmp/st.json" a/zbuffer)" = UnexpectedPass
expect "square: Pass (after the crash and the hang, on fresh workers)" test "$(status_of "$tmp/st.json" a/square)" = Pass
expect "crashed scenes were rerun" test "$(jq '.cases[] | select(.name == "b/crash-me") | .attempts' "$tmp/st.json")" = 2
expect "JUnit with crash output is well-formed" xmllint --noout "$tmp/st.xml"
expect "JUnit escapes the driver's stderr" grep -q "&lt;b&gt;driver&lt;/b&gt; &amp; co" "$tmp/st.xml"
expect "JUnit: 2 errors, 1 failure" \
  test "$(xmllint --xpath 'concat(count(//testcase/error), count(//testcase/failure))' "$tmp/st.xml")" = 21

# --- Expected failures, flake and skip lists: the same run is green.
cat >"$tmp/baseline2.csv" <<'CSV'
# known failure: crashing-driver
b/crash-me,Crash
CSV
printf 'b/hang.*\n' >"$tmp/skips.txt"
printf '# flaky in this test\nb/fla.y\n' >"$tmp/flakes.txt"
rm -f "$tmp/flaky-once"
check "baseline, flakes and skips make it green" 0 "ExpectedFail: 1" -- \
  "$rp" gate --suite "$suite" --target "exec:$adapter" --jobs 2 --timeout 10 --retries 0 \
  --baseline "$tmp/baseline2.csv" --skips "$tmp/skips.txt" --flakes "$tmp/flakes.txt" --json "$tmp/green.json"
expect "the expected failure carries its ID" \
  test "$(jq -r '.cases[] | select(.name == "b/crash-me") | .known_failure' "$tmp/green.json")" = crashing-driver
expect "hang-me: Skip (listed)" test "$(status_of "$tmp/green.json" b/hang-me)" = Skip
expect "flaky: Flake (listed)" test "$(status_of "$tmp/green.json" b/flaky)" = Flake

# --- On a terminal, a progress line; SIGINT stops the run and keeps what was judged.
if command -v script >/dev/null; then
  check "a progress line on a terminal" 0 "\[5/5\] 5 pass" -- \
    script -qec "'$rp' gate --suite '$suite' --target reference --jobs 1" /dev/null
fi
rm -f "$tmp/flaky-once" "$tmp/hanging"
"$rp" gate --suite "$suite" --target "exec:$adapter" --jobs 1 --timeout 60 --retries 0 \
  --json "$tmp/int.json" >"$tmp/int.log" 2>&1 &
gate_pid=$!
for _ in $(seq 300); do [ -e "$tmp/hanging" ] && break; sleep 0.1; done
kill -INT "$gate_pid"
wait "$gate_pid"
rc=$?
expect "SIGINT: exit 130" test "$rc" = 130
expect "SIGINT: the results so far are written" test "$(jq '[.cases[] | select(.status != "Skip")] | length' "$tmp/int.json")" -ge 2
expect "SIGINT: the scene in flight is not run" \
  grep -q "interrupted" <<<"$(jq -r '.cases[] | select(.name == "b/hang-me") | .message' "$tmp/int.json")"

# --- Shards: two shards together are the whole run.
for i in 1 2; do
  check "shard $i/2" 0 "" -- "$rp" gate --suite "$suite" --target reference --shard "$i/2" --json "$tmp/shard$i.json"
done
union=$(jq -r '.cases[] | "\(.name) \(.status)"' "$tmp/shard1.json" "$tmp/shard2.json" | sort)
whole=$(jq -r '.cases[] | "\(.name) \(.status)"' "$tmp/ref.json" | sort)
expect "shards 1/2 + 2/2 = 1/1" test "$union" = "$whole"
expect "shards are disjoint" test "$(jq -r '.cases[].name' "$tmp/shard1.json" "$tmp/shard2.json" | sort | uniq -d)" = ""

# --- A fault injected into the reference fails the scenes that exercise it.
check "an injected tie-rule fault fails the split square" 1 "Fail +a/square" -- \
  "$rp" gate --suite "$suite" --target reference --inject ties-both --retries 0

# --- The reference target's image is the reference (rendered once); with a fault injected the
# reference is rendered apart: a truncating UNORM conversion, which the spec allows, is permitted,
# not exact, where it differs from the reference.
mkdir -p "$tmp/lit/a"
cp "$src/goldens/demos/shading-ambient-diffuse.json" "$tmp/lit/a/lit.json"
check "the reference on a lit scene" 0 "Pass: 1" -- "$rp" gate --suite "$tmp/lit" --target reference --json "$tmp/lit.json"
expect "... every pixel exact" jq -e '.cases[0] | .exact == 9216 and .permitted == 0 and .violation == 0' "$tmp/lit.json"
check "a truncating UNORM conversion under the spec profile" 0 "Pass: 1" -- "$rp" gate --suite "$tmp/lit" \
  --target reference --inject unorm-truncate --profile spec --json "$tmp/lit-trunc.json"
expect "... the truncated pixels permitted, not exact" \
  jq -e '.cases[0] | .exact == 7231 and .permitted == 1985 and .violation == 0' "$tmp/lit-trunc.json"

# --- The target's environment: set for the workers and recorded.
cat >"$tmp/env-adapter.sh" <<SH
#!/bin/sh
[ "\$1" = render ] && [ "\$RP_TEST_SWITCH" != on ] && exit 1
exec "$rp" exec-adapter "\$@"
SH
chmod +x "$tmp/env-adapter.sh"
check "--env reaches the target" 0 "Pass: 5" -- "$rp" gate --suite "$suite" --target "exec:$tmp/env-adapter.sh" \
  --env RP_TEST_SWITCH=on --env RP_OTHER=1 --json "$tmp/env.json"
expect "--env is recorded" test "$(jq -r '.env | join(" ")' "$tmp/env.json")" = "RP_TEST_SWITCH=on RP_OTHER=1"
check "without it the target fails" 1 "Crash" -- "$rp" gate --suite "$suite" --target "exec:$tmp/env-adapter.sh" --retries 0
check "--env needs NAME=VALUE" 2 "expected NAME=VALUE" -- "$rp" gate --suite "$suite" --env JUSTNAME

# --- Bad usage and bad input.
check "unknown target" 2 "unknown target" -- "$rp" gate --suite "$suite" --target nope
check "unknown fault" 2 "unknown fault" -- "$rp" gate --suite "$suite" --inject nope
check "bad shard" 2 "expected I/N" -- "$rp" gate --suite "$suite" --shard 0/2
check "no such suite" 2 "not a folder" -- "$rp" gate --suite "$tmp/none"
printf 'a/square,Wrong\n' >"$tmp/bad-baseline.csv"
check "bad baseline status" 2 "bad-baseline.csv:1: status 'Wrong'" -- \
  "$rp" gate --suite "$suite" --baseline "$tmp/bad-baseline.csv"
printf 'a/(\n' >"$tmp/bad-re.txt"
check "bad regular expression" 2 "bad-re.txt:1: bad regular expression" -- \
  "$rp" gate --suite "$suite" --skips "$tmp/bad-re.txt"
cp -r "$suite" "$tmp/suite2"
cp "$suite/a/square.json" "$tmp/suite2/a/unlisted.json"
check "a scene missing from its folder's manifest" 2 "unlisted.json: not in" -- "$rp" gate --suite "$tmp/suite2"
rm "$tmp/suite2/a/unlisted.json"
echo '{"rasterproof": 1, "framebuffer": {"width": -3}, "draws": []}' >"$tmp/suite2/b/broken.json"
check "a malformed scene is bad input" 2 "bad scene: /framebuffer/width" -- "$rp" gate --suite "$tmp/suite2"
mkdir -p "$tmp/odd"
sed 's/"name": "[^"]*"/"name": "<i>x<\/i>"/' "$src/goldens/demos/pipeline-split-square.json" >"$tmp/odd/a&b<c>.json"
check "odd scene names" 0 "Pass: 1" -- "$rp" gate --suite "$tmp/odd" --junit "$tmp/odd.xml"
expect "JUnit escapes scene names" xmllint --noout "$tmp/odd.xml"

# --- Reference images: unchanged on the committed goldens; an injected fault is a change.
check "goldens check: the reference output is unchanged" 0 " 0 change" -- "$rp" goldens check --suite "$src/goldens"
check "goldens check fails when the reference output changes" 1 "changed +demos/pipeline-split-square" -- \
  "$rp" goldens check --suite "$src/goldens" --inject ties-both
cp -r "$suite" "$tmp/suite3"
check "goldens update writes reference images" 0 "5 scene\(s\), 5 change" -- "$rp" goldens update --suite "$tmp/suite3"
expect "one PNG a scene" test "$(find "$tmp/suite3/reference" -name '*.png' | wc -l)" = 5
check "then check is clean" 0 " 0 change" -- "$rp" goldens check --suite "$tmp/suite3"
rm "$tmp/suite3/b/flaky.json"
check "a removed scene is listed" 0 "removed +b/flaky" -- "$rp" goldens update --suite "$tmp/suite3"
expect "its PNG is gone" test ! -e "$tmp/suite3/reference/b/flaky.png"

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
