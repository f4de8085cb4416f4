// The GLSL evaluator of the smooth flat-octa surface (Praun & Hoppe 2003 §6: "subdivided in the
// fragment shader pipeline", after Losasso et al. 2003). The sources live in shaders/ and are
// embedded here at build time; evaluate_smooth_surface_gl runs them through OpenGL 3.3 core on a
// surfaceless EGL context (Mesa's llvmpipe needs no GPU and no display), with libEGL loaded at run
// time, so the library has no link-time GL dependency and reports when there is no GL stack.
// Texture contract: the (2n+1)² control grid as an RGB32F texture, texel (i, j) = control point
// (i, j) (smooth_control_texture), plus the uniform globe_n; the shader applies the §4.1
// extension rules itself.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "globe/smooth/smooth_surface.h"

namespace globe {

/// shaders/smooth_surface.glsl: globe_control_point (the extension rules), globe_evaluate(uv) and
/// globe_evaluate_cell(k, t) → GlobeSurfacePoint {position, du, dv, normal}.
std::string_view smooth_glsl_library();
/// shaders/smooth_evaluate.frag: the R × R grid into four RGBA32F targets.
std::string_view smooth_glsl_evaluate_fragment();
/// shaders/smooth_surface.vert: a vertex stage placing (u, v) vertices on the surface.
std::string_view smooth_glsl_surface_vertex();
/// shaders/fullscreen.vert: the full-screen triangle for smooth_evaluate.frag.
std::string_view smooth_glsl_fullscreen_vertex();

/// "#version 330 core\n" + the library + `main_source`: a complete shader.
std::string smooth_glsl_program(std::string_view main_source);

/// The control grid as RGB32F texel data (row j = control row j, 3 floats per texel).
std::vector<float> smooth_control_texture(const SmoothSurface& surface);

/// The surface rounded to the texture's float32 control points (what the shader evaluates).
SmoothSurface smooth_surface_as_float(const SmoothSurface& surface);

struct GlEvaluation {
  bool available = false;          ///< false: no usable GL stack (see unavailable_reason)
  std::string unavailable_reason;  ///< e.g. "libEGL.so.1 not found", "no OpenGL 3.3 context"
  std::string renderer;            ///< GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  std::string version;             ///< GL_VERSION
  int resolution = 0;
  /// R² points, [j·R + i] = (u, v) = (i, j) / (R − 1), from float32 render targets.
  std::vector<SurfacePoint> points;
  double seconds_setup = 0.0;     ///< context, shader compilation, texture upload
  double seconds_evaluate = 0.0;  ///< one draw of the R × R grid until glFinish (best of repeats)
  double seconds_readback = 0.0;  ///< glReadPixels of the four targets
};

/// Evaluates `surface` on the R × R parameter grid with smooth_evaluate.frag. `repeats` ≥ 1
/// draws (the time is the fastest). Returns available = false with a reason when libEGL, a
/// surfaceless display or an OpenGL 3.3 core context is missing; throws globe::Error
/// (NumericalError) when a shader fails to compile or the framebuffer is incomplete, and
/// (InvalidInput) for R < 2 or R above GL_MAX_TEXTURE_SIZE.
GlEvaluation evaluate_smooth_surface_gl(const SmoothSurface& surface, int resolution,
                                        int repeats = 1);

}  // namespace globe
