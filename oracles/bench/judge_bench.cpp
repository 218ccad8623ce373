// Judge time against reference render time, on typical scenes (the docs' perspective scene, a
// Phong-lit sphere, a textured quad, a trilinear ground: goldens/demos) and on hard cases (a 256x256 mesh of thin
// triangles on the quarter-pixel grid: many edges through pixel centres; a 1080p full-screen pair). Report the ratio of
// the two timings of the same scene from one run: judge_bench --benchmark_format=console.
#include <benchmark/benchmark.h>

#include <malloc.h>

#include <algorithm>
#include <cstdlib>
#include <string>

#include "oracles/envelope.hpp"
#include "oracles/judge.hpp"
#include "pipeline/render.hpp"
#include "scene/json.hpp"

namespace {

using namespace rasterproof;

scene::Scene demo(const char* name) {
  auto r = scene::load_scene_file(std::string(RASTERPROOF_SOURCE_DIR) + "/goldens/demos/" + name + ".json");
  return *r.scene;
}
scene::Scene typical() { return demo("pipeline-perspective"); }
scene::Scene lit() { return demo("shading-ambient-diffuse"); }
scene::Scene textured() { return demo("texture-magnify-linear"); }
scene::Scene mipmapped() { return demo("texture-trilinear"); }

scene::Scene hard_mesh() {
  scene::Scene s;
  s.framebuffer.width = s.framebuffer.height = 256;
  s.framebuffer.depth = scene::DepthFormat::d24;
  scene::Draw d;
  const int n = 32;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      d.vertices.position.push_back({float(2.0 * i / n - 1), float(2.0 * j / n - 1), 0.5f, 1});
  std::vector<std::uint32_t> idx;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const std::uint32_t a = std::uint32_t(j * (n + 1) + i), b = a + 1, c = a + std::uint32_t(n + 1), e = c + 1;
      idx.insert(idx.end(), {a, b, c, c, b, e});
    }
  d.indices = idx;
  for (std::size_t k = 0; k < d.vertices.position.size(); ++k)
    d.vertices.color.push_back({float(k % 7) / 7, float(k % 5) / 5, 0.5f, 1});
  d.state.depth = scene::DepthState{};
  s.draws.push_back(d);
  return s;
}

scene::Scene fullscreen_1080p() {
  scene::Scene s;
  s.framebuffer.width = 1920, s.framebuffer.height = 1080;
  scene::Draw d;
  d.vertices.position = {{-1, -1, 0.5f, 1}, {1, -1, 0.5f, 1}, {-1, 1, 0.5f, 1},
                         {-1, 1, 0.5f, 1},  {1, -1, 0.5f, 1}, {1, 1, 0.5f, 1}};
  d.vertices.color = {{1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1}, {0, 0, 1, 1}, {0, 1, 0, 1}, {1, 1, 0, 1}};
  s.draws.push_back(d);
  return s;
}

void judge_loop(benchmark::State& st, const scene::Scene& s, const char* profile) {
  const image::Framebuffer fb = pipeline::render(s);
  oracles::PrecisionProfile p;
  oracles::profile_by_name(profile, 8, p);
  double fallback = 0, fast = 0;
  for (auto _ : st) {
    const oracles::Verdict v = oracles::judge(s, fb, &fb, p);
    const double tot = double(v.coverage.samples_fast + v.coverage.samples_exact);
    fallback = tot > 0 ? double(v.coverage.samples_exact) / tot : 0;
    fast = double(v.fast_pixels) / double(std::max<std::size_t>(1, v.classes.size()));
    benchmark::DoNotOptimize(v.violation);
  }
  st.counters["exact_fallback_rate"] = fallback;
  // Pixels the fast pass decided (the rest were evaluated in full).
  st.counters["fast_pass_pixels"] = fast;
}

void register_all() {
  const auto add = [](const char* name, scene::Scene (*make)()) {
    benchmark::RegisterBenchmark((std::string(name) + "/render").c_str(), [make](benchmark::State& st) {
      const scene::Scene s = make();
      for (auto _ : st) benchmark::DoNotOptimize(pipeline::render(s));
    })->Unit(benchmark::kMicrosecond);
    // The oracle's per-scene set-up alone (geometry, snapping, per-triangle constants, bins).
    benchmark::RegisterBenchmark((std::string(name) + "/setup_spec").c_str(), [make](benchmark::State& st) {
      const scene::Scene s = make();
      oracles::PrecisionProfile p;
      oracles::profile_by_name("spec", 8, p);
      for (auto _ : st) {
        oracles::SceneOracle o(s, p);
        benchmark::DoNotOptimize(o.prims().size());
      }
    })->Unit(benchmark::kMicrosecond);
    for (const char* prof : {"reference", "spec"})
      benchmark::RegisterBenchmark((std::string(name) + "/judge_" + prof).c_str(), [make, prof](benchmark::State& st) {
        judge_loop(st, make(), prof);
      })->Unit(benchmark::kMicrosecond);
  };
  add("typical", typical);
  add("lit", lit);
  add("textured", textured);
  add("mipmapped", mipmapped);
  add("hard_mesh", hard_mesh);
  add("fullscreen_1080p", fullscreen_1080p);
}

}  // namespace

int main(int argc, char** argv) {
  // Both sides of each ratio allocate megabytes per iteration (a mesh's primitives, a 1080p
  // framebuffer). glibc's adaptive thresholds would serve some of these from fresh mmap pages
  // one run and from the heap the next, and a fresh page's first touch costs microseconds on this
  // machine: keep every allocation in the heap, so the timings compare the work, not the
  // allocator's state.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  // RASTERPROOF_KERNEL_ISA=baseline: the fast pass's SSE2 kernel where the AVX2 one would run
  // (envelope.hpp, KernelIsa), to compare the two.
  if (const char* isa = std::getenv("RASTERPROOF_KERNEL_ISA"); isa && std::string(isa) == "baseline")
    oracles::set_kernel_isa(oracles::KernelIsa::baseline);
  benchmark::AddCustomContext("fast_pass_kernel",
                              oracles::kernel_isa() == oracles::KernelIsa::avx2 ? "avx2" : "baseline");
  benchmark::Initialize(&argc, argv);
  register_all();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
}
