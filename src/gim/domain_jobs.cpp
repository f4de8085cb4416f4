#include "globe/gim/domain_jobs.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "globe/core/atomic_file.h"
#include "globe/core/error.h"
#include "globe/core/timer.h"
#include "globe/gim/domain_grid.h"

namespace globe {

nlohmann::json domain_table2(int integration_n, const Progress& progress) {
  struct Row {
    std::string name;
    DomainType type;
    int split;
    bool procedural, optimized;
  };
  const Row rows[] = {{"tetra", DomainType::Tetrahedron, 4, true, true},
                      {"octa", DomainType::Octahedron, 4, true, true},
                      {"cube2", DomainType::Cube, 2, true, false},
                      {"cube4", DomainType::Cube, 4, true, true},
                      {"cube8", DomainType::Cube, 8, true, false},
                      {"flat-octa", DomainType::FlatOctahedron, 4, false, true}};
  nlohmann::json table = nlohmann::json::object(), timings = nlohmann::json::object();
  const int total = 5 * 6 + 4;
  int done = 0;
  for (const Row& r : rows) {
    for (int k = 0; k <= 6; ++k) {
      if (k == 0 && !r.optimized) continue;
      if (k > 0 && !r.procedural) continue;
      Stopwatch w;
      DomainMap map(r.type, {.kind = static_cast<DomainMapKind>(k), .cube_split = r.split});
      double e = domain_map_efficiency(map, integration_n);
      std::string key = domain_map_kind_name(map.kind());
      table[r.name][key] = std::round(e * 1e4) / 1e4;
      timings[r.name][key] = std::round(w.seconds() * 1e3) / 1e3;
      report_progress(progress, "table 2", double(++done) / total);
    }
  }
  return {{"table2", table}, {"seconds", timings}, {"integration_n", integration_n}};
}

namespace {

void write_obj(const std::string& path, const DomainTessellation& tess,
               const std::vector<Vec3>& sphere) {
  std::ostringstream out;
  out.precision(12);
  out << "# globe domains: " << domain_name(tess.type) << " n=" << tess.n
      << " mapped to the sphere\n";
  for (const Vec3& p : sphere) out << "v " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  for (const Face& t : tess.triangles)
    out << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
  write_string_atomically(path, out.str());
}

}  // namespace

MappedDomainResult write_mapped_domain(const std::filesystem::path& output, DomainType domain,
                                       int n, const DomainMapOptions& map_options) {
  const DomainMap map(domain, map_options);
  const DomainTessellation tess = tessellate_domain(domain, n);
  const std::vector<Vec3> sphere = map_tessellation(tess, map);
  write_obj(output.string(), tess, sphere);
  MappedDomainResult r;
  r.domain = domain;
  r.map = domain_map_kind_name(map_options.kind);
  r.n = n;
  r.vertices = tess.n_vertices();
  r.triangles = tess.triangles.size();
  r.efficiency = stretch_efficiency_d2s(tess, sphere);
  r.output = output.string();
  return r;
}

nlohmann::json MappedDomainResult::report() const {
  return {{"domain", domain_name(domain)},
          {"map", map},
          {"n", n},
          {"vertices", vertices},
          {"triangles", triangles},
          {"efficiency", efficiency},
          {"output", output}};
}

nlohmann::json make_domain_maps(const std::filesystem::path& dir,
                                const std::vector<DomainType>& domains,
                                const OptimizeDomainMapOptions& options, const Progress& progress) {
  nlohmann::json report = nlohmann::json::object();
  for (DomainType t : domains) {
    const OptimizeDomainMapResult r = optimize_domain_map(t, options, progress);
    const std::filesystem::path file = dir / (domain_name(t) + ".gdm");
    write_domain_map_file(file, t, options.n, r.sphere_points);
    report[domain_name(t)] = {
        {"file", file.string()},      {"n", options.n},
        {"efficiency", r.efficiency}, {"gnomonic_efficiency", r.start_efficiency},
        {"sweeps", r.total_sweeps},   {"seconds", r.seconds}};
  }
  return report;
}

}  // namespace globe
