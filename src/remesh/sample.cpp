#include "globe/remesh/sample.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <string>

#include "globe/core/error.h"
#include "globe/core/timer.h"
#include "globe/sphere/locate.h"

namespace globe {

std::vector<Vec3> vertex_normals(const Mesh& mesh) {
  std::vector<Vec3> n(mesh.positions.size(), Vec3::Zero());
  for (const Face& f : mesh.faces) {
    // The cross product's length is twice the area: area weighting for free.
    const Vec3 fn = (mesh.positions[f[1]] - mesh.positions[f[0]])
                        .cross(mesh.positions[f[2]] - mesh.positions[f[0]]);
    for (Index v : f) n[v] += fn;
  }
  for (Vec3& v : n) {
    const double len = v.norm();
    v = len > 0.0 ? Vec3(v / len) : Vec3(Vec3::UnitZ());
  }
  return n;
}

SurfaceSamples sample_surface(const Mesh& mesh, std::span<const Vec3> sphere_points,
                              std::span<const Vec3> queries, const SampleOptions& options,
                              const Progress& progress) {
  if (sphere_points.size() != mesh.positions.size())
    throw_invalid_input("sample_surface: " + std::to_string(sphere_points.size()) +
                        " sphere points for a mesh of " + std::to_string(mesh.n_vertices()) +
                        " vertices ('" + mesh.name + "'); pass the parametrization of this mesh");
  Stopwatch watch;
  report_progress(progress, "locator", 0.0);
  const SphereLocator locator(sphere_points, mesh.faces,
                              {.resolution = options.locator_resolution});
  const double seconds_locator = watch.seconds();
  SurfaceSamples out = sample_surface(mesh, locator, queries, options, progress);
  out.seconds_locator = seconds_locator;
  return out;
}

SurfaceSamples sample_surface(const Mesh& mesh, const SphereLocator& locator,
                              std::span<const Vec3> queries, const SampleOptions& options,
                              const Progress& progress) {
  Stopwatch watch;
  SurfaceSamples out;

  std::vector<Vec3> computed_normals;
  const std::vector<Vec3>* normals = nullptr;
  if (options.normals) {
    if (mesh.has_normals()) {
      normals = &mesh.normals;
    } else {
      computed_normals = vertex_normals(mesh);
      normals = &computed_normals;
    }
  }
  const bool colors = options.colors && mesh.has_colors();
  const bool texcoords = options.texcoords && mesh.has_texcoords();
  const std::size_t ns = queries.size();
  out.positions.resize(ns);
  out.valid.assign(ns, 1);
  out.face.resize(ns);
  out.bary.resize(ns);
  if (normals) out.normals.resize(ns);
  if (colors) out.colors.resize(ns);
  if (texcoords) out.texcoords.resize(ns);
  std::vector<std::uint8_t> unlocated(ns, 0);

  auto sample_one = [&](std::size_t s) {
    const SphereLocation loc = locator.locate(queries[s]);
    const Face& t = mesh.faces[loc.face];
    const auto& w = loc.bary;
    out.face[s] = loc.face;
    out.bary[s] = w;
    out.positions[s] =
        w[0] * mesh.positions[t[0]] + w[1] * mesh.positions[t[1]] + w[2] * mesh.positions[t[2]];
    if (mesh.is_hole_face(loc.face)) out.valid[s] = 0;
    if (loc.inside_margin < -1e-9) unlocated[s] = 1;
    if (normals) {
      const Vec3 n = w[0] * (*normals)[t[0]] + w[1] * (*normals)[t[1]] + w[2] * (*normals)[t[2]];
      const double len = n.norm();
      out.normals[s] = len > 0.0 ? Vec3(n / len) : (*normals)[t[0]];
    }
    if (colors)
      out.colors[s] = static_cast<float>(w[0]) * mesh.colors[t[0]] +
                      static_cast<float>(w[1]) * mesh.colors[t[1]] +
                      static_cast<float>(w[2]) * mesh.colors[t[2]];
    if (texcoords)
      out.texcoords[s] =
          w[0] * mesh.texcoords[t[0]] + w[1] * mesh.texcoords[t[1]] + w[2] * mesh.texcoords[t[2]];
  };

  constexpr std::size_t kRounds = 10;
  for (std::size_t r = 0; r < kRounds; ++r) {
    const std::size_t lo = ns * r / kRounds, hi = ns * (r + 1) / kRounds;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(lo, hi, 1024),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        for (std::size_t s = range.begin(); s != range.end(); ++s) sample_one(s);
                      });
    report_progress(progress, "sampling", static_cast<double>(r + 1) / kRounds);
  }
  for (std::size_t s = 0; s < ns; ++s) {
    out.invalid_samples += out.valid[s] ? 0 : 1;
    out.unlocated_samples += unlocated[s];
  }
  out.seconds_sampling = watch.seconds();
  return out;
}

}  // namespace globe
