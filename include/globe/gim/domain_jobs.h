// The domain jobs (`globe domains`, paper §4): Table 2 (D → S stretch efficiencies of the
// procedural and optimized maps), a tessellated domain mapped onto the sphere written as OBJ,
// and the stored optimized maps regenerated (scripts/make-domain-maps); the pictures of
// docs/images/domain-*.png are render/figures.h's domain_figure. Each report is the CLI's --json.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "globe/core/progress.h"
#include "globe/domain/domain_map.h"

namespace globe {

/// Table 2: for tetra, octa, cube (2, 4, 8 triangles per face), flat-octa the D → S efficiency of
/// every map that exists there, integrated on the `integration_n` tessellation (rounded to 1e-4).
/// Returns {"table2": {row: {map: efficiency}}, "seconds": {row: {map: s}}, "integration_n"}.
nlohmann::json domain_table2(int integration_n = 128, const Progress& progress = {});

struct MappedDomainResult {
  DomainType domain = DomainType::Octahedron;
  std::string map;  ///< the map's name
  int n = 0;
  Index vertices = 0;  ///< of the n-tessellation
  std::size_t triangles = 0;
  double efficiency = 0.0;        ///< stretch_efficiency_d2s of the mapped tessellation
  std::string output;             ///< the OBJ written
  nlohmann::json report() const;  ///< domain, map, n, vertices, triangles, efficiency, output
};

/// Tessellates `domain` at n, maps it to the sphere with `map` and writes the OBJ `output`
/// (atomically). Throws globe::Error(InvalidInput) for a bad n, IoError for a missing map file.
MappedDomainResult write_mapped_domain(const std::filesystem::path& output, DomainType domain,
                                       int n, const DomainMapOptions& map = {});

/// Optimizes the D → S map of each of `domains` (optimize_domain_map) and writes
/// dir/<domain>.gdm. Returns {domain: {file, n, efficiency, gnomonic_efficiency, sweeps,
/// seconds}}.
nlohmann::json make_domain_maps(const std::filesystem::path& dir,
                                const std::vector<DomainType>& domains,
                                const OptimizeDomainMapOptions& options = {},
                                const Progress& progress = {});

}  // namespace globe
