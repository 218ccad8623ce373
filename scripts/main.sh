#!/usr/bin/env bash
# Command A of the README: the main job. Installs what is missing, builds, then gates lavapipe
# (Vulkan on the CPU) on every golden scene with its committed baseline (docs/gate.md), writing
# JUnit and JSON results into out/, runs a fuzzing campaign against it (docs/fuzzing.md;
# RASTERPROOF_FUZZ_SECONDS, default 60) into out/campaign/, and writes the HTML report of both
# (docs/reports.md) and the speed-against-error page of `rasterproof bench --quick` (docs/bench.md):
# open out/index.html. Exit 0 when nothing regressed and the campaign found
# nothing new, 1 otherwise (or the exit code of a step that could not run).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh release
rp=build/release/cli/rasterproof
out="${RASTERPROOF_OUT:-out}"
mkdir -p "$out"
if ls /usr/share/vulkan/icd.d/lvp_icd.*.json >/dev/null 2>&1; then
  target=vulkan
  baseline=(--baseline goldens/baselines/lavapipe-22.3.6.csv)
else
  echo "== no lavapipe ICD (apt-get install mesa-vulkan-drivers): gating the reference pipeline instead"
  target=reference
  baseline=()
fi
echo "== gate: goldens on $target"
rc=0
# --timeout 300: one golden takes lavapipe about 50 s (docs/gate.md, "In CI").
rm -rf "$out/report"
"$rp" gate --suite goldens --target "$target" "${baseline[@]}" --timeout 300 \
  --junit "$out/gate-$target.xml" --json "$out/gate-$target.json" --report "$out/report/gate" || rc=$?
echo "  results: $out/gate-$target.json, JUnit: $out/gate-$target.xml"
seconds="${RASTERPROOF_FUZZ_SECONDS:-60}"
echo "== fuzz: $seconds s on $target -> $out/campaign/"
rm -rf "$out/campaign"
"$rp" fuzz --target "$target" --duration "$seconds" --out "$out/campaign" --report "$out/report/campaign" ||
  rc=$((rc ? rc : $?))
echo "  results: $out/campaign/results.json, new failures: $out/campaign/failures/"
echo "== bench: speed against error (rasterproof bench --quick) -> $out/report/bench/"
"$rp" bench --quick --out "$out/report/bench" || rc=$((rc ? rc : $?))
# One page that leads to the reports (each stands alone too).
cat >"$out/index.html" <<HTML
<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>rasterproof: $target</title>
<link rel="stylesheet" href="report/gate/report.css"></head><body>
<h1>rasterproof on $target</h1>
<ul><li><a href="report/gate/index.html">Gate: the golden scenes</a> (results: gate-$target.json, JUnit: gate-$target.xml)</li>
<li><a href="report/campaign/index.html">Fuzzing campaign: $seconds s</a> (results: campaign/results.json)</li>
<li><a href="report/bench/index.html">Speed against error: rasterproof bench --quick</a> (bench.json, bench.md)</li></ul>
</body></html>
HTML
echo "== report: open $(cd "$out" && pwd)/index.html"
exit $rc
