// The conformant-device options of RenderOptions: varyings interpolated in float
// (binary32_attributes) and colour stored by truncation (truncate_unorm). A constant colour
// 1/255 can come out of float perspective interpolation one ULP low, 0.003921568394, which
// truncation stores as code 0; double arithmetic or round to nearest store 1.
#include <gtest/gtest.h>

#include <cmath>

#include "pipeline/interpolate.hpp"
#include "pipeline/tests/test_util.hpp"

namespace rasterproof::pipeline {
namespace {

using namespace test;

constexpr float kOneCode = 1.0f / 255;  // float(1/255) = 0.0039215688..., above 1/255

// Interpolates the constant kOneCode at weights (i, j, D - i - j) / D with 1/w = 1, 1/3, 1/7.
float interpolate_constant(bool binary32, int i, int j, int D) {
  PrimitiveAttributes p;
  const double inv_w[3] = {1, 1.0 / 3, 1.0 / 7};
  for (int k = 0; k < 3; ++k) {
    p.inv_w[k] = inv_w[k];
    p.var[k][0] = kOneCode;
  }
  InterpolationState st;
  st.varying_count = 1;
  FragmentBatch f;
  f.count = 1;
  f.b[0][0] = double(i) / D, f.b[1][0] = double(j) / D, f.b[2][0] = double(D - i - j) / D;
  select_interpolator(scene::Interpolation::perspective, false, binary32)(st, p, f);
  return f.var[0][0];
}

TEST(Binary32Attributes, AConstantComesOutOneUlpLowWhereDoubleKeepsIt) {
  const float low = std::nextafter(kOneCode, 0.0f);
  int low_count = 0, off_count = 0;
  constexpr int D = 64;
  for (int i = 0; i <= D; ++i)
    for (int j = 0; i + j <= D; ++j) {
      EXPECT_EQ(interpolate_constant(false, i, j, D), kOneCode) << i << ", " << j;
      const float v = interpolate_constant(true, i, j, D);
      low_count += v == low;
      off_count += v != kOneCode;
      EXPECT_LE(std::fabs(v - kOneCode), 2 * (kOneCode - low)) << i << ", " << j;  // within 2 ULP
    }
  EXPECT_GT(low_count, 0);
  EXPECT_LT(off_count, (D + 1) * (D + 2) / 2);  // most weights still give the constant
  EXPECT_LT(double(low) * 255, 1.0);            // so truncation stores 0
}

// A 16 x 16 triangle of colour 1/255 with w = 1, 3, 7: covered pixels hold code 1 unless both
// options are on, and then some hold 0.
int covered_zero_pixels(bool binary32, bool truncate, int* covered) {
  scene::Scene s = make_scene(16, 16);
  const scene::Vec4 c{kOneCode, 0, 0, 1};
  add_draw(s, scene::Topology::triangle_list,
           {at(s, 0.25, 0.25, 0.5, 1), at(s, 15.75, 0.25, 0.5, 3), at(s, 0.25, 15.75, 0.5, 7)}, {c, c, c});
  RenderOptions opt;
  opt.binary32_attributes = binary32;
  opt.truncate_unorm = truncate;
  const image::Framebuffer fb = render(s, opt);
  int zeros = 0;
  *covered = 0;
  for (std::uint32_t y = 0; y < 16; ++y)
    for (std::uint32_t x = 0; x < 16; ++x)
      if (x + y <= 14) {  // centres inside the triangle
        ++*covered;
        const auto p = rgba8(fb, x, y);
        EXPECT_LE(p[0], 1) << x << ", " << y;
        zeros += p[0] == 0;
      }
  return zeros;
}

TEST(Binary32Attributes, TruncationStoresTheOneUlpLowConstantAsZero) {
  int covered = 0;
  EXPECT_EQ(covered_zero_pixels(false, false, &covered), 0);
  EXPECT_EQ(covered_zero_pixels(true, false, &covered), 0);
  EXPECT_EQ(covered_zero_pixels(false, true, &covered), 0);
  const int zeros = covered_zero_pixels(true, true, &covered);
  EXPECT_GT(zeros, 0);
  EXPECT_LT(zeros, covered);
}

}  // namespace
}  // namespace rasterproof::pipeline
