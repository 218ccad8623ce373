// The oracle tests' scenes: the shared builder (scene/test_scenes.hpp) under the names these
// tests use.
#pragma once

#include <vector>

#include "scene/test_scenes.hpp"

namespace rasterproof::oracles::test {

using scene::test::at;
using scene::test::full;

inline scene::Scene make_scene(std::uint32_t w, std::uint32_t h, scene::DepthFormat depth = scene::DepthFormat::none,
                               bool stencil = false) {
  return scene::test::blank(w, h, depth, stencil, "oracle-test");
}

// A triangle list draw of clip-space vertices.
inline scene::Draw& add_tri(scene::Scene& s, std::vector<scene::Vec4> pos, std::vector<scene::Vec4> color = {}) {
  return scene::test::add_draw(s, scene::Topology::triangle_list, std::move(pos), std::move(color));
}

}  // namespace rasterproof::oracles::test
