// Helpers of the smooth-surface suites (tests/smooth, tests/smooth_long).
#pragma once

#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "globe/gim/domain_grid.h"
#include "globe/mesh/io.h"
#include "globe/remesh/remesh.h"
#include "globe/sphere/parametrize.h"
#include "support/fixtures.h"

namespace globe::test {

/// A smooth closed star-shaped surface sampled over the flat octahedron at n, moved by `offset`:
/// every grid duplicate is the same domain point, so the image obeys the extension rules exactly.
inline std::vector<Vec3> bumpy_flat_octa_image(int n, const Vec3& offset = Vec3::Zero()) {
  const DomainGrid g = make_domain_grid(DomainType::FlatOctahedron, n);
  std::vector<Vec3> s;
  for (const Vec3& d : g.points) {
    const Vec3 p = d.normalized();
    const double r = 1.0 + 0.2 * std::sin(3 * p.x()) * std::cos(2 * p.y()) + 0.1 * p.z();
    s.push_back(Vec3(1.5 * p.x(), p.y(), 0.8 * p.z()) * r + offset);
  }
  return s;
}

/// The flat-octa geometry image of a shared model at n (effort-0 parametrization), cached.
inline const std::vector<Vec3>& flat_octa_model_image(const std::string& name, int n) {
  static std::map<std::pair<std::string, int>, std::vector<Vec3>> cache;
  auto& img = cache[{name, n}];
  if (img.empty()) {
    const Mesh mesh = read_mesh(shared_models_dir() / (name + ".obj"));
    const auto param = parametrize_sphere(mesh, {.effort = 0});
    RemeshOptions ro;
    ro.domain = DomainType::FlatOctahedron;
    ro.n = n;
    ro.metrics = false;
    ro.stretch_sm = false;
    img = remesh_geometry_image(mesh, param.sphere_points, ro).samples.positions;
  }
  return img;
}

}  // namespace globe::test
