// Robustness: seeded random scenes with every state, NaN/Inf/huge values and odd viewports must
// render without crashing, hanging or touching memory outside the framebuffer (run under
// ASan/UBSan in CI), and a render is deterministic.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "pipeline/tests/test_util.hpp"

namespace rasterproof::pipeline {
namespace {

float wild_float(std::mt19937& rng) {
  std::uniform_int_distribution<int> pick(0, 19);
  std::uniform_real_distribution<float> u(-1.5f, 1.5f);
  switch (pick(rng)) {
    case 0: return std::numeric_limits<float>::quiet_NaN();
    case 1: return std::numeric_limits<float>::infinity();
    case 2: return -std::numeric_limits<float>::infinity();
    case 3: return 3e38f * u(rng);
    case 4: return 1e-30f * u(rng);
    case 5: return 0;
    default: return u(rng);
  }
}

template <class E>
E pick_enum(std::mt19937& rng, int count) {
  return static_cast<E>(std::uniform_int_distribution<int>(0, count - 1)(rng));
}

// Lighting and texturing with wild attributes, lights and coordinates (structurally valid:
// one attribute per vertex, names that resolve, sampler values in their validated ranges).
void add_shading_and_texture(std::mt19937& rng, scene::Scene& s, scene::Draw& d) {
  std::uniform_int_distribution<int> coin(0, 1), small(1, 6);
  const std::size_t nv = d.vertices.position.size();
  for (std::size_t v = 0; v < nv; ++v) {
    d.vertices.normal.push_back({wild_float(rng), wild_float(rng), wild_float(rng)});
    d.vertices.uv.push_back({wild_float(rng) * 4, wild_float(rng) * 4});
    if (d.space == scene::Space::clip)
      d.vertices.world_position.push_back({wild_float(rng), wild_float(rng), wild_float(rng)});
  }
  for (int l = 0; l < small(rng); ++l) {
    scene::Light li;
    li.type = pick_enum<scene::LightType>(rng, 4);
    li.color = {std::abs(wild_float(rng)), std::abs(wild_float(rng)), std::abs(wild_float(rng))};
    li.position = {wild_float(rng), wild_float(rng), wild_float(rng)};
    li.direction = {wild_float(rng), wild_float(rng), wild_float(rng)};
    if (coin(rng)) li.attenuation = scene::Vec3{std::abs(wild_float(rng)), std::abs(wild_float(rng)), 1};
    li.exponent = std::abs(wild_float(rng)) * 50;
    li.cutoff_deg = coin(rng) ? 180.0f : 45.0f;
    s.lights.push_back(li);
  }
  s.materials["m"] = scene::Material{{1, 1, 1}, {0.5f, 0.5f, 0.5f}, {1, 1, 1}, float(small(rng) * 10), 1};
  d.shading = scene::Shading{
      pick_enum<scene::ShadingModel>(rng, 4), pick_enum<scene::Reflection>(rng, 3), "m",
      scene::is_triangle(d.topology) && coin(rng) ? scene::NormalSource::average : scene::NormalSource::given};
  if (coin(rng)) {
    scene::Texture t;
    t.width = std::uint32_t(small(rng));
    t.height = std::uint32_t(small(rng));
    t.source = scene::TexelIds{};
    t.mipmaps = coin(rng) ? scene::MipmapSource::generate : scene::MipmapSource::none;
    s.textures["t"] = t;
    scene::Sampler sm;
    sm.address = {pick_enum<scene::AddressMode>(rng, 5), pick_enum<scene::AddressMode>(rng, 5)};
    sm.mag = pick_enum<scene::Filter>(rng, 2);
    sm.min = pick_enum<scene::Filter>(rng, 2);
    sm.mip = pick_enum<scene::MipMode>(rng, 3);
    sm.lod_bias = wild_float(rng) > 0 ? 3.0f : -3.0f;
    sm.anisotropy = coin(rng) ? 16.0f : 1.0f;
    s.samplers["s"] = sm;
    scene::TextureBinding tb{"t", "s", pick_enum<scene::TextureFunction>(rng, 4), {}};
    tb.projector = {pick_enum<scene::ProjectorType>(rng, 6), pick_enum<scene::ProjectorInput>(rng, 3),
                    pick_enum<scene::Axis>(rng, 3)};
    d.texture = tb;
  }
}

scene::Scene random_scene(std::mt19937& rng) {
  std::uniform_int_distribution<int> dim(1, 24), n(0, 12), coin(0, 1);
  scene::Scene s = test::make_scene(std::uint32_t(dim(rng)), std::uint32_t(dim(rng)),
                                    pick_enum<scene::DepthFormat>(rng, 4), coin(rng));
  if (coin(rng)) s.framebuffer.color = scene::ColorFormat::rgba32f;
  if (coin(rng))
    s.viewport = scene::Viewport{wild_float(rng) * 8,  wild_float(rng) * 8,       std::abs(wild_float(rng)) * 30,
                                 wild_float(rng) * 30, std::abs(wild_float(rng)), std::abs(wild_float(rng))};
  if (coin(rng))
    s.scissor = scene::Scissor{dim(rng) - 5, dim(rng) - 5, std::uint32_t(dim(rng)), std::uint32_t(dim(rng))};
  const int draws = 1 + n(rng) / 3;
  for (int i = 0; i < draws; ++i) {
    scene::Draw d;
    d.topology = pick_enum<scene::Topology>(rng, 6);
    const int verts = n(rng);
    for (int v = 0; v < verts; ++v) {
      d.vertices.position.push_back({wild_float(rng), wild_float(rng), wild_float(rng), wild_float(rng)});
      d.vertices.color.push_back({wild_float(rng), wild_float(rng), wild_float(rng), wild_float(rng)});
    }
    if (coin(rng)) {
      std::vector<std::uint32_t> idx;
      for (int k = 0; k < n(rng); ++k) idx.push_back(std::uint32_t(n(rng)));
      d.indices = idx;  // some out of range on purpose
    }
    scene::State& st = d.state;
    st.cull = pick_enum<scene::CullMode>(rng, 4);
    st.front_face = pick_enum<scene::FrontFace>(rng, 2);
    st.polygon_mode = pick_enum<scene::PolygonMode>(rng, 3);
    st.provoking_vertex = pick_enum<scene::ProvokingVertex>(rng, 2);
    st.interpolation = pick_enum<scene::Interpolation>(rng, 3);
    st.line_width = wild_float(rng) * 10;
    st.point_size = wild_float(rng) * 10;
    if (coin(rng)) {
      scene::DepthState ds;
      ds.compare = pick_enum<scene::CompareOp>(rng, 8);
      ds.write = coin(rng);
      ds.clamp = coin(rng);
      if (coin(rng)) ds.bias = scene::DepthBias{wild_float(rng), wild_float(rng), wild_float(rng)};
      st.depth = ds;
    }
    if (coin(rng)) {
      scene::StencilFace f;
      f.fail = pick_enum<scene::StencilOp>(rng, 8);
      f.pass = pick_enum<scene::StencilOp>(rng, 8);
      f.depth_fail = pick_enum<scene::StencilOp>(rng, 8);
      f.compare = pick_enum<scene::CompareOp>(rng, 8);
      f.reference = std::uint32_t(n(rng));
      st.stencil = scene::StencilState{f, f};
    }
    if (coin(rng)) st.alpha_test = scene::AlphaTest{pick_enum<scene::CompareOp>(rng, 8), wild_float(rng)};
    if (coin(rng))
      st.blend = scene::Blend{{pick_enum<scene::BlendFactor>(rng, 15), pick_enum<scene::BlendFactor>(rng, 15),
                               pick_enum<scene::BlendOp>(rng, 5)},
                              {pick_enum<scene::BlendFactor>(rng, 15), pick_enum<scene::BlendFactor>(rng, 15),
                               pick_enum<scene::BlendOp>(rng, 5)},
                              {wild_float(rng), wild_float(rng), wild_float(rng), wild_float(rng)}};
    st.write_mask = scene::ColorWriteMask{bool(coin(rng)), bool(coin(rng)), bool(coin(rng)), bool(coin(rng))};
    if (coin(rng)) {
      d.space = scene::Space::object;
      s.camera = scene::Camera{};
    }
    if (coin(rng)) add_shading_and_texture(rng, s, d);
    s.draws.push_back(std::move(d));
  }
  return s;
}

TEST(Robustness, RandomWildScenesRenderDeterministically) {
  std::mt19937 rng(20240601);
  for (int i = 0; i < 400; ++i) {
    const scene::Scene s = random_scene(rng);
    RenderOptions opt;
    if (i % 3 == 0)
      for (const FaultInfo& f : fault_catalogue())
        if ((i / 3 + int(f.fault)) % 4 == 0) opt.faults.add(f.fault);
    const image::Framebuffer a = test::render_scene(s, opt);
    ASSERT_EQ(a.width, s.framebuffer.width);
    const image::Framebuffer b = test::render_scene(s, opt);
    // Bitwise (rgba32f may hold NaN, which == would call unequal to itself).
    EXPECT_TRUE(a.color8 == b.color8 && a.depth == b.depth && a.stencil == b.stencil &&
                a.color32f.size() == b.color32f.size() &&
                (a.color32f.empty() || std::memcmp(a.color32f.data(), b.color32f.data(), a.color32f.size() * 4) == 0))
        << "scene " << i;
  }
}

}  // namespace
}  // namespace rasterproof::pipeline
