// Lighting equations at single points, against values worked out by hand from the seeds'
// equations (docs/scene-format.md).
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <random>

#include "pipeline/shade.hpp"

using namespace rasterproof;
using namespace rasterproof::pipeline;

namespace {
constexpr double kEps = 1e-12;  // double arithmetic on exact inputs: only rounding noise

scene::Scene scene_with(std::vector<scene::Light> lights, scene::Material m = {}) {
  scene::Scene s;
  s.lights = std::move(lights);
  s.materials["m"] = m;
  return s;
}
scene::Light directional(scene::Vec3 dir, scene::Vec3 color = {1, 1, 1}) {
  scene::Light l;
  l.type = scene::LightType::directional;
  l.direction = dir;
  l.color = color;
  return l;
}
scene::Light ambient(scene::Vec3 color) {
  scene::Light l;
  l.type = scene::LightType::ambient;
  l.color = color;
  return l;
}
scene::Light point(scene::Vec3 pos, std::optional<scene::Vec3> att = std::nullopt) {
  scene::Light l;
  l.type = scene::LightType::point;
  l.position = pos;
  l.attenuation = att;
  return l;
}
scene::Shading shading(scene::Reflection r = scene::Reflection::lambert) {
  scene::Shading sh;
  sh.model = scene::ShadingModel::phong;
  sh.reflection = r;
  sh.material = "m";
  return sh;
}
const Vec3d kUp{0, 0, 1};
const Vec3d kOrigin{0, 0, 0};
}  // namespace

TEST(Shade, AmbientOnly) {
  scene::Material m;
  m.ambient = {0.5f, 1, 0.25f};
  auto s = scene_with({ambient({0.2f, 0.2f, 0.4f})}, m);
  const LightingModel lm = make_lighting_model(s, shading());
  const auto I = shade(lm, kOrigin, kUp, {0.5, 1, 0.25}, {1, 1, 1});
  EXPECT_NEAR(I[0], 0.5 * 0.2f, kEps);
  EXPECT_NEAR(I[1], 1.0 * 0.2f, kEps);
  EXPECT_NEAR(I[2], 0.25 * 0.4f, kEps);
}

TEST(Shade, LambertOfAFlatQuad) {
  // Light travelling straight down onto an upward quad: N.L = 1; I = 0.1 + 0.8.
  auto s = scene_with({ambient({0.1f, 0.1f, 0.1f}), directional({0, 0, -1})});
  const LightingModel lm = make_lighting_model(s, shading());
  const auto I = shade(lm, kOrigin, kUp, {1, 1, 1}, {0.8, 0.8, 0.8});
  EXPECT_NEAR(I[0], double(0.1f) + 0.8, kEps);
  // At 60 degrees from the normal: N.L = cos 60 = 1/2.
  auto s60 = scene_with({directional({0, -std::sqrt(3.0f) / 2, -0.5f})});
  const auto I60 = shade(make_lighting_model(s60, shading()), kOrigin, kUp, {0, 0, 0}, {0.8, 0.8, 0.8});
  EXPECT_NEAR(I60[0], 0.4, 1e-7);  // the direction is a float: cos within float precision
  // Grazing and behind: no diffuse.
  auto sb = scene_with({directional({0, 0, 1})});
  EXPECT_EQ(shade(make_lighting_model(sb, shading()), kOrigin, kUp, {0, 0, 0}, {1, 1, 1})[0], 0.0);
  auto sg = scene_with({directional({1, 0, 0})});
  EXPECT_EQ(shade(make_lighting_model(sg, shading()), kOrigin, kUp, {0, 0, 0}, {1, 1, 1})[0], 0.0);
}

TEST(Shade, ColoredLightsAreSummedPerChannel) {
  auto s = scene_with({directional({0, 0, -1}, {1, 0, 0}), directional({0, 0, -1}, {0, 0.5f, 0})});
  const auto I = shade(make_lighting_model(s, shading()), kOrigin, kUp, {0, 0, 0}, {0.8, 0.6, 1});
  EXPECT_NEAR(I[0], 0.8, kEps);
  EXPECT_NEAR(I[1], 0.3, kEps);
  EXPECT_NEAR(I[2], 0.0, kEps);
}

TEST(Shade, PointLightAttenuation) {
  // Light 2 above the point: d = 2; [1, 0, 1] gives 1 / (1 + 4) = 0.2.
  auto s = scene_with({point({0, 0, 2}, scene::Vec3{1, 0, 1})});
  EXPECT_NEAR(shade(make_lighting_model(s, shading()), kOrigin, kUp, {0, 0, 0}, {1, 1, 1})[0], 0.2, kEps);
  // [0, 0, 1]: 1/d^2 = 1/4; [0.5, 0, 0]: 1/0.5 = 2 capped at 1.
  auto s2 = scene_with({point({0, 0, 2}, scene::Vec3{0, 0, 1})});
  EXPECT_NEAR(shade(make_lighting_model(s2, shading()), kOrigin, kUp, {0, 0, 0}, {1, 1, 1})[0], 0.25, kEps);
  auto s3 = scene_with({point({0, 0, 2}, scene::Vec3{0.5f, 0, 0})});
  EXPECT_NEAR(shade(make_lighting_model(s3, shading()), kOrigin, kUp, {0, 0, 0}, {1, 1, 1})[0], 1.0, kEps);
  // No attenuation block: f_att = 1.
  auto s4 = scene_with({point({0, 0, 2})});
  EXPECT_NEAR(shade(make_lighting_model(s4, shading()), kOrigin, kUp, {0, 0, 0}, {0.5, 0.5, 0.5})[0], 0.5, kEps);
  // Fault attenuation-ignored: as if absent.
  LightingFaults f;
  f.attenuation_ignored = true;
  EXPECT_NEAR(shade(make_lighting_model(s, shading(), f), kOrigin, kUp, {0, 0, 0}, {1, 1, 1})[0], 1.0, kEps);
}

TEST(Shade, PhongHighlightAtShininess1_8_64) {
  // L at 45 degrees in the x-z plane, non-local viewer V = (0,0,1): R = (-s45, 0, c45),
  // R.V = 1/sqrt 2, so (R.V)^n = 2^(-n/2): 0.7071, 1/16, 2^-32.
  scene::Material m;
  m.diffuse = {0, 0, 0};
  m.specular = {1, 1, 1};
  const float c = float(std::sqrt(0.5));
  for (auto [n, expect] : {std::pair{1.0f, std::sqrt(0.5)}, {8.0f, 1.0 / 16}, {64.0f, std::ldexp(1.0, -32)}}) {
    m.shininess = n;
    auto s = scene_with({directional({-c, 0, -c})}, m);
    const auto I = shade(make_lighting_model(s, shading(scene::Reflection::phong)), kOrigin, kUp, {0, 0, 0}, {0, 0, 0});
    EXPECT_NEAR(I[0], expect, expect * 1e-6) << "n = " << n;
  }
}

TEST(Shade, BlinnPhongHalfVector) {
  // Same light: H = normalize(L + V) is 22.5 degrees off N: (N.H)^8 = cos^8(22.5) =
  // ((1 + cos 45) / 2)^4.
  scene::Material m;
  m.diffuse = {0, 0, 0};
  m.specular = {1, 1, 1};
  m.shininess = 8;
  const float c = float(std::sqrt(0.5));
  auto s = scene_with({directional({-c, 0, -c})}, m);
  const double expect = std::pow((1 + std::sqrt(0.5)) / 2, 4);
  EXPECT_NEAR(
      shade(make_lighting_model(s, shading(scene::Reflection::blinn_phong)), kOrigin, kUp, {0, 0, 0}, {0, 0, 0})[0],
      expect, 1e-6);
  // Fault blinn-unnormalized-h: N.(L+V) = 1 + cos 45 > 1, its 8th power saturates.
  LightingFaults f;
  f.blinn_unnormalized_h = true;
  EXPECT_EQ(
      shade(make_lighting_model(s, shading(scene::Reflection::blinn_phong), f), kOrigin, kUp, {0, 0, 0}, {0, 0, 0})[0],
      1.0);
  // Phong and Blinn-Phong agree where R.V and N.H coincide: light at the eye, along N.
  auto s0 = scene_with({directional({0, 0, -1})}, m);
  EXPECT_NEAR(
      shade(make_lighting_model(s0, shading(scene::Reflection::phong)), kOrigin, kUp, {0, 0, 0}, {0, 0, 0})[0],
      shade(make_lighting_model(s0, shading(scene::Reflection::blinn_phong)), kOrigin, kUp, {0, 0, 0}, {0, 0, 0})[0],
      kEps);
}

TEST(Shade, SpecularOnlyWhereNDotLPositive) {
  // L = (0.8, 0, -0.6) is below the surface (N.L = -0.6); with V = (0,0,1), H = normalize(L+V)
  // = (0.894, 0, 0.447) still has N.H > 0, so only the N.L guard keeps specular at 0.
  scene::Material m;
  m.diffuse = {0, 0, 0};
  m.specular = {1, 1, 1};
  m.shininess = 1;
  auto s = scene_with({directional({-0.8f, 0, 0.6f})}, m);
  EXPECT_EQ(
      shade(make_lighting_model(s, shading(scene::Reflection::blinn_phong)), kOrigin, kUp, {0, 0, 0}, {0, 0, 0})[0],
      0.0);
  LightingFaults f;
  f.specular_no_ndotl_guard = true;
  EXPECT_NEAR(
      shade(make_lighting_model(s, shading(scene::Reflection::blinn_phong), f), kOrigin, kUp, {0, 0, 0}, {0, 0, 0})[0],
      0.4 / std::sqrt(0.8), 1e-6);  // N.H = 0.4 / |(0.8, 0, 0.4)|
}

TEST(Shade, SpotCone) {
  scene::Light l;
  l.type = scene::LightType::spot;
  l.position = {0, 0, 2};
  l.direction = {0, 0, -1};
  l.exponent = 2;
  l.cutoff_deg = 30;
  auto s = scene_with({l});
  const LightingModel lm = make_lighting_model(s, shading());
  // Straight below: -L.D = 1.
  EXPECT_NEAR(shade(lm, kOrigin, kUp, {0, 0, 0}, {1, 1, 1})[0], 1.0, kEps);
  // 20 degrees off the axis: (cos 20)^2 times N.L = cos 20.
  const double d20 = 20 * std::acos(-1.0) / 180;
  const Vec3d p{2 * std::tan(d20), 0, 0};
  EXPECT_NEAR(shade(lm, p, kUp, {0, 0, 0}, {1, 1, 1})[0], std::pow(std::cos(d20), 3), 1e-12);
  // 45 degrees: outside the 30-degree cone.
  EXPECT_EQ(shade(lm, {2, 0, 0}, kUp, {0, 0, 0}, {1, 1, 1})[0], 0.0);
  // Fault spot-exponent-ignored: inside the cone the factor is 1, so only N.L remains.
  LightingFaults f;
  f.spot_exponent_ignored = true;
  EXPECT_NEAR(shade(make_lighting_model(s, shading(), f), p, kUp, {0, 0, 0}, {1, 1, 1})[0], std::cos(d20), 1e-12);
}

TEST(Shade, ResultIsClampedToOne) {
  auto s = scene_with({directional({0, 0, -1}, {5, 5, 5})});
  EXPECT_EQ(shade(make_lighting_model(s, shading()), kOrigin, kUp, {0, 0, 0}, {1, 1, 1})[0], 1.0);
}

TEST(Shade, NormalMatrixIsInverseTranspose) {
  // model = scale(2, 1, 1): normals scale by (1/2, 1, 1).
  scene::Mat4 model = scene::kIdentity;
  model[0][0] = 2;
  const Mat3d n = normal_matrix(model);
  EXPECT_DOUBLE_EQ(n[0][0], 0.5);
  EXPECT_DOUBLE_EQ(n[1][1], 1);
  const Vec3d t = normalize(transform(n, {1, 1, 0}));
  EXPECT_NEAR(t[0], 0.5 / std::sqrt(1.25), kEps);
  // A shear: the normal of the sheared plane stays perpendicular to its tangents.
  scene::Mat4 shear = scene::kIdentity;
  shear[0][1] = 1;  // x' = x + y
  const Mat3d ns = normal_matrix(shear);
  const Vec3d nz = transform(ns, {0, 1, 0});  // normal of the plane y = 0... tangent (1,0,0)
  const Vec3d tangent = transform(upper3x3(shear), {1, 0, 0});
  EXPECT_NEAR(dot(nz, tangent), 0.0, kEps);
}

TEST(Shade, AveragedNormalsOfAFold) {
  // Two triangles folded along the y axis: faces facing +z and +x share vertices 1 and 2.
  const std::vector<Vec3d> p{{-1, 0, 0}, {0, 0, 0}, {0, 1, 0}, {0, 0, -1}};
  const std::vector<std::array<std::uint32_t, 3>> tris{{0, 1, 2}, {1, 3, 2}};
  const auto n = average_normals(p, tris);
  EXPECT_NEAR(n[0][2], 1.0, kEps);             // only the +z face
  EXPECT_NEAR(n[3][0], 1.0, kEps);             // only the +x face
  EXPECT_NEAR(n[1][0], std::sqrt(0.5), kEps);  // (1, 0, 1) / sqrt 2
  EXPECT_NEAR(n[1][2], std::sqrt(0.5), kEps);
}

// shade_float (the specular power bracketed, std::pow only where the bracket leaves the float
// open) gives float(shade(...)) bit for bit: random lights of every type, both reflections,
// integer and fractional shininess, local and non-local viewers, the lighting faults.
TEST(Shade, ShadeFloatIsTheFloatOfShade) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<float> unit(0, 1), sym(-1, 1);
  const float shininess[] = {2, 3, 5, 8, 16, 17, 32, 64, 100, 128, 1000, 1024, 1025, 1, 0.5f, 7.25f, 0};
  int evaluations = 0;
  for (int config = 0; config < 400; ++config) {
    std::vector<scene::Light> lights{ambient({0.2f * unit(rng), 0.2f * unit(rng), 0.2f * unit(rng)})};
    for (int i = 0; i < 1 + config % 3; ++i) {
      scene::Light l;
      l.type = i == 0 ? scene::LightType::point : i == 1 ? scene::LightType::directional : scene::LightType::spot;
      l.position = {2 * sym(rng), 2 * sym(rng), 1 + unit(rng)};
      l.direction = {sym(rng), sym(rng), -1};
      l.color = {unit(rng), unit(rng), config % 7 == 0 ? -unit(rng) : unit(rng)};  // a negative channel: no bracket
      if (config % 4 == 1) l.attenuation = scene::Vec3{1, unit(rng), unit(rng)};
      l.exponent = 4 * unit(rng);
      l.cutoff_deg = 20 + 60 * unit(rng);
      lights.push_back(l);
    }
    scene::Material m{{0.1f, 0.1f, 0.1f},
                      {unit(rng), unit(rng), unit(rng)},
                      {unit(rng), config % 5 == 0 ? 0.0f : unit(rng), unit(rng)},
                      shininess[config % std::size(shininess)],
                      1};
    scene::Scene s = scene_with(lights, m);
    if (config % 2) s.camera = scene::Camera{scene::LookAt{}, scene::Perspective{}};
    const scene::Reflection reflection = config % 3 == 0 ? scene::Reflection::phong : scene::Reflection::blinn_phong;
    LightingFaults faults;
    faults.blinn_unnormalized_h = config % 11 == 3;
    faults.specular_no_ndotl_guard = config % 13 == 4;
    const LightingModel lm =
        make_lighting_model(s, scene::Shading{scene::ShadingModel::phong, reflection, "m", {}}, faults);
    for (int i = 0; i < 500; ++i, ++evaluations) {
      const Vec3d P{sym(rng), sym(rng), 0.2 * sym(rng)};
      const Vec3d N = normalize({0.5 * sym(rng), 0.5 * sym(rng), 1});
      const Vec3d k{unit(rng), unit(rng), unit(rng)};
      const std::array<double, 3> I = shade(lm, P, N, k, k);
      const std::array<float, 3> F = shade_float(lm, P, N, k, k);
      for (int c = 0; c < 3; ++c)
        ASSERT_EQ(std::bit_cast<std::uint32_t>(F[c]), std::bit_cast<std::uint32_t>(float(I[c])))
            << "config " << config << " sample " << i << " channel " << c;
    }
  }
  EXPECT_EQ(evaluations, 200000);
}

// The bracket holds std::pow for every integer power it takes, and is an interval only there.
TEST(Shade, SpecularPowerBoundsHoldStdPow) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(0, 1);
  int intervals = 0;
  for (int i = 0; i < 400000; ++i) {
    const double x = i % 3 == 0 ? 1 - std::ldexp(unit(rng), -20) : unit(rng);  // near 1, where x^n is largest
    const double n = i % 101 == 0 ? 1024.5 : double(2 + i % 1023);
    const double p = std::pow(x, n);
    const PowerBounds b = specular_power_bounds(x, n);
    ASSERT_LE(b.lo, p) << x << "^" << n;
    ASSERT_GE(b.hi, p) << x << "^" << n;
    if (b.lo != b.hi) {
      ++intervals;
      EXPECT_LE(b.hi - b.lo, (4 * n + 40) * 0x1p-53 * p) << x << "^" << n;
    }
  }
  EXPECT_GT(intervals, 300000);
  for (double x : {0.0, -0.0, 1.0, 1.5}) {
    const PowerBounds b = specular_power_bounds(x, 16);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(b.lo), std::bit_cast<std::uint64_t>(std::pow(x, 16.0))) << x;
    EXPECT_EQ(b.lo, b.hi);
  }
}
