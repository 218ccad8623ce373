// Reference pipeline speed against lavapipe: the same scenes rendered by both in one run.
//
// Scenes (argument `scene`):
//   0 small: bench::small_gouraud (bench/lib/bench_scenes.hpp);
//   1 fill:  bench::fill_1080p;
//   2 lit:   the fill scene Phong-lit per fragment (a point light and ambient, Blinn-Phong);
//   3 blend: the fill scene at alpha 1/2, blended src_alpha / one_minus_src_alpha.
// BM_Reference/scene/threads: pipeline::render_into a reused framebuffer (cleared each frame);
//   threads = RenderOptions::threads (1: one thread; 0: the default, both cores here for 1080p).
// BM_Lavapipe/scene/lp_threads: VulkanTarget::render (lavapipe through the Vulkan loader: upload,
//   draw, read-back of colour and depth into a fresh image::Framebuffer) with LP_NUM_THREADS =
//   lp_threads (-1: lavapipe's default, a thread a core).
// Times are wall-clock (lavapipe renders on its own threads). After the runs a table gives, per
// scene, lavapipe's time over the reference's: > 1 means the reference is faster.
// Run: build/release/bench/pipeline_bench --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <string>

#include "bench/lib/bench_scenes.hpp"
#include "pipeline/render.hpp"
#include "targets/vulkan_target.hpp"

namespace {

using namespace rasterproof;

enum SceneId { kSmall = 0, kFill = 1, kLit = 2, kBlend = 3, kScenes = 4 };
const char* const kSceneNames[] = {"small 64x64", "fill 1080p", "lit 1080p", "blend 1080p"};

scene::Scene small_scene() { return bench::small_gouraud(); }
scene::Scene fill_scene() { return bench::fill_1080p(); }

scene::Scene lit_scene() {
  scene::Scene s = fill_scene();
  scene::Draw& d = s.draws[0];
  for (const scene::Vec4& p : d.vertices.position) {
    d.vertices.world_position.push_back({p[0], p[1], 0});
    d.vertices.normal.push_back({0.3f * p[0], 0.3f * p[1], 1});
  }
  d.shading = scene::Shading{scene::ShadingModel::phong, scene::Reflection::blinn_phong, "shiny", {}};
  s.materials["shiny"] = scene::Material{{0.2f, 0.2f, 0.2f}, {0.8f, 0.6f, 0.4f}, {0.5f, 0.5f, 0.5f}, 16, 1};
  scene::Light ambient;
  ambient.color = {0.3f, 0.3f, 0.3f};
  scene::Light point;
  point.type = scene::LightType::point;
  point.position = {0.2f, -0.3f, 1.5f};
  s.lights = {ambient, point};
  return s;
}

scene::Scene blend_scene() {
  scene::Scene s = fill_scene();
  scene::Draw& d = s.draws[0];
  for (scene::Vec4& c : d.vertices.color) c[3] = 0.5f;
  d.state.blend =
      scene::Blend{{scene::BlendFactor::src_alpha, scene::BlendFactor::one_minus_src_alpha, scene::BlendOp::add},
                   {scene::BlendFactor::one, scene::BlendFactor::zero, scene::BlendOp::add},
                   {0, 0, 0, 0}};
  return s;
}

scene::Scene make_scene(std::int64_t id) {
  if (id == kFill) return fill_scene();
  if (id == kBlend) return blend_scene();
  if (id == kLit) return lit_scene();
  return small_scene();
}

void BM_Reference(benchmark::State& state) {
  const scene::Scene s = make_scene(state.range(0));
  pipeline::RenderOptions opt;
  opt.threads = int(state.range(1));
  image::Framebuffer fb;  // reused: the page faults of a fresh 16 MB framebuffer are not rendering
  for (auto _ : state) {
    pipeline::render_into(s, opt, fb);
    benchmark::DoNotOptimize(fb.color8.data());
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(fb.pixels()));  // framebuffer pixels per second
}

void BM_Lavapipe(benchmark::State& state) {
  const scene::Scene s = make_scene(state.range(0));
  if (state.range(1) >= 0) setenv("LP_NUM_THREADS", std::to_string(state.range(1)).c_str(), 1);
  std::string err;
  std::unique_ptr<targets::VulkanTarget> t = targets::make_vulkan_target({}, err);
  unsetenv("LP_NUM_THREADS");
  if (!t) {
    state.SkipWithError(err.c_str());
    return;
  }
  t->render(s);  // warm the shader and pipeline caches
  for (auto _ : state) {
    targets::RenderResult r = t->render(s);
    if (!r.ok()) state.SkipWithError(r.message.c_str());
    benchmark::DoNotOptimize(r.fb.color8.data());
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(s.framebuffer.width) * s.framebuffer.height);
}

void scenes_by(benchmark::internal::Benchmark* b, const char* second, std::initializer_list<std::int64_t> values) {
  b->ArgNames({"scene", second})->Unit(benchmark::kMicrosecond)->UseRealTime();
  for (std::int64_t sc = 0; sc < kScenes; ++sc)
    for (std::int64_t v : values) b->Args({sc, v});
}

void reference_args(benchmark::internal::Benchmark* b) { scenes_by(b, "threads", {1, 0}); }
void lavapipe_args(benchmark::internal::Benchmark* b) { scenes_by(b, "lp_threads", {1, -1}); }
BENCHMARK(BM_Reference)->Apply(reference_args);
BENCHMARK(BM_Lavapipe)->Apply(lavapipe_args);

// The console report, then lavapipe's time over the reference's per scene (medians when the run
// has repetitions, else the single measurement).
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      const bool median = r.run_type == Run::RT_Aggregate && r.aggregate_name == "median";
      if (r.run_type == Run::RT_Iteration && r.repetitions > 1) continue;
      if (r.run_type == Run::RT_Aggregate && !median) continue;
      if (r.error_occurred) continue;
      times_[r.run_name.str()] = r.GetAdjustedRealTime();
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    std::printf("\nlavapipe time / reference time (> 1: the reference is faster)\n");
    std::printf("%-12s %12s %12s %12s %12s\n", "scene", "ref1/lvp1", "ref1/lvpdef", "refdef/lvp1", "refdef/lvpdef");
    for (int sc = 0; sc < kScenes; ++sc) {
      const std::string n = std::to_string(sc);
      const double r1 = time("BM_Reference/scene:" + n + "/threads:1");
      const double r0 = time("BM_Reference/scene:" + n + "/threads:0");
      const double l1 = time("BM_Lavapipe/scene:" + n + "/lp_threads:1");
      const double l0 = time("BM_Lavapipe/scene:" + n + "/lp_threads:-1");
      std::printf("%-12s %12.2f %12.2f %12.2f %12.2f\n", kSceneNames[sc], l1 / r1, l0 / r1, l1 / r0, l0 / r0);
    }
  }

 private:
  double time(const std::string& name) const {
    const auto it = times_.find(name + "/real_time");
    return it == times_.end() ? std::nan("") : it->second;
  }
  std::map<std::string, double> times_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
