#include "pipeline/assemble.hpp"

namespace rasterproof::pipeline {

std::vector<Primitive> assemble(scene::Topology t, std::size_t vertex_count,
                                const std::optional<std::vector<std::uint32_t>>& indices, scene::ProvokingVertex pv) {
  using scene::Topology;
  const std::size_t n = indices ? indices->size() : vertex_count;
  const std::size_t count = scene::primitive_count(t, n);
  const bool last = pv == scene::ProvokingVertex::last;
  auto ref = [&](std::size_t i) -> std::uint32_t { return indices ? (*indices)[i] : static_cast<std::uint32_t>(i); };
  std::vector<Primitive> out;
  out.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    std::array<std::size_t, 3> r{};  // positions in the reference stream
    std::size_t prov = 0;
    std::uint8_t k = 3;
    switch (t) {
      case Topology::point_list: r = {i, 0, 0}, prov = i, k = 1; break;
      case Topology::line_list: r = {2 * i, 2 * i + 1, 0}, prov = last ? 2 * i + 1 : 2 * i, k = 2; break;
      case Topology::line_strip: r = {i, i + 1, 0}, prov = last ? i + 1 : i, k = 2; break;
      case Topology::triangle_list: r = {3 * i, 3 * i + 1, 3 * i + 2}, prov = last ? 3 * i + 2 : 3 * i; break;
      case Topology::triangle_strip: r = {i, i + 1 + i % 2, i + 2 - i % 2}, prov = last ? i + 2 : i; break;
      case Topology::triangle_fan: r = {i + 1, i + 2, 0}, prov = last ? i + 2 : i + 1; break;
    }
    Primitive p;
    p.count = k;
    bool ok = true;
    for (int j = 0; j < k; ++j) {
      p.v[j] = ref(r[j]);
      ok = ok && p.v[j] < vertex_count;
    }
    p.provoking = ref(prov);
    if (ok) out.push_back(p);
  }
  return out;
}

}  // namespace rasterproof::pipeline
