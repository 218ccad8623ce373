#include "pipeline/render.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>
#include <string>

#include "pipeline/assemble.hpp"
#include "pipeline/bands.hpp"
#include "pipeline/clip.hpp"
#include "pipeline/displacement.hpp"
#include "pipeline/fragment_ops.hpp"
#include "pipeline/interpolate.hpp"
#include "pipeline/setup.hpp"
#include "pipeline/shader.hpp"
#include "pipeline/span_kernel.hpp"
#include "pipeline/vertex.hpp"
#include "scene/multisample.hpp"
#include "scene/passes.hpp"

namespace rasterproof::pipeline {

namespace {

using scene::CompareOp;
using scene::StencilOp;

// ---- resolving a draw: state + options + faults -> the plain data the stages run on ----

struct ResolvedDraw {
  int bits = kDefaultSubpixelBits;
  FillRule fill_rule = FillRule::top_left;
  ViewportTransform viewport;
  ClipState clip;
  PixelRect rect;        // triangles and lines: framebuffer ∩ scissor ∩ viewport
  PixelRect point_rect;  // points: framebuffer ∩ scissor
  scene::CullMode cull = scene::CullMode::none;
  scene::FrontFace front_face = scene::FrontFace::ccw;
  scene::ProvokingVertex provoking = scene::ProvokingVertex::first;
  scene::PolygonMode polygon_mode = scene::PolygonMode::fill;
  bool depth_bias = false;
  double bias_sign = 1;
  scene::DepthBias bias;
  int line_width = 1;
  double point_size = 1;
  bool drop_lines_points = false;  // fault lines-points-dropped
  InterpolationState interp;
  InterpolateFn interpolate = nullptr;
  FragmentState frag;
  FragmentProgram program;
  SpanKernel span_kernel = nullptr;  // triangles' covered runs in one pass (span_kernel.hpp), or batches
  DrawShader shader;                 // lighting and texturing; inactive for unlit, untextured draws
};

// The fragment colour comes from the draw's shader (run before the fragment program).
void shade_by_draw_shader(FragmentBatch&) {}

std::int32_t clamp_pixel(double v) {
  if (!(v > -1e9)) return -1000000000;
  if (!(v < 1e9)) return 1000000000;
  return std::int32_t(v);
}

PixelRect viewport_rect(const scene::Viewport& vp) {
  // Pixels whose centre lies in [x, x + width) x [min(y, y+h), max(y, y+h)).
  const double x0 = vp.x, x1 = double(vp.x) + double(vp.width);
  const double y0 = std::min(double(vp.y), double(vp.y) + double(vp.height));
  const double y1 = std::max(double(vp.y), double(vp.y) + double(vp.height));
  return {clamp_pixel(std::ceil(x0 - 0.5)), clamp_pixel(std::ceil(y0 - 0.5)), clamp_pixel(std::ceil(x1 - 0.5)),
          clamp_pixel(std::ceil(y1 - 0.5))};
}

StencilOp wrap_as_clamp(StencilOp op) {
  if (op == StencilOp::increment_and_wrap) return StencilOp::increment_and_clamp;
  if (op == StencilOp::decrement_and_wrap) return StencilOp::decrement_and_clamp;
  return op;
}

ResolvedDraw resolve_draw(const scene::Scene& s, const scene::Draw& d, const RenderOptions& opt,
                          image::Framebuffer& fb) {
  const FaultSet& F = opt.faults;
  const scene::State& st = d.state;
  ResolvedDraw r;
  r.bits = F.has(Fault::subpixel_4) ? 4 : opt.subpixel_bits;
  if (r.bits < 1 || r.bits > kMaxSubpixelBits)
    throw std::invalid_argument("subpixel bits must be 1.." + std::to_string(kMaxSubpixelBits) + ", got " +
                                std::to_string(r.bits));
  r.fill_rule = F.has(Fault::fill_bottom_right) ? FillRule::bottom_right
                : F.has(Fault::ties_both)       ? FillRule::inclusive
                                                : opt.fill_rule;
  const SnapRule snap = F.has(Fault::snap_truncate) ? SnapRule::truncate : opt.snap;
  const scene::Viewport vp = scene::effective_viewport(s);
  r.viewport = make_viewport_transform(vp, r.bits, snap);

  scene::Interpolation mode = st.interpolation;
  if (F.has(Fault::no_perspective) && mode == scene::Interpolation::perspective)
    mode = scene::Interpolation::noperspective;
  r.provoking = F.has(Fault::provoking_last) ? scene::ProvokingVertex::last : st.provoking_vertex;

  const bool has_depth = fb.depth_format != scene::DepthFormat::none;
  const bool depth_clamp = st.depth && st.depth->clamp;
  r.clip.clip_near = !depth_clamp && !F.has(Fault::no_near_clip);
  r.clip.clip_far = !depth_clamp;
  r.clip.guard_x = guard_band(vp.width, r.bits);
  r.clip.guard_y = guard_band(vp.height, r.bits);
  r.clip.noperspective = mode == scene::Interpolation::noperspective;
  r.shader = make_draw_shader(s, d, F, mode, r.bits, opt.kernels);
  r.clip.varying_count = r.shader.varying_count;

  const PixelRect fb_rect{0, 0, std::int32_t(fb.width), std::int32_t(fb.height)};
  const scene::Scissor sc = scene::effective_scissor(s);
  const PixelRect sc_rect{clamp_pixel(sc.x), clamp_pixel(sc.y), clamp_pixel(double(sc.x) + double(sc.width)),
                          clamp_pixel(double(sc.y) + double(sc.height))};
  r.point_rect = intersect(fb_rect, sc_rect);
  r.rect = intersect(r.point_rect, viewport_rect(vp));

  r.cull = st.cull;
  if (F.has(Fault::cull_flipped)) {
    if (r.cull == scene::CullMode::front)
      r.cull = scene::CullMode::back;
    else if (r.cull == scene::CullMode::back)
      r.cull = scene::CullMode::front;
  }
  r.front_face = st.front_face;
  r.polygon_mode = st.polygon_mode;
  r.depth_bias = has_depth && st.depth && st.depth->bias.has_value();
  if (r.depth_bias) r.bias = *st.depth->bias;
  r.bias_sign = F.has(Fault::depth_bias_sign) ? -1 : 1;
  r.drop_lines_points = F.has(Fault::lines_points_dropped);
  {
    const float lw = std::isfinite(st.line_width) ? std::round(st.line_width) : 1.0f;
    r.line_width = int(std::clamp(lw, 1.0f, float(kMaxLineWidth)));
    const float ps = std::isfinite(st.point_size) && st.point_size > 0 ? st.point_size : 1.0f;
    r.point_size = std::min(ps, kMaxPointSize);
  }

  r.interp.varying_count = r.clip.varying_count;
  r.interp.depth_clamp = depth_clamp;
  r.interp.clamp_lo = std::min(vp.min_depth, vp.max_depth);
  r.interp.clamp_hi = std::max(vp.min_depth, vp.max_depth);
  r.interpolate = select_interpolator(mode, depth_clamp, opt.binary32_attributes);

  FragmentState& f = r.frag;
  f.target.width = fb.width;
  f.target.color8 = fb.color8.empty() ? nullptr : fb.color8.data();
  f.target.color32f = fb.color32f.empty() ? nullptr : fb.color32f.data();
  f.target.depth = fb.depth.empty() ? nullptr : fb.depth.data();
  f.target.stencil = fb.stencil.empty() ? nullptr : fb.stencil.data();
  f.color_format = fb.color_format;
  f.depth_format = fb.depth_format;
  if (st.alpha_test) {
    f.alpha_test = true;
    f.alpha_compare = st.alpha_test->compare;
    if (F.has(Fault::alpha_test_strict)) {
      if (f.alpha_compare == CompareOp::greater_or_equal) f.alpha_compare = CompareOp::greater;
      if (f.alpha_compare == CompareOp::less_or_equal) f.alpha_compare = CompareOp::less;
    }
    f.alpha_reference = std::clamp(st.alpha_test->reference, 0.0f, 1.0f);
  }
  if (has_depth && st.depth && st.depth->test) {
    f.depth_test = true;
    f.depth_write = st.depth->write;
    f.depth_compare = st.depth->compare;
    if (F.has(Fault::depth_lequal_as_less) && f.depth_compare == CompareOp::less_or_equal)
      f.depth_compare = CompareOp::less;
  }
  f.depth_round = (F.has(Fault::d24_truncate) && fb.depth_format == scene::DepthFormat::d24) ? 0.0 : 0.5;
  if (fb.has_stencil && st.stencil) {
    f.stencil_test = true;
    f.stencil_front = st.stencil->front;
    f.stencil_back = st.stencil->back;
    if (F.has(Fault::stencil_wrap_as_clamp)) {
      for (scene::StencilFace* face : {&f.stencil_front, &f.stencil_back}) {
        face->fail = wrap_as_clamp(face->fail);
        face->pass = wrap_as_clamp(face->pass);
        face->depth_fail = wrap_as_clamp(face->depth_fail);
      }
    }
  }
  if (st.blend) {
    f.blend = true;
    f.blend_state = *st.blend;
    if (F.has(Fault::blend_factors_swapped)) {
      std::swap(f.blend_state.color.src, f.blend_state.color.dst);
      std::swap(f.blend_state.alpha.src, f.blend_state.alpha.dst);
    }
  }
  f.write_mask = st.write_mask;
  f.color_round = F.has(Fault::unorm_truncate) || opt.truncate_unorm ? 0.0 : 0.5;
  r.program = select_fragment_program(f);
  if (r.shader.active) r.program.shade = shade_by_draw_shader;
  r.span_kernel = select_span_kernel(mode, r.interp, f, r.shader.active, opt.binary32_attributes, opt.kernels);
  return r;
}

// ---- the per-draw driver: primitives -> fragments -> batches ----

class DrawRenderer {
 public:
  // Writes only the pixels inside `band`.
  DrawRenderer(const ResolvedDraw& r, const VertexOutput& vo, const PixelRect& band)
      : r_(r), vo_(vo), rect_(intersect(r.rect, band)), point_rect_(intersect(r.point_rect, band)) {}

  void triangle(const Primitive& p) {
    const ClipVertex& a = vo_.vertices[p.v[0]];
    const ClipVertex& b = vo_.vertices[p.v[1]];
    const ClipVertex& c = vo_.vertices[p.v[2]];
    ClippedVertex poly[kMaxPolygonVertices];
    const int n = clip_triangle(a, b, c, r_.clip, poly);
    if (n < 3) return;
    ScreenVertex sv[kMaxPolygonVertices];
    for (int i = 0; i < n; ++i)
      if (!to_screen(poly[i], r_.viewport, sv[i])) return;
    const __int128 area = twice_area(sv, n);
    if (area == 0) return;
    const bool positive = area > 0;
    const bool front = is_front_facing(positive, r_.front_face);
    if (is_culled(front, r_.cull)) return;
    set_flat(vo_.vertices[p.provoking]);
    attr_.front = front;
    attr_.depth_offset = 0;
    if (r_.depth_bias) attr_.depth_offset = polygon_bias(sv, n, positive);
    if (r_.shader.lit == LitModel::flat || r_.shader.reflection_face_normal) {
      const Vec3d fn = face_normal(r_.shader, a, b, c);
      for (int k = 0; k < 3; ++k) attr_.face_normal[k] = fn[k];
    }

    if (r_.polygon_mode == scene::PolygonMode::line) {
      for (int i = 0; i < n; ++i) segment(poly[i], sv[i], poly[(i + 1) % n], sv[(i + 1) % n]);
      return;
    }
    if (r_.polygon_mode == scene::PolygonMode::point) {
      for (int i = 0; i < n; ++i) point(poly[i], sv[i]);
      return;
    }
    for (int k = 1; k + 1 < n; ++k) {
      TriangleSetup t;
      if (!orient_triangle(sv[0], sv[k], sv[k + 1], positive, t)) continue;
      const int corner[3] = {0, k, k + 1};
      for (int j = 0; j < 3; ++j) {
        const int src = corner[t.source[j]];
        attr_.z[j] = t.v[j].z;
        attr_.inv_w[j] = t.v[j].inv_w;
        std::copy_n(poly[src].varyings.data(), r_.interp.varying_count, attr_.var[j]);
      }
      if (r_.shader.textured) set_gradients(t);
      const double inv_d = 1.0 / double(t.D);
      if (r_.span_kernel) {
        rasterize_triangle(
            t, r_.bits, r_.fill_rule, rect_,
            [&](std::int32_t y, std::int32_t xb, std::int32_t xe, const std::int64_t* e, const std::int64_t* step) {
              r_.span_kernel(r_.frag, r_.interp, attr_, SpanRun{y, xb, xe, e, step, inv_d});
            });
        continue;
      }
      rasterize_triangle(t, r_.bits, r_.fill_rule, rect_,
                         [&](std::int32_t y, std::int32_t xb, std::int32_t xe, const std::int64_t* e,
                             const std::int64_t* step) { span(y, xb, xe, e, step, inv_d); });
      flush();
    }
  }

  void line(const Primitive& p) {
    ClippedVertex a, b;
    if (!clip_line(vo_.vertices[p.v[0]], vo_.vertices[p.v[1]], r_.clip, a, b)) return;
    ScreenVertex sa, sb;
    if (!to_screen(a, r_.viewport, sa) || !to_screen(b, r_.viewport, sb)) return;
    set_flat(vo_.vertices[p.provoking]);
    attr_.front = true;
    attr_.depth_offset = 0;
    segment(a, sa, b, sb);
  }

  void point(const Primitive& p) {
    const ClipVertex& v = vo_.vertices[p.v[0]];
    if (!point_inside(v, r_.clip)) return;
    const ClippedVertex cv = to_clipped(v);
    ScreenVertex sv;
    if (!to_screen(cv, r_.viewport, sv)) return;
    set_flat(v);
    attr_.front = true;
    attr_.depth_offset = 0;
    point(cv, sv);
  }

 private:
  // The covered run [xb, xe) of row y: weights b_k = E_k / D from the edge functions at xb,
  // in batches of at most kCapacity fragments.
  void span(std::int32_t y, std::int32_t xb, std::int32_t xe, const std::int64_t* e, const std::int64_t* step,
            double inv_d) {
    std::int64_t ek[3] = {e[0], e[1], e[2]};
    for (std::int32_t x = xb; x < xe;) {
      if (batch_.count == FragmentBatch::kCapacity) flush();
      const int first = batch_.count;
      const int n = int(std::min<std::int64_t>(FragmentBatch::kCapacity - first, std::int64_t(xe) - x));
      for (int j = 0; j < n; ++j) batch_.x[first + j] = x + j, batch_.y[first + j] = y;
      for (int k = 0; k < 3; ++k) {
        run_weights(ek[k], step[k], n, inv_d, batch_.b[k] + first);
        ek[k] += std::int64_t(n) * step[k];
      }
      batch_.count = first + n;
      x += n;
    }
  }

  // b[j] = double(E + j step) / D for j < n (n <= kCapacity). Where every E of the run is below
  // 2^53 in magnitude (any triangle less than about 2^17 pixels across at 8 subpixel bits), E is
  // stepped in double: integers below 2^53 are exact, so each double is the one converted from
  // int64; else E is stepped in int64.
  static void run_weights(std::int64_t e, std::int64_t step, int n, double inv_d, double* b) {
    constexpr std::int64_t kExact = std::int64_t(1) << 53;
    bool exact = std::abs(step) <= kExact / FragmentBatch::kCapacity && std::abs(e) < kExact;
    if (exact) exact = std::abs(e + std::int64_t(n - 1) * step) < kExact;  // E is linear along the run
    if (exact) {
      const double e0 = double(e), s = double(step);
      for (int j = 0; j < n; ++j) b[j] = (e0 + double(j) * s) * inv_d;
      return;
    }
    for (int j = 0; j < n; ++j, e += step) b[j] = double(e) * inv_d;
  }

  void set_flat(const ClipVertex& v) { std::copy_n(v.varyings.data(), r_.interp.varying_count, attr_.flat); }

  // b_k = E_k / D with E_k(X, Y) = (x_(k+2) - x_(k+1)) (Y - y_(k+1)) - (y_(k+2) - y_(k+1))
  // (X - x_(k+1)) in snapped units (raster.hpp): per pixel step, dE_k/dx = -(y_(k+2) - y_(k+1))
  // 2^bits and dE_k/dy = (x_(k+2) - x_(k+1)) 2^bits.
  void set_gradients(const TriangleSetup& t) {
    const double scale = std::ldexp(1.0, r_.bits) / double(t.D);
    for (int k = 0; k < 3; ++k) {
      const ScreenVertex& p1 = t.v[(k + 1) % 3];
      const ScreenVertex& p2 = t.v[(k + 2) % 3];
      attr_.db_dx[k] = -double(p2.y - p1.y) * scale;
      attr_.db_dy[k] = double(p2.x - p1.x) * scale;
    }
  }

  void clear_gradients() {
    for (int k = 0; k < 3; ++k) attr_.db_dx[k] = attr_.db_dy[k] = 0;
  }

  double polygon_bias(const ScreenVertex* sv, int n, bool positive) const {
    double max_z = 0;
    for (int i = 0; i < n; ++i) max_z = std::max(max_z, std::abs(sv[i].z));
    double slope = 0;
    for (int k = 1; k + 1 < n; ++k) {  // the polygon's plane, from its first proper fan triangle
      TriangleSetup t;
      if (orient_triangle(sv[0], sv[k], sv[k + 1], positive, t)) {
        slope = depth_bias_slope(t, r_.bits);
        break;
      }
    }
    const double rmin = minimum_resolvable_difference(r_.frag.depth_format, max_z);
    return r_.bias_sign * depth_bias(r_.bias, slope, rmin);
  }

  void segment(const ClippedVertex& a, const ScreenVertex& sa, const ClippedVertex& b, const ScreenVertex& sb) {
    if (r_.drop_lines_points) return;
    clear_gradients();
    const ClippedVertex* ends[3] = {&a, &b, &b};
    const ScreenVertex* sends[3] = {&sa, &sb, &sb};
    for (int j = 0; j < 3; ++j) {
      attr_.z[j] = sends[j]->z;
      attr_.inv_w[j] = sends[j]->inv_w;
      std::copy_n(ends[j]->varyings.data(), r_.interp.varying_count, attr_.var[j]);
    }
    rasterize_line(sa, sb, r_.line_width, r_.bits, rect_, [&](std::int32_t x, std::int32_t y, double t) {
      if (batch_.count == FragmentBatch::kCapacity) flush();
      const int i = batch_.count++;
      batch_.x[i] = x;
      batch_.y[i] = y;
      batch_.b[0][i] = 1 - t;
      batch_.b[1][i] = t;
      batch_.b[2][i] = 0;
    });
    flush();
  }

  void point(const ClippedVertex& v, const ScreenVertex& sv) {
    if (r_.drop_lines_points) return;
    clear_gradients();
    for (int j = 0; j < 3; ++j) {
      attr_.z[j] = sv.z;
      attr_.inv_w[j] = sv.inv_w;
      std::copy_n(v.varyings.data(), r_.interp.varying_count, attr_.var[j]);
    }
    rasterize_point(sv, r_.point_size, r_.bits, point_rect_, [&](std::int32_t x, std::int32_t y) {
      if (batch_.count == FragmentBatch::kCapacity) flush();
      const int i = batch_.count++;
      batch_.x[i] = x;
      batch_.y[i] = y;
      batch_.b[0][i] = 1;
      batch_.b[1][i] = 0;
      batch_.b[2][i] = 0;
    });
    flush();
  }

  void flush() {
    if (batch_.count == 0) return;
    r_.interpolate(r_.interp, attr_, batch_);
    if (r_.shader.active) r_.shader.fragment(r_.shader, attr_, batch_);
    r_.program.run(r_.frag, attr_, batch_);
    batch_.count = 0;
  }

  const ResolvedDraw& r_;
  const VertexOutput& vo_;
  const PixelRect rect_, point_rect_;
  PrimitiveAttributes attr_;
  FragmentBatch batch_;
};

// A draw up to rasterization: resolved, its vertices transformed and shaded, its primitives
// assembled; shared read-only by the bands.
struct PreparedDraw {
  ResolvedDraw r;
  VertexOutput vo;
  std::vector<Primitive> prims;
};

PreparedDraw prepare_draw(const scene::Scene& s, const scene::Draw& given, const RenderOptions& opt,
                          image::Framebuffer& fb) {
  // The vertex stage's first step: a displacement map moves the positions (displacement.hpp).
  const std::optional<scene::Draw> moved =
      given.displacement ? std::optional<scene::Draw>(displaced_draw(s, given, opt.faults)) : std::nullopt;
  const scene::Draw& d = moved ? *moved : given;
  PreparedDraw p{resolve_draw(s, d, opt, fb), run_vertex_stage(s, d), {}};
  shade_vertices(p.r.shader, d, p.vo);
  p.prims = assemble(d.topology, p.vo.vertices.size(), d.indices, p.r.provoking);
  return p;
}

void draw_in_band(const PreparedDraw& p, const PixelRect& band) {
  DrawRenderer dr(p.r, p.vo, band);
  for (const Primitive& prim : p.prims) {
    if (prim.count == 3)
      dr.triangle(prim);
    else if (prim.count == 2)
      dr.line(prim);
    else
      dr.point(prim);
  }
}

// Every draw prepared once, then each band, on its own thread, clears its rows and runs every
// draw over them in scene order.
void render_banded(const scene::Scene& s, const RenderOptions& opt, image::Framebuffer& fb, int bands) {
  std::vector<PreparedDraw> draws;
  draws.reserve(s.draws.size());
  for (const scene::Draw& d : s.draws) draws.push_back(prepare_draw(s, d, opt, fb));
  for_each_band(bands, [&](int i) {
    const PixelRect band = band_rect(i, bands, fb.width, fb.height);
    fb.clear_rows(s.framebuffer, std::uint32_t(band.y0), std::uint32_t(band.y1));
    for (const PreparedDraw& p : draws) draw_in_band(p, band);
  });
}

// A multi-pass scene (scene/passes.hpp) as the scene of its own draws: each pass rendered as a
// scene of its own, in order, its colour substituted for the textures that name it. Fault
// pass-output-stale: a pass's textures read its framebuffer as cleared (as if sampled before the
// pass rendered).
scene::Scene resolve_passes(const scene::Scene& s, const RenderOptions& opt) {
  scene::Scene out = s;
  for (std::size_t i = 0; i < s.passes.size(); ++i) {
    const scene::Scene st = scene::stage(out, i);
    const image::Framebuffer fb =
        opt.faults.has(Fault::pass_output_stale) ? image::Framebuffer::cleared(st.framebuffer) : render(st, opt);
    scene::resolve_pass(out, s.passes[i].name, fb);
  }
  return scene::stage(out, s.passes.size());
}

// A multisampled scene (scene/multisample.hpp): each sample rendered as the single-sample scene
// whose pixel centres are its locations (the fault sample-locations-shifted moves every location
// by 1/8 pixel right and down, wrapped into the pixel), then resolved: colour the mean of the
// samples (rgba8: of the codes, rounded half up; rgba32f: the float of the mean),
// depth and stencil sample 0's (VK_RESOLVE_MODE_SAMPLE_ZERO_BIT).
void render_multisampled(const scene::Scene& s, const RenderOptions& opt, image::Framebuffer& fb) {
  const auto where = scene::standard_sample_locations(s.framebuffer.samples);
  if (where.empty())
    throw Unsupported("multisampling: the reference pipeline renders 1, 2, 4 or 8 samples (scene has samples = " +
                      std::to_string(s.framebuffer.samples) + ")");
  std::vector<double> sum;
  for (std::size_t k = 0; k < where.size(); ++k) {
    std::array<float, 2> at = where[k];
    if (opt.faults.has(Fault::sample_locations_shifted))
      for (float& c : at) c = c + 0.125f >= 1 ? c + 0.125f - 1 : c + 0.125f;
    const image::Framebuffer one = render(scene::sample_stage(s, at), opt);
    if (k == 0) fb = one, sum.assign(one.pixels() * 4, 0.0);
    for (std::size_t i = 0; i < sum.size(); ++i)
      sum[i] += one.color_format == scene::ColorFormat::rgba8 ? double(one.color8[i]) : double(one.color32f[i]);
  }
  // rgba8: the mean of the codes (exact: n is a power of two), rounded half up as a fragment
  // write's k = floor(255 v + 1/2) would round the mean of the values k_i / 255.
  const double n = double(where.size());
  for (std::size_t i = 0; i < sum.size(); ++i) {
    if (fb.color_format == scene::ColorFormat::rgba8)
      fb.color8[i] = std::uint8_t(std::floor(sum[i] / n + 0.5));
    else
      fb.color32f[i] = float(sum[i] / n);
  }
}

}  // namespace

void render_draw(const scene::Scene& s, const scene::Draw& d, const RenderOptions& opt, image::Framebuffer& fb) {
  draw_in_band(prepare_draw(s, d, opt, fb), PixelRect{0, 0, std::int32_t(fb.width), std::int32_t(fb.height)});
}

void render_into(const scene::Scene& s, const RenderOptions& opt, image::Framebuffer& fb) {
  if (!s.passes.empty()) return render_into(resolve_passes(s, opt), opt, fb);
  if (s.framebuffer.samples != 1) return render_multisampled(s, opt, fb);
  if (opt.threads < 0) throw std::invalid_argument("threads must be >= 0, got " + std::to_string(opt.threads));
  fb.reshape(s.framebuffer);
  const int bands = band_count(opt.threads, fb.width, fb.height);
  if (bands > 1) return render_banded(s, opt, fb, bands);
  fb.clear_rows(s.framebuffer, 0, fb.height);
  for (const scene::Draw& d : s.draws) render_draw(s, d, opt, fb);
}

image::Framebuffer render(const scene::Scene& s, const RenderOptions& opt) {
  image::Framebuffer fb;
  render_into(s, opt, fb);
  return fb;
}

}  // namespace rasterproof::pipeline
