#include "targets/draw_prep.hpp"

#include <algorithm>
#include <array>
#include <cstring>

#include "pipeline/assemble.hpp"
#include "pipeline/shade.hpp"
#include "scene/image.hpp"
#include "scene/passes.hpp"

namespace rasterproof::targets::prep {

namespace {

void to_gpu_matrix(const pipeline::Mat4d& m, float* out) {  // column-major
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out[c * 4 + r] = float(m[r][c]);
}

pipeline::Vec3d world_of(const scene::Draw& d, std::size_t i) {
  if (d.space == scene::Space::object) {
    const scene::Mat4 m = d.model ? *d.model : scene::kIdentity;
    const scene::Vec4& p = d.vertices.position[i];
    double q[4];
    for (int r = 0; r < 4; ++r)
      q[r] = m[r][0] * double(p[0]) + m[r][1] * double(p[1]) + m[r][2] * double(p[2]) + m[r][3] * double(p[3]);
    const double w = q[3] != 0 ? q[3] : 1.0;
    return {q[0] / w, q[1] / w, q[2] / w};
  }
  if (!d.vertices.world_position.empty()) {
    const auto& p = d.vertices.world_position[i];
    return {p[0], p[1], p[2]};
  }
  return {0, 0, 0};
}

PackedDraw pack_draw(const scene::Draw& d, shader::Lit lit) {
  PackedDraw out;
  const std::size_t n = d.vertices.position.size();
  const auto& V = d.vertices;
  std::vector<pipeline::Vec3d> normals;  // world-space normals computed here (average / face)
  const bool average = lit != shader::Lit::none && d.shading && d.shading->normals == scene::NormalSource::average;
  const bool face = lit == shader::Lit::flat && !average && V.normal.empty() && scene::is_triangle(d.topology);
  if (average) {
    std::vector<pipeline::Vec3d> world(n);
    for (std::size_t i = 0; i < n; ++i) world[i] = world_of(d, i);
    std::vector<std::array<std::uint32_t, 3>> tris;
    for (const auto& p : pipeline::assemble(d.topology, n, d.indices, scene::ProvokingVertex::first))
      if (p.count == 3) tris.push_back({p.v[0], p.v[1], p.v[2]});
    normals = pipeline::average_normals(world, tris);
    out.world_normals = true;
  }
  auto emit = [&](std::size_t i, const pipeline::Vec3d* n_override) {
    float f[20] = {};
    for (int k = 0; k < 4; ++k) f[k] = V.position[i][k];
    for (int k = 0; k < 4; ++k) f[4 + k] = V.color.empty() ? 1.0f : V.color[i][k];
    if (n_override) {
      for (int k = 0; k < 3; ++k) f[8 + k] = float((*n_override)[k]);
    } else if (!normals.empty()) {
      for (int k = 0; k < 3; ++k) f[8 + k] = float(normals[i][k]);
    } else if (!V.normal.empty()) {
      for (int k = 0; k < 3; ++k) f[8 + k] = V.normal[i][k];
    }
    if (!V.uv.empty()) f[11] = V.uv[i][0], f[12] = V.uv[i][1];
    if (!V.world_position.empty())
      for (int k = 0; k < 3; ++k) f[13 + k] = V.world_position[i][k];
    if (d.texture && d.texture->projector.type != scene::ProjectorType::uv) {
      scene::Vec3 in{0, 0, 0};
      if (d.texture->projector.input == scene::ProjectorInput::normal) {
        if (!V.normal.empty()) in = V.normal[i];
      } else if (d.space == scene::Space::object) {
        in = {V.position[i][0], V.position[i][1], V.position[i][2]};
      } else if (!V.world_position.empty()) {
        in = V.world_position[i];
      }
      for (int k = 0; k < 3; ++k) f[16 + k] = in[k];
    }
    if (d.bump && !V.tangent.empty())  // a bump-mapped draw's texture, if any, is uv: the slot is free
      for (int k = 0; k < 3; ++k) f[16 + k] = V.tangent[i][k];
    out.v.insert(out.v.end(), f, f + 20);
  };
  if (face) {
    // Flat shading without normals: every triangle gets its face normal (world space) on its
    // three vertices, de-indexed into a list, rotated so that the provoking vertex keeps its
    // place (first: position 0, last: position 2; rotation keeps the winding).
    out.topology = scene::Topology::triangle_list;
    out.world_normals = true;
    for (const auto& p : pipeline::assemble(d.topology, n, d.indices, d.state.provoking_vertex)) {
      if (p.count != 3) continue;
      const auto a = world_of(d, p.v[0]), b = world_of(d, p.v[1]), c = world_of(d, p.v[2]);
      const pipeline::Vec3d e1{b[0] - a[0], b[1] - a[1], b[2] - a[2]};
      const pipeline::Vec3d e2{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
      const pipeline::Vec3d fn = pipeline::normalize(pipeline::cross(e1, e2));
      int pk = 0;
      for (int k = 0; k < 3; ++k)
        if (p.v[k] == p.provoking) pk = k;
      const int want = d.state.provoking_vertex == scene::ProvokingVertex::first ? 0 : 2;
      for (int k = 0; k < 3; ++k) emit(p.v[(pk - want + k + 3) % 3], &fn);
    }
    return out;
  }
  out.topology = d.topology;
  for (std::size_t i = 0; i < n; ++i) emit(i, nullptr);
  if (d.indices) {
    out.indexed = true;
    out.indices = *d.indices;
  }
  return out;
}

shader::Lit lit_of(const scene::Draw& d) {
  if (!d.shading) return shader::Lit::none;
  switch (d.shading->model) {
    case scene::ShadingModel::unlit: return shader::Lit::none;
    case scene::ShadingModel::flat: return shader::Lit::flat;
    case scene::ShadingModel::gouraud: return shader::Lit::gouraud;
    case scene::ShadingModel::phong: return shader::Lit::phong;
  }
  return shader::Lit::none;
}

void copy_matrix_identity(float* out) {
  for (int i = 0; i < 16; ++i) out[i] = (i % 5 == 0) ? 1.0f : 0.0f;
}

// The draw's shader features but its lighting (add_lighting) and texturing (prepare_draw).
shader::ShaderKey base_shader_key(const scene::Scene& s, const scene::Draw& d, shader::Lit lit) {
  shader::ShaderKey key;
  key.object = d.space == scene::Space::object;
  key.lit = lit;
  key.vertex_color = !d.vertices.color.empty();
  key.interpolation = d.state.interpolation;
  if (d.state.alpha_test && d.state.alpha_test->compare != scene::CompareOp::always) {
    key.alpha_test = d.state.alpha_test->compare;
    key.alpha_clamp = s.framebuffer.color == scene::ColorFormat::rgba8;
  }
  key.point_size = d.topology == scene::Topology::point_list ||
                   (scene::is_triangle(d.topology) && d.state.polygon_mode == scene::PolygonMode::point);
  return key;
}

// The draw's matrices (the normal matrix the identity: add_lighting sets it), alpha-test reference and
// point size.
shader::DrawUniforms base_uniforms(const scene::Draw& d, const pipeline::Mat4d& cam) {
  shader::DrawUniforms u{};
  const scene::Mat4 model = d.model ? *d.model : scene::kIdentity;
  to_gpu_matrix(pipeline::multiply(cam, pipeline::to_double(model)), u.mvp);
  to_gpu_matrix(pipeline::to_double(model), u.model);
  copy_matrix_identity(u.normal_matrix);
  // The reference clamped to [0, 1] (GL's alpha test; the reference pipeline and the oracle).
  u.misc[0] = d.state.alpha_test ? std::clamp(d.state.alpha_test->reference, 0.0f, 1.0f) : 0;
  u.misc[1] = d.state.point_size;
  return u;
}

// A lit draw's lighting in its key and uniforms: the specular terms, the normal matrix (object draws
// whose normals are not computed on the CPU), eye, material, ambient light and the lights (at most
// kMaxShaderLights).
void add_lighting(const scene::Scene& s, const scene::Draw& d, bool world_normals, shader::ShaderKey& key,
                  shader::DrawUniforms& u) {
  const scene::Mat4 model = d.model ? *d.model : scene::kIdentity;
  std::size_t nlights = 0;
  const pipeline::LightingModel lm = pipeline::make_lighting_model(s, *d.shading);
  // Reflection and viewer change the shader only with a specular term.
  key.specular = lm.specular;
  if (lm.specular) key.reflection = lm.reflection, key.local_viewer = lm.local_viewer;
  if (key.object && !world_normals) {
    const pipeline::Mat3d nm = pipeline::normal_matrix(model);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) u.normal_matrix[c * 4 + r] = float(nm[r][c]);
  }
  for (int k = 0; k < 3; ++k) {
    u.eye[k] = float(lm.eye[k]);
    u.ka_alpha[k] = lm.material.ambient[k];
    u.kd[k] = lm.material.diffuse[k];
    u.ks_n[k] = lm.material.specular[k];
    u.ambient[k] = float(lm.ambient_light[k]);
  }
  u.ka_alpha[3] = lm.material.alpha;
  u.ks_n[3] = lm.material.shininess;
  for (const pipeline::ResolvedLight& l : lm.lights) {
    if (nlights >= std::size_t(shader::kMaxShaderLights)) break;
    shader::LightKey lk;
    lk.type = l.type;
    lk.attenuated = l.attenuated;
    lk.cone = l.type == scene::LightType::spot && l.cos_cutoff > -1.5;
    key.lights.push_back(lk);
    shader::GpuLight& g = u.lights[nlights++];
    for (int k = 0; k < 3; ++k) {
      g.color[k] = float(l.color[k]);
      g.position[k] = float(l.position[k]);
      g.direction[k] = float(l.type == scene::LightType::directional ? l.to_light[k] : l.spot_dir[k]);
    }
    g.direction[3] = float(l.exponent);
    g.params[0] = float(l.c1);
    g.params[1] = float(l.c2);
    g.params[2] = float(l.c3);
    g.params[3] = float(l.cos_cutoff);
  }
}

// An environment map's reflection vector in the key and the uniforms: the eye (with a camera) and,
// for an object draw whose normals are not computed on the CPU, the normal matrix (as a lit
// draw's, add_lighting).
void add_reflection(const scene::Scene& s, const scene::Draw& d, bool world_normals, shader::ShaderKey& key,
                    shader::DrawUniforms& u) {
  key.env_reflection = true;
  pipeline::Vec3d eye{0, 0, 0};
  key.env_local_viewer = pipeline::scene_eye(s, eye);
  for (int k = 0; k < 3; ++k) u.eye[k] = float(eye[k]);
  if (key.object && !world_normals) {
    const pipeline::Mat3d nm = pipeline::normal_matrix(d.model ? *d.model : scene::kIdentity);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) u.normal_matrix[c * 4 + r] = float(nm[r][c]);
  }
}

// A shadow map in the key (its light marked: the scene's index among the lights that are not
// ambient) and the uniforms (its matrix column-major, its bias).
void add_shadow(const scene::Scene& s, const scene::Shadow& m, shader::ShaderKey& key, shader::DrawUniforms& u) {
  const std::size_t k = scene::non_ambient_index(s, m.light);
  if (k >= key.lights.size()) return;  // no such light in the shader: nothing to shadow
  key.shadowed = true;
  key.lights[k].shadowed = true;
  const scene::Mat4 mat = scene::shadow_matrix_of(s, m);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) u.shadow[c * 4 + r] = mat[std::size_t(r)][std::size_t(c)];
  u.shadow_params[0] = m.bias;
}

}  // namespace

PreparedDraw prepare_draw(const scene::Scene& s, const scene::Draw& d, const pipeline::Mat4d& cam) {
  PreparedDraw p;
  const shader::Lit lit = lit_of(d);
  p.packed = pack_draw(d, lit);
  p.key = base_shader_key(s, d, lit);
  p.uniform_bytes = shader::uniform_bytes(s.lights.size());
  p.uniforms = base_uniforms(d, cam);
  if (lit != shader::Lit::none) add_lighting(s, d, p.packed.world_normals, p.key, p.uniforms);
  if (d.texture) {
    p.key.textured = true;
    p.key.projector = d.texture->projector.type;
    p.key.axis = d.texture->projector.axis;
    p.key.function = d.texture->function;
    if (scene::is_environment_map(d.texture->projector))
      add_reflection(s, d, p.packed.world_normals, p.key, p.uniforms);
  }
  if (d.displacement) {
    p.key.displaced = true;
    p.key.displaced_texin = d.texture && d.texture->projector.type != scene::ProjectorType::uv &&
                            d.texture->projector.input == scene::ProjectorInput::position;
    p.uniforms.misc[2] = d.displacement->scale;
  }
  if (d.bump && lit == shader::Lit::phong) {
    p.key.bumped = true;
    const std::array<float, 2> step = scene::texel_step(s.textures.at(d.bump->texture));
    p.uniforms.bump[0] = step[0];
    p.uniforms.bump[1] = step[1];
    p.uniforms.bump[2] = d.bump->scale;
  }
  if (d.shadow && lit == shader::Lit::phong) add_shadow(s, *d.shadow, p.key, p.uniforms);
  return p;
}

std::size_t texel_bytes(scene::TextureFormat f) { return f == scene::TextureFormat::rgba32f ? 16 : 4; }

void level_bytes(const scene::MipLevel& lv, scene::TextureFormat f, unsigned char* dst) {
  if (f == scene::TextureFormat::rgba32f) {
    std::memcpy(dst, lv.texels.data(), lv.texels.size() * 16);
    return;
  }
  for (std::size_t t = 0; t < lv.texels.size(); ++t)
    for (int k = 0; k < 4; ++k) dst[t * 4 + k] = static_cast<unsigned char>(image::float_to_unorm(lv.texels[t][k], 8));
}

std::array<float, 4> clear_color(const scene::Framebuffer& fb) {
  std::array<float, 4> c{};
  for (int k = 0; k < 4; ++k)
    c[std::size_t(k)] = fb.color == scene::ColorFormat::rgba8
                            ? float(image::float_to_unorm(fb.clear.color[k], 8)) / 255.0f
                            : fb.clear.color[k];
  return c;
}

}  // namespace rasterproof::targets::prep
