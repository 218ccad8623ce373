#include "fuzz/generators/scene_gen.hpp"

#include <cmath>

namespace rasterproof::fuzz {

namespace {

using namespace scene;

template <class E>
E pick_enum(int count) {
  return static_cast<E>(*rc::gen::inRange(0, count));
}

float pick_color() {
  if (*rc::gen::inRange(0, 3) == 0) return float(*rc::gen::inRange(0, 1001)) / 1000.0f;
  return *rc::gen::element(0.0f, 0.25f, 0.5f, 0.75f, 1.0f);
}

Vec4 pick_rgba() {
  Vec4 c{pick_color(), pick_color(), pick_color(), pick_color()};
  if (*rc::gen::inRange(0, 3) == 0) c[3] = 1;
  return c;
}

// A clip-space vertex at window position (px, py) for a W x H framebuffer, clip w, and window z.
Vec4 at_window(double px, double py, double z, double w, std::uint32_t W, std::uint32_t H) {
  return {float((2 * px / W - 1) * w), float((2 * py / H - 1) * w), float(z * w), float(w)};
}

Vec4 pick_clip_vertex(std::uint32_t W, std::uint32_t H) {
  const int mode = *rc::gen::inRange(0, 10);
  double w = 1;
  if (mode >= 7) w = *rc::gen::element(0.5, 2.0, 1.5, 3.0);
  // Quarter-pixel grid (ties and pixel centres) or arbitrary positions.
  double px, py;
  if (mode < 6) {
    px = *rc::gen::inRange(-8, int(W) * 4 + 9) / 4.0;
    py = *rc::gen::inRange(-8, int(H) * 4 + 9) / 4.0;
  } else {
    px = *rc::gen::inRange(-2000, int(W) * 1000 + 2001) / 1000.0 + 0.0001 * *rc::gen::inRange(0, 10);
    py = *rc::gen::inRange(-2000, int(H) * 1000 + 2001) / 1000.0 + 0.0001 * *rc::gen::inRange(0, 10);
  }
  double z = *rc::gen::element(0.25, 0.5, 0.75, 0.0, 1.0) +
             (*rc::gen::inRange(0, 4) == 0 ? *rc::gen::inRange(-300, 300) / 1000.0 : 0.0);
  Vec4 v = at_window(px, py, z, w, W, H);
  if (*rc::gen::inRange(0, 12) == 0) v[3] = -v[3] * 0.5f, v[2] = 0.1f;  // behind the eye
  return v;
}

StencilFace pick_stencil_face() {
  StencilFace f;
  f.fail = pick_enum<StencilOp>(8);
  f.pass = pick_enum<StencilOp>(8);
  f.depth_fail = pick_enum<StencilOp>(8);
  f.compare = pick_enum<CompareOp>(8);
  f.reference = std::uint32_t(*rc::gen::element(0, 1, 2, 128, 255));
  f.compare_mask = *rc::gen::element(0xffu, 0x0fu, 0x01u);
  f.write_mask = *rc::gen::element(0xffu, 0xf0u, 0x01u);
  return f;
}

float pick_unit() { return float(*rc::gen::inRange(-1000, 1001)) / 1000.0f; }

Vec3 pick_vec3(float scale) { return {pick_unit() * scale, pick_unit() * scale, pick_unit() * scale}; }

// Lights and a material "m" (the seeds' lighting: ambient, directional, point, spot, attenuation).
void pick_lighting(Scene& s) {
  const int n = *rc::gen::inRange(1, 4);
  for (int i = 0; i < n; ++i) {
    Light l;
    l.type = pick_enum<LightType>(4);
    l.color = {*rc::gen::element(1.0f, 0.5f, 0.8f), *rc::gen::element(1.0f, 0.5f, 0.3f), *rc::gen::element(1.0f, 0.5f)};
    l.position = pick_vec3(2);
    l.position[2] = std::abs(l.position[2]) + 0.25f;
    l.direction = pick_vec3(1);
    if (l.direction == Vec3{0, 0, 0}) l.direction = {0, 0, -1};
    if (*rc::gen::inRange(0, 3) == 0)
      l.attenuation =
          Vec3{*rc::gen::element(1.0f, 0.5f, 2.0f), *rc::gen::element(0.0f, 0.5f), *rc::gen::element(0.0f, 0.25f)};
    if (l.type == LightType::spot) {
      l.exponent = *rc::gen::element(0.0f, 1.0f, 2.0f, 8.0f, 32.0f);
      l.cutoff_deg = *rc::gen::element(180.0f, 30.0f, 45.0f, 60.0f, 90.0f);
    }
    s.lights.push_back(l);
  }
  Material m;
  m.ambient = {pick_color(), pick_color(), pick_color()};
  m.diffuse = {pick_color(), pick_color(), pick_color()};
  if (*rc::gen::inRange(0, 2)) m.specular = {pick_color(), pick_color(), pick_color()};
  m.shininess = *rc::gen::element(1.0f, 2.0f, 8.0f, 32.0f, 64.0f, 0.5f);
  m.alpha = *rc::gen::element(1.0f, 0.5f, 0.75f);
  s.materials["m"] = m;
}

// Lighting for a draw of a scene with lights: world positions (clip draws), normals (given or
// averaged), a shading model and a reflection model.
void pick_shading(Draw& d) {
  const std::size_t nv = d.vertices.position.size();
  const bool triangles = d.topology == Topology::triangle_list || d.topology == Topology::triangle_strip ||
                         d.topology == Topology::triangle_fan;
  if (d.space == Space::clip)
    for (std::size_t i = 0; i < nv; ++i) d.vertices.world_position.push_back(pick_vec3(2));
  Shading sh;
  sh.model = *rc::gen::element(ShadingModel::flat, ShadingModel::gouraud, ShadingModel::phong);
  sh.reflection = pick_enum<Reflection>(3);
  sh.material = "m";
  if (triangles && *rc::gen::inRange(0, 3) == 0) {
    sh.normals = NormalSource::average;
  } else {
    const bool same = *rc::gen::inRange(0, 2) == 0;
    const Vec3 n0 = pick_vec3(1);
    for (std::size_t i = 0; i < nv; ++i) d.vertices.normal.push_back(same ? n0 : pick_vec3(1));
  }
  d.shading = sh;
}

Draw pick_draw(const Framebuffer& fb, const SceneGenOptions& o, bool camera, bool lit) {
  Draw d;
  const int kind = *rc::gen::inRange(0, 20);
  const int ntri = *rc::gen::inRange(1, o.max_triangles + 1);
  if (o.lines_and_points && kind == 0)
    d.topology = Topology::point_list;
  else if (o.lines_and_points && kind == 1)
    d.topology = *rc::gen::element(Topology::line_list, Topology::line_strip);
  else if (kind < 5)
    d.topology = *rc::gen::element(Topology::triangle_strip, Topology::triangle_fan);
  else
    d.topology = Topology::triangle_list;
  const bool object = o.object_space && camera && *rc::gen::inRange(0, 4) == 0;
  std::size_t nv = 0;
  switch (d.topology) {
    case Topology::point_list: nv = std::size_t(ntri); break;
    case Topology::line_list: nv = 2 * std::size_t(ntri); break;
    case Topology::line_strip: nv = std::size_t(ntri) + 1; break;
    case Topology::triangle_list: nv = 3 * std::size_t(ntri); break;
    default: nv = std::size_t(ntri) + 2; break;
  }
  if (object) {
    d.space = Space::object;
    for (std::size_t i = 0; i < nv; ++i)
      d.vertices.position.push_back({float(*rc::gen::inRange(-200, 201) / 100.0),
                                     float(*rc::gen::inRange(-200, 201) / 100.0),
                                     float(*rc::gen::inRange(-300, 201) / 100.0), 1.0f});
  } else if (d.topology == Topology::triangle_list && *rc::gen::inRange(0, 3) == 0) {
    // Quads: two triangles sharing the diagonal (indexed), exactly-once on the shared edge.
    std::vector<Vec4> q;
    for (int i = 0; i < 4; ++i) q.push_back(pick_clip_vertex(fb.width, fb.height));
    d.vertices.position = q;
    d.indices = std::vector<std::uint32_t>{0, 1, 2, 2, 1, 3};
    if (*rc::gen::inRange(0, 2)) d.indices = std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3};
    nv = 4;
  } else {
    for (std::size_t i = 0; i < nv; ++i) d.vertices.position.push_back(pick_clip_vertex(fb.width, fb.height));
  }
  if (*rc::gen::inRange(0, 4) != 0) {
    const bool flat_color = *rc::gen::inRange(0, 3) == 0;
    const Vec4 c0 = pick_rgba();
    for (std::size_t i = 0; i < nv; ++i) d.vertices.color.push_back(flat_color ? c0 : pick_rgba());
  }
  State& st = d.state;
  st.cull = *rc::gen::inRange(0, 3) == 0 ? pick_enum<CullMode>(4) : CullMode::none;
  st.front_face = pick_enum<FrontFace>(2);
  st.interpolation = *rc::gen::inRange(0, 4) == 0 ? pick_enum<Interpolation>(3) : Interpolation::perspective;
  if (*rc::gen::inRange(0, 5) == 0) st.provoking_vertex = ProvokingVertex::last;
  if (*rc::gen::inRange(0, 12) == 0) st.polygon_mode = *rc::gen::element(PolygonMode::line, PolygonMode::point);
  if (*rc::gen::inRange(0, 6) == 0) st.line_width = float(*rc::gen::inRange(1, 4));
  if (*rc::gen::inRange(0, 6) == 0) st.point_size = float(*rc::gen::inRange(1, 6)) * 0.75f;
  if (fb.depth != DepthFormat::none && *rc::gen::inRange(0, 4) != 0) {
    DepthState ds;
    ds.test = *rc::gen::inRange(0, 5) != 0;
    ds.write = *rc::gen::inRange(0, 4) != 0;
    ds.compare = *rc::gen::inRange(0, 2) ? pick_enum<CompareOp>(8) : CompareOp::less_or_equal;
    if (*rc::gen::inRange(0, 5) == 0) {
      DepthBias b;
      b.constant = float(*rc::gen::inRange(-4, 5));
      b.slope = float(*rc::gen::inRange(-2, 3)) * 0.5f;
      if (*rc::gen::inRange(0, 3) == 0) b.clamp = *rc::gen::element(0.01f, -0.01f);
      ds.bias = b;
    }
    ds.clamp = *rc::gen::inRange(0, 8) == 0;
    st.depth = ds;
  }
  if (fb.stencil && *rc::gen::inRange(0, 2) == 0) st.stencil = StencilState{pick_stencil_face(), pick_stencil_face()};
  if (*rc::gen::inRange(0, 6) == 0)
    st.alpha_test = AlphaTest{pick_enum<CompareOp>(8), *rc::gen::element(0.0f, 0.25f, 0.5f, 1.0f, 0.3f)};
  if (*rc::gen::inRange(0, 3) == 0) {
    Blend b;
    b.color = {pick_enum<BlendFactor>(15), pick_enum<BlendFactor>(15), pick_enum<BlendOp>(5)};
    b.alpha = {pick_enum<BlendFactor>(15), pick_enum<BlendFactor>(15), pick_enum<BlendOp>(5)};
    if (*rc::gen::inRange(0, 3) == 0) b.constant = pick_rgba();
    st.blend = b;
  }
  if (*rc::gen::inRange(0, 8) == 0)
    st.write_mask = {bool(*rc::gen::inRange(0, 2)), bool(*rc::gen::inRange(0, 2)), bool(*rc::gen::inRange(0, 2)), true};
  if (lit && *rc::gen::inRange(0, 2) == 0) pick_shading(d);
  return d;
}

// Texturing (drawn after everything else, so a seed's untextured scene is the one it always
// was): 1-2 small textures (checker, gradient, data, texel ids; rgba8 or rgba32f; generated
// mipmaps sometimes) and samplers with every address mode, filter, mip mode, bias, LOD range and
// anisotropy; each draw textured with probability 1/2, any texture function, mostly the uv
// projector (uv on a 1/8 grid in [-2, 3], sometimes huge), else a projector from the position.
void pick_texturing(Scene& s) {
  const int nt = *rc::gen::inRange(1, 3);
  for (int i = 0; i < nt; ++i) {
    Texture t;
    t.width = std::uint32_t(*rc::gen::element(1, 2, 3, 4, 8));
    t.height = std::uint32_t(*rc::gen::element(1, 2, 4, 5, 8));
    t.format = *rc::gen::inRange(0, 4) == 0 ? TextureFormat::rgba32f : TextureFormat::rgba8;
    switch (*rc::gen::inRange(0, 4)) {
      case 0: {
        Checker c;
        c.size = std::uint32_t(*rc::gen::inRange(1, 3));
        c.a = pick_rgba(), c.b = pick_rgba();
        t.source = c;
        break;
      }
      case 1: {
        Gradient g;
        g.from = pick_rgba(), g.to = pick_rgba();
        g.axis = *rc::gen::element(Axis::x, Axis::y);
        t.source = g;
        break;
      }
      case 2: {
        TexelData d;
        for (std::uint32_t k = 0; k < t.width * t.height; ++k) d.texels.push_back(pick_rgba());
        t.source = d;
        break;
      }
      default: t.source = TexelIds{};
    }
    if (*rc::gen::inRange(0, 2)) t.mipmaps = MipmapSource::generate;
    s.textures["t" + std::to_string(i)] = t;
    Sampler sm;
    sm.address = {pick_enum<AddressMode>(5), pick_enum<AddressMode>(5)};
    sm.border = *rc::gen::element(Vec4{0, 0, 0, 0}, Vec4{0, 0, 0, 1}, Vec4{1, 1, 1, 1});
    sm.mag = pick_enum<Filter>(2), sm.min = pick_enum<Filter>(2);
    sm.mip = pick_enum<MipMode>(3);
    if (*rc::gen::inRange(0, 3) == 0) sm.lod_bias = float(*rc::gen::inRange(-8, 9)) * 0.5f;
    if (*rc::gen::inRange(0, 4) == 0) sm.min_lod = float(*rc::gen::inRange(0, 5)) * 0.5f;
    if (*rc::gen::inRange(0, 4) == 0) sm.max_lod = sm.min_lod + float(*rc::gen::inRange(0, 5)) * 0.5f;
    if (*rc::gen::inRange(0, 4) == 0) sm.anisotropy = float(*rc::gen::element(2, 4, 16));
    s.samplers["s" + std::to_string(i)] = sm;
  }
  for (Draw& d : s.draws) {
    if (*rc::gen::inRange(0, 2)) continue;
    TextureBinding b;
    b.texture = "t" + std::to_string(*rc::gen::inRange(0, nt));
    b.sampler = "s" + std::to_string(*rc::gen::inRange(0, nt));
    b.function = pick_enum<TextureFunction>(4);
    const std::size_t nv = d.vertices.position.size();
    if (*rc::gen::inRange(0, 4) != 0) {
      const bool huge = *rc::gen::inRange(0, 10) == 0;
      for (std::size_t k = 0; k < nv; ++k) {
        const float u = float(*rc::gen::inRange(-16, 25)) / 8.0f, v = float(*rc::gen::inRange(-16, 25)) / 8.0f;
        d.vertices.uv.push_back(huge ? Vec2{u * 4096.0f, v} : Vec2{u, v});
      }
    } else {
      b.projector.type = static_cast<ProjectorType>(*rc::gen::inRange(1, 5));
      b.projector.input = ProjectorInput::position;
      b.projector.axis = pick_enum<Axis>(3);
      if (d.space == Space::clip && d.vertices.world_position.size() != nv) {
        d.vertices.world_position.clear();
        for (std::size_t k = 0; k < nv; ++k)
          d.vertices.world_position.push_back({float(*rc::gen::inRange(-8, 9)) / 4.0f,
                                               float(*rc::gen::inRange(-8, 9)) / 4.0f,
                                               float(*rc::gen::inRange(-8, 9)) / 4.0f});
      }
    }
    d.texture = b;
  }
}

}  // namespace

rc::Gen<Scene> gen_scene(SceneGenOptions o) {
  return rc::gen::exec([o] {
    Scene s;
    s.name = "generated";
    Framebuffer& fb = s.framebuffer;
    if (*rc::gen::inRange(0, 3)) {
      fb.width = *rc::gen::element(8u, 16u, 32u);
      fb.height = *rc::gen::element(8u, 16u, 32u);
    } else {
      fb.width = std::uint32_t(*rc::gen::inRange(1, int(o.max_size) + 1));
      fb.height = std::uint32_t(*rc::gen::inRange(1, int(o.max_size) + 1));
    }
    fb.width = std::min(fb.width, o.max_size), fb.height = std::min(fb.height, o.max_size);
    fb.color = *rc::gen::inRange(0, 6) == 0 ? ColorFormat::rgba32f : ColorFormat::rgba8;
    fb.depth = pick_enum<DepthFormat>(4);
    fb.stencil = *rc::gen::inRange(0, 3) == 0;
    fb.clear.color = pick_rgba();
    fb.clear.depth = *rc::gen::element(1.0f, 0.5f, 0.0f, 0.75f);
    fb.clear.stencil = std::uint32_t(*rc::gen::element(0, 1, 255, 128));
    if (*rc::gen::inRange(0, 6) == 0) {
      Scissor sc;
      sc.x = *rc::gen::inRange(0, int(fb.width));
      sc.y = *rc::gen::inRange(0, int(fb.height));
      sc.width = std::uint32_t(*rc::gen::inRange(1, int(fb.width) + 1));
      sc.height = std::uint32_t(*rc::gen::inRange(1, int(fb.height) + 1));
      s.scissor = sc;
    }
    if (*rc::gen::inRange(0, 6) == 0) {
      Viewport vp;
      vp.x = float(*rc::gen::inRange(-4, int(fb.width) / 2 + 1));
      vp.y = float(*rc::gen::inRange(-4, int(fb.height) / 2 + 1));
      vp.width = float(*rc::gen::inRange(1, int(fb.width) + 5));
      vp.height = float(*rc::gen::inRange(1, int(fb.height) + 5)) * (*rc::gen::inRange(0, 4) == 0 ? -1.0f : 1.0f);
      if (vp.height < 0) vp.y -= vp.height;
      vp.min_depth = *rc::gen::element(0.0f, 0.25f);
      vp.max_depth = *rc::gen::element(1.0f, 0.75f, 0.0f);
      s.viewport = vp;
    }
    const bool camera = o.object_space && *rc::gen::inRange(0, 3) == 0;
    if (camera) {
      Camera c;
      LookAt l;
      l.eye = {float(*rc::gen::inRange(-2, 3)), float(*rc::gen::inRange(-1, 3)), float(*rc::gen::inRange(2, 6))};
      c.view = l;
      Perspective p;
      p.fovy_deg = *rc::gen::element(45.0f, 60.0f, 90.0f);
      p.aspect = float(fb.width) / float(fb.height);
      p.near = *rc::gen::element(0.1f, 0.5f, 1.0f);
      p.far = *rc::gen::element(10.0f, 100.0f);
      c.projection = p;
      s.camera = c;
    }
    // A third of the scenes are lit (half their draws shaded).
    const int nd = *rc::gen::inRange(1, o.max_draws + 1);
    const bool lit = o.lighting && *rc::gen::inRange(0, 3) == 0;
    if (lit) pick_lighting(s);
    for (int i = 0; i < nd; ++i) s.draws.push_back(pick_draw(fb, o, camera, lit));
    // A quarter of the scenes are textured (last: earlier draws of a seed stay as they were).
    if (o.texturing && *rc::gen::inRange(0, 4) == 0) pick_texturing(s);
    return s;
  });
}

Scene sample_scene(std::uint64_t seed, SceneGenOptions o, int size) {
  return gen_scene(o)(rc::Random(seed), size).value();
}

}  // namespace rasterproof::fuzz
