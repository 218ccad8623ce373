// The shadow-map oracle (shadow.hpp).
#include "oracles/shadow.hpp"

namespace rasterproof::oracles {

Iv shadow_visibility_iv(const ShadowDraw& sd, const Iv3& P, const PrecisionProfile& p, const ShaderPrecision& pr) {
  const Iv either(0, 1);
  // Step 1: c = M (P, 1), the matrix's floats times the fragment's position.
  std::array<Iv, 4> c;
  for (std::size_t r = 0; r < 4; ++r) {
    const auto& m = sd.matrix[r];
    Iv acc = shader_mul(Iv(m[0]), P[0], pr);
    acc = shader_add(acc, shader_mul(Iv(m[1]), P[1], pr), pr);
    acc = shader_add(acc, shader_mul(Iv(m[2]), P[2], pr), pr);
    c[r] = shader_add(acc, Iv(m[3]), pr);
  }
  if (!(c[3].lo > 0 || c[3].hi < 0)) return either;
  // Step 2: the projective divide and the bias.
  const Iv s = shader_div(c[0], c[3], pr), t = shader_div(c[1], c[3], pr);
  const Iv z = shader_sub(shader_div(c[2], c[3], pr), Iv(sd.bias), pr);
  if (!s.finite() || !t.finite() || !z.finite()) return either;
  // Step 3: the stored depth there and the compare z - bias <= stored.
  const Iv stored = sample_envelope(sd.depth, s, t, p, Iv(0.0))[0];
  if (!stored.finite()) return either;
  if (z.hi <= stored.lo) return Iv(1);
  if (z.lo > stored.hi) return Iv(0);
  return either;
}

}  // namespace rasterproof::oracles
