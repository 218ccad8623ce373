#!/bin/sh
# Builds lvpdrop and runs it on lavapipe with the triangles in each order: with the triangle
# that has no area last (ABC, BAC) nothing is drawn; any other order, or two of the triangles,
# draws what the reference draws (6 pixels: B, with A's 3 inside it).
set -e
cd "$(dirname "$0")"
./build.sh >/dev/null
for o in ABC BAC ACB CAB AB AC BC A B C; do ./lvpdrop order=$o | tail -1; done
./lvpdrop z=0.0001 | tail -1
