#!/bin/sh
# Builds lvpdrop from lvpdrop.cpp and its two GLSL shaders (glslc, xxd, g++, -lvulkan).
set -e
cd "$(dirname "$0")"
for s in pos.vert white.frag; do
  glslc "$s" -o "$s.spv"
  xxd -i "$s.spv" > "$(echo "$s" | tr . _).h"
done
g++ -O1 -g -std=c++17 -Wall -o lvpdrop lvpdrop.cpp -lvulkan
echo built ./lvpdrop
