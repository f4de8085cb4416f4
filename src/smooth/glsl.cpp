// The embedded GLSL sources and their OpenGL harness: a surfaceless EGL context (libEGL opened at
// run time, every entry point fetched through eglGetProcAddress), the control grid as an RGB32F
// texture, one full-screen triangle into four RGBA32F targets, glReadPixels of floats.
#include "globe/smooth/glsl.h"

#include <dlfcn.h>

#include <algorithm>
#include <cstring>
#include <memory>

#include "globe/core/error.h"
#include "globe/core/timer.h"

#if __has_include(<EGL/egl.h>) && __has_include(<GL/glcorearb.h>)
#define GLOBE_HAVE_GL_HEADERS 1
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/glcorearb.h>
#else
#define GLOBE_HAVE_GL_HEADERS 0
#endif

namespace globe {

namespace glsl_sources {
// Defined in the file shaders/CMakeLists.txt generates.
extern const char* const smooth_surface_glsl;
extern const char* const smooth_evaluate_frag;
extern const char* const smooth_surface_vert;
extern const char* const fullscreen_vert;
}  // namespace glsl_sources

std::string_view smooth_glsl_library() {
  return glsl_sources::smooth_surface_glsl;
}
std::string_view smooth_glsl_evaluate_fragment() {
  return glsl_sources::smooth_evaluate_frag;
}
std::string_view smooth_glsl_surface_vertex() {
  return glsl_sources::smooth_surface_vert;
}
std::string_view smooth_glsl_fullscreen_vertex() {
  return glsl_sources::fullscreen_vert;
}

std::string smooth_glsl_program(std::string_view main_source) {
  std::string s = "#version 330 core\n";
  s += smooth_glsl_library();
  s += "\n";
  s += main_source;
  return s;
}

std::vector<float> smooth_control_texture(const SmoothSurface& surface) {
  std::vector<float> t;
  t.reserve(surface.control_points().size() * 3);
  for (const Vec3& p : surface.control_points())
    for (int c = 0; c < 3; ++c) t.push_back(static_cast<float>(p[c]));
  return t;
}

SmoothSurface smooth_surface_as_float(const SmoothSurface& surface) {
  const std::vector<float> t = smooth_control_texture(surface);
  std::vector<Vec3> c(t.size() / 3);
  for (std::size_t k = 0; k < c.size(); ++k) c[k] = Vec3(t[3 * k], t[3 * k + 1], t[3 * k + 2]);
  return SmoothSurface::from_control_points(surface.n(), std::move(c));
}

#if GLOBE_HAVE_GL_HEADERS

namespace {

// The entry points used, loaded at run time.
struct Gl {
  PFNEGLGETPROCADDRESSPROC GetProcAddress = nullptr;
  PFNEGLQUERYSTRINGPROC QueryString = nullptr;
  PFNEGLGETDISPLAYPROC GetDisplay = nullptr;
  PFNEGLGETPLATFORMDISPLAYEXTPROC GetPlatformDisplayEXT = nullptr;
  PFNEGLINITIALIZEPROC Initialize = nullptr;
  PFNEGLTERMINATEPROC Terminate = nullptr;
  PFNEGLBINDAPIPROC BindAPI = nullptr;
  PFNEGLCHOOSECONFIGPROC ChooseConfig = nullptr;
  PFNEGLCREATECONTEXTPROC CreateContext = nullptr;
  PFNEGLDESTROYCONTEXTPROC DestroyContext = nullptr;
  PFNEGLMAKECURRENTPROC MakeCurrent = nullptr;
  PFNGLGETSTRINGPROC GetString = nullptr;
  PFNGLGETINTEGERVPROC GetIntegerv = nullptr;
  PFNGLGETERRORPROC GetError = nullptr;
  PFNGLCREATESHADERPROC CreateShader = nullptr;
  PFNGLSHADERSOURCEPROC ShaderSource = nullptr;
  PFNGLCOMPILESHADERPROC CompileShader = nullptr;
  PFNGLGETSHADERIVPROC GetShaderiv = nullptr;
  PFNGLGETSHADERINFOLOGPROC GetShaderInfoLog = nullptr;
  PFNGLCREATEPROGRAMPROC CreateProgram = nullptr;
  PFNGLATTACHSHADERPROC AttachShader = nullptr;
  PFNGLLINKPROGRAMPROC LinkProgram = nullptr;
  PFNGLGETPROGRAMIVPROC GetProgramiv = nullptr;
  PFNGLGETPROGRAMINFOLOGPROC GetProgramInfoLog = nullptr;
  PFNGLUSEPROGRAMPROC UseProgram = nullptr;
  PFNGLDELETESHADERPROC DeleteShader = nullptr;
  PFNGLDELETEPROGRAMPROC DeleteProgram = nullptr;
  PFNGLGETUNIFORMLOCATIONPROC GetUniformLocation = nullptr;
  PFNGLUNIFORM1IPROC Uniform1i = nullptr;
  PFNGLGENTEXTURESPROC GenTextures = nullptr;
  PFNGLDELETETEXTURESPROC DeleteTextures = nullptr;
  PFNGLBINDTEXTUREPROC BindTexture = nullptr;
  PFNGLACTIVETEXTUREPROC ActiveTexture = nullptr;
  PFNGLTEXIMAGE2DPROC TexImage2D = nullptr;
  PFNGLTEXPARAMETERIPROC TexParameteri = nullptr;
  PFNGLPIXELSTOREIPROC PixelStorei = nullptr;
  PFNGLGENFRAMEBUFFERSPROC GenFramebuffers = nullptr;
  PFNGLDELETEFRAMEBUFFERSPROC DeleteFramebuffers = nullptr;
  PFNGLBINDFRAMEBUFFERPROC BindFramebuffer = nullptr;
  PFNGLFRAMEBUFFERTEXTURE2DPROC FramebufferTexture2D = nullptr;
  PFNGLCHECKFRAMEBUFFERSTATUSPROC CheckFramebufferStatus = nullptr;
  PFNGLDRAWBUFFERSPROC DrawBuffers = nullptr;
  PFNGLREADBUFFERPROC ReadBuffer = nullptr;
  PFNGLREADPIXELSPROC ReadPixels = nullptr;
  PFNGLVIEWPORTPROC Viewport = nullptr;
  PFNGLGENVERTEXARRAYSPROC GenVertexArrays = nullptr;
  PFNGLDELETEVERTEXARRAYSPROC DeleteVertexArrays = nullptr;
  PFNGLBINDVERTEXARRAYPROC BindVertexArray = nullptr;
  PFNGLDRAWARRAYSPROC DrawArrays = nullptr;
  PFNGLFINISHPROC Finish = nullptr;
};

template <class F>
bool load(F& f, void* lib, const char* name) {
  f = reinterpret_cast<F>(dlsym(lib, name));
  return f != nullptr;
}
template <class F>
bool load_proc(const Gl& gl, F& f, const char* name) {
  f = reinterpret_cast<F>(gl.GetProcAddress(name));
  return f != nullptr;
}

// One surfaceless context, torn down in reverse order.
struct Context {
  void* lib = nullptr;
  Gl gl;
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  ~Context() {
    if (context != EGL_NO_CONTEXT) {
      gl.MakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      gl.DestroyContext(display, context);
    }
    if (display != EGL_NO_DISPLAY) gl.Terminate(display);
    if (lib) dlclose(lib);
  }
};

bool has_extension(const char* list, const char* name) {
  if (!list) return false;
  const std::size_t len = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)); p += len)
    if ((p == list || p[-1] == ' ') && (p[len] == ' ' || p[len] == '\0')) return true;
  return false;
}

// Opens libEGL, a surfaceless display and an OpenGL 3.3 core context; "" on success, else why not.
std::string open_context(Context& c) {
  c.lib = dlopen("libEGL.so.1", RTLD_NOW | RTLD_LOCAL);
  if (!c.lib) return "libEGL.so.1 not found (install libegl1 and Mesa: libegl-mesa0)";
  Gl& gl = c.gl;
  if (!load(gl.GetProcAddress, c.lib, "eglGetProcAddress") ||
      !load(gl.QueryString, c.lib, "eglQueryString") ||
      !load(gl.GetDisplay, c.lib, "eglGetDisplay") ||
      !load(gl.Initialize, c.lib, "eglInitialize") || !load(gl.Terminate, c.lib, "eglTerminate") ||
      !load(gl.BindAPI, c.lib, "eglBindAPI") || !load(gl.ChooseConfig, c.lib, "eglChooseConfig") ||
      !load(gl.CreateContext, c.lib, "eglCreateContext") ||
      !load(gl.DestroyContext, c.lib, "eglDestroyContext") ||
      !load(gl.MakeCurrent, c.lib, "eglMakeCurrent"))
    return "libEGL.so.1 lacks EGL 1.4 entry points";
  const char* client = gl.QueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (has_extension(client, "EGL_MESA_platform_surfaceless") &&
      load_proc(gl, gl.GetPlatformDisplayEXT, "eglGetPlatformDisplayEXT"))
    c.display =
        gl.GetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (c.display == EGL_NO_DISPLAY) c.display = gl.GetDisplay(EGL_DEFAULT_DISPLAY);
  EGLint major = 0, minor = 0;
  if (c.display == EGL_NO_DISPLAY || !gl.Initialize(c.display, &major, &minor)) {
    c.display = EGL_NO_DISPLAY;
    return "no EGL display (no surfaceless platform and no default display)";
  }
  if (!gl.BindAPI(EGL_OPENGL_API)) return "EGL display without desktop OpenGL";
  EGLConfig config = EGL_NO_CONFIG_KHR;
  if (!has_extension(gl.QueryString(c.display, EGL_EXTENSIONS), "EGL_KHR_no_config_context")) {
    const EGLint want[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLint count = 0;
    if (!gl.ChooseConfig(c.display, want, &config, 1, &count) || count < 1)
      return "no EGL config for desktop OpenGL";
  }
  const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                               3,
                               EGL_CONTEXT_MINOR_VERSION,
                               3,
                               EGL_CONTEXT_OPENGL_PROFILE_MASK,
                               EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                               EGL_NONE};
  c.context = gl.CreateContext(c.display, config, EGL_NO_CONTEXT, attributes);
  if (c.context == EGL_NO_CONTEXT) return "no OpenGL 3.3 core context";
  if (!gl.MakeCurrent(c.display, EGL_NO_SURFACE, EGL_NO_SURFACE, c.context))
    return "the OpenGL context cannot be made current without a surface";
  bool ok = true;
#define GLOBE_GL(name) ok = load_proc(gl, gl.name, "gl" #name) && ok
  GLOBE_GL(GetString);
  GLOBE_GL(GetIntegerv);
  GLOBE_GL(GetError);
  GLOBE_GL(CreateShader);
  GLOBE_GL(ShaderSource);
  GLOBE_GL(CompileShader);
  GLOBE_GL(GetShaderiv);
  GLOBE_GL(GetShaderInfoLog);
  GLOBE_GL(CreateProgram);
  GLOBE_GL(AttachShader);
  GLOBE_GL(LinkProgram);
  GLOBE_GL(GetProgramiv);
  GLOBE_GL(GetProgramInfoLog);
  GLOBE_GL(UseProgram);
  GLOBE_GL(DeleteShader);
  GLOBE_GL(DeleteProgram);
  GLOBE_GL(GetUniformLocation);
  GLOBE_GL(Uniform1i);
  GLOBE_GL(GenTextures);
  GLOBE_GL(DeleteTextures);
  GLOBE_GL(BindTexture);
  GLOBE_GL(ActiveTexture);
  GLOBE_GL(TexImage2D);
  GLOBE_GL(TexParameteri);
  GLOBE_GL(PixelStorei);
  GLOBE_GL(GenFramebuffers);
  GLOBE_GL(DeleteFramebuffers);
  GLOBE_GL(BindFramebuffer);
  GLOBE_GL(FramebufferTexture2D);
  GLOBE_GL(CheckFramebufferStatus);
  GLOBE_GL(DrawBuffers);
  GLOBE_GL(ReadBuffer);
  GLOBE_GL(ReadPixels);
  GLOBE_GL(Viewport);
  GLOBE_GL(GenVertexArrays);
  GLOBE_GL(DeleteVertexArrays);
  GLOBE_GL(BindVertexArray);
  GLOBE_GL(DrawArrays);
  GLOBE_GL(Finish);
#undef GLOBE_GL
  if (!ok) return "the OpenGL library lacks OpenGL 3.3 entry points";
  return "";
}

GLuint compile(const Gl& gl, GLenum type, const std::string& source, const char* what) {
  const GLuint s = gl.CreateShader(type);
  const char* text = source.c_str();
  gl.ShaderSource(s, 1, &text, nullptr);
  gl.CompileShader(s);
  GLint ok = 0;
  gl.GetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {0};
    gl.GetShaderInfoLog(s, sizeof log, nullptr, log);
    std::string line(log);
    std::replace(line.begin(), line.end(), '\n', ' ');
    throw_numerical_error(std::string(what) + " does not compile: " + line);
  }
  return s;
}

}  // namespace

GlEvaluation evaluate_smooth_surface_gl(const SmoothSurface& surface, int R, int repeats) {
  if (R < 2) throw_invalid_input("GL evaluation: resolution " + std::to_string(R) + " < 2");
  if (surface.n() < 1) throw_invalid_input("GL evaluation: the smooth surface is empty");
  GlEvaluation out;
  out.resolution = R;
  Stopwatch timer;
  Context c;
  out.unavailable_reason = open_context(c);
  if (!out.unavailable_reason.empty()) return out;
  const Gl& gl = c.gl;
  out.renderer = reinterpret_cast<const char*>(gl.GetString(GL_RENDERER));
  out.version = reinterpret_cast<const char*>(gl.GetString(GL_VERSION));
  GLint max_size = 0;
  gl.GetIntegerv(GL_MAX_TEXTURE_SIZE, &max_size);
  if (R > max_size || surface.size() > max_size)
    throw_invalid_input("GL evaluation: resolution " + std::to_string(R) + " or control grid " +
                        std::to_string(surface.size()) + " exceeds GL_MAX_TEXTURE_SIZE " +
                        std::to_string(max_size));
  const GLuint vs = compile(gl, GL_VERTEX_SHADER,
                            "#version 330 core\n" + std::string(smooth_glsl_fullscreen_vertex()),
                            "shaders/fullscreen.vert");
  const GLuint fs =
      compile(gl, GL_FRAGMENT_SHADER, smooth_glsl_program(smooth_glsl_evaluate_fragment()),
              "shaders/smooth_evaluate.frag");
  const GLuint program = gl.CreateProgram();
  gl.AttachShader(program, vs);
  gl.AttachShader(program, fs);
  gl.LinkProgram(program);
  GLint linked = 0;
  gl.GetProgramiv(program, GL_LINK_STATUS, &linked);
  if (!linked) {
    char log[2048] = {0};
    gl.GetProgramInfoLog(program, sizeof log, nullptr, log);
    throw_numerical_error(std::string("smooth evaluation program does not link: ") + log);
  }
  gl.UseProgram(program);
  // The control grid: RGB32F, exact texel fetches.
  const std::vector<float> texels = smooth_control_texture(surface);
  GLuint control = 0;
  gl.GenTextures(1, &control);
  gl.ActiveTexture(GL_TEXTURE0);
  gl.BindTexture(GL_TEXTURE_2D, control);
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGB32F, surface.size(), surface.size(), 0, GL_RGB, GL_FLOAT,
                texels.data());
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  gl.Uniform1i(gl.GetUniformLocation(program, "globe_control"), 0);
  gl.Uniform1i(gl.GetUniformLocation(program, "globe_n"), surface.n());
  gl.Uniform1i(gl.GetUniformLocation(program, "globe_resolution"), R);
  // Four RGBA32F targets: position, du, dv, normal.
  GLuint targets[4] = {0, 0, 0, 0}, fbo = 0;
  gl.GenTextures(4, targets);
  gl.GenFramebuffers(1, &fbo);
  gl.BindFramebuffer(GL_FRAMEBUFFER, fbo);
  GLenum buffers[4];
  for (int k = 0; k < 4; ++k) {
    gl.BindTexture(GL_TEXTURE_2D, targets[k]);
    gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, R, R, 0, GL_RGBA, GL_FLOAT, nullptr);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    gl.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0 + k, GL_TEXTURE_2D, targets[k], 0);
    buffers[k] = GL_COLOR_ATTACHMENT0 + k;
  }
  gl.BindTexture(GL_TEXTURE_2D, control);
  gl.DrawBuffers(4, buffers);
  if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw_numerical_error("GL evaluation: the RGBA32F framebuffer is incomplete");
  GLuint vao = 0;
  gl.GenVertexArrays(1, &vao);
  gl.BindVertexArray(vao);
  gl.Viewport(0, 0, R, R);
  gl.Finish();
  out.seconds_setup = timer.seconds();
  out.seconds_evaluate = 1e300;
  for (int r = 0; r < std::max(1, repeats); ++r) {
    Stopwatch t;
    gl.DrawArrays(GL_TRIANGLES, 0, 3);
    gl.Finish();
    out.seconds_evaluate = std::min(out.seconds_evaluate, t.seconds());
  }
  Stopwatch t;
  const std::size_t R2 = static_cast<std::size_t>(R) * R;
  std::vector<float> px(R2 * 4);
  out.points.resize(R2);
  for (int k = 0; k < 4; ++k) {
    gl.ReadBuffer(GL_COLOR_ATTACHMENT0 + k);
    gl.ReadPixels(0, 0, R, R, GL_RGBA, GL_FLOAT, px.data());
    for (std::size_t s = 0; s < R2; ++s) {
      const Vec3 v(px[4 * s], px[4 * s + 1], px[4 * s + 2]);
      SurfacePoint& p = out.points[s];
      (k == 0 ? p.position : k == 1 ? p.du : k == 2 ? p.dv : p.normal) = v;
    }
  }
  out.seconds_readback = t.seconds();
  const GLenum error = gl.GetError();
  gl.DeleteVertexArrays(1, &vao);
  gl.DeleteFramebuffers(1, &fbo);
  gl.DeleteTextures(4, targets);
  gl.DeleteTextures(1, &control);
  gl.DeleteProgram(program);
  gl.DeleteShader(vs);
  gl.DeleteShader(fs);
  if (error != GL_NO_ERROR)
    throw_numerical_error("GL evaluation: OpenGL error 0x" + [&] {
      char b[16];
      std::snprintf(b, sizeof b, "%x", error);
      return std::string(b);
    }());
  out.available = true;
  return out;
}

#else

GlEvaluation evaluate_smooth_surface_gl(const SmoothSurface&, int R, int) {
  GlEvaluation out;
  out.resolution = R;
  out.unavailable_reason =
      "globe was built without the EGL / OpenGL headers (libegl-dev, libgl-dev)";
  return out;
}

#endif

}  // namespace globe
