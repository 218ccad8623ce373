// The differential property: a target's rendering of a generated scene is never judged a
// violation by the oracle under the target's own precision profile (docs/oracles.md); and the
// same judgement of one property scene (assert_permitted, props.hpp).
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "fuzz/generators/scene_gen.hpp"
#include "fuzz/known_failures.hpp"
#include "oracles/envelope.hpp"
#include "oracles/judge.hpp"
#include "pipeline/vertex.hpp"
#include "properties/harness.hpp"
#include "properties/props.hpp"

namespace rasterproof::properties {

namespace {

// The first violation of `v`, for a failure message.
std::string first_violation(const oracles::Verdict& v) {
  const oracles::Violation& first = v.violations.front();
  return std::to_string(v.violation) + " violating pixel(s) under profile " + v.profile + "; first at (" +
         std::to_string(first.x) + ", " + std::to_string(first.y) +
         "): " + std::string(oracles::reason_name(first.reason)) + ", draw " + std::to_string(first.draw) +
         ", primitive " + std::to_string(first.primitive) + ": " + first.bound;
}

void never_a_violation(targets::Target& t) {
  fuzz::SceneGenOptions o;
  o.max_size = 24;
  // The mixture of the named distributions (fuzz/generators, docs/properties.md "Generators"),
  // less those with open oracle findings on the clean reference ("Known open findings").
  const scene::Scene s = (*fuzz::gen_mixture(fuzz::sound_mixture_distributions(), o)).scene;
  record_case("differential-never-a-violation", s);
  const image::Framebuffer fb = render_case(t, s);
  const oracles::Verdict v = oracles::judge(s, fb, nullptr, t.profile());
  if (!v.clean()) {
    if (const std::string id = known_failure(t, s, fb, v); !id.empty()) {
      RC_TAG("known failure: " + id);
      return;
    }
    RC_FAIL(first_violation(v));
  }
}

// Whether `s` is still an unexplained violation on `t` (the reducer's test).
bool unexplained_violation(targets::Target& t, const scene::Scene& s) {
  const targets::RenderResult r = t.render(s);
  if (!r.ok()) return false;
  const oracles::Verdict v = oracles::judge(s, r.fb, nullptr, t.profile());
  return !v.clean() && fuzz::known_failure(t.name(), t.profile(), s, r.fb, v).empty();
}

}  // namespace

void assert_permitted(const targets::Target& t, const scene::Scene& s, const image::Framebuffer& fb,
                      const std::string& what) {
  const oracles::Verdict v = oracles::judge(s, fb, nullptr, t.profile());
  if (!v.clean()) RC_FAIL(what + ": " + first_violation(v));
}

std::string known_failure(const targets::Target& t, const scene::Scene& s, const image::Framebuffer& fb,
                          const oracles::Verdict& v) {
  return fuzz::known_failure(t.name(), t.profile(), s, fb, v);
}

std::vector<Property> differential_properties() {
  return {{"differential-never-a-violation",
           "docs/oracles.md: the envelope is sound, so a conformant target is never judged a violation",
           Requirement::spec, never_a_violation, unexplained_violation}};
}

}  // namespace rasterproof::properties
