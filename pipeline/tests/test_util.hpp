// Helpers for the pipeline tests: the shared scene builder (scene/test_scenes.hpp), pixel
// predicates and pictures, and the render that exports every scene a test renders.
#pragma once

#include <gtest/gtest.h>

#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <system_error>
#include <variant>

#include "pipeline/render.hpp"
#include "scene/image.hpp"
#include "scene/json.hpp"
#include "scene/scene.hpp"
#include "scene/test_scenes.hpp"

namespace rasterproof::pipeline::test {

// The scenes: the shared builder (scene/test_scenes.hpp).
using scene::test::add_draw;
using scene::test::at;
inline scene::Scene make_scene(std::uint32_t w, std::uint32_t h, scene::DepthFormat depth = scene::DepthFormat::none,
                               bool stencil = false) {
  return scene::test::blank(w, h, depth, stencil);
}

inline bool lit(const image::Framebuffer& fb, std::uint32_t x, std::uint32_t y) {
  const std::size_t i = fb.index(x, y) * 4;
  return fb.color8[i] != 0 || fb.color8[i + 1] != 0 || fb.color8[i + 2] != 0;
}

inline int count_lit(const image::Framebuffer& fb) {
  int n = 0;
  for (std::uint32_t y = 0; y < fb.height; ++y)
    for (std::uint32_t x = 0; x < fb.width; ++x) n += lit(fb, x, y);
  return n;
}

inline std::array<int, 4> rgba8(const image::Framebuffer& fb, std::uint32_t x, std::uint32_t y) {
  const std::size_t i = fb.index(x, y) * 4;
  return {fb.color8[i], fb.color8[i + 1], fb.color8[i + 2], fb.color8[i + 3]};
}

// "#..\n.#.\n" picture of the lit pixels (rows top first), for readable expectations.
inline std::string picture(const image::Framebuffer& fb) {
  std::string s;
  for (std::uint32_t y = 0; y < fb.height; ++y) {
    for (std::uint32_t x = 0; x < fb.width; ++x) s += lit(fb, x, y) ? '#' : '.';
    s += '\n';
  }
  return s;
}

// With RASTERPROOF_EXPORT_SCENES=DIR set, every scene a test renders is also written as
// DIR/<Suite>.<Test>-<n>.json (n counts the distinct scenes of that test, from 0), so that
// `rasterproof check DIR/*.json --target ...` judges the very scenes the tests use on any target
// (pipeline/tests/check_exported_scenes.sh). What is written is the scene only: render options
// (injected faults, subpixel bits, fill rule) belong to the reference pipeline, not to the scene,
// so a faulty render exports the clean scene. Relative texture file paths are made absolute
// (resolved against the scene's base_dir) so the file works from DIR. A scene rendered again
// unchanged in the same test is written once. Scenes whose render throws are not written.
// Scenes the scene format rejects are written to DIR/invalid/ (see below).
inline void export_scene(const scene::Scene& s) {
  const char* dir = std::getenv("RASTERPROOF_EXPORT_SCENES");
  if (!dir || !*dir) return;
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "no-test";
  for (char& c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_')) c = '_';
  scene::Scene out = s;
  for (auto& [id, t] : out.textures)
    if (auto* f = std::get_if<scene::TexelFile>(&t.source); f && std::filesystem::path(f->path).is_relative())
      f->path = std::filesystem::absolute(std::filesystem::path(s.base_dir) / f->path).lexically_normal().string();
  out.base_dir.clear();
  out.name = name;
  static std::map<std::string, std::set<std::string>> written;  // per test: the JSON texts written
  std::set<std::string>& mine = written[name];
  const std::string text = scene::to_json_string(out);
  if (!mine.insert(text).second) return;
  // A scene the scene format rejects (a test of the pipeline's robustness: NaN state, a depth
  // test without a depth buffer...) goes to DIR/invalid/: `check` must reject it as bad input.
  const std::filesystem::path to = std::filesystem::path(dir) / (scene::parse_scene(text).ok() ? "" : "invalid");
  std::error_code ec;
  std::filesystem::create_directories(to, ec);
  scene::save_scene_file(out, to / (name + "-" + std::to_string(mine.size() - 1) + ".json"));
}

// The reference render of the tests: pipeline::render, and the scene exported when asked
// (export_scene). Tests render through this, never pipeline::render directly.
inline image::Framebuffer render_scene(const scene::Scene& s, const RenderOptions& opt = {}) {
  image::Framebuffer fb = pipeline::render(s, opt);
  export_scene(s);
  return fb;
}

inline RenderOptions with_fault(Fault f) {
  RenderOptions o;
  o.faults.add(f);
  return o;
}

}  // namespace rasterproof::pipeline::test
