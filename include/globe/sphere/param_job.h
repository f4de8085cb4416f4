// The parametrization job (`globe param`, Python `parametrize`): input preparation (mesh/prepare.h,
// paper §5's hole filling), the coarse-to-fine spherical parametrization (§3.4–3.5,
// sphere/parametrize.h) and, when an output prefix is given, the parametrization files
// (sphere/param_file.h). Its report() is the CLI's --json, key for key.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "globe/core/progress.h"
#include "globe/mesh/prepare.h"
#include "globe/sphere/parametrize.h"

namespace globe {

struct ParamJobOptions {
  PrepareInputOptions prepare = {};  ///< validation, repairs, hole filling
  /// The parametrization (effort, seed, threads, method, stretch integration, hole weight in
  /// param.stretch.hole_face_weight — kDefaultHoleWeight for the pipeline, as the CLI's default).
  SphereParamOptions param = pipeline_param_options();
  /// Non-empty: write PREFIX.sphere.obj and PREFIX.ply (write_parametrization_files).
  std::string output_prefix = {};

  /// SphereParamOptions{} with the hole faces weighted by kDefaultHoleWeight.
  static SphereParamOptions pipeline_param_options();
};

struct ParamJobResult {
  std::string input;                 ///< the input's name (file path as given)
  ParamJobOptions options;           ///< as run
  Index vertices = 0;                ///< of the parametrized (closed) mesh
  Index faces = 0;                   ///< of the parametrized (closed) mesh
  nlohmann::json holes;              ///< PreparedInput::hole_report()
  std::vector<std::string> notes;    ///< preparation notes
  SphereParamResult result;          ///< sphere points (#V of the closed mesh) and statistics
  std::vector<std::string> outputs;  ///< files written
  double seconds_total = 0.0;        ///< the job, reading included when it read the file

  /// The report: file, vertices, faces, the options (effort, reproducible, method,
  /// integration, seed), every statistic of `result` (levels included), outputs, the hole
  /// fields and notes.
  nlohmann::json report() const;
};

/// Parametrizes `in` = prepare_input(raw, options.prepare) (`raw` named `input_name`), writing
/// the files of options.output_prefix. Throws what parametrize_sphere and the writers throw.
ParamJobResult param_job(const Mesh& raw, const PreparedInput& in, std::string_view input_name,
                         const ParamJobOptions& options = {}, const Progress& progress = {});

/// read_mesh(path), prepare_input and the job above.
ParamJobResult param_job(const std::filesystem::path& input, const ParamJobOptions& options = {},
                         const Progress& progress = {});

}  // namespace globe
