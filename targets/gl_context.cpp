#include "targets/gl_context.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <optional>
#include <string>

namespace rasterproof::targets::gl {

namespace {

std::string egl_error_name(EGLint e) {
  switch (e) {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    default: {
      char b[32];
      std::snprintf(b, sizeof b, "EGL error 0x%x", unsigned(e));
      return b;
    }
  }
}

// The process's one surfaceless display: which driver initialized it and how many contexts use it.
struct DisplayUse {
  std::mutex mu;
  EGLDisplay display = EGL_NO_DISPLAY;
  std::string driver;
  int users = 0;
};
DisplayUse& display_use() {
  static DisplayUse d;
  return d;
}

// Sets an environment variable for the lifetime of the object, then restores it.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    if (const char* v = std::getenv(name)) old_ = v;
    setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (old_)
      setenv(name_, old_->c_str(), 1);
    else
      unsetenv(name_);
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::optional<std::string> old_;
};

bool has_word(const char* list, const char* word) {
  if (!list) return false;
  const std::string l = std::string(" ") + list + " ";
  return l.find(std::string(" ") + word + " ") != std::string::npos;
}

// The renderer string of `driver`'s screen starts with the driver's name ("softpipe",
// "llvmpipe (LLVM 15.0.6, 256 bits)", "zink (llvmpipe (...))").
bool renderer_is(const std::string& renderer, const std::string& driver) { return renderer.rfind(driver, 0) == 0; }

// The surfaceless display initialized with `driver` (the caller holds display_use().mu).
EGLDisplay initialize_display(const std::string& driver, std::string& error) {
  DisplayUse& u = display_use();
  if (u.users > 0) {
    if (u.driver == driver) return u.display;
    error = "this process already runs gl:" + u.driver +
            " (EGL's surfaceless display is one per process: one Gallium driver at a time)";
    return EGL_NO_DISPLAY;
  }
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!has_word(client, "EGL_MESA_platform_surfaceless")) {
    error = "EGL has no surfaceless platform (EGL_MESA_platform_surfaceless; is libegl-mesa0 installed?)";
    return EGL_NO_DISPLAY;
  }
  auto get_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (!get_display) {
    error = "EGL lacks eglGetPlatformDisplayEXT";
    return EGL_NO_DISPLAY;
  }
  const EGLDisplay d = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (d == EGL_NO_DISPLAY) {
    error = "no surfaceless EGL display: " + egl_error_name(eglGetError());
    return EGL_NO_DISPLAY;
  }
  EGLint major = 0, minor = 0;
  bool ok = false;
  {
    const ScopedEnv drv("GALLIUM_DRIVER", driver);
    const ScopedEnv sw("LIBGL_ALWAYS_SOFTWARE", "1");
    ok = eglInitialize(d, &major, &minor) == EGL_TRUE;
  }
  if (!ok) {
    error = "eglInitialize with GALLIUM_DRIVER=" + driver + " failed (" + egl_error_name(eglGetError()) +
            "): the driver's screen did not start" +
            (driver == "zink" ? " (zink needs a Vulkan device: is mesa-vulkan-drivers installed?)" : "");
    return EGL_NO_DISPLAY;
  }
  u.display = d;
  u.driver = driver;
  return d;
}

void release_display() {
  DisplayUse& u = display_use();
  if (--u.users == 0) {
    eglTerminate(u.display);
    u.display = EGL_NO_DISPLAY;
    u.driver.clear();
  }
}

}  // namespace

std::unique_ptr<Context> Context::open(const std::string& driver, std::string& error) {
  if (std::find(std::begin(kDrivers), std::end(kDrivers), driver) == std::end(kDrivers)) {
    error = "unknown Gallium driver '" + driver + "' (softpipe, llvmpipe, zink)";
    return nullptr;
  }
  DisplayUse& u = display_use();
  std::lock_guard<std::mutex> lock(u.mu);
  const EGLDisplay d = initialize_display(driver, error);
  if (d == EGL_NO_DISPLAY) return nullptr;
  ++u.users;
  std::unique_ptr<Context> c(new Context);
  c->display_ = d;
  c->driver_ = driver;
  auto fail = [&](const std::string& why) {
    error = why;
    if (c->context_) eglDestroyContext(d, c->context_);
    c->context_ = nullptr;
    c->display_ = nullptr;
    release_display();
    return nullptr;
  };
  const char* dext = eglQueryString(d, EGL_EXTENSIONS);
  for (const char* need : {"EGL_KHR_surfaceless_context", "EGL_KHR_no_config_context", "EGL_KHR_create_context"})
    if (!has_word(dext, need)) return fail(std::string("the EGL display lacks ") + need);
  if (!eglBindAPI(EGL_OPENGL_API)) return fail("eglBindAPI(EGL_OPENGL_API): " + egl_error_name(eglGetError()));
  // 3.3 core: Mesa gives the highest core version the driver has.
  const EGLint attribs[] = {
      EGL_CONTEXT_MAJOR_VERSION,           3,       EGL_CONTEXT_MINOR_VERSION, 3, EGL_CONTEXT_OPENGL_PROFILE_MASK,
      EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  c->context_ = eglCreateContext(d, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attribs);
  if (!c->context_) return fail("no OpenGL 3.3 core context on " + driver + ": " + egl_error_name(eglGetError()));
  std::string why;
  if (!c->make_current(why)) return fail(why);
  bool missing = false;
#define RP_GL_LOAD(name, type)                                                                               \
  c->gl_.name = reinterpret_cast<type>(eglGetProcAddress(#name));                                            \
  if (!c->gl_.name && std::string(#name) != "glClipControl" && std::string(#name) != "glViewportIndexedf" && \
      missing == false) {                                                                                    \
    missing = true;                                                                                          \
    why = std::string("the driver lacks ") + #name;                                                          \
  }
  RP_GL_FUNCTIONS(RP_GL_LOAD)
#undef RP_GL_LOAD
  if (missing) return fail(why);
  const Functions& gl = c->gl_;
  auto str = [&](GLenum e) {
    const GLubyte* s = gl.glGetString(e);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string();
  };
  c->version_ = str(GL_VERSION);
  c->renderer_ = str(GL_RENDERER);
  c->glsl_ = str(GL_SHADING_LANGUAGE_VERSION);
  gl.glGetIntegerv(GL_MAJOR_VERSION, &c->major_);
  gl.glGetIntegerv(GL_MINOR_VERSION, &c->minor_);
  GLint n = 0;
  gl.glGetIntegerv(GL_NUM_EXTENSIONS, &n);
  for (GLint i = 0; i < n; ++i)
    if (const GLubyte* e = gl.glGetStringi(GL_EXTENSIONS, GLuint(i)))
      c->extensions_.emplace_back(reinterpret_cast<const char*>(e));
  std::sort(c->extensions_.begin(), c->extensions_.end());
  if (!renderer_is(c->renderer_, driver))
    return fail("GALLIUM_DRIVER=" + driver + " gave the renderer '" + c->renderer_ + "'");
  if (!c->at_least(3, 3)) return fail("OpenGL " + c->version_ + ": the target needs 3.3 core");
  if (c->has_extension("GL_ARB_polygon_offset_clamp") || c->has_extension("GL_EXT_polygon_offset_clamp")) {
    c->gl_.glPolygonOffsetClamp =
        reinterpret_cast<PFNGLPOLYGONOFFSETCLAMPPROC>(eglGetProcAddress("glPolygonOffsetClamp"));
    if (!c->gl_.glPolygonOffsetClamp)
      c->gl_.glPolygonOffsetClamp =
          reinterpret_cast<PFNGLPOLYGONOFFSETCLAMPPROC>(eglGetProcAddress("glPolygonOffsetClampEXT"));
  }
  c->release();
  return c;
}

Context::~Context() {
  if (!display_) return;
  DisplayUse& u = display_use();
  std::lock_guard<std::mutex> lock(u.mu);
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  if (context_) eglDestroyContext(display_, context_);
  release_display();
}

bool Context::make_current(std::string& error) {
  if (eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_) == EGL_TRUE) return true;
  error = "eglMakeCurrent: " + egl_error_name(eglGetError());
  return false;
}

void Context::release() { eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT); }

bool Context::has_extension(const std::string& name) const {
  return std::binary_search(extensions_.begin(), extensions_.end(), name);
}

}  // namespace rasterproof::targets::gl
