#!/usr/bin/env bash
# The envelope's tightness per feature family (docs/oracles.md, "Envelope width"): the share of
# covered pixels whose envelope is at most 1 LSB wider than the format's own quantisation, over
# the demo scenes (goldens/demos), the whole goldens suite and a generated mixture (a campaign's
# cases of `--dist mixture`), for the reference target judged under the spec profile and for
# lavapipe (the vulkan target) under its own profile (spec+binary32: the spec with binary32
# arithmetic, the tightening the Vulkan targets take). Two widths per pixel: the one the judge
# records (fast-pass pixels: their history's; what check, gate and fuzz report) and the full
# envelope's (every pixel evaluated). The recorded share is over the pixels the recorded widths
# measure: those decided from an instance's own codes are unmeasured (docs/oracles.md).
#
#   bash bench/envelope_width.sh [BUILD_DIR (build/release)] [MIXTURE_CASES (300)] [SEED (1)]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
cases=${2:-300}
seed=${3:-1}
bin="$build/bench/envelope_width"
[[ -x $bin ]] || { echo "envelope_width: build $bin first (ninja -C $build envelope_width)" >&2; exit 2; }

printf '%-9s %-22s %-9s %10s %10s %10s\n' set "target (profile)" family pixels recorded full
for tp in "reference spec" "reference spec+binary32" "vulkan target"; do
  read -r target profile <<<"$tp"
  for set in goldens/demos goldens "generated:mixture:$cases:$seed"; do
    name=${set#goldens/}
    [[ $set == generated:* ]] && name=mixture
    if ! out=$("$bin" "$target" "$profile" "$set" 2>/dev/null); then
      printf '%-9s %-22s unavailable\n' "$name" "$target ($profile)"
      continue
    fi
    awk -F'\t' -v set="$name" -v tp="$target ($profile)" '
      /^#/ { note = $0; next }
      { share = $5 ? sprintf("%.1f%%", 100 * $3 / $5) : "-"; full = $2 ? sprintf("%.1f%%", 100 * $4 / $2) : "-"
        printf "%-9s %-22s %-9s %10d %10s %10s\n", set, tp, $1, $2, share, full }
      END { print "          " note }' <<<"$out"
  done
done
