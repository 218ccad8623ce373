#!/usr/bin/env bash
# Installs every Debian package rasterproof needs. Idempotent: when all are present it only
# checks (well under a second). As root, or through sudo otherwise.
set -euo pipefail

PACKAGES=(
  # toolchain
  build-essential cmake ninja-build ccache pkg-config clang-14
  # the sources' layout (.clang-format, scripts/check-format.sh)
  clang-format-14
  # Vulkan: loader, headers, lavapipe (mesa-vulkan-drivers), validation layers, shader compiler
  libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers vulkan-tools glslc libshaderc-dev
  # OpenGL through EGL (the gl targets): EGL and GL headers and libEGL, Mesa's EGL and its Gallium
  # drivers (softpipe, llvmpipe, zink)
  libegl-dev libgl1-mesa-dev libgles-dev libegl-mesa0 libgl1-mesa-dri
  # exact arithmetic
  libcgal-dev libgmp-dev libmpfr-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev librapidcheck-dev libbenchmark-dev
  # the gate's end-to-end tests read its JSON and JUnit
  jq libxml2-utils
  # scene files and images; the report's verdict tiles are zlib-compressed
  libopenimageio-dev openimageio-tools nlohmann-json3-dev libcli11-dev libglm-dev zlib1g-dev
  # the HTML report's tests drive headless Chromium (reports/tests/report_browser_test.py)
  chromium chromium-driver python3-selenium
)
# More packages for a local experiment: RASTERPROOF_EXTRA_PACKAGES="a b".
if [ -n "${RASTERPROOF_EXTRA_PACKAGES:-}" ]; then
  read -r -a extra <<<"$RASTERPROOF_EXTRA_PACKAGES"
  PACKAGES+=("${extra[@]}")
fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null; then SUDO="sudo"; else
    echo "setup: missing packages (${missing[*]}) and not root, and sudo is not installed" >&2
    exit 2
  fi
fi
echo "setup: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup: done"
