#include "globe/mesh/mesh.h"

#include <Eigen/Geometry>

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

double bbox_diagonal(const Mesh& mesh) {
  if (mesh.positions.empty()) return 0.0;
  Vec3 lo = mesh.positions[0], hi = mesh.positions[0];
  for (const Vec3& p : mesh.positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).norm();
}

}  // namespace globe
