#!/usr/bin/env bash
# The C++ sources follow .clang-format: exit 0 when clang-format-14 would change nothing, 1 (with
# the files and a diff excerpt) otherwise, 77 without clang-format-14 (a skip for CTest).
# Reformat with: bash scripts/check-format.sh --fix
set -euo pipefail
cd "$(dirname "$0")/.."
fmt=${CLANG_FORMAT:-clang-format-14}
if ! command -v "$fmt" >/dev/null; then
  echo "check-format: skipped: $fmt is not installed (scripts/setup.sh installs it)" >&2
  exit 77
fi
mapfile -t files < <(find . \( -path ./build -o -path ./out -o -path './.git' \) -prune -o \
  -type f \( -name '*.cpp' -o -name '*.hpp' -o -name '*.inc' \) -print | sort)
if [ "${1:-}" = "--fix" ]; then
  "$fmt" -i "${files[@]}"
  exit 0
fi
bad=0
for f in "${files[@]}"; do
  if ! "$fmt" "$f" | cmp -s - "$f"; then
    echo "check-format: $f does not follow .clang-format:"
    "$fmt" "$f" | diff "$f" - | head -8 || true
    bad=1
  fi
done
[ "$bad" = 0 ] && echo "check-format: ${#files[@]} files follow .clang-format"
exit $bad
