// The bump-map oracle (bump.hpp).
#include "oracles/bump.hpp"

namespace rasterproof::oracles {

std::vector<Iv3> tangent_inputs(const scene::Draw& d, const PrecisionProfile& p) {
  const std::size_t n = d.vertices.tangent.size();
  const scene::Mat4 m = d.model ? *d.model : scene::kIdentity;
  const bool object = d.space == scene::Space::object;
  const bool reference = p.name == "reference";
  const double rel = reference ? 0x1p-40 : p.transform_rel_error;
  std::vector<Iv3> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const scene::Vec3& t = d.vertices.tangent[i];
    std::array<double, 3> w{t[0], t[1], t[2]};
    if (object)
      for (std::size_t r = 0; r < 3; ++r)
        w[r] = m[r][0] * double(t[0]) + m[r][1] * double(t[1]) + m[r][2] * double(t[2]);
    const std::array<double, 3> u = dnormalize(w);
    for (std::size_t k = 0; k < 3; ++k) out[i][k] = float_varying(widen(Iv(u[k]), rel), reference);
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
