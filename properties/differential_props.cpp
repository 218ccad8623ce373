// The differential property: a target's rendering of a generated scene is never judged a
// violation by the oracle under the target's own precision profile (DESIGN.md §5).
#include "fuzz/generators/scene_gen.hpp"
#include "oracles/judge.hpp"
#include "properties/harness.hpp"
#include "properties/props.hpp"

namespace rasterproof::properties {

namespace {

void never_a_violation(targets::Target& t) {
  fuzz::SceneGenOptions o;
  o.max_size = 24;
  const scene::Scene s = *fuzz::gen_scene(o);
  record_case("differential-never-a-violation", s);
  const image::Framebuffer fb = render_case(t, s);
  const oracles::Verdict v = oracles::judge(s, fb, nullptr, t.profile());
  if (!v.clean()) {
    const oracles::Violation& first = v.violations.front();
    RC_FAIL(std::to_string(v.violation) + " violating pixel(s) under profile " + v.profile + "; first at (" +
            std::to_string(first.x) + ", " + std::to_string(first.y) + "): " +
            std::string(oracles::reason_name(first.reason)) + ", draw " + std::to_string(first.draw) +
            ", primitive " + std::to_string(first.primitive) + ": " + first.bound);
  }
}

}  // namespace

std::vector<Property> differential_properties() {
  return {{"differential-never-a-violation",
           "DESIGN.md §5: the envelope is sound, so a conformant target is never judged a violation",
           Requirement::spec, never_a_violation}};
}

}  // namespace rasterproof::properties
