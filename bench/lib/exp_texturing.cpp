// Texturing: nearest, bilinear, trilinear and anisotropic filtering of a receding checkered
// floor against a supersampled truth.
//
// A floor (y = 0) seen at a grazing angle carries a 64x64 checker texture (8-texel squares,
// generated mipmaps, repeat, one repeat per world unit), rendered by the reference pipeline
// with each sampler (textures.adoc §Texel Filtering, §Texel Anisotropic Filtering). Truth: the
// box-filtered texture over each pixel, n x n sub-pixel rays intersected with the floor plane
// exactly, each taking the level-0 texel under it, averaged and rounded to UNORM8. Pixels whose
// sub-pixel rays do not all hit the floor (the horizon, the floor's edges) are left out.
// Error: the largest channel difference per pixel, in LSB; time: one render.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "bench/lib/experiments.hpp"
#include "pipeline/render.hpp"
#include "pipeline/vertex.hpp"

namespace rasterproof::bench {

namespace {

constexpr float kFovyDeg = 60;
constexpr double kHalfWidth = 4, kNear = 2, kFar = -60;  // the floor: |x| <= 4, kFar <= z <= kNear
constexpr std::uint32_t kTexels = 64, kCheck = 8;
const scene::LookAt kEye{{0, 1, 2}, {0, 0, -4}, {0, 1, 0}};

scene::Scene floor_scene(const scene::Sampler& smp, std::uint32_t size) {
  scene::Scene s;
  s.framebuffer.width = s.framebuffer.height = size;
  scene::Perspective p;
  p.fovy_deg = kFovyDeg, p.near = 0.1f, p.far = 100;
  s.camera = scene::Camera{kEye, p};
  scene::Texture t;
  t.width = t.height = kTexels;
  t.source = scene::Checker{kCheck, {1, 1, 1, 1}, {0, 0, 0, 1}};
  t.mipmaps = scene::MipmapSource::generate;
  s.textures["checker"] = t;
  s.samplers["s"] = smp;
  scene::Draw d;
  d.space = scene::Space::object;
  const float x0 = -float(kHalfWidth), x1 = float(kHalfWidth), z0 = float(kFar), z1 = float(kNear);
  d.vertices.position = {{x0, 0, z1, 1}, {x1, 0, z1, 1}, {x1, 0, z0, 1},
                         {x0, 0, z1, 1}, {x1, 0, z0, 1}, {x0, 0, z0, 1}};
  auto uv = [](float x, float z) { return scene::Vec2{x, z}; };  // one repeat per world unit
  d.vertices.uv = {uv(x0, z1), uv(x1, z1), uv(x1, z0), uv(x0, z1), uv(x1, z0), uv(x0, z0)};
  d.texture = scene::TextureBinding{"checker", "s", scene::TextureFunction::replace, {}};
  s.draws.push_back(d);
  return s;
}

// The level-0 texel value (0 or 1) under world point (x, 0, z): the checker, repeated.
double texel_at(double x, double z) {
  const auto wrap = [](double c) {
    const auto i = std::int64_t(std::floor(c * kTexels));
    return std::uint32_t(((i % kTexels) + kTexels) % kTexels);
  };
  return ((wrap(x) / kCheck + wrap(z) / kCheck) % 2 == 0) ? 1.0 : 0.0;
}

// The box-filtered texture over pixel (x, y) with n x n sub-pixel rays; false off the floor.
bool truth_at(std::uint32_t px, std::uint32_t py, std::uint32_t size, int n, const pipeline::Mat4d& view, double& v) {
  const double t = std::tan(kFovyDeg * std::numbers::pi / 360);
  double sum = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double xd = 2 * (px + (i + 0.5) / n) / size - 1, yd = 2 * (py + (j + 0.5) / n) / size - 1;
      const double dv[3] = {xd * t, -yd * t, -1};  // view space; Vulkan clip space has y down
      double dw[3];
      for (int k = 0; k < 3; ++k) dw[k] = view[0][k] * dv[0] + view[1][k] * dv[1] + view[2][k] * dv[2];
      if (!(dw[1] < 0)) return false;
      const double s = -kEye.eye[1] / dw[1], x = kEye.eye[0] + s * dw[0], z = kEye.eye[2] + s * dw[2];
      if (std::abs(x) > kHalfWidth || z < kFar || z > kNear) return false;
      sum += texel_at(x, z);
    }
  v = sum / (n * n);
  return true;
}

struct Error {
  double max = 0, mean = 0;
  std::size_t pixels = 0;
};

Error texture_error(const image::Framebuffer& fb, std::uint32_t size, int n) {
  const pipeline::Mat4d view = pipeline::look_at(kEye);
  Error e;
  for (std::uint32_t y = 0; y < size; ++y)
    for (std::uint32_t x = 0; x < size; ++x) {
      double v = 0;
      if (!truth_at(x, y, size, n, view, v)) continue;
      const double want = std::nearbyint(v * 255);
      double d = 0;
      for (int c = 0; c < 3; ++c)
        d = std::max(d, std::abs(double(fb.color8[4 * (std::size_t(y) * size + x) + c]) - want));
      e.max = std::max(e.max, d), e.mean += d, ++e.pixels;
    }
  if (e.pixels) e.mean /= double(e.pixels);
  return e;
}

scene::Sampler sampler(scene::Filter f, scene::MipMode mip, float aniso) {
  scene::Sampler s;
  s.mag = s.min = f;
  s.mip = mip;
  s.anisotropy = aniso;
  return s;
}

}  // namespace

Section texture_error(const Options& o) {
  const std::uint32_t size = o.quick ? 128 : 256;
  const int n = o.quick ? 8 : 16;
  const std::pair<const char*, scene::Sampler> modes[] = {
      {"nearest", sampler(scene::Filter::nearest, scene::MipMode::none, 1)},
      {"bilinear", sampler(scene::Filter::linear, scene::MipMode::none, 1)},
      {"nearest mip", sampler(scene::Filter::nearest, scene::MipMode::nearest, 1)},
      {"trilinear", sampler(scene::Filter::linear, scene::MipMode::linear, 1)},
      {"anisotropic 4x", sampler(scene::Filter::linear, scene::MipMode::linear, 4)},
      {"anisotropic 16x", sampler(scene::Filter::linear, scene::MipMode::linear, 16)}};
  Section s;
  s.id = "texturing";
  s.title = "Texturing: nearest, bilinear, trilinear, anisotropic against a supersampled truth";
  s.about = "A checkered floor (64x64 texture, 8-texel squares, generated mipmaps, repeat) seen at a grazing angle, " +
            std::to_string(size) + "x" + std::to_string(size) +
            " px on the reference pipeline. Truth: the level-0 texture box-filtered over each pixel with " +
            std::to_string(n) + "x" + std::to_string(n) +
            " exact ray-plane sub-samples. Error: the largest channel difference per pixel (LSB), pixels fully on the "
            "floor; time: one render.";
  s.command = o.command(s.id);
  Table t;
  t.title = "Texture filtering against the supersampled truth";
  t.columns = {"filter", "time (ms)", "time / nearest", "max error (LSB)", "mean error (LSB)", "pixels compared"};
  Plot p;
  p.file = "texturing.svg";
  p.title = "Texturing: render time against mean error";
  p.x_label = "render time (ms)";
  p.y_label = "mean error (LSB)";
  Series sr{"filters", {}, false};
  double ms0 = 0;
  for (const auto& [name, smp] : modes) {
    const scene::Scene sc = floor_scene(smp, size);
    const double ms = median_ms([&] { (void)pipeline::render(sc); }, o.budget());
    if (ms0 == 0) ms0 = ms;
    const Error e = texture_error(pipeline::render(sc), size, n);
    t.rows.push_back({name, ms, ms / ms0, e.max, e.mean, std::uint64_t(e.pixels)});
    sr.points.push_back({ms, e.mean, name});
  }
  p.series.push_back(sr);
  s.tables.push_back(t);
  s.plots.push_back(p);
  return s;
}

}  // namespace rasterproof::bench
