// The per-vertex part of the coverage oracle's set-up (primitive_setup.cpp), internal to it:
// a vertex's clip position with its error (vertex_setup.cpp: the transform, lighting and texture
// inputs), the viewport as intervals, and the window transform with the candidate box of
// snapped positions (to_screen). Included by primitive_setup.cpp and vertex_setup.cpp only.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include "oracles/geometry.hpp"
#include "oracles/interval.hpp"
#include "oracles/profile.hpp"
#include "scene/scene.hpp"

namespace rasterproof::oracles::setup {

inline constexpr double kGuard = 64;                   // guard band factor, NDC units (exact.hpp)
inline constexpr double kMaxWindowSubpixels = 0x1p50;  // beyond: the primitive is `wild` (MAY)
// A filled triangle each of whose vertices has w below this fraction of its own largest
// coordinate (indeterminate_clip): every vertex lies outside the view volume (|x|, |y| or
// |z| > w), and a device clipping it in binary32 (each
// operation within about 1 part in 10^5, fundamentals.adoc, Floating-Point Computation) moves
// the new vertex, which has |x| or |y| = w' <= the largest w, by about 10^-5 of the coordinates:
// at least ten times its own w, so ten times the view volume in normalized device coordinates.
// Whether such a triangle covers any given pixel depends on the device's arithmetic and on
// any w threshold of its own (the reference pipeline keeps w >= FLT_MIN, the exact clipper here
// 2^-60): it is `wild` (MAY everywhere). A ratio, dimensionless.
inline constexpr double kIndeterminateClipW = 0x1p-20;
// A vertex that clipping creates on the guard band (or the w plane) is the device's own choice
// of a point on the edge's line: a device clipping at a wider band (the reference: 2^19 px at 8
// bits) puts it farther along the same ray from the edge's inside end and snaps it there, which
// turns the edge by at most (half a subpixel) / (its distance); seen from our vertex at the
// 64 w band that is a point within half a subpixel of ours on each axis. So such a vertex's
// candidate box is every grid point within kGuardVertexSnapSubpixels of the exact position
// (either rounding): a sample exactly on such an edge is then undecided (seed 805: a sample on
// the ray from a vertex in front of the eye towards one behind it). Sound for devices whose
// band is at least ours (64 w); a device clipping at the viewport's own planes turns the edge
// more (docs/tolerances.md, known looseness).
inline constexpr double kGuardVertexSnapSubpixels = 0.5;
// A device's float clipping at the view volume (DrawSetup::view_volume_clip): the most an edge
// may move, subpixels an axis; beyond, the piece is wild (MAY everywhere).
inline constexpr double kMaxEdgeSlackSubpixels = 4096;
// The operations' error a device's clipped vertex carries, in float_op_error of the terms.
inline constexpr double kViewVolumeClipOps = 8;
// The clipping stages whose errors a device's cut vertex may carry: the w plane and the six
// planes of the view volume (or of a band), each cutting the previous stage's polygon.
inline constexpr double kClipStages = 7;
// A polygon cut by the guard band or the w plane whose device sample point may lie this far
// (pixels) or farther from the sample keeps the vertices' hull (DrawSetup::cut_polygon_shift).
inline constexpr double kMaxCutPolygonShiftPixels = 64;

inline std::uint64_t mix(std::uint64_t h, std::uint64_t v) {
  h ^= v + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
  return h;
}
inline std::uint64_t bits_of(double v) { return std::bit_cast<std::uint64_t>(v); }

inline std::int32_t clamp_px(double v) {
  if (!(v > -1e9)) return -1000000000;
  if (!(v < 1e9)) return 1000000000;
  return std::int32_t(v);
}

// Pixels whose centre c satisfies lo <= c < hi, for "may" (lo - m_may <= c <= hi + m_may) and
// "must" (lo + m <= c < hi - m); m is the viewport's own float error, m_may that and how far
// beyond the viewport a device may draw (pixels).
inline void centre_range(double lo, double hi, double m_may, double m, std::int32_t& may0, std::int32_t& may1,
                         std::int32_t& must0, std::int32_t& must1) {
  may0 = clamp_px(std::ceil(lo - m_may - 0.5));
  may1 = clamp_px(std::floor(hi + m_may - 0.5) + 1);
  must0 = clamp_px(std::ceil(lo + m - 0.5));
  must1 = clamp_px(std::ceil(hi - m - 0.5));
}

// The viewport transform's scale and offset (vertexpostproc.adoc §Coordinate Transformations) as
// intervals.
struct ViewportIv {
  Iv sx, sy, sz, ox, oy, oz;
  bool ox_exact = false, oy_exact = false;
};

ViewportIv viewport_iv(const scene::Viewport& vp);

// A vertex of a draw (or one that clipping created) before the window transform.
struct VertexIn {
  std::array<Iv, 4> pos;      // clip position enclosure (with transform error)
  bool exact_centre = false;  // pos is a point: the exact input (clip draws)
  bool guard_vertex = false;  // created by clipping at the guard band or w plane
  Extra extra{};              // lighting inputs, texture input (geometry.hpp)
  std::array<Iv, 4> color;
  std::uint64_t key = 0;
};

inline bool finite4(const scene::Vec4& p) {
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]) && std::isfinite(p[3]);
}

// Clip -> screen vertex. False when out of the modelled range (the primitive becomes wild).
bool to_screen(const VertexIn& in, const ViewportIv& vp, const PrecisionProfile& p, CoverageStats& st,
               ScreenVertex& out);

// The clip position of each vertex with its error (vertex_setup.cpp); `finite[i]`: finite.
// `moved`: a displacement map's object positions (displacement.hpp; empty: the draw's own).
std::vector<VertexIn> clip_positions(const scene::Scene& s, const scene::Draw& d, const PrecisionProfile& p,
                                     const ObjectPositions& moved, std::vector<bool>& finite);
// The texture input (extra[kTexSlot..]) and the lighting inputs (extra[0..5]; Gouraud: the lit
// colour) of every vertex.
void add_texture_inputs(const scene::Draw& d, const ObjectPositions& moved, std::vector<VertexIn>& vin);
void add_lighting_inputs(const scene::Scene& s, const scene::Draw& d, const PrecisionProfile& p,
                         const ObjectPositions& moved, std::vector<VertexIn>& vin);
// A bump map's inputs (bump.hpp): the world tangent in extra[kTangentSlot..], and the uv in
// extra[kTexSlot..] where the draw has no texture (a texture's own is the uv: validation).
bool bump_inputs_complete(const scene::Draw& d);
void add_bump_inputs(const scene::Draw& d, const PrecisionProfile& p, std::vector<VertexIn>& vin);
// The world position and normal per vertex (extra[0..5]): the lighting inputs, and an
// environment map's for its reflection vector.
void add_world_inputs(const scene::Draw& d, const PrecisionProfile& p, const ObjectPositions& moved,
                      std::vector<VertexIn>& vin);

}  // namespace rasterproof::oracles::setup
