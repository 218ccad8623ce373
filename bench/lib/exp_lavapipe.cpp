// The reference pipeline against lavapipe on the same scenes: render throughput ratios.
//
// Scenes: a 64x64 scene of 8 Gouraud-coloured depth-tested triangles, a 1920x1080 shaded fill
// (two full-screen Gouraud triangles, depth test), a 1920x1080 Phong-lit sphere, and the demo
// goldens rendered as one batch. Each is rendered by the reference pipeline (one thread, and its
// default threads) and by the Vulkan target (lavapipe through the Vulkan loader, render and read-back,
// targets/vulkan_target.hpp) with LP_NUM_THREADS=1 and with lavapipe's default thread count; the figure is the median
// wall time of repeated renders in this process. Goal: the reference at least as fast as single-threaded lavapipe.
#include <algorithm>
#include <cstdlib>

#include "bench/lib/bench_scenes.hpp"
#include "bench/lib/experiments.hpp"
#include "bench/lib/goldens.hpp"
#include "pipeline/render.hpp"
#include "targets/target.hpp"

namespace rasterproof::bench {

namespace {

struct Workload {
  std::string name;
  std::vector<scene::Scene> scenes;  // rendered as one batch (render_many)
};

// A Vulkan target with LP_NUM_THREADS set (threads >= 0) or lavapipe's default (-1).
std::unique_ptr<targets::Target> vulkan(int threads, std::string& error) {
  if (threads >= 0) setenv("LP_NUM_THREADS", std::to_string(threads).c_str(), 1);
  auto t = targets::make_target("vulkan", pipeline::FaultSet{}, error);
  if (threads >= 0) unsetenv("LP_NUM_THREADS");
  return t;
}

// The reference pipeline on `threads` threads (0: its default, pipeline/render.hpp), into one
// reused framebuffer (cleared by each render), as bench/pipeline_bench does: the figure is the
// rendering, not the allocator's fresh pages.
double reference_ms(const Workload& w, int threads, const Budget& b) {
  pipeline::RenderOptions opt;
  opt.threads = threads;
  image::Framebuffer fb;
  return median_ms(
      [&] {
        for (const auto& sc : w.scenes) pipeline::render_into(sc, opt, fb);
      },
      b);
}

// The Vulkan target: one scene with render(), many with render_many() (one submission).
double batch_ms(targets::Target& t, const Workload& w, const Budget& b, bool& ok) {
  return median_ms(
      [&] {
        if (w.scenes.size() == 1) {
          ok = ok && t.render(w.scenes[0]).ok();
          return;
        }
        for (const auto& r : t.render_many(w.scenes)) ok = ok && r.ok();
      },
      b);
}

}  // namespace

Section reference_vs_lavapipe(const Options& o) {
  Section s;
  s.id = "reference_vs_lavapipe";
  s.title = "The reference pipeline against lavapipe";
  s.command = o.command(s.id);
  std::vector<Workload> work = {{"64x64, 8 Gouraud triangles", {small_gouraud()}},
                                {"1920x1080 Gouraud fill", {fill_1080p()}},
                                {"1920x1080 Phong sphere", {lit_sphere(scene::ShadingModel::phong, 24, 1920, 1080)}}};
  std::vector<GoldenScene> demos;
  std::string why;
  if (golden_scenes(o.goldens + "/demos", demos, why)) {
    Workload w{"the demo goldens (one batch)", {}};
    for (auto& g : demos) w.scenes.push_back(std::move(g.scene));
    work.push_back(std::move(w));
  }
  std::string error;
  auto lp1 = vulkan(1, error);
  auto lpd = lp1 ? vulkan(-1, error) : nullptr;
  if (!lp1 || !lpd) {
    s.skipped = "no Vulkan device: " + error;
    return s;
  }
  s.about =
      "Render and read-back wall time, the median of repeated renders in this process: the reference pipeline "
      "on one thread and on its default (row bands on a thread a core for frames of 512x512 and more, "
      "pipeline/bands.hpp) and the Vulkan target on " +
      lp1->name() +
      " with LP_NUM_THREADS=1 and with lavapipe's default. Ratios above 1: the reference is faster. Goal: at least "
      "1x single-threaded lavapipe, both cores used where a frame is large (the last column: the reference on its "
      "default threads against lavapipe on one).";
  Table t;
  t.title = "Render time (ms) and throughput ratios";
  t.columns = {"scenes",
               "reference, 1 thread (ms)",
               "reference, default (ms)",
               "lavapipe, 1 thread (ms)",
               "lavapipe, default (ms)",
               "reference 1 thread / lavapipe 1 thread (speed)",
               "reference default / lavapipe default (speed)",
               "reference default / lavapipe 1 thread (speed: the goal)"};
  Plot p;
  p.file = "reference_vs_lavapipe.svg";
  p.title = "Render time per workload: reference and lavapipe";
  p.x_label = "lavapipe, 1 thread (ms)";
  p.y_label = "time (ms)";
  p.log_x = p.log_y = true;
  Series r1{"reference, 1 thread", {}, false}, rd{"reference, default threads", {}, false},
      sd{"lavapipe, default threads", {}, false}, eq{"lavapipe, 1 thread (the diagonal)", {}, true};
  for (const auto& w : work) {
    bool ok = true;
    const double a1 = reference_ms(w, 1, o.budget()), ad = reference_ms(w, 0, o.budget());
    const double l1 = batch_ms(*lp1, w, o.budget(), ok), ld = batch_ms(*lpd, w, o.budget(), ok);
    t.rows.push_back({w.name + (ok ? "" : " (some renders failed)"), a1, ad, l1, ld, l1 / a1, ld / ad, l1 / ad});
    r1.points.push_back({l1, a1, w.name}), rd.points.push_back({l1, ad, ""}), sd.points.push_back({l1, ld, ""});
    eq.points.push_back({l1, l1, ""});
  }
  std::sort(eq.points.begin(), eq.points.end(), [](const Point& x, const Point& y) { return x.x < y.x; });
  p.series = {r1, rd, sd, eq};
  s.tables.push_back(t);
  s.plots.push_back(p);
  return s;
}

}  // namespace rasterproof::bench
