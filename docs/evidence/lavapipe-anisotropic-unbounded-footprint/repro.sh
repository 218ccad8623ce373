#!/usr/bin/env bash
# How long lavapipe takes to render the golden
# goldens/regressions/lavapipe-fixed/lavapipe-anisotropic-constant-texture.json as the footprint of
# its texture lookups grows (the u coordinates scaled by 1/256 .. 1) and as maxAnisotropy changes
# (1, 2, 16), one render each. A sampler's maxAnisotropy bounds the samples of the scheme the
# Vulkan spec describes ("Texel Anisotropic Filtering": N = ceil(eta), eta = min(rho_max / rho_min,
# maxAnisotropy)), so at a fixed maxAnisotropy the time should not grow with the footprint.
# Usage: repro.sh [RASTERPROOF]   (default build/release/cli/rasterproof, from the repository root)
set -euo pipefail
cd "$(dirname "$0")/../../.."
rp="${1:-build/release/cli/rasterproof}"
golden=goldens/regressions/lavapipe-fixed/lavapipe-anisotropic-constant-texture.json
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
render() {  # scale anisotropy -> seconds of one `rasterproof render` on lavapipe
  jq --argjson k "$1" --argjson a "$2" \
    '.samplers.s0.anisotropy = $a | .draws[0].vertices.uv |= map([.[0] * $k, .[1]])' "$golden" >"$tmp/s.json"
  local t0 t1
  t0=$(date +%s%N)
  "$rp" render "$tmp/s.json" --target vulkan -o "$tmp/x.png" >/dev/null
  t1=$(date +%s%N)
  local ms=$(((t1 - t0) / 1000000))
  printf '%d.%02d' $((ms / 1000)) $((ms % 1000 / 10))
}
base=$(render 0 1)  # no footprint, isotropic: start-up and compile time of one render command
printf '| u scale | maxAnisotropy | seconds (one render command) |\n|---|---|---|\n'
printf '| 0 | 1 | %s |\n' "$base"
for a in 1 16; do
  for k in 0.00390625 0.0625 0.25 1; do printf '| %s | %s | %s |\n' "$k" "$a" "$(render "$k" "$a")"; done
done
printf '| 1 | 2 | %s |\n' "$(render 1 2)"
