#include "globe/sphere/locate.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "globe/core/error.h"
#include "globe/core/spherical.h"

namespace globe {
namespace {

// Half-angle of the cap around a cube-face axis that contains the face's region (the corner
// direction (1,1,1)/√3 is at acos(1/√3) from the axis).
const double kFaceCapAngle = std::acos(1.0 / std::sqrt(3.0));

struct CubeCoord {
  int face;  // 2·axis + (negative ? 1 : 0)
  double u, v;
};

// Major axis (ties to the lowest axis) and gnomonic coordinates on that cube face.
CubeCoord cube_coord(const Vec3& p) {
  int axis = 0;
  if (std::abs(p[1]) > std::abs(p[axis])) axis = 1;
  if (std::abs(p[2]) > std::abs(p[axis])) axis = 2;
  const double m = std::abs(p[axis]);
  return {2 * axis + (p[axis] < 0 ? 1 : 0), p[(axis + 1) % 3] / m, p[(axis + 2) % 3] / m};
}

Vec3 face_normal(int k) {
  Vec3 n = Vec3::Zero();
  n[k / 2] = (k % 2) ? -1.0 : 1.0;
  return n;
}

}  // namespace

SphereLocator::SphereLocator(std::span<const Vec3> sphere_points, std::span<const Face> faces,
                             const SphereLocatorOptions& options)
    : points_(sphere_points), faces_(faces) {
  if (faces.empty() || sphere_points.empty())
    throw_invalid_input("sphere locator: empty spherical triangulation (" +
                        std::to_string(sphere_points.size()) + " points, " +
                        std::to_string(faces.size()) + " faces)");
  const auto nv = static_cast<Index>(sphere_points.size());
  for (Index v = 0; v < nv; ++v)
    if (!sphere_points[v].allFinite() || sphere_points[v].norm() < 0.5)
      throw_invalid_input("sphere locator: sphere point " + std::to_string(v) +
                          " is not a finite unit vector");
  for (std::size_t f = 0; f < faces.size(); ++f)
    for (Index v : faces[f])
      if (v < 0 || v >= nv)
        throw_invalid_input("sphere locator: face " + std::to_string(f) + " has vertex index " +
                            std::to_string(v) + " outside [0, " + std::to_string(nv) + ")");
  const auto nf = static_cast<double>(faces.size());
  resolution_ = options.resolution > 0
                    ? options.resolution
                    : std::clamp(static_cast<int>(std::lround(std::sqrt(nf / 6.0))), 1, 1024);
  const int g = resolution_;
  const std::size_t ncells = 6 * static_cast<std::size_t>(g) * g;

  // Visit the cells each triangle may touch; called twice (count, then fill) so the CSR lists are
  // in increasing face order.
  auto for_each_cell = [&](Index f, auto&& emit) {
    const Face& t = faces_[f];
    const Vec3& a = points_[t[0]];
    const Vec3& b = points_[t[1]];
    const Vec3& c = points_[t[2]];
    const Vec3 sum = a + b + c;
    double radius = kPi;
    Vec3 centre = Vec3::UnitX();
    if (sum.norm() > 1e-6) {
      centre = sum.normalized();
      radius = std::max({arc_length(centre, a), arc_length(centre, b), arc_length(centre, c)});
    }
    const bool huge = radius > 80.0 * kPi / 180.0;
    for (int k = 0; k < 6; ++k) {
      const Vec3 n = face_normal(k);
      if (!huge && arc_length(centre, n) > radius + kFaceCapAngle + 1e-6) continue;
      const int axis = k / 2;
      const double sgn = (k % 2) ? -1.0 : 1.0;
      int i0 = 0, i1 = g - 1, j0 = 0, j1 = g - 1;
      const double ha = sgn * a[axis], hb = sgn * b[axis], hc = sgn * c[axis];
      if (!huge && ha > 1e-9 && hb > 1e-9 && hc > 1e-9) {
        // The whole triangle is in front of this face: its gnomonic image is the straight
        // triangle of its projected corners, so their box bounds it exactly.
        const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
        const double ua = a[a1] / ha, ub = b[a1] / hb, uc = c[a1] / hc;
        const double va = a[a2] / ha, vb = b[a2] / hb, vc = c[a2] / hc;
        const double margin = 1e-9;
        const double ulo = std::min({ua, ub, uc}) - margin, uhi = std::max({ua, ub, uc}) + margin;
        const double vlo = std::min({va, vb, vc}) - margin, vhi = std::max({va, vb, vc}) + margin;
        if (ulo > 1.0 || uhi < -1.0 || vlo > 1.0 || vhi < -1.0) continue;
        auto cell = [g](double x) {
          return std::clamp(static_cast<int>(std::floor((x + 1.0) * 0.5 * g)), 0, g - 1);
        };
        i0 = cell(ulo);
        i1 = cell(uhi);
        j0 = cell(vlo);
        j1 = cell(vhi);
      }
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) emit((static_cast<std::size_t>(k) * g + j) * g + i);
    }
  };

  cell_start_.assign(ncells + 1, 0);
  for (Index f = 0; f < static_cast<Index>(faces.size()); ++f)
    for_each_cell(f, [&](std::size_t cell) { ++cell_start_[cell + 1]; });
  for (std::size_t c = 0; c < ncells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_faces_.resize(cell_start_[ncells]);
  std::vector<Index> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (Index f = 0; f < static_cast<Index>(faces.size()); ++f)
    for_each_cell(f, [&](std::size_t cell) { cell_faces_[fill[cell]++] = f; });
}

double SphereLocator::mean_cell_occupancy() const {
  return static_cast<double>(cell_faces_.size()) / static_cast<double>(cell_start_.size() - 1);
}

// min over the three edges of the signed distance of p to the edge's great-circle plane
// (positive inside a CCW triangle).
double SphereLocator::score(Index f, const Vec3& p) const {
  const Face& t = faces_[f];
  double s = 1e300;
  for (int k = 0; k < 3; ++k) {
    const Vec3 n = points_[t[k]].cross(points_[t[(k + 1) % 3]]);
    const double len = n.norm();
    s = std::min(s, len > 0.0 ? n.dot(p) / len : -1.0);
  }
  return s;
}

SphereLocation SphereLocator::locate(const Vec3& direction) const {
  const double len = direction.norm();
  const Vec3 p = len > 0.0 ? Vec3(direction / len) : Vec3(Vec3::UnitZ());
  const CubeCoord cc = cube_coord(p);
  const int g = resolution_;
  auto cell = [g](double x) {
    return std::clamp(static_cast<int>(std::floor((x + 1.0) * 0.5 * g)), 0, g - 1);
  };
  const std::size_t c = (static_cast<std::size_t>(cc.face) * g + cell(cc.v)) * g + cell(cc.u);
  Index best = -1;
  double best_score = -1e300;
  for (Index k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
    const Index f = cell_faces_[k];
    const double s = score(f, p);
    if (s > best_score) {  // strict: ties keep the lowest face index (lists are sorted)
      best_score = s;
      best = f;
    }
  }
  if (best < 0 || best_score < -1e-9) {
    // Nothing in the cell contains p (a non-embedding, or rounding at a vertex): search all.
    for (Index f = 0; f < static_cast<Index>(faces_.size()); ++f) {
      const double s = score(f, p);
      if (s > best_score) {
        best_score = s;
        best = f;
      }
    }
  }
  SphereLocation out;
  out.face = best;
  out.inside_margin = best_score;
  const Face& t = faces_[best];
  const Vec3& a = points_[t[0]];
  const Vec3& b = points_[t[1]];
  const Vec3& cpt = points_[t[2]];
  const Vec3 n = (b - a).cross(cpt - a);
  const double nn = n.squaredNorm();
  const double denom = n.dot(p);
  if (!(nn > 0.0) || !(std::abs(denom) > 0.0)) return out;  // degenerate: first corner
  const Vec3 x = p * (n.dot(a) / denom);                    // inverse gnomonic projection
  std::array<double, 3> w{n.dot((b - x).cross(cpt - x)) / nn, n.dot((cpt - x).cross(a - x)) / nn,
                          n.dot((a - x).cross(b - x)) / nn};
  double sum = 0.0;
  for (double& wi : w) sum += (wi = std::max(0.0, wi));
  if (sum > 0.0)
    for (double& wi : w) wi /= sum;
  else
    w = {1.0, 0.0, 0.0};
  out.bary = w;
  return out;
}

}  // namespace globe
