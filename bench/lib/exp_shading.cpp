// Shading: flat, Gouraud and Phong shading of a tessellated sphere against the analytic
// per-pixel truth, the lighting equations evaluated at the true sphere's point and normal.
//
// The sphere (radius 1 at the origin, UV-tessellated, normals = positions) is lit by an
// ambient and a directional light with a Phong highlight (shininess 32) and rendered by the
// reference pipeline with each shading model (docs/pipeline.md "Shading"). Truth: for each pixel
// centre, the ray from the eye through it (the camera's perspective inverted analytically) hits
// the unit sphere at P with N = P; pipeline::shade(P, N) there, rounded to UNORM8. Pixels on the
// silhouette (a neighbour's ray misses the sphere, or the render left the clear colour) are
// left out: they measure coverage, not shading. Error: the largest channel difference, in LSB.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "bench/lib/bench_scenes.hpp"
#include "bench/lib/experiments.hpp"
#include "pipeline/render.hpp"
#include "pipeline/shade.hpp"

namespace rasterproof::bench {

namespace {

// The ray through pixel centre (x, y) against the unit sphere: the nearer hit, if any.
bool sphere_hit(double x, double y, std::uint32_t size, pipeline::Vec3d& P) {
  const double t = std::tan(kSphereFovyDeg * std::numbers::pi / 360);
  const double xd = 2 * x / size - 1, yd = 2 * y / size - 1;
  const pipeline::Vec3d o{0, 0, 3}, d{xd * t, -yd * t, -1};  // Vulkan clip space: y down
  const double a = pipeline::dot(d, d), b = 2 * pipeline::dot(o, d), c = pipeline::dot(o, o) - 1;
  const double disc = b * b - 4 * a * c;
  if (disc < 0) return false;
  const double k = (-b - std::sqrt(disc)) / (2 * a);
  P = {o[0] + k * d[0], o[1] + k * d[1], o[2] + k * d[2]};
  return true;
}

struct Error {
  double max = 0, mean = 0, p99 = 0;
  std::size_t pixels = 0;
};

Error shading_error(const scene::Scene& s, const image::Framebuffer& fb) {
  const std::uint32_t n = s.framebuffer.width;
  const pipeline::LightingModel lm = pipeline::make_lighting_model(s, *s.draws[0].shading);
  const auto& m = s.materials.at("m");
  const pipeline::Vec3d ka{m.ambient[0], m.ambient[1], m.ambient[2]}, kd{m.diffuse[0], m.diffuse[1], m.diffuse[2]};
  std::vector<double> errs;
  for (std::uint32_t y = 1; y + 1 < n; ++y)
    for (std::uint32_t x = 1; x + 1 < n; ++x) {
      pipeline::Vec3d P, Q;
      bool inner = true;
      for (int dy = -1; dy <= 1 && inner; ++dy)
        for (int dx = -1; dx <= 1 && inner; ++dx) inner = sphere_hit(x + dx + 0.5, y + dy + 0.5, n, Q);
      const std::uint8_t* px = &fb.color8[4 * (std::size_t(y) * n + x)];
      if (!inner || !sphere_hit(x + 0.5, y + 0.5, n, P) || (px[0] == 0 && px[1] == 0 && px[2] == 0)) continue;
      const auto I = pipeline::shade(lm, P, P, ka, kd);
      double e = 0;
      for (int c = 0; c < 3; ++c) e = std::max(e, std::abs(double(px[c]) - std::nearbyint(I[std::size_t(c)] * 255)));
      errs.push_back(e);
    }
  Error r;
  r.pixels = errs.size();
  if (errs.empty()) return r;
  std::sort(errs.begin(), errs.end());
  r.max = errs.back();
  for (double e : errs) r.mean += e;
  r.mean /= double(errs.size());
  r.p99 = errs[std::min(errs.size() - 1, std::size_t(0.99 * double(errs.size())))];
  return r;
}

}  // namespace

Section shading_error(const Options& o) {
  const std::uint32_t size = o.quick ? 128 : 256;
  const std::vector<int> stacks = o.quick ? std::vector<int>{6, 16} : std::vector<int>{4, 8, 16, 32, 64};
  const std::pair<scene::ShadingModel, const char*> models[] = {{scene::ShadingModel::flat, "flat"},
                                                                {scene::ShadingModel::gouraud, "Gouraud"},
                                                                {scene::ShadingModel::phong, "Phong"}};
  Section s;
  s.id = "shading";
  s.title = "Shading: flat, Gouraud, Phong against the analytic sphere";
  s.about =
      "A unit sphere tessellated into stacks x 2 stacks quads, ambient + directional light, Phong highlight of "
      "shininess 32, " +
      std::to_string(size) + "x" + std::to_string(size) +
      " px on the reference pipeline. Truth: the lighting equations at the true sphere's point and normal under "
      "each pixel centre, rounded to UNORM8; silhouette pixels left out. Error: the largest channel difference "
      "(LSB) per pixel; time: one render.";
  s.command = o.command(s.id);
  Table t;
  t.title = "Shading error against the analytic sphere";
  t.columns = {"model",           "stacks",           "triangles",       "time (ms)",
               "max error (LSB)", "mean error (LSB)", "p99 error (LSB)", "pixels compared"};
  Plot p;
  p.file = "shading.svg";
  p.title = "Shading: render time against mean error (points: tessellation stacks)";
  p.x_label = "render time (ms)";
  p.y_label = "mean error (LSB)";
  p.log_x = p.log_y = true;
  for (const auto& [model, name] : models) {
    Series sr{name, {}, true};
    for (int st : stacks) {
      const scene::Scene sc = lit_sphere(model, st, size, size);
      const double ms = median_ms([&] { (void)pipeline::render(sc); }, o.budget());
      const Error e = shading_error(sc, pipeline::render(sc));
      t.rows.push_back({name, st, 4 * st * st, ms, e.max, e.mean, e.p99, std::uint64_t(e.pixels)});
      sr.points.push_back({ms, e.mean, std::to_string(st)});
    }
    p.series.push_back(sr);
  }
  s.tables.push_back(t);
  s.plots.push_back(p);
  return s;
}

}  // namespace rasterproof::bench
