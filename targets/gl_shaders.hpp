// The OpenGL targets' shaders: the GLSL of targets/shader_source.hpp in the context's dialect
// (GLSL 4.50 core on GL 4.5, else 3.30 core with ARB_shading_language_420pack and
// ARB_separate_shader_objects), compiled and linked by the driver, one program a ShaderKey, the
// kMaxPrograms most recently used kept linked.
//
// Does not implement: the GLSL itself (targets/shader_source.hpp), a cache on disk.
#pragma once

#include <list>
#include <optional>
#include <string>
#include <unordered_map>

#include "targets/gl_context.hpp"
#include "targets/shader_source.hpp"

namespace rasterproof::targets::gl {

// The dialect for a context: nullopt when it has neither GLSL 4.50 nor 3.30 with the two
// extensions the layouts need.
std::optional<shader::GlslDialect> dialect_for(const Context& c);

class Programs {
 public:
  Programs(const Context& c, shader::GlslDialect d) : ctx_(c), dialect_(d) {}
  ~Programs();
  Programs(const Programs&) = delete;
  Programs& operator=(const Programs&) = delete;
  // A campaign draws an unbounded number of keys (every light list is one), and a driver keeps
  // each program's compiled code (on gl:llvmpipe a worker grew by 0.4 MB a case, to 4 GB in five
  // minutes): past this many, the least recently used program is deleted. A scene's draws need
  // far fewer; a program deleted while a submitted draw uses it lives until that draw is done
  // (OpenGL 4.6 core §Shader Objects, glDeleteProgram).
  static constexpr std::size_t kMaxPrograms = 64;

  // The linked program of `key` (compiled on first use, the context current); 0 and `error` set
  // when the driver rejects it (its info log).
  GLuint program(const shader::ShaderKey& key, std::string& error);
  std::size_t size() const { return programs_.size(); }

 private:
  using Entry = std::pair<std::string, GLuint>;
  // Links the program of `key` (its string k); 0 and `error` when the driver rejects it.
  GLuint link(const shader::ShaderKey& key, const std::string& k, std::string& error);

  const Context& ctx_;
  shader::GlslDialect dialect_;
  std::list<Entry> recent_;  // most recently used first
  std::unordered_map<std::string, std::list<Entry>::iterator> programs_;
};

}  // namespace rasterproof::targets::gl
