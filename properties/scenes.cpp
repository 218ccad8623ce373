#include "properties/scenes.hpp"

#include <cmath>

#include "scene/test_scenes.hpp"

namespace rasterproof::properties {

scene::Scene blank(std::uint32_t w, std::uint32_t h, scene::DepthFormat depth, bool stencil) {
  return scene::test::blank(w, h, depth, stencil, "property");
}

scene::Vec4 clip_at(const scene::Scene& s, double x, double y, double z, double w) {
  return scene::test::at(s, x, y, z, w);
}

scene::Draw& add_triangles(scene::Scene& s, const std::vector<std::array<double, 2>>& pts, scene::Vec4 color,
                           double z) {
  return scene::test::add_triangles(s, pts, color, z);
}

scene::Draw& add_rect(scene::Scene& s, double x0, double y0, double x1, double y1, scene::Vec4 color, double z) {
  return scene::test::add_rect(s, x0, y0, x1, y1, color, z);
}

void additive(scene::Draw& d) {
  scene::Blend b;
  b.color = {scene::BlendFactor::one, scene::BlendFactor::one, scene::BlendOp::add};
  b.alpha = b.color;
  d.state.blend = b;
}

rc::Gen<double> quarter_pixel(int lo, int hi) {
  return rc::gen::map(rc::gen::inRange(lo * 4, hi * 4 + 1), [](int q) { return q / 4.0; });
}

rc::Gen<double> fine_pixel(int lo, int hi) {
  return rc::gen::map(rc::gen::inRange(lo * 256, hi * 256 + 1), [](int q) { return q / 256.0; });
}

double twice_area(const std::vector<std::array<double, 2>>& t) {
  return t[0][0] * (t[1][1] - t[2][1]) + t[1][0] * (t[2][1] - t[0][1]) + t[2][0] * (t[0][1] - t[1][1]);
}

rc::Gen<std::vector<std::array<double, 2>>> triangle_in(int w, int h, double min_area2) {
  return rc::gen::suchThat(
      rc::gen::map(rc::gen::tuple(quarter_pixel(0, w), quarter_pixel(0, h), quarter_pixel(0, w), quarter_pixel(0, h),
                                  quarter_pixel(0, w), quarter_pixel(0, h)),
                   [](const std::tuple<double, double, double, double, double, double>& t) {
                     auto [a, b, c, d, e, f] = t;
                     return std::vector<std::array<double, 2>>{{a, b}, {c, d}, {e, f}};
                   }),
      [min_area2](const std::vector<std::array<double, 2>>& t) { return std::fabs(twice_area(t)) >= min_area2; });
}

}  // namespace rasterproof::properties
