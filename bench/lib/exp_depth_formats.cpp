// Depth formats: the z-fighting error of d16, d24, d32f and reversed d32f against the near/far
// ratio.
//
// Two screen-filling quads face the camera at view depths d (drawn first, red) and d (1 - r)
// (green), depth test less, through a perspective projection with near n = 1 and far f
// (vertexpostproc.adoc §Controlling the Viewport; fragops.adoc §Depth Test). The figure is
// the smallest relative separation r at which every pixel shows the nearer quad, found by
// bisection over r on the reference pipeline's renders: below it the two surfaces z-fight.
// Two depths: d = sqrt(n f) (the middle of the range, in log) and d = f / 2 (the far half,
// where a perspective depth buffer is coarsest).
#include <cmath>
#include <string>

#include "bench/lib/experiments.hpp"
#include "pipeline/render.hpp"

namespace rasterproof::bench {

namespace {

// Reversed: the viewport's depth range 1..0 (min_depth > max_depth is allowed,
// vertexpostproc.adoc §Controlling the Viewport), cleared to 0, compare greater: the far plane
// maps to 0, where a float's spacing is finest.
struct Format {
  scene::DepthFormat format;
  bool reversed;
  const char* name;
};

scene::Scene two_quads(const Format& fmt, double far, double d, double r, std::uint32_t size) {
  scene::Scene s;
  s.framebuffer.width = s.framebuffer.height = size;
  s.framebuffer.depth = fmt.format;
  if (fmt.reversed) {
    s.framebuffer.clear.depth = 0;
    s.viewport = scene::Viewport{0, 0, float(size), float(size), 1, 0};
  }
  scene::LookAt l;
  l.eye = {0, 0, 0}, l.target = {0, 0, -1}, l.up = {0, 1, 0};
  scene::Perspective p;
  p.fovy_deg = 60, p.aspect = 1, p.near = 1, p.far = float(far);
  s.camera = scene::Camera{l, p};
  for (int q = 0; q < 2; ++q) {
    const float z = -float(q == 0 ? d : d * (1 - r)), h = float(d);  // half size: beyond the 60° view
    scene::Draw dr;
    dr.space = scene::Space::object;
    dr.vertices.position = {{-h, -h, z, 1}, {h, -h, z, 1}, {h, h, z, 1}, {-h, -h, z, 1}, {h, h, z, 1}, {-h, h, z, 1}};
    const scene::Vec4 c = q == 0 ? scene::Vec4{1, 0, 0, 1} : scene::Vec4{0, 1, 0, 1};
    dr.vertices.color.assign(6, c);
    dr.state.depth = scene::DepthState{};
    if (fmt.reversed) dr.state.depth->compare = scene::CompareOp::greater;
    s.draws.push_back(dr);
  }
  return s;
}

// Every pixel green: the nearer quad won everywhere.
bool resolved(const scene::Scene& s) {
  const image::Framebuffer fb = pipeline::render(s);
  for (std::size_t i = 0; i < fb.pixels(); ++i)
    if (fb.color8[4 * i + 1] != 255 || fb.color8[4 * i] != 0) return false;
  return true;
}

// The smallest r in [1e-12, 0.5] (to 1% in log) that resolves, 0.5 when none does.
double smallest_separation(const Format& f, double far, double d, std::uint32_t size) {
  double lo = std::log(1e-12), hi = std::log(0.5);
  if (!resolved(two_quads(f, far, d, 0.5, size))) return 0.5;
  if (resolved(two_quads(f, far, d, 1e-12, size))) return 1e-12;
  while (hi - lo > 0.01) {
    const double mid = (lo + hi) / 2;
    (resolved(two_quads(f, far, d, std::exp(mid), size)) ? hi : lo) = mid;
  }
  return std::exp(hi);
}

}  // namespace

Section depth_formats(const Options& o) {
  const std::uint32_t size = o.quick ? 16 : 64;
  const std::vector<double> fars =
      o.quick ? std::vector<double>{1e1, 1e2, 1e4, 1e6} : std::vector<double>{1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e8, 1e10};
  const Format formats[] = {{scene::DepthFormat::d16, false, "d16"},
                            {scene::DepthFormat::d24, false, "d24"},
                            {scene::DepthFormat::d32f, false, "d32f"},
                            {scene::DepthFormat::d32f, true, "d32f reversed"}};
  Section s;
  s.id = "depth_formats";
  s.title = "Depth formats: z-fighting against the near/far ratio";
  s.about = "Two screen-filling quads at view depths d and d (1 - r), near = 1, far = f, depth test less, " +
            std::to_string(size) + "x" + std::to_string(size) +
            " px on the reference pipeline; d32f reversed maps the depth range 1..0 (viewport min_depth 1, max_depth "
            "0, clear 0, compare greater). The figure is the smallest relative separation r at which every pixel "
            "shows the nearer quad (bisection to 1% in r); smaller is better. d = sqrt(f) is the middle of the "
            "depth range in log, d = f / 2 its far half.";
  s.command = o.command(s.id);
  Table t;
  t.title = "Smallest resolved relative separation r";
  t.columns = {"far / near"};
  for (const auto& f : formats)
    t.columns.push_back(std::string(f.name) + ", d = sqrt(f)"), t.columns.push_back(std::string(f.name) + ", d = f/2");
  Plot p;
  p.file = "depth_formats.svg";
  p.title = "Z-fighting: smallest resolved separation against far/near";
  p.x_label = "far / near";
  p.y_label = "smallest resolved relative separation r";
  p.log_x = p.log_y = true;
  for (const auto& f : formats)
    p.series.push_back({std::string(f.name) + " at sqrt(f)", {}, true}),
        p.series.push_back({std::string(f.name) + " at f/2", {}, true});
  for (double far : fars) {
    std::vector<Cell> row{format_number(far)};
    for (std::size_t k = 0; k < std::size(formats); ++k)
      for (int at = 0; at < 2; ++at) {
        const double d = at == 0 ? std::sqrt(far) : far / 2;
        const double r = smallest_separation(formats[k], far, d, size);
        row.push_back(r);
        p.series[2 * k + std::size_t(at)].points.push_back({far, r, ""});
      }
    t.rows.push_back(row);
  }
  s.tables.push_back(t);
  s.plots.push_back(p);
  const auto& last = t.rows.back();
  s.findings.push_back("at far / near = " + format_number(fars.back()) +
                       ", d = f/2: r = " + format_number(last[2].value.get<double>()) + " (d16), " +
                       format_number(last[4].value.get<double>()) + " (d24), " +
                       format_number(last[6].value.get<double>()) + " (d32f), " +
                       format_number(last[8].value.get<double>()) + " (d32f reversed)");
  return s;
}

}  // namespace rasterproof::bench
