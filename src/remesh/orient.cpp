#include "globe/remesh/orient.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "globe/core/error.h"
#include "globe/core/timer.h"
#include "globe/gim/domain_grid.h"
#include "globe/metrics/stretch_dm.h"
#include "globe/remesh/remesh.h"

namespace globe {
namespace {

int default_coarse_n(DomainType type) {
  switch (type) {  // about 2,300 unique samples, the same proportions as Table 3's sizes
    case DomainType::Tetrahedron:
      return 34;
    case DomainType::Cube:
      return 20;
    default:
      return 24;
  }
}

}  // namespace

OrientResult optimize_orientation(const Mesh& mesh, std::span<const Vec3> sphere_points,
                                  const SphereLocator& locator, const DomainMap& map,
                                  const OrientOptions& options) {
  if (sphere_points.size() != mesh.positions.size())
    throw_invalid_input("optimize_orientation: " + std::to_string(sphere_points.size()) +
                        " sphere points for a mesh of " + std::to_string(mesh.n_vertices()) +
                        " vertices; pass the parametrization of this mesh");
  if (options.n < 0 || options.n > 1024 || !(options.final_step > 0.0) ||
      !(options.initial_step >= options.final_step) || options.max_evaluations < 1)
    throw_invalid_input(
        "optimize_orientation: need 0 <= n <= 1024, 0 < final_step <= initial_step and "
        "max_evaluations >= 1");
  Stopwatch watch;
  OrientResult r;
  r.n = options.n > 0 ? options.n : default_coarse_n(map.type());
  const DomainGrid grid = make_domain_grid(map.type(), r.n);
  const std::vector<Vec3> queries = grid_sphere_points(grid, map);
  const std::vector<Vec3> domain = stretch_domain_points(grid);
  const bool quads = !grid.quads.empty();
  const std::vector<Face> fixed_triangles = quads ? std::vector<Face>{} : grid_triangles(grid);
  std::vector<Vec3> positions(queries.size());

  // Coarse D → M efficiency of the parametrization rotated by R: sample at Rᵀq.
  auto efficiency = [&](const Mat3& R) {
    ++r.evaluations;
    const Mat3 Rt = R.transpose();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, queries.size(), 256),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        for (std::size_t s = range.begin(); s != range.end(); ++s) {
                          const SphereLocation loc = locator.locate(Rt * queries[s]);
                          const Face& t = mesh.faces[loc.face];
                          positions[s] = loc.bary[0] * mesh.positions[t[0]] +
                                         loc.bary[1] * mesh.positions[t[1]] +
                                         loc.bary[2] * mesh.positions[t[2]];
                        }
                      });
    if (!quads) return stretch_efficiency_dm(domain, positions, fixed_triangles).efficiency;
    return stretch_efficiency_dm(domain, positions, grid_triangles(grid, positions)).efficiency;
  };

  Mat3 best_R = Mat3::Identity();
  double best = efficiency(best_R);
  r.efficiency_before = best;
  for (double h = options.initial_step; h >= options.final_step * (1.0 - 1e-12); h *= 0.5) {
    bool moved = true;
    while (moved && r.evaluations < options.max_evaluations) {
      moved = false;
      for (int k = 0; k < 3 && r.evaluations < options.max_evaluations; ++k)
        for (double sign : {1.0, -1.0}) {
          if (r.evaluations >= options.max_evaluations) break;
          const Mat3 R = Eigen::AngleAxisd(sign * h, Vec3::Unit(k)).toRotationMatrix() * best_R;
          const double e = efficiency(R);
          // A sweep: the remaining moves start from the improved rotation. Gains below 1e-9
          // (relative) are rounding; ignoring them keeps the search the same for a scaled or
          // translated copy of the input.
          if (e > best * (1.0 + 1e-9)) {
            best = e;
            best_R = R;
            moved = true;
          }
        }
    }
    if (r.evaluations >= options.max_evaluations) break;
  }
  // Re-orthonormalize (products of many small rotations drift by rounding).
  const Eigen::Quaterniond q(best_R);
  r.rotation = q.normalized().toRotationMatrix();
  r.angle = Eigen::AngleAxisd(r.rotation).angle();
  r.efficiency_after = best;
  r.seconds = watch.seconds();
  return r;
}

}  // namespace globe
