// The camera's transforms in double (camera.hpp).
#include "scene/camera.hpp"

#include <cmath>
#include <numbers>

namespace rasterproof::scene {

Mat4d to_double(const Mat4& m) {
  Mat4d r{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) r[i][j] = m[i][j];
  return r;
}

Mat4d multiply(const Mat4d& a, const Mat4d& b) {
  Mat4d r{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      double s = 0;
      for (int k = 0; k < 4; ++k) s += a[i][k] * b[k][j];
      r[i][j] = s;
    }
  return r;
}

namespace {
using V3 = std::array<double, 3>;
V3 sub(V3 a, V3 b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
V3 cross(V3 a, V3 b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }
double dot(V3 a, V3 b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
V3 normalize(V3 a) {
  const double l = std::sqrt(dot(a, a));
  return l > 0 ? V3{a[0] / l, a[1] / l, a[2] / l} : a;  // degenerate input: left as is
}
}  // namespace

Mat4d identity_d() {
  Mat4d r{};
  for (int i = 0; i < 4; ++i) r[i][i] = 1;
  return r;
}

Mat4d look_at(const LookAt& l) {
  const V3 eye{l.eye[0], l.eye[1], l.eye[2]};
  const V3 f = normalize(sub({l.target[0], l.target[1], l.target[2]}, eye));
  const V3 s = normalize(cross(f, {l.up[0], l.up[1], l.up[2]}));
  const V3 u = cross(s, f);
  Mat4d r = identity_d();
  for (int j = 0; j < 3; ++j) {
    r[0][j] = s[j];
    r[1][j] = u[j];
    r[2][j] = -f[j];
  }
  r[0][3] = -dot(s, eye);
  r[1][3] = -dot(u, eye);
  r[2][3] = dot(f, eye);
  return r;
}

Mat4d perspective(const Perspective& p) {
  const double f = 1.0 / std::tan(double(p.fovy_deg) * std::numbers::pi / 360.0);
  const double n = p.near, fa = p.far;
  Mat4d r{};
  r[0][0] = f / double(p.aspect);
  r[1][1] = -f;  // Vulkan: clip y points down
  r[2][2] = fa / (n - fa);
  r[2][3] = n * fa / (n - fa);
  r[3][2] = -1;
  return r;
}

Mat4d ortho(const Ortho& o) {
  const double l = o.left, rt = o.right, b = o.bottom, t = o.top, n = o.near, f = o.far;
  Mat4d r{};
  r[0][0] = 2 / (rt - l);
  r[0][3] = -(rt + l) / (rt - l);
  r[1][1] = -2 / (t - b);
  r[1][3] = (t + b) / (t - b);
  r[2][2] = -1 / (f - n);
  r[2][3] = -n / (f - n);
  r[3][3] = 1;
  return r;
}

Mat4d camera_matrix(const std::optional<Camera>& camera) {
  if (!camera) return identity_d();
  const Camera& c = *camera;
  const Mat4d view =
      std::holds_alternative<LookAt>(c.view) ? look_at(std::get<LookAt>(c.view)) : to_double(std::get<Mat4>(c.view));
  Mat4d proj;
  if (auto* p = std::get_if<Perspective>(&c.projection))
    proj = perspective(*p);
  else if (auto* o = std::get_if<Ortho>(&c.projection))
    proj = ortho(*o);
  else
    proj = to_double(std::get<Mat4>(c.projection));
  return multiply(proj, view);
}

}  // namespace rasterproof::scene
