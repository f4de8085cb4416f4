// Renders a spherical parametrization to PNG (the pictures of docs/sphere.md):
//   PREFIX-model.png  the model with a latitude/longitude checkerboard in sphere coordinates
//   PREFIX-sphere.png the mesh's edges drawn on the sphere
// Usage: example_render_sphere_param MESH PREFIX [EFFORT] [SIZE]
// A tiny orthographic z-buffer rasterizer; no dependencies beyond stb_image_write.
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_WRITE_STATIC
#include <stb/stb_image_write.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <limits>
#include <string>
#include <vector>

#include "globe/core/atomic_file.h"
#include "globe/mesh/io.h"
#include "globe/sphere/parametrize.h"

namespace {

using globe::Vec3;

struct Image {
  int size;
  std::vector<unsigned char> rgb;
  std::vector<double> depth;
  explicit Image(int s)
      : size(s), rgb(3 * s * s, 255), depth(s * s, -std::numeric_limits<double>::infinity()) {}
};

// Rasterizes triangles (a, b, c) already in view space (x right, y up, z toward the viewer,
// all in [-1, 1]); shade(bary) returns the colour.
template <class Shade>
void draw(Image& img, const Vec3& a, const Vec3& b, const Vec3& c, const Shade& shade) {
  const double s = 0.5 * (img.size - 1);
  auto px = [&](const Vec3& p) {
    return Vec3(s * (p.x() * 0.95 + 1), s * (1 - p.y() * 0.95), p.z());
  };
  const Vec3 A = px(a), B = px(b), C = px(c);
  const double area = (B.x() - A.x()) * (C.y() - A.y()) - (C.x() - A.x()) * (B.y() - A.y());
  if (std::abs(area) < 1e-12) return;
  const int x0 = std::max(0, int(std::floor(std::min({A.x(), B.x(), C.x()}))));
  const int x1 = std::min(img.size - 1, int(std::ceil(std::max({A.x(), B.x(), C.x()}))));
  const int y0 = std::max(0, int(std::floor(std::min({A.y(), B.y(), C.y()}))));
  const int y1 = std::min(img.size - 1, int(std::ceil(std::max({A.y(), B.y(), C.y()}))));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const double l0 = ((B.x() - x) * (C.y() - y) - (C.x() - x) * (B.y() - y)) / area;
      const double l1 = ((C.x() - x) * (A.y() - y) - (A.x() - x) * (C.y() - y)) / area;
      const double l2 = 1 - l0 - l1;
      if (l0 < 0 || l1 < 0 || l2 < 0) continue;
      const double z = l0 * A.z() + l1 * B.z() + l2 * C.z();
      double& d = img.depth[y * img.size + x];
      if (z <= d) continue;
      d = z;
      const Vec3 col = shade(Vec3(l0, l1, l2), A, B, C);
      for (int k = 0; k < 3; ++k)
        img.rgb[3 * (y * img.size + x) + k] =
            static_cast<unsigned char>(std::clamp(col[k], 0.0, 1.0) * 255.0 + 0.5);
    }
}

void save(const Image& img, const std::string& path) {
  globe::write_file_atomically(path, [&](const std::filesystem::path& tmp) {
    if (!stbi_write_png(tmp.c_str(), img.size, img.size, 3, img.rgb.data(), 3 * img.size))
      throw std::runtime_error("cannot write " + path);
  });
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s MESH PREFIX [EFFORT] [SIZE]\n", argv[0]);
    return 2;
  }
  try {
    const globe::Mesh mesh = globe::read_mesh(argv[1]);
    globe::SphereParamOptions options;
    if (argc > 3) options.effort = std::atoi(argv[3]);
    const int size = argc > 4 ? std::atoi(argv[4]) : 640;
    const globe::SphereParamResult r = globe::parametrize_sphere(mesh, options);
    std::printf("%s: efficiency %.4f, %d flipped\n", mesh.name.c_str(), r.stretch_efficiency,
                r.flipped_triangles);
    // View: rotate so we look from a slightly raised front direction.
    const double yaw = 0.6, pitch = 0.35;
    globe::Mat3 rot =
        (Eigen::AngleAxisd(pitch, Vec3::UnitX()) * Eigen::AngleAxisd(yaw, Vec3::UnitY()))
            .toRotationMatrix();
    const Vec3 light = Vec3(0.3, 0.5, 1.0).normalized();

    // Model with checkerboard in sphere coordinates.
    Vec3 lo = mesh.positions[0], hi = lo;
    for (const Vec3& p : mesh.positions) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const Vec3 centre = 0.5 * (lo + hi);
    const double radius = 0.5 * (hi - lo).norm();
    Image model(size), sphere(size);
    for (const globe::Face& f : mesh.faces) {
      Vec3 p[3], q[3];
      for (int k = 0; k < 3; ++k) {
        p[k] = rot * ((mesh.positions[f[k]] - centre) / radius);
        q[k] = r.sphere_points[f[k]];
      }
      const Vec3 n = (p[1] - p[0]).cross(p[2] - p[0]).normalized();
      const double lambert = 0.25 + 0.75 * std::abs(n.dot(light));
      draw(model, p[0], p[1], p[2], [&](const Vec3& l, const Vec3&, const Vec3&, const Vec3&) {
        const Vec3 s = (l[0] * q[0] + l[1] * q[1] + l[2] * q[2]).normalized();
        const double lon = std::atan2(s.y(), s.x()), lat = std::asin(std::clamp(s.z(), -1.0, 1.0));
        const int cu = int(std::floor(lon / (globe::kPi / 12))),
                  cv = int(std::floor(lat / (globe::kPi / 12)));
        const bool dark = ((cu + cv) & 1) != 0;
        const Vec3 base = dark ? Vec3(0.85, 0.35, 0.2) : Vec3(0.95, 0.92, 0.85);
        return Vec3(lambert * base);
      });
      Vec3 sp[3];
      for (int k = 0; k < 3; ++k) sp[k] = rot * q[k];
      const Vec3 sn = (sp[0] + sp[1] + sp[2]).normalized();
      const double sl = 0.3 + 0.7 * std::max(0.0, sn.dot(light));
      draw(sphere, sp[0], sp[1], sp[2],
           [&](const Vec3& l, const Vec3& A, const Vec3& B, const Vec3& C) {
             // Distance in pixels to the nearest edge: barycentric times the corresponding height.
             const double twice = std::abs((B - A).x() * (C - A).y() - (C - A).x() * (B - A).y());
             const double h0 = twice / std::hypot((C - B).x(), (C - B).y());
             const double h1 = twice / std::hypot((A - C).x(), (A - C).y());
             const double h2 = twice / std::hypot((B - A).x(), (B - A).y());
             const double dist = std::min({l[0] * h0, l[1] * h1, l[2] * h2});
             const double edge = std::clamp(1.2 - dist, 0.0, 1.0);
             const Vec3 fill(0.55, 0.7, 0.9);
             return Vec3(sl * ((1 - edge) * fill + edge * Vec3(0.1, 0.15, 0.3)));
           });
    }
    save(model, std::string(argv[2]) + "-model.png");
    save(sphere, std::string(argv[2]) + "-sphere.png");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
