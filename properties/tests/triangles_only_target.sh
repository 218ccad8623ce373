#!/bin/sh
# An exec target (docs/exec-protocol.md) that declares the feature `triangles` alone and renders
# with the reference pipeline ($RASTERPROOF_CLI exec-adapter): a property whose scenes need more
# is a Skip on it (properties/CMakeLists.txt, property_skip_tests).
case "$1" in
  describe) echo '{"rasterproof_exec": 1, "name": "triangles-only", "features": ["triangles"]}' ;;
  render) exec "$RASTERPROOF_CLI" exec-adapter render "$2" "$3" ;;
  *) exit 2 ;;
esac
