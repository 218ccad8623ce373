#include "fuzz/known_failures.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "oracles/envelope.hpp"
#include "pipeline/assemble.hpp"
#include "pipeline/clip.hpp"
#include "pipeline/vertex.hpp"
#include "scene/multisample.hpp"

namespace rasterproof::fuzz {

namespace {

// Known failures of a target, each proven by a minimal scene and the spec text it breaks
// (docs/known-failures.md). A case whose every violation matches one is tagged, not failed.
// `targets`: the target-name prefixes the defect is shown on (its minimal scene fails there): a
// lavapipe defect in code Mesa's Gallium drivers share (the draw module's clipper and unfilled
// stage, llvmpipe's rasterizer) also applies to the OpenGL targets that run that code; zink runs
// on lavapipe, so it shows lavapipe's.
struct KnownFailure {
  const char* id;
  const char* targets[4];
  bool (*matches)(const scene::Scene&, const image::Framebuffer&, const oracles::Verdict&,
                  const oracles::PrecisionProfile&);
};

// softpipe-unorm-depth-step-truncated: the steps of softpipe's run of 16 pixels, in LSB of the
// depth format (each step's truncation loses less than 1).
constexpr double kSoftpipeDepthRunSteps = 15;

// True when there is a violation and each one names a draw of the scene for which
// fits(violation, draw) holds.
template <class Fits>
bool every_violation(const scene::Scene& s, const oracles::Verdict& v, Fits&& fits) {
  if (v.violations.empty()) return false;
  for (const oracles::Violation& x : v.violations)
    if (x.draw < 0 || std::size_t(x.draw) >= s.draws.size() || !fits(x, s.draws[std::size_t(x.draw)])) return false;
  return true;
}

// The pixels the judge finds violating in the target's own scene and profile, once a
// known_failure() call (the matchers of one case share it: the call resets the memo).
struct OriginalViolations {
  const scene::Scene* scene = nullptr;
  const image::Framebuffer* fb = nullptr;
  std::vector<std::pair<std::int32_t, std::int32_t>> pixels;
};
thread_local OriginalViolations g_original;

const std::vector<std::pair<std::int32_t, std::int32_t>>& original_violations(const scene::Scene& s,
                                                                              const image::Framebuffer& fb,
                                                                              const oracles::PrecisionProfile& p) {
  if (g_original.scene != &s || g_original.fb != &fb) {
    g_original.scene = &s, g_original.fb = &fb, g_original.pixels.clear();
    for (const oracles::Violation& x : oracles::judge(s, fb, nullptr, p).violations)
      g_original.pixels.emplace_back(x.x, x.y);
  }
  return g_original.pixels;
}

// True when v (violations of scene s judged under p) has violations and judging `emulated` —
// s with a defect's substitution (a state a defect uses instead, a draw it drops), or s itself —
// under q (p, or a copy that emulates the defect: PrecisionProfile's defect_* fields, a wider
// budget) leaves none at v's pixels and none where the original judge found none: the defect
// explains each of them, with every consequence it has (depth tests, later draws), and
// contradicts no pixel.
bool clean_at(const scene::Scene& emulated, const scene::Scene& s, const image::Framebuffer& fb,
              const oracles::Verdict& v, const oracles::PrecisionProfile& p, const oracles::PrecisionProfile& q) {
  if (v.violations.empty()) return false;
  const auto& before = original_violations(s, fb, p);
  for (const oracles::Violation& y : oracles::judge(emulated, fb, nullptr, q).violations) {
    for (const oracles::Violation& x : v.violations)
      if (x.x == y.x && x.y == y.y) return false;
    if (std::find(before.begin(), before.end(), std::pair{y.x, y.y}) == before.end()) return false;
  }
  return true;
}

// clean_at for a profile emulation on the scene itself.
bool clean_under(const scene::Scene& s, const image::Framebuffer& fb, const oracles::Verdict& v,
                 const oracles::PrecisionProfile& p, const oracles::PrecisionProfile& q) {
  return clean_at(s, s, fb, v, p, q);
}

// The window position of a clip position with w > 0 (the viewport transform).
std::array<double, 2> window_xy(const scene::Viewport& vp, double x, double y, double w) {
  return {vp.width / 2 * (x / w) + vp.x + vp.width / 2, vp.height / 2 * (y / w) + vp.y + vp.height / 2};
}

// A draw rasterized as points: a point list, or triangles in polygon mode point.
bool draws_points(const scene::Draw& d) {
  return d.topology == scene::Topology::point_list ||
         (scene::is_triangle(d.topology) && d.state.polygon_mode == scene::PolygonMode::point);
}

// A draw rasterized as lines: a line topology, or triangles in polygon mode line.
bool draws_lines(const scene::Draw& d) {
  return scene::is_triangle(d.topology) ? d.state.polygon_mode == scene::PolygonMode::line
                                        : d.topology != scene::Topology::point_list;
}

// A violation of a fragment's colour: its shading, texel or blend bound.
bool colour_reason(oracles::Reason r) {
  return r == oracles::Reason::shading_out_of_bounds || r == oracles::Reason::texel_out_of_bounds ||
         r == oracles::Reason::blend_out_of_bounds;
}

// A violation of a fragment's presence: coverage unexpected or missing.
bool coverage_reason(oracles::Reason r) {
  return r == oracles::Reason::unexpected_coverage || r == oracles::Reason::missing_coverage;
}

// A UNORM depth buffer (D16, D24): its codes are integers, converted from the fragment's depth.
bool unorm_depth(const scene::Scene& s) {
  return s.framebuffer.depth == scene::DepthFormat::d16 || s.framebuffer.depth == scene::DepthFormat::d24;
}

// p with softpipe's two depth defects emulated: depth clamping left out
// (softpipe-depth-clamp-ignored) and a depth outside [0, 1] compared as a code beyond the
// format's range (softpipe-depth-unorm-unclamped).
oracles::PrecisionProfile softpipe_depth_emulation(const oracles::PrecisionProfile& p) {
  oracles::PrecisionProfile q = p;
  q.defect_depth_clamp_skipped = q.defect_depth_unorm_unclamped = true;
  q.depth_clamps_out_of_range = false;
  return q;
}

// The window positions of draw d's vertices with w > 0, in the draw's order.
std::vector<std::array<double, 2>> window_vertices(const scene::Scene& s, const scene::Draw& d) {
  const scene::Viewport vp = scene::effective_viewport(s);
  std::vector<std::array<double, 2>> ws;
  for (const auto& cv : pipeline::run_vertex_stage(s, d).vertices)
    if (cv.position[3] > 0) ws.push_back(window_xy(vp, cv.position[0], cv.position[1], cv.position[3]));
  return ws;
}

// True when (px, py) lies within `reach` px of a segment between two of draw d's window vertices
// (w > 0) that keep(a, b) accepts.
template <class Keep>
bool near_a_segment(const scene::Scene& s, const scene::Draw& d, double px, double py, double reach, Keep&& keep) {
  const auto ws = window_vertices(s, d);
  for (std::size_t a = 0; a < ws.size(); ++a)
    for (std::size_t b = a + 1; b < ws.size(); ++b) {
      if (!keep(ws[a], ws[b])) continue;
      const double dx = ws[b][0] - ws[a][0], dy = ws[b][1] - ws[a][1], l2 = dx * dx + dy * dy;
      if (!(l2 > 0)) continue;
      const double t = std::clamp(((px - ws[a][0]) * dx + (py - ws[a][1]) * dy) / l2, 0.0, 1.0);
      if (std::hypot(px - (ws[a][0] + t * dx), py - (ws[a][1] + t * dy)) <= reach) return true;
    }
  return false;
}

// The sampler a textured draw names, or null.
const scene::Sampler* sampler_of(const scene::Scene& s, const scene::Draw& d) {
  if (!d.texture) return nullptr;
  const auto it = s.samplers.find(d.texture->sampler);
  return it == s.samplers.end() ? nullptr : &it->second;
}

bool noperspective_crossing_w0(const scene::Scene& s) {
  for (const scene::Draw& d : s.draws) {
    if (d.state.interpolation != scene::Interpolation::noperspective) continue;
    for (const auto& p : d.vertices.position)
      if (!(p[3] > 0)) return true;
  }
  return false;
}

// lavapipe: a noperspective draw with a primitive crossing w = 0 gives fragments a NaN colour
// (goldens/known-failures/lavapipe/lavapipe-noperspective-w0-nan.json).
bool lavapipe_noperspective_w0_nan(const scene::Scene& s, const image::Framebuffer& fb, const oracles::Verdict& v,
                                   const oracles::PrecisionProfile&) {
  if (!noperspective_crossing_w0(s) || fb.color_format != scene::ColorFormat::rgba32f) return false;
  for (const oracles::Violation& x : v.violations) {
    const scene::Vec4 c = fb.color(std::uint32_t(x.x), std::uint32_t(x.y));
    if (!(std::isnan(c[0]) || std::isnan(c[1]) || std::isnan(c[2]) || std::isnan(c[3]))) return false;
  }
  return true;
}

// lavapipe: the same interpolation gives a textured noperspective draw crossing w = 0 texture
// coordinates outside every convex combination of its vertices' (finite, so a wrong texel)
// (goldens/known-failures/lavapipe/lavapipe-noperspective-w0-texcoord.json): every violation lies in such a
// draw.
bool lavapipe_noperspective_w0_texcoord(const scene::Scene& s, const image::Framebuffer&, const oracles::Verdict& v,
                                        const oracles::PrecisionProfile&) {
  return every_violation(s, v, [](const oracles::Violation&, const scene::Draw& d) {
    bool crosses = false;
    for (const auto& p : d.vertices.position) crosses = crosses || !(p[3] > 0);
    return d.texture && d.state.interpolation == scene::Interpolation::noperspective && crosses;
  });
}

// lavapipe: fragments of a back-facing polygon drawn in polygon mode line or point take the
// front stencil state (goldens/known-failures/lavapipe/lavapipe-polygon-mode-back-stencil.json). The case
// matches when the whole image is clean once every such draw's back stencil state is its front
// one, i.e. that substitution explains every violation.
// The scene with every polygon-mode line/point draw's back stencil state replaced by its front
// one; `any`: some draw changed.
scene::Scene front_stencil_in_polygon_modes(const scene::Scene& s, bool& any) {
  scene::Scene front = s;
  any = false;
  for (scene::Draw& d : front.draws)
    if (scene::is_triangle(d.topology) && d.state.polygon_mode != scene::PolygonMode::fill && d.state.stencil &&
        !(d.state.stencil->back == d.state.stencil->front)) {
      d.state.stencil->back = d.state.stencil->front;
      any = true;
    }
  return front;
}

bool lavapipe_polygon_mode_back_stencil(const scene::Scene& s, const image::Framebuffer& fb, const oracles::Verdict&,
                                        const oracles::PrecisionProfile& p) {
  bool any = false;
  const scene::Scene front = front_stencil_in_polygon_modes(s, any);
  return any && s.framebuffer.stencil && oracles::judge(front, fb, nullptr, p).clean();
}

// lavapipe: a noperspective draw that is clipped gives fragments a colour outside the hull of its
// vertex values: -0.046 from alphas 1, 1, 0 across w = 0, NaN from equal colours cut by the near
// plane (goldens/known-failures/lavapipe/lavapipe-noperspective-clipped-out-of-hull*.json). Such a colour can
// surface as any reason (a blend or shading bound, or coverage when the judge explains the
// excess by another primitive), so the case matches when every violating pixel is one that a
// primitive of such a draw may cover.
bool lavapipe_noperspective_clipped_out_of_hull(const scene::Scene& s, const image::Framebuffer&,
                                                const oracles::Verdict& v, const oracles::PrecisionProfile& p) {
  std::vector<bool> suspect(s.draws.size(), false);
  bool any = false;
  for (std::size_t i = 0; i < s.draws.size(); ++i) {
    const scene::Draw& d = s.draws[i];
    if (d.state.interpolation != scene::Interpolation::noperspective) continue;
    for (const auto& cv : pipeline::run_vertex_stage(s, d).vertices) {
      const float x = cv.position[0], y = cv.position[1], z = cv.position[2], w = cv.position[3];
      // Outside the view volume (vertexpostproc.adoc §Primitive Clipping): lavapipe clips it.
      if (!(w > 0 && std::abs(x) <= w && std::abs(y) <= w && z >= 0 && z <= w)) suspect[i] = any = true;
    }
  }
  if (!any || v.violations.empty()) return false;
  oracles::SceneOracle o(s, p);
  for (const oracles::Violation& x : v.violations) {
    bool touched = false;
    for (const oracles::Prim& t : o.prims()) {
      if (!suspect[std::size_t(t.draw)]) continue;
      oracles::CoverageStats cs;
      if (oracles::classify(t, x.x, x.y, p, cs).cover != oracles::Cover::must_not) {
        touched = true;
        break;
      }
    }
    if (!touched) return false;
  }
  return true;
}

// True when a vertex of draw d lies outside the view volume's x or y planes (w > 0): clipping
// there cuts its primitives.
bool cut_at_x_or_y(const scene::Scene& s, const scene::Draw& d) {
  for (const auto& cv : pipeline::run_vertex_stage(s, d).vertices) {
    const double x = cv.position[0], y = cv.position[1], w = cv.position[3];
    if (w > 0 && (std::abs(x) > w || std::abs(y) > w)) return true;
  }
  return false;
}

// lavapipe (gallium's draw module: every Mesa driver here): a triangle drawn in polygon mode line
// or point whose face is culled is drawn all the same once clipping at the view volume's x/y
// planes cuts it (goldens/known-failures/lavapipe/lavapipe-polygon-mode-cut-culled.json). Matched
// when the violations' pixels are clean, with no other pixel broken, once such draws (polygon
// mode line or point, a cull mode, a vertex outside the x/y planes) cull nothing (clean_at).
bool lavapipe_polygon_mode_cut_culled(const scene::Scene& s, const image::Framebuffer& fb, const oracles::Verdict& v,
                                      const oracles::PrecisionProfile& p) {
  scene::Scene t = s;
  bool any = false;
  for (scene::Draw& d : t.draws)
    if (scene::is_triangle(d.topology) && d.state.polygon_mode != scene::PolygonMode::fill &&
        d.state.cull != scene::CullMode::none && cut_at_x_or_y(s, d)) {
      d.state.cull = scene::CullMode::none;
      any = true;
    }
  return any && clean_at(t, s, fb, v, p, p);
}

// lavapipe: with more than one sample, samples of the pixels just left of and just above the
// scissor rectangle are drawn (goldens/known-failures/lavapipe/lavapipe-multisample-scissor-edge.json):
// every violating pixel lies in the column left of the scissor or the row above it (over the
// rectangle's extent plus the corner), of a multisampled scene whose scissor starts inside the
// framebuffer.
bool lavapipe_multisample_scissor_edge(const scene::Scene& s, const image::Framebuffer&, const oracles::Verdict& v,
                                       const oracles::PrecisionProfile&) {
  if (s.framebuffer.samples < 2 || !s.scissor || v.violations.empty()) return false;
  const scene::Scissor c = scene::effective_scissor(s);
  if (c.x <= 0 && c.y <= 0) return false;
  const std::int64_t x0 = c.x, y0 = c.y, x1 = x0 + c.width, y1 = y0 + c.height;
  for (const oracles::Violation& x : v.violations) {
    const bool left = x.x == x0 - 1 && x.y >= y0 - 1 && x.y < y1;
    const bool above = x.y == y0 - 1 && x.x >= x0 - 1 && x.x < x1;
    if (!left && !above) return false;
  }
  return true;
}

// lavapipe: a point whose vertex lies outside the view volume's x/y planes is drawn, although the
// device reports VK_POINT_CLIPPING_BEHAVIOR_ALL_CLIP_PLANES
// (goldens/known-failures/lavapipe/lavapipe-point-outside-view-volume.json). Every violating pixel centre
// lies within such a point's square (half its size plus one pixel of rasterization latitude).
bool lavapipe_point_outside_view_volume(const scene::Scene& s, const image::Framebuffer&, const oracles::Verdict& v,
                                        const oracles::PrecisionProfile&) {
  struct Square {
    double x, y, half;
  };
  std::vector<Square> outside;
  const scene::Viewport vp = scene::effective_viewport(s);
  for (const scene::Draw& d : s.draws) {
    if (!draws_points(d)) continue;
    // Polygon mode point draws its vertices with the draw's point size too (the Vulkan target
    // writes PointSize for both).
    const double half = double(d.state.point_size) / 2 + 1;
    for (const auto& cv : pipeline::run_vertex_stage(s, d).vertices) {
      const double x = cv.position[0], y = cv.position[1], w = cv.position[3];
      if (!(w > 0) || !(std::abs(x) > w || std::abs(y) > w)) continue;
      const auto p = window_xy(vp, x, y, w);
      outside.push_back({p[0], p[1], half});
    }
  }
  if (outside.empty() || v.violations.empty()) return false;
  for (const oracles::Violation& x : v.violations) {
    bool near = false;
    for (const Square& q : outside)
      near = near || (std::abs(x.x + 0.5 - q.x) <= q.half && std::abs(x.y + 0.5 - q.y) <= q.half);
    if (!near) return false;
  }
  return true;
}

// lavapipe: a polygon drawn in polygon mode point is clipped at a guard band beyond the view
// volume's x/y planes (x = -2w here), and the vertices that clipping creates there are drawn as
// points (goldens/known-failures/lavapipe/lavapipe-polygon-mode-point-guard-band-vertex.json). Every
// violating pixel centre lies within the point's half size plus one pixel both of the viewport's
// border and of a segment between two vertices (w > 0) of a polygon-mode point draw, one of them
// outside the x or y planes.
bool lavapipe_polygon_mode_point_guard_band_vertex(const scene::Scene& s, const image::Framebuffer&,
                                                   const oracles::Verdict& v, const oracles::PrecisionProfile&) {
  struct Segment {
    double x0, y0, x1, y1, half;
  };
  std::vector<Segment> segs;
  const scene::Viewport vp = scene::effective_viewport(s);
  for (const scene::Draw& d : s.draws) {
    if (!scene::is_triangle(d.topology) || d.state.polygon_mode != scene::PolygonMode::point) continue;
    struct W {
      double x, y;
      bool outside;
    };
    std::vector<W> ws;
    for (const auto& cv : pipeline::run_vertex_stage(s, d).vertices) {
      const double x = cv.position[0], y = cv.position[1], w = cv.position[3];
      if (!(w > 0)) continue;
      const auto p = window_xy(vp, x, y, w);
      ws.push_back({p[0], p[1], std::abs(x) > w || std::abs(y) > w});
    }
    const double half = double(d.state.point_size) / 2 + 1;
    for (std::size_t i = 0; i < ws.size(); ++i)
      for (std::size_t j = i + 1; j < ws.size(); ++j)
        if (ws[i].outside || ws[j].outside) segs.push_back({ws[i].x, ws[i].y, ws[j].x, ws[j].y, half});
  }
  if (segs.empty() || v.violations.empty()) return false;
  const double x0 = std::min(vp.x, vp.x + vp.width), x1 = std::max(vp.x, vp.x + vp.width);
  const double y0 = std::min(vp.y, vp.y + vp.height), y1 = std::max(vp.y, vp.y + vp.height);
  for (const oracles::Violation& x : v.violations) {
    const double px = x.x + 0.5, py = x.y + 0.5;
    const double border = std::min({std::abs(px - x0), std::abs(px - x1), std::abs(py - y0), std::abs(py - y1)});
    bool near = false;
    for (const Segment& g : segs) {
      if (border > g.half) continue;
      const double dx = g.x1 - g.x0, dy = g.y1 - g.y0, l2 = dx * dx + dy * dy;
      const double t = l2 > 0 ? std::clamp(((px - g.x0) * dx + (py - g.y0) * dy) / l2, 0.0, 1.0) : 0.0;
      near = near || std::hypot(px - (g.x0 + t * dx), py - (g.y0 + t * dy)) <= g.half;
    }
    if (!near) return false;
  }
  return true;
}

// lavapipe: a triangle-list draw whose last triangle has no area (its three vertices collinear in
// window coordinates) draws none of its triangles when it has three or more
// (goldens/known-failures/lavapipe/lavapipe-degenerate-last-triangle.json; a plain Vulkan program:
// docs/evidence/lavapipe-degenerate-last-triangle/). The case matches when the violations' pixels
// are clean, and no other pixel breaks, once every such draw is taken out of the scene (clean_at).
bool ends_with_degenerate_triangle(const scene::Scene& s, const scene::Draw& d) {
  if (d.topology != scene::Topology::triangle_list) return false;
  const auto clip = pipeline::run_vertex_stage(s, d).vertices;
  std::vector<std::uint32_t> order;
  if (d.indices)
    order = *d.indices;
  else
    for (std::uint32_t k = 0; k < clip.size(); ++k) order.push_back(k);
  if (order.size() < 9) return false;
  const std::size_t last = order.size() / 3 * 3 - 3;
  double x[3], y[3];
  for (int k = 0; k < 3; ++k) {
    if (order[last + std::size_t(k)] >= clip.size()) return false;
    const auto& c = clip[order[last + std::size_t(k)]].position;
    if (!(c[3] > 0)) return false;
    x[k] = double(c[0]) / double(c[3]), y[k] = double(c[1]) / double(c[3]);
  }
  return (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]) == 0;
}

bool lavapipe_degenerate_last_triangle(const scene::Scene& s, const image::Framebuffer& fb, const oracles::Verdict& v,
                                       const oracles::PrecisionProfile& p) {
  scene::Scene without = s;
  std::erase_if(without.draws, [&](const scene::Draw& d) { return ends_with_degenerate_triangle(s, d); });
  return without.draws.size() < s.draws.size() && clean_at(without, s, fb, v, p, p);
}

// softpipe: with GL_DEPTH_CLAMP enabled a fragment's depth is written unclamped (-0.5 on D32F;
// on UNORM formats a wrapped code) instead of clamped to the depth range
// (goldens/known-failures/softpipe/softpipe-depth-clamp-ignored.json): every violation is a depth
// value of a draw with depth clamping on (or, on D24 with stencil, its stencil value).
bool softpipe_depth_clamp_ignored(const scene::Scene& s, const image::Framebuffer&, const oracles::Verdict& v,
                                  const oracles::PrecisionProfile&) {
  // On D24 with stencil (one GL_DEPTH24_STENCIL8) the unclamped negative depth's code reaches the
  // stencil bits too: a stencil value of the draw.
  const bool packed = s.framebuffer.depth == scene::DepthFormat::d24 && s.framebuffer.stencil;
  const bool unorm = unorm_depth(s);
  for (const oracles::Violation& x : v.violations) {
    if (x.draw < 0 || std::size_t(x.draw) >= s.draws.size()) return false;
    const scene::Draw& d = s.draws[std::size_t(x.draw)];
    const scene::State& st = d.state;
    if (!st.depth || !st.depth->clamp) return false;
    const bool depth =
        x.reason == oracles::Reason::depth_value || (packed && x.reason == oracles::Reason::stencil_value);
    // On UNORM depth the unclamped value's code (a negative z wraps to a large one) also decides
    // the depth test: the draw's colour where the test should have failed
    // (goldens/known-failures/softpipe/softpipe-depth-clamp-ignored--depth-test.json). Such a draw
    // has a vertex outside 0 <= z <= w (w > 0).
    bool outside = false;
    if (unorm && st.depth->test)
      for (const auto& cv : pipeline::run_vertex_stage(s, d).vertices) {
        const double z = cv.position[2], w = cv.position[3];
        outside = outside || (w > 0 && (z < 0 || z > w));
      }
    const bool colour = colour_reason(x.reason) || x.reason == oracles::Reason::unexpected_coverage ||
                        x.reason == oracles::Reason::wrong_depth_winner;
    if (!depth && !(colour && outside)) return false;
  }
  return !v.violations.empty();
}

// True when draw d has depth clamping on and a vertex outside 0 <= z <= w: its clamp matters.
bool depth_clamp_matters(const scene::Scene& s, const scene::Draw& d) {
  if (!d.state.depth || !d.state.depth->clamp) return false;
  for (const auto& cv : pipeline::run_vertex_stage(s, d).vertices) {
    const double z = cv.position[2], w = cv.position[3];
    if (!(z >= 0 && z <= w)) return true;
  }
  return false;
}

// The same defect where the unclamped depth reaches pixels and draws the explanation does not
// name (a later draw's depth test, a fragment blamed on another primitive): a draw with depth
// clamping on has a vertex outside 0 <= z <= w, and the violations' pixels are clean once every
// depth-clamped draw's depth is left unclamped, a depth outside [0, 1] stored as any value
// (defect_depth_clamp_skipped).
bool softpipe_depth_clamp_unclamped_reach(const scene::Scene& s, const image::Framebuffer& fb,
                                          const oracles::Verdict& v, const oracles::PrecisionProfile& p) {
  if (std::none_of(s.draws.begin(), s.draws.end(), [&](const scene::Draw& d) { return depth_clamp_matters(s, d); }))
    return false;
  return clean_under(s, fb, v, p, softpipe_depth_emulation(p));
}

// softpipe: a fragment's depth outside [0, 1] is converted to a D16 or D24 code without the
// conversion's clamp, and the depth test compares that code as a 32-bit integer: above 1 it lies
// beyond the format's largest code, below 0 it wraps to one, so both pass `greater` against a
// buffer at 1 (goldens/known-failures/softpipe/softpipe-depth-unorm-unclamped*.json: a line's
// first fragment, whose centre projects before the start at z = 0). Matched when the framebuffer
// has a UNORM depth buffer that some draw tests, and the violations' pixels are clean, with no
// other pixel broken, once such a depth is compared as a code beyond the format's range
// (PrecisionProfile::defect_depth_unorm_unclamped).
bool softpipe_depth_unorm_unclamped(const scene::Scene& s, const image::Framebuffer& fb, const oracles::Verdict& v,
                                    const oracles::PrecisionProfile& p) {
  if (!unorm_depth(s)) return false;
  if (std::none_of(s.draws.begin(), s.draws.end(),
                   [](const scene::Draw& d) { return d.state.depth && d.state.depth->test; }))
    return false;
  // softpipe ignores depth clamping as well (softpipe-depth-clamp-ignored): a clamped draw's
  // depth below 0 at a line's extrapolated end wraps too.
  return clean_under(s, fb, v, p, softpipe_depth_emulation(p));
}

// True when draw d has two different stencil states and a line of width 2 or more (a line
// topology, or polygon mode line): softpipe's quad winding then picks its state.
bool wide_line_two_states(const scene::Draw& d) {
  return draws_lines(d) && d.state.line_width >= 1.5f && d.state.stencil &&
         !(d.state.stencil->back == d.state.stencil->front);
}

// softpipe-line-point-stale-facing's emulation under q: each draw that softpipe sets up as lines
// or points with two stencil states (but wide lines where q emulates their winding) uses one of
// its two states for all its fragments, every assignment for up to 4 such draws, else all front
// or all back; true when one leaves the violations' pixels clean and breaks no other (clean_at).
// With no such draw, q alone on the scene, when `alone` allows it.
bool clean_with_stale_facing(const scene::Scene& s, const image::Framebuffer& fb, const oracles::Verdict& v,
                             const oracles::PrecisionProfile& p, const oracles::PrecisionProfile& q, bool alone) {
  std::vector<std::size_t> lp;
  for (std::size_t i = 0; i < s.draws.size(); ++i) {
    const scene::Draw& d = s.draws[i];
    if (q.defect_wide_line_winding_facing && wide_line_two_states(d)) continue;
    if ((draws_lines(d) || draws_points(d)) && d.state.stencil && !(d.state.stencil->back == d.state.stencil->front))
      lp.push_back(i);
  }
  if (lp.empty()) return alone && clean_under(s, fb, v, p, q);
  constexpr std::size_t kMaxDraws = 4;
  const std::uint32_t n = std::uint32_t(lp.size());
  const std::uint32_t assignments = n <= kMaxDraws ? 1u << n : 2u;
  for (std::uint32_t a = 0; a < assignments; ++a) {
    const std::uint32_t bits = n <= kMaxDraws ? a : (a ? ~0u : 0u);
    scene::Scene t = s;
    for (std::uint32_t k = 0; k < n; ++k) {
      scene::StencilState& st = *t.draws[lp[k]].state.stencil;
      if (bits >> k & 1)
        st.front = st.back;
      else
        st.back = st.front;
    }
    if (clean_at(t, s, fb, v, p, q)) return true;
  }
  return false;
}

// softpipe: fragments of lines and points take the facing of the last triangle softpipe set up before
// them (in this draw, an earlier one, or an earlier scene of the same context), so after a
// back-facing triangle they use the back stencil state
// (goldens/known-failures/softpipe/softpipe-line-point-stale-facing*.json); polygon-mode lines and
// points are lines and points to softpipe's setup, so they take it too, whatever their polygon's
// facing. The case matches when the violations' pixels are clean, and no other pixel breaks, once
// each such draw uses one of its two stencil states for all its fragments (clean_with_stale_facing).
bool softpipe_line_point_stale_facing(const scene::Scene& s, const image::Framebuffer& fb, const oracles::Verdict& v,
                                      const oracles::PrecisionProfile& p) {
  return s.framebuffer.stencil && clean_with_stale_facing(s, fb, v, p, p, false);
}

// softpipe-line-point-stale-facing with softpipe's depth defects (softpipe-depth-clamp-ignored,
// softpipe-depth-unorm-unclamped): a line or point draw with the stale back state whose depth
// test fails where the clamped depth would pass, so its depth_fail op writes the stencil. Matched
// when some draw has depth clamping on or a UNORM depth buffer is tested, and the stale-facing
// assignments clean the violations' pixels under the depth emulations.
bool softpipe_stale_facing_and_depth(const scene::Scene& s, const image::Framebuffer& fb, const oracles::Verdict& v,
                                     const oracles::PrecisionProfile& p) {
  const bool unorm = unorm_depth(s);
  const bool depth = std::any_of(s.draws.begin(), s.draws.end(), [&](const scene::Draw& d) {
    return d.state.depth && d.state.depth->test && (d.state.depth->clamp || unorm);
  });
  if (!s.framebuffer.stencil || !depth) return false;
  return clean_with_stale_facing(s, fb, v, p, softpipe_depth_emulation(p), false);
}

// softpipe-wide-line-winding-facing emulated: some draw has wide lines and two stencil states,
// and the violations' pixels are clean, with no other pixel broken, once each wide line takes
// the state its direction gives (PrecisionProfile::defect_wide_line_winding_facing). With
// `stale`, the other line and point draws with two stencil states also take one state each
// (softpipe-line-point-stale-facing: after a wide line, the facing of its last quad).
bool wide_line_winding_emulated(const scene::Scene& s, const image::Framebuffer& fb, const oracles::Verdict& v,
                                const oracles::PrecisionProfile& p, bool stale) {
  if (!s.framebuffer.stencil || std::none_of(s.draws.begin(), s.draws.end(), wide_line_two_states)) return false;
  oracles::PrecisionProfile q = p;
  q.defect_wide_line_winding_facing = true;
  return stale ? clean_with_stale_facing(s, fb, v, p, q, false) : clean_under(s, fb, v, p, q);
}

bool softpipe_wide_line_winding_exact(const scene::Scene& s, const image::Framebuffer& fb, const oracles::Verdict& v,
                                      const oracles::PrecisionProfile& p) {
  return wide_line_winding_emulated(s, fb, v, p, false);
}

bool softpipe_wide_line_winding_stale_facing(const scene::Scene& s, const image::Framebuffer& fb,
                                             const oracles::Verdict& v, const oracles::PrecisionProfile& p) {
  return wide_line_winding_emulated(s, fb, v, p, true);
}

// softpipe: a line wider than one pixel is drawn as two triangles of a quad, and its fragments
// take the facing of that quad's winding, which follows the line's direction (one drawn left to
// right gets the back stencil state, right to left the front one, front_face ccw)
// (goldens/known-failures/softpipe/softpipe-wide-line-winding-facing.json); so do polygon-mode
// lines, edge by edge. Every violation is a stencil or depth value, coverage (unexpected or
// missing: the stencil test passed or failed by the wrong state) or a colour (the fragment the
// wrong state let through, which the judge may hold against another fragment's bounds there), at
// a pixel that a primitive of such a draw (a line topology or polygon mode line, lineWidth
// rounding to 2 or more, two different stencil states) may cover.
bool softpipe_wide_line_winding_facing(const scene::Scene& s, const image::Framebuffer&, const oracles::Verdict& v,
                                       const oracles::PrecisionProfile& p) {
  if (!s.framebuffer.stencil || v.violations.empty()) return false;
  std::vector<bool> suspect(s.draws.size(), false);
  bool any = false;
  for (std::size_t i = 0; i < s.draws.size(); ++i) {
    const scene::Draw& d = s.draws[i];
    if (wide_line_two_states(d)) suspect[i] = any = true;
  }
  if (!any) return false;
  oracles::SceneOracle o(s, p);
  for (const oracles::Violation& x : v.violations) {
    // The stencil test's outcome decides whether the fragment writes depth and colour too: a
    // depth, or a fragment present or missing where the other state's test passed or failed.
    const bool value = x.reason == oracles::Reason::stencil_value || x.reason == oracles::Reason::depth_value ||
                       coverage_reason(x.reason) || colour_reason(x.reason) || x.reason == oracles::Reason::alpha_test;
    if (!value) return false;
    bool touched = false;
    for (const oracles::Prim& t : o.prims()) {
      if (!suspect[std::size_t(t.draw)] || t.kind != oracles::PrimKind::line) continue;
      oracles::CoverageStats cs;
      if (oracles::classify(t, x.x, x.y, p, cs).cover != oracles::Cover::must_not) {
        touched = true;
        break;
      }
    }
    if (!touched) return false;
  }
  return true;
}

// softpipe: the depth test on a UNORM depth buffer (D16, D24) steps a fragment's depth across a
// run of 16 pixels by dz/dx converted to the format's integer units with truncation, so the depth
// falls below the primitive's plane by up to 15 LSB along the run and is exact again at the next
// (a sawtooth of period 16; goldens/known-failures/softpipe/softpipe-unorm-depth-step-truncated.json).
// Depth differences then reach the depth test's outcome too (features/depth-zfight-d16). The case
// matches when the violations' pixels are clean once the depth budget is 15 LSB wider (the run's
// 15 steps, each losing less than 1 LSB).
bool softpipe_unorm_depth_step_truncated(const scene::Scene& s, const image::Framebuffer& fb, const oracles::Verdict& v,
                                         const oracles::PrecisionProfile& p) {
  if (!unorm_depth(s)) return false;
  oracles::PrecisionProfile wide = p;
  wide.depth_lsb_error += kSoftpipeDepthRunSteps;
  return clean_under(s, fb, v, p, wide);
}

// softpipe-depth-bias-vertex-clamp: the largest r (the minimum resolvable difference) of any
// depth format, D16's 2^-16 doubled as softpipe's constant term doubles it.
constexpr double kSoftpipeBiasUnitMax = 0x1p-15;

// True when softpipe's per-vertex clamp changes a depth of draw d: a piece of one of its
// triangles, clipped at the view volume and fanned from its first vertex as softpipe's clipper
// emits it, has a vertex whose window z plus the piece's offset lies outside [0, 1]. The offset is
// slope * m, m = max(|dz/dx|, |dz/dy|) of the piece, plus constant * r for r in [0, 2^-15],
// clamped by the bias clamp.
bool bias_clamped_at_a_vertex(const scene::Scene& s, const scene::Draw& d) {
  if (!scene::is_triangle(d.topology) || !d.state.depth || !d.state.depth->bias) return false;
  const scene::DepthBias& b = *d.state.depth->bias;
  const scene::Viewport vp = scene::effective_viewport(s);
  const std::vector<pipeline::ClipVertex> cv = pipeline::run_vertex_stage(s, d).vertices;
  pipeline::ClipState st;
  st.clip_near = st.clip_far = !d.state.depth->clamp;
  const auto offset = [&](double m, double r) {
    double o = double(b.slope) * m + double(b.constant) * r;
    if (b.clamp > 0) o = std::min(o, double(b.clamp));
    if (b.clamp < 0) o = std::max(o, double(b.clamp));
    return o;
  };
  for (const pipeline::Primitive& p : pipeline::assemble(d.topology, cv.size(), d.indices, d.state.provoking_vertex)) {
    pipeline::ClippedVertex poly[pipeline::kMaxPolygonVertices];
    const int n = pipeline::clip_triangle(cv[p.v[0]], cv[p.v[1]], cv[p.v[2]], st, poly);
    std::array<double, 3> w[pipeline::kMaxPolygonVertices];
    for (int i = 0; i < n; ++i) {
      const auto& q = poly[i].position;
      const auto xy = window_xy(vp, q[0], q[1], q[3]);
      w[i] = {xy[0], xy[1], vp.min_depth + (vp.max_depth - vp.min_depth) * (q[2] / q[3])};
    }
    for (int i = 2; i < n; ++i) {
      const std::array<double, 3>&a = w[0], &e = w[i - 1], &f = w[i];
      const double det = (e[0] - a[0]) * (f[1] - a[1]) - (f[0] - a[0]) * (e[1] - a[1]);
      if (det == 0) continue;
      const double dzdx = ((e[2] - a[2]) * (f[1] - a[1]) - (f[2] - a[2]) * (e[1] - a[1])) / det;
      const double dzdy = ((e[0] - a[0]) * (f[2] - a[2]) - (f[0] - a[0]) * (e[2] - a[2])) / det;
      const double m = std::max(std::abs(dzdx), std::abs(dzdy));
      for (const double r : {0.0, kSoftpipeBiasUnitMax})
        for (const std::array<double, 3>* v : {&a, &e, &f}) {
          const double z = (*v)[2] + offset(m, r);
          if (z > 1 || z < 0) return true;
        }
    }
  }
  return false;
}

// softpipe: depth bias is added to the vertices' depths of each triangle it sets up (after
// clipping) and each sum clamped to [0, 1] there, then interpolated, instead of added to each
// fragment's interpolated depth and clamped per fragment; a vertex whose biased depth passes 1
// (or 0) tilts the whole triangle's biased plane
// (goldens/known-failures/softpipe/softpipe-depth-bias-vertex-clamp.json). Each fragment's depth
// then lies between its unbiased and its biased plane, or between its vertices' clamped sums.
// Matched when some draw's biased sum leaves [0, 1] at a vertex (bias_clamped_at_a_vertex) and
// the violations' pixels are clean once the bias is emulated so (defect_bias_any_fraction).
bool softpipe_depth_bias_vertex_clamp(const scene::Scene& s, const image::Framebuffer& fb, const oracles::Verdict& v,
                                      const oracles::PrecisionProfile& p) {
  if (std::none_of(s.draws.begin(), s.draws.end(),
                   [&](const scene::Draw& d) { return bias_clamped_at_a_vertex(s, d); }))
    return false;
  oracles::PrecisionProfile q = p;
  q.defect_bias_any_fraction = true;
  return clean_under(s, fb, v, p, q);
}

// Both of softpipe's depth defects at one pixel (a biased draw with depth clamping on): matched
// when each one's precondition holds and the violations' pixels are clean, with no other pixel
// broken, under both emulations at once.
bool softpipe_depth_bias_and_clamp(const scene::Scene& s, const image::Framebuffer& fb, const oracles::Verdict& v,
                                   const oracles::PrecisionProfile& p) {
  bool bias = false, clamp = false;
  for (const scene::Draw& d : s.draws) {
    bias = bias || bias_clamped_at_a_vertex(s, d);
    clamp = clamp || depth_clamp_matters(s, d);
  }
  if (!bias || !clamp) return false;
  oracles::PrecisionProfile q = softpipe_depth_emulation(p);
  q.defect_bias_any_fraction = true;
  return clean_under(s, fb, v, p, q);
}

// softpipe: a linear filter under mirrored_repeat whose coordinate lands exactly on a texel centre
// in an odd (mirrored) period returns the next texel instead of that one: its weight for the
// texel is frac(1 - x), which is 0 there, not 1
// (goldens/known-failures/softpipe/softpipe-mirror-repeat-texel-centre.json). Such coordinates
// are exact where a fragment takes a vertex's own: at points, and in flat-interpolated draws (the
// provoking vertex's). Every violation is a texel of a draw of points (a point list, or polygon
// mode point) or a flat-interpolated draw whose sampler filters linearly with mirrored_repeat on
// an axis where some vertex's texture coordinate s (its uv) lies in an odd period with
// frac(s) size - 1/2 an integer, size the base level's.
bool mirror_centre(const scene::Scene& s, const scene::Draw& d) {
  const scene::Sampler* sm = sampler_of(s, d);
  if (!sm || d.texture->projector.type != scene::ProjectorType::uv) return false;
  const auto tx = s.textures.find(d.texture->texture);
  if (tx == s.textures.end()) return false;
  if (sm->mag != scene::Filter::linear && sm->min != scene::Filter::linear) return false;
  const double size[2] = {double(tx->second.width), double(tx->second.height)};
  for (const scene::Vec2& uv : d.vertices.uv)
    for (int k = 0; k < 2; ++k) {
      if (sm->address[std::size_t(k)] != scene::AddressMode::mirrored_repeat) continue;
      const double c = double(uv[std::size_t(k)]), f = std::floor(c), x = (c - f) * size[k] - 0.5;
      if (std::isfinite(c) && std::fmod(f, 2) != 0 && x == std::floor(x)) return true;
    }
  return false;
}

bool softpipe_mirror_repeat_texel_centre(const scene::Scene& s, const image::Framebuffer&, const oracles::Verdict& v,
                                         const oracles::PrecisionProfile&) {
  return every_violation(s, v, [&](const oracles::Violation& x, const scene::Draw& d) {
    const bool exact_input = draws_points(d) || d.state.interpolation == scene::Interpolation::flat;
    return x.reason == oracles::Reason::texel_out_of_bounds && exact_input && mirror_centre(s, d);
  });
}

// The same defect at an interpolated or projected coordinate (a triangle's texture coordinates on
// pixel centres, a planar projector at points): some textured draw filters linearly with
// mirrored_repeat on an axis, and the violations' pixels are clean, with no other pixel broken,
// once every such coordinate on a texel centre in an odd period may read the next texel
// (defect_mirror_texel_centre).
bool softpipe_mirror_repeat_texel_centre_reach(const scene::Scene& s, const image::Framebuffer& fb,
                                               const oracles::Verdict& v, const oracles::PrecisionProfile& p) {
  const bool any = std::any_of(s.draws.begin(), s.draws.end(), [&](const scene::Draw& d) {
    const scene::Sampler* sm = sampler_of(s, d);
    return sm && (sm->mag == scene::Filter::linear || sm->min == scene::Filter::linear) &&
           (sm->address[0] == scene::AddressMode::mirrored_repeat ||
            sm->address[1] == scene::AddressMode::mirrored_repeat);
  });
  if (!any) return false;
  oracles::PrecisionProfile q = p;
  q.defect_mirror_texel_centre = true;
  return clean_under(s, fb, v, p, q);
}

// softpipe: on an rgba8 target a draw without blending keeps its fragments' colour unclamped
// (softpipe holds colour tiles in float), so a later draw that blends over it reads a destination
// above 1 or below 0 instead of the stored value (goldens/known-failures/softpipe/
// softpipe-blend-unclamped-destination.json). Every violation is a colour or coverage at a pixel
// that an unblended draw may cover with a colour channel outside [0, 1] and a later blended draw
// may cover, or a stencil value or an alpha test's outcome there (the judge holds them against
// the scenario the colour fits, in which the blended draw did not cover).
bool softpipe_blend_unclamped_destination(const scene::Scene& s, const image::Framebuffer&, const oracles::Verdict& v,
                                          const oracles::PrecisionProfile& p) {
  if (s.framebuffer.color != scene::ColorFormat::rgba8 || v.violations.empty()) return false;
  oracles::SceneOracle o(s, p);
  const auto& prims = o.prims();
  for (const oracles::Violation& x : v.violations) {
    if (!colour_reason(x.reason) && !coverage_reason(x.reason) && x.reason != oracles::Reason::stencil_value &&
        x.reason != oracles::Reason::alpha_test)
      return false;
    int first_unclamped = -1;  // the earliest unblended draw that may write an unclamped colour here
    bool blended_after = false;
    for (std::size_t i = 0; i < prims.size(); ++i) {
      const oracles::Prim& t = prims[i];
      oracles::CoverageStats cs;
      if (oracles::classify(t, x.x, x.y, p, cs).cover == oracles::Cover::must_not) continue;
      const bool blends = s.draws[std::size_t(t.draw)].state.blend.has_value();
      if (!blends) {
        bool out = false;
        for (const oracles::Iv& c : o.fragment_color(int(i), x.x, x.y)) out = out || c.hi > 1 || c.lo < 0;
        if (out && first_unclamped < 0) first_unclamped = t.draw;  // prims come in draw order
      } else if (first_unclamped >= 0 && t.draw > first_unclamped) {
        blended_after = true;
      }
    }
    if (!blended_after) return false;
  }
  return true;
}

// softpipe: a line whose window x is negative near one end gets a fragment up to two columns
// right of its diamond-exit fragment, at framebuffer column 0 or 1 (observed: the same line 4 px
// further right is drawn right; goldens/known-failures/softpipe/softpipe-line-negative-x-shift.json).
// Every violation is a fragment's presence or colour at a pixel of column 0 or 1 whose centre lies
// within 2.5 px of a segment, with an end at window x < 0, of a draw drawn as lines.
bool softpipe_line_negative_x_shift(const scene::Scene& s, const image::Framebuffer&, const oracles::Verdict& v,
                                    const oracles::PrecisionProfile&) {
  const auto negative_x_end = [](const std::array<double, 2>& a, const std::array<double, 2>& b) {
    return std::min(a[0], b[0]) < 0;
  };
  return every_violation(s, v, [&](const oracles::Violation& x, const scene::Draw&) {
    if (x.x > 1 || !(coverage_reason(x.reason) || colour_reason(x.reason))) return false;
    return std::any_of(s.draws.begin(), s.draws.end(), [&](const scene::Draw& d) {
      return draws_lines(d) && near_a_segment(s, d, x.x + 0.5, x.y + 0.5, 2.5, negative_x_end);
    });
  });
}

// softpipe: a line wider than one pixel is drawn as a quad of its end vertices, moved half a
// pixel along the major axis against the line's direction with their attributes unchanged, so a
// fragment takes the values of the segment's point half a pixel further along it
// (goldens/known-failures/softpipe/softpipe-wide-line-attribute-shift.json). Every violation is a
// colour, texel, blend or alpha test at a pixel whose centre lies within width / 2 + 1.5 pixels of a segment of such
// a draw (a line topology or polygon mode line, lineWidth rounding to 2 or more, not flat): the
// draw the violation names, or another one the judge blamed for the shifted value (a later
// triangle's bounds where the line's fragment survives).
bool softpipe_wide_line_attribute_shift(const scene::Scene& s, const image::Framebuffer&, const oracles::Verdict& v,
                                        const oracles::PrecisionProfile&) {
  return every_violation(s, v, [&](const oracles::Violation& x, const scene::Draw&) {
    // A later draw blending over the shifted value, or alpha-tested where it survives, shows it
    // as its own blend bound or alpha test.
    const bool value = colour_reason(x.reason) || x.reason == oracles::Reason::alpha_test;
    if (!value) return false;
    return std::any_of(s.draws.begin(), s.draws.end(), [&](const scene::Draw& d) {
      return draws_lines(d) && d.state.line_width >= 1.5f && d.state.interpolation != scene::Interpolation::flat &&
             near_a_segment(s, d, x.x + 0.5, x.y + 0.5, double(d.state.line_width) / 2 + 1.5,
                            [](const auto&, const auto&) { return true; });
    });
  });
}

// zink: a polygon's depth bias on D16 and D24 is 4 LSB a unit of the constant factor, twice
// lavapipe's own r (zink doubles GL's units for Vulkan, whose r lavapipe already makes 2 LSB)
// (goldens/known-failures/zink/zink-depth-bias-doubled*.json): every violation is a depth of a draw
// with depth bias on a UNORM depth format.
bool zink_depth_bias_doubled(const scene::Scene& s, const image::Framebuffer&, const oracles::Verdict& v,
                             const oracles::PrecisionProfile&) {
  if (!unorm_depth(s)) return false;
  return every_violation(s, v, [](const oracles::Violation& x, const scene::Draw& d) {
    // The judge names a depth outside every candidate's bound either way (`depth: ...`).
    const bool depth = x.reason == oracles::Reason::depth_value ||
                       (x.reason == oracles::Reason::unexpected_coverage && x.bound.rfind("depth:", 0) == 0);
    return depth && d.state.depth && d.state.depth->bias;
  });
}

// The same defect where its depth reaches other draws and pixels (a later draw's depth test, a
// depth the judge holds against another primitive): the violations' pixels are clean, with no
// other pixel broken, once every biased draw's constant factor is doubled, as zink doubles it
// (clean_at).
bool zink_depth_bias_doubled_reach(const scene::Scene& s, const image::Framebuffer& fb, const oracles::Verdict& v,
                                   const oracles::PrecisionProfile& p) {
  if (!unorm_depth(s)) return false;
  scene::Scene t = s;
  bool any = false;
  for (scene::Draw& d : t.draws)
    if (d.state.depth && d.state.depth->bias && d.state.depth->bias->constant != 0) {
      d.state.depth->bias->constant *= 2;
      any = true;
    }
  return any && clean_at(t, s, fb, v, p, p);
}

// Calls f(draw, its triangle's three clip positions) for every triangle of the triangle draws
// of s in polygon mode `mode`; stops and returns true when f does.
template <class F>
bool any_triangle(const scene::Scene& s, scene::PolygonMode mode, F&& f) {
  for (const scene::Draw& d : s.draws) {
    if (!scene::is_triangle(d.topology) || d.state.polygon_mode != mode) continue;
    const auto cv = pipeline::run_vertex_stage(s, d).vertices;
    for (const pipeline::Primitive& p : pipeline::assemble(d.topology, cv.size(), d.indices, d.state.provoking_vertex))
      if (f(d, std::array<scene::Vec4, 3>{cv[p.v[0]].position, cv[p.v[1]].position, cv[p.v[2]].position})) return true;
  }
  return false;
}

// zink: the points of a triangle without area (its window vertices collinear or repeated) drawn
// in polygon mode point get depth 0 instead of their vertices' z
// (goldens/known-failures/zink/zink-polygon-mode-point-degenerate-depth.json). Every violation is
// a depth value, coverage or colour (the depth test that 0 passed or failed) at a pixel whose
// centre lies within half the point size plus one pixel of a vertex of such a triangle of a
// polygon-mode point draw (w > 0).
bool zink_polygon_mode_point_degenerate_depth(const scene::Scene& s, const image::Framebuffer&,
                                              const oracles::Verdict& v, const oracles::PrecisionProfile&) {
  std::vector<std::array<double, 3>> points;  // x, y, reach
  const scene::Viewport vp = scene::effective_viewport(s);
  any_triangle(s, scene::PolygonMode::point, [&](const scene::Draw& d, const std::array<scene::Vec4, 3>& P) {
    std::array<std::array<double, 2>, 3> w;
    for (std::size_t k = 0; k < 3; ++k) {
      if (!(P[k][3] > 0)) return false;
      w[k] = window_xy(vp, P[k][0], P[k][1], P[k][3]);
    }
    const double area = (w[1][0] - w[0][0]) * (w[2][1] - w[0][1]) - (w[2][0] - w[0][0]) * (w[1][1] - w[0][1]);
    if (std::abs(area) <= 1e-9)
      for (const auto& q : w) points.push_back({q[0], q[1], double(d.state.point_size) / 2 + 1});
    return false;
  });
  if (points.empty()) return false;
  return every_violation(s, v, [&](const oracles::Violation& x, const scene::Draw&) {
    if (x.reason != oracles::Reason::depth_value && !coverage_reason(x.reason) && !colour_reason(x.reason))
      return false;
    return std::any_of(points.begin(), points.end(), [&](const std::array<double, 3>& q) {
      return std::abs(x.x + 0.5 - q[0]) <= q[2] && std::abs(x.y + 0.5 - q[1]) <= q[2];
    });
  });
}

// llvmpipe: a line's attributes are interpolated with t along the major axis, t = (x_f - x_a) /
// (x_b - x_a) for an x-major line, not with the projection of the fragment's centre onto the
// segment (goldens/known-failures/llvmpipe/llvmpipe-line-t-major-axis*.json). The two differ at a
// fragment off the segment: a colour, visibly where that t lies beyond an end and extrapolates
// (inside the segment every t gives a value in the ends' hull), and a texture coordinate
// anywhere. Every violation is at a pixel whose centre lies within the line's width / 2 + 1.5
// pixels of one of its segments (w > 0 ends) and is either a colour (of a line draw, or
// unexpected at a pixel) where the major-axis t lies outside [0, 1], or a texel of a textured
// line draw where the major-axis t differs from the projection's. At a 45-degree segment
// (|dx| and |dy| within 1e-3 of each other) either axis may be the major one.
bool llvmpipe_line_t_major_axis(const scene::Scene& s, const image::Framebuffer&, const oracles::Verdict& v,
                                const oracles::PrecisionProfile&) {
  struct Segment {
    int draw;
    double x0, y0, x1, y1, reach;
  };
  std::vector<Segment> segs;
  const scene::Viewport vp = scene::effective_viewport(s);
  for (std::size_t i = 0; i < s.draws.size(); ++i) {
    const scene::Draw& d = s.draws[i];
    if (!draws_lines(d) || d.state.interpolation == scene::Interpolation::flat) continue;
    struct W {
      double x, y;
      bool ok;
    };
    std::vector<W> ws;
    for (const auto& cv : pipeline::run_vertex_stage(s, d).vertices) {
      const double w = cv.position[3];
      const auto p = window_xy(vp, cv.position[0], cv.position[1], w);
      ws.push_back({p[0], p[1], w > 0});
    }
    const double reach = double(d.state.line_width) / 2 + 1.5;
    for (std::size_t a = 0; a < ws.size(); ++a)
      for (std::size_t b = a + 1; b < ws.size(); ++b)
        if (ws[a].ok && ws[b].ok) segs.push_back({int(i), ws[a].x, ws[a].y, ws[b].x, ws[b].y, reach});
  }
  if (segs.empty() || v.violations.empty()) return false;
  for (const oracles::Violation& x : v.violations) {
    const bool colour =
        x.reason == oracles::Reason::shading_out_of_bounds || x.reason == oracles::Reason::unexpected_coverage;
    const bool texel = x.reason == oracles::Reason::texel_out_of_bounds && x.draw >= 0 &&
                       std::size_t(x.draw) < s.draws.size() && s.draws[std::size_t(x.draw)].texture.has_value();
    if (!colour && !texel) return false;
    const double px = x.x + 0.5, py = x.y + 0.5;
    bool near = false;
    for (const Segment& g : segs) {
      // unexpected_coverage names the draw it explains the pixel by, which need not be the line.
      if (x.reason != oracles::Reason::unexpected_coverage && g.draw != x.draw) continue;
      const double dx = g.x1 - g.x0, dy = g.y1 - g.y0, l2 = dx * dx + dy * dy;
      if (!(l2 > 0)) continue;
      const double proj = ((px - g.x0) * dx + (py - g.y0) * dy) / l2, t = std::clamp(proj, 0.0, 1.0);
      if (!(std::hypot(px - (g.x0 + t * dx), py - (g.y0 + t * dy)) <= g.reach)) continue;
      const bool tie = std::abs(std::abs(dx) - std::abs(dy)) <= 1e-3 * std::max(std::abs(dx), std::abs(dy));
      for (const bool x_axis : {true, false}) {
        if (!tie && x_axis != (std::abs(dx) >= std::abs(dy))) continue;
        const double major = x_axis ? (px - g.x0) / dx : (py - g.y0) / dy;
        near = near || (colour ? major < 0 || major > 1 : std::abs(major - proj) > 1e-6);
      }
    }
    if (!near) return false;
  }
  return true;
}

// The same defect where the major-axis t reaches a line's depth (interpolated whatever the draw's
// interpolation), and through the depth test the colours of later fragments: some draw has lines,
// and the violations' pixels are clean once every line's t may also be the major axis'
// (defect_line_t_major_axis).
bool llvmpipe_line_t_major_axis_reach(const scene::Scene& s, const image::Framebuffer& fb, const oracles::Verdict& v,
                                      const oracles::PrecisionProfile& p) {
  if (std::none_of(s.draws.begin(), s.draws.end(), draws_lines)) return false;
  oracles::PrecisionProfile q = p;
  q.defect_line_t_major_axis = true;
  return clean_under(s, fb, v, p, q);
}

// llvmpipe: under a viewport of negative height (the OpenGL target's GL_UPPER_LEFT clip origin)
// a point writes a fragment outside the scissor rectangle
// (goldens/known-failures/llvmpipe/llvmpipe-point-scissor-upper-left.json). Every violation is a
// colour, coverage, stencil or depth value at a pixel outside the scissor, in a scene whose viewport has a negative
// height and which draws points (a point list, or polygon mode point).
bool llvmpipe_point_scissor_upper_left(const scene::Scene& s, const image::Framebuffer&, const oracles::Verdict& v,
                                       const oracles::PrecisionProfile&) {
  if (!(scene::effective_viewport(s).height < 0) || v.violations.empty() ||
      std::none_of(s.draws.begin(), s.draws.end(), draws_points))
    return false;
  const scene::Scissor sc = scene::effective_scissor(s);
  for (const oracles::Violation& x : v.violations) {
    const bool outside = x.x < sc.x || x.y < sc.y || std::int64_t(x.x) >= std::int64_t(sc.x) + sc.width ||
                         std::int64_t(x.y) >= std::int64_t(sc.y) + sc.height;
    // The fragment writes stencil and depth as well as colour there.
    const bool written = colour_reason(x.reason) || x.reason == oracles::Reason::unexpected_coverage ||
                         x.reason == oracles::Reason::stencil_value || x.reason == oracles::Reason::depth_value;
    if (!outside || !written) return false;
  }
  return true;
}

// The window-space polygon left of clip triangle P once clipped at the view volume's x and y
// planes and w > 0 (Sutherland-Hodgman in double, a vertex repeated where a cut passes through a
// corner); empty when nothing is left or nothing is cut.
std::vector<std::array<double, 2>> cut_polygon(const std::array<scene::Vec4, 3>& P, const scene::Viewport& vp) {
  using V = std::array<double, 4>;
  std::vector<V> poly;
  for (const scene::Vec4& q : P) poly.push_back({q[0], q[1], q[2], q[3]});
  bool cut = false;
  const auto dist = [](int plane, const V& q) {
    switch (plane) {
      case 0: return q[3] - 1e-30;
      case 1: return q[3] - q[0];
      case 2: return q[3] + q[0];
      case 3: return q[3] - q[1];
      default: return q[3] + q[1];
    }
  };
  for (int plane = 0; plane < 5 && !poly.empty(); ++plane) {
    std::vector<V> out;
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const V& a = poly[i];
      const V& b = poly[(i + 1) % poly.size()];
      const double da = dist(plane, a), db = dist(plane, b);
      if (da >= 0) out.push_back(a);
      if ((da >= 0) != (db >= 0)) {
        const double t = da / (da - db);
        V c;
        for (int k = 0; k < 4; ++k) c[std::size_t(k)] = a[std::size_t(k)] + t * (b[std::size_t(k)] - a[std::size_t(k)]);
        out.push_back(c);
      }
      cut = cut || da < 0;
    }
    poly = std::move(out);
  }
  std::vector<std::array<double, 2>> w;
  if (!cut) return w;
  // A cut through a corner of the view volume repeats a vertex, as softpipe's clipper does: the
  // edges next to it then count as diagonals (the fan's degenerate triangle lies along them: the
  // `--corner-cut` scene).
  for (const V& q : poly) w.push_back(window_xy(vp, q[0], q[1], q[3]));
  return w;
}

// True when (px, py) lies within `eps` px of a diagonal of polygon w (a segment between two
// vertices that are not neighbours): an inner edge of some fan of it.
bool on_a_diagonal(const std::vector<std::array<double, 2>>& w, double px, double py, double eps) {
  const std::size_t n = w.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;
      const double dx = w[j][0] - w[i][0], dy = w[j][1] - w[i][1], l2 = dx * dx + dy * dy;
      if (!(l2 > 0)) continue;
      const double t = ((px - w[i][0]) * dx + (py - w[i][1]) * dy) / l2;
      if (t <= 0 || t >= 1) continue;
      if (std::abs((px - w[i][0]) * dy - (py - w[i][1]) * dx) / std::sqrt(l2) <= eps) return true;
    }
  return false;
}

// True when (px, py) lies within 1/256 px of a diagonal of a polygon that clipping at the view
// volume's x/y planes cut from a triangle of a filled triangle draw of s.
bool on_a_cut_diagonal(const scene::Scene& s, double px, double py) {
  const scene::Viewport vp = scene::effective_viewport(s);
  return any_triangle(s, scene::PolygonMode::fill, [&](const scene::Draw&, const std::array<scene::Vec4, 3>& P) {
    const auto w = cut_polygon(P, vp);
    return w.size() >= 4 && on_a_diagonal(w, px, py, 0x1p-8);
  });
}

// softpipe: a fragment whose centre lies inside a polygon that clipping at the view volume's x/y
// planes cut, on the edge between two of the triangles softpipe draws the clipped polygon as, is
// produced by neither of them or by both, or, on an edge next to a vertex the clipper repeats at
// a corner of the view volume, with a value off the polygon's
// (goldens/known-failures/softpipe/softpipe-clipped-polygon-inner-edge-gap*.json: missing; the
// `--double-hit` scene: blended twice; the `--corner-cut` scene: values along the edge). Every violation is a
// fragment's presence, an alpha test's outcome or a colour (the missing or second fragment, and what later draws make
// of it; the judge may name another draw) at a pixel whose centre is within 1/256 px of a diagonal of such a cut
// polygon (on_a_cut_diagonal).
bool softpipe_clipped_polygon_inner_edge_gap(const scene::Scene& s, const image::Framebuffer&,
                                             const oracles::Verdict& v, const oracles::PrecisionProfile&) {
  return every_violation(s, v, [&](const oracles::Violation& x, const scene::Draw&) {
    const bool reason = coverage_reason(x.reason) || colour_reason(x.reason) || x.reason == oracles::Reason::alpha_test;
    return reason && on_a_cut_diagonal(s, x.x + 0.5, x.y + 0.5);
  });
}

// zink: a texture whose minification filter uses no mipmap (mip none) is minified although
// TEXTURE_MAX_LOD is below 0.25 there (the OpenGL target passes the scene's max_lod, here 0),
// so lambda is clamped to at most that and the texture is magnified
// (goldens/known-failures/zink/zink-mip-none-max-lod-ignored.json). Every violation is a texel of
// a textured draw whose sampler has mip none, max_lod < 0.25 and different min and mag filters.
bool zink_mip_none_max_lod_ignored(const scene::Scene& s, const image::Framebuffer&, const oracles::Verdict& v,
                                   const oracles::PrecisionProfile&) {
  return every_violation(s, v, [&](const oracles::Violation& x, const scene::Draw& d) {
    const scene::Sampler* sm = sampler_of(s, d);
    return x.reason == oracles::Reason::texel_out_of_bounds && sm && sm->mip == scene::MipMode::none &&
           sm->max_lod < 0.25f && sm->min != sm->mag;
  });
}

// zink: a texture whose minification filter uses no mipmap (mip none) is magnified although
// TEXTURE_MIN_LOD is above 0 there (the OpenGL target passes min(min_lod, 0.25)), so lambda is
// at least that and the texture is minified (goldens/known-failures/zink/zink-mip-none-min-lod-ignored.json).
// Every violation is a texel of a textured draw whose sampler has mip none, min_lod > 0 and
// different min and mag filters, or coverage (missing or unexpected) that the judge holds against
// such a draw's fragment: a texel none of the pixel's scenarios gives, explained by its absence or
// presence.
bool zink_mip_none_min_lod_ignored(const scene::Scene& s, const image::Framebuffer&, const oracles::Verdict& v,
                                   const oracles::PrecisionProfile&) {
  return every_violation(s, v, [&](const oracles::Violation& x, const scene::Draw& d) {
    const scene::Sampler* sm = sampler_of(s, d);
    const bool texel = x.reason == oracles::Reason::texel_out_of_bounds || coverage_reason(x.reason);
    return texel && sm && sm->mip == scene::MipMode::none && sm->min_lod > 0 && sm->min != sm->mag;
  });
}

constexpr KnownFailure kKnownFailures[] = {
    {"lavapipe-noperspective-w0-nan",
     {"vulkan", "gl:llvmpipe", "gl:zink", "gl:softpipe"},
     lavapipe_noperspective_w0_nan},
    {"lavapipe-noperspective-w0-texcoord", {"vulkan", "gl:llvmpipe", "gl:zink"}, lavapipe_noperspective_w0_texcoord},
    {"lavapipe-polygon-mode-back-stencil", {"vulkan", "gl:llvmpipe", "gl:zink"}, lavapipe_polygon_mode_back_stencil},
    {"lavapipe-noperspective-clipped-out-of-hull",
     {"vulkan", "gl:llvmpipe", "gl:zink", "gl:softpipe"},
     lavapipe_noperspective_clipped_out_of_hull},
    {"lavapipe-point-outside-view-volume", {"vulkan", "gl:zink"}, lavapipe_point_outside_view_volume},
    {"lavapipe-multisample-scissor-edge", {"vulkan"}, lavapipe_multisample_scissor_edge},
    {"lavapipe-polygon-mode-point-guard-band-vertex",
     {"vulkan", "gl:zink"},
     lavapipe_polygon_mode_point_guard_band_vertex},
    {"lavapipe-degenerate-last-triangle", {"vulkan", "gl:llvmpipe", "gl:zink"}, lavapipe_degenerate_last_triangle},
    {"lavapipe-polygon-mode-cut-culled",
     {"vulkan", "gl:llvmpipe", "gl:zink", "gl:softpipe"},
     lavapipe_polygon_mode_cut_culled},
    {"softpipe-depth-clamp-ignored", {"gl:softpipe"}, softpipe_depth_clamp_ignored},
    {"softpipe-depth-clamp-ignored", {"gl:softpipe"}, softpipe_depth_clamp_unclamped_reach},
    {"softpipe-depth-unorm-unclamped", {"gl:softpipe"}, softpipe_depth_unorm_unclamped},
    {"softpipe-line-point-stale-facing", {"gl:softpipe"}, softpipe_line_point_stale_facing},
    {"softpipe-line-point-stale-facing + softpipe-depth-clamp-ignored",
     {"gl:softpipe"},
     softpipe_stale_facing_and_depth},
    {"softpipe-wide-line-winding-facing", {"gl:softpipe"}, softpipe_wide_line_winding_facing},
    {"softpipe-wide-line-winding-facing", {"gl:softpipe"}, softpipe_wide_line_winding_exact},
    {"softpipe-wide-line-winding-facing + softpipe-line-point-stale-facing",
     {"gl:softpipe"},
     softpipe_wide_line_winding_stale_facing},
    {"softpipe-wide-line-attribute-shift", {"gl:softpipe"}, softpipe_wide_line_attribute_shift},
    {"softpipe-line-negative-x-shift", {"gl:softpipe"}, softpipe_line_negative_x_shift},
    {"softpipe-unorm-depth-step-truncated", {"gl:softpipe"}, softpipe_unorm_depth_step_truncated},
    {"softpipe-mirror-repeat-texel-centre", {"gl:softpipe"}, softpipe_mirror_repeat_texel_centre},
    {"softpipe-blend-unclamped-destination", {"gl:softpipe"}, softpipe_blend_unclamped_destination},
    {"softpipe-mirror-repeat-texel-centre", {"gl:softpipe"}, softpipe_mirror_repeat_texel_centre_reach},
    {"softpipe-depth-bias-vertex-clamp", {"gl:softpipe"}, softpipe_depth_bias_vertex_clamp},
    {"softpipe-depth-bias-vertex-clamp + softpipe-depth-clamp-ignored", {"gl:softpipe"}, softpipe_depth_bias_and_clamp},
    {"zink-depth-bias-doubled", {"gl:zink"}, zink_depth_bias_doubled},
    {"zink-depth-bias-doubled", {"gl:zink"}, zink_depth_bias_doubled_reach},
    {"zink-polygon-mode-point-degenerate-depth", {"gl:zink"}, zink_polygon_mode_point_degenerate_depth},
    {"llvmpipe-line-t-major-axis", {"gl:llvmpipe", "gl:zink"}, llvmpipe_line_t_major_axis},
    {"llvmpipe-line-t-major-axis", {"gl:llvmpipe", "gl:zink"}, llvmpipe_line_t_major_axis_reach},
    {"llvmpipe-point-scissor-upper-left", {"gl:llvmpipe"}, llvmpipe_point_scissor_upper_left},
    {"softpipe-clipped-polygon-inner-edge-gap", {"gl:softpipe"}, softpipe_clipped_polygon_inner_edge_gap},
    {"zink-mip-none-max-lod-ignored", {"gl:zink"}, zink_mip_none_max_lod_ignored},
    {"zink-mip-none-min-lod-ignored", {"gl:zink"}, zink_mip_none_min_lod_ignored},
};
// The whole-image matcher, applied first when a case combines several known failures.
constexpr std::size_t kPolygonModeStencil = 2;
static_assert(kKnownFailures[kPolygonModeStencil].matches == lavapipe_polygon_mode_back_stencil);

}  // namespace

std::string known_failure(std::string_view target_name, const oracles::PrecisionProfile& profile, const scene::Scene& s,
                          const image::Framebuffer& fb, const oracles::Verdict& v) {
  if (v.clean()) return "";
  g_original = {};
  const auto applies = [&](const KnownFailure& k) {
    for (const char* t : k.targets)
      if (t && target_name.rfind(t, 0) == 0) return true;
    return false;
  };
  for (const KnownFailure& k : kKnownFailures)
    if (applies(k) && k.matches(s, fb, v, profile)) return k.id;
  // Several known failures in one case (seeds 762288, 984460 of docs/properties.md): the
  // polygon-mode stencil substitution first (it explains the pixels it cleans), then every
  // remaining violation matched on its own by one of the per-pixel matchers.
  // The remaining violations are matched in the scene the substitution leaves (`world`).
  std::vector<std::string> ids;
  oracles::Verdict rest = v;
  bool any = false;
  const scene::Scene front = front_stencil_in_polygon_modes(s, any);
  const scene::Scene* world = &s;
  if (any && s.framebuffer.stencil && applies(kKnownFailures[kPolygonModeStencil])) {
    oracles::Verdict w = oracles::judge(front, fb, nullptr, profile);
    if (w.violation < v.violation)
      rest = std::move(w), ids.push_back(kKnownFailures[kPolygonModeStencil].id), world = &front;
  }
  // A multisampled scene's violation is also matched in each sample's scene (scene/multisample.hpp:
  // the single-sample scene whose pixel centres are that sample): a defect that strikes one
  // sample shows in the resolve at its pixel.
  std::vector<scene::Scene> samples;
  if (world->framebuffer.samples > 1)
    for (const auto& at : scene::standard_sample_locations(world->framebuffer.samples))
      samples.push_back(scene::sample_stage(*world, at));
  for (const oracles::Violation& x : rest.violations) {
    oracles::Verdict one;
    one.violations = {x};
    one.violation = 1;
    const KnownFailure* hit = nullptr;
    const auto match_in = [&](const scene::Scene& where) {
      for (const KnownFailure& k : kKnownFailures)
        if (&k != &kKnownFailures[kPolygonModeStencil] && applies(k) && k.matches(where, fb, one, profile)) {
          hit = &k;
          return true;
        }
      return false;
    };
    if (!match_in(*world))
      for (const scene::Scene& st : samples)
        if (match_in(st)) break;
    if (!hit) return "";
    if (std::find(ids.begin(), ids.end(), hit->id) == ids.end()) ids.push_back(hit->id);
  }
  std::sort(ids.begin(), ids.end());
  std::string out;
  for (const std::string& id : ids) out += (out.empty() ? "" : " + ") + id;
  return out;
}

std::string known_timeout(std::string_view target_name, const scene::Scene& s) {
  const bool gallivm = target_name.rfind("vulkan", 0) == 0 || target_name.rfind("gl:llvmpipe", 0) == 0 ||
                       target_name.rfind("gl:zink", 0) == 0;
  if (!gallivm) return "";
  const auto anisotropic = [&](const std::vector<scene::Draw>& draws) {
    for (const scene::Draw& d : draws)
      if (d.texture)
        if (auto it = s.samplers.find(d.texture->sampler); it != s.samplers.end() && it->second.anisotropy > 1)
          return true;
    return false;
  };
  bool any = anisotropic(s.draws);
  for (const scene::Pass& ps : s.passes) any = any || anisotropic(ps.draws);
  return any ? "lavapipe-anisotropic-unbounded-footprint" : "";
}

std::string known_crash(std::string_view target_name, const std::vector<std::string>& env) {
  // NAME's value for the target: the last --env setting of it, else this process's.
  const auto value = [&](std::string_view name) -> std::string {
    std::string v;
    bool set = false;
    for (const std::string& e : env)
      if (e.size() > name.size() && e.compare(0, name.size(), name) == 0 && e[name.size()] == '=')
        v = e.substr(name.size() + 1), set = true;
    if (set) return v;
    const char* g = std::getenv(std::string(name).c_str());
    return g ? g : "";
  };
  const std::string cache_off = value("MESA_SHADER_CACHE_DISABLE");
  if (target_name.find("llvmpipe") != std::string_view::npos && value("LP_NATIVE_VECTOR_WIDTH") == "128" &&
      cache_off != "true" && cache_off != "1")
    return "lavapipe-vector-width-shader-cache-overflow";
  return "";
}

}  // namespace rasterproof::fuzz
