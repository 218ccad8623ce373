// The differential property: a target's rendering of a generated scene is never judged a
// violation by the oracle under the target's own precision profile (DESIGN.md §5).
#include <cmath>

#include "fuzz/generators/scene_gen.hpp"
#include "oracles/judge.hpp"
#include "properties/harness.hpp"
#include "properties/props.hpp"

namespace rasterproof::properties {

namespace {

// Known failures of a target, each proven by a minimal scene and the spec text it breaks
// (docs/known-failures.md). A case whose every violation matches one is tagged, not failed.
struct KnownFailure {
  const char* id;
  const char* target_prefix;
  bool (*matches)(const scene::Scene&, const image::Framebuffer&, const oracles::Verdict&);
};

bool noperspective_crossing_w0(const scene::Scene& s) {
  for (const scene::Draw& d : s.draws) {
    if (d.state.interpolation != scene::Interpolation::noperspective) continue;
    for (const auto& p : d.vertices.position)
      if (!(p[3] > 0)) return true;
  }
  return false;
}

// lavapipe: a noperspective draw with a primitive crossing w = 0 gives fragments a NaN colour
// (docs/known-failures/lavapipe-noperspective-w0-nan.json).
bool lavapipe_noperspective_w0_nan(const scene::Scene& s, const image::Framebuffer& fb,
                                   const oracles::Verdict& v) {
  if (!noperspective_crossing_w0(s) || fb.color_format != scene::ColorFormat::rgba32f) return false;
  for (const oracles::Violation& x : v.violations) {
    const scene::Vec4 c = fb.color(std::uint32_t(x.x), std::uint32_t(x.y));
    if (!(std::isnan(c[0]) || std::isnan(c[1]) || std::isnan(c[2]) || std::isnan(c[3]))) return false;
  }
  return true;
}

// lavapipe: the same interpolation gives a textured noperspective draw crossing w = 0 texture
// coordinates outside every convex combination of its vertices' (finite, so a wrong texel)
// (docs/known-failures/lavapipe-noperspective-w0-texcoord.json): every violation lies in such a
// draw.
bool lavapipe_noperspective_w0_texcoord(const scene::Scene& s, const image::Framebuffer&,
                                        const oracles::Verdict& v) {
  for (const oracles::Violation& x : v.violations) {
    if (x.draw < 0 || std::size_t(x.draw) >= s.draws.size()) return false;
    const scene::Draw& d = s.draws[std::size_t(x.draw)];
    bool crosses = false;
    for (const auto& p : d.vertices.position) crosses = crosses || !(p[3] > 0);
    if (!d.texture || d.state.interpolation != scene::Interpolation::noperspective || !crosses) return false;
  }
  return !v.violations.empty();
}

constexpr KnownFailure kKnownFailures[] = {
    {"lavapipe-noperspective-w0-nan", "vulkan", lavapipe_noperspective_w0_nan},
    {"lavapipe-noperspective-w0-texcoord", "vulkan", lavapipe_noperspective_w0_texcoord},
};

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
    for (const KnownFailure& k : kKnownFailures)
      if (t.name().rfind(k.target_prefix, 0) == 0 && k.matches(s, fb, v)) {
        RC_TAG(std::string("known failure: ") + k.id);
        return;
      }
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
