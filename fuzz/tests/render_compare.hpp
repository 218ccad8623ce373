// What the render-equivalence tests share (banded_render_test.cpp, lane_kernels_test.cpp): a
// render with given options that keeps the error message, the first plane in which two renders
// differ, and the golden scenes to compare on.
#pragma once

#include <cstring>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "pipeline/render.hpp"
#include "scene/image.hpp"

namespace rasterproof::test {

struct RenderOutcome {
  image::Framebuffer fb;
  std::string error;  // what the render threw, empty if nothing
};

inline RenderOutcome render_outcome(const scene::Scene& s, const pipeline::RenderOptions& opt) {
  RenderOutcome o;
  try {
    o.fb = pipeline::render(s, opt);
  } catch (const std::exception& e) {
    o.error = e.what();
  }
  return o;
}

template <class T>
bool same_bytes(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

// Empty when both renders give the same planes bit for bit (or throw the same message), else
// what differs.
inline std::string outcome_difference(const RenderOutcome& a, const RenderOutcome& b) {
  if (a.error != b.error) return "errors differ: '" + a.error + "' vs '" + b.error + "'";
  if (!same_bytes(a.fb.color8, b.fb.color8)) return "rgba8 colour differs";
  if (!same_bytes(a.fb.color32f, b.fb.color32f)) return "rgba32f colour differs";
  if (!same_bytes(a.fb.depth, b.fb.depth)) return "depth differs";
  if (!same_bytes(a.fb.stencil, b.fb.stencil)) return "stencil differs";
  return {};
}

// Every scene file of goldens/ (the reference images' folders and manifests left out).
inline std::vector<std::filesystem::path> golden_scenes() {
  std::vector<std::filesystem::path> out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(RASTERPROOF_SOURCE_DIR "/goldens"))
    if (e.path().extension() == ".json" && e.path().filename() != "manifest.json" &&
        e.path().string().find("/reference/") == std::string::npos)
      out.push_back(e.path());
  return out;
}

}  // namespace rasterproof::test
