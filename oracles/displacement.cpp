// The displacement oracle (displacement.hpp).
#include "oracles/displacement.hpp"

#include <cmath>

#include "oracles/lighting.hpp"
#include "oracles/texture_envelope.hpp"

namespace rasterproof::oracles {

Iv float_either(Iv v) {
  if (!v.finite()) return v;
  return Iv(double(std::nextafter(float(v.lo), -INFINITY)), double(std::nextafter(float(v.hi), INFINITY)));
}

namespace {

// One shader operation's result, widened by its rounding (either neighbour) and a denormal flush.
Iv rounded(Iv v, const ShaderPrecision& pr) { return widen(v, pr.op_ulps * pr.ulp * v.mag() + pr.flush); }

// The moved position of one vertex, in the vertex shader's order: the height at level 0, the unit
// normal, the offset scale * h * N scaled by w, the sum.
std::array<Iv, 4> moved_vertex(const TextureDraw& td, const scene::Vec4& pos, const scene::Vec3& n,
                               const scene::Vec2& uv, double scale, const PrecisionProfile& p,
                               const ShaderPrecision& pr) {
  std::array<Iv, 4> out{Iv(pos[0]), Iv(pos[1]), Iv(pos[2]), Iv(pos[3])};
  const Iv3 nv{Iv(n[0]), Iv(n[1]), Iv(n[2])};
  if (n[0] == 0 && n[1] == 0 && n[2] == 0) return out;
  const Iv h = sample_envelope(td, Iv(double(uv[0])), Iv(double(uv[1])), p, Iv(0.0))[0];
  const Iv3 N = normalize_iv(nv, pr);
  const Iv k = rounded(rounded(Iv(scale) * h, pr) * Iv(double(pos[3])), pr);
  // A normal whose dot product may underflow in fp32 may leave the vertex in place.
  const double n2 = double(n[0]) * n[0] + double(n[1]) * n[1] + double(n[2]) * n[2];
  const bool may_stay = n2 < 0x1p-100;
  for (std::size_t c = 0; c < 3; ++c) {
    const Iv moved = float_either(rounded(Iv(double(pos[c])) + rounded(k * N[c], pr), pr));
    out[c] = may_stay ? hull(moved, Iv(double(pos[c]))) : moved;
  }
  return out;
}

}  // namespace

ObjectPositions displaced_positions(const scene::Scene& s, const scene::Draw& d, const PrecisionProfile& p) {
  if (!d.displacement) return {};
  const scene::Displacement& m = *d.displacement;
  scene::TextureBinding b;
  b.texture = m.texture;
  b.sampler = m.sampler;
  const std::optional<TextureDraw> td = prepare_texture(s, b);
  const std::size_t n = d.vertices.position.size();
  ObjectPositions out(n);
  const ShaderPrecision pr = shader_precision(p);
  for (std::size_t i = 0; i < n; ++i) {
    if (!td || i >= d.vertices.normal.size() || i >= d.vertices.uv.size()) {
      out[i].fill(Iv::entire());  // the texture cannot be built: anywhere
      continue;
    }
    out[i] = moved_vertex(*td, d.vertices.position[i], d.vertices.normal[i], d.vertices.uv[i], m.scale, p, pr);
  }
  return out;
}

}  // namespace rasterproof::oracles
