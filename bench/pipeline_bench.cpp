// Reference pipeline speed (single thread).
//
// BM_SmallScene: a 64x64 rgba8 + d24 scene of 8 Gouraud-coloured, depth-tested triangles,
//   rendered into a freshly cleared framebuffer per iteration (the result is the "read back"
//   image: render() returns it). Compare with lavapipe's 65 us for the same kind of scene
//   (render + readback, one thread, measured on this machine).
// BM_SmallSceneReuse: the same into a reused framebuffer (render_into).
// BM_FillRate1080p: 1920x1080 rgba8 + d24 (reused framebuffer, cleared each frame), two full-screen triangles with
// depth test (less)
//   and per-vertex colours; items/s = pixels shaded per second.
// BM_FillRate1080pBlend: the same with src_alpha / one_minus_src_alpha blending.
#include <benchmark/benchmark.h>

#include <cmath>

#include "pipeline/render.hpp"

namespace {

using namespace rasterproof;

scene::Scene small_scene() {
  scene::Scene s;
  s.framebuffer.width = 64;
  s.framebuffer.height = 64;
  s.framebuffer.depth = scene::DepthFormat::d24;
  scene::Draw d;
  d.topology = scene::Topology::triangle_list;
  d.state.depth = scene::DepthState{};
  // 8 overlapping triangles around the centre, each about 1/4 of the framebuffer.
  for (int i = 0; i < 8; ++i) {
    const float a = float(i) * 0.785398f;
    const float cx = 0.3f * std::cos(a), cy = 0.3f * std::sin(a), z = 0.1f + 0.1f * float(i);
    d.vertices.position.push_back({cx - 0.5f, cy - 0.4f, z, 1});
    d.vertices.position.push_back({cx + 0.5f, cy - 0.3f, z + 0.05f, 1});
    d.vertices.position.push_back({cx, cy + 0.6f, z - 0.05f, 1});
    d.vertices.color.push_back({1, 0, 0, 1});
    d.vertices.color.push_back({0, 1, 0, 1});
    d.vertices.color.push_back({0, 0, 1, 1});
  }
  s.draws.push_back(d);
  return s;
}

scene::Scene fill_scene(bool blend) {
  scene::Scene s;
  s.framebuffer.width = 1920;
  s.framebuffer.height = 1080;
  s.framebuffer.depth = scene::DepthFormat::d24;
  scene::Draw d;
  d.state.depth = scene::DepthState{};
  if (blend)
    d.state.blend =
        scene::Blend{{scene::BlendFactor::src_alpha, scene::BlendFactor::one_minus_src_alpha, scene::BlendOp::add},
                     {scene::BlendFactor::one, scene::BlendFactor::zero, scene::BlendOp::add},
                     {0, 0, 0, 0}};
  d.vertices.position = {{-1, -1, 0.5f, 1}, {1, -1, 0.4f, 1}, {1, 1, 0.3f, 1},
                         {-1, -1, 0.5f, 1}, {1, 1, 0.3f, 1},  {-1, 1, 0.4f, 1}};
  d.vertices.color = {{1, 0, 0, 0.5f}, {0, 1, 0, 0.5f}, {0, 0, 1, 0.5f},
                      {1, 0, 0, 0.5f}, {0, 0, 1, 0.5f}, {1, 1, 0, 0.5f}};
  s.draws.push_back(d);
  return s;
}

void BM_SmallScene(benchmark::State& state) {
  const scene::Scene s = small_scene();
  std::int64_t pixels = 0;
  for (auto _ : state) {
    image::Framebuffer fb = pipeline::render(s);
    benchmark::DoNotOptimize(fb.color8.data());
    pixels = std::int64_t(fb.pixels());
  }
  state.SetItemsProcessed(state.iterations());  // scenes per second
  state.counters["fb_pixels"] = double(pixels);
}
BENCHMARK(BM_SmallScene)->Unit(benchmark::kMicrosecond);

// The same scene rendered into a reused framebuffer (no allocation per frame).
void BM_SmallSceneReuse(benchmark::State& state) {
  const scene::Scene s = small_scene();
  image::Framebuffer fb;
  for (auto _ : state) {
    pipeline::render_into(s, {}, fb);
    benchmark::DoNotOptimize(fb.color8.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SmallSceneReuse)->Unit(benchmark::kMicrosecond);

void fill(benchmark::State& state, bool blend) {
  const scene::Scene s = fill_scene(blend);
  image::Framebuffer fb;  // reused: the page faults of a fresh 16 MB framebuffer are not fill
  for (auto _ : state) {
    pipeline::render_into(s, {}, fb);
    benchmark::DoNotOptimize(fb.color8.data());
  }
  state.SetItemsProcessed(state.iterations() * 1920 * 1080);  // pixels per second
}
void BM_FillRate1080p(benchmark::State& state) { fill(state, false); }
void BM_FillRate1080pBlend(benchmark::State& state) { fill(state, true); }
BENCHMARK(BM_FillRate1080p)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FillRate1080pBlend)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
