#!/usr/bin/env bash
# The hard cases (goldens/hard, docs/gate.md "The hard cases") gated on one target:
# `rasterproof gate --suite goldens/hard` with the corpus's baseline, then each scene's status
# against its manifest entry's `expect` for that target: "pass" must be Pass, "known failure: ID"
# must be ExpectedFail with that ID named by the baseline and explaining the violations. Against
# lavapipe it exits 77 (CTest: skipped) with the reason when no lavapipe ICD is installed.
# On the reference it also injects each fault a scene's `expect.catches` names and checks that the
# scene then fails under that profile.
# Usage: gate_hard.sh RASTERPROOF SOURCE_DIR TARGET OUTDIR
set -uo pipefail
rp="$1" src="$2" target="$3" out="$4"
suite="$src/goldens/hard" baseline="$src/goldens/baselines/lavapipe-22.3.6-hard.csv"
mkdir -p "$out"
case "$target" in
  reference) key=reference ;;
  vulkan)
    key=lavapipe
    if ! ls /usr/share/vulkan/icd.d/lvp_icd.*.json >/dev/null 2>&1; then
      echo "SKIP: no lavapipe ICD in /usr/share/vulkan/icd.d (apt-get install mesa-vulkan-drivers)"
      exit 77
    fi ;;
  *) echo "gate_hard.sh: target reference or vulkan, not $target"; exit 2 ;;
esac
args=(gate --suite "$suite" --target "$target" --timeout 60 --junit "$out/junit.xml" --json "$out/results.json")
[ "$target" = vulkan ] && args+=(--baseline "$baseline")
ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0" "$rp" "${args[@]}"
rc=$?
echo "junit: $out/junit.xml, results: $out/results.json"
[ -f "$out/results.json" ] || { echo "FAIL: no results"; exit 1; }
scenes=$(jq '.scenes | length' "$suite/manifest.json")
cases=$(jq '.cases | length' "$out/results.json")
if [ "$cases" != "$scenes" ]; then echo "FAIL: $cases cases for $scenes manifest entries"; exit 1; fi
# Each scene's status as its manifest says for this target.
wrong=$(jq -r --arg key "$key" --slurpfile m "$suite/manifest.json" '
  .cases[] | . as $c | ($m[0].scenes[$c.name].expect[$key]) as $e
  | if $e == "pass" then (if $c.status == "Pass" then empty else "\($c.name): \($c.status), expected Pass" end)
    elif ($e | startswith("known failure: ")) then ($e | ltrimstr("known failure: ")) as $id
      | (if $c.status == "ExpectedFail" and $c.known_failure == $id and $c.explained_by == $id then empty
         else "\($c.name): \($c.status) (baseline \($c.known_failure // "none"), explained by \($c.explained_by // "nothing")), expected ExpectedFail by \($id)" end)
    else "\($c.name): manifest expect.\($key) is \($e)" end' "$out/results.json")
if [ -n "$wrong" ]; then echo "FAIL: statuses other than the manifest's expect.$key:"; echo "$wrong"; exit 1; fi
echo "every one of the $cases hard cases got the status its manifest entry expects on $key"
# On the reference: each fault a scene's expect.catches names, injected, fails it under that profile.
if [ "$key" = reference ]; then
  missed=0 caught=0
  while IFS=$'\t' read -r name profile fault; do
    "$rp" check "$suite/$name.json" --target reference --profile "$profile" --inject "$fault" >/dev/null 2>&1
    r=$?
    if [ "$r" -ne 1 ]; then echo "MISSED: $name under $profile with $fault injected: exit $r, expected 1"; missed=1;
    else caught=$((caught + 1)); fi
  done < <(jq -r '.scenes | to_entries[] | .key as $n | (.value.expect.catches // {}) | to_entries[]
                  | .key as $p | .value[] | "\($n)\t\($p)\t\(.)"' "$suite/manifest.json")
  [ "$missed" -eq 0 ] || { echo "FAIL: a scene missed a fault its manifest says it catches"; exit 1; }
  echo "each of the $caught (scene, profile, fault) triples of expect.catches fails as it should"
fi
# The whole goldens suite's baseline names the same known failures for these scenes (hard/NAME).
if [ "$key" = lavapipe ]; then
  main=$(awk '/^# known failure: /{id=substr($0, 18); next} /^$/{id=""; next} /^hard\//{split($0, a, ","); print substr(a[1], 6) "=" id}' \
           "$src/goldens/baselines/lavapipe-22.3.6.csv" | sort)
  want=$(jq -r '.scenes | to_entries[] | select(.value.expect.lavapipe | startswith("known failure: "))
                | "\(.key)=\(.value.expect.lavapipe | ltrimstr("known failure: "))"' "$suite/manifest.json" | sort)
  if [ "$main" != "$want" ]; then
    echo "FAIL: goldens/baselines/lavapipe-22.3.6.csv's hard/ entries differ from the manifest's known failures:"
    diff <(echo "$want") <(echo "$main"); exit 1
  fi
fi
# Per family: scenes, exact coverage fallbacks are in `rasterproof check --json` (bench/hard_corpus.sh).
jq -r --slurpfile m "$suite/manifest.json" '
  [.cases[] | {f: $m[0].scenes[.name].family, j: .judge_seconds}] | group_by(.f)[]
  | "  \(.[0].f): \(length) scenes, judge \((map(.j) | add) * 1000 | floor) ms"' "$out/results.json"
exit $rc
