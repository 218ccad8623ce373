#!/usr/bin/env bash
# End-to-end tests of the rasterproof command: exit codes and messages (README.md, exit codes).
# Usage: cli_test.sh RASTERPROOF SOURCE_DIR
set -uo pipefail
rp="$1"
src="$2"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# Vulkan drivers are unloaded at vkDestroyInstance; LeakSanitizer then reports the driver's
# (JIT) allocations from an unknown module. Leak detection is off for the Vulkan commands only.
vk_env=(env "ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0")

# shellcheck source=check.sh
. "$(dirname "$0")/check.sh"

check "help" 0 "validate" -- "$rp" --help
check "version" 0 "rasterproof 0." -- "$rp" --version
check "no subcommand is a usage error" 2 "subcommand is required" -- "$rp"
check "unknown subcommand" 2 "" -- "$rp" frobnicate
check "unknown option" 2 "" -- "$rp" validate --bogus x.json
check "validate needs a scene" 2 "scenes is required" -- "$rp" validate

for s in "$src"/goldens/demos/*.json; do
  [ "$(basename "$s")" = manifest.json ] && continue
  check "valid: $(basename "$s")" 0 ": ok: " -- "$rp" validate "$s"
done
check "design example features" 0 "features: triangles camera depth_d24" -- "$rp" validate "$src/goldens/demos/design-example.json"

printf '' >"$tmp/empty.json"
check "empty file" 2 "empty input" -- "$rp" validate "$tmp/empty.json"
printf '{"rasterproof": 1, "framebuffer": {"width": 4' >"$tmp/trunc.json"
check "truncated" 2 "not valid JSON (truncated?)" -- "$rp" validate "$tmp/trunc.json"
printf '{"rasterproof":1,"framebuffer":{"width":64,"height":64},"draws":[{"vertices":{"position":[[0,0,0,1],[1,0,0],[0,1,0,1]]}}]}' >"$tmp/pos.json"
check "short position names its path" 2 "/draws/0/vertices/position/1: expected 4 numbers, got 3" -- "$rp" validate "$tmp/pos.json"
printf '{"rasterproof":1,"framebuffer":{"width":20000,"height":64},"draws":[]}' >"$tmp/big.json"
check "framebuffer too big" 2 "/framebuffer/width: integer out of range; expected [1, 16384], got 20000" -- "$rp" validate "$tmp/big.json"
check "missing file" 2 "no such file" -- "$rp" validate "$tmp/nope.json"
check "directory" 2 "is a directory" -- "$rp" validate "$tmp"
head -c 300000 /dev/zero | tr '\0' '[' >"$tmp/deep.json"
check "deep nesting" 2 "nesting deeper than 64 levels" -- "$rp" validate "$tmp/deep.json"
head -c 4096 /dev/urandom >"$tmp/random.json"
check "random bytes" 2 "" -- "$rp" validate "$tmp/random.json"
check "mixed valid and invalid" 2 "1 valid, 1 invalid" -- "$rp" validate "$src/goldens/demos/design-example.json" "$tmp/pos.json"

# render and targets (the reference pipeline; lavapipe where installed)
scene="$src/goldens/demos/pipeline-split-square.json"
check "render reference" 0 "" -- "$rp" render "$scene" --target reference -o "$tmp/ref.png"
check "render unknown target" 2 "unknown target" -- "$rp" render "$scene" --target bogus -o "$tmp/x.png"
check "render unknown fault" 2 "unknown fault" -- "$rp" render "$scene" --inject no-such-fault -o "$tmp/x.png"
check "render bad extension" 3 ".png (rgba8) or .exr" -- "$rp" render "$scene" -o "$tmp/x.bmpq"
check "faults lists the catalogue" 0 "wrap-precision-float" -- "$rp" faults

# Image files go through the module librasterproof_image_io.so (docs/decisions.md, "Image I/O in
# a module loaded on first use"): a command that touches no image file never loads OpenImageIO;
# one that does loads the module next to the binary, else the one of the build tree; when no
# module loads, the read or write fails naming every path tried.
module=$(realpath "$(dirname "$rp")/librasterproof_image_io.so")
fence="$src/goldens/features/texture-file-fence.json"
loaded() {  # loaded PATTERN command...: the dynamic loader opened a file matching PATTERN
  local pattern="$1"
  shift
  local out
  out=$(LD_DEBUG=files "$@" 2>&1 >/dev/null)
  grep -q -- "file=$pattern" <<<"$out"
}
if loaded ".*libOpenImageIO" "$rp" validate "$scene"; then
  echo "FAIL validate loads no OpenImageIO"; fail=$((fail + 1))
else echo "ok   validate loads no OpenImageIO"; pass=$((pass + 1)); fi
expect "render -o loads the module next to the binary" loaded "$module" "$rp" render "$scene" -o "$tmp/m.png"
check "a file texture is read through the module" 0 "PASS" -- "$rp" check "$fence"
check "depth and stencil written through the module" 0 "" -- \
  "$rp" render "$src/goldens/features/stencil-fail-depth-fail.json" -o "$tmp/s.png" --depth "$tmp/s.exr" --stencil "$tmp/st.png"
expect "the written images exist" test -s "$tmp/s.png" -a -s "$tmp/s.exr" -a -s "$tmp/st.png"
mkdir -p "$tmp/pair" "$tmp/alone"
cp "$rp" "$tmp/pair/rasterproof" && cp "$module" "$tmp/pair/" && cp "$rp" "$tmp/alone/rasterproof"
expect "a copied binary loads the module beside it" \
  loaded "$tmp/pair/librasterproof_image_io.so" "$tmp/pair/rasterproof" render "$scene" -o "$tmp/p.png"
expect "a copied binary alone falls back to the build tree's module" \
  loaded "$module" "$tmp/alone/rasterproof" render "$scene" -o "$tmp/a.png"
check "no module: the write fails naming the path" 3 "$tmp/none.so (cannot open shared object file" -- \
  env RASTERPROOF_IMAGE_IO_MODULE="$tmp/none.so" "$rp" render "$scene" -o "$tmp/x.png"
printf 'not a library\n' >"$tmp/text.so"
check "not a library: the read fails naming the path" 2 "$fence: /textures/fence/file: " -- \
  env RASTERPROOF_IMAGE_IO_MODULE="$tmp/text.so" "$rp" check "$fence"
check "not a library: the reason names the path" 2 "did not load; tried $tmp/text.so (" -- \
  env RASTERPROOF_IMAGE_IO_MODULE="$tmp/text.so" "$rp" check "$fence"
check "no module: a scene without image files still checks" 0 "PASS" -- \
  env RASTERPROOF_IMAGE_IO_MODULE="$tmp/none.so" "$rp" check "$scene"
if "$rp" --help | grep -q "^  targets"; then
  check "targets lists the reference" 0 "reference" -- "${vk_env[@]}" "$rp" targets
  if ls /usr/share/vulkan/icd.d/lvp_icd.*.json >/dev/null 2>&1; then
    check "render on lavapipe" 0 "" -- "${vk_env[@]}" "$rp" render "$scene" --target vulkan -o "$tmp/vk.png"
    check "faults only on the reference" 2 "" -- "${vk_env[@]}" "$rp" render "$scene" --target vulkan --inject ties-both -o "$tmp/x.png"
  else
    echo "skip render on lavapipe: no lavapipe ICD (mesa-vulkan-drivers) installed"
  fi
fi

# check: the clean reference is clean; an injected fault is a violation; bad usage is exit 2
if "$rp" --help | grep -q "^  check"; then
  persp="$src/goldens/demos/pipeline-perspective.json"
  check "check clean reference" 0 "PASS" -- "$rp" check "$persp"
  check "check spec profile with json" 0 "PASS (profile spec" -- "$rp" check "$persp" --profile spec --json "$tmp/v.json"
  if [ -s "$tmp/v.json" ] && grep -q '"violation"' "$tmp/v.json"; then echo "ok   check json written"; pass=$((pass + 1));
  else echo "FAIL check json written"; fail=$((fail + 1)); fi
  check "check catches an injected fault" 1 "shading_out_of_bounds" -- "$rp" check "$src/goldens/demos/shading-spot.json" --inject spot-exponent-ignored
  check "check catches a tie-rule fault" 1 "FAIL" -- "$rp" check "$src/goldens/demos/pipeline-split-square.json" --inject ties-both
  # The reference target without a fault renders each scene once, its image being the reference;
  # with a fault the reference is rendered apart, so the faulty pixels that the spec allows are
  # permitted, not exact.
  lit="$src/goldens/demos/shading-ambient-diffuse.json"
  check "check reference: every pixel exact" 0 "PASS (profile reference, target reference): 9216 exact, 0 permitted, 0 violation" -- \
    "$rp" check "$lit" --target reference
  check "check an allowed fault: permitted, not exact" 0 \
    "PASS (profile spec, target reference +unorm-truncate): 7231 exact, 1985 permitted, 0 violation" -- \
    "$rp" check "$lit" --target reference --inject unorm-truncate --profile spec
  check "check a fault the profile forbids: violations" 1 \
    "FAIL (profile reference, target reference +unorm-truncate): 7231 exact, 0 permitted, 1985 violation" -- \
    "$rp" check "$lit" --target reference --inject unorm-truncate
  CHECK_GREP=-E check "check reference: several scenes in order" 0 \
    "pipeline-perspective.json: PASS.*shading-ambient-diffuse.json: PASS.*pipeline-perspective.json: PASS" -- \
    bash -c '"$0" check "$1" "$2" "$1" | tr "\n" " "' "$rp" "$persp" "$lit"
  check "check unknown profile" 2 "unknown profile" -- "$rp" check "$persp" --profile bogus
  check "check bad scene" 2 "" -- "$rp" check "$tmp/pos.json"
  # Anisotropic sampling is bounded by the format's range (implementation-dependent,
  # docs/oracles.md); unlit uv texturing is per sample.
  check "check notes anisotropic texturing" 0 "bounded by the texture format's range only" -- "$rp" check "$src/goldens/demos/texture-anisotropic.json"
  if "$rp" check "$src/goldens/demos/texture-address-repeat.json" | grep -q "bounded by the"; then
    echo "FAIL check models uv texturing per sample"; fail=$((fail + 1))
  else echo "ok   check models uv texturing per sample"; pass=$((pass + 1)); fi
  # Lit (Gouraud) textured meshes with smooth interpolation are judged per sample too.
  if "$rp" check "$src/goldens/demos/texture-spherical-projector.json" | grep -q "bounded by the"; then
    echo "FAIL check models lit texturing per sample"; fail=$((fail + 1))
  else echo "ok   check models lit texturing per sample"; pass=$((pass + 1)); fi
  if ls /usr/share/vulkan/icd.d/lvp_icd.*.json >/dev/null 2>&1; then
    check "check on lavapipe" 0 "PASS" -- "${vk_env[@]}" "$rp" check "$persp" --target vulkan
    # Many scenes go to lavapipe in batches (render_many), rendered ahead of the judge: the
    # verdicts, their order and the bad scene among them are what each scene gives on its own.
    many=()
    for s in "$src"/goldens/demos/*.json; do [ "$(basename "$s")" = manifest.json ] || many+=("$s"); done
    many=("${many[@]:0:12}" "$tmp/pos.json" "${many[@]:12:12}")
    "${vk_env[@]}" "$rp" check "${many[@]}" --target vulkan --json "$tmp/many.json" >"$tmp/many.out" 2>"$tmp/many.err"
    expect "check on lavapipe: many scenes, bad input among them" test $? -eq 2
    : >"$tmp/one.out"
    for s in "${many[@]}"; do
      "${vk_env[@]}" "$rp" check "$s" --target vulkan --json "$tmp/one-$(basename "$s")" >>"$tmp/one.out" 2>/dev/null
    done
    sed -i '/^== envelope/,$d' "$tmp/many.out"  # the summary of several scenes
    expect "... printed as one at a time" cmp -s "$tmp/many.out" "$tmp/one.out"
    expect "... the same verdicts" test "$(jq -c '.' "$tmp/many.json")" = \
      "$(for s in "${many[@]}"; do cat "$tmp/one-$(basename "$s")"; done | jq -c -s 'map(.[0])')"
    expect "... the bad scene named" grep -q "pos.json: /draws/0/vertices/position/1" "$tmp/many.err"
  fi
fi

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
