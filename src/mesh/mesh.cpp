#include "globe/mesh/mesh.h"

#include <Eigen/Geometry>
#include <utility>

namespace globe {

double face_area(const Mesh& mesh, Index f) {
  const Face& t = mesh.faces[f];
  const Vec3& a = mesh.positions[t[0]];
  return 0.5 * (mesh.positions[t[1]] - a).cross(mesh.positions[t[2]] - a).norm();
}

double surface_area(const Mesh& mesh) {
  double area = 0.0;
  for (Index f = 0; f < mesh.n_faces(); ++f) area += face_area(mesh, f);
  return area;
}

namespace {

// Lowest and highest corner of the bounding box of a non-empty mesh.
std::pair<Vec3, Vec3> bounds(const Mesh& mesh) {
  Vec3 lo = mesh.positions[0], hi = mesh.positions[0];
  for (const Vec3& p : mesh.positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return {lo, hi};
}

}  // namespace

double bbox_diagonal(const Mesh& mesh) {
  if (mesh.positions.empty()) return 0.0;
  const auto [lo, hi] = bounds(mesh);
  return (hi - lo).norm();
}

Vec3 bbox_center(const Mesh& mesh) {
  if (mesh.positions.empty()) return Vec3::Zero();
  const auto [lo, hi] = bounds(mesh);
  return 0.5 * (lo + hi);
}

double signed_volume(const Mesh& mesh) {
  const Vec3 o = bbox_center(mesh);
  double volume = 0.0;
  for (const Face& t : mesh.faces) {
    const Vec3 a = mesh.positions[t[0]] - o, b = mesh.positions[t[1]] - o,
               c = mesh.positions[t[2]] - o;
    volume += a.dot(b.cross(c));
  }
  return volume / 6.0;
}

}  // namespace globe
