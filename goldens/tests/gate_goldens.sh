#!/usr/bin/env bash
# The CI gate over goldens/ (docs/gate.md): `rasterproof gate --suite goldens` on a target with
# its committed baseline (and flakes list), JUnit and JSON written to OUTDIR. Against lavapipe it
# exits 77 (CTest: skipped) with the reason when no lavapipe ICD is installed, against an OpenGL
# driver (gl:DRIVER) when that driver does not start (`rasterproof targets --json` says why); CI
# installs both, so there they run.
# Usage: gate_goldens.sh RASTERPROOF SOURCE_DIR TARGET OUTDIR [BASELINE [FLAKES]]
set -uo pipefail
rp="$1" src="$2" target="$3" out="$4" baseline="${5:-}" flakes="${6:-}"
mkdir -p "$out"
if [ "$target" = vulkan ] && ! ls /usr/share/vulkan/icd.d/lvp_icd.*.json >/dev/null 2>&1; then
  echo "SKIP: no lavapipe ICD in /usr/share/vulkan/icd.d (apt-get install mesa-vulkan-drivers)"
  exit 77
fi
if [[ "$target" == gl:* ]]; then
  why=$("$rp" targets --json 2>/dev/null | jq -r --arg s "$target" '.gl[] | select(.spelling == $s) | .error // empty')
  if [ -n "$why" ]; then echo "SKIP: $target does not start here: $why"; exit 77; fi
fi
# --timeout 300: lavapipe 22.3.6 takes about 50 s (here, unloaded) to render
# regressions/lavapipe-fixed/lavapipe-anisotropic-constant-texture (anisotropic filtering of
# texture coordinates that change by ~10^4 texels a pixel); the default 60 s is too close.
args=(gate --suite "$src/goldens" --target "$target" --timeout 300 --junit "$out/junit.xml" --json "$out/results.json")
[ -n "$baseline" ] && args+=(--baseline "$src/$baseline")
[ -n "$flakes" ] && args+=(--flakes "$src/$flakes")
# Vulkan drivers are unloaded at vkDestroyInstance; LeakSanitizer would report the driver's JIT
# allocations from an unknown module (as in cli/tests/cli_test.sh).
ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0" "$rp" "${args[@]}"
rc=$?
echo "junit: $out/junit.xml, results: $out/results.json"
# The JUnit file is well-formed XML with one testcase a golden scene.
scenes=$(find "$src/goldens" -name '*.json' ! -name manifest.json | wc -l)
if ! xmllint --noout "$out/junit.xml"; then echo "FAIL: $out/junit.xml is not well-formed"; exit 1; fi
testcases=$(xmllint --xpath 'count(//testcase)' "$out/junit.xml")
if [ "$testcases" != "$scenes" ]; then echo "FAIL: $testcases testcases for $scenes scenes"; exit 1; fi
echo "junit: well-formed, $testcases testcases for $scenes golden scenes"
# Each expected failure is explained by the known failure its baseline entry names.
unexplained=$(jq -r '.cases[] | select(.status == "ExpectedFail" and .explained_by != .known_failure)
                     | "\(.name): baseline \(.known_failure), explained by \(.explained_by // "nothing")"' "$out/results.json")
if [ -n "$unexplained" ]; then echo "FAIL: expected failures not explained by their IDs:"; echo "$unexplained"; exit 1; fi
exit $rc
