#include "targets/gl_target.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <sstream>
#include <stdexcept>

#include "pipeline/vertex.hpp"
#include "scene/texture.hpp"
#include "targets/draw_prep.hpp"
#include "targets/gl_context.hpp"
#include "targets/gl_shaders.hpp"

namespace rasterproof::targets {

namespace {

using scene::Feature;

// A scene this driver cannot render: a skip, not an error.
struct SkipError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// What the context reports that the target uses.
struct Caps {
  bool clip_control = false, viewport_array = false, polygon_offset_clamp = false;
  bool anisotropy = false, mirror_clamp = false;
  std::optional<shader::GlslDialect> dialect;
  GLint subpixel_bits = 0, max_renderbuffer = 0, max_texture = 0, max_viewport[2] = {0, 0};
  GLfloat viewport_bounds[2] = {0, 0}, point_range[2] = {1, 1}, point_granularity = 0, line_range[2] = {1, 1};
  GLfloat max_anisotropy = 1, max_lod_bias = 0;
};

Caps query_caps(const gl::Context& c) {
  const gl::Functions& gl = c.gl();
  Caps k;
  k.clip_control = c.gl().glClipControl && (c.at_least(4, 5) || c.has_extension("GL_ARB_clip_control"));
  k.viewport_array = c.gl().glViewportIndexedf && (c.at_least(4, 1) || c.has_extension("GL_ARB_viewport_array"));
  k.polygon_offset_clamp = c.gl().glPolygonOffsetClamp != nullptr;
  k.anisotropy = c.at_least(4, 6) || c.has_extension("GL_ARB_texture_filter_anisotropic") ||
                 c.has_extension("GL_EXT_texture_filter_anisotropic");
  k.mirror_clamp = c.at_least(4, 4) || c.has_extension("GL_ARB_texture_mirror_clamp_to_edge");
  k.dialect = gl::dialect_for(c);
  gl.glGetIntegerv(GL_SUBPIXEL_BITS, &k.subpixel_bits);
  gl.glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &k.max_renderbuffer);
  gl.glGetIntegerv(GL_MAX_TEXTURE_SIZE, &k.max_texture);
  gl.glGetIntegerv(GL_MAX_VIEWPORT_DIMS, k.max_viewport);
  if (k.viewport_array) gl.glGetFloatv(GL_VIEWPORT_BOUNDS_RANGE, k.viewport_bounds);
  gl.glGetFloatv(GL_POINT_SIZE_RANGE, k.point_range);
  gl.glGetFloatv(GL_POINT_SIZE_GRANULARITY, &k.point_granularity);
  gl.glGetFloatv(GL_ALIASED_LINE_WIDTH_RANGE, k.line_range);
  if (k.anisotropy) gl.glGetFloatv(GL_MAX_TEXTURE_MAX_ANISOTROPY, &k.max_anisotropy);
  gl.glGetFloatv(GL_MAX_TEXTURE_LOD_BIAS, &k.max_lod_bias);
  while (gl.glGetError() != GL_NO_ERROR) {}
  return k;
}

// Why the context cannot render any scene, or "".
std::string unusable_reason(const Caps& k) {
  if (!k.clip_control)
    return "no glClipControl (OpenGL 4.5 or ARB_clip_control): Vulkan's clip z in [0, w] has no exact remap";
  if (!k.viewport_array) return "no glViewportIndexedf (OpenGL 4.1 or ARB_viewport_array): no float viewport";
  if (!k.dialect) return "neither GLSL 4.50 nor 3.30 with ARB_shading_language_420pack and ARB_separate_shader_objects";
  return "";
}

// The profile: what the OpenGL 4.6 core specification promises a context reporting these values,
// with the two tightenings of the Vulkan targets: binary32 fixed-function arithmetic, and clipped
// polygons drawn as triangles of their vertices (Mesa's drivers clip in gallium's draw module, the
// Vulkan target's lavapipe's own).
oracles::PrecisionProfile profile_of(const gl::Context& c, const Caps& k) {
  // GL_SUBPIXEL_BITS ("an estimate of the number of bits of subpixel resolution that are used to
  // position rasterized geometry in window coordinates", OpenGL 4.6 core §State Tables): Vulkan's
  // subPixelPrecisionBits, snapped either way (GL names no rounding either). At least 1.
  oracles::PrecisionProfile p =
      oracles::with_triangulated(oracles::with_binary32(oracles::spec_profile(std::max(1, int(k.subpixel_bits)))));
  p.name = "gl:" + c.driver();
  p.provoking_first = true;  // glProvokingVertex(GL_FIRST_VERTEX_CONVENTION) (GL 3.2)
  // OpenGL 4.6 core §Primitive Clipping: "If the primitive under consideration is a point, then clipping
  // passes it unchanged if it lies within the clip volume; otherwise, it is discarded":
  // VK_POINT_CLIPPING_BEHAVIOR_ALL_CLIP_PLANES.
  p.point_clipping = oracles::PointClipping::all_clip_planes;
  // OpenGL 4.6 core §Basic Line Segment Rasterization: the diamond-exit rule, "other line segment
  // rasterization algorithms are allowed" within one unit in x or y and one fragment more or less:
  // Vulkan's Bresenham rule (primsrast.adoc §Bresenham Line Segment Rasterization), not its strict
  // lines. §Wide Lines: non-antialiased lines are columns (rows) of fragments of the
  // width "rounded to the nearest integer": Vulkan's non-strict parallelogram, at a width within
  // half a unit of the scene's (granularity 1).
  p.strict_lines = false;
  p.nonstrict_lines = oracles::NonStrictLines::parallelogram_or_bresenham;
  p.line_width_granularity = 1;
  // OpenGL 4.6 core §Points: a square of the point size centred on the vertex; sizes within half of
  // GL_POINT_SIZE_GRANULARITY of the scene's.
  p.point_size_granularity = std::clamp(double(k.point_granularity), 0.0, 1.0);
  return p;
}

scene::FeatureSet features_of(const Caps& k) {
  scene::FeatureSet out;
  if (!unusable_reason(k).empty()) return out;
  for (Feature f : all_features().list()) {
    bool ok = true;
    switch (f) {
      case Feature::multisample: ok = false; break;
      case Feature::wide_lines: ok = k.line_range[1] > 1; break;
      case Feature::large_points: ok = k.point_range[1] > 1; break;
      case Feature::depth_bias_clamp: ok = k.polygon_offset_clamp; break;
      case Feature::anisotropy: ok = k.anisotropy; break;
      case Feature::address_mirror_clamp_to_edge: ok = k.mirror_clamp; break;
      default: break;
    }
    if (ok) out.add(f);
  }
  return out;
}

std::string fmt(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

GlInfo describe(const gl::Context& c, const Caps& k) {
  GlInfo i;
  i.driver = c.driver();
  i.version = c.version();
  i.renderer = c.renderer();
  i.glsl_version = c.glsl_version();
  i.profile = profile_of(c, k);
  i.features = features_of(k);
  auto add = [&](const char* n, const std::string& v) { i.limits.emplace_back(n, v); };
  add("GL_VERSION", i.version);
  add("GL_RENDERER", i.renderer);
  add("GL_SHADING_LANGUAGE_VERSION", i.glsl_version);
  add("GL_SUBPIXEL_BITS", std::to_string(k.subpixel_bits));
  add("GL_POINT_SIZE_RANGE", "[" + fmt(k.point_range[0]) + ", " + fmt(k.point_range[1]) + "]");
  add("GL_POINT_SIZE_GRANULARITY", fmt(k.point_granularity));
  add("GL_ALIASED_LINE_WIDTH_RANGE", "[" + fmt(k.line_range[0]) + ", " + fmt(k.line_range[1]) + "]");
  add("GL_MAX_VIEWPORT_DIMS", std::to_string(k.max_viewport[0]) + "x" + std::to_string(k.max_viewport[1]));
  add("GL_VIEWPORT_BOUNDS_RANGE", "[" + fmt(k.viewport_bounds[0]) + ", " + fmt(k.viewport_bounds[1]) + "]");
  add("GL_MAX_RENDERBUFFER_SIZE", std::to_string(k.max_renderbuffer));
  add("GL_MAX_TEXTURE_SIZE", std::to_string(k.max_texture));
  add("GL_MAX_TEXTURE_MAX_ANISOTROPY", k.anisotropy ? fmt(k.max_anisotropy) : "none");
  add("GL_MAX_TEXTURE_LOD_BIAS", fmt(k.max_lod_bias));
  add("glClipControl", k.clip_control ? "yes" : "no");
  add("glPolygonOffsetClamp", k.polygon_offset_clamp ? "yes" : "no");
  const std::string why = unusable_reason(k);
  if (!why.empty()) add("unusable", why);
  return i;
}

// ---- enum mappings (scene enums in Vulkan's order) ----
GLenum gl_compare(scene::CompareOp o) {
  static constexpr GLenum m[] = {GL_NEVER, GL_LESS, GL_EQUAL, GL_LEQUAL, GL_GREATER, GL_NOTEQUAL, GL_GEQUAL, GL_ALWAYS};
  return m[int(o)];
}
GLenum gl_stencil_op(scene::StencilOp o) {
  static constexpr GLenum m[] = {GL_KEEP, GL_ZERO, GL_REPLACE, GL_INCR, GL_DECR, GL_INVERT, GL_INCR_WRAP, GL_DECR_WRAP};
  return m[int(o)];
}
GLenum gl_blend_op(scene::BlendOp o) {
  static constexpr GLenum m[] = {GL_FUNC_ADD, GL_FUNC_SUBTRACT, GL_FUNC_REVERSE_SUBTRACT, GL_MIN, GL_MAX};
  return m[int(o)];
}
GLenum gl_factor(scene::BlendFactor f) {
  static constexpr GLenum m[] = {GL_ZERO,
                                 GL_ONE,
                                 GL_SRC_COLOR,
                                 GL_ONE_MINUS_SRC_COLOR,
                                 GL_DST_COLOR,
                                 GL_ONE_MINUS_DST_COLOR,
                                 GL_SRC_ALPHA,
                                 GL_ONE_MINUS_SRC_ALPHA,
                                 GL_DST_ALPHA,
                                 GL_ONE_MINUS_DST_ALPHA,
                                 GL_CONSTANT_COLOR,
                                 GL_ONE_MINUS_CONSTANT_COLOR,
                                 GL_CONSTANT_ALPHA,
                                 GL_ONE_MINUS_CONSTANT_ALPHA,
                                 GL_SRC_ALPHA_SATURATE};
  return m[int(f)];
}
GLenum gl_topology(scene::Topology t) {
  switch (t) {
    case scene::Topology::point_list: return GL_POINTS;
    case scene::Topology::line_list: return GL_LINES;
    case scene::Topology::line_strip: return GL_LINE_STRIP;
    case scene::Topology::triangle_list: return GL_TRIANGLES;
    case scene::Topology::triangle_strip: return GL_TRIANGLE_STRIP;
    case scene::Topology::triangle_fan: return GL_TRIANGLE_FAN;
  }
  return GL_TRIANGLES;
}
GLenum gl_address(scene::AddressMode a) {
  switch (a) {
    case scene::AddressMode::repeat: return GL_REPEAT;
    case scene::AddressMode::mirrored_repeat: return GL_MIRRORED_REPEAT;
    case scene::AddressMode::clamp_to_edge: return GL_CLAMP_TO_EDGE;
    case scene::AddressMode::clamp_to_border: return GL_CLAMP_TO_BORDER;
    case scene::AddressMode::mirror_clamp_to_edge: return GL_MIRROR_CLAMP_TO_EDGE;
  }
  return GL_REPEAT;
}

const char* gl_error_name(GLenum e) {
  switch (e) {
    case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
    default: return "GL error";
  }
}

bool is_points(const scene::Draw& d) {
  return d.topology == scene::Topology::point_list ||
         (scene::is_triangle(d.topology) && d.state.polygon_mode == scene::PolygonMode::point);
}
bool is_lines(const scene::Draw& d) {
  return scene::is_line(d.topology) ||
         (scene::is_triangle(d.topology) && d.state.polygon_mode == scene::PolygonMode::line);
}

// The GL viewport of the scene's viewport: its window coordinates are the scene's framebuffer
// coordinates (see the header).
struct GlViewport {
  GLenum origin = GL_LOWER_LEFT;
  float x = 0, y = 0, w = 0, h = 0;
};
GlViewport gl_viewport(const scene::Viewport& v) {
  GlViewport g;
  g.x = v.x, g.w = v.width;
  if (v.height >= 0) {
    g.y = v.y, g.h = v.height;
    return g;
  }
  // Vulkan: y_f = (h / 2) y_d + (y + h / 2) with h < 0. GL with origin UPPER_LEFT:
  // y_w = -(p_y / 2) y_d + (y' + p_y / 2), so p_y = -h and y' = y + h give the same y_w.
  g.origin = GL_UPPER_LEFT;
  const double y = double(v.y) + double(v.height);
  g.y = float(y);
  g.h = -v.height;
  if (double(g.y) != y) throw SkipError("viewport y + height is not a binary32: no exact GL viewport for its flip");
  return g;
}

}  // namespace

// ---- the implementation ----
struct GlTarget::Impl {
  std::unique_ptr<gl::Context> ctx;
  Caps caps;
  GlInfo info;
  std::unique_ptr<gl::Programs> programs;
  GLuint vao = 0, vbo = 0, ibo = 0, ubo = 0;
  // The framebuffer of the last scene, kept for the next of the same size and formats.
  struct Fbo {
    std::string key;
    GLuint fbo = 0, color = 0, depth = 0, stencil = 0;
    bool depth_stencil_packed = false;  // one GL_DEPTH24_STENCIL8 / GL_DEPTH32F_STENCIL8 renderbuffer
  } fbo;

  ~Impl();
  std::optional<std::string> unsupported(const scene::Scene& s) const;
  RenderResult render(const scene::Scene& s);
  void setup_objects();
  void bind_framebuffer(const scene::Framebuffer& fb);
  void free_framebuffer();
  void clear(const scene::Framebuffer& fb);
  void draw(const scene::Scene& s, const scene::Draw& d, const pipeline::Mat4d& cam,
            std::map<std::string, GLuint>& textures);
  void set_state(const scene::Scene& s, const scene::Draw& d);
  GLuint texture_for(const scene::Scene& s, const scene::TextureBinding& tb, std::map<std::string, GLuint>& textures);
  image::Framebuffer read_back(const scene::Framebuffer& f);
  void check_errors(const char* where);
};

void GlTarget::Impl::check_errors(const char* where) {
  const gl::Functions& gl = ctx->gl();
  const GLenum e = gl.glGetError();
  if (e == GL_NO_ERROR) return;
  while (gl.glGetError() != GL_NO_ERROR) {}
  throw std::runtime_error(std::string(gl_error_name(e)) + " " + where);
}

GlTarget::Impl::~Impl() {
  if (!ctx) return;
  std::string err;
  if (!ctx->make_current(err)) return;
  const gl::Functions& gl = ctx->gl();
  programs.reset();
  free_framebuffer();
  if (vao) gl.glDeleteVertexArrays(1, &vao);
  const GLuint bufs[3] = {vbo, ibo, ubo};
  gl.glDeleteBuffers(3, bufs);
  ctx->release();
}

void GlTarget::Impl::setup_objects() {
  const gl::Functions& gl = ctx->gl();
  gl.glGenVertexArrays(1, &vao);
  gl.glBindVertexArray(vao);
  gl.glGenBuffers(1, &vbo);
  gl.glGenBuffers(1, &ibo);
  gl.glGenBuffers(1, &ubo);
  gl.glBindBuffer(GL_ARRAY_BUFFER, vbo);
  gl.glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo);
  // The packed vertex (targets/shader_source.hpp, kVertexStride bytes): location, components, offset.
  constexpr struct {
    GLuint loc;
    GLint n;
    std::size_t off;
  } attrs[] = {{0, 4, 0}, {1, 4, 16}, {2, 3, 32}, {3, 2, 44}, {4, 3, 52}, {5, 3, 64}};
  for (const auto& a : attrs) {
    gl.glEnableVertexAttribArray(a.loc);
    gl.glVertexAttribPointer(a.loc, a.n, GL_FLOAT, GL_FALSE, GLsizei(shader::kVertexStride),
                             reinterpret_cast<const void*>(a.off));
  }
  gl.glBindBufferBase(GL_UNIFORM_BUFFER, 0, ubo);
  // Fixed state: no dithering (GL enables it by default), no multisampling, shader point size.
  gl.glDisable(GL_DITHER);
  gl.glDisable(GL_MULTISAMPLE);
  gl.glEnable(GL_PROGRAM_POINT_SIZE);
  gl.glPixelStorei(GL_PACK_ALIGNMENT, 1);
  gl.glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  check_errors("setting up the vertex array and buffers");
}

std::optional<std::string> GlTarget::Impl::unsupported(const scene::Scene& s) const {
  if (const std::string why = unusable_reason(caps); !why.empty()) return why;
  if (auto m = missing_feature(s, info.features)) return m;
  const auto& fb = s.framebuffer;
  if (fb.width > std::uint32_t(caps.max_renderbuffer) || fb.height > std::uint32_t(caps.max_renderbuffer))
    return "framebuffer " + std::to_string(fb.width) + "x" + std::to_string(fb.height) +
           " exceeds GL_MAX_RENDERBUFFER_SIZE";
  const scene::Viewport vp = scene::effective_viewport(s);
  // GL clamps the viewport (OpenGL 4.6 core §Controlling the Viewport): its size to GL_MAX_VIEWPORT_DIMS,
  // its corner to GL_VIEWPORT_BOUNDS_RANGE; a clamped viewport is another viewport.
  const double h = std::abs(double(vp.height)), y0 = vp.height < 0 ? double(vp.y) + vp.height : double(vp.y);
  if (vp.width > float(caps.max_viewport[0]) || h > double(caps.max_viewport[1]))
    return "viewport size exceeds GL_MAX_VIEWPORT_DIMS (GL would clamp it)";
  if (vp.x < caps.viewport_bounds[0] || vp.x > caps.viewport_bounds[1] || y0 < caps.viewport_bounds[0] ||
      y0 > caps.viewport_bounds[1])
    return "viewport corner outside GL_VIEWPORT_BOUNDS_RANGE (GL would clamp it)";
  for (const auto& d : s.draws) {
    if (is_lines(d) && (d.state.line_width < caps.line_range[0] || d.state.line_width > caps.line_range[1]))
      return "line width " + fmt(d.state.line_width) + " outside GL_ALIASED_LINE_WIDTH_RANGE";
    if (is_points(d) && (d.state.point_size < caps.point_range[0] || d.state.point_size > caps.point_range[1]))
      return "point size " + fmt(d.state.point_size) + " outside GL_POINT_SIZE_RANGE";
    if (d.texture) {
      const auto tex = s.textures.find(d.texture->texture);
      if (tex == s.textures.end() || !s.samplers.count(d.texture->sampler)) return "texture or sampler not found";
      if (tex->second.width > std::uint32_t(caps.max_texture) || tex->second.height > std::uint32_t(caps.max_texture))
        return "texture exceeds GL_MAX_TEXTURE_SIZE";
    }
  }
  return std::nullopt;
}

void GlTarget::Impl::free_framebuffer() {
  const gl::Functions& gl = ctx->gl();
  if (fbo.fbo) gl.glDeleteFramebuffers(1, &fbo.fbo);
  const GLuint rbs[3] = {fbo.color, fbo.depth, fbo.stencil};
  gl.glDeleteRenderbuffers(3, rbs);
  fbo = Fbo{};
}

// The scene's colour and depth/stencil renderbuffers: rgba8 GL_RGBA8, rgba32f GL_RGBA32F; d16
// GL_DEPTH_COMPONENT16 (with stencil: and a GL_STENCIL_INDEX8 beside it, where the driver takes
// the pair), d24 GL_DEPTH24_STENCIL8 (read back packed, exactly), d32f GL_DEPTH_COMPONENT32F or
// GL_DEPTH32F_STENCIL8, stencil alone GL_STENCIL_INDEX8 (else GL_DEPTH24_STENCIL8 with the depth
// test off).
void GlTarget::Impl::bind_framebuffer(const scene::Framebuffer& f) {
  const gl::Functions& gl = ctx->gl();
  const std::string key = std::to_string(f.width) + "x" + std::to_string(f.height) + ":" +
                          std::to_string(int(f.color)) + std::to_string(int(f.depth)) + std::to_string(f.stencil);
  if (fbo.key == key) {
    gl.glBindFramebuffer(GL_FRAMEBUFFER, fbo.fbo);
    return;
  }
  free_framebuffer();
  const GLsizei w = GLsizei(f.width), h = GLsizei(f.height);
  auto storage = [&](GLuint& rb, GLenum format, GLenum attachment) {
    gl.glGenRenderbuffers(1, &rb);
    gl.glBindRenderbuffer(GL_RENDERBUFFER, rb);
    gl.glRenderbufferStorage(GL_RENDERBUFFER, format, w, h);
    gl.glFramebufferRenderbuffer(GL_FRAMEBUFFER, attachment, GL_RENDERBUFFER, rb);
  };
  auto complete = [&] { return gl.glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE; };
  gl.glGenFramebuffers(1, &fbo.fbo);
  gl.glBindFramebuffer(GL_FRAMEBUFFER, fbo.fbo);
  storage(fbo.color, f.color == scene::ColorFormat::rgba32f ? GL_RGBA32F : GL_RGBA8, GL_COLOR_ATTACHMENT0);
  using D = scene::DepthFormat;
  switch (f.depth) {
    case D::none:
      if (f.stencil) {
        storage(fbo.stencil, GL_STENCIL_INDEX8, GL_STENCIL_ATTACHMENT);
        if (!complete()) {
          gl.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_STENCIL_ATTACHMENT, GL_RENDERBUFFER, 0);
          gl.glDeleteRenderbuffers(1, &fbo.stencil);
          fbo.stencil = 0;
          storage(fbo.depth, GL_DEPTH24_STENCIL8, GL_DEPTH_STENCIL_ATTACHMENT);
          fbo.depth_stencil_packed = true;
        }
      }
      break;
    case D::d16:
      storage(fbo.depth, GL_DEPTH_COMPONENT16, GL_DEPTH_ATTACHMENT);
      if (f.stencil) storage(fbo.stencil, GL_STENCIL_INDEX8, GL_STENCIL_ATTACHMENT);
      break;
    case D::d24:
      storage(fbo.depth, GL_DEPTH24_STENCIL8, GL_DEPTH_STENCIL_ATTACHMENT);
      fbo.depth_stencil_packed = true;
      break;
    case D::d32f:
      if (f.stencil) {
        storage(fbo.depth, GL_DEPTH32F_STENCIL8, GL_DEPTH_STENCIL_ATTACHMENT);
        fbo.depth_stencil_packed = true;
      } else {
        storage(fbo.depth, GL_DEPTH_COMPONENT32F, GL_DEPTH_ATTACHMENT);
      }
      break;
  }
  if (!complete()) {
    free_framebuffer();
    throw SkipError(f.depth == D::d16 && f.stencil ? "d16 with stencil: the driver takes no D16 + S8 framebuffer"
                                                   : "the driver takes no framebuffer of these formats");
  }
  check_errors("creating the framebuffer");
  fbo.key = key;
}

// Load-op clears: not masked, not scissored (Vulkan's load operations ignore both).
void GlTarget::Impl::clear(const scene::Framebuffer& f) {
  const gl::Functions& gl = ctx->gl();
  gl.glDisable(GL_SCISSOR_TEST);
  gl.glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  gl.glDepthMask(GL_TRUE);
  gl.glStencilMaskSeparate(GL_FRONT_AND_BACK, 0xff);
  const std::array<float, 4> c = prep::clear_color(f);
  gl.glClearBufferfv(GL_COLOR, 0, c.data());
  if (f.depth != scene::DepthFormat::none) gl.glClearBufferfv(GL_DEPTH, 0, &f.clear.depth);
  if (f.stencil) {
    const GLint st = GLint(f.clear.stencil & 0xff);
    gl.glClearBufferiv(GL_STENCIL, 0, &st);
  }
}

void GlTarget::Impl::set_state(const scene::Scene& s, const scene::Draw& d) {
  const gl::Functions& gl = ctx->gl();
  const scene::State& st = d.state;
  const GlViewport v = gl_viewport(scene::effective_viewport(s));
  gl.glClipControl(v.origin, GL_ZERO_TO_ONE);
  gl.glViewportIndexedf(0, v.x, v.y, v.w, v.h);
  const scene::Viewport sv = scene::effective_viewport(s);
  gl.glDepthRange(sv.min_depth, sv.max_depth);
  const scene::Scissor sc = scene::effective_scissor(s);
  gl.glEnable(GL_SCISSOR_TEST);
  gl.glScissor(sc.x, sc.y, GLsizei(sc.width), GLsizei(sc.height));
  gl.glProvokingVertex(st.provoking_vertex == scene::ProvokingVertex::last ? GL_LAST_VERTEX_CONVENTION
                                                                           : GL_FIRST_VERTEX_CONVENTION);
  // Facing (see the header): with origin LOWER_LEFT a scene's counter-clockwise polygon is GL's
  // clockwise one; UPPER_LEFT negates the area again.
  const bool ccw = st.front_face == scene::FrontFace::ccw;
  gl.glFrontFace((ccw == (v.origin == GL_UPPER_LEFT)) ? GL_CCW : GL_CW);
  if (st.cull == scene::CullMode::none) {
    gl.glDisable(GL_CULL_FACE);
  } else {
    gl.glEnable(GL_CULL_FACE);
    gl.glCullFace(st.cull == scene::CullMode::front  ? GL_FRONT
                  : st.cull == scene::CullMode::back ? GL_BACK
                                                     : GL_FRONT_AND_BACK);
  }
  gl.glPolygonMode(GL_FRONT_AND_BACK, st.polygon_mode == scene::PolygonMode::line    ? GL_LINE
                                      : st.polygon_mode == scene::PolygonMode::point ? GL_POINT
                                                                                     : GL_FILL);
  gl.glLineWidth(st.line_width);
  const bool has_depth = s.framebuffer.depth != scene::DepthFormat::none;
  // Depth bias (Vulkan's constant and slope factors are GL's units and factor, OpenGL 4.6 core §Depth
  // Offset) on the polygon modes' own enables.
  const bool bias = st.depth && st.depth->bias;
  for (GLenum e : {GL_POLYGON_OFFSET_FILL, GL_POLYGON_OFFSET_LINE, GL_POLYGON_OFFSET_POINT})
    bias ? gl.glEnable(e) : gl.glDisable(e);
  if (bias) {
    const scene::DepthBias& b = *st.depth->bias;
    if (gl.glPolygonOffsetClamp)
      gl.glPolygonOffsetClamp(b.slope, b.constant, b.clamp);
    else
      gl.glPolygonOffset(b.slope, b.constant);
  }
  if (st.depth && st.depth->clamp)
    gl.glEnable(GL_DEPTH_CLAMP);
  else
    gl.glDisable(GL_DEPTH_CLAMP);
  if (st.depth && st.depth->test && has_depth) {
    gl.glEnable(GL_DEPTH_TEST);
    gl.glDepthFunc(gl_compare(st.depth->compare));
    gl.glDepthMask(st.depth->write ? GL_TRUE : GL_FALSE);
  } else {
    gl.glDisable(GL_DEPTH_TEST);
  }
  if (st.stencil && s.framebuffer.stencil) {
    gl.glEnable(GL_STENCIL_TEST);
    for (const auto& [face, f] :
         {std::pair{GLenum(GL_FRONT), &st.stencil->front}, {GLenum(GL_BACK), &st.stencil->back}}) {
      // The reference's low 8 bits (GL clamps a reference to [0, 2^s - 1] instead).
      gl.glStencilFuncSeparate(face, gl_compare(f->compare), GLint(f->reference & 0xff), f->compare_mask);
      gl.glStencilOpSeparate(face, gl_stencil_op(f->fail), gl_stencil_op(f->depth_fail), gl_stencil_op(f->pass));
      gl.glStencilMaskSeparate(face, f->write_mask);
    }
  } else {
    gl.glDisable(GL_STENCIL_TEST);
  }
  if (st.blend) {
    gl.glEnable(GL_BLEND);
    gl.glBlendFuncSeparate(gl_factor(st.blend->color.src), gl_factor(st.blend->color.dst),
                           gl_factor(st.blend->alpha.src), gl_factor(st.blend->alpha.dst));
    gl.glBlendEquationSeparate(gl_blend_op(st.blend->color.op), gl_blend_op(st.blend->alpha.op));
    gl.glBlendColor(st.blend->constant[0], st.blend->constant[1], st.blend->constant[2], st.blend->constant[3]);
  } else {
    gl.glDisable(GL_BLEND);
  }
  gl.glColorMask(st.write_mask.r, st.write_mask.g, st.write_mask.b, st.write_mask.a);
}

// A texture object with the sampler's parameters, made on its first use in the scene: its levels
// texel for texel (rgba8 as UNORM codes; never generated by the driver).
GLuint GlTarget::Impl::texture_for(const scene::Scene& s, const scene::TextureBinding& tb,
                                   std::map<std::string, GLuint>& textures) {
  const std::string tkey = tb.texture + "\n" + tb.sampler;
  if (auto it = textures.find(tkey); it != textures.end()) return it->second;
  const gl::Functions& gl = ctx->gl();
  const scene::Sampler& smp = s.samplers.at(tb.sampler);
  const scene::TextureImage img = scene::build_texture(s.textures.at(tb.texture), std::filesystem::path(s.base_dir));
  const bool f32 = img.format == scene::TextureFormat::rgba32f;
  const std::size_t levels = smp.mip == scene::MipMode::none ? 1 : img.levels.size();
  GLuint t = 0;
  gl.glGenTextures(1, &t);
  textures.emplace(tkey, t);
  gl.glBindTexture(GL_TEXTURE_2D, t);
  std::vector<unsigned char> bytes;
  for (std::size_t L = 0; L < levels; ++L) {
    const scene::MipLevel& lv = img.levels[L];
    bytes.resize(lv.texels.size() * prep::texel_bytes(img.format));
    prep::level_bytes(lv, img.format, bytes.data());
    gl.glTexImage2D(GL_TEXTURE_2D, GLint(L), f32 ? GL_RGBA32F : GL_RGBA8, GLsizei(lv.width), GLsizei(lv.height), 0,
                    GL_RGBA, f32 ? GL_FLOAT : GL_UNSIGNED_BYTE, bytes.data());
  }
  gl.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_BASE_LEVEL, 0);
  gl.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, GLint(levels) - 1);
  const bool lin = smp.min == scene::Filter::linear;
  const GLenum min = smp.mip == scene::MipMode::none      ? (lin ? GL_LINEAR : GL_NEAREST)
                     : smp.mip == scene::MipMode::nearest ? (lin ? GL_LINEAR_MIPMAP_NEAREST : GL_NEAREST_MIPMAP_NEAREST)
                                                          : (lin ? GL_LINEAR_MIPMAP_LINEAR : GL_NEAREST_MIPMAP_LINEAR);
  gl.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GLint(min));
  gl.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, smp.mag == scene::Filter::linear ? GL_LINEAR : GL_NEAREST);
  gl.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GLint(gl_address(smp.address[0])));
  gl.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GLint(gl_address(smp.address[1])));
  gl.glTexParameterfv(GL_TEXTURE_2D, GL_TEXTURE_BORDER_COLOR, smp.border.data());
  gl.glTexParameterf(GL_TEXTURE_2D, GL_TEXTURE_LOD_BIAS,
                     std::clamp(smp.lod_bias, -caps.max_lod_bias, caps.max_lod_bias));
  // mip none: the base level only, minification still decided by lambda (as the Vulkan target's
  // maxLod 0.25 idiom; docs/pipeline.md "Mipmaps").
  const bool none = smp.mip == scene::MipMode::none;
  gl.glTexParameterf(GL_TEXTURE_2D, GL_TEXTURE_MIN_LOD, none ? std::min(smp.min_lod, 0.25f) : smp.min_lod);
  gl.glTexParameterf(GL_TEXTURE_2D, GL_TEXTURE_MAX_LOD, none ? std::min(smp.max_lod, 0.25f) : smp.max_lod);
  if (caps.anisotropy)
    gl.glTexParameterf(GL_TEXTURE_2D, GL_TEXTURE_MAX_ANISOTROPY,
                       smp.anisotropy > 1 ? std::min(smp.anisotropy, caps.max_anisotropy) : 1.0f);
  check_errors("creating a texture");
  return t;
}

void GlTarget::Impl::draw(const scene::Scene& s, const scene::Draw& d, const pipeline::Mat4d& cam,
                          std::map<std::string, GLuint>& textures) {
  const gl::Functions& gl = ctx->gl();
  const prep::PreparedDraw p = prep::prepare_draw(s, d, cam);
  const std::size_t count = p.packed.count();
  if (count == 0) return;
  std::string err;
  const GLuint prog = programs->program(p.key, err);
  if (!prog) throw std::runtime_error(err);
  gl.glUseProgram(prog);
  if (d.texture) {
    gl.glActiveTexture(GL_TEXTURE1);  // layout(binding = 1) (targets/shader_source.hpp)
    gl.glBindTexture(GL_TEXTURE_2D, texture_for(s, *d.texture, textures));
  }
  if (d.displacement) {
    gl.glActiveTexture(GL_TEXTURE2);  // layout(binding = 2): the vertex stage's displacement map
    gl.glBindTexture(GL_TEXTURE_2D, texture_for(s, scene::height_map_binding(*d.displacement), textures));
  }
  if (p.key.bumped) {
    gl.glActiveTexture(GL_TEXTURE3);  // layout(binding = 3): the bump map
    gl.glBindTexture(GL_TEXTURE_2D, texture_for(s, scene::height_map_binding(*d.bump), textures));
  }
  if (p.key.shadowed) {
    gl.glActiveTexture(GL_TEXTURE4);  // layout(binding = 4): the shadow map
    gl.glBindTexture(GL_TEXTURE_2D, texture_for(s, scene::shadow_binding(*d.shadow), textures));
  }
  set_state(s, d);
  gl.glBindBuffer(GL_UNIFORM_BUFFER, ubo);
  gl.glBufferData(GL_UNIFORM_BUFFER, GLsizeiptr(sizeof(shader::DrawUniforms)), &p.uniforms, GL_STREAM_DRAW);
  gl.glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(p.packed.v.size() * sizeof(float)), p.packed.v.data(), GL_STREAM_DRAW);
  const GLenum mode = gl_topology(p.packed.topology);
  if (p.packed.indexed) {
    gl.glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(p.packed.indices.size() * 4), p.packed.indices.data(),
                    GL_STREAM_DRAW);
    gl.glDrawElements(mode, GLsizei(count), GL_UNSIGNED_INT, nullptr);
  } else {
    gl.glDrawArrays(mode, 0, GLsizei(count));
  }
  check_errors("drawing");
}

image::Framebuffer GlTarget::Impl::read_back(const scene::Framebuffer& f) {
  const gl::Functions& gl = ctx->gl();
  image::Framebuffer fb;
  fb.width = f.width;
  fb.height = f.height;
  fb.color_format = f.color;
  fb.depth_format = f.depth;
  fb.has_stencil = f.stencil;
  const std::size_t px = fb.pixels();
  const GLsizei w = GLsizei(f.width), h = GLsizei(f.height);
  // Row 0 of glReadPixels is window y = 0: the scene's top row (see the header).
  if (f.color == scene::ColorFormat::rgba8) {
    fb.color8.resize(px * 4);
    gl.glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, fb.color8.data());
  } else {
    fb.color32f.resize(px * 4);
    gl.glReadPixels(0, 0, w, h, GL_RGBA, GL_FLOAT, fb.color32f.data());
  }
  using D = scene::DepthFormat;
  std::vector<std::uint32_t> packed;
  if (fbo.depth_stencil_packed && f.depth != D::d32f) {
    // GL_UNSIGNED_INT_24_8: depth code in the high 24 bits, stencil in the low 8.
    packed.resize(px);
    gl.glReadPixels(0, 0, w, h, GL_DEPTH_STENCIL, GL_UNSIGNED_INT_24_8, packed.data());
  }
  if (f.depth != D::none) {
    fb.depth.resize(px);
    if (f.depth == D::d16) {
      std::vector<std::uint16_t> z(px);
      gl.glReadPixels(0, 0, w, h, GL_DEPTH_COMPONENT, GL_UNSIGNED_SHORT, z.data());
      for (std::size_t i = 0; i < px; ++i) fb.depth[i] = z[i];
    } else if (f.depth == D::d24) {
      for (std::size_t i = 0; i < px; ++i) fb.depth[i] = packed[i] >> 8;
    } else {
      gl.glReadPixels(0, 0, w, h, GL_DEPTH_COMPONENT, GL_FLOAT, fb.depth.data());
    }
  }
  if (f.stencil) {
    fb.stencil.resize(px);
    if (!packed.empty())
      for (std::size_t i = 0; i < px; ++i) fb.stencil[i] = std::uint8_t(packed[i] & 0xff);
    else
      gl.glReadPixels(0, 0, w, h, GL_STENCIL_INDEX, GL_UNSIGNED_BYTE, fb.stencil.data());
  }
  check_errors("reading the framebuffer back");
  return fb;
}

RenderResult GlTarget::Impl::render(const scene::Scene& s) {
  RenderResult r;
  if (auto why = unsupported(s)) {
    r.status = RenderStatus::skip;
    r.message = *why;
    return r;
  }
  std::string err;
  if (!ctx->make_current(err)) return {RenderStatus::target_error, {}, err};
  const gl::Functions& gl = ctx->gl();
  std::map<std::string, GLuint> textures;  // texture + sampler -> texture object, this scene's
  try {
    gl_viewport(scene::effective_viewport(s));  // a skip before any work when it has no exact GL viewport
    bind_framebuffer(s.framebuffer);
    clear(s.framebuffer);
    const pipeline::Mat4d cam = pipeline::camera_matrix(s);
    for (const scene::Draw& d : s.draws) draw(s, d, cam, textures);
    r.fb = read_back(s.framebuffer);
  } catch (const SkipError& e) {
    r.status = RenderStatus::skip;
    r.message = e.what();
  } catch (const std::exception& e) {
    r.status = RenderStatus::target_error;
    r.message = e.what();
  }
  for (auto& [k, t] : textures) gl.glDeleteTextures(1, &t);
  while (gl.glGetError() != GL_NO_ERROR) {}
  ctx->release();
  return r;
}

// ---- GlTarget ----
GlTarget::GlTarget(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
GlTarget::~GlTarget() = default;
std::string GlTarget::name() const { return "gl:" + impl_->info.driver; }
oracles::PrecisionProfile GlTarget::profile() const { return impl_->info.profile; }
scene::FeatureSet GlTarget::supported_features() const { return impl_->info.features; }
std::optional<std::string> GlTarget::unsupported(const scene::Scene& s) const { return impl_->unsupported(s); }
RenderResult GlTarget::render(const scene::Scene& s) { return impl_->render(s); }
const GlInfo& GlTarget::info() const { return impl_->info; }
std::size_t GlTarget::programs_linked() const { return impl_->programs ? impl_->programs->size() : 0; }

std::unique_ptr<GlTarget> make_gl_target(const GlOptions& opt, std::string& error) {
  auto impl = std::make_unique<GlTarget::Impl>();
  impl->ctx = gl::Context::open(opt.driver, error);
  if (!impl->ctx) {
    error = "gl:" + opt.driver + ": " + error;
    return nullptr;
  }
  std::string err;
  if (!impl->ctx->make_current(err)) {
    error = "gl:" + opt.driver + ": " + err;
    return nullptr;
  }
  impl->caps = query_caps(*impl->ctx);
  impl->info = describe(*impl->ctx, impl->caps);
  if (impl->caps.dialect) impl->programs = std::make_unique<gl::Programs>(*impl->ctx, *impl->caps.dialect);
  try {
    impl->setup_objects();
  } catch (const std::exception& e) {
    error = "gl:" + opt.driver + ": " + e.what();
    impl->ctx->release();
    return nullptr;
  }
  impl->ctx->release();
  return std::make_unique<GlTarget>(std::move(impl));
}

std::vector<GlDriverListing> list_gl_drivers() {
  std::vector<GlDriverListing> out;
  for (const char* d : gl::kDrivers) {
    GlDriverListing l;
    l.driver = d;
    GlOptions o;
    o.driver = d;
    if (auto t = make_gl_target(o, l.error)) l.info = t->info();
    out.push_back(std::move(l));
  }
  return out;
}

}  // namespace rasterproof::targets
