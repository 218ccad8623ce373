// Each catalogue fault makes at least one property fail on the reference target: the property
// runs against a reference with the fault injected and must find a counterexample.
#include <gtest/gtest.h>

#include <map>

#include "pipeline/faults.hpp"
#include "properties/harness.hpp"

namespace rasterproof::properties {
namespace {

const std::map<std::string, std::string>& killers() {
  static const std::map<std::string, std::string> m = {
      {"fill-bottom-right", "coverage-top-left-rule"},
      {"ties-both", "coverage-partition-exactly-once"},
      {"subpixel-4", "snap-nearest-256th"},
      {"snap-truncate", "snap-nearest-256th"},
      {"no-perspective", "interpolation-perspective-correct"},
      {"provoking-last", "interpolation-flat-provoking-vertex"},
      {"depth-lequal-as-less", "depth-compare-complements"},
      {"d24-truncate", "depth-unorm-round-to-nearest"},
      {"depth-bias-sign", "depth-bias-sign"},
      {"stencil-wrap-as-clamp", "stencil-laws"},
      {"cull-flipped", "coverage-cull-consistency"},
      {"no-near-clip", "clip-near-plane"},
      {"blend-factors-swapped", "blend-laws"},
      {"unorm-truncate", "color-unorm-round-to-nearest"},
      {"alpha-test-strict", "alpha-test-at-equality"},
      {"phong-as-gouraud", "shading-point-light-per-pixel"},
      {"blinn-unnormalized-h", "shading-blinn-phong-highlight"},
      {"specular-no-ndotl-guard", "shading-blinn-phong-highlight"},
      {"attenuation-ignored", "shading-point-light-per-pixel"},
      {"spot-exponent-ignored", "shading-spot-factor"},
      {"normal-matrix-is-model", "shading-model-transform-equivalence"},
      {"mirror-off-by-one", "texture-mirrored-symmetric"},
      {"clamp-edge-as-border", "texture-clamp-and-border"},
      {"texel-center-missing", "texture-bilinear-weights"},
      {"bilinear-truncated-weights", "texture-bilinear-weights"},
      {"lod-bias-ignored", "texture-lod-bias-level"},
      {"mip-floor", "texture-lod-bias-level"},
      {"cube-face-swap", "texture-cube-face"},
      {"reflection-face-normal", "texture-environment-reflection"},
      {"wrap-precision-float", "texture-large-coordinates-exact"},
      {"displacement-inward", "texture-displacement-along-normal"},
      {"bump-uphill", "shading-bump-tilts-downhill"},
      {"shadow-bias-sign", "shading-shadow-occluder-darkens"},
      {"sample-locations-shifted", "coverage-multisample-resolve-counts"},
      {"pass-output-stale", "texture-pass-output-sampled"},
      {"lines-points-dropped", "coverage-points-and-lines-drawn"},
  };
  return m;
}

TEST(FaultKill, EveryCatalogueFaultHasAKillingProperty) {
  for (const auto& f : pipeline::fault_catalogue()) {
    auto it = killers().find(std::string(f.name));
    ASSERT_NE(it, killers().end()) << "fault " << f.name << " has no killing property";
    EXPECT_NE(find_property(it->second), nullptr) << it->second;
  }
}

TEST(FaultKill, EachFaultFailsItsProperty) {
  for (const auto& [fault, property] : killers()) {
    const Property* p = find_property(property);
    ASSERT_NE(p, nullptr) << property;
    pipeline::FaultSet faults;
    faults.add(*pipeline::fault_from_name(fault));
    targets::ReferenceTarget faulty(faults);
    const RunResult r = run_property(*p, faulty, 300);
    EXPECT_FALSE(r.passed) << "fault " << fault << " survived property " << property << " over " << r.cases << " cases";
  }
}

TEST(FaultKill, TheCleanReferencePassesTheSameProperties) {
  targets::ReferenceTarget clean;
  for (const Property& p : all_properties()) {
    const RunResult r = run_property(p, clean, 100);
    EXPECT_TRUE(r.passed) << p.name << ":\n" << r.message;
  }
}

}  // namespace
}  // namespace rasterproof::properties
