// The named scene distributions of fuzz/generators/scene_gen.hpp (docs/properties.md
// "Generators"). Feature-directed: every optional feature is decided first (with a probability
// set by the distribution) and then realised exactly, so the scene uses only what was drawn and
// GeneratedScene::drawn lists it.
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "fuzz/generators/scene_gen.hpp"
#include "fuzz/generators/state_space.hpp"
#include "scene/features.hpp"

namespace rasterproof::fuzz {

namespace {

using namespace scene;
using F = Feature;

// ---- primitive choices (all shrink towards the first / lowest value) ----

// An integer in [lo, hi), uniform whatever RapidCheck's size (gen::inRange scales its range by
// the size; the distributions keep theirs), shrinking towards lo.
int in(int lo, int hi) { return *rc::gen::resize(rc::kNominalSize, rc::gen::inRange(lo, hi)); }

bool one_in(int n) { return n <= 1 || in(0, n) == 0; }

template <class E>
E any_enum(int count) {
  return static_cast<E>(in(0, count));
}

// A real number in [lo, hi] at 2^-20 of the range (not on any pixel grid in general).
double real_in(double lo, double hi) {
  const int k = in(0, (1 << 20) + 1);
  return lo + (hi - lo) * (double(k) / double(1 << 20));
}

float color_value() {
  if (one_in(3)) return float(in(0, 1001)) / 1000.0f;
  return *rc::gen::element(0.0f, 0.25f, 0.5f, 0.75f, 1.0f);
}

Vec4 rgba() {
  Vec4 c{color_value(), color_value(), color_value(), color_value()};
  if (one_in(3)) c[3] = 1;
  return c;
}

Vec3 vec3_in(float scale) {
  auto u = [&] { return float(in(-8, 9)) / 8.0f * scale; };
  return {u(), u(), u()};
}

// ---- the generation context ----

// How often a distribution turns optional features on: each state feature with probability
// 1/state, lighting of a scene 1/light, texturing 1/texture; `every_enum` draws compare ops,
// stencil ops, blend factors and ops from all their values (else from the common ones).
struct Rates {
  int state = 6;
  int light = 6;
  int texture = 6;
  bool every_enum = false;
};

struct Ctx {
  const SceneGenOptions& o;
  Distribution dist;
  Rates rates;
  Scene& s;
  FeatureSet& drawn;
  // The `pairs` distribution: the covering-array row (fuzz/generators/state_space.hpp) the scene
  // and its first draw take; null for every other distribution and for the other draws.
  const StateRow* row = nullptr;
};

// The row's value of a state variable, or -1 (no row, or the variable is not in it).
int forced(const Ctx& c, std::string_view var) { return c.row ? (*c.row)[std::size_t(state_variable(var))] : -1; }
// The row's value when it has one, else `otherwise`.
bool forced_or(const Ctx& c, std::string_view var, bool otherwise) {
  const int v = forced(c, var);
  return v >= 0 ? v != 0 : otherwise;
}

std::uint32_t pow2_at_most(std::uint32_t max, std::uint32_t lo = 8) {
  std::vector<std::uint32_t> c;
  for (std::uint32_t v = 1; v <= max && v <= 32; v *= 2)
    if (v >= std::min(lo, max)) c.push_back(v);
  if (c.empty()) c.push_back(1);
  return c[std::size_t(in(0, int(c.size())))];
}

// Framebuffer, viewport and scissor. `exact`: power-of-two sizes and viewports with integer
// offsets and power-of-two extents, so window coordinates stay exact through the transform.
void pick_target(Ctx& c, bool exact) {
  Framebuffer& fb = c.s.framebuffer;
  const std::uint32_t max = std::max<std::uint32_t>(1, c.o.max_size);
  if (exact || one_in(2)) {
    fb.width = pow2_at_most(max), fb.height = pow2_at_most(max);
  } else {
    fb.width = std::uint32_t(in(1, int(max) + 1));
    fb.height = std::uint32_t(in(1, int(max) + 1));
  }
  if (forced_or(c, "color_format", one_in(c.rates.every_enum ? 2 : 5)))
    fb.color = ColorFormat::rgba32f, c.drawn.add(F::color_rgba32f);
  fb.depth = c.rates.every_enum || one_in(2) ? any_enum<DepthFormat>(4) : DepthFormat::none;
  if (const int v = forced(c, "depth_format"); v >= 0) fb.depth = static_cast<DepthFormat>(v);
  if (fb.depth == DepthFormat::d16) c.drawn.add(F::depth_d16);
  if (fb.depth == DepthFormat::d24) c.drawn.add(F::depth_d24);
  if (fb.depth == DepthFormat::d32f) c.drawn.add(F::depth_d32f);
  if (forced_or(c, "stencil_buffer", one_in(c.rates.every_enum ? 2 : 4)))
    fb.stencil = true, c.drawn.add(F::stencil_buffer);
  fb.clear.color = rgba();
  fb.clear.depth = *rc::gen::element(1.0f, 0.5f, 0.0f, 0.75f);
  fb.clear.stencil = std::uint32_t(*rc::gen::element(0, 1, 255, 128));

  if (forced_or(c, "viewport", one_in(c.rates.every_enum ? 2 : 5))) {
    Viewport vp;
    if (exact) {
      vp.x = float(in(-2, int(fb.width) / 2 + 1));
      vp.y = float(in(-2, int(fb.height) / 2 + 1));
      vp.width = float(fb.width) * *rc::gen::element(1.0f, 0.5f, 2.0f);
      vp.height = float(fb.height) * *rc::gen::element(1.0f, 0.5f, 2.0f);
    } else {
      vp.x = float(real_in(-4, double(fb.width) / 2));
      vp.y = float(real_in(-4, double(fb.height) / 2));
      vp.width = float(real_in(1, double(fb.width) + 4));
      vp.height = float(real_in(1, double(fb.height) + 4));
    }
    if (vp.x == 0 && vp.y == 0 && vp.width == float(fb.width) && vp.height == float(fb.height)) vp.x = 1;
    c.drawn.add(F::custom_viewport);
    if (one_in(3)) {
      vp.y += vp.height, vp.height = -vp.height;
      c.drawn.add(F::negative_viewport_height);
    }
    if (one_in(3)) {
      vp.min_depth = *rc::gen::element(0.25f, 0.0f, 0.5f, 1.0f);
      vp.max_depth = *rc::gen::element(0.75f, 1.0f, 0.0f, 0.5f);
      if (vp.min_depth == 0 && vp.max_depth == 1) vp.min_depth = 0.25f;
      c.drawn.add(F::custom_depth_range);
    }
    c.s.viewport = vp;
  }
  if (forced(c, "scissor") == 1 && fb.width == 1 && fb.height == 1 && max >= 2) fb.width = 2;
  if ((fb.width > 1 || fb.height > 1) && forced_or(c, "scissor", one_in(c.rates.every_enum ? 2 : 6))) {
    Scissor sc;
    sc.x = in(0, int(fb.width));
    sc.y = in(0, int(fb.height));
    sc.width = std::uint32_t(in(1, int(fb.width - std::uint32_t(sc.x)) + 1));
    sc.height = std::uint32_t(in(1, int(fb.height - std::uint32_t(sc.y)) + 1));
    if (sc.x == 0 && sc.y == 0 && sc.width == fb.width && sc.height == fb.height) {
      if (fb.width > 1)
        sc.width -= 1;
      else
        sc.height -= 1;
    }
    c.s.scissor = sc;
    c.drawn.add(F::scissor);
  }
}

// A clip-space vertex at window position (px, py) under viewport vp, NDC depth zd, clip w.
// Exact for power-of-two w and viewport extents and short binary fractions (the grid cases).
Vec4 clip_at(double px, double py, double zd, double w, const Viewport& vp) {
  const double hx = double(vp.width) / 2, hy = double(vp.height) / 2;
  const double xd = (px - double(vp.x) - hx) / hx, yd = (py - double(vp.y) - hy) / hy;
  return {float(xd * w), float(yd * w), float(zd * w), float(w)};
}

// Window rectangle the generators aim at: the framebuffer (what can be seen), plus a margin.
struct Window {
  double x0, y0, x1, y1;
};

Window window_of(const Ctx& c, double margin) {
  return {-margin, -margin, double(c.s.framebuffer.width) + margin, double(c.s.framebuffer.height) + margin};
}

Draw bare_draw(Ctx& c, Topology t) {
  Draw d;
  d.topology = t;
  if (is_triangle(t))
    c.drawn.add(F::triangles);
  else if (is_line(t))
    c.drawn.add(F::lines);
  else
    c.drawn.add(F::points);
  return d;
}

void index(Ctx& c, Draw& d, std::vector<std::uint32_t> idx) {
  d.indices = std::move(idx);
  c.drawn.add(F::indexed);
}

// Topology of a vertex-soup draw: triangle lists mostly, strips and fans, lines and points.
Topology soup_topology(const Ctx& c) {
  const int k = in(0, 12);
  if (const int t = forced(c, "topology"); t >= 0 && (c.o.lines_and_points || is_triangle(static_cast<Topology>(t))))
    return static_cast<Topology>(t);
  if (c.o.lines_and_points && k == 10) return *rc::gen::element(Topology::line_list, Topology::line_strip);
  if (c.o.lines_and_points && k == 11) return Topology::point_list;
  if (k >= 8) return *rc::gen::element(Topology::triangle_strip, Topology::triangle_fan);
  return Topology::triangle_list;
}

std::size_t vertex_count(Topology t, int prims) {
  switch (t) {
    case Topology::point_list: return std::size_t(prims);
    case Topology::line_list: return 2 * std::size_t(prims);
    case Topology::line_strip: return std::size_t(prims) + 1;
    case Topology::triangle_list: return 3 * std::size_t(prims);
    default: return std::size_t(prims) + 2;
  }
}

double grid_coord(double lo, double hi, int bits) {
  const double q = double(1 << bits);
  return double(in(int(std::ceil(lo * q)), int(std::floor(hi * q)) + 1)) / q;
}

// One vertex of the point distributions (uniform, subpixel grid, pixel centres, snap boundary).
Vec4 point_vertex(Ctx& c, const Viewport& vp) {
  const Window win = window_of(c, 2);
  double px = 0, py = 0, zd = 0, w = 1;
  switch (c.dist) {
    case Distribution::uniform: {
      const double W = c.s.framebuffer.width, H = c.s.framebuffer.height;
      px = real_in(-0.25 * W, 1.25 * W), py = real_in(-0.25 * H, 1.25 * H);
      zd = real_in(0, 1), w = real_in(0.25, 4);
      return clip_at(px, py, zd, w, vp);
    }
    case Distribution::pixel_centres:
      px = in(int(win.x0), int(win.x1)) + 0.5;
      py = in(int(win.y0), int(win.y1)) + 0.5;
      break;
    case Distribution::snap_boundary:
      px = grid_coord(win.x0, win.x1, kSubpixelBits) + 1.0 / (2 << kSubpixelBits);
      py = grid_coord(win.y0, win.y1, kSubpixelBits) + 1.0 / (2 << kSubpixelBits);
      break;
    default:  // subpixel_grid and the state / shading / texturing scenes
      px = grid_coord(win.x0, win.x1, kSubpixelBits), py = grid_coord(win.y0, win.y1, kSubpixelBits);
      break;
  }
  zd = double(in(0, 65)) / 64.0;
  w = *rc::gen::element(1.0, 2.0, 0.5, 4.0, 0.25);
  return clip_at(px, py, zd, w, vp);
}

// One draw of a vertex soup.
Draw soup_draw(Ctx& c, const Viewport& vp) {
  Draw d = bare_draw(c, soup_topology(c));
  const int prims = in(1, c.o.max_triangles + 1);
  const std::size_t nv = vertex_count(d.topology, prims);
  for (std::size_t k = 0; k < nv; ++k) d.vertices.position.push_back(point_vertex(c, vp));
  return d;
}

std::vector<Draw> point_draws(Ctx& c, const Viewport& vp) {
  std::vector<Draw> out;
  const int nd = in(1, c.o.max_draws + 1);
  for (int i = 0; i < nd; ++i) out.push_back(soup_draw(c, vp));
  return out;
}

struct P2 {
  double x, y;
};

// Slivers (third vertex within h of the long edge) and needles (two vertices within h):
// longest edge L >= 4 px, h <= 1/4 px, so longest / height >= 16 before float rounding.
std::vector<Draw> sliver_draws(Ctx& c, const Viewport& vp) {
  std::vector<Draw> out;
  const double W = c.s.framebuffer.width, H = c.s.framebuffer.height;
  const int nd = in(1, c.o.max_draws + 1);
  for (int i = 0; i < nd; ++i) {
    Draw d = bare_draw(c, Topology::triangle_list);
    const int n = in(1, c.o.max_triangles + 1);
    const double w = *rc::gen::element(1.0, 2.0, 0.5);
    for (int t = 0; t < n; ++t) {
      const P2 a{real_in(-1, W + 1), real_in(-1, H + 1)};
      const double theta = real_in(0, 2 * std::numbers::pi);
      const double len = real_in(4, 2 * std::max(W, H) + 4);
      const P2 b{a.x + len * std::cos(theta), a.y + len * std::sin(theta)};
      const double h = real_in(1.0 / 256, 0.25) * (one_in(2) ? 1 : -1);
      P2 third;
      if (one_in(2)) {  // sliver
        const double u = real_in(0, 1);
        third = {a.x + u * (b.x - a.x) - h * std::sin(theta), a.y + u * (b.y - a.y) + h * std::cos(theta)};
      } else {  // needle
        const double phi = real_in(0, 2 * std::numbers::pi);
        third = {b.x + h * std::cos(phi), b.y + h * std::sin(phi)};
      }
      const double z = double(in(0, 65)) / 64.0;
      for (const P2& p : {a, b, third}) d.vertices.position.push_back(clip_at(p.x, p.y, z, w, vp));
    }
    out.push_back(std::move(d));
  }
  return out;
}

// Huge: one vertex of each triangle in the framebuffer, the others 2^e framebuffer sizes away
// (e in [5, 20]), so the triangle crosses the viewport from far outside (guard band, clipping).
std::vector<Draw> huge_draws(Ctx& c, const Viewport& vp) {
  std::vector<Draw> out;
  const double W = c.s.framebuffer.width, H = c.s.framebuffer.height;
  const int nd = in(1, c.o.max_draws + 1);
  for (int i = 0; i < nd; ++i) {
    Draw d = bare_draw(c, one_in(4) ? Topology::triangle_fan : Topology::triangle_list);
    const int n = in(1, c.o.max_triangles + 1);
    const std::size_t nv = d.topology == Topology::triangle_fan ? std::size_t(n) + 2 : 3 * std::size_t(n);
    for (std::size_t k = 0; k < nv; ++k) {
      const bool inside = d.topology == Topology::triangle_fan ? k == 0 : k % 3 == 0;
      const double z = double(in(0, 65)) / 64.0, w = *rc::gen::element(1.0, 2.0, 0.5, 64.0);
      if (inside) {
        d.vertices.position.push_back(clip_at(real_in(0, W), real_in(0, H), z, w, vp));
      } else {
        const double scale = std::ldexp(1.0, in(5, 21));
        const double ax = real_in(-1, 1), ay = real_in(-1, 1);
        // At least one axis at the full distance (the defining property).
        const double fx = one_in(2) ? (ax < 0 ? -1 : 1) : ax, fy = (std::fabs(fx) == 1) ? ay : (ay < 0 ? -1 : 1);
        d.vertices.position.push_back(clip_at(W / 2 + fx * scale * W, H / 2 + fy * scale * H, z, w, vp));
      }
    }
    out.push_back(std::move(d));
  }
  return out;
}

// Tiny: every triangle inside a box of side < 1 px around a point near a pixel centre; half of
// them below a subpixel (a few 2^-10 px), on the 2^-10 grid or off it.
std::vector<Draw> tiny_draws(Ctx& c, const Viewport& vp) {
  std::vector<Draw> out;
  const int W = int(c.s.framebuffer.width), H = int(c.s.framebuffer.height);
  const int nd = in(1, c.o.max_draws + 1);
  for (int i = 0; i < nd; ++i) {
    Draw d = bare_draw(c, Topology::triangle_list);
    const int n = in(1, 2 * c.o.max_triangles + 1);
    for (int t = 0; t < n; ++t) {
      const double cx = in(0, W) + 0.5 + double(in(-256, 257)) / 1024;
      const double cy = in(0, H) + 0.5 + double(in(-256, 257)) / 1024;
      const int reach = one_in(2) ? 460 : 4;  // in 2^-10 px: under 0.45 px, or under a subpixel
      const bool off_grid = one_in(2);
      const double z = double(in(0, 65)) / 64.0;
      for (int k = 0; k < 3; ++k) {
        double dx = double(in(-reach, reach + 1)) / 1024, dy = double(in(-reach, reach + 1)) / 1024;
        if (off_grid) dx += real_in(0, 1.0 / 2048), dy += real_in(0, 1.0 / 2048);
        d.vertices.position.push_back(clip_at(cx + dx, cy + dy, z, 1, vp));
      }
    }
    out.push_back(std::move(d));
  }
  return out;
}

// Meshes sharing edges: a grid partitioning a rectangle (indexed, random diagonals, interior
// vertices jittered on the subpixel grid), a fan around a centre (triangle_fan, or an indexed
// closed fan), or a strip.
std::vector<Draw> mesh_draws(Ctx& c, const Viewport& vp) {
  std::vector<Draw> out;
  const double W = c.s.framebuffer.width, H = c.s.framebuffer.height;
  const int nd = in(1, c.o.max_draws + 1);
  // shared_edges: every vertex on a pixel centre, so edges between them run through samples.
  const bool centres = c.dist == Distribution::shared_edges;
  auto grid = [centres](double v) { return centres ? std::floor(v) + 0.5 : std::round(v * 256) / 256; };
  for (int i = 0; i < nd; ++i) {
    const int kind = in(0, 3);
    const double z = double(in(0, 65)) / 64.0, w = *rc::gen::element(1.0, 2.0, 0.5);
    if (kind == 0) {
      Draw d = bare_draw(c, Topology::triangle_list);
      const int nx = in(1, 5), ny = in(1, 5);
      const double x0 = grid(real_in(-2, W / 2)), y0 = grid(real_in(-2, H / 2));
      const double x1 = grid(x0 + real_in(1, W + 2)), y1 = grid(y0 + real_in(1, H + 2));
      const double cw = (x1 - x0) / nx, ch = (y1 - y0) / ny;
      for (int yj = 0; yj <= ny; ++yj)
        for (int xi = 0; xi <= nx; ++xi) {
          double px = x0 + xi * cw, py = y0 + yj * ch;
          const bool interior = xi > 0 && xi < nx && yj > 0 && yj < ny;
          if (interior) px += cw * real_in(-0.3, 0.3), py += ch * real_in(-0.3, 0.3);
          d.vertices.position.push_back(clip_at(grid(px), grid(py), z, w, vp));
        }
      std::vector<std::uint32_t> idx;
      for (int yj = 0; yj < ny; ++yj)
        for (int xi = 0; xi < nx; ++xi) {
          const std::uint32_t a = std::uint32_t(yj * (nx + 1) + xi), b = a + 1, e = a + std::uint32_t(nx + 1),
                              f = e + 1;
          if (one_in(2))
            idx.insert(idx.end(), {a, b, f, a, f, e});
          else
            idx.insert(idx.end(), {a, b, e, b, f, e});
        }
      index(c, d, std::move(idx));
      out.push_back(std::move(d));
    } else if (kind == 1) {
      const bool indexed = one_in(2);
      Draw d = bare_draw(c, indexed ? Topology::triangle_list : Topology::triangle_fan);
      const int n = in(2, std::max(3, c.o.max_triangles + 2));
      const double cx = grid(real_in(0, W)), cy = grid(real_in(0, H)), r = real_in(1, std::max(W, H));
      const bool closed = indexed && n >= 3;
      const double sweep = closed ? 2 * std::numbers::pi : real_in(1, 2 * std::numbers::pi * (n - 1) / n);
      d.vertices.position.push_back(clip_at(cx, cy, z, w, vp));
      const int rim = closed ? n : n + 1;
      for (int k = 0; k < rim; ++k) {
        const double a = sweep * k / n;
        d.vertices.position.push_back(clip_at(grid(cx + r * std::cos(a)), grid(cy + r * std::sin(a)), z, w, vp));
      }
      if (indexed) {
        std::vector<std::uint32_t> idx;
        for (int k = 0; k < n; ++k) idx.insert(idx.end(), {0u, std::uint32_t(1 + k), std::uint32_t(1 + (k + 1) % rim)});
        index(c, d, std::move(idx));
      }
      out.push_back(std::move(d));
    } else {
      Draw d = bare_draw(c, Topology::triangle_strip);
      const int n = in(2, std::max(3, c.o.max_triangles + 2));
      const double x0 = grid(real_in(-2, W / 2)), y0 = grid(real_in(-2, H)), y1 = grid(real_in(-2, H + 2));
      const double step = real_in(0.5, std::max(1.0, W / 2));
      for (int k = 0; k < n + 2; ++k)
        d.vertices.position.push_back(
            clip_at(grid(x0 + step * (k / 2) + (k % 2) * step * real_in(0, 1)), k % 2 ? y1 : y0, z, w, vp));
      out.push_back(std::move(d));
    }
  }
  return out;
}

// shared_edges: each draw adds a constant colour (blend one + one, cull none, no depth, stencil or
// alpha test, all channels written) over a black clear, so a pixel's value counts the covers of
// its sample: a mesh's shared edge covered by both triangles (or neither) is a value no single
// cover gives (primsrast.adoc §Basic Polygon Rasterization: exactly one of the two).
void count_covers(Scene& s) {
  s.framebuffer.clear.color = {0, 0, 0, 0};
  for (Draw& d : s.draws) {
    Blend b;
    b.color = b.alpha = BlendEquation{BlendFactor::one, BlendFactor::one, BlendOp::add};
    d.state.blend = b;
    d.state.cull = CullMode::none;
    d.state.depth.reset();
    d.state.stencil.reset();
    d.state.alpha_test.reset();
    d.state.write_mask = ColorWriteMask{};
    d.state.polygon_mode = PolygonMode::fill;
    d.vertices.color.assign(d.vertices.position.size(), Vec4{0.125f, 0.25f, 0.0625f, 0.125f});
    d.shading.reset();
    d.texture.reset();
    d.displacement.reset();
    d.bump.reset();
  }
  s.lights.clear();
}

// Crossing the near plane or w <= 0: each triangle has one or two vertices with z < 0 (w > 0),
// w = 0, or w < 0; the others inside the view volume.
std::vector<Draw> near_draws(Ctx& c, const Viewport& vp) {
  std::vector<Draw> out;
  const double W = c.s.framebuffer.width, H = c.s.framebuffer.height;
  const int nd = in(1, c.o.max_draws + 1);
  for (int i = 0; i < nd; ++i) {
    Topology t = Topology::triangle_list;
    if (c.o.lines_and_points && one_in(6))
      t = Topology::line_list;
    else if (one_in(5))
      t = Topology::triangle_strip;
    Draw d = bare_draw(c, t);
    const int n = in(1, c.o.max_triangles + 1);
    const std::size_t per = std::size_t(vertices_per_primitive(t));
    const std::size_t nv = vertex_count(t, n);
    for (std::size_t k = 0; k < nv; ++k) {
      const bool outside = k % per == 0 || (per == 3 && k % 3 == 1 && one_in(3));
      const double px = grid_coord(-2, W + 2, 6), py = grid_coord(-2, H + 2, 6);
      if (!outside) {
        d.vertices.position.push_back(clip_at(px, py, double(in(0, 65)) / 64.0, *rc::gen::element(1.0, 2.0, 0.5), vp));
        continue;
      }
      switch (in(0, 3)) {
        case 0:  // in front of the eye, beyond the near plane: z < 0 < w
          d.vertices.position.push_back(
              clip_at(px, py, -double(in(1, 129)) / 64.0, *rc::gen::element(1.0, 2.0, 0.5), vp));
          break;
        case 1: {  // on the eye plane: w = 0
          Vec4 v = clip_at(px, py, 0.5, 1, vp);
          v[3] = 0;
          v[2] = float(in(-8, 9)) / 8.0f;
          d.vertices.position.push_back(v);
          break;
        }
        default: {  // behind the eye: w < 0
          const float w = -*rc::gen::element(1.0f, 0.5f, 2.0f, 0.125f);
          Vec4 v = clip_at(px, py, double(in(-64, 65)) / 64.0, 1, vp);
          d.vertices.position.push_back({v[0] * -w, v[1] * -w, v[2] * -w, w});
        }
      }
    }
    // Strips share vertices: the first vertex is outside, so every draw crosses.
    out.push_back(std::move(d));
  }
  return out;
}

// ---- object space ----

Mat4 mul(const Mat4& a, const Mat4& b) {
  Mat4 r{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      double v = 0;
      for (int k = 0; k < 4; ++k) v += double(a[i][k]) * double(b[k][j]);
      r[i][j] = float(v);
    }
  return r;
}

Mat4 rotation(int axis, double deg) {
  const float c = float(std::cos(deg * std::numbers::pi / 180)), s = float(std::sin(deg * std::numbers::pi / 180));
  Mat4 m = kIdentity;
  const int a = (axis + 1) % 3, b = (axis + 2) % 3;
  m[a][a] = c, m[a][b] = -s, m[b][a] = s, m[b][b] = c;
  return m;
}

std::optional<Mat4> pick_model() {
  if (one_in(3)) return std::nullopt;
  Mat4 m = kIdentity;
  const float sc = *rc::gen::element(1.0f, 0.5f, 2.0f, 1.5f);
  for (int i = 0; i < 3; ++i) m[i][i] = sc;
  m = mul(rotation(in(0, 3), 15.0 * in(0, 24)), m);
  m = mul(rotation(in(0, 3), 15.0 * in(0, 24)), m);
  for (int i = 0; i < 3; ++i) m[i][3] = float(in(-4, 5)) / 4.0f;
  return m;
}

void pick_camera(Ctx& c) {
  Camera cam;
  const float aspect = float(c.s.framebuffer.width) / float(c.s.framebuffer.height);
  const float dist = float(in(4, 13)) / 2.0f;
  if (one_in(3)) {
    // A view matrix: rotate the world about y, then move it dist along -z.
    Mat4 v = rotation(1, 15.0 * in(0, 24));
    v = mul(rotation(0, 15.0 * in(-2, 3)), v);
    v[2][3] -= dist;
    cam.view = v;
  } else {
    LookAt l;
    l.eye = {float(in(-4, 5)) / 2.0f, float(in(-4, 5)) / 2.0f, dist};
    l.target = {float(in(-2, 3)) / 4.0f, float(in(-2, 3)) / 4.0f, 0};
    cam.view = l;
  }
  const float near = *rc::gen::element(0.5f, 0.1f, 1.0f, 2.0f, 3.0f), far = *rc::gen::element(10.0f, 100.0f, 4.0f);
  switch (in(0, 3)) {
    case 0: {
      Perspective p;
      p.fovy_deg = *rc::gen::element(60.0f, 45.0f, 90.0f, 30.0f, 120.0f);
      p.aspect = aspect, p.near = near, p.far = std::max(far, near + 1);
      cam.projection = p;
      break;
    }
    case 1: {
      Ortho o;
      const float h = *rc::gen::element(2.0f, 1.0f, 3.0f);
      o.left = -h * aspect, o.right = h * aspect, o.bottom = -h, o.top = h;
      o.near = near, o.far = std::max(far, near + 1);
      cam.projection = o;
      break;
    }
    default: {
      // Vulkan perspective matrix (y down, z in [0, w]) with its own field of view.
      const double f = 1 / std::tan(0.5 * double(*rc::gen::element(60.0f, 90.0f, 40.0f)) * std::numbers::pi / 180);
      const double n = near, fa = std::max(far, near + 1);
      Mat4 m{};
      m[0][0] = float(f / aspect), m[1][1] = float(-f);
      m[2][2] = float(fa / (n - fa)), m[2][3] = float(n * fa / (n - fa)), m[3][2] = -1;
      cam.projection = m;
    }
  }
  c.s.camera = cam;
  c.drawn.add(F::camera);
}

// Object-space grids (a height field on [-1,1]^2) and UV spheres, with normals and uv.
std::vector<Draw> object_draws(Ctx& c) {
  std::vector<Draw> out;
  pick_camera(c);
  const int nd = in(1, c.o.max_draws + 1);
  for (int i = 0; i < nd; ++i) {
    Draw d = bare_draw(c, Topology::triangle_list);
    d.space = Space::object;
    c.drawn.add(F::object_space);
    d.model = pick_model();
    std::vector<std::uint32_t> idx;
    auto quads = [&](int nu, int nv) {
      for (int j = 0; j < nv; ++j)
        for (int k = 0; k < nu; ++k) {
          const std::uint32_t a = std::uint32_t(j * (nu + 1) + k), b = a + 1, e = a + std::uint32_t(nu + 1), f = e + 1;
          idx.insert(idx.end(), {a, b, f, a, f, e});
        }
    };
    if (one_in(2)) {
      const int nu = in(1, 5), nv = in(1, 5);
      const bool bumpy = one_in(3);
      for (int j = 0; j <= nv; ++j)
        for (int k = 0; k <= nu; ++k) {
          const float x = -1 + 2.0f * float(k) / float(nu), y = -1 + 2.0f * float(j) / float(nv);
          const float z = bumpy ? float(in(-2, 3)) / 8.0f : 0.0f;
          d.vertices.position.push_back({x, y, z, 1});
          d.vertices.normal.push_back({0, 0, 1});
          d.vertices.uv.push_back({float(k) / float(nu), float(j) / float(nv)});
        }
      quads(nu, nv);
    } else {
      const int slices = in(3, 9), stacks = in(2, 7);
      const float r = *rc::gen::element(1.0f, 0.5f, 1.5f);
      for (int j = 0; j <= stacks; ++j)
        for (int k = 0; k <= slices; ++k) {
          const double th = std::numbers::pi * j / stacks, ph = 2 * std::numbers::pi * k / slices;
          const Vec3 n{float(std::sin(th) * std::cos(ph)), float(std::cos(th)), float(std::sin(th) * std::sin(ph))};
          d.vertices.position.push_back({r * n[0], r * n[1], r * n[2], 1});
          d.vertices.normal.push_back(n);
          d.vertices.uv.push_back({float(k) / float(slices), float(j) / float(stacks)});
        }
      quads(slices, stacks);
    }
    index(c, d, std::move(idx));
    out.push_back(std::move(d));
  }
  return out;
}

// ---- state (feature-directed) ----

CompareOp compare_op(const Ctx& c) {
  if (c.rates.every_enum) return any_enum<CompareOp>(8);
  return *rc::gen::element(CompareOp::less, CompareOp::less_or_equal, CompareOp::greater, CompareOp::always,
                           CompareOp::equal);
}

StencilFace stencil_face(const Ctx& c) {
  StencilFace f;
  const int ops = c.rates.every_enum ? 8 : 3;
  f.fail = any_enum<StencilOp>(ops), f.pass = any_enum<StencilOp>(ops), f.depth_fail = any_enum<StencilOp>(ops);
  if (!c.rates.every_enum && one_in(3)) f.pass = *rc::gen::element(StencilOp::increment_and_wrap, StencilOp::invert);
  f.compare = compare_op(c);
  f.reference = std::uint32_t(*rc::gen::element(0, 1, 2, 128, 255));
  f.compare_mask = *rc::gen::element(0xffu, 0x0fu, 0x01u);
  f.write_mask = *rc::gen::element(0xffu, 0xf0u, 0x01u);
  return f;
}

bool face_active(const StencilFace& f) {
  return !(f.compare == CompareOp::always && f.fail == StencilOp::keep && f.pass == StencilOp::keep &&
           f.depth_fail == StencilOp::keep);
}

bool constant_factor(BlendFactor f) {
  return f == BlendFactor::constant_color || f == BlendFactor::one_minus_constant_color ||
         f == BlendFactor::constant_alpha || f == BlendFactor::one_minus_constant_alpha;
}

void pick_state(Ctx& c, Draw& d) {
  const int n = c.rates.state;
  FeatureSet& f = c.drawn;
  State& st = d.state;
  const Framebuffer& fb = c.s.framebuffer;
  const bool tri = is_triangle(d.topology);
  if (tri && forced(c, "polygon_mode") >= 0) {
    st.polygon_mode = static_cast<PolygonMode>(forced(c, "polygon_mode"));
    if (st.polygon_mode != PolygonMode::fill)
      f.add(st.polygon_mode == PolygonMode::line ? F::polygon_mode_line : F::polygon_mode_point);
  } else if (tri && one_in(2 * n)) {
    st.polygon_mode = *rc::gen::element(PolygonMode::line, PolygonMode::point);
    f.add(st.polygon_mode == PolygonMode::line ? F::polygon_mode_line : F::polygon_mode_point);
  }
  const bool lines_drawn = is_line(d.topology) || (tri && st.polygon_mode == PolygonMode::line);
  const bool points_drawn = d.topology == Topology::point_list || (tri && st.polygon_mode == PolygonMode::point);
  if (lines_drawn && one_in(n)) st.line_width = *rc::gen::element(2.0f, 3.0f, 1.5f, 4.0f), f.add(F::wide_lines);
  if (points_drawn && one_in(n)) st.point_size = *rc::gen::element(2.0f, 3.0f, 0.75f, 4.5f), f.add(F::large_points);
  if (tri && forced(c, "cull") >= 0) {
    st.cull = static_cast<CullMode>(forced(c, "cull"));
    if (st.cull != CullMode::none) f.add(F::cull);
  } else if (tri && one_in(n)) {
    st.cull = *rc::gen::element(CullMode::back, CullMode::front, CullMode::front_and_back);
    f.add(F::cull);
  }
  const int pass = forced(c, "stencil_pass_op");
  if (fb.stencil && (pass >= 0 ? pass > 0 : one_in(n))) {
    StencilState ss{stencil_face(c), stencil_face(c)};
    if (pass > 0) ss.front.pass = static_cast<StencilOp>(pass - 1);
    if (!face_active(ss.front) && !face_active(ss.back)) ss.back.pass = StencilOp::replace;
    st.stencil = ss;
    f.add(F::stencil_test);
  }
  const bool facing_matters = st.cull == CullMode::front || st.cull == CullMode::back || st.stencil;
  if (tri && forced_or(c, "front_face", facing_matters && one_in(2))) {
    st.front_face = FrontFace::cw;
    if (facing_matters) f.add(F::front_face_cw);  // (scene/features.cpp counts it only then)
  }
  if (const int v = forced(c, "interpolation"); v >= 0 ? v > 0 : one_in(n)) {
    st.interpolation =
        v > 0 ? static_cast<Interpolation>(v) : *rc::gen::element(Interpolation::noperspective, Interpolation::flat);
    f.add(st.interpolation == Interpolation::flat ? F::flat_interpolation : F::noperspective);
  }
  if (forced_or(c, "provoking_vertex", one_in(n)))
    st.provoking_vertex = ProvokingVertex::last, f.add(F::provoking_last);

  const bool has_depth = fb.depth != DepthFormat::none;
  const int depth_op = forced(c, "depth_test");
  const bool test = has_depth && (depth_op >= 0 ? depth_op > 0 : one_in(std::max(1, n / 2)));
  const bool bias = has_depth && forced_or(c, "depth_bias", one_in(n));
  const bool clamp = forced_or(c, "depth_clamp", one_in(c.dist == Distribution::near_crossing ? 3 : 2 * n));
  if (test || bias || clamp) {
    DepthState ds;
    ds.test = test;
    ds.write = test && forced_or(c, "depth_write", !one_in(4));
    ds.compare = depth_op > 0 ? static_cast<CompareOp>(depth_op - 1) : test ? compare_op(c) : CompareOp::less;
    if (test) f.add(F::depth_test);
    if (ds.write) f.add(F::depth_write);
    if (bias) {
      DepthBias b;
      b.constant = float(in(-4, 5));
      b.slope = float(in(-2, 3)) * 0.5f;
      if (b.constant == 0 && b.slope == 0) b.constant = 1;
      if (one_in(3)) b.clamp = *rc::gen::element(0.01f, -0.01f), f.add(F::depth_bias_clamp);
      ds.bias = b;
      f.add(F::depth_bias);
    }
    if (clamp) ds.clamp = true, f.add(F::depth_clamp);
    st.depth = ds;
  }
  if (const int v = forced(c, "alpha_test"); v >= 0 ? v > 0 : one_in(n)) {
    AlphaTest at;
    at.compare = v > 0 ? static_cast<CompareOp>(v - 1) : static_cast<CompareOp>(in(0, 7));  // never .. greater_or_equal
    at.reference = *rc::gen::element(0.5f, 0.0f, 0.25f, 1.0f, 0.3f);
    st.alpha_test = at;
    if (at.compare != CompareOp::always) f.add(F::alpha_test);  // an `always` test changes nothing
  }
  const int blend = forced(c, "blend_op");
  if (blend >= 0 ? blend > 0 : one_in(n)) {
    Blend b;
    const bool want_constant = one_in(3), want_minmax = blend > 0 ? blend >= 4 : one_in(3);
    auto factor = [&] {
      if (!c.rates.every_enum && !want_constant)
        return *rc::gen::element(BlendFactor::src_alpha, BlendFactor::one_minus_src_alpha, BlendFactor::one,
                                 BlendFactor::zero, BlendFactor::dst_color);
      BlendFactor x = any_enum<BlendFactor>(15);
      if (!want_constant && constant_factor(x)) x = BlendFactor::src_alpha_saturate;
      return x;
    };
    b.color.src = factor(), b.color.dst = factor(), b.alpha.src = factor(), b.alpha.dst = factor();
    if (want_constant && !constant_factor(b.color.src) && !constant_factor(b.color.dst) &&
        !constant_factor(b.alpha.src) && !constant_factor(b.alpha.dst))
      b.color.dst = *rc::gen::element(BlendFactor::constant_color, BlendFactor::one_minus_constant_color,
                                      BlendFactor::constant_alpha, BlendFactor::one_minus_constant_alpha);
    auto op = [&] { return any_enum<BlendOp>(want_minmax ? 5 : 3); };
    b.color.op = op(), b.alpha.op = op();
    if (blend > 0) b.color.op = static_cast<BlendOp>(blend - 1);
    auto mm = [](BlendOp o) { return o == BlendOp::min || o == BlendOp::max; };
    if (want_minmax && !mm(b.color.op) && !mm(b.alpha.op)) b.alpha.op = *rc::gen::element(BlendOp::min, BlendOp::max);
    if (want_constant) b.constant = rgba(), f.add(F::blend_constant);
    if (want_minmax) f.add(F::blend_min_max);
    st.blend = b;
    f.add(F::blend);
  }
  if (forced_or(c, "write_mask", one_in(2 * n))) {
    st.write_mask = {bool(in(0, 2)), bool(in(0, 2)), bool(in(0, 2)), bool(in(0, 2))};
    if (st.write_mask.all()) st.write_mask.g = false;
    f.add(F::write_mask);
  }
  if (forced_or(c, "vertex_color", one_in(2))) {
    const std::size_t nv = d.vertices.position.size();
    const bool flat_color = one_in(3);
    const Vec4 c0 = rgba();
    for (std::size_t k = 0; k < nv; ++k) d.vertices.color.push_back(flat_color ? c0 : rgba());
    f.add(F::vertex_color);
  }
}

// ---- lighting ----

void pick_lights(Ctx& c) {
  const int n = in(1, 4);
  for (int i = 0; i < n; ++i) {
    Light l;
    l.type = any_enum<LightType>(4);
    if (const int t = forced(c, "light"); i == 0 && t >= 0) l.type = static_cast<LightType>(t + 1);
    l.color = {*rc::gen::element(1.0f, 0.5f, 0.8f), *rc::gen::element(1.0f, 0.5f, 0.3f), *rc::gen::element(1.0f, 0.5f)};
    l.position = vec3_in(2);
    l.position[2] = std::abs(l.position[2]) + 0.5f;
    l.direction = vec3_in(1);
    if (l.direction == Vec3{0, 0, 0}) l.direction = {0, 0, -1};
    if ((l.type == LightType::point || l.type == LightType::spot) && one_in(2))
      l.attenuation =
          Vec3{*rc::gen::element(1.0f, 0.5f, 2.0f), *rc::gen::element(0.0f, 0.5f), *rc::gen::element(0.0f, 0.25f)};
    if (l.type == LightType::spot) {
      l.exponent = *rc::gen::element(0.0f, 1.0f, 2.0f, 8.0f, 32.0f);
      l.cutoff_deg = *rc::gen::element(180.0f, 30.0f, 45.0f, 60.0f, 90.0f);
    }
    c.s.lights.push_back(l);
  }
  for (const char* name : {"m0", "m1"}) {
    Material m;
    m.ambient = {color_value(), color_value(), color_value()};
    m.diffuse = {color_value(), color_value(), color_value()};
    if (one_in(2)) m.specular = {color_value(), color_value(), 1.0f};
    m.shininess = *rc::gen::element(1.0f, 2.0f, 8.0f, 32.0f, 64.0f, 0.5f);
    m.alpha = *rc::gen::element(1.0f, 0.5f, 0.75f);
    c.s.materials[name] = m;
  }
}

void light_draw(Ctx& c, Draw& d) {
  FeatureSet& f = c.drawn;
  const std::size_t nv = d.vertices.position.size();
  Shading sh;
  sh.model = *rc::gen::element(ShadingModel::gouraud, ShadingModel::flat, ShadingModel::phong);
  sh.reflection = any_enum<Reflection>(3);
  if (const int m = forced(c, "shading"); m > 0) sh.model = static_cast<ShadingModel>(m);
  if (const int r = forced(c, "reflection"); r >= 0) sh.reflection = static_cast<Reflection>(r);
  sh.material = one_in(2) ? "m0" : "m1";
  if (is_triangle(d.topology) && one_in(3)) {
    sh.normals = NormalSource::average;
    f.add(F::average_normals);
  } else if (d.vertices.normal.size() != nv) {
    d.vertices.normal.clear();
    const bool same = one_in(2);
    Vec3 n0 = vec3_in(1);
    if (n0 == Vec3{0, 0, 0}) n0 = {0, 0, 1};
    for (std::size_t k = 0; k < nv; ++k) {
      Vec3 nk = same ? n0 : vec3_in(1);
      if (nk == Vec3{0, 0, 0}) nk = {0, 0, 1};
      d.vertices.normal.push_back(nk);
    }
  }
  if (d.space == Space::clip && d.vertices.world_position.size() != nv)
    for (std::size_t k = 0; k < nv; ++k) d.vertices.world_position.push_back(vec3_in(2));
  f.add(F::lighting);
  f.add(sh.model == ShadingModel::flat      ? F::shading_flat
        : sh.model == ShadingModel::gouraud ? F::shading_gouraud
                                            : F::shading_phong);
  bool lit_by_direction = false;
  for (const Light& l : c.s.lights) {
    const F kinds[] = {F::light_ambient, F::light_directional, F::light_point, F::light_spot};
    f.add(kinds[static_cast<int>(l.type)]);
    if (l.type != LightType::ambient) lit_by_direction = true;
    if (l.attenuation) f.add(F::attenuation);
  }
  if (lit_by_direction) {
    f.add(F::reflection_lambert);
    if (c.s.materials.at(sh.material).specular != Vec3{0, 0, 0}) {
      f.add(F::specular);
      if (sh.reflection == Reflection::phong) f.add(F::reflection_phong);
      if (sh.reflection == Reflection::blinn_phong) f.add(F::reflection_blinn_phong);
    }
  }
  d.shading = sh;
}

// ---- texturing ----

Vec4 texel(TextureFormat fmt) {
  Vec4 t = rgba();
  if (fmt == TextureFormat::rgba8)
    for (float& v : t) v = std::round(v * 255) / 255;
  return t;
}

void pick_textures(Ctx& c) {
  const int nt = in(1, 3);
  for (int i = 0; i < nt; ++i) {
    Texture t;
    t.width = std::uint32_t(*rc::gen::element(4, 1, 2, 3, 8, 16));
    t.height = std::uint32_t(*rc::gen::element(4, 1, 2, 5, 8, 16));
    t.format = one_in(3) ? TextureFormat::rgba32f : TextureFormat::rgba8;
    if (const int v = forced(c, "texture_format"); v >= 0) t.format = static_cast<TextureFormat>(v);
    switch (in(0, 4)) {
      case 0: {
        Checker ch;
        ch.size = std::uint32_t(in(1, 4));
        ch.a = rgba(), ch.b = rgba();
        t.source = ch;
        break;
      }
      case 1: {
        Gradient g;
        g.from = rgba(), g.to = rgba();
        g.axis = *rc::gen::element(Axis::x, Axis::y);
        t.source = g;
        break;
      }
      case 2: t.source = TexelIds{}; break;
      default: {
        TexelData dd;
        for (std::uint32_t k = 0; k < t.width * t.height; ++k) dd.texels.push_back(texel(t.format));
        t.source = dd;
      }
    }
    const int mips = in(0, 3);
    if (mips == 1) t.mipmaps = MipmapSource::generate;
    if (mips == 2 && (t.width > 1 || t.height > 1)) {
      t.mipmaps = MipmapSource::levels;
      std::uint32_t w = t.width, h = t.height;
      const int given = in(1, 4);
      for (int l = 0; l < given && (w > 1 || h > 1); ++l) {
        w = std::max(1u, w / 2), h = std::max(1u, h / 2);
        TexelData level;
        const Vec4 fill = texel(t.format);
        for (std::uint32_t k = 0; k < w * h; ++k) level.texels.push_back(one_in(2) ? fill : texel(t.format));
        t.levels.push_back(level);
      }
    }
    c.s.textures["t" + std::to_string(i)] = t;
    Sampler sm;
    sm.address = {any_enum<AddressMode>(5), any_enum<AddressMode>(5)};
    sm.border = *rc::gen::element(Vec4{0, 0, 0, 1}, Vec4{0, 0, 0, 0}, Vec4{1, 1, 1, 1});
    sm.mag = any_enum<Filter>(2), sm.min = any_enum<Filter>(2);
    sm.mip = any_enum<MipMode>(3);
    if (const int v = forced(c, "address"); v >= 0) sm.address[0] = static_cast<AddressMode>(v);
    if (const int v = forced(c, "filter"); v >= 0) sm.mag = static_cast<Filter>(v);
    if (const int v = forced(c, "mip"); v >= 0) sm.mip = static_cast<MipMode>(v);
    if (one_in(3)) sm.lod_bias = float(in(-8, 9)) * 0.5f;
    if (one_in(4)) sm.min_lod = float(in(0, 5)) * 0.5f;
    if (one_in(4)) sm.max_lod = sm.min_lod + float(in(0, 5)) * 0.5f;
    if (one_in(4)) sm.anisotropy = float(*rc::gen::element(2, 4, 16));
    c.s.samplers["s" + std::to_string(i)] = sm;
  }
}

void texture_draw(Ctx& c, Draw& d) {
  FeatureSet& f = c.drawn;
  const int nt = int(c.s.textures.size());
  TextureBinding b;
  b.texture = "t" + std::to_string(in(0, nt));
  b.sampler = "s" + std::to_string(in(0, nt));
  b.function = any_enum<TextureFunction>(4);
  if (const int v = forced(c, "texture"); v > 0) b.function = static_cast<TextureFunction>(v - 1);
  const std::size_t nv = d.vertices.position.size();
  const int projector = forced(c, "projector");
  if (projector >= 0 ? projector == 0 : !one_in(4)) {
    if (d.vertices.uv.size() != nv || one_in(3)) {
      d.vertices.uv.clear();
      const bool large = one_in(10);
      for (std::size_t k = 0; k < nv; ++k) {
        const float u = float(in(-16, 25)) / 8.0f, v = float(in(-16, 25)) / 8.0f;
        d.vertices.uv.push_back(large ? Vec2{u * 4096.0f, v} : Vec2{u, v});
      }
    }
  } else {
    b.projector.type = static_cast<ProjectorType>(projector > 0 ? projector : in(1, 6));
    b.projector.axis = any_enum<Axis>(3);
    if (one_in(3)) {
      // An environment map: the reflection vector of the world normal (given here if the draw
      // has none), and world positions on clip draws.
      b.projector.input = ProjectorInput::reflection;
      if (d.vertices.normal.size() != nv) {
        d.vertices.normal.clear();
        for (std::size_t k = 0; k < nv; ++k) d.vertices.normal.push_back(vec3_in(2));
      }
      if (d.space == Space::clip && d.vertices.world_position.size() != nv) {
        d.vertices.world_position.clear();
        for (std::size_t k = 0; k < nv; ++k) d.vertices.world_position.push_back(vec3_in(2));
      }
    } else if (!d.vertices.normal.empty() && one_in(2)) {
      b.projector.input = ProjectorInput::normal;
    } else if (d.space == Space::clip && d.vertices.world_position.size() != nv) {
      for (std::size_t k = 0; k < nv; ++k) d.vertices.world_position.push_back(vec3_in(2));
    }
  }
  d.texture = b;
  f.add(F::texture);
  const F funcs[] = {F::texfunc_replace, F::texfunc_modulate, F::texfunc_decal, F::texfunc_add};
  f.add(funcs[static_cast<int>(b.function)]);
  const F projs[] = {F::projector_uv,        F::projector_planar, F::projector_cylindrical,
                     F::projector_spherical, F::projector_cube,   F::projector_sphere_map};
  f.add(projs[static_cast<int>(b.projector.type)]);
  if (is_environment_map(b.projector)) f.add(F::environment_map);
  const Texture& t = c.s.textures.at(b.texture);
  if (t.format == TextureFormat::rgba32f) f.add(F::texture_rgba32f);
  if (t.mipmaps != MipmapSource::none) f.add(F::mipmaps);
  const Sampler& sm = c.s.samplers.at(b.sampler);
  if (sm.mag == Filter::linear || sm.min == Filter::linear) f.add(F::filter_linear);
  if (sm.mip == MipMode::nearest) f.add(F::mip_nearest);
  if (sm.mip == MipMode::linear) f.add(F::mip_linear);
  if (sm.anisotropy > 1) f.add(F::anisotropy);
  if (sm.lod_bias != 0) f.add(F::lod_bias);
  const F modes[] = {F::address_repeat, F::address_mirrored_repeat, F::address_clamp_to_edge,
                     F::address_clamp_to_border, F::address_mirror_clamp_to_edge};
  for (AddressMode a : sm.address) f.add(modes[static_cast<int>(a)]);
}

// A height map (a displacement or bump map): one of the scene's textures through a sampler of its
// own (named prefix + number) that reads the base level (mip none, no bias, min_lod 0, no
// anisotropy: docs/scene-format.md §displacement, §bump), `scale`; the features it draws.
HeightMap height_map(Ctx& c, const char* prefix, float scale, F feature) {
  Sampler sm;
  sm.address = {any_enum<AddressMode>(5), any_enum<AddressMode>(5)};
  sm.mag = any_enum<Filter>(2), sm.min = any_enum<Filter>(2);
  const std::string name = prefix + std::to_string(c.s.samplers.size());
  c.s.samplers[name] = sm;
  const HeightMap m{"t" + std::to_string(in(0, int(c.s.textures.size()))), name, scale};
  c.drawn.add(feature);
  const Texture& t = c.s.textures.at(m.texture);
  if (t.format == TextureFormat::rgba32f) c.drawn.add(F::texture_rgba32f);
  if (t.mipmaps != MipmapSource::none) c.drawn.add(F::mipmaps);
  if (sm.mag == Filter::linear || sm.min == Filter::linear) c.drawn.add(F::filter_linear);
  const F modes[] = {F::address_repeat, F::address_mirrored_repeat, F::address_clamp_to_edge,
                     F::address_clamp_to_border, F::address_mirror_clamp_to_edge};
  for (AddressMode a : sm.address) c.drawn.add(modes[static_cast<int>(a)]);
  return m;
}

// A displacement map on an object draw with normals and uv (one in four of them), scale in
// [-1/2, 1/2].
void displacement_draw(Ctx& c, Draw& d) {
  const std::size_t nv = d.vertices.position.size();
  if (d.space != Space::object || d.vertices.normal.size() != nv || d.vertices.uv.size() != nv) return;
  if ((d.shading && d.shading->normals == NormalSource::average) || !one_in(4)) return;
  d.displacement = height_map(c, "sd", float(in(-4, 5)) / 8, F::displacement_map);
}

// A bump map on a Phong-lit draw with given normals, smooth interpolation and no texture or a uv
// one (one in three of them): uv where the draw has none, tangents one direction for the draw (one
// in four: each vertex its own), scale in [-4, 4].
void bump_draw(Ctx& c, Draw& d) {
  const std::size_t nv = d.vertices.position.size();
  if (!d.shading || d.shading->model != ShadingModel::phong || d.shading->normals != NormalSource::given ||
      d.vertices.normal.size() != nv || d.state.interpolation == Interpolation::flat)
    return;
  if ((d.texture && d.texture->projector.type != ProjectorType::uv) || !one_in(3)) return;
  if (d.vertices.uv.size() != nv) {
    d.vertices.uv.clear();
    for (std::size_t k = 0; k < nv; ++k) d.vertices.uv.push_back({float(in(-8, 17)) / 8, float(in(-8, 17)) / 8});
  }
  d.vertices.tangent.clear();
  const bool each = one_in(4);
  Vec3 t0 = vec3_in(1);
  if (t0 == Vec3{0, 0, 0}) t0 = {1, 0, 0};
  for (std::size_t k = 0; k < nv; ++k) d.vertices.tangent.push_back(each ? vec3_in(1) : t0);
  d.bump = height_map(c, "sb", float(in(-16, 17)) / 4, F::bump_map);
}

// A pass for a textured scene (one in six of them, not shared_edges): texture t0 becomes the
// colour of pass "p0", whose draws are the filled triangles of an unlit, untextured scene of the
// uniform distribution (so
// the scene's lights, materials and samplers serve it unchanged) rendered at t0's size and
// format, t0's generated mipmaps kept (given levels become generated ones): the oracle's pass
// envelopes and interval texels (docs/scene-format.md §passes).
GeneratedScene generate(Distribution dist, const SceneGenOptions& o);

void pass_texture(Scene& s, const SceneGenOptions& o) {
  const auto t = s.textures.find("t0");
  if (t == s.textures.end() || !one_in(6)) return;
  SceneGenOptions po = o;
  po.lighting = po.texturing = po.multisampling = false;  // a pass renders with one sample
  const Scene inner = generate(Distribution::uniform, po).scene;
  Pass ps;
  ps.name = "p0";
  ps.framebuffer = inner.framebuffer;
  ps.framebuffer.width = t->second.width, ps.framebuffer.height = t->second.height;
  ps.framebuffer.color = t->second.format == TextureFormat::rgba32f ? ColorFormat::rgba32f : ColorFormat::rgba8;
  ps.camera = inner.camera;
  // Filled, perspective-interpolated triangles without blending: a blend the new colour format
  // may not support is left out, and so are lines, points, polygon modes and noperspective, which
  // the known defects of Mesa's rasterizers strike (docs/known-failures.md) and which a pass would
  // hide from their matchers (they judge the scene's image only: docs/fuzzing.md).
  for (Draw d : inner.draws) {
    if (!is_triangle(d.topology)) continue;
    d.state.blend.reset();
    d.state.polygon_mode = PolygonMode::fill;
    d.state.interpolation = Interpolation::perspective;
    ps.draws.push_back(std::move(d));
  }
  s.passes.push_back(std::move(ps));
  t->second.source = PassOutput{"p0"};
  if (t->second.mipmaps == MipmapSource::levels) t->second.mipmaps = MipmapSource::generate;
  t->second.levels.clear();
}

// A shadow map for a lit scene (one in four of those with a Phong draw that has world positions
// and a light that is not ambient): pass "light" renders the scene's filled triangles, unlit and
// untextured, depth-tested, into a depth attachment (d16, d24 or d32f, 8 to 32 pixels a side) from
// the first such light (a look-at from its position, or from 4 units against its direction, with a
// perspective or ortho projection); every such draw compares with its depth (nearest or linear,
// clamp to edge or to a border of depth 0 or 1, bias in [-1/64, 1/16]): the shadow oracle
// (docs/scene-format.md §shadow).
void shadow_pass(Scene& s) {
  std::size_t light = s.lights.size();
  for (std::size_t i = 0; i < s.lights.size() && light == s.lights.size(); ++i)
    if (s.lights[i].type != LightType::ambient) light = i;
  const auto receives = [&](const Draw& d) {
    return d.shading && d.shading->model == ShadingModel::phong &&
           (d.space == Space::object || d.vertices.world_position.size() == d.vertices.position.size());
  };
  if (light == s.lights.size() || std::none_of(s.draws.begin(), s.draws.end(), receives) || !one_in(4)) return;
  const Light& l = s.lights[light];
  Pass ps;
  ps.name = "light";
  const std::uint32_t size = std::uint32_t(8 * in(1, 5));
  ps.framebuffer.width = ps.framebuffer.height = size;
  ps.framebuffer.depth = std::array{DepthFormat::d16, DepthFormat::d24, DepthFormat::d32f}[std::size_t(in(0, 3))];
  LookAt view;
  const double len = std::hypot(double(l.direction[0]), double(l.direction[1]), double(l.direction[2]));
  const double k = len > 0 ? -4 / len : 0;
  view.eye = l.type == LightType::directional ? Vec3{float(k * l.direction[0]), float(k * l.direction[1]),
                                                     float(k * l.direction[2] + (len > 0 ? 0 : 4))}
                                              : l.position;
  view.target = {0, 0, 0};
  if (std::fabs(view.eye[0]) + std::fabs(view.eye[2]) < 1e-3f) view.up = {1, 0, 0};
  Camera cam;
  cam.view = view;
  if (one_in(2))
    cam.projection = Perspective{float(in(60, 101)), 1, 0.1f, 20};
  else
    cam.projection = Ortho{-2, 2, -2, 2, 0.1f, 20};
  ps.camera = cam;
  for (Draw d : s.draws) {
    if (!is_triangle(d.topology)) continue;
    d.shading.reset(), d.texture.reset(), d.bump.reset(), d.displacement.reset(), d.shadow.reset();
    d.vertices.color.clear(), d.vertices.tangent.clear();
    d.state.blend.reset(), d.state.alpha_test.reset(), d.state.stencil.reset();
    d.state.polygon_mode = PolygonMode::fill;
    d.state.interpolation = Interpolation::perspective;
    DepthState depth;
    depth.compare = CompareOp::less;
    d.state.depth = depth;
    ps.draws.push_back(std::move(d));
  }
  s.passes.push_back(std::move(ps));
  Texture t;
  t.width = t.height = size;
  t.format = TextureFormat::rgba32f;
  t.source = PassOutput{"light", PassAspect::depth};
  s.textures["ts"] = t;
  Sampler sm;
  sm.mag = sm.min = one_in(2) ? Filter::nearest : Filter::linear;
  const AddressMode a = one_in(2) ? AddressMode::clamp_to_edge : AddressMode::clamp_to_border;
  sm.address = {a, a};
  sm.border = one_in(2) ? Vec4{1, 0, 0, 1} : Vec4{0, 0, 0, 1};
  s.samplers["ss"] = sm;
  const float bias = float(in(-1, 5)) / 64;
  for (Draw& d : s.draws)
    if (receives(d)) d.shadow = Shadow{"ts", "ss", std::uint32_t(light), bias, std::nullopt};
}

// Multisampling for one scene in eight without lines (they are rectangles when multisampled,
// which the reference does not rasterize): 4 samples three times in five (lavapipe's only count
// above 1), else 2 or 8 (docs/scene-format.md §framebuffer).
void multisample(Scene& s) {
  for (const Draw& d : s.draws)
    if (is_line(d.topology) || (is_triangle(d.topology) && d.state.polygon_mode == PolygonMode::line)) return;
  if (!one_in(8)) return;
  s.framebuffer.samples = *rc::gen::element(4u, 4u, 4u, 2u, 8u);
}

Rates rates_of(Distribution d) {
  switch (d) {
    case Distribution::states:
    case Distribution::pairs: return {2, 4, 4, true};
    case Distribution::shading: return {6, 1, 6, false};
    case Distribution::texturing: return {6, 6, 1, false};
    case Distribution::object_mesh: return {5, 3, 3, false};
    default: return {};
  }
}

GeneratedScene generate(Distribution dist, const SceneGenOptions& o) {
  GeneratedScene g;
  g.distribution = dist;
  Scene& s = g.scene;
  s.name = std::string("generated-") + std::string(distribution_name(dist));
  Ctx c{o, dist, rates_of(dist), s, g.drawn};
  if (dist == Distribution::pairs) {
    const auto& rows = covering_rows();
    c.row = &rows[o.pairs_row ? *o.pairs_row % rows.size() : std::size_t(in(0, int(rows.size())))];
  }
  const bool exact = dist == Distribution::subpixel_grid || dist == Distribution::pixel_centres ||
                     dist == Distribution::snap_boundary || dist == Distribution::states ||
                     dist == Distribution::pairs || dist == Distribution::shading || dist == Distribution::texturing ||
                     dist == Distribution::mesh || dist == Distribution::near_crossing || dist == Distribution::tiny ||
                     dist == Distribution::shared_edges;
  pick_target(c, exact);
  const Viewport vp = effective_viewport(s);
  switch (dist) {
    case Distribution::slivers: s.draws = sliver_draws(c, vp); break;
    case Distribution::huge: s.draws = huge_draws(c, vp); break;
    case Distribution::tiny: s.draws = tiny_draws(c, vp); break;
    case Distribution::mesh:
    case Distribution::shared_edges: s.draws = mesh_draws(c, vp); break;
    case Distribution::near_crossing: s.draws = near_draws(c, vp); break;
    case Distribution::object_mesh: s.draws = object_draws(c); break;
    case Distribution::states:
    case Distribution::shading:
    case Distribution::texturing: s.draws = one_in(3) ? mesh_draws(c, vp) : point_draws(c, vp); break;
    case Distribution::pairs: {
      // The first draw takes the row's topology; the others are free.
      s.draws = {soup_draw(c, vp)};
      const StateRow* row = c.row;
      c.row = nullptr;
      for (int k = in(0, o.max_draws); k > 0; --k) s.draws.push_back(soup_draw(c, vp));
      c.row = row;
      break;
    }
    default: s.draws = point_draws(c, vp); break;
  }
  // With a row, only the first draw takes it: the row is off for the others (`with_row`).
  const StateRow* row = c.row;
  const auto with_row = [&](const Draw& d) { c.row = &d == &s.draws.front() ? row : nullptr; };
  for (Draw& d : s.draws) with_row(d), pick_state(c, d);
  c.row = row;
  const int shading = forced(c, "shading"), texture = forced(c, "texture");
  if (o.lighting && (shading >= 0 ? shading > 0 : one_in(c.rates.light))) {
    pick_lights(c);
    std::size_t lit = 0;
    for (Draw& d : s.draws) {
      with_row(d);
      const bool first = &d == &s.draws.front();
      if (row && first ? shading > 0 : one_in(2) || (&d == &s.draws.back() && lit == 0)) light_draw(c, d), ++lit;
    }
    c.row = row;
  }
  if (o.texturing && (texture >= 0 ? texture > 0 : one_in(c.rates.texture))) {
    pick_textures(c);
    std::size_t textured = 0;
    for (Draw& d : s.draws) {
      with_row(d);
      const bool first = &d == &s.draws.front();
      if (row && first ? texture > 0 : one_in(2) || (&d == &s.draws.back() && textured == 0))
        texture_draw(c, d), ++textured;
      displacement_draw(c, d);
      bump_draw(c, d);
    }
    c.row = row;
  }
  if (dist == Distribution::shared_edges) {
    count_covers(s);
    g.drawn = features(s);  // the states it drew are replaced
  } else {
    if (o.texturing && !s.textures.empty()) pass_texture(s, o);
    if (o.lighting && o.texturing) shadow_pass(s);
    if (o.multisampling) multisample(s);
    // The passes' features, t0's new source, shadows, samples.
    if (!s.passes.empty() || s.framebuffer.samples > 1) g.drawn = features(s);
  }
  // An explicit unlit shading block changes nothing (no feature): every ShadingModel value occurs.
  if (c.rates.every_enum)
    for (Draw& d : s.draws)
      if (!d.shading && one_in(4)) d.shading = Shading{};
  c.row = nullptr;
  return g;
}

constexpr std::array<std::pair<Distribution, std::string_view>, 17> kNames{{
    {Distribution::uniform, "uniform"},
    {Distribution::subpixel_grid, "subpixel_grid"},
    {Distribution::pixel_centres, "pixel_centres"},
    {Distribution::snap_boundary, "snap_boundary"},
    {Distribution::slivers, "slivers"},
    {Distribution::huge, "huge"},
    {Distribution::tiny, "tiny"},
    {Distribution::mesh, "mesh"},
    {Distribution::near_crossing, "near_crossing"},
    {Distribution::object_mesh, "object_mesh"},
    {Distribution::states, "states"},
    {Distribution::shading, "shading"},
    {Distribution::texturing, "texturing"},
    {Distribution::pairs, "pairs"},
    {Distribution::classic, "classic"},
    {Distribution::mixture, "mixture"},
    {Distribution::shared_edges, "shared_edges"},
}};

}  // namespace

const std::vector<Distribution>& mixture_distributions() {
  static const std::vector<Distribution> v = [] {
    std::vector<Distribution> r;
    for (const auto& [d, n] : kNames)
      if (d != Distribution::classic && d != Distribution::mixture && d != Distribution::shared_edges) r.push_back(d);
    return r;
  }();
  return v;
}

const std::vector<Distribution>& distributions_with_open_findings() {
  // goldens/regressions/fuzz-findings/open/ (docs/properties.md, "Known open findings"): none open at present.
  static const std::vector<Distribution> v{};
  return v;
}

const std::vector<Distribution>& sound_mixture_distributions() {
  static const std::vector<Distribution> v = [] {
    std::vector<Distribution> r;
    for (Distribution d : mixture_distributions())
      if (std::find(distributions_with_open_findings().begin(), distributions_with_open_findings().end(), d) ==
          distributions_with_open_findings().end())
        r.push_back(d);
    return r;
  }();
  return v;
}

const std::vector<Distribution>& all_distributions() {
  static const std::vector<Distribution> v = [] {
    std::vector<Distribution> r;
    for (const auto& [d, n] : kNames) r.push_back(d);
    return r;
  }();
  return v;
}

std::string_view distribution_name(Distribution d) {
  for (const auto& [x, n] : kNames)
    if (x == d) return n;
  return "unknown";
}

std::optional<Distribution> distribution_by_name(std::string_view name) {
  for (const auto& [x, n] : kNames)
    if (n == name) return x;
  return std::nullopt;
}

rc::Gen<GeneratedScene> gen_generated(Distribution d, SceneGenOptions o) {
  if (d == Distribution::classic)  // the classic generator's own stream: its seeds stay as they were
    return rc::gen::map(gen_scene(o), [](Scene s) {
      GeneratedScene g;
      g.drawn = features(s);
      g.scene = std::move(s);
      g.distribution = Distribution::classic;
      return g;
    });
  if (d == Distribution::mixture) return gen_mixture(mixture_distributions(), o);
  return rc::gen::exec(
      [d, o] { return generate(d == Distribution::object_mesh && !o.object_space ? Distribution::mesh : d, o); });
}

rc::Gen<GeneratedScene> gen_mixture(std::vector<Distribution> from, SceneGenOptions o) {
  std::erase_if(from, [](Distribution d) { return d == Distribution::classic || d == Distribution::mixture; });
  if (from.empty()) from = mixture_distributions();
  return rc::gen::exec([from, o] {
    Distribution pick = from[std::size_t(in(0, int(from.size())))];
    if (pick == Distribution::object_mesh && !o.object_space) pick = Distribution::mesh;
    return generate(pick, o);
  });
}

rc::Gen<Scene> gen_scene(Distribution d, SceneGenOptions o) {
  return rc::gen::map(gen_generated(d, o), [](GeneratedScene g) { return std::move(g.scene); });
}

GeneratedScene sample_generated(std::uint64_t seed, Distribution d, SceneGenOptions o, int size) {
  return gen_generated(d, o)(rc::Random(seed), size).value();
}

Scene sample_scene(std::uint64_t seed, Distribution d, SceneGenOptions o, int size) {
  return sample_generated(seed, d, o, size).scene;
}

}  // namespace rasterproof::fuzz
