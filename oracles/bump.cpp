// The bump-map oracle (bump.hpp).
#include "oracles/bump.hpp"

#include <algorithm>
#include <cmath>

namespace rasterproof::oracles {

namespace {

using Vec3d = std::array<double, 3>;

Vec3d unit(const Vec3d& v) {
  const double l = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (!(l > 0) || !std::isfinite(l)) return {0, 0, 0};
  return {v[0] / l, v[1] / l, v[2] / l};
}

}  // namespace

std::vector<Iv3> tangent_inputs(const scene::Draw& d, const PrecisionProfile& p) {
  const std::size_t n = d.vertices.tangent.size();
  const scene::Mat4 m = d.model ? *d.model : scene::kIdentity;
  const bool object = d.space == scene::Space::object;
  const bool reference = p.name == "reference";
  const double rel = reference ? 0x1p-40 : p.transform_rel_error;
  std::vector<Iv3> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const scene::Vec3& t = d.vertices.tangent[i];
    Vec3d w{t[0], t[1], t[2]};
    if (object)
      for (std::size_t r = 0; r < 3; ++r)
        w[r] = m[r][0] * double(t[0]) + m[r][1] * double(t[1]) + m[r][2] * double(t[2]);
    const Vec3d u = unit(w);
    for (std::size_t k = 0; k < 3; ++k) {
      const Iv v = widen(Iv(u[k]), rel);
      // A float varying: round to nearest (either neighbour under the spec); both, as normals.
      float lo = float(v.lo), hi = float(v.hi);
      if (!reference) lo = std::nextafter(lo, -INFINITY), hi = std::nextafter(hi, INFINITY);
      out[i][k] = hull(v, Iv(double(lo), double(hi)));
    }
  }
  return out;
}

std::array<Iv, 4> bump_heights(const TextureDraw& td, Iv s, Iv t, const std::array<float, 2>& step,
                               const PrecisionProfile& p, const ShaderPrecision& pr) {
  const Iv ds{double(step[0])}, dt{double(step[1])}, nds{-double(step[0])}, ndt{-double(step[1])};
  const auto h = [&](Iv a, Iv b) { return sample_envelope(td, a, b, p, Iv(0.0))[0]; };
  return {h(shader_add(s, ds, pr), t), h(shader_add(s, nds, pr), t), h(s, shader_add(t, dt, pr)),
          h(s, shader_add(t, ndt, pr))};
}

}  // namespace rasterproof::oracles
