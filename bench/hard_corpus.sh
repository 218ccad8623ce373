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
# (the vulkan target, its own profile) where it is installed. Prints a Markdown table, a row a
# family and one for the whole corpus.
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

for tp in "reference reference" "reference spec" "vulkan target"; do
  read -r target profile <<<"$tp"
  key=$([[ $target == vulkan ]] && echo lavapipe || echo "$profile")
  if [[ $target == vulkan ]] && ! ls /usr/share/vulkan/icd.d/lvp_icd.*.json >/dev/null 2>&1; then
    echo "note: no lavapipe ICD installed: its columns are empty" >&2
    continue
  fi
  "$rp" check "${scenes[@]}" --target "$target" --profile "$profile" --json "$tmp/check-$key.json" >/dev/null || true
  "$rp" gate --suite goldens/hard --target "$target" --profile "$profile" --jobs 1 --retries 0 \
    --baseline goldens/baselines/lavapipe-22.3.6-hard.csv --json "$tmp/gate-$key.json" >/dev/null 2>&1 || true
  # One line a family (and "all"): the sums of the statistics and times of its scenes.
  jq -c -n --arg key "$key" --slurpfile m "$manifest" --slurpfile c "$tmp/check-$key.json" \
    --slurpfile g "$tmp/gate-$key.json" '
    ($g[0].cases | map({key: .name, value: .}) | from_entries) as $times
    | [$c[0][] | (.scene | ltrimstr("goldens/hard/") | rtrimstr(".json")) as $n
       | {f: $m[0].scenes[$n].family, s: .statistics, t: $times[$n]}]
    | (group_by(.f) + [map(.f = "all")])[]
    | {key: $key, family: .[0].f, scenes: length,
       fast: map(.s.coverage_fast_decisions) | add, exact: map(.s.coverage_exact_fallbacks) | add,
       snap_exact: map(.s.snap_exact_rational) | add, snaps: map(.s.snap_fast + .s.snap_exact_rational) | add,
       clip_exact: map(.s.clip_exact_rational) | add, clips: map(.s.clip_exact_rational + .s.clip_interval_filter) | add,
       judge: map(.t.judge_seconds // 0) | add, render: map(.t.render_seconds // 0) | add}' >>"$tmp/rows.jsonl"
done
echo "| family | scenes | coverage decisions (ref) | exact fallback rate: reference / spec / lavapipe | rational snaps (ref) | rational clips (ref) | judge ms a scene: reference / spec / lavapipe | judge / render: reference / lavapipe |"
echo "|---|---|---|---|---|---|---|---|"
jq -r -s '
  def pct: if .fast + .exact == 0 then "-" else "\((.exact * 10000 / (.fast + .exact) | round) / 100)%" end;
  def ms: if . == null then "-" else "\((.judge * 1e5 / .scenes | round) / 100)" end;
  def ratio: if . == null or .render == 0 then "-" else "\((.judge / .render * 100 | round) / 100)x" end;
  group_by(.family) | sort_by(.[0].family == "all") | .[]
  | (map({key: .key, value: .}) | from_entries) as $r | $r.reference as $a
  | "| \(if $a.family == "all" then "**all**" else $a.family end) | \($a.scenes) | \($a.fast + $a.exact) | \($a | pct) / \($r.spec | pct) / \(if $r.lavapipe then ($r.lavapipe | pct) else "-" end) | \($a.snap_exact) / \($a.snaps) | \($a.clip_exact) / \($a.clips) | \($a | ms) / \($r.spec | ms) / \($r.lavapipe | ms) | \($a | ratio) / \($r.lavapipe | ratio) |"' "$tmp/rows.jsonl"
