// The comparison job (`globe compare`, Python `compare`): read two mesh files and measure the
// geometric accuracy of B against A as in the paper's Table 3 (metrics/compare.h). Its report()
// is the CLI's --json, key for key.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "globe/core/progress.h"
#include "globe/metrics/compare.h"

namespace globe {

struct CompareJobResult {
  std::string a, b;        ///< the paths (or names) as given
  CompareOptions options;  ///< as run
  CompareResult result;

  /// The report: a, b, rms (both sides, symmetric), Hausdorff (both sides), means, psnr_db (null
  /// when infinite), bbox_diagonal, samples, seed, seconds.
  nlohmann::json report() const;
};

/// Reads `a` and `b` and compares them. Throws what read_mesh and compare_meshes throw.
CompareJobResult compare_job(const std::filesystem::path& a, const std::filesystem::path& b,
                             const CompareOptions& options = {}, const Progress& progress = {});

}  // namespace globe
