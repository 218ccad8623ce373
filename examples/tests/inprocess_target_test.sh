#!/usr/bin/env bash
# The installed package (docs/in-process.md): installs the build tree to a fresh prefix, builds
# examples/inprocess-target against that prefix alone, and runs it on the installed goldens:
# the honest target passes, the image I/O module is the installed one, a fault is found (and
# accepted by a baseline that lists it), bad usage is exit 2; the installed command works too.
# Usage: inprocess_target_test.sh CMAKE NINJA CXX BUILD_DIR SOURCE_DIR WORK_DIR
set -euo pipefail
cmake="$1" ninja="$2" cxx="$3" build="$4" src="$5" work="$6"
rm -rf "$work"
mkdir -p "$work"
prefix="$work/prefix"
fail=0
pass=0
ok() { echo "ok   $1"; pass=$((pass + 1)); }
bad() { echo "FAIL $1"; fail=$((fail + 1)); }
# run NAME EXPECTED_EXIT PATTERN -- COMMAND...: the exit code is EXPECTED_EXIT and the output
# (stdout and stderr) matches the extended regular expression PATTERN.
run() {
  local name="$1" want="$2" pattern="$3"
  shift 4
  local out rc=0
  out=$("$@" 2>&1) || rc=$?
  if [ "$rc" = "$want" ] && grep -Eq -- "$pattern" <<<"$out"; then
    ok "$name"
  else
    bad "$name (exit $rc, wanted $want and /$pattern/)"
    tail -n 30 <<<"$out"
  fi
  LAST_OUTPUT="$out"
}

"$cmake" --install "$build" --prefix "$prefix" >"$work/install.log"
goldens="$prefix/share/rasterproof/goldens"
module="$prefix/lib/rasterproof/librasterproof_image_io.so"
for f in "$prefix/lib/cmake/rasterproof/rasterproof-config.cmake" "$prefix/include/rasterproof/gate/gate.hpp" \
  "$prefix/bin/rasterproof" "$module" "$goldens/demos/manifest.json"; do
  if [ -e "$f" ]; then ok "installed ${f#"$prefix"/}"; else bad "installed ${f#"$prefix"/}"; fi
done

# The example against the prefix alone: no package registry, nothing from the environment.
env -u CMAKE_PREFIX_PATH "$cmake" -S "$src/examples/inprocess-target" -B "$work/example" -G Ninja \
  -DCMAKE_MAKE_PROGRAM="$ninja" -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF >"$work/configure.log" 2>&1 || {
  cat "$work/configure.log"
  exit 1
}
"$cmake" --build "$work/example" >"$work/build.log" 2>&1 || {
  cat "$work/build.log"
  exit 1
}
if grep -q "^rasterproof_DIR:PATH=$prefix/lib/cmake/rasterproof$" "$work/example/CMakeCache.txt"; then
  ok "the package found is the installed one"
else bad "the package found is the installed one: $(grep rasterproof_DIR "$work/example/CMakeCache.txt")"; fi
# Every header and library comes from the prefix: no include path into the source or build tree.
# (The prefix itself may lie in the build tree: it is taken out first.)
outside=$(sed "s#$work/#WORK/#g" "$work/example/build.ninja" | grep -Eo -- "(-I|-isystem )($src|$build)[^ ]*|$build/[^ ]*" |
  sort -u | head -3 || true)
if [ -n "$outside" ]; then
  bad "the example uses nothing of the source or build tree: $outside"
else ok "the example uses nothing of the source or build tree"; fi
example="$work/example/inprocess-target"

run "honest target: every golden passes" 0 "^  Pass: [0-9]+" -- "$example" "$goldens"
if grep -q "regression" <<<"$LAST_OUTPUT" || ! grep -q "on my-rasterizer" <<<"$LAST_OUTPUT"; then
  bad "honest target: the summary names the target and no regression"
else ok "honest target: the summary names the target and no regression"; fi
# A file texture (features/texture-file-fence) is read through the installed module, which the
# example finds through the RUNPATH the package gave it.
run "the installed module reads the file texture" 0 "calling init: $module" -- \
  env LD_DEBUG=files "$example" "$goldens/features"

run "faulty target: the fault is found" 1 "Fail  demos/pipeline-split-square: [0-9]+ violation" -- \
  "$example" "$goldens" --inject ties-both
{ grep -Eo "^  Fail  [^:]+" <<<"$LAST_OUTPUT" || true; } | sed -E 's/^  Fail  (.*)$/\1,Fail/' >"$work/baseline.csv"
run "faulty target: a baseline listing its failures makes them ExpectedFail" 0 "^  ExpectedFail: $(wc -l <"$work/baseline.csv")$" -- \
  "$example" "$goldens" --inject ties-both --baseline "$work/baseline.csv"
run "an unknown fault is bad usage" 2 "unknown fault 'no-such-fault'" -- "$example" --inject no-such-fault
run "a missing suite is bad input" 2 "inprocess-target: " -- "$example" "$work/no-such-suite"

# The installed command finds the installed module at ../lib/rasterproof/ from its folder.
run "the installed command reads a file texture through the installed module" 0 \
  "calling init: $prefix/(bin/\.\./)?lib/rasterproof/librasterproof_image_io.so" -- \
  env LD_DEBUG=files "$prefix/bin/rasterproof" check "$goldens/features/texture-file-fence.json"

echo "$pass passed, $fail failed"
[ "$fail" = 0 ]
