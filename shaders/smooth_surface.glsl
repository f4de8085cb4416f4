// The bicubic B-spline surface over a flattened-octahedron geometry image (Praun & Hoppe 2003 §6,
// after Losasso et al. 2003), evaluated on the GPU. Include after a `#version 330 core` line.
//
// Inputs: `globe_control`, the (2n+1) x (2n+1) control grid as an RGB32F texture (texel (i, j) =
// control point (i, j), the layout of `globe smooth`'s <stem>.control.exr / .npy, row j = v), and
// `globe_n`. The lattice continues across the four sides by the §4.1 extension rules (180°
// rotations about the side midpoints), applied here per texel fetch, so the shader needs no
// padded copy. u runs along texel columns, v along rows, both in [0, 1].

uniform sampler2D globe_control;
uniform int globe_n;

// The control point of lattice position p, inside or outside the grid (at most two folds are
// needed for the 4 x 4 neighbourhood of a cell).
vec3 globe_control_point(ivec2 p) {
  int N = 2 * globe_n;
  for (int k = 0; k < 2; ++k) {
    if (p.x < 0) p = ivec2(-p.x, N - p.y);
    else if (p.x > N) p = ivec2(2 * N - p.x, N - p.y);
    else if (p.y < 0) p = ivec2(N - p.x, -p.y);
    else if (p.y > N) p = ivec2(N - p.x, 2 * N - p.y);
  }
  return texelFetch(globe_control, p, 0).xyz;
}

// Uniform cubic B-spline segment weights (value, first and second derivative) at t in [0, 1] for
// the control points k-1 ... k+2.
void globe_basis(float t, out vec4 b, out vec4 d, out vec4 dd) {
  float s = 1.0 - t, t2 = t * t, t3 = t2 * t;
  b = vec4(s * s * s, 3.0 * t3 - 6.0 * t2 + 4.0, -3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0, t3) / 6.0;
  d = vec4(-0.5 * s * s, 1.5 * t2 - 2.0 * t, -1.5 * t2 + t + 0.5, 0.5 * t2);
  dd = vec4(s, 3.0 * t - 2.0, 1.0 - 3.0 * t, t);
}

struct GlobeSurfacePoint {
  vec3 position;
  vec3 du;      // dS/du, u in [0, 1]
  vec3 dv;      // dS/dv
  vec3 normal;  // unit; at the four cone points the mean normal around the point
};

// The surface on lattice cell (k.x, k.y) at local parameters t in [0, 1]^2 (lattice coordinates
// k + t; 0 <= k < 2n). Sums are taken relative to the cell's corner control point so that the
// derivatives do not lose float precision to cancellation.
GlobeSurfacePoint globe_evaluate_cell(ivec2 k, vec2 t) {
  vec4 bx, dx, ddx, by, dy, ddy;
  globe_basis(t.x, bx, dx, ddx);
  globe_basis(t.y, by, dy, ddy);
  vec3 origin = globe_control_point(k);
  vec3 p = vec3(0.0), px = vec3(0.0), py = vec3(0.0);
  vec3 pxx = vec3(0.0), pxy = vec3(0.0), pyy = vec3(0.0);
  for (int b = 0; b < 4; ++b) {
    vec3 r = vec3(0.0), rx = vec3(0.0), rxx = vec3(0.0);
    for (int a = 0; a < 4; ++a) {
      vec3 c = globe_control_point(k + ivec2(a - 1, b - 1)) - origin;
      r += bx[a] * c;
      rx += dx[a] * c;
      rxx += ddx[a] * c;
    }
    p += by[b] * r;
    px += by[b] * rx;
    py += dy[b] * r;
    pxx += by[b] * rxx;
    pxy += dy[b] * rx;
    pyy += ddy[b] * r;
  }
  float N = float(2 * globe_n);
  GlobeSurfacePoint s;
  s.position = origin + p;
  s.du = px * N;
  s.dv = py * N;
  vec3 c = cross(px, py);
  // The side midpoints (cone points): S_u = S_v = 0; the mean of S_u x S_v around the point is
  // (S_uu x S_uv + S_uv x S_vv) / 2.
  bool on_lattice = (t.x == 0.0 || t.x == 1.0) && (t.y == 0.0 || t.y == 1.0);
  ivec2 q = k + ivec2(t.x == 1.0 ? 1 : 0, t.y == 1.0 ? 1 : 0);
  int M = 2 * globe_n, m = globe_n;
  bool cone = on_lattice &&
              (((q.x == 0 || q.x == M) && q.y == m) || ((q.y == 0 || q.y == M) && q.x == m));
  if (cone || dot(c, c) == 0.0) c = cross(pxx, pxy) + cross(pxy, pyy);
  s.normal = normalize(c);
  return s;
}

// The surface at (u, v) in [0, 1]^2.
GlobeSurfacePoint globe_evaluate(vec2 uv) {
  int N = 2 * globe_n;
  vec2 x = clamp(uv, 0.0, 1.0) * float(N);
  ivec2 k = min(ivec2(floor(x)), ivec2(N - 1));
  return globe_evaluate_cell(k, x - vec2(k));
}
