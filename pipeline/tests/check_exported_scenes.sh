#!/usr/bin/env bash
# Every scene the pipeline tests render, judged on a target: runs pipeline_tests with
# RASTERPROOF_EXPORT_SCENES (pipeline/tests/test_util.hpp: export_scene) and then
# `rasterproof check DIR/*.json --target TARGET`, which must pass (exit 0).
# Scenes the scene format rejects (written to DIR/invalid/: the robustness test's wild scenes with
# NaN/Inf state, ...) are checked in a second run: each must be reported as bad input (exit 2).
# Usage: check_exported_scenes.sh PIPELINE_TESTS RASTERPROOF TARGET [KEEP_DIR]
# KEEP_DIR (optional): where the exported scenes and the check reports are kept.
set -uo pipefail
tests="$1"
rp="$2"
target="$3"
keep="${4:-}"
if [ -n "$keep" ]; then
  dir="$keep"
  rm -rf "$dir"
  mkdir -p "$dir"
else
  dir=$(mktemp -d)
  trap 'rm -rf "$dir"' EXIT
fi
env=(env)
case "$target" in
  vulkan*)
    # As cli_test.sh: the Vulkan driver is unloaded at vkDestroyInstance and LeakSanitizer then
    # reports its JIT allocations from an unknown module, so leak detection is off here; the
    # validation layer is on and any message fails the check (exit 3).
    env=(env "ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0" RASTERPROOF_VK_VALIDATION=1)
    if ! ls /usr/share/vulkan/icd.d/lvp_icd.*.json >/dev/null 2>&1; then
      echo "skip: no lavapipe ICD (mesa-vulkan-drivers) installed"
      exit 0
    fi
    ;;
esac

if ! RASTERPROOF_EXPORT_SCENES="$dir/scenes" "$tests" --gtest_brief=1 >"$dir/tests.log" 2>&1; then
  echo "FAIL: pipeline_tests failed while exporting"; tail -30 "$dir/tests.log"; exit 1
fi
shopt -s nullglob
valid=("$dir"/scenes/*.json)
invalid=("$dir"/scenes/invalid/*.json)
echo "exported ${#valid[@]} valid scenes and ${#invalid[@]} the scene format rejects"
if [ "${#valid[@]}" -lt 100 ] || [ "${#invalid[@]}" -lt 100 ]; then
  echo "FAIL: too few scenes exported (expected >= 100 of each)"; exit 1
fi

fail=0
"${env[@]}" "$rp" check "${valid[@]}" --target "$target" --json "$dir/check.json" >"$dir/check.log" 2>&1
rc=$?
echo "valid scenes: $(grep -c ': PASS' "$dir/check.log") passed, $(grep -c ': SKIP' "$dir/check.log") skipped by the target (exit $rc)"
grep ': SKIP' "$dir/check.log"
if [ "$rc" -ne 0 ]; then
  echo "FAIL: check of the exported scenes on $target exited $rc"
  grep -v -e ': PASS' -e ': SKIP' -e '  note: ' "$dir/check.log" | head -60
  fail=1
fi

# The rejected scenes (NaN/Inf state, the robustness test's wild scenes...): every one must be
# reported as bad input with its JSON paths (exit 2), none may reach the target or crash check.
"${env[@]}" "$rp" check "${invalid[@]}" --target "$target" --json "$dir/check-invalid.json" >"$dir/check-invalid.log" 2>&1
rc=$?
bad=$(grep -o '"status": *"bad_input"' "$dir/check-invalid.json" 2>/dev/null | wc -l)
echo "rejected scenes: $bad of ${#invalid[@]} reported as bad input (exit $rc)"
if [ "$rc" -ne 2 ] || [ "$bad" -ne "${#invalid[@]}" ]; then
  echo "FAIL: check of the rejected scenes on $target: exit $rc (expected 2), $bad bad_input statuses"
  grep -v '\.json: /' "$dir/check-invalid.log" | head -30
  fail=1
fi
[ "$fail" -eq 0 ]
