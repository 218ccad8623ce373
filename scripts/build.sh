#!/usr/bin/env bash
# Configures (once) and builds one CMake preset: release, debug, asan, ci, ci-asan.
# Usage: scripts/build.sh [PRESET] [ninja targets...]
set -euo pipefail
cd "$(dirname "$0")/.."
preset="${1:-release}"
# ccache (when installed) shares objects between clones of the repository: paths are hashed
# relative to the source folder.
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=true
shift || true
if [ ! -f "build/$preset/build.ninja" ]; then
  cmake --preset "$preset" >"build-$preset.configure.log" 2>&1 || {
    cat "build-$preset.configure.log" >&2
    exit 3
  }
  mv "build-$preset.configure.log" "build/$preset/configure.log"
fi
jobs="${RASTERPROOF_JOBS:-$(nproc)}"
cmake --build "build/$preset" -j "$jobs" ${1:+--target "$@"}
