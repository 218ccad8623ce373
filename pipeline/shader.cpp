#include "pipeline/shader.hpp"

#include <algorithm>
#include <cmath>

#include "pipeline/assemble.hpp"
#include "pipeline/phong_kernel.hpp"
#include "scene/passes.hpp"

namespace rasterproof::pipeline {

namespace {

Vec3d v3(const float* p) { return {p[0], p[1], p[2]}; }

// ---- the fragment functions: one instantiation per (lighting model, texturing) ----

// What lighting a fragment needs, from the varyings `v` (Phong) or the flat varyings.
struct LitInputs {
  Vec3d P, N, ka, kd;
  double alpha;
  double visibility = 1;  // a shadow map's compare
};

LitInputs lit_inputs(const DrawShader& sh, const float* v, const double* face_n) {
  const float* c = v + kColorVarying;
  const scene::Material& m = sh.lighting.material;
  LitInputs in;
  in.ka = {m.ambient[0], m.ambient[1], m.ambient[2]};
  in.kd = {m.diffuse[0], m.diffuse[1], m.diffuse[2]};
  in.alpha = m.alpha;
  if (sh.vertex_color) {
    in.ka = in.kd = {c[0], c[1], c[2]};
    in.alpha *= c[3];
  }
  in.P = v3(v + sh.world_slot);
  if (sh.normal_slot >= 0)
    in.N = normalize(v3(v + sh.normal_slot));
  else
    in.N = {face_n[0], face_n[1], face_n[2]};
  if (sh.bumped) in.N = bump_normal(sh, v, in.N);
  if (sh.shadowed) in.visibility = shadow_visibility(sh, in.P);
  return in;
}

// Lit colour of one fragment from the varyings `v` (Phong) or the flat varyings.
template <LitModel kLit>
Vec4d lit_color(const DrawShader& sh, const float* v, const double* face_n) {
  if constexpr (kLit == LitModel::none || kLit == LitModel::gouraud) {
    const float* c = v + kColorVarying;
    return {c[0], c[1], c[2], c[3]};
  } else {
    const LitInputs in = lit_inputs(sh, v, face_n);
    const auto I = shade(sh.lighting, in.P, in.N, in.ka, in.kd, in.visibility);
    return {I[0], I[1], I[2], in.alpha};
  }
}

// The draw's interpolation of varying slot range [slot, slot+n) at weights b (perspective:
// Vulkan's formula with the vertices' 1/w; noperspective: linear; flat: the provoking value).
void eval_at(const DrawShader& sh, const PrimitiveAttributes& p, const double b[3], int slot, int n, double* out) {
  if (sh.interpolation == scene::Interpolation::flat) {
    for (int k = 0; k < n; ++k) out[k] = p.flat[slot + k];
    return;
  }
  if (sh.interpolation == scene::Interpolation::noperspective) {
    for (int k = 0; k < n; ++k)
      out[k] = b[0] * p.var[0][slot + k] + b[1] * p.var[1][slot + k] + b[2] * p.var[2][slot + k];
    return;
  }
  const double w0 = b[0] * p.inv_w[0], w1 = b[1] * p.inv_w[1], w2 = b[2] * p.inv_w[2];
  const double den = w0 + w1 + w2;
  for (int k = 0; k < n; ++k)
    out[k] = (w0 * p.var[0][slot + k] + w1 * p.var[1][slot + k] + w2 * p.var[2][slot + k]) / den;
}

std::array<double, 2> tex_coords(const DrawShader& sh, const double* in) {
  if (sh.tex_components == 2) return {in[0], in[1]};
  return project(sh.projector, {in[0], in[1], in[2]});
}

// The reflection vector R = 2 (N.V) N - V at world position P with normal n (renormalised; 0
// for a zero normal), V towards the eye (or (0, 0, 1) without a camera).
void reflection_vector(const DrawShader& sh, const Vec3d& P, const Vec3d& n, double* R) {
  const Vec3d N = normalize(n);
  const Vec3d V =
      sh.local_viewer ? normalize(Vec3d{sh.eye[0] - P[0], sh.eye[1] - P[1], sh.eye[2] - P[2]}) : Vec3d{0, 0, 1};
  const double nv = N[0] * V[0] + N[1] * V[1] + N[2] * V[2];
  for (int k = 0; k < 3; ++k) R[k] = 2 * nv * N[k] - V[k];
}

// The projector's input of a fragment from its varyings `var` (the reflection vector from the
// world position and normal, or the interpolated input itself).
template <typename T>
void tex_input(const DrawShader& sh, const PrimitiveAttributes& p, const T* var, double* in) {
  if (sh.reflection) {
    const Vec3d n = sh.reflection_face_normal
                        ? Vec3d{p.face_normal[0], p.face_normal[1], p.face_normal[2]}
                        : Vec3d{var[sh.normal_slot], var[sh.normal_slot + 1], var[sh.normal_slot + 2]};
    reflection_vector(sh, {var[sh.world_slot], var[sh.world_slot + 1], var[sh.world_slot + 2]}, n, in);
    return;
  }
  for (int k = 0; k < sh.tex_components; ++k) in[k] = var[sh.tex_slot + k];
}

// (s, t) of fragment i and their fine derivatives from its 2x2 quad.
void coords_and_derivatives(const DrawShader& sh, const PrimitiveAttributes& p, const FragmentBatch& f, int i,
                            std::array<double, 2>& st, Derivatives& d) {
  double in[3] = {0, 0, 0};
  tex_input(sh, p, f.var[i], in);
  st = tex_coords(sh, in);
  const double b[3] = {f.b[0][i], f.b[1][i], f.b[2][i]};
  if (p.db_dx[0] == 0 && p.db_dx[1] == 0 && p.db_dx[2] == 0 && p.db_dy[0] == 0 && p.db_dy[1] == 0 && p.db_dy[2] == 0)
    return;  // lines and points: no derivatives
  auto at = [&](int ox, int oy) {
    double bb[3], v[3] = {0, 0, 0};
    for (int k = 0; k < 3; ++k) bb[k] = b[k] + p.db_dx[k] * ox + p.db_dy[k] * oy;
    if (sh.reflection) {
      double var[kMaxVaryings] = {};  // the world position and normal at the neighbour
      eval_at(sh, p, bb, sh.world_slot, 3, var + sh.world_slot);
      eval_at(sh, p, bb, sh.normal_slot, 3, var + sh.normal_slot);
      tex_input(sh, p, var, v);
    } else {
      eval_at(sh, p, bb, sh.tex_slot, sh.tex_components, v);
    }
    return tex_coords(sh, v);
  };
  // Quad columns x0 = x & ~1, x0 + 1; rows likewise (floor to even, negatives included).
  const int ox0 = (f.x[i] & 1) ? -1 : 0, oy0 = (f.y[i] & 1) ? -1 : 0;
  const auto a = at(ox0, 0), bx = at(ox0 + 1, 0);
  const auto c = at(0, oy0), by = at(0, oy0 + 1);
  d.dsdx = bx[0] - a[0];
  d.dtdx = bx[1] - a[1];
  d.dsdy = by[0] - c[0];
  d.dtdy = by[1] - c[1];
}

template <LitModel kLit, bool kTextured>
void fragment_fn(const DrawShader& sh, const PrimitiveAttributes& p, FragmentBatch& f) {
  Vec4d flat{};
  if constexpr (kLit == LitModel::flat) flat = lit_color<kLit>(sh, p.flat, p.face_normal);
  for (int i = 0; i < f.count; ++i) {
    if constexpr (kLit == LitModel::phong && !kTextured) {
      phong_fragment_color(sh, f.var[i], p.face_normal, f.color[i]);
      continue;
    }
    Vec4d c;
    if constexpr (kLit == LitModel::flat)
      c = flat;
    else
      c = lit_color<kLit>(sh, f.var[i], p.face_normal);
    if constexpr (kTextured) {
      std::array<double, 2> st;
      Derivatives d;
      coords_and_derivatives(sh, p, f, i, st, d);
      const Vec4d t = sample(*sh.image, sh.sampler, st[0], st[1], d);
      c = apply_texture_function(sh.function, t, c);
    }
    for (int k = 0; k < 4; ++k) f.color[i][k] = float(c[k]);
  }
}

template <bool kTextured>
FragmentShaderFn pick(LitModel m) {
  switch (m) {
    case LitModel::none: return fragment_fn<LitModel::none, kTextured>;
    case LitModel::flat: return fragment_fn<LitModel::flat, kTextured>;
    case LitModel::gouraud: return fragment_fn<LitModel::gouraud, kTextured>;
    case LitModel::phong: return fragment_fn<LitModel::phong, kTextured>;
  }
  return nullptr;
}

}  // namespace

Vec3d bump_normal(const DrawShader& sh, const float* v, const Vec3d& N) {
  // Step 1: the frame: the renormalised tangent and B = cross(N, T).
  const Vec3d T = normalize(v3(v + sh.tangent_slot));
  const Vec3d B = cross(N, T);
  // Step 2: the height's central differences, one texel step either side of (s, t).
  const double s = v[sh.uv_slot], t = v[sh.uv_slot + 1];
  const auto h = [&](double ds, double dt) {
    return sample_level(*sh.bump_image, 0, sh.bump_sampler.mag, sh.bump_sampler, s + ds, t + dt)[0];
  };
  const double hs = (h(sh.bump_step[0], 0) - h(-sh.bump_step[0], 0)) * 0.5;
  const double ht = (h(0, sh.bump_step[1]) - h(0, -sh.bump_step[1])) * 0.5;
  // Step 3: the normal tilts down the gradient (against it).
  const double k = sh.bump_uphill ? -sh.bump_scale : sh.bump_scale;
  Vec3d n;
  for (int c = 0; c < 3; ++c) n[c] = N[c] - k * (hs * T[c] + ht * B[c]);
  return normalize(n);
}

double shadow_visibility(const DrawShader& sh, const Vec3d& P) {
  // Step 1: the shadow texture's coordinates and the light's depth: c = M (P, 1), c.xyz / c.w.
  double c[4];
  for (std::size_t r = 0; r < 4; ++r)
    c[r] = sh.shadow_matrix[r][0] * P[0] + sh.shadow_matrix[r][1] * P[1] + sh.shadow_matrix[r][2] * P[2] +
           sh.shadow_matrix[r][3];
  const double s = c[0] / c[3], t = c[1] / c[3], z = c[2] / c[3];
  // Step 2: the stored depth there (red, level 0) and the compare with the biased depth.
  const double stored = sample_level(*sh.shadow_image, 0, sh.shadow_sampler.mag, sh.shadow_sampler, s, t)[0];
  return z - sh.shadow_bias <= stored ? 1.0 : 0.0;
}

void phong_fragment_color(const DrawShader& sh, const float* varyings, const double* face_normal, float color[4]) {
  const LitInputs in = lit_inputs(sh, varyings, face_normal);
  const std::array<float, 3> I = shade_float(sh.lighting, in.P, in.N, in.ka, in.kd, in.visibility);
  for (int k = 0; k < 3; ++k) color[k] = I[std::size_t(k)];
  color[3] = float(in.alpha);
}

namespace {

// A bump map's image, sampler, scale and texel step, and its varyings: the world tangent, and the
// uv unless the texture's slots hold it.
void add_bump(const scene::Scene& s, const scene::HeightMap& m, const FaultSet& F, DrawShader& sh, int& slot) {
  sh.bumped = true;
  sh.bump_uphill = F.has(Fault::bump_uphill);
  sh.bump_image = std::make_shared<const scene::TextureImage>(
      scene::build_texture(s.textures.at(m.texture), std::filesystem::path(s.base_dir)));
  sh.bump_sampler = make_sampler_state(s.samplers.at(m.sampler), sampler_faults(F));
  sh.bump_scale = m.scale;
  const std::array<float, 2> step = scene::texel_step(s.textures.at(m.texture));
  sh.bump_step = {step[0], step[1]};
  sh.tangent_slot = slot;
  slot += 3;
  if (sh.tex_slot >= 0 && sh.tex_components == 2) {
    sh.uv_slot = sh.tex_slot;
  } else {
    sh.uv_slot = slot;
    slot += 2;
  }
}

// A shadow map's image, sampler, matrix and bias, and its light marked in the lighting model (the
// scene's light index among the lights that are not ambient).
void add_shadow(const scene::Scene& s, const scene::Shadow& m, const FaultSet& F, DrawShader& sh) {
  sh.shadowed = true;
  sh.shadow_image = std::make_shared<const scene::TextureImage>(
      scene::build_texture(s.textures.at(m.texture), std::filesystem::path(s.base_dir)));
  sh.shadow_sampler = make_sampler_state(s.samplers.at(m.sampler), sampler_faults(F));
  sh.shadow_matrix = to_double(scene::shadow_matrix_of(s, m));
  sh.shadow_bias = F.has(Fault::shadow_bias_sign) ? -double(m.bias) : double(m.bias);
  const std::size_t k = scene::non_ambient_index(s, m.light);
  if (k < sh.lighting.lights.size()) sh.lighting.lights[k].shadowed = true;
}

}  // namespace

SamplerFaults sampler_faults(const FaultSet& F) {
  SamplerFaults sf;
  sf.mirror_off_by_one = F.has(Fault::mirror_off_by_one);
  sf.clamp_edge_as_border = F.has(Fault::clamp_edge_as_border);
  sf.texel_center_missing = F.has(Fault::texel_center_missing);
  sf.bilinear_truncated_weights = F.has(Fault::bilinear_truncated_weights);
  sf.lod_bias_ignored = F.has(Fault::lod_bias_ignored);
  sf.mip_floor = F.has(Fault::mip_floor);
  sf.wrap_precision_float = F.has(Fault::wrap_precision_float);
  return sf;
}

DrawShader make_draw_shader(const scene::Scene& s, const scene::Draw& d, const FaultSet& F, scene::Interpolation mode,
                            int subpixel_bits, Kernels kernels) {
  DrawShader sh;
  sh.interpolation = mode;
  sh.subpixel_bits = subpixel_bits;
  sh.vertex_color = !d.vertices.color.empty();
  if (d.shading && d.shading->model != scene::ShadingModel::unlit) {
    switch (d.shading->model) {
      case scene::ShadingModel::flat: sh.lit = LitModel::flat; break;
      case scene::ShadingModel::gouraud: sh.lit = LitModel::gouraud; break;
      case scene::ShadingModel::phong:
        sh.lit = F.has(Fault::phong_as_gouraud) ? LitModel::gouraud : LitModel::phong;
        break;
      case scene::ShadingModel::unlit: break;
    }
    LightingFaults lf;
    lf.blinn_unnormalized_h = F.has(Fault::blinn_unnormalized_h);
    lf.specular_no_ndotl_guard = F.has(Fault::specular_no_ndotl_guard);
    lf.attenuation_ignored = F.has(Fault::attenuation_ignored);
    lf.spot_exponent_ignored = F.has(Fault::spot_exponent_ignored);
    sh.lighting = make_lighting_model(s, *d.shading, lf);
    sh.normals = d.shading->normals;
    sh.normal_matrix_is_model = F.has(Fault::normal_matrix_is_model);
  }
  int slot = 4;
  sh.reflection = d.texture && scene::is_environment_map(d.texture->projector);
  if (sh.lit == LitModel::flat || sh.lit == LitModel::phong || sh.reflection) {
    sh.world_slot = slot;
    slot += 3;
    const bool has_normals = !d.vertices.normal.empty() || sh.normals == scene::NormalSource::average;
    if (has_normals) {
      sh.normal_slot = slot;
      slot += 3;
    }
  }
  if (sh.reflection) {
    sh.local_viewer = scene_eye(s, sh.eye);
    sh.reflection_face_normal = F.has(Fault::reflection_face_normal);
  }
  if (d.texture) {
    const scene::TextureBinding& tb = *d.texture;
    sh.textured = true;
    sh.image = std::make_shared<const scene::TextureImage>(
        scene::build_texture(s.textures.at(tb.texture), std::filesystem::path(s.base_dir)));
    sh.sampler = make_sampler_state(s.samplers.at(tb.sampler), sampler_faults(F));
    sh.projector.type = tb.projector.type;
    sh.projector.axis = tb.projector.axis;
    sh.projector.cube_face_swap = F.has(Fault::cube_face_swap);
    sh.function = tb.function;
    sh.tex_components = tb.projector.type == scene::ProjectorType::uv ? 2 : 3;
    if (!sh.reflection) {  // the reflection vector is computed per fragment (tex_input)
      sh.tex_slot = slot;
      slot += sh.tex_components;
    }
  }
  if (d.bump && sh.lit == LitModel::phong) add_bump(s, *d.bump, F, sh, slot);
  if (d.shadow && sh.lit == LitModel::phong) add_shadow(s, *d.shadow, F, sh);
  sh.varying_count = slot;
  sh.active = sh.lit != LitModel::none || sh.textured;
  if (sh.active) sh.fragment = sh.textured ? pick<true>(sh.lit) : pick<false>(sh.lit);
  if (sh.lit == LitModel::phong && !sh.textured && !sh.bumped && !sh.shadowed)
    if (const FragmentShaderFn lanes = select_phong_kernel(kernels)) sh.fragment = lanes;
  return sh;
}

void shade_vertices(const DrawShader& sh, const scene::Draw& d, VertexOutput& vo) {
  if (!sh.active) return;
  vo.varying_count = sh.varying_count;
  const std::size_t n = vo.vertices.size();
  const bool object = d.space == scene::Space::object;
  const scene::Mat4 model = d.model ? *d.model : scene::kIdentity;
  const bool lit = sh.lit != LitModel::none || sh.reflection;

  // World positions and normals (only when lighting or a reflection vector needs them).
  std::vector<Vec3d> world(lit ? n : 0), normal(lit ? n : 0, Vec3d{0, 0, 0});
  if (lit) {
    for (std::size_t i = 0; i < n; ++i) {
      if (object) {
        const scene::Vec4& p = d.vertices.position[i];
        double q[4];
        for (int r = 0; r < 4; ++r)
          q[r] = model[r][0] * double(p[0]) + model[r][1] * double(p[1]) + model[r][2] * double(p[2]) +
                 model[r][3] * double(p[3]);
        const double w = q[3] != 0 ? q[3] : 1.0;
        world[i] = {q[0] / w, q[1] / w, q[2] / w};
      } else if (!d.vertices.world_position.empty()) {
        const scene::Vec3& p = d.vertices.world_position[i];
        world[i] = {p[0], p[1], p[2]};
      }
    }
    if (sh.normals == scene::NormalSource::average) {
      std::vector<std::array<std::uint32_t, 3>> tris;
      for (const Primitive& p : assemble(d.topology, n, d.indices, scene::ProvokingVertex::first))
        if (p.count == 3) tris.push_back({p.v[0], p.v[1], p.v[2]});
      normal = average_normals(world, tris);
    } else if (!d.vertices.normal.empty()) {
      const Mat3d nm = !object                     ? Mat3d{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}
                       : sh.normal_matrix_is_model ? upper3x3(model)
                                                   : normal_matrix(model);
      for (std::size_t i = 0; i < n; ++i) {
        const scene::Vec3& v = d.vertices.normal[i];
        normal[i] = normalize(transform(nm, {v[0], v[1], v[2]}));
      }
    }
  }

  for (std::size_t i = 0; i < n; ++i) {
    ClipVertex& v = vo.vertices[i];
    if (sh.lit == LitModel::gouraud) {
      const scene::Material& m = sh.lighting.material;
      Vec3d ka{m.ambient[0], m.ambient[1], m.ambient[2]};
      Vec3d kd{m.diffuse[0], m.diffuse[1], m.diffuse[2]};
      double alpha = m.alpha;
      if (sh.vertex_color) {
        const float* c = &v.varyings[kColorVarying];
        ka = kd = {c[0], c[1], c[2]};
        alpha *= c[3];
      }
      const std::array<float, 3> I = shade_float(sh.lighting, world[i], normal[i], ka, kd);
      for (int k = 0; k < 3; ++k) v.varyings[kColorVarying + k] = I[std::size_t(k)];
      v.varyings[kColorVarying + 3] = float(alpha);
    }
    if (sh.world_slot >= 0)
      for (int k = 0; k < 3; ++k) v.varyings[sh.world_slot + k] = float(world[i][k]);
    if (sh.normal_slot >= 0)
      for (int k = 0; k < 3; ++k) v.varyings[sh.normal_slot + k] = float(normal[i][k]);
    if (sh.tangent_slot >= 0) {
      const scene::Vec3& t = d.vertices.tangent[i];
      const Vec3d T = normalize(object ? transform(upper3x3(model), {t[0], t[1], t[2]}) : Vec3d{t[0], t[1], t[2]});
      for (int k = 0; k < 3; ++k) v.varyings[sh.tangent_slot + k] = float(T[k]);
    }
    if (sh.uv_slot >= 0 && sh.uv_slot != sh.tex_slot) {
      v.varyings[sh.uv_slot] = d.vertices.uv[i][0];
      v.varyings[sh.uv_slot + 1] = d.vertices.uv[i][1];
    }
    if (sh.tex_slot >= 0) {
      if (sh.tex_components == 2) {
        v.varyings[sh.tex_slot] = d.vertices.uv[i][0];
        v.varyings[sh.tex_slot + 1] = d.vertices.uv[i][1];
      } else {
        // The projector's input: object-space position or normal (clip draws: world_position
        // or the world normal).
        const bool from_normal = d.texture->projector.input == scene::ProjectorInput::normal;
        scene::Vec3 in{0, 0, 0};
        if (from_normal)
          in = d.vertices.normal[i];
        else if (object)
          in = {d.vertices.position[i][0], d.vertices.position[i][1], d.vertices.position[i][2]};
        else
          in = d.vertices.world_position[i];
        for (int k = 0; k < 3; ++k) v.varyings[sh.tex_slot + k] = in[k];
      }
    }
  }
}

Vec3d face_normal(const DrawShader& sh, const ClipVertex& a, const ClipVertex& b, const ClipVertex& c) {
  if (sh.world_slot < 0) return {0, 0, 0};
  const Vec3d pa = v3(&a.varyings[sh.world_slot]), pb = v3(&b.varyings[sh.world_slot]),
              pc = v3(&c.varyings[sh.world_slot]);
  const Vec3d e1{pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2]};
  const Vec3d e2{pc[0] - pa[0], pc[1] - pa[1], pc[2] - pa[2]};
  return normalize(cross(e1, e2));
}

}  // namespace rasterproof::pipeline
