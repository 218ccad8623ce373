#!/usr/bin/env bash
# The C++ sources follow .clang-format: exit 0 when clang-format-14 would change nothing, 1 (with
# the files and clang-format's report) otherwise, 77 without clang-format-14 (a skip for CTest).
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
# One clang-format process over every file: --dry-run --Werror reports each place it would change.
if out=$("$fmt" --dry-run --Werror "${files[@]}" 2>&1); then
  echo "check-format: ${#files[@]} files follow .clang-format"
  exit 0
fi
echo "check-format: these files do not follow .clang-format (bash scripts/check-format.sh --fix):"
printf '%s\n' "$out" | grep -o '^[^:]*:[0-9]*:[0-9]*: error' | cut -d: -f1 | sort -u
printf '%s\n' "$out" | head -20
exit 1
