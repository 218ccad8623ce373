#!/usr/bin/env bash
# Command A of the README: the main job. Installs what is missing, builds, validates the
# bundled demo scenes, renders them on the reference pipeline into out/, and checks them
# against lavapipe (Vulkan on the CPU), printing each verdict. Exit 1 when a scene is judged a
# violation.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh release
rp=build/release/cli/rasterproof
out="${RASTERPROOF_OUT:-out}"
mkdir -p "$out"
echo "== validate goldens/demos"
"$rp" validate goldens/demos/*.json
if "$rp" --help | grep -q "^  render"; then
  echo "== render goldens/demos on the reference pipeline -> $out/"
  for s in goldens/demos/*.json; do
    n=$(basename "$s" .json)
    "$rp" render "$s" --target reference -o "$out/$n.png"
    echo "  $out/$n.png"
  done
fi
if "$rp" --help | grep -q "^  check"; then
  if ls /usr/share/vulkan/icd.d/lvp_icd.*.json >/dev/null 2>&1; then
    echo "== check goldens/demos against lavapipe"
    "$rp" check goldens/demos/*.json --target vulkan --json "$out/check-lavapipe.json"
    echo "  verdicts: $out/check-lavapipe.json"
  else
    echo "== check against lavapipe skipped: no lavapipe ICD (apt-get install mesa-vulkan-drivers)"
  fi
fi
