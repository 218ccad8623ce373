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
  bool (*matches)(const scene::Scene&, const image::Framebuffer&, const oracles::Verdict&,
                  const oracles::PrecisionProfile&);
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
                                   const oracles::Verdict& v, const oracles::PrecisionProfile&) {
  if (!noperspective_crossing_w0(s) || fb.color_format != scene::ColorFormat::rgba32f) return false;
  for (const oracles::Violation& x : v.violations) {
    const scene::Vec4 c = fb.color(std::uint32_t(x.x), std::uint32_t(x.y));
    if (!(std::isnan(c[0]) || std::isnan(c[1]) || std::isnan(c[2]) || std::isnan(c[3]))) return false;
  }
  return true;
}

// lavapipe: fragments of a back-facing polygon drawn in polygon mode line or point take the
// front stencil state (docs/known-failures/lavapipe-polygon-mode-back-stencil.json). The case
// matches when the whole image is clean once every such draw's back stencil state is its front
// one, i.e. that substitution explains every violation.
bool lavapipe_polygon_mode_back_stencil(const scene::Scene& s, const image::Framebuffer& fb,
                                        const oracles::Verdict&, const oracles::PrecisionProfile& p) {
  scene::Scene front = s;
  bool any = false;
  for (scene::Draw& d : front.draws)
    if (scene::is_triangle(d.topology) && d.state.polygon_mode != scene::PolygonMode::fill &&
        d.state.stencil && !(d.state.stencil->back == d.state.stencil->front)) {
      d.state.stencil->back = d.state.stencil->front;
      any = true;
    }
  return any && s.framebuffer.stencil && oracles::judge(front, fb, nullptr, p).clean();
}

constexpr KnownFailure kKnownFailures[] = {
    {"lavapipe-noperspective-w0-nan", "vulkan", lavapipe_noperspective_w0_nan},
    {"lavapipe-polygon-mode-back-stencil", "vulkan", lavapipe_polygon_mode_back_stencil},
};

void never_a_violation(targets::Target& t) {
  fuzz::SceneGenOptions o;
  o.max_size = 24;
  const scene::Scene s = *fuzz::gen_scene(o);
  record_case("differential-never-a-violation", s);
  const image::Framebuffer fb = render_case(t, s);
  const oracles::Verdict v = oracles::judge(s, fb, nullptr, t.profile());
  if (!v.clean()) {
    for (const KnownFailure& k : kKnownFailures)
      if (t.name().rfind(k.target_prefix, 0) == 0 && k.matches(s, fb, v, t.profile())) {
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
