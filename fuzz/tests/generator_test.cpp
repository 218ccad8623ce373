// The scene distributions of fuzz/generators: every scene validates, uses exactly the features
// the generator drew (scene::features), has its distribution's defining property (checked here
// from the float positions, independently of how they were made), the state distribution
// reaches every enum value, the mixture reaches every distribution, options are respected,
// seeds are deterministic, and RapidCheck shrinks a failing scene to a smaller one.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <set>

#include "fuzz/generators/scene_gen.hpp"
#include "scene/json.hpp"
#include "scene/validate.hpp"

namespace rasterproof::fuzz {
namespace {

using namespace scene;

int cases(int fallback) {
  const char* c = std::getenv("RASTERPROOF_GEN_CASES");
  const int n = c ? std::atoi(c) : 0;
  return n > 0 ? n : fallback;
}

struct Win {
  double x, y;
};

// Window coordinates of a clip vertex (w != 0) under the scene's viewport, in double: exact for
// the power-of-two w and viewports the grid distributions use.
Win window(const Scene& s, const Vec4& p) {
  const Viewport vp = effective_viewport(s);
  const double xd = double(p[0]) / double(p[3]), yd = double(p[1]) / double(p[3]);
  const double hx = double(vp.width) / 2, hy = double(vp.height) / 2;
  return {hx * xd + double(vp.x) + hx, hy * yd + double(vp.y) + hy};
}

// The vertices of each primitive of a draw (indices resolved).
std::vector<std::vector<Vec4>> primitives(const Draw& d) {
  std::vector<std::uint32_t> refs;
  if (d.indices)
    refs = *d.indices;
  else
    for (std::uint32_t k = 0; k < d.vertices.position.size(); ++k) refs.push_back(k);
  std::vector<std::vector<Vec4>> out;
  const auto& p = d.vertices.position;
  switch (d.topology) {
    case Topology::point_list:
      for (auto r : refs) out.push_back({p[r]});
      break;
    case Topology::line_list:
      for (std::size_t k = 0; k + 1 < refs.size(); k += 2) out.push_back({p[refs[k]], p[refs[k + 1]]});
      break;
    case Topology::line_strip:
      for (std::size_t k = 0; k + 1 < refs.size(); ++k) out.push_back({p[refs[k]], p[refs[k + 1]]});
      break;
    case Topology::triangle_list:
      for (std::size_t k = 0; k + 2 < refs.size(); k += 3) out.push_back({p[refs[k]], p[refs[k + 1]], p[refs[k + 2]]});
      break;
    case Topology::triangle_strip:
      for (std::size_t k = 0; k + 2 < refs.size(); ++k) out.push_back({p[refs[k]], p[refs[k + 1]], p[refs[k + 2]]});
      break;
    case Topology::triangle_fan:
      for (std::size_t k = 1; k + 1 < refs.size(); ++k) out.push_back({p[refs[0]], p[refs[k]], p[refs[k + 1]]});
      break;
  }
  return out;
}

std::size_t primitive_total(const Scene& s) {
  std::size_t n = 0;
  for (const Draw& d : s.draws) n += primitives(d).size();
  return n;
}

// A size for shrinking: draws, primitives, vertices, lights, textures, framebuffer pixels.
std::size_t scene_size(const Scene& s) {
  std::size_t n = s.draws.size() + primitive_total(s) + s.lights.size() + s.textures.size() +
                  std::size_t(s.framebuffer.width) * s.framebuffer.height;
  for (const Draw& d : s.draws) n += d.vertices.position.size();
  return n;
}

bool multiple_of(double v, double q) { return std::floor(v / q) * q == v; }

// Defining property of each distribution; an empty string when it holds, else what broke.
std::string defining_property(const GeneratedScene& g) {
  const Scene& s = g.scene;
  auto fail = [](std::string why) { return why; };
  for (std::size_t di = 0; di < s.draws.size(); ++di) {
    const Draw& d = s.draws[di];
    const std::string at = "draw " + std::to_string(di) + ": ";
    bool crossing = false;
    std::set<std::pair<std::array<float, 4>, std::array<float, 4>>> edges;
    bool shared = false;
    for (const auto& prim : primitives(d)) {
      std::vector<Win> w;
      for (const Vec4& p : prim) {
        if (!(p[3] > 0) || p[2] < 0) crossing = true;
        if (p[3] != 0) w.push_back(window(s, p));
      }
      switch (g.distribution) {
        case fuzz::Distribution::subpixel_grid:
          for (const Win& v : w)
            if (!multiple_of(v.x, 1.0 / 256) || !multiple_of(v.y, 1.0 / 256))
              return fail(at + "vertex off the 2^-8 grid");
          break;
        case fuzz::Distribution::pixel_centres:
          for (const Win& v : w)
            if (!multiple_of(v.x - 0.5, 1) || !multiple_of(v.y - 0.5, 1))
              return fail(at + "vertex off the pixel centres");
          break;
        case fuzz::Distribution::snap_boundary:
          for (const Win& v : w)
            if (multiple_of(v.x, 1.0 / 256) || !multiple_of(v.x, 1.0 / 512) || multiple_of(v.y, 1.0 / 256) ||
                !multiple_of(v.y, 1.0 / 512))
              return fail(at + "vertex not half a subpixel off the grid");
          break;
        case fuzz::Distribution::slivers: {
          if (w.size() != 3) return fail(at + "not a triangle");
          const double area2 = std::fabs((w[1].x - w[0].x) * (w[2].y - w[0].y) - (w[2].x - w[0].x) * (w[1].y - w[0].y));
          double longest = 0;
          for (int k = 0; k < 3; ++k)
            longest = std::max(longest, std::hypot(w[std::size_t(k)].x - w[std::size_t((k + 1) % 3)].x,
                                                   w[std::size_t(k)].y - w[std::size_t((k + 1) % 3)].y));
          // longest / height = longest^2 / (2 area); a zero area is infinitely thin.
          if (area2 > 0 && longest * longest / area2 < kSliverMinAspect)
            return fail(at + "aspect " + std::to_string(longest * longest / area2));
          break;
        }
        case fuzz::Distribution::huge: {
          bool far = false;
          for (const Vec4& p : prim)
            far = far || std::fabs(double(p[0]) / double(p[3])) >= kHugeMinNdc ||
                  std::fabs(double(p[1]) / double(p[3])) >= kHugeMinNdc;
          if (!far) return fail(at + "no far vertex");
          break;
        }
        case fuzz::Distribution::tiny: {
          double x0 = 1e30, x1 = -1e30, y0 = 1e30, y1 = -1e30;
          for (const Win& v : w)
            x0 = std::min(x0, v.x), x1 = std::max(x1, v.x), y0 = std::min(y0, v.y), y1 = std::max(y1, v.y);
          if (w.size() != 3 || x1 - x0 >= 1 || y1 - y0 >= 1) return fail(at + "triangle not sub-pixel");
          break;
        }
        case fuzz::Distribution::mesh:
        case fuzz::Distribution::shared_edges:
          for (std::size_t k = 0; k < prim.size(); ++k) {
            auto a = prim[k], b = prim[(k + 1) % prim.size()];
            if (b < a) std::swap(a, b);
            if (!edges.insert({a, b}).second) shared = true;
          }
          break;
        default: break;
      }
    }
    const bool meshes =
        g.distribution == fuzz::Distribution::mesh || g.distribution == fuzz::Distribution::shared_edges;
    if (meshes && !shared) return fail(at + "no edge shared by two triangles");
    if (g.distribution == fuzz::Distribution::shared_edges &&
        !(d.state.blend && d.state.blend->color.src == BlendFactor::one &&
          d.state.blend->color.dst == BlendFactor::one && !d.state.depth && !d.state.stencil))
      return fail(at + "not drawn with additive blending alone (covers not counted)");
    if (g.distribution == fuzz::Distribution::near_crossing && !crossing)
      return fail(at + "no vertex with z < 0 or w <= 0");
    if (g.distribution == fuzz::Distribution::object_mesh &&
        (d.space != Space::object || !d.indices || d.vertices.normal.empty() || d.vertices.uv.empty()))
      return fail(at + "not an indexed object-space mesh with normals and uv");
  }
  if (g.distribution == fuzz::Distribution::object_mesh && !s.camera) return "no camera";
  if (g.distribution == fuzz::Distribution::shading) {
    bool lit = false;
    for (const Draw& d : s.draws) lit = lit || (d.shading && d.shading->model != ShadingModel::unlit);
    if (s.lights.empty() || !lit) return "no lit draw";
  }
  if (g.distribution == fuzz::Distribution::texturing) {
    bool tex = false;
    for (const Draw& d : s.draws) tex = tex || d.texture.has_value();
    if (!tex) return "no textured draw";
  }
  return "";
}

class DistributionTest : public ::testing::TestWithParam<Distribution> {};

TEST_P(DistributionTest, ValidatesUsesWhatItDrewAndHasItsProperty) {
  const Distribution dist = GetParam();
  const int n = cases(400);
  std::map<Distribution, int> seen;
  for (int seed = 1; seed <= n; ++seed) {
    const GeneratedScene g = sample_generated(std::uint64_t(seed), dist);
    ++seen[g.distribution];
    const auto errors = validate(g.scene);
    ASSERT_TRUE(errors.empty()) << distribution_name(dist) << " seed " << seed << ": " << errors.front().str() << "\n"
                                << to_json_string(g.scene);
    const FeatureSet used = features(g.scene);
    ASSERT_EQ(used, g.drawn) << distribution_name(dist) << " seed " << seed << "\n  used:  " << used.to_string()
                             << "\n  drawn: " << g.drawn.to_string() << "\n"
                             << to_json_string(g.scene);
    ASSERT_FALSE(g.scene.draws.empty());
    ASSERT_NE(g.distribution, Distribution::mixture);
    if (dist != Distribution::mixture) {
      ASSERT_EQ(g.distribution, dist);
    }
    const std::string broken = defining_property(g);
    ASSERT_EQ(broken, "") << distribution_name(g.distribution) << " seed " << seed << "\n" << to_json_string(g.scene);
  }
  if (dist == Distribution::mixture) {
    for (Distribution d : mixture_distributions()) EXPECT_GT(seen[d], 0) << distribution_name(d);
    EXPECT_EQ(seen[Distribution::classic], 0);
  }
}

TEST_P(DistributionTest, SeedsAreDeterministic) {
  for (std::uint64_t seed : {1u, 7u, 12345u}) {
    EXPECT_EQ(to_json_string(sample_scene(seed, GetParam())), to_json_string(sample_scene(seed, GetParam())));
  }
}

INSTANTIATE_TEST_SUITE_P(All, DistributionTest, ::testing::ValuesIn(all_distributions()),
                         [](const ::testing::TestParamInfo<Distribution>& i) {
                           return std::string(distribution_name(i.param));
                         });

// The defining-property checks can fail: scenes of one distribution checked as another's.
TEST(Distributions, DefiningPropertiesDistinguish) {
  const std::pair<Distribution, Distribution> mislabelled[] = {
      {Distribution::uniform, Distribution::subpixel_grid},
      {Distribution::subpixel_grid, Distribution::snap_boundary},
      {Distribution::snap_boundary, Distribution::subpixel_grid},
      {Distribution::subpixel_grid, Distribution::pixel_centres},
      {Distribution::uniform, Distribution::slivers},
      {Distribution::uniform, Distribution::huge},
      {Distribution::uniform, Distribution::tiny},
      {Distribution::uniform, Distribution::near_crossing},
      {Distribution::slivers, Distribution::mesh},
      {Distribution::uniform, Distribution::object_mesh}};
  for (const auto& [drawn, checked] : mislabelled) {
    int caught = 0;
    for (std::uint64_t seed = 1; seed <= 100; ++seed) {
      GeneratedScene g = sample_generated(seed, drawn);
      g.distribution = checked;
      caught += !defining_property(g).empty();
    }
    EXPECT_GE(caught, 60) << distribution_name(drawn) << " as " << distribution_name(checked);
  }
}

TEST(Distributions, NamesRoundTrip) {
  EXPECT_EQ(all_distributions().size(), mixture_distributions().size() + 3);  // classic, mixture, shared_edges
  for (Distribution d : all_distributions()) {
    ASSERT_TRUE(distribution_by_name(distribution_name(d)).has_value()) << distribution_name(d);
    EXPECT_EQ(*distribution_by_name(distribution_name(d)), d);
  }
  EXPECT_FALSE(distribution_by_name("no-such-distribution").has_value());
}

// The classic generator is the one the oracle soundness seeds were found with: selecting it by
// name gives the very scene sample_scene(seed) always gave.
TEST(Distributions, ClassicIsTheOriginalGenerator) {
  for (std::uint64_t seed = 1; seed <= 50; ++seed)
    EXPECT_EQ(to_json_string(sample_scene(seed, Distribution::classic)), to_json_string(sample_scene(seed))) << seed;
}

// Every value of every enum of the scene model occurs over the state, shading and texturing
// scenes.
TEST(Distributions, EveryEnumValueOccurs) {
  std::map<std::string, std::set<int>> seen;
  auto see = [&](const char* what, auto v) { seen[what].insert(static_cast<int>(v)); };
  for (Distribution dist :
       {Distribution::states, Distribution::shading, Distribution::texturing, Distribution::object_mesh}) {
    for (std::uint64_t seed = 1; seed <= 1500; ++seed) {
      const Scene s = sample_scene(seed, dist);
      see("ColorFormat", s.framebuffer.color);
      see("DepthFormat", s.framebuffer.depth);
      for (const Light& l : s.lights) see("LightType", l.type);
      for (const auto& [n, t] : s.textures) {
        see("TextureFormat", t.format);
        see("MipmapSource", t.mipmaps);
        if (const auto* gr = std::get_if<Gradient>(&t.source)) see("Axis", gr->axis);
        see("TextureSource", t.source.index());
      }
      for (const auto& [n, sm] : s.samplers) {
        see("AddressMode", sm.address[0]), see("AddressMode", sm.address[1]);
        see("Filter", sm.mag), see("Filter", sm.min), see("MipMode", sm.mip);
      }
      if (s.camera) {
        see("View", s.camera->view.index());
        see("Projection", s.camera->projection.index());
      }
      for (const Draw& d : s.draws) {
        const State& st = d.state;
        see("Topology", d.topology), see("Space", d.space);
        see("CullMode", st.cull), see("FrontFace", st.front_face), see("PolygonMode", st.polygon_mode);
        see("ProvokingVertex", st.provoking_vertex), see("Interpolation", st.interpolation);
        if (st.depth && st.depth->test) see("CompareOp", st.depth->compare);
        if (st.alpha_test) see("CompareOp", st.alpha_test->compare);
        if (st.stencil)
          for (const StencilFace& f : {st.stencil->front, st.stencil->back}) {
            see("StencilOp", f.fail), see("StencilOp", f.pass), see("StencilOp", f.depth_fail);
            see("CompareOp", f.compare);
          }
        if (st.blend) {
          for (const BlendEquation& e : {st.blend->color, st.blend->alpha}) {
            see("BlendFactor", e.src), see("BlendFactor", e.dst), see("BlendOp", e.op);
          }
        }
        if (d.shading) {
          see("ShadingModel", d.shading->model), see("Reflection", d.shading->reflection);
          see("NormalSource", d.shading->normals);
        }
        if (d.texture) {
          see("TextureFunction", d.texture->function), see("ProjectorType", d.texture->projector.type);
          if (d.texture->projector.type != ProjectorType::uv) {
            see("ProjectorInput", d.texture->projector.input);
            see("Axis", d.texture->projector.axis);
          }
        }
      }
    }
  }
  // TextureSource: every texel source but a file (generated scenes carry no files); a pass's
  // output included.
  const std::map<std::string, std::size_t> expected = {
      {"ColorFormat", 2},  {"DepthFormat", 4},     {"LightType", 4},       {"TextureFormat", 2}, {"MipmapSource", 3},
      {"Axis", 3},         {"TextureSource", 5},   {"AddressMode", 5},     {"Filter", 2},        {"MipMode", 3},
      {"View", 2},         {"Projection", 3},      {"Topology", 6},        {"Space", 2},         {"CullMode", 4},
      {"FrontFace", 2},    {"PolygonMode", 3},     {"ProvokingVertex", 2}, {"Interpolation", 3}, {"CompareOp", 8},
      {"StencilOp", 8},    {"BlendFactor", 15},    {"BlendOp", 5},         {"ShadingModel", 4},  {"Reflection", 3},
      {"NormalSource", 2}, {"TextureFunction", 4}, {"ProjectorType", 6},   {"ProjectorInput", 3}};
  for (const auto& [what, count] : expected) EXPECT_EQ(seen[what].size(), count) << what;
}

TEST(Distributions, OptionsAreRespected) {
  SceneGenOptions o;
  o.max_size = 5, o.max_draws = 2, o.max_triangles = 2;
  o.lines_and_points = false, o.lighting = false, o.texturing = false, o.object_space = false;
  for (std::uint64_t seed = 1; seed <= 600; ++seed) {
    const GeneratedScene g = sample_generated(seed, Distribution::mixture, o);
    const Scene& s = g.scene;
    ASSERT_LE(s.framebuffer.width, 5u);
    ASSERT_LE(s.framebuffer.height, 5u);
    ASSERT_LE(s.draws.size(), 2u);
    ASSERT_TRUE(s.lights.empty() && s.textures.empty()) << seed;
    ASSERT_NE(g.distribution, Distribution::object_mesh);
    for (const Draw& d : s.draws) {
      ASSERT_TRUE(is_triangle(d.topology)) << seed;
      ASSERT_EQ(d.space, Space::clip);
    }
  }
}

// Shrinking: a property failing on every scene with more than one primitive is shrunk by
// RapidCheck to a scene still failing it but smaller than the first failing one; walking the
// Shrinkable tree by hand (as RapidCheck does) ends at a scene of exactly two primitives' worth
// of failure for the point distributions.
TEST(Distributions, ShrinkingReducesAFailingScene) {
  for (Distribution dist : {Distribution::mixture, Distribution::uniform, Distribution::mesh, Distribution::object_mesh,
                            Distribution::states}) {
    std::size_t first = 0, last = 0, last_prims = 0;
    bool failed_once = false;
    const auto fails = [](const Scene& s) { return primitive_total(s) > 1; };
    rc::detail::TestMetadata meta;
    meta.description =
        std::string("shrinks ") + std::string(distribution_name(dist));  // no id: not listed for reproduction
    // A fixed seed: RapidCheck minimises its choices, not this size, so from some first cases
    // (a mixture shrinking to another distribution, a strip shrinking to a list) the size can
    // grow; these seeds' runs are the recorded behaviour.
    rc::detail::TestParams params = rc::detail::configuration().testParams;
    params.disableShrinking = false;
    params.seed = 0x5eed0000u + static_cast<std::uint64_t>(dist);
    const auto result = rc::detail::checkTestable(
        [&] {
          const Scene s = *gen_scene(dist);
          if (fails(s)) {
            if (!failed_once) first = scene_size(s), failed_once = true;
            last = scene_size(s), last_prims = primitive_total(s);
          }
          RC_ASSERT(!fails(s));
        },
        meta, params);
    ASSERT_TRUE(result.template is<rc::detail::FailureResult>()) << distribution_name(dist);
    ASSERT_TRUE(failed_once);
    EXPECT_LT(last, first) << distribution_name(dist);
    EXPECT_GE(last_prims, 2u);

    // By hand: from a large failing sample, take the first failing shrink until none fails.
    rc::Shrinkable<Scene> cur = gen_scene(dist)(rc::Random(99), 100);
    for (std::uint64_t seed = 100; !fails(cur.value()) || scene_size(cur.value()) < 40; ++seed)
      cur = gen_scene(dist)(rc::Random(seed), 100);
    const std::size_t start = scene_size(cur.value());
    for (bool progress = true; progress;) {
      progress = false;
      auto shrinks = cur.shrinks();
      for (auto next = shrinks.next(); next; next = shrinks.next()) {
        if (fails(next->value())) {
          cur = *next, progress = true;
          break;
        }
      }
    }
    const Scene& minimal = cur.value();
    EXPECT_LT(scene_size(minimal), start) << distribution_name(dist);
    EXPECT_TRUE(fails(minimal));
    EXPECT_TRUE(validate(minimal).empty());
    EXPECT_EQ(minimal.draws.size(), 1u) << distribution_name(dist) << "\n" << to_json_string(minimal);
    if (dist == Distribution::uniform) {
      EXPECT_EQ(primitive_total(minimal), 2u) << to_json_string(minimal);
    }
  }
}

}  // namespace
}  // namespace rasterproof::fuzz
