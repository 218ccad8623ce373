#!/usr/bin/env bash
# Command A of the README: the main job. Installs what is missing, builds, validates the
# bundled demo scenes and renders them on the reference pipeline into out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh release
rp=build/release/cli/rasterproof
out="${RASTERPROOF_OUT:-out}"
mkdir -p "$out"
echo "== validate docs/scenes"
"$rp" validate docs/scenes/*.json
if "$rp" --help | grep -q "^  render"; then
  echo "== render docs/scenes on the reference pipeline -> $out/"
  for s in docs/scenes/*.json; do
    n=$(basename "$s" .json)
    "$rp" render "$s" --target reference -o "$out/$n.png"
    echo "  $out/$n.png"
  done
fi
