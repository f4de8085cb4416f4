// Vertex stage drawing the smooth surface from a grid of (u, v) vertices: each vertex is moved
// onto the B-spline surface and gets its analytic normal, so any tessellation of the square (a
// uniform R x R grid, or a finer one where the view needs it) renders the same smooth surface.
// Prepend `#version 330 core` and smooth_surface.glsl. Weld nothing: the cut duplicates evaluate
// to the same point and normal.

uniform mat4 globe_model_view_projection;
uniform mat3 globe_normal_matrix;

layout(location = 0) in vec2 globe_uv;

out vec3 globe_world_position;
out vec3 globe_view_normal;

void main() {
  GlobeSurfacePoint s = globe_evaluate(globe_uv);
  globe_world_position = s.position;
  globe_view_normal = normalize(globe_normal_matrix * s.normal);
  gl_Position = globe_model_view_projection * vec4(s.position, 1.0);
}
