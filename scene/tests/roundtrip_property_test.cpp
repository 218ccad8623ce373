// Property: a random valid scene written to JSON and read back is the same scene, bit for bit
// (every float keeps its bit pattern, NaN and the infinities included), over >= 1000 cases.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <bit>
#include <cmath>
#include <limits>

#include "scene/enums.hpp"
#include "scene/json.hpp"
#include "scene/texture.hpp"
#include "scene/walk.hpp"

using namespace rasterproof::scene;

namespace {

// Any float in [lo, hi]: the interval's ends, simple values, or arbitrary bit patterns folded
// into the interval (which reaches subnormals, -0 and values that need 9 digits).
rc::Gen<float> float_in(float lo, float hi) {
  return rc::gen::oneOf(rc::gen::element(lo, hi, 0.5f * (lo + hi)),
                        rc::gen::map(rc::gen::arbitrary<std::uint32_t>(), [lo, hi](std::uint32_t bits) {
                          float f = std::bit_cast<float>(bits);
                          if (std::isfinite(f) && f >= lo && f <= hi) return f;
                          const double t = double(bits) / 4294967295.0;
                          return float(double(lo) + (double(hi) - double(lo)) * t);
                        }));
}

// Vertex data: anything, including NaN, +-inf, -0, subnormals and the extremes.
rc::Gen<float> any_float() {
  return rc::gen::oneOf(
      rc::gen::element(std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                       -std::numeric_limits<float>::infinity(), -0.0f, 0.0f, std::numeric_limits<float>::denorm_min(),
                       std::numeric_limits<float>::max(), -std::numeric_limits<float>::max(), 0.1f, 1.0f / 3.0f),
      rc::gen::map(rc::gen::arbitrary<std::uint32_t>(), [](std::uint32_t bits) {
        float f = std::bit_cast<float>(bits);
        return std::isnan(f) ? std::numeric_limits<float>::quiet_NaN() : f;
      }));
}

template <std::size_t N>
std::array<float, N> arr(const rc::Gen<float>& g) {
  std::array<float, N> a{};
  for (auto& x : a) x = *g;
  return a;
}

template <class E>
E any_enum() {
  return static_cast<E>(*rc::gen::inRange<int>(0, int(enum_count<E>())));
}

Texture gen_texture() {
  Texture t;
  t.width = *rc::gen::inRange<std::uint32_t>(1, 9);
  t.height = *rc::gen::inRange<std::uint32_t>(1, 9);
  t.format = any_enum<TextureFormat>();
  const auto unit = float_in(0, 1);
  switch (*rc::gen::inRange(0, 4)) {
    case 0: t.source = Checker{*rc::gen::inRange<std::uint32_t>(1, 5), arr<4>(unit), arr<4>(unit)}; break;
    case 1: t.source = Gradient{arr<4>(unit), arr<4>(unit), *rc::gen::element(Axis::x, Axis::y)}; break;
    case 2: t.source = TexelIds{}; break;
    default: {
      TexelData d;
      for (std::uint32_t i = 0; i < t.width * t.height; ++i) d.texels.push_back(arr<4>(unit));
      t.source = d;
    }
  }
  t.mipmaps = any_enum<MipmapSource>();
  if (t.mipmaps == MipmapSource::levels) {
    const std::uint32_t n = *rc::gen::inRange<std::uint32_t>(0, full_mip_count(t.width, t.height));
    for (std::uint32_t l = 1; l <= n; ++l) {
      TexelData d;
      const std::uint32_t k = std::max(1u, t.width >> l) * std::max(1u, t.height >> l);
      for (std::uint32_t i = 0; i < k; ++i) d.texels.push_back(arr<4>(unit));
      t.levels.push_back(d);
    }
  }
  return t;
}

StencilFace gen_stencil_face() {
  StencilFace f;
  f.fail = any_enum<StencilOp>();
  f.pass = any_enum<StencilOp>();
  f.depth_fail = any_enum<StencilOp>();
  f.compare = any_enum<CompareOp>();
  f.compare_mask = *rc::gen::inRange<std::uint32_t>(0, 256);
  f.write_mask = *rc::gen::inRange<std::uint32_t>(0, 256);
  f.reference = *rc::gen::inRange<std::uint32_t>(0, 256);
  return f;
}

std::size_t vertex_count_for(Topology t, std::size_t k) {
  switch (t) {
    case Topology::point_list: return k;
    case Topology::line_list: return 2 * k;
    case Topology::line_strip: return k + 1;
    case Topology::triangle_list: return 3 * k;
    default: return k + 2;
  }
}

Scene gen_scene() {
  Scene s;
  s.name = *rc::gen::element<std::string>("", "a", "scene \"quoted\" \xc3\xa9");
  auto& fb = s.framebuffer;
  fb.width = *rc::gen::inRange<std::uint32_t>(1, 129);
  fb.height = *rc::gen::inRange<std::uint32_t>(1, 129);
  fb.color = any_enum<ColorFormat>();
  fb.depth = any_enum<DepthFormat>();
  fb.stencil = *rc::gen::arbitrary<bool>();
  fb.samples = *rc::gen::element(1u, 4u);
  fb.clear.color = arr<4>(float_in(-10, 10));
  fb.clear.depth = *float_in(0, 1);
  fb.clear.stencil = *rc::gen::inRange<std::uint32_t>(0, 256);
  if (*rc::gen::arbitrary<bool>()) {
    Viewport v;
    v.x = *float_in(-32768, 32767);
    v.y = *float_in(-32768, 32767);
    v.width = *float_in(1, 16384);
    v.height = *rc::gen::element(1.0f, -1.0f) * *float_in(1, 16384);
    v.min_depth = *float_in(0, 1);
    v.max_depth = *float_in(0, 1);
    s.viewport = v;
  }
  if (*rc::gen::arbitrary<bool>())
    s.scissor = Scissor{*rc::gen::inRange(0, 200), *rc::gen::inRange(0, 200), *rc::gen::inRange<std::uint32_t>(0, 300),
                        *rc::gen::inRange<std::uint32_t>(0, 300)};
  const auto num = float_in(-1e6f, 1e6f);
  const bool camera = *rc::gen::arbitrary<bool>();
  if (camera) {
    Camera c;
    if (*rc::gen::arbitrary<bool>())
      c.view = LookAt{arr<3>(num), arr<3>(num), arr<3>(num)};
    else
      c.view = Mat4{arr<4>(num), arr<4>(num), arr<4>(num), arr<4>(num)};
    switch (*rc::gen::inRange(0, 3)) {
      case 0: {
        Perspective p{*float_in(1, 179), *float_in(0.01f, 100), *float_in(0.001f, 1), 0};
        p.far = p.near + *float_in(0.01f, 1000);
        c.projection = p;
        break;
      }
      case 1: c.projection = Ortho{-1, 1, -2, 2, *float_in(-10, 0), *float_in(0.5f, 10)}; break;
      default: c.projection = Mat4{arr<4>(num), arr<4>(num), arr<4>(num), arr<4>(num)};
    }
    s.camera = c;
  }
  const int nl = *rc::gen::inRange(0, 4);
  for (int i = 0; i < nl; ++i) {
    Light l;
    l.type = any_enum<LightType>();
    l.color = arr<3>(float_in(0, 10));
    if (l.type == LightType::point || l.type == LightType::spot) {
      l.position = arr<3>(num);
      if (*rc::gen::arbitrary<bool>()) l.attenuation = Vec3{*float_in(0.5f, 2), *float_in(0, 1), *float_in(0, 1)};
    }
    if (l.type == LightType::directional || l.type == LightType::spot)
      l.direction = {*float_in(0.1f, 1), *float_in(-1, 1), *float_in(-1, 1)};
    if (l.type == LightType::spot) {
      l.exponent = *float_in(0, 128);
      l.cutoff_deg = *rc::gen::oneOf(float_in(0, 90), rc::gen::just(180.0f));
    }
    s.lights.push_back(l);
  }
  s.materials["m"] = Material{arr<3>(float_in(0, 1)), arr<3>(float_in(0, 1)), arr<3>(float_in(0, 1)), *float_in(0, 256),
                              *float_in(0, 1)};
  const bool textured = *rc::gen::arbitrary<bool>();
  if (textured) {
    s.textures["t"] = gen_texture();
    Sampler sm;
    sm.address = {any_enum<AddressMode>(), any_enum<AddressMode>()};
    sm.border = arr<4>(float_in(0, 1));
    sm.mag = any_enum<Filter>();
    sm.min = any_enum<Filter>();
    sm.mip = any_enum<MipMode>();
    sm.lod_bias = *float_in(-16, 16);
    sm.min_lod = *float_in(0, 10);
    sm.max_lod = sm.min_lod + *float_in(0, 10);
    sm.anisotropy = *float_in(1, 16);
    s.samplers["s"] = sm;
  }
  const int nd = *rc::gen::inRange(0, 4);
  for (int i = 0; i < nd; ++i) {
    Draw d;
    d.topology = any_enum<Topology>();
    d.space = any_enum<Space>();
    if (d.space == Space::object && *rc::gen::arbitrary<bool>())
      d.model = Mat4{arr<4>(any_float()), arr<4>(any_float()), arr<4>(any_float()), arr<4>(any_float())};
    const std::size_t nv = vertex_count_for(d.topology, *rc::gen::inRange<std::size_t>(1, 5));
    for (std::size_t k = 0; k < nv; ++k) d.vertices.position.push_back(arr<4>(any_float()));
    const bool shaded = *rc::gen::arbitrary<bool>();
    if (*rc::gen::arbitrary<bool>())
      for (std::size_t k = 0; k < nv; ++k) d.vertices.color.push_back(arr<4>(any_float()));
    if (shaded || textured || *rc::gen::arbitrary<bool>())
      for (std::size_t k = 0; k < nv; ++k) d.vertices.normal.push_back(arr<3>(any_float()));
    if (textured || *rc::gen::arbitrary<bool>())
      for (std::size_t k = 0; k < nv; ++k) d.vertices.uv.push_back(arr<2>(any_float()));
    if (d.space == Space::clip && (shaded || textured || *rc::gen::arbitrary<bool>()))
      for (std::size_t k = 0; k < nv; ++k) d.vertices.world_position.push_back(arr<3>(any_float()));
    if (*rc::gen::arbitrary<bool>()) {
      const std::size_t ni = vertex_count_for(d.topology, *rc::gen::inRange<std::size_t>(1, 5));
      std::vector<std::uint32_t> idx;
      for (std::size_t k = 0; k < ni; ++k) idx.push_back(*rc::gen::inRange<std::uint32_t>(0, std::uint32_t(nv)));
      d.indices = idx;
    }
    State& st = d.state;
    st.cull = any_enum<CullMode>();
    st.front_face = any_enum<FrontFace>();
    st.polygon_mode = any_enum<PolygonMode>();
    st.provoking_vertex = any_enum<ProvokingVertex>();
    st.interpolation = any_enum<Interpolation>();
    st.line_width = *float_in(0.25f, 64);
    st.point_size = *float_in(0.25f, 64);
    if (fb.depth != DepthFormat::none && *rc::gen::arbitrary<bool>()) {
      DepthState ds;
      ds.test = *rc::gen::arbitrary<bool>();
      ds.write = *rc::gen::arbitrary<bool>();
      ds.compare = any_enum<CompareOp>();
      ds.clamp = *rc::gen::arbitrary<bool>();
      if (*rc::gen::arbitrary<bool>()) ds.bias = DepthBias{*num, *num, *num};
      st.depth = ds;
    }
    if (fb.stencil && *rc::gen::arbitrary<bool>()) st.stencil = StencilState{gen_stencil_face(), gen_stencil_face()};
    if (*rc::gen::arbitrary<bool>()) st.alpha_test = AlphaTest{any_enum<CompareOp>(), *float_in(-2, 2)};
    if (*rc::gen::arbitrary<bool>())
      st.blend = Blend{{any_enum<BlendFactor>(), any_enum<BlendFactor>(), any_enum<BlendOp>()},
                       {any_enum<BlendFactor>(), any_enum<BlendFactor>(), any_enum<BlendOp>()},
                       arr<4>(float_in(-2, 2))};
    st.write_mask = {*rc::gen::arbitrary<bool>(), *rc::gen::arbitrary<bool>(), *rc::gen::arbitrary<bool>(),
                     *rc::gen::arbitrary<bool>()};
    if (shaded) {
      Shading sh;
      sh.model = any_enum<ShadingModel>();
      sh.reflection = any_enum<Reflection>();
      sh.material = *rc::gen::element<std::string>("", "m");
      sh.normals = is_triangle(d.topology) ? any_enum<NormalSource>() : NormalSource::given;
      if (sh.model != ShadingModel::unlit && d.space == Space::object && !camera) sh.model = ShadingModel::unlit;
      d.shading = sh;
    }
    if (textured) {
      TextureBinding tb{"t", "s", any_enum<TextureFunction>(), {}};
      tb.projector = {any_enum<ProjectorType>(), any_enum<ProjectorInput>(), any_enum<Axis>()};
      d.texture = tb;
    }
    s.draws.push_back(std::move(d));
  }
  // Multisampled scenes draw no lines (validation: a multisampled line is a rectangle).
  for (const Draw& d : s.draws)
    if (is_line(d.topology) || (is_triangle(d.topology) && d.state.polygon_mode == PolygonMode::line)) fb.samples = 1;
  return s;
}

}  // namespace

TEST(SceneRoundTrip, ThousandRandomScenesBitIdentical) {
  const auto result = rc::detail::checkTestable(
      [] {
        const Scene s = gen_scene();
        const std::string text = to_json_string(s);
        const LoadResult r = parse_scene(text);
        if (!r.ok()) {
          std::string all;
          for (const auto& e : r.errors) all += e.str() + "\n";
          RC_FAIL("generated scene did not read back:\n" + all + text);
        }
        RC_ASSERT(bit_equal(s, *r.scene));
        // And writing it again gives the same text.
        RC_ASSERT(to_json_string(*r.scene) == text);
      },
      [] {
        rc::detail::TestMetadata m;
        m.id = "SceneRoundTrip/ThousandRandomScenesBitIdentical";
        return m;
      }(),
      [] {
        rc::detail::TestParams p = rc::detail::configuration().testParams;
        p.maxSuccess = std::max(p.maxSuccess, 1000);
        return p;
      }());
  if (!result.template is<rc::detail::SuccessResult>()) {
    std::ostringstream ss;
    rc::detail::printResultMessage(result, ss);
    FAIL() << ss.str();
  }
  const auto& success = result.template get<rc::detail::SuccessResult>();
  EXPECT_GE(success.numSuccess, 1000);
}

TEST(SceneRoundTrip, BitEqualDistinguishesSignedZeroAndNaN) {
  Scene a;
  Draw d;
  d.vertices.position = {{0.0f, std::numeric_limits<float>::quiet_NaN(), 1, 1}};
  d.topology = Topology::point_list;
  a.draws.push_back(d);
  Scene b = a;
  EXPECT_TRUE(bit_equal(a, b));
  EXPECT_FALSE(a == b);  // NaN != NaN under operator==, which is why bit_equal exists
  b.draws[0].vertices.position[0][0] = -0.0f;
  EXPECT_FALSE(bit_equal(a, b));
  b = a;
  b.draws[0].state.cull = CullMode::back;
  EXPECT_FALSE(bit_equal(a, b));
}
