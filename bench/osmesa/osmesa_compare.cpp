// The measurement behind docs/render.md's choice of a software rasterizer over Mesa's off-screen
// OpenGL: the same work as bench_render's render/ss1 (131,072 triangles at 1024², smooth-shaded,
// z-buffered) through OSMesa (Debian libosmesa6-dev, gallium llvmpipe), legacy GL with vertex
// arrays. Not part of the build (globe does not depend on Mesa):
//   g++ -O2 -std=c++20 bench/osmesa/osmesa_compare.cpp -lOSMesa -o /tmp/osmesa_compare
//   /tmp/osmesa_compare
#include <GL/gl.h>
#include <GL/osmesa.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

int main() {
  using clock = std::chrono::steady_clock;
  auto ms = [](clock::time_point a, clock::time_point b) {
    return std::chrono::duration<double, std::milli>(b - a).count();
  };
  // A bumpy 256 x 256 uv sphere: 131,072 triangles, like the octa n = 128 remesh.
  const int R = 256, S = 256;
  std::vector<float> xyz, nrm;
  std::vector<unsigned> idx;
  for (int i = 0; i <= R; ++i)
    for (int j = 0; j <= S; ++j) {
      const double th = M_PI * i / R, ph = 2 * M_PI * j / S;
      const double r = 1 + 0.05 * std::sin(7 * th) * std::cos(5 * ph);
      const double p[3] = {r * std::sin(th) * std::cos(ph), r * std::cos(th),
                           r * std::sin(th) * std::sin(ph)};
      for (int k = 0; k < 3; ++k) xyz.push_back(float(p[k])), nrm.push_back(float(p[k] / r));
    }
  for (int i = 0; i < R; ++i)
    for (int j = 0; j < S; ++j) {
      const unsigned a = i * (S + 1) + j, b = a + 1, c = a + S + 1, d = c + 1;
      idx.insert(idx.end(), {a, c, b, b, c, d});
    }
  const int W = 1024, H = 1024;
  std::vector<unsigned char> pixels(size_t(W) * H * 4);
  const auto t0 = clock::now();
  OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  if (!ctx || !OSMesaMakeCurrent(ctx, pixels.data(), GL_UNSIGNED_BYTE, W, H)) {
    std::fprintf(stderr, "no OSMesa context\n");
    return 1;
  }
  const auto t1 = clock::now();
  std::printf("renderer: %s\n", reinterpret_cast<const char*>(glGetString(GL_RENDERER)));
  glEnable(GL_DEPTH_TEST);
  glEnable(GL_LIGHTING);
  glEnable(GL_LIGHT0);
  glEnable(GL_NORMALIZE);
  glShadeModel(GL_SMOOTH);
  glMatrixMode(GL_PROJECTION);
  glOrtho(-1.1, 1.1, -1.1, 1.1, -10, 10);
  glMatrixMode(GL_MODELVIEW);
  glRotatef(20, 1, 0, 0);
  glRotatef(30, 0, 1, 0);
  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_NORMAL_ARRAY);
  glVertexPointer(3, GL_FLOAT, 0, xyz.data());
  glNormalPointer(GL_FLOAT, 0, nrm.data());
  for (int frame = 0; frame < 6; ++frame) {
    const auto a = clock::now();
    glClearColor(1, 1, 1, 1);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDrawElements(GL_TRIANGLES, GLsizei(idx.size()), GL_UNSIGNED_INT, idx.data());
    glFinish();
    const auto b = clock::now();
    std::printf("frame %d: %.1f ms\n", frame, ms(a, b));
  }
  std::printf("context creation: %.1f ms\n", ms(t0, t1));
  OSMesaDestroyContext(ctx);
  return 0;
}
