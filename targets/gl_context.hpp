// An OpenGL core context of one of Mesa's Gallium software drivers, headless through EGL.
//
// Implements: the EGL display of the surfaceless platform (EGL_MESA_platform_surfaceless,
// eglGetPlatformDisplay), initialized with the driver chosen by GALLIUM_DRIVER (softpipe,
// llvmpipe or zink) and LIBGL_ALWAYS_SOFTWARE=1, both set only around eglInitialize and restored
// after it (software forced: with a GPU's render node EGL would load its hardware driver instead;
// zink picks a CPU Vulkan device, lavapipe, only with it, and otherwise fails to create its
// screen); a desktop OpenGL core-profile context without a surface (EGL_KHR_surfaceless_context,
// EGL_KHR_no_config_context), made current around each use; the GL entry points the OpenGL
// target calls, loaded with eglGetProcAddress (EGL_KHR_get_all_proc_addresses); the strings and
// extensions of the context. The surfaceless display is one per process, so one process runs one
// driver at a time: a second context of the same driver shares the display; another driver's
// fails with the reason until the first is gone.
//
// Does not implement: rendering (targets/gl_target.hpp), a window system, GLES.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <GL/glcorearb.h>

namespace rasterproof::targets::gl {

// The entry points the OpenGL target calls (name, PFN type), one X-macro list.
// clang-format off
#define RP_GL_FUNCTIONS(X)                                                                        \
  X(glGetString, PFNGLGETSTRINGPROC) X(glGetStringi, PFNGLGETSTRINGIPROC)                         \
  X(glGetIntegerv, PFNGLGETINTEGERVPROC) X(glGetFloatv, PFNGLGETFLOATVPROC)                       \
  X(glGetError, PFNGLGETERRORPROC) X(glEnable, PFNGLENABLEPROC) X(glDisable, PFNGLDISABLEPROC)    \
  X(glFinish, PFNGLFINISHPROC) X(glPixelStorei, PFNGLPIXELSTOREIPROC)                             \
  X(glClipControl, PFNGLCLIPCONTROLPROC) X(glProvokingVertex, PFNGLPROVOKINGVERTEXPROC)           \
  X(glViewportIndexedf, PFNGLVIEWPORTINDEXEDFPROC) X(glDepthRange, PFNGLDEPTHRANGEPROC)           \
  X(glScissor, PFNGLSCISSORPROC) X(glFrontFace, PFNGLFRONTFACEPROC) X(glCullFace, PFNGLCULLFACEPROC) \
  X(glPolygonMode, PFNGLPOLYGONMODEPROC) X(glPolygonOffset, PFNGLPOLYGONOFFSETPROC)               \
  X(glLineWidth, PFNGLLINEWIDTHPROC) X(glDepthFunc, PFNGLDEPTHFUNCPROC)                           \
  X(glDepthMask, PFNGLDEPTHMASKPROC) X(glStencilFuncSeparate, PFNGLSTENCILFUNCSEPARATEPROC)       \
  X(glStencilOpSeparate, PFNGLSTENCILOPSEPARATEPROC)                                              \
  X(glStencilMaskSeparate, PFNGLSTENCILMASKSEPARATEPROC)                                          \
  X(glBlendFuncSeparate, PFNGLBLENDFUNCSEPARATEPROC)                                              \
  X(glBlendEquationSeparate, PFNGLBLENDEQUATIONSEPARATEPROC) X(glBlendColor, PFNGLBLENDCOLORPROC) \
  X(glColorMask, PFNGLCOLORMASKPROC)                                                              \
  X(glGenFramebuffers, PFNGLGENFRAMEBUFFERSPROC) X(glDeleteFramebuffers, PFNGLDELETEFRAMEBUFFERSPROC) \
  X(glBindFramebuffer, PFNGLBINDFRAMEBUFFERPROC)                                                  \
  X(glGenRenderbuffers, PFNGLGENRENDERBUFFERSPROC) X(glDeleteRenderbuffers, PFNGLDELETERENDERBUFFERSPROC) \
  X(glBindRenderbuffer, PFNGLBINDRENDERBUFFERPROC)                                                \
  X(glRenderbufferStorage, PFNGLRENDERBUFFERSTORAGEPROC)                                          \
  X(glFramebufferRenderbuffer, PFNGLFRAMEBUFFERRENDERBUFFERPROC)                                  \
  X(glCheckFramebufferStatus, PFNGLCHECKFRAMEBUFFERSTATUSPROC)                                    \
  X(glClearBufferfv, PFNGLCLEARBUFFERFVPROC) X(glClearBufferiv, PFNGLCLEARBUFFERIVPROC)           \
  X(glReadPixels, PFNGLREADPIXELSPROC)                                                            \
  X(glGenTextures, PFNGLGENTEXTURESPROC) X(glDeleteTextures, PFNGLDELETETEXTURESPROC)             \
  X(glBindTexture, PFNGLBINDTEXTUREPROC) X(glActiveTexture, PFNGLACTIVETEXTUREPROC)               \
  X(glTexImage2D, PFNGLTEXIMAGE2DPROC) X(glTexParameteri, PFNGLTEXPARAMETERIPROC)                 \
  X(glTexParameterf, PFNGLTEXPARAMETERFPROC) X(glTexParameterfv, PFNGLTEXPARAMETERFVPROC)         \
  X(glGenVertexArrays, PFNGLGENVERTEXARRAYSPROC) X(glDeleteVertexArrays, PFNGLDELETEVERTEXARRAYSPROC) \
  X(glBindVertexArray, PFNGLBINDVERTEXARRAYPROC)                                                  \
  X(glGenBuffers, PFNGLGENBUFFERSPROC) X(glDeleteBuffers, PFNGLDELETEBUFFERSPROC)                 \
  X(glBindBuffer, PFNGLBINDBUFFERPROC) X(glBufferData, PFNGLBUFFERDATAPROC)                       \
  X(glBindBufferBase, PFNGLBINDBUFFERBASEPROC)                                                    \
  X(glVertexAttribPointer, PFNGLVERTEXATTRIBPOINTERPROC)                                          \
  X(glEnableVertexAttribArray, PFNGLENABLEVERTEXATTRIBARRAYPROC)                                  \
  X(glDrawArrays, PFNGLDRAWARRAYSPROC) X(glDrawElements, PFNGLDRAWELEMENTSPROC)                   \
  X(glCreateShader, PFNGLCREATESHADERPROC) X(glDeleteShader, PFNGLDELETESHADERPROC)               \
  X(glShaderSource, PFNGLSHADERSOURCEPROC) X(glCompileShader, PFNGLCOMPILESHADERPROC)             \
  X(glGetShaderiv, PFNGLGETSHADERIVPROC) X(glGetShaderInfoLog, PFNGLGETSHADERINFOLOGPROC)         \
  X(glCreateProgram, PFNGLCREATEPROGRAMPROC) X(glDeleteProgram, PFNGLDELETEPROGRAMPROC)           \
  X(glAttachShader, PFNGLATTACHSHADERPROC) X(glLinkProgram, PFNGLLINKPROGRAMPROC)                 \
  X(glGetProgramiv, PFNGLGETPROGRAMIVPROC) X(glGetProgramInfoLog, PFNGLGETPROGRAMINFOLOGPROC)     \
  X(glUseProgram, PFNGLUSEPROGRAMPROC)
// clang-format on

struct Functions {
#define RP_GL_MEMBER(name, type) type name = nullptr;
  RP_GL_FUNCTIONS(RP_GL_MEMBER)
#undef RP_GL_MEMBER
  // glPolygonOffsetClamp (GL 4.6, ARB/EXT_polygon_offset_clamp); null where the driver lacks it.
  PFNGLPOLYGONOFFSETCLAMPPROC glPolygonOffsetClamp = nullptr;
};

// The Gallium software drivers the OpenGL target names.
inline constexpr const char* kDrivers[] = {"softpipe", "llvmpipe", "zink"};
inline constexpr const char* kDefaultDriver = "llvmpipe";

class Context {
 public:
  // A context of `driver` (kDrivers); nullptr and `error` set when the driver does not start (no
  // EGL, no surfaceless platform, the driver's screen fails, another driver holds the display, a
  // renderer that is not the driver asked for, a GL older than 3.3 core).
  static std::unique_ptr<Context> open(const std::string& driver, std::string& error);
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  // Makes the context current on the calling thread / releases it (a context is current on one
  // thread at a time). False and `error` set when EGL refuses.
  bool make_current(std::string& error);
  void release();

  const Functions& gl() const { return gl_; }
  const std::string& driver() const { return driver_; }
  const std::string& version() const { return version_; }    // GL_VERSION
  const std::string& renderer() const { return renderer_; }  // GL_RENDERER
  const std::string& glsl_version() const { return glsl_; }  // GL_SHADING_LANGUAGE_VERSION
  int major() const { return major_; }
  int minor() const { return minor_; }
  bool at_least(int major, int minor) const { return major_ > major || (major_ == major && minor_ >= minor); }
  bool has_extension(const std::string& name) const;

 private:
  Context() = default;
  void* display_ = nullptr;  // EGLDisplay
  void* context_ = nullptr;  // EGLContext
  Functions gl_;
  std::string driver_, version_, renderer_, glsl_;
  int major_ = 0, minor_ = 0;
  std::vector<std::string> extensions_;
};

}  // namespace rasterproof::targets::gl
