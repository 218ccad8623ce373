// Coverage oracle: from a scene's draws to primitives with every admissible snapped position,
// and the MUST / MAY / MUST_NOT verdict of each (sample, primitive).
//
// Implements (docs/oracles.md Coverage; docs/spec-rules.md §1, §2):
// - vertex positions: clip draws take their floats at their exact value; object draws compose
//   projection * view * model (cot of the half field of view by MPFR) and bound the transform's
//   float error by profile.transform_rel_error per |P||V||M||p| term;
// - clipping, exact: triangles are clipped in rationals (exact.hpp) against w > 0, near z >= 0
//   and far z <= w (off with depth clamp) and a guard band |x|,|y| <= 64 w (clipping there
//   cannot change any sample inside the viewport); each clipped vertex carries its exact
//   barycentric weights, so its depth and colour are the unclipped triangle's;
// - window coordinates as intervals (viewport transform and perspective division with the
//   profile's error), then the candidate box of snapped positions: for `either` rounding
//   floor(lo * 2^bits) .. ceil(hi * 2^bits), for nearest-even the round of both ends; where the
//   double enclosure cannot decide a bound, rationals do (counted: snap_exact);
// - setup: a clipped polygon is fanned from its first vertex (each fan triangle is a Tri; its
//   internal diagonals are shared edges like any other); facing from the sign of the polygon's
//   area over every candidate (ambiguous facing: both faces possible); a triangle whose
//   orientation is not the same for every candidate is `unstable` and never MUST;
// - per sample: edge k of an oriented triangle runs v[k+1] -> v[k+2] with
//     E_k = (x2 - x1)(Y - y1) - (y2 - y1)(X - x1)   (subpixel units squared, > 0 inside),
//   first the filtered test (E at the candidate box centre, +- a bound of the box's effect and
//   of double rounding), then, where it cannot decide, E at all 16 candidate corners exactly in
//   __int128 (E is bilinear in each endpoint, so the corners bound it). A corner with E == 0 is
//   inside when the profile's tie rule says so (top_left), or undecided (spec: MAY).
//   Edge verdicts combine: any edge surely out -> MUST_NOT; all surely in -> MUST; else MAY,
//   with the mask of undecided edges (an undecided edge shared with another primitive, in the
//   opposite direction, makes the pair "exactly one of them": envelope.cpp, scenarios.cpp).
// - lines and points (docs/oracles.md, docs/spec-rules.md §5): MAY within width/2 + 1 pixel of the
//   segment, or inside the point's square grown by its size latitude and one subpixel;
//   MUST where every admissible rasterization covers the centre for every candidate end point
//   (strictLines: the rectangle shrunk by a bound of the candidates' corner displacement;
//   diamond-exit profiles: interior columns whose minor coordinate is decided; points: the
//   square of the smallest admissible size shrunk by one subpixel). Non-strict lines under the
//   spec have no MUST (Bresenham's "other algorithms" may move any fragment by one unit).
// Pure; no pipeline code is used (the oracles are independent of the reference they judge).
//
// Does not implement: multisampling, a MUST for the non-strict parallelogram (no profile
// selects it), a tight MAY for lines, user clip planes.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "oracles/displacement.hpp"
#include "oracles/interval.hpp"
#include "oracles/profile.hpp"
#include "scene/scene.hpp"

namespace rasterproof::oracles {

enum class Cover : std::uint8_t { must_not, may, must };

struct CoverageStats {
  std::uint64_t samples_fast = 0;   // (sample, triangle) pairs decided by the filtered test
  std::uint64_t samples_exact = 0;  // decided by the exact corner evaluation
  std::uint64_t snap_fast = 0;      // vertex coordinates snapped from the double enclosure
  std::uint64_t snap_exact = 0;     // ... that needed rationals
  std::uint64_t clip_exact = 0;     // triangles clipped in rationals
  std::uint64_t clip_filtered = 0;  // ... decided by the interval filter instead
  CoverageStats& operator+=(const CoverageStats& o) {
    samples_fast += o.samples_fast, samples_exact += o.samples_exact;
    snap_fast += o.snap_fast, snap_exact += o.snap_exact, clip_exact += o.clip_exact, clip_filtered += o.clip_filtered;
    return *this;
  }
};

struct PixelBox {  // half-open [x0, x1) x [y0, y1)
  std::int32_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty() const { return x0 >= x1 || y0 >= y1; }
  bool contains(std::int32_t x, std::int32_t y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
  PixelBox meet(const PixelBox& b) const {  // the intersection
    return {std::max(x0, b.x0), std::max(y0, b.y0), std::min(x1, b.x1), std::min(y1, b.y1)};
  }
};

// The per-vertex varyings beyond colour (same interpolation and clipping rules): a lit draw's
// world position and normal in extra[0..5], a textured draw's texture input (texture_input,
// texture_envelope.hpp: uv (s, t, 0), or a projector's object position or normal) in
// extra[kTexSlot..kTexSlot + 2] (a bump-mapped draw's uv there too), a bump-mapped draw's world
// tangent (bump.hpp) in extra[kTangentSlot..kTangentSlot + 2]. Slots a draw does not use stay
// zero.
inline constexpr std::size_t kLitSlots = 6;
inline constexpr std::size_t kTexSlot = 6;
inline constexpr std::size_t kTangentSlot = 9;
inline constexpr std::size_t kExtraSlots = 12;
using Extra = std::array<Iv, kExtraSlots>;

// One screen vertex: its candidate box of snapped positions and its interpolated quantities.
struct ScreenVertex {
  std::int64_t xlo = 0, xhi = 0, ylo = 0, yhi = 0;  // snapped candidates, subpixel units
  Iv wx, wy;                // window position, pixels (exact value widened by the profile's error)
  Iv z;                     // z_f, depth units
  Iv inv_w;                 // 1 / w_c
  std::array<Iv, 4> color;  // vertex colour (clipped vertices: exact combination)
  std::uint64_t key = 0;    // identity of the exact input position (shared edges)
  Extra extra{};            // lighting inputs and texture input (kLitSlots, kTexSlot); last:
                            // the per-sample coverage and colour reads stay together
};

enum class PrimKind : std::uint8_t { triangle, line, point };

struct Prim {
  PrimKind kind = PrimKind::triangle;
  int draw = 0;                        // index into scene.draws
  int prim = 0;                        // primitive index within the draw (assembly order)
  int piece = 0;                       // fan triangle of a clipped polygon
  std::array<ScreenVertex, 3> v;       // triangle: oriented so that E_k > 0 inside
  std::array<std::uint32_t, 3> src{};  // the assembled primitive's vertex indices (draw order)
  std::uint32_t provoking = 0;         // its provoking vertex index
  bool stable = true;                  // orientation the same for every candidate
  bool wild = false;                   // coordinates beyond the modelled range: MAY everywhere
  bool cap_may = false;                // never MUST (culling or zero area possible for a candidate)
  // cap_may only because some candidate (or the unclipped polygon's area, primsrast.adoc
  // §Basic Polygon Rasterization) may face a culled way, while some facing is drawn: where every
  // candidate covers a sample, drawing it there is one admissible history (the fast pass's).
  bool cap_cull_only = false;
  // A piece of a clipped polygon of more than 3 vertices: a device may triangulate it any way
  // (docs/spec-rules.md §3: any convex combination), so depth and colour are only known to lie in the
  // hull of the polygon's vertex values (poly_z, poly_color).
  // Edge k (from v[k+1] to v[k+2]): subpixels per axis its line may move where a device cuts it
  // at the viewport's border and snaps the cut (PrecisionProfile::border_clip_snap); samples
  // within that of the edge are undecided.
  // It also carries the error of a device's float clipping at the view volume's x / y planes
  // (primitive_setup.cpp, DrawSetup::view_volume_clip_slack).
  std::array<std::uint16_t, 3> edge_slack{};
  bool polygon = false;
  // Pixels a device's vertex, clipped in float at the view volume, may lie off ours
  // (DrawSetup::view_volume_clip): interpolation from it shifts by the attributes' gradient times
  // this (envelope.cpp adds it to each budget).
  double clip_shift = 0;
  Iv poly_z;
  std::array<Iv, 4> poly_color;
  std::uint8_t faces = 1;        // bit 0: may be front-facing, bit 1: may be back-facing
  Iv D;                          // 2 * area over the candidates (subpixel^2), > 0 when stable
  PixelBox bbox;                 // pixels whose verdict may be other than MUST_NOT
  std::array<Iv, 4> flat_color;  // the provoking vertex's colour
  Iv depth_bias = Iv(0);         // polygon offset o, depth units
  // Cut by the w plane or the guard band, where devices differ (a wider band, or none): their
  // polygon may reach any point between our cut and the original vertex, so the largest |z_f|
  // of their vertices (the d32f bias unit r) lies between 0 and zmax_unclipped.
  bool guard_cut = false;
  // A piece that takes its perspective-correct values from its primitive's original vertices
  // (DrawGeometry::cut_sources) at the sample itself, within cut_shift pixels of it
  // (DrawSetup::cut_polygon_shift): a triangulated piece cut by the guard band or the w plane,
  // or a piece cut by the near and far planes only that is a triangle or triangulated
  // (primitive_setup.cpp, DrawSetup::fan_triangles); -1 otherwise.
  std::int32_t cut_index = -1;
  double cut_shift = 0;
  double zmax_unclipped = 0;  // max |z_f| of the original vertices with w > 0 (widened)
  // lines / points: window end points, width or size (pixels): `extent` as a Bresenham line or
  // a point of at least one pixel (the MAY reach), `requested` the draw's lineWidth / PointSize
  // (clamped to the modelled range); `must_box`: the pixels where a MUST may stand (inside the
  // viewport for sure, away from an end that a device may clip; empty: never MUST).
  double extent = 1;
  double requested = 1;
  PixelBox must_box;             // triangles: the draw's rect_must, less a border band where a device's float
                                 // clipping at the view volume may put its border edge inside the viewport
  double line_slack = 0;         // pixels: how far a device's clipped end may lie off our line
  bool line_exact_ends = false;  // lines: no z / w cut, ends as a device computes them (+ slack)
  Extra poly_extra{};            // polygon pieces: the hull of the extra slots (last, as extra)
  // Polygon pieces under PrecisionProfile::clipped_polygons == triangulated
  // (primitive_setup.cpp, DrawSetup::polygon_values): values are the piece's own
  // interpolation, widened by the widest vertex error per value and by the value's gradient
  // times poly_shift (pixels: the widest vertex latitude; for a piece cut by the guard band or
  // the w plane, perspective-correct values only, the bound on any device's sample point,
  // DrawSetup::cut_polygon_shift) plus clip_shift, within the polygon's hull (envelope.cpp,
  // polygon_value).
  bool triangulated = false;
  double poly_shift = 0;
  double poly_z_err = 0;
  std::array<double, 4> poly_color_err{};
  std::array<double, kExtraSlots> poly_extra_err{};
};

// Per-draw constants.
struct DrawGeometry {
  PixelBox rect_may;    // pixels that may be inside framebuffer ∩ scissor ∩ viewport
  PixelBox rect_must;   // pixels surely inside
  PixelBox point_rect;  // framebuffer ∩ scissor (points may spill over the viewport's edge)
  // Lines: rect_may; for non-strict lines (profile strict_lines false) rect_may grown by the
  // line's reach, within point_rect: a Bresenham fragment may deviate by one unit from its
  // diamond-exit fragment (primsrast.adoc §Bresenham Line Segment Rasterization; OpenGL 4.6 core
  // §Basic Line Segment Rasterization), and a wide line's runs reach (w - 1) / 2 beyond the
  // segment, so a line clipped at the viewport's border may have fragments beyond it.
  PixelBox line_rect;
  std::vector<Prim> prims;
  // A displacement map's object positions of the draw's vertices (displacement.hpp; empty: none).
  ObjectPositions moved;
  // The original vertices of primitives whose pieces take their values (Prim::cut_index): their
  // edge functions' coefficients and their values, and how far a device's cut vertex's value
  // may lie off the primitive's (DrawSetup::cut_source: the inputs' widths and the clipping
  // stages' rounding), per value.
  struct CutSource {
    std::array<std::array<Iv, 3>, 3> edge;        // A_{j+1} x A_{j+2} over the clip (x, y, w): E_j's coefficients
    std::array<std::array<double, 3>, 3> centre;  // the vertices' clip (x, y, w) midpoints (the fast pass's instance)
    std::array<std::array<Iv, 4>, 3> color;
    std::array<Extra, 3> extra;
    std::array<double, 4> color_err{};
    std::array<double, kExtraSlots> extra_err{};
  };
  std::vector<CutSource> cut_sources;
};

// The pixels a primitive of the draw may produce at all: points point_rect, lines line_rect,
// triangles rect_may.
inline const PixelBox& may_rect(const DrawGeometry& g, const Prim& t) {
  return t.kind == PrimKind::point ? g.point_rect : t.kind == PrimKind::line ? g.line_rect : g.rect_may;
}

// All draws of a scene (the framebuffer must have samples == 1).
std::vector<DrawGeometry> build_geometry(const scene::Scene& s, const PrecisionProfile& p, CoverageStats& stats);

struct SampleVerdict {
  Cover cover = Cover::must_not;
  std::uint8_t undecided_edges = 0;  // triangles: bit k = edge k undecided
};

// The verdict of the pixel centre (x + 1/2, y + 1/2) for a primitive (not including the draw's
// rectangle; envelope.cpp and fast_pass.cpp intersect). Fast path first, exact fallback, both counted.
// `filter`: t's EdgeFilter::of where the caller keeps it (the same decisions, its constants once).
struct EdgeFilter;
SampleVerdict classify(const Prim& t, std::int32_t x, std::int32_t y, const PrecisionProfile& p, CoverageStats& stats,
                       const EdgeFilter* filter = nullptr);
// The verdict before cap_may (the fast pass, cap_cull_only).
SampleVerdict classify_unbounded(const Prim& t, std::int32_t x, std::int32_t y, const PrecisionProfile& p,
                                 CoverageStats& stats, const EdgeFilter* filter = nullptr);
// The same decided by the filtered test alone; false when it cannot decide (tests).
bool classify_fast(const Prim& t, std::int64_t X, std::int64_t Y, const PrecisionProfile& p, SampleVerdict& out);
// classify_fast's filtered edge test with its per-edge constants computed once per triangle
// (the judge's fast pass): e = ex (Y - cy) - ey (X - cx) against the box term
// B = h2x |u| + h2y |w| + h1x |u - ey| + h1y |w - ex| + b0 (u = Y - cy, w = X - cx; h1, h2: the
// end points' box half widths; b0 rounded up) and an allowance for the rounding.
struct EdgeFilter {
  bool ok = false;  // a stable, modelled triangle (else every method says undecided)
  // An unstable modelled triangle (either orientation may be the snapped one): the constants are
  // set, and only unstable_block and unstable_exact apply.
  bool unstable = false;
  double ex[3] = {}, ey[3] = {}, cx[3] = {}, cy[3] = {};
  double h1x[3] = {}, h1y[3] = {}, h2x[3] = {}, h2y[3] = {}, b0[3] = {};
  static EdgeFilter of(const Prim& t);
  // Edge k at subpixel point (X, Y): +1 surely positive, -1 surely negative, 0 undecided.
  int sure(int k, double X, double Y) const;
  // The sample at subpixel (X, Y): must_not, must (before cap_may) or may (undecided).
  Cover sample(double X, double Y) const;
  // Every pixel centre of rectangle r at once (S: subpixels a pixel), before cap_may: must_not
  // when one edge is surely negative at the four corner centres, must when every edge is surely
  // positive there (e - B is concave and e + B convex in the sample position, so the corners
  // decide the rectangle), else may: classify each sample. Not counted in the statistics.
  Cover block(const PixelBox& r, double S) const;
  // The same testing only the edges in `edges` (bit k: edge k), the others being known surely
  // positive over r; on return `edges` holds those still not surely positive over r (for its
  // sub-rectangles and samples).
  Cover block(const PixelBox& r, double S, unsigned& edges) const;
  // classify_exact's verdict of the stable triangle t (this filter's own), the filter deciding
  // the edges it can and the exact corner evaluation the others; `exact`: some edge needed it.
  // Edges outside `edges` are known surely positive at the sample (block).
  Cover sample_exact(const Prim& t, std::int64_t X, std::int64_t Y, const PrecisionProfile& p, bool& exact,
                     unsigned edges = 7) const;
  // The filter's states of the pixel centres of r (at most 4x4; row-major in st): kSurelyOut
  // where an edge in `edges` is surely negative, else the bits of those it leaves undecided
  // (the others in `edges` surely positive). The same decisions as sure() at each centre.
  static constexpr std::uint8_t kSurelyOut = 0x80;
  void block_states(const PixelBox& r, double S, unsigned edges, std::uint8_t* st) const;
  // classify_exact's verdict of t at (X, Y) where the edges outside `undecided` are surely
  // positive: the exact corner evaluation of the others (`exact`: set if there were any).
  static Cover exact_edges(const Prim& t, std::int64_t X, std::int64_t Y, const PrecisionProfile& p, unsigned undecided,
                           bool& exact);
  // An unstable triangle's rectangle r at once: must_not when one edge is surely negative and
  // one surely positive at the four corner centres (each candidate's edge function less its
  // slack is affine, so the corners decide the rectangle), else may.
  Cover unstable_block(const PixelBox& r, double S) const;
  // classify_exact's verdict of the unstable triangle t (this filter's own; any triangle where
  // `unstable` is false, all edges exactly): the filter deciding the edges it can, the exact
  // corner evaluation the others where those do not already give must_not; `exact`: some edge
  // needed it.
  Cover unstable_exact(const Prim& t, std::int64_t X, std::int64_t Y, const PrecisionProfile& p, bool& exact) const;
};
// The same decided by the exact corner evaluation alone (tests).
SampleVerdict classify_exact(const Prim& t, std::int64_t X, std::int64_t Y, const PrecisionProfile& p);
// The same corner evaluation in binary64, with no error bound and no exact fallback: a plain
// floating-point oracle, wrong where an edge function's products need more than 53 bits
// (`rasterproof bench`'s oracle_modes counts how often; never used to judge).
SampleVerdict classify_binary64(const Prim& t, std::int64_t X, std::int64_t Y, const PrecisionProfile& p);

// Screen-space barycentric weights of the sample for a triangle, as intervals over every
// admissible vertex position (profile.positions), E_k / D.
std::array<Iv, 3> barycentrics(const Prim& t, std::int32_t x, std::int32_t y, const PrecisionProfile& p);
// The same from a triangle's precomputed boxes (centre and half width of every admissible
// vertex position per axis, subpixel units): the per-primitive setup the envelope caches.
// `linearised`: each b_k also bounded by its exact first-order change over the boxes plus the
// second-order rest (barycentrics_linearised, geometry.cpp), which keeps the correlation of E_k
// with D and is far tighter on small triangles; the envelope sets it (the fast pass's spread is
// the smaller of the two bounds' lower bounds: fast_pass.cpp, FastSetup::box_spread).
struct BaryBox {
  double S = 256;
  double cx[3] = {}, cy[3] = {}, hx[3] = {}, hy[3] = {};
  bool linearised = false;
  // set_linearised's per-triangle terms: W[k][j] = |ey_k| hx_j + |ex_k| hy_j (edge k's extent),
  // qk[k] the second-order bound of edge k, QD their sum, LD max |L_D| over the boxes.
  double W[3][3] = {}, qk[3] = {}, QD = 0, LD = 0;
};
BaryBox bary_box(const Prim& t, const PrecisionProfile& p);
// Switches on the linearised bound and computes its per-triangle terms.
void set_linearised(BaryBox& bb);
std::array<Iv, 3> barycentrics(const BaryBox& b, std::int32_t x, std::int32_t y);
// The same at any window point (px, py) (pixels), and at (X, Y) in the box's units (pixels * S).
std::array<Iv, 3> barycentrics_at(const BaryBox& b, double px, double py);
std::array<Iv, 3> barycentrics_scaled(const BaryBox& b, double X, double Y);

// Builds one triangle Prim from three screen vertices (tests and the geometry builder): orients
// it, sets stable, D, bbox and faces (from its own area; front_face ccw).
Prim make_triangle(const std::array<ScreenVertex, 3>& v, int bits);
// A screen vertex at an exact window position (pixels), snapped by the profile (tests).
ScreenVertex screen_vertex(double x, double y, double z, const PrecisionProfile& p, CoverageStats& stats);

}  // namespace rasterproof::oracles
