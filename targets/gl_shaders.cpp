#include "targets/gl_shaders.hpp"

#include <algorithm>
#include <vector>

namespace rasterproof::targets::gl {

std::optional<shader::GlslDialect> dialect_for(const Context& c) {
  if (c.at_least(4, 5)) return shader::GlslDialect::gl450;
  if (c.has_extension("GL_ARB_shading_language_420pack") && c.has_extension("GL_ARB_separate_shader_objects"))
    return shader::GlslDialect::gl330;
  return std::nullopt;
}

namespace {

// The info log of a shader or program object (glGetShaderiv / glGetProgramiv and their log calls).
template <typename GetIv, typename GetLog>
std::string info_log(GLuint id, GetIv getiv, GetLog getlog) {
  GLint n = 0;
  getiv(id, GL_INFO_LOG_LENGTH, &n);
  std::vector<char> log(std::size_t(std::max(n, 1)));
  getlog(id, GLsizei(log.size()), nullptr, log.data());
  return log.data();
}

// One compiled stage; 0 and `error` (the info log) when it does not compile.
GLuint compile(const Functions& gl, GLenum stage, const std::string& source, const std::string& name,
               std::string& error) {
  const GLuint s = gl.glCreateShader(stage);
  const char* text = source.c_str();
  gl.glShaderSource(s, 1, &text, nullptr);
  gl.glCompileShader(s);
  GLint ok = 0;
  gl.glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (ok) return s;
  error = "shader " + name + " does not compile: " + info_log(s, gl.glGetShaderiv, gl.glGetShaderInfoLog);
  gl.glDeleteShader(s);
  return 0;
}

}  // namespace

GLuint Programs::program(const shader::ShaderKey& key, std::string& error) {
  const std::string k = key.str();
  if (auto it = programs_.find(k); it != programs_.end()) {
    recent_.splice(recent_.begin(), recent_, it->second);
    return it->second->second;
  }
  const GLuint p = link(key, k, error);
  if (!p) return 0;
  if (recent_.size() >= kMaxPrograms) {
    ctx_.gl().glDeleteProgram(recent_.back().second);
    programs_.erase(recent_.back().first);
    recent_.pop_back();
  }
  recent_.emplace_front(k, p);
  programs_[k] = recent_.begin();
  return p;
}

GLuint Programs::link(const shader::ShaderKey& key, const std::string& k, std::string& error) {
  const Functions& gl = ctx_.gl();
  const shader::ShaderSources src = shader::generate_glsl(key, dialect_);
  const GLuint vs = compile(gl, GL_VERTEX_SHADER, src.vertex, k + ".vert", error);
  if (!vs) return 0;
  const GLuint fs = compile(gl, GL_FRAGMENT_SHADER, src.fragment, k + ".frag", error);
  if (!fs) {
    gl.glDeleteShader(vs);
    return 0;
  }
  const GLuint p = gl.glCreateProgram();
  gl.glAttachShader(p, vs);
  gl.glAttachShader(p, fs);
  gl.glLinkProgram(p);
  gl.glDeleteShader(vs);
  gl.glDeleteShader(fs);
  GLint ok = 0;
  gl.glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    error = "program " + k + " does not link: " + info_log(p, gl.glGetProgramiv, gl.glGetProgramInfoLog);
    gl.glDeleteProgram(p);
    return 0;
  }
  return p;
}

Programs::~Programs() {
  // The context is current (the target makes it current to tear down).
  for (auto& [k, p] : recent_) ctx_.gl().glDeleteProgram(p);
}

}  // namespace rasterproof::targets::gl
