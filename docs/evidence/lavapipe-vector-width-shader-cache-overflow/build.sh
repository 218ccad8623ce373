#!/bin/sh
# Builds lvp128 from lvp128.cpp and the GLSL shaders (glslc, xxd, g++, -lvulkan).
set -e
cd "$(dirname "$0")"
for s in tri.vert tri.frag idx.vert pos.vert white.frag; do
  glslc "$s" -o "$s.spv"
  xxd -i "$s.spv" > "$(echo "$s" | tr . _).h"
done
g++ -O1 -g -std=c++17 -Wall -o lvp128 lvp128.cpp -lvulkan
echo built ./lvp128
