// Rasterization precision: float edge functions and fixed point at 4/8/12/16 subpixel bits
// against the exact coverage of the same triangles.
//
// Triangles are given by window coordinates on a 2^-18 pixel grid (the "application's"
// positions); the exact coverage is the pipeline's integer edge functions at 18 bits, where
// snapping changes nothing, so it is the infinite-precision coverage of those triangles with
// the top-left rule (primsrast.adoc §Basic Polygon Rasterization). Each mode:
// - fixed N: the pipeline's own snap (round to nearest even) to N subpixel bits and its edge
//   functions (pipeline/raster.hpp), exact on the snapped positions;
// - float: edge functions evaluated in binary32 at each pixel centre from the positions rounded
//   to float (a rasterizer without snapping), the same tie rule on the float edge deltas.
// Error: (triangle, sample) pairs where a mode's coverage differs from the exact coverage, over
// a frame of random triangles; watertightness: samples inside a jittered mesh of shared edges
// covered zero or two times. Time: one frame of the random triangles into a count buffer.
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "bench/lib/experiments.hpp"
#include "pipeline/raster.hpp"

namespace rasterproof::bench {

namespace {

constexpr int kExactBits = 18;
constexpr int kFarOrigin = 4096;  // px: the far mesh's offset (inside 16-bit fixed point's 2^13 px range)

struct Tri {
  std::array<std::array<double, 2>, 3> v;
};

double on_grid(double x) { return std::ldexp(std::nearbyint(std::ldexp(x, kExactBits)), -kExactBits); }

std::vector<Tri> random_triangles(int n, int size, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Tri> out;
  for (int i = 0; i < n; ++i) {
    const double cx = u(rng) * size, cy = u(rng) * size, r = std::exp2(1 + 5 * u(rng));
    Tri t;
    for (auto& p : t.v) p = {on_grid(cx + r * (2 * u(rng) - 1)), on_grid(cy + r * (2 * u(rng) - 1))};
    out.push_back(t);
  }
  return out;
}

// A mesh of cells x cells squares over [lo, hi]^2, inner vertices jittered, each square cut by
// a random diagonal. The border vertices lie on the quarter-pixel grid (exact at every mode).
struct Mesh {
  std::vector<Tri> tris;
  double lo = 0, hi = 0;
};

Mesh jittered_mesh(int cells, int size, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-0.2, 0.2);  // no cell folds over
  Mesh m;
  m.lo = 8.25, m.hi = size - 8 + 0.25;
  const double step = (m.hi - m.lo) / cells;
  std::vector<std::array<double, 2>> p((cells + 1) * (cells + 1));
  for (int j = 0; j <= cells; ++j)
    for (int i = 0; i <= cells; ++i) {
      const bool border = i == 0 || j == 0 || i == cells || j == cells;
      double x = m.lo + i * step, y = m.lo + j * step;
      if (border) x = std::round(x * 4) / 4, y = std::round(y * 4) / 4;
      if (i == cells) x = m.hi;
      if (j == cells) y = m.hi;
      if (!border) x = on_grid(x + u(rng) * step), y = on_grid(y + u(rng) * step);
      p[j * (cells + 1) + i] = {x, y};
    }
  std::bernoulli_distribution diag(0.5);
  for (int j = 0; j < cells; ++j)
    for (int i = 0; i < cells; ++i) {
      const auto& a = p[j * (cells + 1) + i];
      const auto& b = p[j * (cells + 1) + i + 1];
      const auto& c = p[(j + 1) * (cells + 1) + i];
      const auto& d = p[(j + 1) * (cells + 1) + i + 1];
      if (diag(rng))
        m.tris.push_back({{a, b, d}}), m.tris.push_back({{a, d, c}});
      else
        m.tris.push_back({{a, b, c}}), m.tris.push_back({{b, d, c}});
    }
  return m;
}

// Calls f(x, y) for every pixel whose centre the triangle covers at `bits` fixed-point bits.
template <class F>
void cover_fixed(const Tri& t, int bits, const pipeline::PixelRect& rect, F&& f) {
  std::array<pipeline::ScreenVertex, 3> s;
  for (int k = 0; k < 3; ++k) {
    s[k].xf = t.v[k][0], s[k].yf = t.v[k][1];
    if (!pipeline::snap(t.v[k][0], bits, pipeline::SnapRule::nearest_even, s[k].x) ||
        !pipeline::snap(t.v[k][1], bits, pipeline::SnapRule::nearest_even, s[k].y))
      return;
  }
  pipeline::TriangleSetup ts;
  if (!pipeline::orient_triangle(s[0], s[1], s[2], pipeline::twice_area(s[0], s[1], s[2]) > 0, ts)) return;
  pipeline::rasterize_triangle(
      ts, bits, pipeline::FillRule::top_left, rect,
      [&](std::int32_t y, std::int32_t x0, std::int32_t x1, const std::int64_t*, const std::int64_t*) {
        for (std::int32_t x = x0; x < x1; ++x) f(x, y);
      });
}

// The same in binary32 without snapping, two ways a float rasterizer evaluates E_k:
// - direct: E_k = dx (Y - y_a) - dy (X - x_a) at each pixel centre of the bounding box;
// - incremental: the plane equation E_k = A X + B Y + C (A = -dy, B = dx,
//   C = x_a y_b - y_a x_b) at the row's first centre, then E_k += A per pixel.
// Both use the top-left rule on E_k == 0 with the float edge deltas.
template <class F>
void cover_float(const Tri& t, bool incremental, const pipeline::PixelRect& rect, F&& f) {
  float x[3], y[3];
  for (int k = 0; k < 3; ++k) x[k] = float(t.v[k][0]), y[k] = float(t.v[k][1]);
  const float D = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
  if (!(D != 0)) return;
  if (D < 0) std::swap(x[1], x[2]), std::swap(y[1], y[2]);
  float dx[3], dy[3], C[3];
  bool incl[3];
  for (int k = 0; k < 3; ++k) {
    const int a = (k + 1) % 3, b = (k + 2) % 3;
    dx[k] = x[b] - x[a], dy[k] = y[b] - y[a];
    C[k] = x[a] * y[b] - y[a] * x[b];
    incl[k] = dy[k] < 0 || (dy[k] == 0 && dx[k] > 0);
  }
  const int x0 = std::max(rect.x0, int(std::floor(std::min({x[0], x[1], x[2]}) - 0.5f)));
  const int x1 = std::min(rect.x1, int(std::ceil(std::max({x[0], x[1], x[2]}) - 0.5f)) + 1);
  const int y0 = std::max(rect.y0, int(std::floor(std::min({y[0], y[1], y[2]}) - 0.5f)));
  const int y1 = std::min(rect.y1, int(std::ceil(std::max({y[0], y[1], y[2]}) - 0.5f)) + 1);
  for (int py = y0; py < y1; ++py) {
    const float Y = float(py) + 0.5f;
    float e[3];
    for (int k = 0; k < 3; ++k) e[k] = -dy[k] * (float(x0) + 0.5f) + dx[k] * Y + C[k];
    for (int px = x0; px < x1; ++px) {
      const float X = float(px) + 0.5f;
      bool in = true;
      for (int k = 0; k < 3; ++k) {
        const float v = incremental ? e[k] : dx[k] * (Y - y[(k + 1) % 3]) - dy[k] * (X - x[(k + 1) % 3]);
        in = in && (v > 0 || (v == 0 && incl[k]));
        e[k] -= dy[k];
      }
      if (in) f(px, py);
    }
  }
}

struct Mode {
  std::string name;
  int bits = 0;  // 0: float (direct), -1: float (incremental plane equation)
};

template <class F>
void cover(const Mode& m, const Tri& t, const pipeline::PixelRect& r, F&& f) {
  if (m.bits <= 0)
    cover_float(t, m.bits < 0, r, f);
  else
    cover_fixed(t, m.bits, r, f);
}

// (triangle, sample) pairs where mode m and the exact coverage differ, and the exact count.
struct Disagreement {
  std::uint64_t differ = 0, exact_samples = 0;
};

Disagreement disagreement(const Mode& m, const std::vector<Tri>& tris, int size) {
  const pipeline::PixelRect rect{0, 0, size, size};
  std::vector<std::uint8_t> mark(std::size_t(size) * std::size_t(size), 0);
  std::vector<std::int32_t> touched;
  Disagreement d;
  for (const auto& t : tris) {
    touched.clear();
    auto set = [&](std::uint8_t bit) {
      return [&, bit](std::int32_t x, std::int32_t y) {
        auto& v = mark[std::size_t(y) * std::size_t(size) + std::size_t(x)];
        if (!v) touched.push_back(y * size + x);
        v |= bit;
      };
    };
    cover_fixed(t, kExactBits, rect, set(1));
    cover(m, t, rect, set(2));
    for (std::int32_t i : touched) {
      const std::uint8_t v = mark[std::size_t(i)];
      d.differ += (v == 1 || v == 2), d.exact_samples += (v & 1);
      mark[std::size_t(i)] = 0;
    }
  }
  return d;
}

// Samples strictly inside the mesh's square covered zero times, and two or more times, with the
// mesh and the frame moved by `origin` pixels on both axes (far from the origin, float
// positions keep fewer fractional bits and a plane equation's constant cancels more).
std::array<std::uint64_t, 2> watertightness(const Mode& m, const Mesh& mesh, int size, int origin) {
  const pipeline::PixelRect rect{origin, origin, origin + size, origin + size};
  std::vector<std::uint8_t> count(std::size_t(size) * std::size_t(size), 0);
  for (Tri t : mesh.tris) {
    for (auto& v : t.v) v[0] += origin, v[1] += origin;
    cover(m, t, rect, [&](std::int32_t x, std::int32_t y) {
      ++count[std::size_t(y - origin) * std::size_t(size) + std::size_t(x - origin)];
    });
  }
  std::array<std::uint64_t, 2> bad{0, 0};
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      if (!(x + 0.5 > mesh.lo && x + 0.5 < mesh.hi && y + 0.5 > mesh.lo && y + 0.5 < mesh.hi)) continue;
      const int c = count[std::size_t(y) * std::size_t(size) + std::size_t(x)];
      bad[0] += c == 0, bad[1] += c >= 2;
    }
  return bad;
}

double frame_ms(const Mode& m, const std::vector<Tri>& tris, int size, const Budget& b) {
  const pipeline::PixelRect rect{0, 0, size, size};
  std::vector<std::uint8_t> count(std::size_t(size) * std::size_t(size), 0);
  return median_ms(
      [&] {
        std::fill(count.begin(), count.end(), 0);
        for (const auto& t : tris)
          cover(m, t, rect,
                [&](std::int32_t x, std::int32_t y) { ++count[std::size_t(y) * std::size_t(size) + std::size_t(x)]; });
      },
      b);
}

}  // namespace

Section raster_precision(const Options& o) {
  const int size = o.quick ? 256 : 1024, n = o.quick ? 2000 : 20000, cells = o.quick ? 24 : 96;
  const auto tris = random_triangles(n, size, 1);
  const Mesh mesh = jittered_mesh(cells, size, 2);
  const std::vector<Mode> modes = {{"float, direct", 0},
                                   {"float, incremental", -1},
                                   {"fixed 4", 4},
                                   {"fixed 8", 8},
                                   {"fixed 12", 12},
                                   {"fixed 16", 16},
                                   {"exact (18 on the 2^-18 grid)", kExactBits}};
  Section s;
  s.id = "raster_precision";
  s.title = "Rasterization precision: float edge functions vs fixed point";
  s.about = "A " + std::to_string(size) + "x" + std::to_string(size) + " frame of " + std::to_string(n) +
            " random triangles (2 to 64 px across) whose vertices lie on a 2^-18 px grid, and a jittered mesh of " +
            std::to_string(2 * cells * cells) + " triangles with shared edges, once at the origin and once moved by " +
            std::to_string(kFarOrigin) +
            " px on both axes (the far mesh). Truth: the exact coverage of the unsnapped triangles (integer edge "
            "functions on the 2^-18 grid, top-left rule). A fixed-point mode snaps to its grid (round to nearest "
            "even) and is exact from there; the float modes evaluate edge functions in binary32 on unsnapped "
            "positions (direct: from a vertex at each centre; incremental: the plane equation stepped along the row), "
            "scanning each triangle's bounding box (as float rasterizers do), while the fixed-point modes are "
            "the pipeline's rasterizer, which solves each row's covered span. Time: one frame of the random triangles, "
            "coverage only, one thread.";
  s.command = o.command(s.id);
  Table t;
  t.title = "Coverage against the exact coverage";
  t.columns = {
      "mode",        "time per frame (ms)", "time / fixed 8",  "samples that disagree",  "disagree (ppm of covered)",
      "mesh: holes", "mesh: covered twice", "far mesh: holes", "far mesh: covered twice"};
  Series fixed{"fixed point (4, 8, 12, 16 bits)", {}, true}, flt{"float edge functions", {}, false},
      exact{"exact", {}, false};
  double ms8 = 0;
  std::vector<double> times;
  for (const auto& m : modes) times.push_back(frame_ms(m, tris, size, o.budget()));
  for (std::size_t i = 0; i < modes.size(); ++i)
    if (modes[i].bits == 8) ms8 = times[i];
  for (std::size_t i = 0; i < modes.size(); ++i) {
    const Mode& m = modes[i];
    const Disagreement d = disagreement(m, tris, size);
    const auto w = watertightness(m, mesh, size, 0);
    // 18 bits at the far origin exceed the snapped range (2^29 subpixels): not measured there.
    const bool far_ok = m.bits != kExactBits;
    const auto wf = far_ok ? watertightness(m, mesh, size, kFarOrigin) : std::array<std::uint64_t, 2>{0, 0};
    const double ppm = d.exact_samples ? 1e6 * double(d.differ) / double(d.exact_samples) : 0;
    t.rows.push_back({m.name, times[i], times[i] / ms8, d.differ, ppm, w[0], w[1], far_ok ? Cell(wf[0]) : Cell("n/a"),
                      far_ok ? Cell(wf[1]) : Cell("n/a")});
    const Point p{times[i], double(d.differ), m.name};
    (m.bits <= 0 ? flt : m.bits == kExactBits ? exact : fixed).points.push_back(p);
    if (w[0] + w[1] + wf[0] + wf[1] > 0)
      s.findings.push_back(m.name + " is not watertight: " + std::to_string(w[0] + wf[0]) + " holes and " +
                           std::to_string(w[1] + wf[1]) + " samples covered twice inside the two meshes");
  }
  s.tables.push_back(t);
  Plot p;
  p.file = "raster_precision.svg";
  p.title = "Coverage: time per frame against samples that disagree with the exact coverage";
  p.x_label = "time per frame (ms)";
  p.y_label = "samples that disagree";
  p.log_y = true;
  p.series = {fixed, flt, exact};
  s.plots.push_back(p);
  return s;
}

}  // namespace rasterproof::bench
