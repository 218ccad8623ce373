#include "pipeline/vertex.hpp"

#include <cmath>

namespace rasterproof::pipeline {

VertexOutput run_vertex_stage(const scene::Scene& s, const scene::Draw& d) {
  VertexOutput out;
  const std::size_t n = d.vertices.position.size();
  out.vertices.resize(n);
  const bool object = d.space == scene::Space::object;
  Mat4d m{};
  if (object) m = multiply(camera_matrix(s), d.model ? to_double(*d.model) : scene::identity_d());
  const bool has_color = d.vertices.color.size() == n;
  for (std::size_t i = 0; i < n; ++i) {
    ClipVertex& v = out.vertices[i];
    const scene::Vec4& p = d.vertices.position[i];
    if (object) {
      for (int r = 0; r < 4; ++r) {
        double acc = 0;
        for (int k = 0; k < 4; ++k) acc += m[r][k] * double(p[k]);
        v.position[r] = float(acc);
      }
    } else {
      v.position = p;
    }
    const scene::Vec4 c = has_color ? d.vertices.color[i] : scene::Vec4{1, 1, 1, 1};
    for (int k = 0; k < 4; ++k) v.varyings[kColorVarying + k] = c[k];
  }
  return out;
}

}  // namespace rasterproof::pipeline
