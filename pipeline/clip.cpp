#include "pipeline/clip.hpp"

#include <cmath>

namespace rasterproof::pipeline {

namespace {

constexpr int kPlaneCount = 7;

// Signed distance of P to plane i (>= 0: inside).
inline double plane_distance(int i, const std::array<double, 4>& p, const ClipState& st) {
  switch (i) {
    case 0: return p[3] - kMinClipW;
    case 1: return p[2];
    case 2: return p[3] - p[2];
    case 3: return p[0] + st.guard_x * p[3];
    case 4: return st.guard_x * p[3] - p[0];
    case 5: return p[1] + st.guard_y * p[3];
    default: return st.guard_y * p[3] - p[1];
  }
}

inline bool plane_enabled(int i, const ClipState& st) {
  if (i == 1) return st.clip_near;
  if (i == 2) return st.clip_far;
  return true;
}

// New vertex on plane `plane` between `in` (inside, distance din) and `out` (outside, dout).
// It is interpolated from the end nearer the plane (the smaller |d|; the inside end on ties),
// which keeps t small where the ends are huge, and depends only on the two ends, so an edge
// shared by two triangles is cut identically in both. The plane's own coordinate is then set
// exactly, so rounding never leaves a new vertex off its plane.
ClippedVertex intersect(int plane, const ClippedVertex& in, double din, const ClippedVertex& out, double dout,
                        const ClipState& st) {
  const bool from_in = std::abs(din) <= std::abs(dout);
  const ClippedVertex& p0 = from_in ? in : out;
  const ClippedVertex& p1 = from_in ? out : in;
  const double d0 = from_in ? din : dout, d1 = from_in ? dout : din;
  const double t = d0 / (d0 - d1);  // from p0 towards p1
  ClippedVertex r;
  for (int k = 0; k < 4; ++k) r.position[k] = p0.position[k] + t * (p1.position[k] - p0.position[k]);
  double& x = r.position[0];
  double& y = r.position[1];
  double& z = r.position[2];
  double& w = r.position[3];
  switch (plane) {
    case 0: w = kMinClipW; break;
    case 1: z = 0; break;
    case 2: z = w; break;
    case 3: x = -st.guard_x * w; break;
    case 4: x = st.guard_x * w; break;
    case 5: y = -st.guard_y * w; break;
    default: y = st.guard_y * w; break;
  }
  double s = t;
  if (st.noperspective && plane != 0) {
    const double den = (1 - t) * p0.position[3] + t * p1.position[3];
    if (den > 0) s = t * p1.position[3] / den;
  }
  for (int k = 0; k < st.varying_count; ++k)
    r.varyings[k] = float(double(p0.varyings[k]) + s * (double(p1.varyings[k]) - double(p0.varyings[k])));
  return r;
}

}  // namespace

bool finite_position(const scene::Vec4& p) {
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]) && std::isfinite(p[3]);
}

ClippedVertex to_clipped(const ClipVertex& v) {
  ClippedVertex r;
  for (int k = 0; k < 4; ++k) r.position[k] = v.position[k];
  r.varyings = v.varyings;
  return r;
}

int clip_triangle(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c, const ClipState& st,
                  ClippedVertex* out) {
  if (!finite_position(a.position) || !finite_position(b.position) || !finite_position(c.position)) return 0;
  ClippedVertex buf[2][kMaxPolygonVertices];
  buf[0][0] = to_clipped(a);
  buf[0][1] = to_clipped(b);
  buf[0][2] = to_clipped(c);
  int n = 3, cur = 0;
  for (int plane = 0; plane < kPlaneCount; ++plane) {
    if (!plane_enabled(plane, st)) continue;
    double d[kMaxPolygonVertices];
    bool any_out = false, all_out = true;
    for (int i = 0; i < n; ++i) {
      d[i] = plane_distance(plane, buf[cur][i].position, st);
      any_out |= d[i] < 0;
      all_out &= d[i] < 0;
    }
    if (all_out) return 0;
    if (!any_out) continue;
    const ClippedVertex* src = buf[cur];
    ClippedVertex* dst = buf[cur ^ 1];
    int m = 0;
    for (int i = 0; i < n; ++i) {
      const int p = (i + n - 1) % n;
      const bool in_i = d[i] >= 0, in_p = d[p] >= 0;
      if (in_i) {
        if (!in_p) dst[m++] = intersect(plane, src[i], d[i], src[p], d[p], st);
        dst[m++] = src[i];
      } else if (in_p) {
        dst[m++] = intersect(plane, src[p], d[p], src[i], d[i], st);
      }
    }
    n = m;
    cur ^= 1;
    if (n < 3) return 0;
  }
  for (int i = 0; i < n; ++i) out[i] = buf[cur][i];
  return n;
}

bool clip_line(const ClipVertex& a, const ClipVertex& b, const ClipState& st, ClippedVertex& oa, ClippedVertex& ob) {
  if (!finite_position(a.position) || !finite_position(b.position)) return false;
  const ClippedVertex ca = to_clipped(a), cb = to_clipped(b);
  double t0 = 0, t1 = 1;
  int plane0 = -1, plane1 = -1;
  for (int plane = 0; plane < kPlaneCount; ++plane) {
    if (!plane_enabled(plane, st)) continue;
    const double da = plane_distance(plane, ca.position, st);
    const double db = plane_distance(plane, cb.position, st);
    if (da < 0 && db < 0) return false;
    if (da < 0) {
      const double t = da / (da - db);
      if (t > t0) t0 = t, plane0 = plane;
    } else if (db < 0) {
      const double t = da / (da - db);
      if (t < t1) t1 = t, plane1 = plane;
    }
  }
  if (t0 >= t1 && (plane0 >= 0 || plane1 >= 0)) return false;
  // Each new end is computed from the original inside end towards the outside one.
  oa = ca;
  ob = cb;
  if (plane0 >= 0) {
    // From b towards a the parameter is 1 - t0: pass distances whose ratio gives it.
    oa = intersect(plane0, cb, 1 - t0, ca, -t0, st);
  }
  if (plane1 >= 0) ob = intersect(plane1, ca, t1, cb, t1 - 1, st);
  return true;
}

bool point_inside(const ClipVertex& p, const ClipState& st) {
  if (!finite_position(p.position)) return false;
  const double x = p.position[0], y = p.position[1], z = p.position[2], w = p.position[3];
  if (!(w >= kMinClipW)) return false;
  if (st.clip_near && z < 0) return false;
  if (st.clip_far && z > w) return false;
  return std::abs(x) <= w && std::abs(y) <= w;
}

}  // namespace rasterproof::pipeline
