#include "pipeline/setup.hpp"

namespace rasterproof::pipeline {

std::int64_t twice_area(const ScreenVertex& a, const ScreenVertex& b, const ScreenVertex& c) {
  // Differences < 2^30, products < 2^60: exact in int64.
  return (c.x - a.x) * (b.y - a.y) - (b.x - a.x) * (c.y - a.y);
}

__int128 twice_area(const ScreenVertex* v, int n) {
  __int128 sum = 0;
  for (int k = 1; k + 1 < n; ++k) sum += twice_area(v[0], v[k], v[k + 1]);
  return sum;
}

bool is_front_facing(bool area_positive, scene::FrontFace ff) {
  return ff == scene::FrontFace::ccw ? area_positive : !area_positive;
}

bool is_culled(bool front, scene::CullMode cull) {
  switch (cull) {
    case scene::CullMode::none: return false;
    case scene::CullMode::front: return front;
    case scene::CullMode::back: return !front;
    case scene::CullMode::front_and_back: return true;
  }
  return false;
}

bool orient_triangle(const ScreenVertex& a, const ScreenVertex& b, const ScreenVertex& c, bool polygon_positive,
                     TriangleSetup& out) {
  const std::int64_t a2 = twice_area(a, b, c);
  if (a2 == 0 || (a2 > 0) != polygon_positive) return false;
  if (a2 < 0) {  // clockwise on screen: already D > 0
    out.v = {a, b, c};
    out.source = {0, 1, 2};
  } else {
    out.v = {a, c, b};
    out.source = {0, 2, 1};
  }
  out.D = a2 < 0 ? -a2 : a2;
  return true;
}

}  // namespace rasterproof::pipeline
