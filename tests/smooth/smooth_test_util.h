// Helpers of the smooth-surface suites (tests/smooth, tests/smooth_long).
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "globe/mesh/io.h"
#include "globe/remesh/remesh.h"
#include "globe/sphere/parametrize.h"
#include "support/fixtures.h"

namespace globe::test {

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
