#!/usr/bin/env bash
# The goldens cover the scene model: every feature of scene/features.hpp (RP_FEATURES) is used by
# at least one golden, and every folder of scenes under goldens/ has a manifest.json.
# Usage: goldens_cover_features.sh RASTERPROOF SOURCE_DIR
set -uo pipefail
rp="$1" src="$2"
status=0
while read -r dir; do
  if [ ! -f "$dir/manifest.json" ]; then echo "MISSING $dir/manifest.json"; status=1; fi
done < <(find "$src/goldens" -name '*.json' ! -name manifest.json -printf '%h\n' | sort -u)
mapfile -t scenes < <(find "$src/goldens" -name '*.json' ! -name manifest.json | sort)
used=$("$rp" validate "${scenes[@]}" | sed -n 's/^  features: //p' | tr ' ' '\n' | sort -u)
all=$(sed -n '/#define RP_FEATURES/,/^$/p' "$src/scene/features.hpp" | grep -o 'X([a-z0-9_]*)' | sed 's/X(\(.*\))/\1/' | sort -u)
echo "${#scenes[@]} golden scenes use $(wc -w <<<"$used") of $(wc -w <<<"$all") features"
for f in $all; do
  if ! grep -qx "$f" <<<"$used"; then echo "UNCOVERED feature $f"; status=1; fi
done
exit $status
