// `globe domains`: the remeshing domains of §4 — Table 2 (D → S stretch efficiencies of the
// procedural and optimized maps), writing a tessellated domain mapped onto the sphere, and
// regenerating the stored optimized maps (scripts/make-domain-maps).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "cli_common.h"
#include "globe/core/atomic_file.h"
#include "globe/core/error.h"
#include "globe/core/timer.h"
#include "globe/domain/domain_map.h"
#include "globe/gim/domain_grid.h"
#include "globe/render/figures.h"

namespace globe::cli {

namespace {

struct DomainsFlags {
  CommonFlags common;
  std::string domain;  // one domain (for -o / --make-maps); empty = all
  int n = 64;          // tessellation for -o and --make-maps
  std::string map = "optimized";
  int cube_split = 4;
  std::string output;     // OBJ of the tessellated domain on the sphere
  std::string make_maps;  // directory: write optimized maps there
  std::string pictures;   // directory: write domain-<name>.png there
  int m = 128;            // integration tessellation for Table 2
  int sweeps = 3000;
  double tolerance = 1e-9;
};

nlohmann::json table2(const DomainsFlags& f, const Progress& progress) {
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
      double e = domain_map_efficiency(map, f.m);
      std::string key = domain_map_kind_name(map.kind());
      table[r.name][key] = std::round(e * 1e4) / 1e4;
      timings[r.name][key] = std::round(w.seconds() * 1e3) / 1e3;
      report_progress(progress, "table 2", double(++done) / total);
    }
  }
  return {{"table2", table}, {"seconds", timings}, {"integration_n", f.m}};
}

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

void run(const DomainsFlags& f) {
  if (!f.pictures.empty()) {
    for (DomainType t : {DomainType::Tetrahedron, DomainType::Octahedron, DomainType::Cube,
                         DomainType::FlatOctahedron}) {
      std::filesystem::path file =
          std::filesystem::path(f.pictures) / ("domain-" + domain_name(t) + ".png");
      write_picture(file, domain_figure(t, t == DomainType::Cube ? 8 : 12, {.panel_size = 420}));
      if (!f.common.quiet) std::printf("%s\n", file.string().c_str());
    }
    return;
  }
  Progress progress = make_progress_printer(f.common.quiet || f.common.json);
  if (!f.make_maps.empty()) {
    std::vector<DomainType> types;
    if (f.domain.empty())
      types = {DomainType::Tetrahedron, DomainType::Octahedron, DomainType::Cube,
               DomainType::FlatOctahedron};
    else
      types = {parse_domain_type(f.domain)};
    nlohmann::json report = nlohmann::json::object();
    for (DomainType t : types) {
      auto r = optimize_domain_map(t, {.n = f.n, .sweeps = f.sweeps, .tolerance = f.tolerance},
                                   progress);
      std::filesystem::path file = std::filesystem::path(f.make_maps) / (domain_name(t) + ".gdm");
      write_domain_map_file(file, t, f.n, r.sphere_points);
      report[domain_name(t)] = {
          {"file", file.string()},      {"n", f.n},
          {"efficiency", r.efficiency}, {"gnomonic_efficiency", r.start_efficiency},
          {"sweeps", r.total_sweeps},   {"seconds", r.seconds}};
      if (!f.common.json && !f.common.quiet)
        std::fprintf(stderr,
                     "\n%s: n=%d efficiency %.4f (gnomonic %.4f), %d sweeps, %.1f s -> %s\n",
                     domain_name(t).c_str(), f.n, r.efficiency, r.start_efficiency, r.total_sweeps,
                     r.seconds, file.string().c_str());
    }
    if (f.common.json) print_json(report);
    return;
  }
  if (!f.output.empty()) {
    if (f.domain.empty()) throw_invalid_input("-o needs --domain (tetra, octa, cube, flat-octa)");
    DomainType t = parse_domain_type(f.domain);
    DomainMap map(t, {.kind = parse_domain_map_kind(f.map), .cube_split = f.cube_split});
    DomainTessellation tess = tessellate_domain(t, f.n);
    std::vector<Vec3> sphere = map_tessellation(tess, map);
    write_obj(f.output, tess, sphere);
    double e = stretch_efficiency_d2s(tess, sphere);
    if (f.common.json) {
      print_json({{"domain", domain_name(t)},
                  {"map", f.map},
                  {"n", f.n},
                  {"vertices", tess.n_vertices()},
                  {"triangles", tess.triangles.size()},
                  {"efficiency", e},
                  {"output", f.output}});
    } else if (!f.common.quiet) {
      std::printf(
          "%s n=%d, %s map: %d vertices, %zu triangles, D->S stretch efficiency %.4f -> %s\n",
          domain_name(t).c_str(), f.n, f.map.c_str(), tess.n_vertices(), tess.triangles.size(), e,
          f.output.c_str());
    }
    return;
  }
  nlohmann::json report = table2(f, progress);
  if (f.common.json) {
    print_json(report);
    return;
  }
  std::fprintf(stderr, "\n");
  const char* cols[] = {"optimized",     "gnomonic", "2-slerp",    "arvo-turk",
                        "buss-fillmore", "area",     "subdivision"};
  std::printf("Table 2: L2 stretch efficiency of D -> S (integrated on the n=%d tessellation)\n",
              f.m);
  std::printf("%-10s", "");
  for (const char* c : cols) std::printf(" %13s", c);
  std::printf("\n");
  for (const char* row : {"tetra", "octa", "cube2", "cube4", "cube8", "flat-octa"}) {
    std::printf("%-10s", row);
    for (const char* c : cols) {
      const auto& r = report["table2"][row];
      if (r.contains(c))
        std::printf(" %13.3f", r[c].get<double>());
      else
        std::printf(" %13s", "-");
    }
    std::printf("\n");
  }
}

}  // namespace

void register_domains_command(CLI::App& app) {
  auto flags = std::make_shared<DomainsFlags>();
  auto* sub = app.add_subcommand(
      "domains",
      "Remeshing domains (paper §4): Table 2, tessellated domains on the sphere, "
      "optimized D->S maps");
  add_common_flags(sub, flags->common);
  sub->add_option("--domain", flags->domain,
                  "tetra, octa, cube or flat-octa (for -o, --make-maps)");
  sub->add_option("-n", flags->n, "domain tessellation (n + 1 samples per domain edge)")
      ->check(CLI::Range(1, 1024));
  sub->add_option(
      "--map", flags->map,
      "D->S map: optimized, gnomonic, 2-slerp, arvo-turk, buss-fillmore, area, subdivision");
  sub->add_option("--cube-split", flags->cube_split,
                  "cube, procedural maps: 2, 4 or 8 triangles per face");
  sub->add_option("-o,--output", flags->output,
                  "write the tessellated domain mapped to the sphere (OBJ)");
  sub->add_option(
      "--make-maps", flags->make_maps,
      "optimize the D->S maps at -n and write DIR/<domain>.gdm (scripts/make-domain-maps)");
  sub->add_option(
      "--pictures", flags->pictures,
      "write DIR/domain-<name>.png: unfolded grid, gnomonic and optimized samples on the sphere");
  sub->add_option("--integration-n", flags->m, "Table 2: tessellation used to integrate stretch")
      ->check(CLI::Range(8, 1024));
  sub->add_option("--sweeps", flags->sweeps, "--make-maps: maximum sweeps per level");
  sub->add_option("--tolerance", flags->tolerance,
                  "--make-maps: relative energy decrease to stop a level");
  sub->callback([flags] { run(*flags); });
}

}  // namespace globe::cli
