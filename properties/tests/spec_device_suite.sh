#!/bin/sh
# The properties that used to assume exact 8-bit codes, against the spec device: the reference
# pipeline interpolating in float and truncating UNORM behind the exec protocol
# (`rasterproof exec-adapter --binary32-attributes --unorm-truncate`, describing the spec
# profile). Passes when the suite passes (the envelope forms hold, the reference's exact laws
# are observations) and the device did leave permitted values off the exact codes (a tagged
# case, an observation that does not hold): docs/properties.md, "The spec device".
# Usage: spec_device_suite.sh PROPERTY_TESTS RASTERPROOF OUTDIR
set -u
tests=$1 cli=$2 out=$3
filter='All/PropertyTest.Holds/coverage_partition_exactly_once:All/PropertyTest.Holds/interpolation_constant_exact'
filter="$filter:All/PropertyTest.Holds/interpolation_constant_in_envelope:All/PropertyTest.Holds/blend_laws"
filter="$filter:All/PropertyTest.Holds/color_unorm_round_to_nearest"
log=$(RASTERPROOF_TARGET="exec:'$cli' exec-adapter --binary32-attributes --unorm-truncate" \
  RASTERPROOF_PROPERTY_CASES="${RASTERPROOF_PROPERTY_CASES:-12}" RC_PARAMS="${RC_PARAMS:-noshrink=1}" \
  RASTERPROOF_PROPERTY_OUT="$out" "$tests" --gtest_filter="$filter" 2>&1)
rc=$?
printf '%s\n' "$log"
fail() {
  echo "FAIL: $1"
  exit 1
}
[ "$rc" -eq 0 ] || fail "the properties failed on the spec device (exit status $rc)"
printf '%s\n' "$log" | grep -q '^\[  PASSED  \] 5 tests' || fail "expected 5 properties to pass"
printf '%s\n' "$log" | grep -q 'cases tagged: "permitted, not the exact code"' ||
  fail "no case was permitted off the exact codes: the device did not truncate"
printf '%s\n' "$log" | grep -q 'observation (not required by Vulkan): does not hold' ||
  fail "the reference's exact-code laws held: the device did not truncate"
echo "PASS"
