// Evaluates the smooth surface on an R x R parameter grid, one fragment per grid point (pixel
// (i, j) = (u, v) = (i, j) / (R - 1)), into four RGBA32F colour attachments: position, dS/du,
// dS/dv, unit normal (alpha 1). Draw a full-screen triangle into an R x R framebuffer.
// Prepend `#version 330 core` and smooth_surface.glsl.

uniform int globe_resolution;  // R >= 2

layout(location = 0) out vec4 out_position;
layout(location = 1) out vec4 out_du;
layout(location = 2) out vec4 out_dv;
layout(location = 3) out vec4 out_normal;

void main() {
  // Exact lattice cell and local parameter from integers: i·2n = k·(R−1) + r, t = r / (R−1).
  ivec2 ij = ivec2(gl_FragCoord.xy);
  int N = 2 * globe_n, M = globe_resolution - 1;
  ivec2 scaled = ij * N;
  ivec2 k = min(scaled / M, ivec2(N - 1));
  vec2 t = vec2(scaled - k * M) / float(M);
  GlobeSurfacePoint s = globe_evaluate_cell(k, t);
  out_position = vec4(s.position, 1.0);
  out_du = vec4(s.du, 1.0);
  out_dv = vec4(s.dv, 1.0);
  out_normal = vec4(s.normal, 1.0);
}
