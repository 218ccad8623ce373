#!/usr/bin/env bash
# The oracle on the hard cases (goldens/hard, docs/gate.md "The hard cases"), per family: how
# often its coverage test falls back from the filtered double test to the exact corner
# evaluation (`coverage_exact_fallbacks` / all (sample, primitive) decisions of
# `rasterproof check --json`), how many vertex coordinates it snaps in rationals
# (`snap_exact_rational` of all snaps) and how many triangles it clips in rationals
# (`clip_exact_rational` of those clipped), and its time: the judge's seconds a scene
# (`judge_seconds` of `rasterproof gate --json`, set-up and judge, one worker so that scenes do
# not share the cores) and that over the target's render time, all measured in one run.
# Rows for the reference target under the reference and the spec profile, and for lavapipe
# (the vulkan target, its own profile) where it is installed. Prints a Markdown table.
#
#   bash bench/hard_corpus.sh [BUILD_DIR (build/release)]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
rp="$build/cli/rasterproof"
[[ -x $rp ]] || { echo "hard_corpus: build $rp first" >&2; exit 2; }
manifest=goldens/hard/manifest.json
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mapfile -t scenes < <(jq -r '.scenes | keys[] | "goldens/hard/" + . + ".json"' "$manifest")

echo "| target (profile) | family | scenes | coverage decisions | exact fallbacks | fallback rate | rational snaps | rational clips | judge ms / scene | judge / render |"
echo "|---|---|---|---|---|---|---|---|---|---|"
for tp in "reference reference" "reference spec" "vulkan target"; do
  read -r target profile <<<"$tp"
  if [[ $target == vulkan ]] && ! ls /usr/share/vulkan/icd.d/lvp_icd.*.json >/dev/null 2>&1; then
    echo "| vulkan | (no lavapipe ICD installed) | | | | | | | | |"
    continue
  fi
  "$rp" check "${scenes[@]}" --target "$target" --profile "$profile" --json "$tmp/check.json" >/dev/null || true
  "$rp" gate --suite goldens/hard --target "$target" --profile "$profile" --jobs 1 --retries 0 \
    --baseline goldens/baselines/lavapipe-22.3.6-hard.csv --json "$tmp/gate.json" >/dev/null 2>&1 || true
  label="$target ($profile)"
  [[ $target == vulkan ]] && label="lavapipe (its own)"
  jq -r -n --arg lab "$label" --slurpfile m "$manifest" --slurpfile c "$tmp/check.json" --slurpfile g "$tmp/gate.json" '
    def pct(a; b): if b == 0 then "-" else "\((a * 10000 / b | round) / 100)%" end;
    ($g[0].cases | map({key: .name, value: .}) | from_entries) as $times
    | [$c[0][] | (.scene | ltrimstr("goldens/hard/") | rtrimstr(".json")) as $n
       | {f: $m[0].scenes[$n].family, s: .statistics, t: $times[$n]}]
    | (group_by(.f) + [.] | map(select(length > 0))) as $groups
    | $groups | to_entries[] | .value as $r | (.key == ($groups | length) - 1) as $all
    | ($r | map(.s.coverage_fast_decisions) | add) as $fast
    | ($r | map(.s.coverage_exact_fallbacks) | add) as $ex
    | ($r | map(.s.snap_exact_rational) | add) as $se | ($r | map(.s.snap_fast) | add) as $sf
    | ($r | map(.s.clip_exact_rational) | add) as $ce | ($r | map(.s.clip_interval_filter) | add) as $cf
    | ($r | map(.t.judge_seconds // 0) | add) as $j | ($r | map(.t.render_seconds // 0) | add) as $rt
    | "| \($lab) | \(if $all then "**all**" else $r[0].f end) | \($r | length) | \($fast + $ex) | \($ex) | \(pct($ex; $fast + $ex)) | \($se) / \($se + $sf) | \($ce) / \($ce + $cf) | \(($j * 1e5 / ($r | length) | round) / 100) | \(if $rt > 0 then "\(($j / $rt * 100 | round) / 100)x" else "-" end) |"'
done
