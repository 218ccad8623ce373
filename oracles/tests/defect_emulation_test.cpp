// The profile's emulations of known driver defects (PrecisionProfile's defect_* fields, set only
// by the matchers of fuzz/known_failures.cpp): each admits the defect's own image of its minimal
// scene, and only that, where the spec's profile rejects it.
#include <gtest/gtest.h>

#include <array>
#include <string>

#include "oracles/judge.hpp"
#include "pipeline/render.hpp"
#include "scene/json.hpp"

namespace rasterproof::oracles {
namespace {

scene::Scene known_failure_scene(const std::string& name) {
  scene::LoadResult lr = scene::load_scene_file(std::string(RASTERPROOF_SOURCE_DIR) +
                                                "/goldens/known-failures/softpipe/" + name + ".json");
  EXPECT_TRUE(lr.ok()) << name;
  return lr.ok() ? *lr.scene : scene::Scene{};
}

// The stencil value `from` written as `to` in the rows [y0, y1).
void restencil(image::Framebuffer& fb, std::uint8_t from, std::uint8_t to, std::uint32_t y0, std::uint32_t y1) {
  for (std::uint32_t y = y0; y < y1; ++y)
    for (std::uint32_t x = 0; x < fb.width; ++x)
      if (fb.stencil[fb.index(x, y)] == from) fb.stencil[fb.index(x, y)] = to;
}

// softpipe-wide-line-winding-facing: of two 3-px lines (rows 2 to 5 drawn towards +x, rows 9 to
// 12 towards -x) with stencil references 1 (front) and 2 (back), softpipe writes 2 on the first.
// The spec's profile rejects that image, the emulation (the back state for an x-major line
// towards +x) admits it, and rejects the other line's fragments written 2 instead.
TEST(DefectEmulation, WideLineWindingFacingFollowsTheDirection) {
  const scene::Scene s = known_failure_scene("softpipe-wide-line-winding-facing");
  PrecisionProfile q = spec_profile();
  q.defect_wide_line_winding_facing = true;
  image::Framebuffer softpipe = pipeline::render(s), swapped = softpipe;
  restencil(softpipe, 1, 2, 0, 8);
  restencil(swapped, 1, 2, 8, 16);
  EXPECT_GT(judge(s, softpipe, nullptr, spec_profile()).violation, 0u);
  EXPECT_EQ(judge(s, softpipe, nullptr, q).violation, 0u);
  EXPECT_GT(judge(s, swapped, nullptr, q).violation, 0u);
}

// The edges of a draw in polygon mode line as line draws, in the order softpipe draws them
// (v0 -> v1, v1 -> v2, v2 -> v0), edge k with the back state when back[k]: the image softpipe's
// winding facing gives, rendered by the reference.
image::Framebuffer edges_as_lines(const scene::Scene& s, const std::array<bool, 3>& back) {
  scene::Scene t = s;
  t.draws.clear();
  const scene::Draw& d = s.draws[0];
  for (std::size_t k = 0; k < 3; ++k) {
    scene::Draw e = d;
    e.topology = scene::Topology::line_list;
    e.state.polygon_mode = scene::PolygonMode::fill;
    e.vertices.position = {d.vertices.position[k], d.vertices.position[(k + 1) % 3]};
    if (!d.vertices.color.empty()) e.vertices.color = {d.vertices.color[k], d.vertices.color[(k + 1) % 3]};
    scene::StencilState& st = *e.state.stencil;
    if (back[k])
      st.front = st.back;
    else
      st.back = st.front;
    t.draws.push_back(e);
  }
  return pipeline::render(t);
}

// A front-facing triangle in polygon mode line, 3 px wide: each edge takes the state of its own
// direction under the emulation, (8, 14) -> (14, 3) (y-major towards -y) the back one, the other
// two the front one; the spec's profile wants the polygon's front state on all three.
TEST(DefectEmulation, WideLineWindingFacingEdgeByEdge) {
  const scene::Scene s = known_failure_scene("softpipe-wide-line-winding-facing--polygon-mode");
  PrecisionProfile q = spec_profile();
  q.defect_wide_line_winding_facing = true;
  const image::Framebuffer front = pipeline::render(s), softpipe = edges_as_lines(s, {false, true, false}),
                           other = edges_as_lines(s, {true, false, false});
  EXPECT_EQ(judge(s, front, nullptr, spec_profile()).violation, 0u);
  EXPECT_GT(judge(s, softpipe, nullptr, spec_profile()).violation, 0u);
  EXPECT_EQ(judge(s, softpipe, nullptr, q).violation, 0u);
  EXPECT_GT(judge(s, front, nullptr, q).violation, 0u);
  EXPECT_GT(judge(s, other, nullptr, q).violation, 0u);
}

// softpipe-depth-unorm-unclamped: a line from z = 0.01 to 0.99 whose first fragment (0, 1)
// projects before its start (depth -0.011), depth test `greater` against D24 at 1. Conformant: no
// fragment passes. softpipe draws (0, 1) red; the emulation (a code beyond the format's range)
// admits it, but not a fragment whose depth lies inside [0, 1], such as (2, 3) at t = 0.77.
TEST(DefectEmulation, DepthUnormUnclampedPassesOnlyOutOfRange) {
  const scene::Scene s = known_failure_scene("softpipe-depth-unorm-unclamped");
  PrecisionProfile q = spec_profile();
  q.defect_depth_unorm_unclamped = true;
  const image::Framebuffer ref = pipeline::render(s);
  const auto red = [&](std::uint32_t x, std::uint32_t y) {
    image::Framebuffer fb = ref;
    const std::size_t i = fb.index(x, y) * 4;
    fb.color8[i] = 255, fb.color8[i + 1] = 0, fb.color8[i + 2] = 0, fb.color8[i + 3] = 255;
    return fb;
  };
  EXPECT_EQ(judge(s, ref, nullptr, spec_profile()).violation, 0u);
  EXPECT_GT(judge(s, red(0, 1), nullptr, spec_profile()).violation, 0u);
  EXPECT_EQ(judge(s, red(0, 1), nullptr, q).violation, 0u);
  EXPECT_GT(judge(s, red(2, 3), nullptr, q).violation, 0u);
}

}  // namespace
}  // namespace rasterproof::oracles
