#!/usr/bin/env bash
# Seed corpora of the libFuzzer targets (docs/fuzzing.md, "libFuzzer targets"):
#   OUT_DIR/scene_parser/   every scene of goldens/ (each goldens/**/*.json but the manifest.json
#                           files), copied, named by its path under goldens/ ("/" -> "__")
#   OUT_DIR/differential/   per entry of the differential fuzzer's distribution table, seeds
#                           1..4 as 9-byte inputs (the seed, little-endian, then the entry: a
#                           campaign case exactly) and seed 5 with 16 byte-directed mutations in
#                           front (105 bytes), written by the fuzzer itself
#                           (RASTERPROOF_FUZZ_WRITE_CORPUS), so the encoding and the table are
#                           the ones it decodes
#   OUT_DIR/scene_parser.dict   a libFuzzer dictionary for the parser: every key and enum
#                           spelling of the scene format (the string literals of scene/json.cpp
#                           and scene/enums.hpp, quoted as JSON strings) and a few JSON tokens
# Usage: make_corpus.sh BUILD_DIR OUT_DIR   (BUILD_DIR: a build of the `fuzz` preset, with
# differential_fuzzer built)
set -euo pipefail
if [[ $# -ne 2 ]]; then
  echo "usage: $0 BUILD_DIR OUT_DIR" >&2
  exit 2
fi
build=$1 out=$2
src=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
fuzzer="$build/fuzz/libfuzzer/differential_fuzzer"
if [[ ! -x $fuzzer ]]; then
  echo "$0: $fuzzer is not built (cmake --build --preset fuzz)" >&2
  exit 2
fi

mkdir -p "$out/scene_parser" "$out/differential"
n=0
while IFS= read -r -d '' f; do
  rel=${f#"$src/goldens/"}
  cp "$f" "$out/scene_parser/${rel//\//__}"
  n=$((n + 1))
done < <(find "$src/goldens" -type f -name '*.json' ! -name manifest.json -print0 | sort -z)

{
  for t in '{' '}' '[' ']' ':' ',' 'true' 'false' 'null' '"nan"' '"inf"' '"-inf"' '-0' '0.5' '1e38' '1e-45' \
           '3.4028235e38' '16384' '4294967295'; do
    printf '"%s"\n' "${t//\"/\\\"}"
  done
  grep -ohE '"[a-z][a-z_0-9]*"' "$src/scene/json.cpp" "$src/scene/enums.hpp" | sort -u | sed 's/"/\\"/g; s/.*/"&"/'
} >"$out/scene_parser.dict"

# The default table whatever this shell's settings; LeakSanitizer has nothing to say about it.
env -u RASTERPROOF_FUZZ_DIST ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0" \
  RASTERPROOF_FUZZ_WRITE_CORPUS="$out/differential" "$fuzzer" >/dev/null
m=$(find "$out/differential" -type f | wc -l)
echo "make_corpus: $n scenes in $out/scene_parser, $m inputs in $out/differential"
