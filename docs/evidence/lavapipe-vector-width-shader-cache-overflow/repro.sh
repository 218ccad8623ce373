#!/bin/bash
# Reproduces the lavapipe (Mesa 22.3.6) heap overflow with the plain program, with private shader
# cache directories (the shared ~/.cache/mesa_shader_cache is not touched).
# Usage: ./repro.sh [program options, default: the split square]   e.g. ./repro.sh draws=1
cd "$(dirname "$0")"
[ -x ./lvp128 ] || ./build.sh
export VK_ICD_FILENAMES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json
RUNS=${RUNS:-12}
tmp=$(mktemp -d /tmp/lvp128-cache.XXXXXX)
rate() {  # rate LABEL ENV... : failures out of RUNS
  local label=$1 n=0; shift
  for i in $(seq 1 "$RUNS"); do env "$@" timeout 60 ./lvp128 "${OPTS[@]}" >/dev/null 2>&1 || n=$((n+1)); done
  echo "$label: $n/$RUNS runs aborted or crashed"
}
OPTS=("$@")
# 1. The cache filled at the default width (256 bits on an AVX2 CPU), then runs at 128 bits.
MESA_SHADER_CACHE_DIR=$tmp/from256 ./lvp128 "${OPTS[@]}" >/dev/null
rate "cache filled at 256, run at 128" MESA_SHADER_CACHE_DIR=$tmp/from256 LP_NATIVE_VECTOR_WIDTH=128
# 2. Controls.
rate "cache disabled, run at 128     " MESA_SHADER_CACHE_DISABLE=true LP_NATIVE_VECTOR_WIDTH=128
rm -rf "$tmp/fresh"
rate "fresh cache, every run at 128  " MESA_SHADER_CACHE_DIR=$tmp/fresh LP_NATIVE_VECTOR_WIDTH=128
rate "cache filled at 256, run at 256" MESA_SHADER_CACHE_DIR=$tmp/from256
# 3. Deterministic: Electric Fence (apt-get install electric-fence) puts a guard page after
#    every allocation, so the first out-of-bounds store faults in the JIT code.
if [ -e /usr/lib/libefence.so.0 ]; then
  EF_ALLOW_MALLOC_0=1 EF_ALIGNMENT=16 LD_PRELOAD=/usr/lib/libefence.so.0 MESA_SHADER_CACHE_DIR=$tmp/from256 \
    LP_NATIVE_VECTOR_WIDTH=128 timeout 300 ./lvp128 "${OPTS[@]}" >/dev/null 2>&1
  echo "efence, cache filled at 256, run at 128: exit $? (139 = SIGSEGV at the overflowing store)"
  EF_ALLOW_MALLOC_0=1 EF_ALIGNMENT=16 LD_PRELOAD=/usr/lib/libefence.so.0 MESA_SHADER_CACHE_DISABLE=true \
    LP_NATIVE_VECTOR_WIDTH=128 timeout 300 ./lvp128 "${OPTS[@]}" >/dev/null 2>&1
  echo "efence, cache disabled, run at 128:      exit $?"
fi
rm -rf "$tmp"
