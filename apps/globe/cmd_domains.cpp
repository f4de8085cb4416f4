// `globe domains`: the remeshing domains of §4 (gim/domain_jobs.h) — Table 2 (D → S stretch
// efficiencies of the procedural and optimized maps), writing a tessellated domain mapped onto
// the sphere, regenerating the stored optimized maps (scripts/make-domain-maps), pictures.
#include <cstdio>

#include "cli_common.h"
#include "globe/core/error.h"
#include "globe/gim/domain_jobs.h"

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

void run(const DomainsFlags& f) {
  if (!f.pictures.empty()) {
    for (DomainType t : {DomainType::Tetrahedron, DomainType::Octahedron, DomainType::Cube,
                         DomainType::FlatOctahedron}) {
      std::filesystem::path file =
          std::filesystem::path(f.pictures) / ("domain-" + domain_name(t) + ".png");
      write_domain_picture(file, t, t == DomainType::Cube ? 8 : 12);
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
    const nlohmann::json report = make_domain_maps(
        f.make_maps, types, {.n = f.n, .sweeps = f.sweeps, .tolerance = f.tolerance}, progress);
    if (!f.common.json && !f.common.quiet)
      for (DomainType t : types) {
        const nlohmann::json& r = report[domain_name(t)];
        std::fprintf(stderr,
                     "\n%s: n=%d efficiency %.4f (gnomonic %.4f), %d sweeps, %.1f s -> %s\n",
                     domain_name(t).c_str(), f.n, r["efficiency"].get<double>(),
                     r["gnomonic_efficiency"].get<double>(), r["sweeps"].get<int>(),
                     r["seconds"].get<double>(), r["file"].get<std::string>().c_str());
      }
    if (f.common.json) print_json(report);
    return;
  }
  if (!f.output.empty()) {
    if (f.domain.empty()) throw_invalid_input("-o needs --domain (tetra, octa, cube, flat-octa)");
    const MappedDomainResult r =
        write_mapped_domain(f.output, parse_domain_type(f.domain), f.n,
                            {.kind = parse_domain_map_kind(f.map), .cube_split = f.cube_split});
    if (f.common.json) {
      print_json(r.report());
    } else if (!f.common.quiet) {
      std::printf(
          "%s n=%d, %s map: %d vertices, %zu triangles, D->S stretch efficiency %.4f -> %s\n",
          domain_name(r.domain).c_str(), f.n, f.map.c_str(), r.vertices, r.triangles, r.efficiency,
          f.output.c_str());
    }
    return;
  }
  const nlohmann::json report = domain_table2(f.m, progress);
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
