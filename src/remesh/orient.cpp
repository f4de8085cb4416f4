#include "globe/remesh/orient.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "globe/core/error.h"
#include "globe/core/random.h"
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

std::vector<Mat3> orientation_starts(int count) {
  if (count < 1) throw_invalid_input("orientation_starts: need at least 1 start");
  std::vector<Mat3> out;
  out.reserve(count);
  out.push_back(Mat3::Identity());
  // Shoemake's uniform random rotations from a fixed splitmix64 stream: deterministic, spread
  // over SO(3), independent of the mesh.
  SplitMix rng{0x9E3779B97F4A7C15ull};
  while (static_cast<int>(out.size()) < count) {
    const double u1 = rng.uniform(), u2 = rng.uniform(), u3 = rng.uniform();
    const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
    const Eigen::Quaterniond q(a * std::sin(2 * kPi * u2), a * std::cos(2 * kPi * u2),
                               b * std::sin(2 * kPi * u3), b * std::cos(2 * kPi * u3));
    out.push_back(q.normalized().toRotationMatrix());
  }
  return out;
}

OrientResult optimize_orientation(const Mesh& mesh, std::span<const Vec3> sphere_points,
                                  const SphereLocator& locator, const DomainMap& map,
                                  const OrientOptions& options) {
  if (sphere_points.size() != mesh.positions.size())
    throw_invalid_input("optimize_orientation: " + std::to_string(sphere_points.size()) +
                        " sphere points for a mesh of " + std::to_string(mesh.n_vertices()) +
                        " vertices; pass the parametrization of this mesh");
  if (options.n < 0 || options.n > 1024 || !(options.final_step > 0.0) ||
      !(options.initial_step >= options.final_step) || options.max_evaluations < 1 ||
      options.starts < 1 || options.starts > 1000)
    throw_invalid_input(
        "optimize_orientation: need 0 <= n <= 1024, 0 < final_step <= initial_step and "
        "max_evaluations >= 1, 1 <= starts <= 1000");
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

  // The pattern search from one start rotation R0; returns its best rotation and efficiency.
  auto pattern_search = [&](const Mat3& R0, double e0, int budget) {
    Mat3 best_R = R0;
    double best = e0;
    int used = 0;
    for (double h = options.initial_step; h >= options.final_step * (1.0 - 1e-12); h *= 0.5) {
      bool moved = true;
      while (moved && used < budget) {
        moved = false;
        for (int k = 0; k < 3 && used < budget; ++k)
          for (double sign : {1.0, -1.0}) {
            if (used >= budget) break;
            const Mat3 R = Eigen::AngleAxisd(sign * h, Vec3::Unit(k)).toRotationMatrix() * best_R;
            const double e = efficiency(R);
            ++used;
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
      if (used >= budget) break;
    }
    return std::pair<Mat3, double>(best_R, best);
  };

  const double e_identity = efficiency(Mat3::Identity());
  r.efficiency_before = e_identity;
  auto [best_R, best] = pattern_search(Mat3::Identity(), e_identity, options.max_evaluations - 1);
  r.start = 0;
  // Further starts (multi-start): a fixed, spread set of rotations; each is searched like the
  // first, and a start replaces the best only if it is better by more than rounding.
  const std::vector<Mat3> starts = orientation_starts(options.starts);
  for (int k = 1; k < static_cast<int>(starts.size()); ++k) {
    const double e0 = efficiency(starts[k]);
    auto [R, e] = pattern_search(starts[k], e0, options.max_evaluations - 1);
    if (e > best * (1.0 + 1e-9)) {
      best = e;
      best_R = R;
      r.start = k;
    }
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
