// scale_spread: how much the spherical parametrization depends on the input's units and placement
// (issue 6; docs/robustness.md, "Scale and position invariance"). Parametrizes eight copies of a
// mesh — ×1, ×1e-6, ×1e6, +1e6, ×3, ×1/3, ×7, +(-12345.678, 1, 2) — and prints each copy's S → M
// stretch efficiency and how far its map is from the original's (after the canonical rotation,
// which every parametrization ends with), then the spread.
//
//   scale_spread MESH [--effort N] [--reproducible] [--threads N]
//
// One thread by default: the map does not depend on the thread count, and the copies run one
// after another.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "globe/mesh/io.h"
#include "globe/sphere/parametrize.h"

namespace {

struct Copy {
  const char* what;
  double scale;
  globe::Vec3 offset;
};

const Copy kCopies[] = {
    {"original", 1.0, {0, 0, 0}}, {"x 1e-6", 1e-6, {0, 0, 0}},
    {"x 1e6", 1e6, {0, 0, 0}},    {"+ 1e6", 1.0, {1e6, 1e6, 1e6}},
    {"x 3", 3.0, {0, 0, 0}},      {"x 1/3", 1.0 / 3.0, {0, 0, 0}},
    {"x 7", 7.0, {0, 0, 0}},      {"+ (-12345.678, 1, 2)", 1.0, {-12345.678, 1.0, 2.0}}};

int usage() {
  std::fprintf(stderr, "usage: scale_spread MESH [--effort N] [--reproducible] [--threads N]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage();
  globe::SphereParamOptions options;
  options.threads = 1;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--reproducible") {
      options.reproducible = true;
    } else if ((a == "--effort" || a == "--threads") && i + 1 < argc) {
      (a == "--effort" ? options.effort : options.threads) = std::atoi(argv[++i]);
    } else {
      return usage();
    }
  }
  try {
    const globe::Mesh mesh = globe::read_mesh(argv[1]);
    std::vector<globe::Vec3> reference;
    double lo = 1.0, hi = 0.0;
    std::printf("%-22s %14s %10s %8s\n", "copy", "efficiency", "map dmax", "param s");
    for (const Copy& c : kCopies) {
      globe::Mesh copy = mesh;
      for (globe::Vec3& p : copy.positions) p = c.scale * p + c.offset;
      const globe::SphereParamResult r = globe::parametrize_sphere(copy, options);
      if (reference.empty()) reference = r.sphere_points;
      double dmax = 0.0;
      for (std::size_t v = 0; v < reference.size(); ++v)
        dmax = std::max(dmax, (r.sphere_points[v] - reference[v]).norm());
      lo = std::min(lo, r.stretch_efficiency);
      hi = std::max(hi, r.stretch_efficiency);
      std::printf("%-22s %14.9f %10.2e %8.2f\n", c.what, r.stretch_efficiency, dmax,
                  r.seconds_param);
      std::fflush(stdout);
    }
    std::printf("spread %.2e (min %.9f, max %.9f)\n", hi - lo, lo, hi);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "scale_spread: %s\n", e.what());
    return 1;
  }
  return 0;
}
