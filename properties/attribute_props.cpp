// Interpolation, shading and texturing properties.
#include <algorithm>
#include <cmath>

#include "properties/harness.hpp"
#include "properties/props.hpp"
#include "properties/scenes.hpp"

namespace rasterproof::properties {

namespace {

using scene::LightType;
using scene::Reflection;
using scene::ShadingModel;

// Tolerances. Vulkan fixes the interpolation and lighting formulas but not their precision
// (docs/spec-rules.md §3, §9): these budgets, in LSB of an 8-bit channel, are the project's, documented
// in docs/tolerances.md and measured against lavapipe.
constexpr int kInterpolationLsb = 2;  // perspective-correct attribute at a pixel centre
constexpr int kShadingLsb = 2;        // a lit colour from float32 shader arithmetic
constexpr int kSubTexelBits = 8;      // subTexelPrecisionBits (limits.adoc; reference, lavapipe: 8)

int code(double v) { return int(std::floor(std::clamp(v, 0.0, 1.0) * 255 + 0.5)); }
int red(const image::Framebuffer& fb, std::uint32_t x, std::uint32_t y) { return rgba8_at(fb, x, y)[0]; }

// ---- interpolation ----

void flat_takes_the_provoking_vertex(targets::Target& t) {
  const auto tri = *triangle_in(16, 16, 16);
  scene::Scene s = blank(16, 16);
  scene::Draw& d = add_triangles(s, tri, {1, 0, 0, 1});
  d.vertices.color = {{1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1}};
  d.state.interpolation = scene::Interpolation::flat;
  record_case("interpolation-flat-provoking-vertex", s);
  const image::Framebuffer fb = render_case(t, s);
  for (std::uint32_t y = 0; y < 16; ++y)
    for (std::uint32_t x = 0; x < 16; ++x) {
      const auto p = rgba8_at(fb, x, y);
      RC_ASSERT(p[1] == 0 && p[2] == 0);  // only the first vertex's red (provoking: first)
    }
}

// A triangle of constant colour code k (red k/255) with w from 1 to 8 at its vertices.
struct ConstantCase {
  scene::Scene scene;
  int k = 0;
};
ConstantCase constant_triangle(const char* property) {
  const auto tri = *triangle_in(16, 16, 16);
  ConstantCase c;
  c.k = *rc::gen::inRange(0, 256);
  c.scene = blank(16, 16);
  scene::Draw& d = add_triangles(c.scene, tri, {float(c.k) / 255.0f, 0, 0, 1});
  const float w[3] = {1.0f, float(*rc::gen::inRange(1, 9)), float(*rc::gen::inRange(1, 9))};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) d.vertices.position[i][j] *= w[i];
  record_case(property, c.scene);
  return c;
}

// The reference's law: interpolation in double, rounded once to float, returns the constant,
// and round to nearest stores code k at every covered pixel.
void constant_attribute_stays_exact(targets::Target& t) {
  const ConstantCase c = constant_triangle("interpolation-constant-exact");
  const image::Framebuffer fb = render_case(t, c.scene);
  for (std::uint32_t y = 0; y < 16; ++y)
    for (std::uint32_t x = 0; x < 16; ++x)
      if (rgba8_at(fb, x, y)[3] == 255 && (red(fb, x, y) != 0 || c.k == 0)) RC_ASSERT(red(fb, x, y) == c.k);
}

// The spec's law: the perspective formula of equal values is that value, within the profile's
// interpolation budget and UNORM conversion (either neighbour on the spec profile): the oracle's
// envelope judges the image. A case that is permitted but not the reference's image (the exact
// codes) is tagged.
void constant_attribute_in_envelope(targets::Target& t) {
  const ConstantCase c = constant_triangle("interpolation-constant-in-envelope");
  const image::Framebuffer fb = render_case(t, c.scene);
  assert_permitted(t, c.scene, fb, "constant colour code " + std::to_string(c.k));
  if (fb.color8 != targets::ReferenceTarget().render(c.scene).fb.color8) RC_TAG("permitted, not the exact code");
}

// Perspective-correct interpolation: f = sum(b_k f_k / w_k) / sum(b_k / w_k) with the window
// barycentrics b_k (primsrast.adoc §Basic Polygon Rasterization), checked at pixel centres at
// least one pixel inside the triangle.
void perspective_correct(targets::Target& t) {
  const auto tri = *triangle_in(32, 32, 120);
  scene::Scene s = blank(32, 32);
  scene::Draw& d = add_triangles(s, tri, {0, 0, 0, 1});
  const double w[3] = {1, double(*rc::gen::inRange(1, 5)), double(*rc::gen::inRange(1, 5))};
  const double f[3] = {0, 1, double(*rc::gen::inRange(0, 2))};
  for (int i = 0; i < 3; ++i) {
    d.vertices.position[i] = clip_at(s, tri[i][0], tri[i][1], 0.5, w[i]);
    d.vertices.color[i] = {float(f[i]), 0, 0, 1};
  }
  record_case("interpolation-perspective-correct", s);
  const image::Framebuffer fb = render_case(t, s);
  const double A = twice_area(tri);
  for (std::uint32_t y = 0; y < 32; ++y)
    for (std::uint32_t x = 0; x < 32; ++x) {
      const double px = x + 0.5, py = y + 0.5;
      double b[3];
      bool deep = true;
      for (int k = 0; k < 3; ++k) {
        const auto& p1 = tri[(k + 1) % 3];
        const auto& p2 = tri[(k + 2) % 3];
        b[k] = (p1[0] * (p2[1] - py) + p2[0] * (py - p1[1]) + px * (p1[1] - p2[1])) / A;
        const double len = std::hypot(p2[0] - p1[0], p2[1] - p1[1]);
        deep = deep && b[k] * std::fabs(A) / len >= 1.0;  // distance to edge k in pixels
      }
      if (!deep) continue;
      double num = 0, den = 0;
      for (int k = 0; k < 3; ++k) num += b[k] * f[k] / w[k], den += b[k] / w[k];
      RC_ASSERT(std::abs(red(fb, x, y) - code(num / den)) <= kInterpolationLsb);
    }
}

// With w = 1 at every vertex perspective-correct and linear interpolation are the same function.
void w1_perspective_equals_linear(targets::Target& t) {
  const auto tri = *triangle_in(16, 16, 16);
  auto img = [&](scene::Interpolation mode) {
    scene::Scene s = blank(16, 16);
    scene::Draw& d = add_triangles(s, tri, {0, 0, 0, 1});
    d.vertices.color = {{1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1}};
    d.state.interpolation = mode;
    record_case("interpolation-w1-perspective-equals-linear", s);
    return render_case(t, s);
  };
  const image::Framebuffer a = img(scene::Interpolation::perspective), b = img(scene::Interpolation::noperspective);
  for (std::uint32_t y = 0; y < 16; ++y)
    for (std::uint32_t x = 0; x < 16; ++x)
      for (int c = 0; c < 3; ++c) RC_ASSERT(std::abs(rgba8_at(a, x, y)[c] - rgba8_at(b, x, y)[c]) <= 1);
}

// ---- shading ----

// A 32x32 clip quad whose world position is its clip (x, y) at z = 0, normal +z, uv 0..1.
scene::Draw& lit_quad(scene::Scene& s, ShadingModel m, Reflection r = Reflection::lambert) {
  scene::Draw& d = add_triangles(s,
                                 {{0, 0},
                                  {double(s.framebuffer.width), 0},
                                  {double(s.framebuffer.width), double(s.framebuffer.height)},
                                  {0, 0},
                                  {double(s.framebuffer.width), double(s.framebuffer.height)},
                                  {0, double(s.framebuffer.height)}},
                                 {1, 1, 1, 1});
  d.vertices.color.clear();
  d.vertices.world_position = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
  d.vertices.normal.assign(6, {0, 0, 1});
  d.vertices.uv = {{0, 0}, {1, 0}, {1, 1}, {0, 0}, {1, 1}, {0, 1}};
  d.shading = scene::Shading{m, r, "m", scene::NormalSource::given};
  return d;
}

scene::Light make_light(LightType type, scene::Vec3 color = {1, 1, 1}) {
  scene::Light l;
  l.type = type;
  l.color = color;
  return l;
}

scene::Material mat(scene::Vec3 ka, scene::Vec3 kd, scene::Vec3 ks = {0, 0, 0}, float n = 1) {
  return scene::Material{ka, kd, ks, n, 1};
}

// World position of pixel (x, y)'s centre on lit_quad.
std::array<double, 3> world_at(const scene::Scene& s, std::uint32_t x, std::uint32_t y) {
  return {2 * (x + 0.5) / s.framebuffer.width - 1, 2 * (y + 0.5) / s.framebuffer.height - 1, 0};
}

void zero_light_is_ambient_only(targets::Target& t) {
  const float ia = float(*rc::gen::inRange(0, 256)) / 255.0f;
  const float ka = float(*rc::gen::inRange(0, 256)) / 255.0f;
  scene::Scene s = blank(8, 8);
  s.lights = {make_light(LightType::ambient, {ia, ia, ia}),
              make_light(*rc::gen::element(LightType::directional, LightType::point), {0, 0, 0})};
  s.lights[1].position = {0, 0, 1};
  s.materials["m"] = mat({ka, ka, ka}, {1, 1, 1}, {1, 1, 1}, 8);
  lit_quad(s, *rc::gen::element(ShadingModel::flat, ShadingModel::gouraud, ShadingModel::phong));
  record_case("shading-zero-light-ambient-only", s);
  RC_ASSERT(std::abs(red(render_case(t, s), 3, 4) - code(double(ka) * ia)) <= 1);
}

void kd_zero_has_no_diffuse(targets::Target& t) {
  scene::Scene s = blank(8, 8);
  scene::Light l = make_light(LightType::directional);
  l.direction = {float(*rc::gen::inRange(-3, 4)) / 4, float(*rc::gen::inRange(-3, 4)) / 4, -1};
  s.lights = {l};
  s.materials["m"] = mat({1, 1, 1}, {0, 0, 0});
  lit_quad(s, *rc::gen::element(ShadingModel::flat, ShadingModel::gouraud, ShadingModel::phong));
  record_case("shading-kd-zero-no-diffuse", s);
  const image::Framebuffer fb = render_case(t, s);
  for (std::uint32_t y = 0; y < 8; ++y)
    for (std::uint32_t x = 0; x < 8; ++x) RC_ASSERT(red(fb, x, y) == 0);
}

// Point light above the quad, Phong shading: the per-pixel value of the seeds' equation.
void point_light_per_pixel(targets::Target& t) {
  const float h = float(*rc::gen::inRange(1, 9)) / 8;
  const bool attenuated = *rc::gen::arbitrary<bool>();
  const float c1 = float(*rc::gen::inRange(1, 5));
  scene::Scene s = blank(32, 32);
  scene::Light l = make_light(LightType::point);
  l.position = {0, 0, h};
  if (attenuated) l.attenuation = scene::Vec3{c1, 0, 1};
  s.lights = {l};
  s.materials["m"] = mat({0, 0, 0}, {1, 1, 1});
  lit_quad(s, ShadingModel::phong);
  record_case("shading-point-light-per-pixel", s);
  const image::Framebuffer fb = render_case(t, s);
  for (std::uint32_t y = 1; y < 32; y += 5)
    for (std::uint32_t x = 1; x < 32; x += 3) {
      const auto P = world_at(s, x, y);
      const double dx = -P[0], dy = -P[1], dz = h;
      const double d = std::sqrt(dx * dx + dy * dy + dz * dz);
      const double f = attenuated ? std::min(1.0, 1.0 / (c1 + d * d)) : 1.0;
      RC_ASSERT(std::abs(red(fb, x, y) - code(f * dz / d)) <= kShadingLsb);
    }
}

// Spot light: the cone factor max(-L.D, 0)^e inside the cone, 0 outside.
void spot_factor(targets::Target& t) {
  const float e = float(*rc::gen::inRange(0, 17));
  const float cutoff = float(*rc::gen::inRange(10, 80));
  scene::Scene s = blank(32, 32);
  scene::Light l = make_light(LightType::spot);
  l.position = {0, 0, 1};
  l.direction = {0, 0, -1};
  l.exponent = e;
  l.cutoff_deg = cutoff;
  s.lights = {l};
  s.materials["m"] = mat({0, 0, 0}, {1, 1, 1});
  lit_quad(s, ShadingModel::phong);
  record_case("shading-spot-factor", s);
  const image::Framebuffer fb = render_case(t, s);
  const double cos_cut = std::cos(double(cutoff) * std::acos(-1.0) / 180);
  for (std::uint32_t y = 2; y < 32; y += 7)
    for (std::uint32_t x = 1; x < 32; x += 2) {
      const auto P = world_at(s, x, y);
      const double d = std::sqrt(P[0] * P[0] + P[1] * P[1] + 1);
      const double c = 1 / d;                       // -L.D = N.L
      if (std::fabs(c - cos_cut) < 2e-3) continue;  // at the cone's edge either side is fine
      const double want = c >= cos_cut ? std::pow(c, e) * c : 0.0;
      RC_ASSERT(std::abs(red(fb, x, y) - code(want)) <= kShadingLsb);
    }
}

// Blinn-Phong with a directional light and the non-local viewer V = (0,0,1): every pixel of the
// quad is k_s max(N.H, 0)^n where N.L > 0, and 0 where the light is below the surface.
void blinn_phong_highlight(targets::Target& t) {
  const float lx = float(*rc::gen::inRange(-8, 9)) / 8, lz = float(*rc::gen::inRange(-8, 9)) / 8;
  RC_PRE(lx != 0 || lz != 0);
  const float n = float(*rc::gen::element(1, 2, 8, 32));
  scene::Scene s = blank(8, 8);
  scene::Light l = make_light(LightType::directional);
  l.direction = {-lx, 0, -lz};
  s.lights = {l};
  s.materials["m"] = mat({0, 0, 0}, {0, 0, 0}, {1, 1, 1}, n);
  lit_quad(s, ShadingModel::phong, Reflection::blinn_phong);
  record_case("shading-blinn-phong-highlight", s);
  const double len = std::hypot(double(lx), double(lz));
  const double L[3] = {lx / len, 0, lz / len};
  const double h[3] = {L[0], 0, L[2] + 1};
  const double hl = std::sqrt(h[0] * h[0] + h[2] * h[2]);
  const double want = L[2] > 0 && hl > 0 ? std::pow(std::max(h[2] / hl, 0.0), n) : 0.0;
  if (L[2] > 0 && L[2] < 1e-6) return;
  RC_ASSERT(std::abs(red(render_case(t, s), 4, 4) - code(want)) <= kShadingLsb);
}

// Lighting does not depend on where the model transform is applied: a draw with model M equals
// the same mesh pre-transformed, with normals by the inverse transpose (vertexpostproc: lighting
// in world space; the normal matrix keeps normals perpendicular to the surface).
void model_transform_equivalence(targets::Target& t) {
  const float a = float(*rc::gen::inRange(-4, 5)) / 16;  // plane z = a x + 0.5 (z in [0.1, 0.9])
  const float sx = float(*rc::gen::inRange(1, 5)) / 2;
  const float lx = float(*rc::gen::inRange(-4, 5)) / 4;
  auto make = [&](bool pre) {
    scene::Scene s = blank(16, 16);
    scene::Light l = make_light(LightType::directional);
    l.direction = {-lx, 0, -1};
    s.lights = {l};
    s.materials["m"] = mat({0, 0, 0}, {1, 1, 1});
    scene::Draw d;
    d.space = scene::Space::object;
    const float x0 = -0.5f / sx * 1.6f, x1 = 0.5f / sx * 1.6f;
    for (auto [x, y] : {std::pair{x0, -0.8f}, {x1, -0.8f}, {x1, 0.8f}, {x0, -0.8f}, {x1, 0.8f}, {x0, 0.8f}}) {
      if (pre)
        d.vertices.position.push_back({sx * x, y, a * x + 0.5f, 1});
      else
        d.vertices.position.push_back({x, y, a * x + 0.5f, 1});
      if (pre)
        d.vertices.normal.push_back({-a / sx, 0, 1});
      else
        d.vertices.normal.push_back({-a, 0, 1});
    }
    if (!pre) {
      scene::Mat4 m = scene::kIdentity;
      m[0][0] = sx;
      d.model = m;
    }
    d.shading = scene::Shading{ShadingModel::gouraud, Reflection::lambert, "m", scene::NormalSource::given};
    s.draws.push_back(d);
    record_case("shading-model-transform-equivalence", s);
    return render_case(t, s);
  };
  const image::Framebuffer a1 = make(false), a2 = make(true);
  for (std::uint32_t y = 0; y < 16; ++y)
    for (std::uint32_t x = 0; x < 16; ++x) RC_ASSERT(std::abs(red(a1, x, y) - red(a2, x, y)) <= 1);
}

// ---- texturing ----

scene::Draw& tex_quad(scene::Scene& s, scene::Texture tex, scene::Sampler sm, double s0, double s1, double t0 = 0,
                      double t1 = 1) {
  scene::Draw& d = lit_quad(s, ShadingModel::unlit);
  d.shading.reset();
  d.vertices.world_position.clear();
  d.vertices.normal.clear();
  d.vertices.uv = {{float(s0), float(t0)}, {float(s1), float(t0)}, {float(s1), float(t1)},
                   {float(s0), float(t0)}, {float(s1), float(t1)}, {float(s0), float(t1)}};
  s.textures["t"] = std::move(tex);
  s.samplers["s"] = sm;
  d.texture = scene::TextureBinding{"t", "s", scene::TextureFunction::replace, {}};
  return d;
}

scene::Texture ids(std::uint32_t w, std::uint32_t h, bool mips = false) {
  scene::Texture t;
  t.width = w;
  t.height = h;
  t.source = scene::TexelIds{};
  t.mipmaps = mips ? scene::MipmapSource::generate : scene::MipmapSource::none;
  return t;
}

scene::Sampler sampler(scene::AddressMode a, scene::Filter f = scene::Filter::nearest) {
  scene::Sampler sm;
  sm.address = {a, a};
  sm.mag = sm.min = f;
  return sm;
}

// texel_ids decoded from an rgba8 pixel: (x, y, level), -1 x when it is not a texel id.
std::array<int, 3> texel_of(const image::Framebuffer& fb, std::uint32_t x, std::uint32_t y) {
  const auto p = rgba8_at(fb, x, y);
  if (p[3] != 255) return {-1, -1, -1};
  return {p[0] + 256 * ((p[2] >> 2) & 3), p[1] + 256 * (p[2] & 3), p[2] >> 4};
}

void nearest_returns_the_exact_texel(targets::Target& t) {
  const std::uint32_t w = *rc::gen::element(4u, 8u, 16u);
  const int k = *rc::gen::inRange(-3, 4);  // repeat is periodic by the texture size
  scene::Scene s = blank(w, w);
  tex_quad(s, ids(w, w), sampler(scene::AddressMode::repeat), k, k + 1, -k, -k + 1);
  record_case("texture-nearest-exact-texel-repeat-periodic", s);
  const image::Framebuffer fb = render_case(t, s);
  for (std::uint32_t y = 0; y < w; ++y)
    for (std::uint32_t x = 0; x < w; ++x) RC_ASSERT((texel_of(fb, x, y) == std::array<int, 3>{int(x), int(y), 0}));
}

void mirrored_is_symmetric(targets::Target& t) {
  const std::uint32_t w = *rc::gen::element(4u, 8u, 16u);
  const auto mode = *rc::gen::element(scene::AddressMode::mirrored_repeat, scene::AddressMode::mirror_clamp_to_edge);
  scene::Scene a = blank(w, 1), b = blank(w, 1);
  tex_quad(a, ids(w, 1), sampler(mode), -1, 0);
  tex_quad(b, ids(w, 1), sampler(mode), 0, 1);
  record_case("texture-mirrored-symmetric", a);
  const image::Framebuffer fa = render_case(t, a), fb = render_case(t, b);
  for (std::uint32_t x = 0; x < w; ++x) RC_ASSERT(texel_of(fa, x, 0) == texel_of(fb, w - 1 - x, 0));
}

void clamp_and_border(targets::Target& t) {
  const std::uint32_t w = *rc::gen::element(4u, 8u);
  const bool border = *rc::gen::arbitrary<bool>();
  scene::Scene s = blank(2 * w, 1);
  scene::Sampler sm = sampler(border ? scene::AddressMode::clamp_to_border : scene::AddressMode::clamp_to_edge);
  sm.border = {0, 0, 0, 0};
  tex_quad(s, ids(w, 1), sm, 0, 2);
  record_case("texture-clamp-and-border", s);
  const image::Framebuffer fb = render_case(t, s);
  for (std::uint32_t x = w; x < 2 * w; ++x) {
    if (border)
      RC_ASSERT(rgba8_at(fb, x, 0) == (std::array<int, 4>{0, 0, 0, 0}));
    else
      RC_ASSERT((texel_of(fb, x, 0) == std::array<int, 3>{int(w) - 1, 0, 0}));
  }
}

void one_texel_is_constant(targets::Target& t) {
  const int k = *rc::gen::inRange(0, 256);
  scene::Texture tex;
  tex.width = tex.height = 1;
  tex.source = scene::TexelData{{{float(k) / 255, 0, 0, 1}}};
  const auto mode = *rc::gen::element(scene::AddressMode::repeat, scene::AddressMode::mirrored_repeat,
                                      scene::AddressMode::clamp_to_edge, scene::AddressMode::mirror_clamp_to_edge);
  const auto filter = *rc::gen::element(scene::Filter::nearest, scene::Filter::linear);
  scene::Scene s = blank(8, 8);
  tex_quad(s, tex, sampler(mode, filter), *rc::gen::inRange(-5, 0), *rc::gen::inRange(1, 6));
  record_case("texture-one-texel-constant", s);
  const image::Framebuffer fb = render_case(t, s);
  for (std::uint32_t y = 0; y < 8; ++y)
    for (std::uint32_t x = 0; x < 8; ++x) RC_ASSERT(red(fb, x, y) == k);
}

// Linear filtering between a black and a white texel: alpha = frac(u - 1/2), kept to
// subTexelPrecisionBits bits (limits.adoc): within 255 * 2^-bits + 1 LSB of the exact weight;
// at a texel centre exactly the texel.
void bilinear_weights(targets::Target& t) {
  const std::uint32_t n = std::uint32_t(*rc::gen::inRange(2, 17));
  scene::Texture tex;
  tex.width = 2;
  tex.height = 1;
  tex.source = scene::TexelData{{{0, 0, 0, 1}, {1, 1, 1, 1}}};
  scene::Scene s = blank(n, 1);
  tex_quad(s, tex, sampler(scene::AddressMode::clamp_to_edge, scene::Filter::linear), 0, 1);
  record_case("texture-bilinear-weights", s);
  const image::Framebuffer fb = render_case(t, s);
  const double tol = 255.0 / (1 << kSubTexelBits) + 1;
  for (std::uint32_t x = 0; x < n; ++x) {
    const double u = 2 * (x + 0.5) / n;
    const double want = std::clamp(u - 0.5, 0.0, 1.0) * 255;
    RC_ASSERT(std::fabs(red(fb, x, 0) - want) <= tol);
  }
}

// LOD: a 1:1 mapping has lambda_base in [0, 0.5] (the scale-factor bounds of textures.adoc
// §Scale Factor Operation); with bias b the nearest mip level is round(b + [0, 0.5]):
// b = k + 0.75 gives k + 1, b = k gives k or k + 1.
void lod_bias_selects_the_level(targets::Target& t) {
  const int k = *rc::gen::inRange(0, 2);
  const bool three_quarters = *rc::gen::arbitrary<bool>();
  scene::Scene s = blank(16, 16);
  scene::Sampler sm = sampler(scene::AddressMode::repeat);
  sm.mip = scene::MipMode::nearest;
  sm.lod_bias = float(k) + (three_quarters ? 0.75f : 1.0f);
  tex_quad(s, ids(16, 16, true), sm, 0, 1);
  record_case("texture-lod-bias-level", s);
  const int level = texel_of(render_case(t, s), 5, 6)[2];
  if (three_quarters)
    RC_ASSERT(level == k + 1);
  else
    RC_ASSERT(level == k + 1 || level == k + 2);
}

// Cube projector from a normal along a major axis reads the centre texel of that face.
void cube_face_of_an_axis(targets::Target& t) {
  const int face = *rc::gen::inRange(0, 6);
  const float sign = face % 2 == 0 ? 1.0f : -1.0f;
  scene::Vec3 n{0, 0, 0};
  n[face / 2] = sign;
  scene::Scene s = blank(4, 4);
  scene::Draw& d = tex_quad(s, ids(6, 1), sampler(scene::AddressMode::clamp_to_edge), 0, 1);
  d.vertices.normal.assign(d.vertices.position.size(), n);
  d.texture->projector = {scene::ProjectorType::cube, scene::ProjectorInput::normal, scene::Axis::z};
  record_case("texture-cube-face", s);
  RC_ASSERT(texel_of(render_case(t, s), 1, 2)[0] == face);
}

// An environment map: a cube lookup by the reflection vector R = 2 (N.V) N - V of the view
// direction V = (0, 0, 1) (no camera) about a constant normal N reads the face of R's major axis
// (any N whose R has a clear major axis: every other component at most 0.9 of it).
void environment_reflection_face(targets::Target& t) {
  const int a = *rc::gen::inRange(-4, 5), b = *rc::gen::inRange(-4, 5), c = *rc::gen::inRange(1, 5);
  const double l = std::sqrt(double(a * a + b * b + c * c));
  const double N[3] = {a / l, b / l, c / l};
  const double R[3] = {2 * N[2] * N[0], 2 * N[2] * N[1], 2 * N[2] * N[2] - 1};
  int axis = 0;
  for (int k = 1; k < 3; ++k)
    if (std::abs(R[k]) > std::abs(R[axis])) axis = k;
  for (int k = 0; k < 3; ++k) RC_PRE(k == axis || std::abs(R[k]) <= 0.9 * std::abs(R[axis]));
  const int face = 2 * axis + (R[axis] >= 0 ? 0 : 1);
  scene::Scene s = blank(4, 4);
  scene::Draw& d = tex_quad(s, ids(6, 1), sampler(scene::AddressMode::clamp_to_edge), 0, 1);
  d.vertices.normal.assign(d.vertices.position.size(), {float(a), float(b), float(c)});
  for (const scene::Vec4& p : d.vertices.position) d.vertices.world_position.push_back({p[0], p[1], 0});
  d.texture->projector = {scene::ProjectorType::cube, scene::ProjectorInput::reflection, scene::Axis::z};
  record_case("texture-environment-reflection", s);
  RC_ASSERT(texel_of(render_case(t, s), 1, 2)[0] == face);
}

// A displacement map moves each vertex along its unit normal by scale * h: a quad over pixel
// columns [4, 12) of 16 (no camera: object space is clip space), normals along +-x of any length,
// a one-texel height map of 1 and scale m / 8 shift its edges by m pixels (to pixel edges, far from
// the sample centres), whichever way the normal points.
void displacement_moves_along_the_normal(targets::Target& t) {
  const int m = *rc::gen::inRange(1, 5);
  const float dir = *rc::gen::element(-1.0f, 1.0f);
  const float len = *rc::gen::element(0.5f, 1.0f, 3.0f);
  scene::Scene s = blank(16, 4);
  scene::Draw& d = add_rect(s, 4, 0, 12, 4, {1, 1, 1, 1});
  d.space = scene::Space::object;
  d.vertices.normal.assign(d.vertices.position.size(), {dir * len, 0, 0});
  d.vertices.uv.assign(d.vertices.position.size(), {0.5f, 0.5f});
  scene::Texture h;
  h.source = scene::TexelData{{{1, 0, 0, 1}}};
  s.textures["h"] = h;
  s.samplers["n"] = sampler(scene::AddressMode::clamp_to_edge);
  d.displacement = scene::Displacement{"h", "n", float(m) / 8};
  record_case("texture-displacement-along-normal", s);
  const image::Framebuffer fb = render_case(t, s);
  const int shift = dir > 0 ? m : -m;
  for (int x = 0; x < 16; ++x)
    RC_ASSERT((rgba8_at(fb, std::uint32_t(x), 1)[1] == 255) == (x >= 4 + shift && x < 12 + shift));
}

// A bump map tilts the normal down the height's gradient: an 8-texel ramp h(i) = i g (nearest,
// so hs = g over the interior texels 1..6) on the Lambert quad (normal +z, tangent +-x of any
// length, scale k / g, k in [1/4, 1]) shades brighter than the flat quad under a light from the
// downhill side (L ~ (-T, 0, 1): (1 + k) / sqrt(1 + k^2) > 1) and darker under one from the uphill
// side ((1 - k) / sqrt(1 + k^2) < 1), by 38 LSB or more.
void bump_tilts_downhill(targets::Target& t) {
  const int g8 = *rc::gen::element(8, 16, 24);
  const float k = *rc::gen::element(0.25f, 0.5f, 1.0f);
  const float dir = *rc::gen::element(-1.0f, 1.0f);
  const float len = *rc::gen::element(0.5f, 1.0f, 3.0f);
  const auto lit = [&](float light_x, bool bumped) {
    scene::Scene s = blank(8, 8);
    scene::Light l = make_light(LightType::directional);
    l.direction = {light_x, 0, -1};
    s.lights = {l};
    s.materials["m"] = mat({0, 0, 0}, {1, 1, 1});
    scene::Draw& d = lit_quad(s, ShadingModel::phong);
    d.vertices.tangent.assign(d.vertices.position.size(), {dir * len, 0, 0});
    scene::Texture h;
    h.width = 8, h.height = 1;
    scene::TexelData ramp;
    for (int i = 0; i < 8; ++i) ramp.texels.push_back({float(i * g8) / 255, 0, 0, 1});
    h.source = ramp;
    s.textures["h"] = h;
    s.samplers["n"] = sampler(scene::AddressMode::clamp_to_edge);
    if (bumped) d.bump = scene::HeightMap{"h", "n", k * 255 / float(g8)};
    return s;
  };
  // The light travels along `direction`: towards -T (downhill) it comes from +T's opposite side.
  const scene::Scene flat = lit(dir, false), down = lit(dir, true), up = lit(-dir, true);
  record_case("shading-bump-tilts-downhill", down);
  const image::Framebuffer f = render_case(t, flat), dn = render_case(t, down), u = render_case(t, up);
  for (std::uint32_t y = 0; y < 8; ++y)
    for (std::uint32_t x = 1; x < 7; ++x) {
      RC_ASSERT(red(dn, x, y) > red(f, x, y));
      RC_ASSERT(red(u, x, y) < red(f, x, y));
    }
}

// A pass's output is what the pass rendered: a pass of random size fills its framebuffer with one
// colour c (an exact 8-bit value) over another clear, and the scene shows the pass's texture on a
// full quad (nearest, clamp to edge): every pixel is c exactly (a texel, then its own code).
void pass_output_is_sampled(targets::Target& t) {
  const std::uint32_t w = std::uint32_t(*rc::gen::inRange(1, 9)), h = std::uint32_t(*rc::gen::inRange(1, 9));
  const auto code8 = [] { return float(*rc::gen::inRange(0, 256)) / 255; };
  const scene::Vec4 c{code8(), code8(), code8(), 1};
  scene::Scene inner = blank(w, h);
  add_rect(inner, 0, 0, double(w), double(h), c);
  scene::Pass ps;
  ps.name = "p";
  ps.framebuffer = inner.framebuffer;
  ps.framebuffer.clear.color = {1 - c[0], 1 - c[1], 1 - c[2], 1};
  ps.draws = inner.draws;
  scene::Scene s = blank(8, 8);
  s.passes.push_back(ps);
  scene::Texture tex;
  tex.width = w, tex.height = h;
  tex.source = scene::PassOutput{"p"};
  tex_quad(s, tex, sampler(scene::AddressMode::clamp_to_edge), 0, 1, 0, 1);
  record_case("texture-pass-output-sampled", s);
  const image::Framebuffer fb = render_case(t, s);
  for (std::uint32_t y = 0; y < 8; ++y)
    for (std::uint32_t x = 0; x < 8; ++x)
      for (int k = 0; k < 3; ++k) RC_ASSERT(rgba8_at(fb, x, y)[k] == int(std::lround(c[k] * 255)));
}

// A shadow map darkens exactly what its occluder covers: a depth pass (8m x 8m, d32f) draws the
// receiver at depth zq over the whole map, then a rectangle at depth zo < zq - bias over pass
// pixels [a m, b m) x [c m, d m); the scene's Phong quad at world z = zq, lit head-on (white),
// compares through its pass's matrix (no camera: s = (x + 1) / 2, t = (y + 1) / 2, z = world z).
// Pixel (i, j)'s centre reads texel (i m + m / 2, j m + m / 2), half a texel or more from any
// edge: in shadow (black) inside [a, b) x [c, d); outside it reads its own depth, lit because
// zq - bias <= zq (the bias is what keeps a surface out of its own shadow).
void shadow_occluder_darkens(targets::Target& t) {
  const int m = *rc::gen::inRange(1, 3);
  const int a = *rc::gen::inRange(0, 7), c = *rc::gen::inRange(0, 7);
  const int b = *rc::gen::inRange(a + 1, 9), d = *rc::gen::inRange(c + 1, 9);
  const double zo = *rc::gen::element(0.1, 0.3, 0.55);
  const float zq = *rc::gen::element(0.7f, 0.85f);
  scene::Scene inner = blank(std::uint32_t(8 * m), std::uint32_t(8 * m), scene::DepthFormat::d32f);
  scene::DepthState ds;
  ds.compare = scene::CompareOp::less;
  add_rect(inner, 0, 0, 8 * m, 8 * m, {1, 1, 1, 1}, zq).state.depth = ds;  // the receiver itself
  add_rect(inner, a * m, c * m, b * m, d * m, {1, 1, 1, 1}, zo).state.depth = ds;
  scene::Pass ps;
  ps.name = "light";
  ps.framebuffer = inner.framebuffer;
  ps.draws = inner.draws;
  scene::Scene s = blank(8, 8);
  s.passes.push_back(ps);
  s.lights = {make_light(LightType::directional)};
  s.lights[0].direction = {0, 0, -1};
  s.materials["m"] = mat({0, 0, 0}, {1, 1, 1});
  scene::Draw& q = lit_quad(s, ShadingModel::phong);
  for (scene::Vec3& w : q.vertices.world_position) w[2] = zq;
  scene::Texture sm;
  sm.format = scene::TextureFormat::rgba32f;
  sm.source = scene::PassOutput{"light", scene::PassAspect::depth};
  s.textures["sm"] = sm;
  s.samplers["n"] = sampler(scene::AddressMode::clamp_to_edge);
  q.shadow = scene::Shadow{"sm", "n", 0, 0.01f, std::nullopt};
  record_case("shading-shadow-occluder-darkens", s);
  const image::Framebuffer fb = render_case(t, s);
  for (std::uint32_t y = 0; y < 8; ++y)
    for (std::uint32_t x = 0; x < 8; ++x) {
      const bool inside = int(x) >= a && int(x) < b && int(y) >= c && int(y) < d;
      RC_ASSERT(red(fb, x, y) == (inside ? 0 : 255));
    }
}

// The reference computes u = s * size exactly (double), so a repeat texel is exact however large
// s is; Vulkan only asks sampling for about 1 part in 10^5 (fundamentals.adoc).
void large_coordinates_are_exact(targets::Target& t) {
  const int k = *rc::gen::inRange(0, 1 << 18);
  const int m = *rc::gen::inRange(0, 32);
  const float sv = float(k) + float(m) / 32;
  RC_PRE(double(sv) == double(k) + m / 32.0);
  scene::Scene s = blank(4, 4);
  scene::Draw& d = tex_quad(s, ids(100, 1), sampler(scene::AddressMode::repeat), sv, sv, 0.5, 0.5);
  d.state.interpolation = scene::Interpolation::flat;
  record_case("texture-large-coordinates-exact", s);
  const long long texel = (long long)std::floor(100.0 * (double(k) + m / 32.0)) % 100;
  RC_ASSERT(texel_of(render_case(t, s), 1, 1)[0] == int(texel));
}

}  // namespace

std::vector<Property> attribute_properties() {
  return {
      {"interpolation-flat-provoking-vertex",
       "shaders.adoc §Interpolation Decorations (Flat), vertexpostproc.adoc §Flat Shading: the provoking "
       "vertex (first) gives every fragment its value",
       Requirement::spec, flat_takes_the_provoking_vertex},
      {"interpolation-constant-exact",
       "reference: a constant varying interpolated in double and rounded once to float is the "
       "constant, stored round to nearest as its exact 8-bit code; Vulkan fixes neither the precision "
       "(docs/spec-rules.md §3) nor the rounding (either neighbour)",
       Requirement::reference_only, constant_attribute_stays_exact},
      {"interpolation-constant-in-envelope",
       "primsrast.adoc §Basic Polygon Rasterization: a convex combination of equal values is that value, "
       "within the profile's attribute budget (docs/tolerances.md) and UNORM conversion (fundamentals.adoc "
       "§Conversion from Floating-Point to Normalized Fixed-Point): judged by the envelope",
       Requirement::spec, constant_attribute_in_envelope},
      {"interpolation-perspective-correct",
       "primsrast.adoc §Basic Polygon Rasterization: f = sum(b f / w) / sum(b / w); within "
       "kInterpolationLsb (docs/tolerances.md)",
       Requirement::spec, perspective_correct},
      {"interpolation-w1-perspective-equals-linear",
       "primsrast.adoc: with equal w the perspective formula reduces to the linear one (within 1 LSB)",
       Requirement::spec, w1_perspective_equals_linear},
      {"shading-zero-light-ambient-only", "docs/scene-format.md lighting: a black light adds nothing; ambient k_a I_a",
       Requirement::spec, zero_light_is_ambient_only},
      {"shading-kd-zero-no-diffuse", "docs/scene-format.md lighting: k_d = 0 removes the diffuse term",
       Requirement::spec, kd_zero_has_no_diffuse},
      {"shading-point-light-per-pixel",
       "docs/scene-format.md: f_att = min(1, 1/(c1 + c2 d + c3 d^2)), Lambert N.L, Phong shading per pixel",
       Requirement::spec, point_light_per_pixel},
      {"shading-spot-factor", "docs/scene-format.md: spot factor max(-L.D, 0)^exponent inside the cone, 0 outside",
       Requirement::spec, spot_factor},
      {"shading-blinn-phong-highlight",
       "docs/scene-format.md: k_s (N.H)^n with H = normalize(L + V), only where N.L > 0", Requirement::spec,
       blinn_phong_highlight},
      {"shading-model-transform-equivalence",
       "docs/scene-format.md: lighting in world space, normals by the inverse transpose of model's 3x3",
       Requirement::spec, model_transform_equivalence},
      {"texture-nearest-exact-texel-repeat-periodic",
       "textures.adoc: nearest i = floor(u); repeat wraps i mod size (§Wrapping Operation)", Requirement::spec,
       nearest_returns_the_exact_texel},
      {"texture-mirrored-symmetric", "textures.adoc §Wrapping Operation: mirror(n) = -(1 + n) for n < 0",
       Requirement::spec, mirrored_is_symmetric},
      {"texture-clamp-and-border",
       "textures.adoc §Wrapping Operation, §Border Replacement: clamp to edge repeats the edge texel, "
       "clamp to border gives the border colour outside",
       Requirement::spec, clamp_and_border},
      {"texture-one-texel-constant", "textures.adoc: every wrap of a 1x1 image reads its one texel", Requirement::spec,
       one_texel_is_constant},
      {"texture-bilinear-weights",
       "textures.adoc §Texel Linear Filtering: i0 = floor(u - 1/2), alpha = frac(u - 1/2) to "
       "subTexelPrecisionBits",
       Requirement::spec, bilinear_weights},
      {"texture-lod-bias-level",
       "textures.adoc §Scale Factor Operation, §LOD Operation, §Texel Mipmap Filtering (nearest: "
       "d = ceil(d' + 1/2) - 1 or floor(d' + 1/2))",
       Requirement::spec, lod_bias_selects_the_level},
      {"texture-cube-face", "textures.adoc §Cube Map Face Selection (docs/pipeline.md: faces side by side)",
       Requirement::spec, cube_face_of_an_axis},
      {"texture-environment-reflection",
       "textures.adoc §Cube Map Face Selection of the reflection vector R = 2 (N.V) N - V "
       "(docs/scene-format.md §texture, projector input reflection)",
       Requirement::spec, environment_reflection_face},
      {"texture-displacement-along-normal",
       "docs/scene-format.md §displacement: each vertex moves by scale * h along its unit normal "
       "(textures.adoc §Texel Filtering: lambda 0 reads the base level)",
       Requirement::spec, displacement_moves_along_the_normal},
      {"shading-bump-tilts-downhill",
       "docs/scene-format.md §bump: N' = normalize(N - scale (hs T + ht B)), the height's central "
       "differences one texel either side (textures.adoc §Texel Filtering: lambda 0 reads the base level)",
       Requirement::spec, bump_tilts_downhill},
      {"shading-shadow-occluder-darkens",
       "docs/scene-format.md §shadow: lit where z - bias <= the stored depth, the matrix its pass's "
       "(vertex.adoc §Coordinate Transformations); a depth pass's depth is its texture "
       "(docs/scene-format.md §passes)",
       Requirement::spec, shadow_occluder_darkens},
      {"texture-pass-output-sampled",
       "docs/scene-format.md §passes: a pass's texture is the colour the pass rendered (textures.adoc "
       "§Texel Filtering: nearest selects a texel)",
       Requirement::spec, pass_output_is_sampled},
      {"texture-large-coordinates-exact",
       "reference: u = s * size in double (texture.hpp); Vulkan asks only ~1e-5 relative accuracy",
       Requirement::reference_only, large_coordinates_are_exact},
  };
}

}  // namespace rasterproof::properties
