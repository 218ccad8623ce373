#include "targets/shader_source.hpp"

#include <sstream>

namespace rasterproof::targets::shader {

namespace {

const char* glsl_compare(scene::CompareOp op) {
  switch (op) {
    case scene::CompareOp::never: return nullptr;
    case scene::CompareOp::less: return "<";
    case scene::CompareOp::equal: return "==";
    case scene::CompareOp::less_or_equal: return "<=";
    case scene::CompareOp::greater: return ">";
    case scene::CompareOp::not_equal: return "!=";
    case scene::CompareOp::greater_or_equal: return ">=";
    case scene::CompareOp::always: return nullptr;
  }
  return nullptr;
}

const char* qualifier(scene::Interpolation m) {
  switch (m) {
    case scene::Interpolation::perspective: return "";
    case scene::Interpolation::noperspective: return "noperspective ";
    case scene::Interpolation::flat: return "flat ";
  }
  return "";
}

// The version line (and the extensions GLSL 3.30 needs for the layouts below).
const char* version_line(GlslDialect d) {
  switch (d) {
    case GlslDialect::vulkan: return "#version 450\n";
    case GlslDialect::gl450: return "#version 450 core\n";
    case GlslDialect::gl330:
      return "#version 330 core\n"
             "#extension GL_ARB_shading_language_420pack : require\n"
             "#extension GL_ARB_separate_shader_objects : require\n";
  }
  return "";
}

// The layout qualifier's resource part: Vulkan names descriptor set 0, OpenGL the binding alone.
std::string resource(GlslDialect d, int binding) {
  return (d == GlslDialect::vulkan ? "set = 0, binding = " : "binding = ") + std::to_string(binding);
}

std::string uniform_block(const ShaderKey& k, GlslDialect d) {
  std::ostringstream o;
  o << "struct Light { vec4 color; vec4 position; vec4 direction; vec4 params; };\n"
       "layout("
    << resource(d, 0)
    << ", std140) uniform U {\n"
       "  mat4 mvp; mat4 model; mat4 normal_matrix; vec4 eye; vec4 ka_alpha; vec4 kd;\n"
       "  vec4 ks_n; vec4 ambient; vec4 misc; vec4 bump; mat4 shadow; vec4 shadow_params;\n"
       "  Light lights["
    << (k.lights.empty() ? 1 : k.lights.size()) << "];\n} u;\n";
  return o.str();
}

// The lighting function: only the terms of this key's lights and reflection.
std::string lighting_function(const ShaderKey& k) {
  std::ostringstream o;
  o << "vec3 light(vec3 P, vec3 N, vec3 ka, vec3 kd) {\n"
       "  vec3 I = ka * u.ambient.rgb;\n";
  if (k.specular) o << (k.local_viewer ? "  vec3 V = normalize(u.eye.xyz - P);\n" : "  vec3 V = vec3(0, 0, 1);\n");
  for (std::size_t i = 0; i < k.lights.size(); ++i) {
    const LightKey& l = k.lights[i];
    o << "  {\n    float f = 1.0;\n";
    if (l.type == scene::LightType::directional) {
      o << "    vec3 L = u.lights[" << i << "].direction.xyz;\n";
    } else {
      o << "    vec3 d = u.lights[" << i << "].position.xyz - P;\n"
        << "    float dist = length(d);\n"
        << "    vec3 L = dist > 0.0 ? d / dist : vec3(0);\n";
      if (l.attenuated)
        o << "    vec4 a = u.lights[" << i << "].params;\n"
          << "    f = min(1.0, 1.0 / (a.x + a.y * dist + a.z * dist * dist));\n";
      if (l.type == scene::LightType::spot) {
        o << "    float sc = -dot(L, u.lights[" << i << "].direction.xyz);\n";
        if (l.cone) o << "    if (sc < u.lights[" << i << "].params.w) f = 0.0; else\n";
        // x^0 = 1 (the reference's std::pow); GLSL leaves pow(0, y <= 0) undefined (lavapipe: 0).
        o << "    f *= u.lights[" << i << "].direction.w == 0.0 ? 1.0 : pow(max(sc, 0.0), u.lights[" << i
          << "].direction.w);\n";
      }
    }
    if (l.shadowed) o << "    f *= shadow_visibility(P);\n";
    o << "    float ndotl = dot(N, L);\n"
      << "    vec3 c = kd * max(ndotl, 0.0);\n";
    if (k.specular) {
      o << "    if (ndotl > 0.0) {\n";
      if (k.reflection == scene::Reflection::phong)
        o << "      vec3 R = 2.0 * N * ndotl - L;\n"
          << "      c += u.ks_n.rgb * (u.ks_n.w == 0.0 ? 1.0 : pow(max(dot(R, V), 0.0), u.ks_n.w));\n";
      else
        o << "      vec3 H = normalize(L + V);\n"
          << "      c += u.ks_n.rgb * (u.ks_n.w == 0.0 ? 1.0 : pow(max(dot(N, H), 0.0), u.ks_n.w));\n";
      o << "    }\n";
    }
    o << "    I += f * u.lights[" << i << "].color.rgb * c;\n  }\n";
  }
  o << "  return clamp(I, 0.0, 1.0);\n}\n";
  return o.str();
}

// A shadow map's compare (ShaderKey::shadowed).
const char* shadow_function() {
  return "float shadow_visibility(vec3 P) {\n"
         "  vec4 c = u.shadow * vec4(P, 1.0);\n"
         "  vec3 q = c.xyz / c.w;\n"
         "  return q.z - u.shadow_params.x <= textureLod(shadow_map, q.xy, 0.0).r ? 1.0 : 0.0;\n"
         "}\n";
}

// A bump map's tilted normal (ShaderKey::bumped).
const char* bump_function() {
  return "vec3 bump_normal(vec3 N, vec3 T, vec2 uv) {\n"
         "  vec3 Tn = dot(T, T) > 0.0 ? normalize(T) : vec3(0);\n"
         "  vec3 B = cross(N, Tn);\n"
         "  float hs = (textureLod(bump, vec2(uv.x + u.bump.x, uv.y), 0.0).r -\n"
         "              textureLod(bump, vec2(uv.x - u.bump.x, uv.y), 0.0).r) * 0.5;\n"
         "  float ht = (textureLod(bump, vec2(uv.x, uv.y + u.bump.y), 0.0).r -\n"
         "              textureLod(bump, vec2(uv.x, uv.y - u.bump.y), 0.0).r) * 0.5;\n"
         "  vec3 n = N - u.bump.z * (hs * Tn + ht * B);\n"
         "  return dot(n, n) > 0.0 ? normalize(n) : vec3(0);\n"
         "}\n";
}

std::string projector_function(const ShaderKey& k) {
  std::ostringstream o;
  o << "const float PI = 3.14159265358979323846;\n";
  if (k.projector == scene::ProjectorType::uv) {
    o << "vec2 project(vec3 p) { return p.xy; }\n";
    return o.str();
  }
  if (k.projector == scene::ProjectorType::cube) {
    o << "vec2 project(vec3 r) {\n"
         "  vec3 m = abs(r); float face, sc, tc, ma;\n"
         "  if (m.x >= m.y && m.x >= m.z) { face = r.x >= 0.0 ? 0.0 : 1.0; ma = m.x;"
         " sc = r.x >= 0.0 ? -r.z : r.z; tc = -r.y; }\n"
         "  else if (m.y >= m.z) { face = r.y >= 0.0 ? 2.0 : 3.0; ma = m.y; sc = r.x;"
         " tc = r.y >= 0.0 ? r.z : -r.z; }\n"
         "  else { face = r.z >= 0.0 ? 4.0 : 5.0; ma = m.z; sc = r.z >= 0.0 ? r.x : -r.x;"
         " tc = -r.y; }\n"
         "  if (!(ma > 0.0)) return vec2(0);\n"
         "  return vec2((face + 0.5 * (sc / ma + 1.0)) / 6.0, 0.5 * (tc / ma + 1.0));\n}\n";
    return o.str();
  }
  const char* abc = k.axis == scene::Axis::x ? "p.yzx" : k.axis == scene::Axis::y ? "p.zxy" : "p.xyz";
  o << "vec2 project(vec3 p) {\n  vec3 q = " << abc << ";\n";
  if (k.projector == scene::ProjectorType::planar) {
    o << "  return q.xy;\n}\n";
    return o.str();
  }
  if (k.projector == scene::ProjectorType::sphere_map) {
    o << "  float m = 2.0 * sqrt(q.x * q.x + q.y * q.y + (q.z + 1.0) * (q.z + 1.0));\n"
         "  return m > 0.0 ? vec2(q.x / m + 0.5, q.y / m + 0.5) : vec2(0.5);\n}\n";
    return o.str();
  }
  o << "  float psi = atan(q.y, q.x);\n  if (psi < 0.0) psi += 2.0 * PI;\n"
       "  float s = psi / (2.0 * PI);\n";
  if (k.projector == scene::ProjectorType::cylindrical) {
    o << "  return vec2(s, q.z);\n}\n";
    return o.str();
  }
  o << "  float r = length(q);\n"
       "  float theta = r > 0.0 ? acos(clamp(q.z / r, -1.0, 1.0)) : 0.0;\n"
       "  return vec2(s, (PI - theta) / PI);\n}\n";
  return o.str();
}

}  // namespace

std::size_t uniform_bytes(std::size_t lights) {
  return offsetof(DrawUniforms, lights) + sizeof(GpuLight) * (lights == 0 ? 1 : lights);
}

std::string ShaderKey::str() const {
  std::ostringstream o;
  o << "o" << object << "l" << int(lit) << "r" << int(reflection) << "s" << specular << "v" << local_viewer << "c"
    << vertex_color << "L";
  for (const LightKey& l : lights) o << int(l.type) << l.attenuated << l.cone << (l.shadowed ? "h" : "");
  o << "t" << textured;
  if (textured) o << int(projector) << int(axis) << int(function) << "e" << env_reflection << env_local_viewer;
  o << "i" << int(interpolation) << "a" << (alpha_test ? int(*alpha_test) : -1) << alpha_clamp << "p" << point_size;
  if (displaced) o << "d" << displaced_texin;
  if (bumped) o << "b";
  return o.str();
}

ShaderSources generate_glsl(const ShaderKey& k, GlslDialect dialect) {
  const bool lit = k.lit != Lit::none;
  const std::string q = qualifier(k.interpolation);
  const std::string color_q = k.lit == Lit::flat ? "flat " : q;
  const bool phong = k.lit == Lit::phong;
  // World position and normal varyings: Phong lighting, or an environment map's reflection vector.
  const bool world_varyings = phong || (k.textured && k.env_reflection);
  const bool bumped = phong && k.bumped;
  // A bump map's uv: the texture's input where the draw has a (uv) texture, else its own varying.
  const bool bump_uv = bumped && !k.textured;
  ShaderSources s;
  {
    std::ostringstream o;
    o << version_line(dialect)
      << "layout(location = 0) in vec4 a_position;\n"
         "layout(location = 1) in vec4 a_color;\n"
         "layout(location = 2) in vec3 a_normal;\n"
         "layout(location = 3) in vec2 a_uv;\n"
         "layout(location = 4) in vec3 a_world;\n"
         "layout(location = 5) in vec3 a_texin;\n"
      << uniform_block(k, dialect) << "layout(location = 0) " << color_q << "out vec4 v_color;\n";
    if (k.displaced) o << "layout(" << resource(dialect, 2) << ") uniform sampler2D disp;\n";
    if (world_varyings)
      o << "layout(location = 1) " << q << "out vec3 v_world;\n"
        << "layout(location = 2) " << q << "out vec3 v_normal;\n";
    if (k.textured && !k.env_reflection) o << "layout(location = 3) " << q << "out vec3 v_tex;\n";
    if (bumped) o << "layout(location = 4) " << q << "out vec3 v_tangent;\n";
    if (bump_uv) o << "layout(location = 5) " << q << "out vec2 v_uv;\n";
    if (k.lit == Lit::flat || k.lit == Lit::gouraud) o << lighting_function(k);
    o << "void main() {\n";
    // The displacement map first: every later use of the position sees the moved one.
    const char* P = k.displaced ? "pos" : "a_position";
    if (k.displaced)
      o << "  vec4 pos = a_position;\n"
           "  if (dot(a_normal, a_normal) > 0.0)\n"
           "    pos.xyz += pos.w * (u.misc.z * textureLod(disp, a_uv, 0.0).r) * normalize(a_normal);\n";
    o << (k.object ? std::string("  gl_Position = u.mvp * ") + P + ";\n" : "  gl_Position = a_position;\n");
    if (k.point_size) o << "  gl_PointSize = u.misc.y;\n";
    if (lit || world_varyings) {
      if (k.object)
        o << "  vec4 q = u.model * " << P << ";\n"
          << "  vec3 world = q.xyz / (q.w != 0.0 ? q.w : 1.0);\n";
      else
        o << "  vec3 world = a_world;\n";
      o << "  vec3 n = mat3(u.normal_matrix) * a_normal;\n"
           "  vec3 N = dot(n, n) > 0.0 ? normalize(n) : vec3(0);\n";
      if (world_varyings && !phong) o << "  v_world = world;\n  v_normal = N;\n";
    }
    if (lit) {
      o << (k.vertex_color ? "  vec3 ka = a_color.rgb, kd = a_color.rgb;\n"
                             "  float alpha = u.ka_alpha.a * a_color.a;\n"
                           : "  vec3 ka = u.ka_alpha.rgb, kd = u.kd.rgb;\n"
                             "  float alpha = u.ka_alpha.a;\n");
      if (phong)
        o << "  v_world = world;\n  v_normal = N;\n  v_color = vec4(ka, alpha);\n";
      else
        o << "  v_color = vec4(light(world, N, ka, kd), alpha);\n";
    } else {
      o << "  v_color = a_color;\n";
    }
    if (k.textured && !k.env_reflection) {
      if (k.projector == scene::ProjectorType::uv)
        o << "  v_tex = vec3(a_uv, 0);\n";
      else if (k.displaced_texin)
        o << "  v_tex = pos.xyz;\n";  // the moved object position
      else
        o << "  v_tex = a_texin;\n";  // the projector input, filled per vertex on the CPU
    }
    if (bumped)
      o << "  vec3 tg = " << (k.object ? "mat3(u.model) * a_texin" : "a_texin") << ";\n"
        << "  v_tangent = dot(tg, tg) > 0.0 ? normalize(tg) : vec3(0);\n";
    if (bump_uv) o << "  v_uv = a_uv;\n";
    o << "}\n";
    s.vertex = o.str();
  }
  {
    std::ostringstream o;
    o << version_line(dialect) << uniform_block(k, dialect) << "layout(location = 0) " << color_q
      << "in vec4 v_color;\n";
    if (world_varyings)
      o << "layout(location = 1) " << q << "in vec3 v_world;\n"
        << "layout(location = 2) " << q << "in vec3 v_normal;\n";
    if (k.textured && !k.env_reflection) o << "layout(location = 3) " << q << "in vec3 v_tex;\n";
    if (bumped) o << "layout(location = 4) " << q << "in vec3 v_tangent;\n";
    if (bump_uv) o << "layout(location = 5) " << q << "in vec2 v_uv;\n";
    if (k.textured) o << "layout(" << resource(dialect, 1) << ") uniform sampler2D tex;\n" << projector_function(k);
    if (bumped) o << "layout(" << resource(dialect, 3) << ") uniform sampler2D bump;\n" << bump_function();
    if (phong && k.shadowed)
      o << "layout(" << resource(dialect, 4) << ") uniform sampler2D shadow_map;\n" << shadow_function();
    if (phong) o << lighting_function(k);
    o << "layout(location = 0) out vec4 o_color;\n"
         "void main() {\n";
    // Phong without vertex colours: the material's ka and alpha are the uniforms, as the scene
    // gives them (not interpolated varyings, whose precision at the fragment is unspecified).
    if (phong)
      o << "  vec3 N = dot(v_normal, v_normal) > 0.0 ? normalize(v_normal) : vec3(0);\n"
        << (bumped ? (bump_uv ? "  N = bump_normal(N, v_tangent, v_uv);\n"
                              : "  N = bump_normal(N, v_tangent, v_tex.xy);\n")
                   : "")
        << (k.vertex_color ? "  vec4 c = vec4(light(v_world, N, v_color.rgb, v_color.rgb), v_color.a);\n"
                           : "  vec4 c = vec4(light(v_world, N, u.ka_alpha.rgb, u.kd.rgb), u.ka_alpha.a);\n");
    else
      o << "  vec4 c = v_color;\n";
    if (k.textured && k.env_reflection) {
      // The reflection vector of the view direction about the renormalised normal.
      o << "  vec3 Nr = dot(v_normal, v_normal) > 0.0 ? normalize(v_normal) : vec3(0);\n"
        << (k.env_local_viewer ? "  vec3 Vr = normalize(u.eye.xyz - v_world);\n" : "  vec3 Vr = vec3(0, 0, 1);\n")
        << "  vec3 R = 2.0 * dot(Nr, Vr) * Nr - Vr;\n"
        << "  vec4 t = texture(tex, project(R));\n";
    }
    if (k.textured) {
      if (!k.env_reflection) o << "  vec4 t = texture(tex, project(v_tex));\n";
      switch (k.function) {
        case scene::TextureFunction::replace: o << "  c = t;\n"; break;
        case scene::TextureFunction::modulate: o << "  c = c * t;\n"; break;
        case scene::TextureFunction::decal: o << "  c = vec4(c.rgb * (1.0 - t.a) + t.rgb * t.a, c.a);\n"; break;
        case scene::TextureFunction::add: o << "  c = vec4(min(vec3(1.0), c.rgb + t.rgb), c.a * t.a);\n"; break;
      }
    }
    if (k.alpha_test) {
      if (*k.alpha_test == scene::CompareOp::never)
        o << "  discard;\n";
      else if (const char* op = glsl_compare(*k.alpha_test))
        o << "  if (!(" << (k.alpha_clamp ? "clamp(c.a, 0.0, 1.0)" : "c.a") << " " << op << " u.misc.x)) discard;\n";
    }
    o << "  o_color = c;\n}\n";
    s.fragment = o.str();
  }
  return s;
}

}  // namespace rasterproof::targets::shader
