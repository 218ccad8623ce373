// A device that clips filled polygons at the view volume's own x / y planes in binary32, computing
// each new vertex from the vertex outside as b + t (a - b) (vertexpostproc.adoc §Primitive
// Clipping lets it clip there; every operation within 1 part in 10^5, fundamentals.adoc
// §Floating-Point Computation, here binary32's half ULP): with a vertex 5e5 outside in clip y, the
// cancellation moves the new vertex by a fraction of a pixel. The envelope must permit its image
// (primitive_setup.cpp, DrawSetup::view_volume_clip) and still catch a wrong one.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "oracles/judge.hpp"
#include "oracles/tests/test_scenes.hpp"

namespace rasterproof::oracles {
namespace {

template <class T>
struct VT {
  T x, y, w;  // clip coordinates (z is constant, colour flat)
};
using V = VT<float>;

// Sutherland-Hodgman against s * coord <= w for coord x (axis 0) or y (axis 1), in T (the
// device: float; the exact crossing: double).
template <class T>
std::vector<VT<T>> clip_plane(const std::vector<VT<T>>& in, int axis, T s) {
  const auto d = [&](const VT<T>& v) { return v.w - s * (axis == 0 ? v.x : v.y); };  // >= 0 inside
  std::vector<VT<T>> out;
  for (std::size_t i = 0; i < in.size(); ++i) {
    const VT<T>& a = in[i];
    const VT<T>& b = in[(i + 1) % in.size()];
    const T da = d(a), db = d(b);
    if (da >= 0) out.push_back(a);
    if ((da >= 0) != (db >= 0)) {
      // From the vertex outside (o) towards the one inside (n): o + t (n - o), t = do / (do - dn).
      const VT<T>& o = da < 0 ? a : b;
      const VT<T>& n = da < 0 ? b : a;
      const T dout = da < 0 ? da : db, din = da < 0 ? db : da;
      const T t = dout / (dout - din);
      out.push_back({o.x + t * (n.x - o.x), o.y + t * (n.y - o.y), o.w + t * (n.w - o.w)});
    }
  }
  return out;
}

template <class T>
std::vector<VT<T>> clip_view_volume(std::vector<VT<T>> p) {
  for (int axis = 0; axis < 2; ++axis)
    for (T sgn : {T(1), T(-1)}) p = clip_plane(p, axis, sgn);
  return p;
}

struct Device {
  std::vector<V> polygon;                            // after clipping
  std::vector<std::array<std::int64_t, 2>> snapped;  // window, 8 subpixel bits
  image::Framebuffer render(const scene::Scene& s, const std::vector<V>& tri, float viewport_scale = 1) {
    polygon = clip_view_volume(tri);
    const float hw = float(s.framebuffer.width) / 2, hh = float(s.framebuffer.height) / 2;
    snapped.clear();
    for (const V& v : polygon) {
      const float xf = (v.x / v.w) * hw * viewport_scale + hw, yf = (v.y / v.w) * hh * viewport_scale + hh;
      snapped.push_back({std::llround(double(xf) * 256), std::llround(double(yf) * 256)});
    }
    image::Framebuffer fb = image::Framebuffer::cleared(s.framebuffer);
    for (std::size_t k = 1; k + 1 < snapped.size(); ++k) fill(fb, snapped[0], snapped[k], snapped[k + 1]);
    return fb;
  }
  // Top-left rule, either orientation; flat white.
  static void fill(image::Framebuffer& fb, std::array<std::int64_t, 2> a, std::array<std::int64_t, 2> b,
                   std::array<std::int64_t, 2> c) {
    const auto e = [](std::array<std::int64_t, 2> p, std::array<std::int64_t, 2> q, std::int64_t X, std::int64_t Y) {
      return (q[0] - p[0]) * (Y - p[1]) - (q[1] - p[1]) * (X - p[0]);
    };
    if (e(a, b, c[0], c[1]) < 0) std::swap(b, c);
    if (e(a, b, c[0], c[1]) == 0) return;
    const auto inside = [&](std::array<std::int64_t, 2> p, std::array<std::int64_t, 2> q, std::int64_t X,
                            std::int64_t Y) {
      const std::int64_t v = e(p, q, X, Y);
      const std::int64_t dx = q[0] - p[0], dy = q[1] - p[1];
      return v > 0 || (v == 0 && (dy < 0 || (dy == 0 && dx > 0)));
    };
    for (std::uint32_t y = 0; y < fb.height; ++y)
      for (std::uint32_t x = 0; x < fb.width; ++x) {
        const std::int64_t X = std::int64_t(x) * 256 + 128, Y = std::int64_t(y) * 256 + 128;
        if (inside(a, b, X, Y) && inside(b, c, X, Y) && inside(c, a, X, Y))
          for (int k = 0; k < 4; ++k) fb.color8[fb.index(x, y) * 4 + std::size_t(k)] = 255;
      }
  }
};

scene::Scene far_scene(const std::vector<V>& tri) {
  scene::Scene s = test::make_scene(32, 32);
  std::vector<scene::Vec4> pos;
  for (const V& v : tri) pos.push_back({v.x, v.y, 0.3f * v.w, v.w});
  test::add_tri(s, pos, {{1, 1, 1, 1}, {1, 1, 1, 1}, {1, 1, 1, 1}});
  return s;
}

// The window-space distance (pixels) of each of the device's vertices from the nearest vertex of
// the same clipping in double, its largest.
double largest_vertex_offset(const std::vector<V>& device, const std::vector<V>& tri, double hw, double hh) {
  std::vector<VT<double>> in;
  for (const V& v : tri) in.push_back({double(v.x), double(v.y), double(v.w)});
  const std::vector<VT<double>> exact = clip_view_volume(in);
  double off = 0;
  for (const V& v : device) {
    double d = INFINITY;
    for (const VT<double>& e : exact)
      d = std::min(
          d, std::hypot((double(v.x) / double(v.w) - e.x / e.w) * hw, (double(v.y) / double(v.w) - e.y / e.w) * hh));
    off = std::max(off, d);
  }
  return off;
}

TEST(ViewVolumeClip, FloatClippedVertexFarOutsideIsPermitted) {
  // One vertex about 5.7e5 outside in y: the cancellation in o + t (n - o) moves the vertex the
  // device creates on y = w by 1.5 pixels (a 32 x 32 framebuffer).
  const std::vector<V> tri = {{-1.8f, -1.8f, 2}, {0.9f, -0.9f, 1}, {35102.664f, 567275.69f, 3.2250733f}};
  const scene::Scene s = far_scene(tri);
  Device dev;
  const image::Framebuffer fb = dev.render(s, tri);
  const double off = largest_vertex_offset(dev.polygon, tri, 16, 16);
  EXPECT_GT(off, 1.0) << "the float clip should move a vertex by more than a pixel";
  for (const PrecisionProfile& p : {spec_profile(), with_binary32(spec_profile())}) {
    const Verdict v = judge(s, fb, nullptr, p);
    EXPECT_EQ(v.violation, 0u) << p.name << ": " << (v.violations.empty() ? "" : v.violations.front().bound);
  }
  // Not permitted by looseness alone under binary32 arithmetic: the same device with its
  // viewport scaled by 0.6 is caught, and so is an image without the triangle.
  const PrecisionProfile b32 = with_binary32(spec_profile());
  EXPECT_GT(judge(s, Device{}.render(s, tri, 0.6f), nullptr, b32).violation, 0u);
  EXPECT_GT(judge(s, image::Framebuffer::cleared(s.framebuffer), nullptr, b32).violation, 0u);
}

}  // namespace
}  // namespace rasterproof::oracles
