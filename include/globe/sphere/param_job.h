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
#include "globe/sphere/constrain.h"
#include "globe/sphere/parametrize.h"

namespace globe {

struct ParamJobOptions {
  PrepareInputOptions prepare = {};  ///< validation, repairs, hole filling
  /// The parametrization (effort, seed, threads, method, stretch integration, hole weight in
  /// param.stretch.hole_face_weight — kDefaultHoleWeight for the pipeline, as the CLI's default).
  SphereParamOptions param = pipeline_param_options();
  /// Non-empty: write PREFIX.sphere.obj and PREFIX.ply (write_parametrization_files).
  std::string output_prefix = {};
  /// Non-empty: a pin file (sphere/constrain.h, docs/morph.md "Pin files"): each listed vertex
  /// of the input (its numbering) lands exactly on the given sphere point; the map is then
  /// constrained by constrain_sphere_map with `pin` (pin_sphere_map). canonical orientation is
  /// not applied to a pinned map (the pins fix it).
  std::string pin_file = {};
  ConstrainOptions pin = {};

  /// SphereParamOptions{} with the hole faces weighted by kDefaultHoleWeight.
  static SphereParamOptions pipeline_param_options();
};

struct ParamJobResult {
  std::string input;               ///< the input's name (file path as given)
  ParamJobOptions options;         ///< as run
  Index vertices = 0;              ///< of the parametrized (closed) mesh
  Index faces = 0;                 ///< of the parametrized (closed) mesh
  nlohmann::json holes;            ///< PreparedInput::hole_report()
  std::vector<std::string> notes;  ///< preparation notes
  SphereParamResult result;        ///< sphere points (#V of the closed mesh) and statistics
  /// With pin_file: the pinned vertices (closed mesh numbering), their targets, the
  /// constraint's statistics and the unconstrained map's efficiency (result's statistics are
  /// the pinned map's).
  std::vector<Index> pinned_vertices;
  std::vector<Vec3> pin_targets;
  ConstrainResult pinned = {};
  double stretch_efficiency_free = 0.0;
  std::vector<std::string> outputs;  ///< files written
  double seconds_total = 0.0;        ///< the job, reading included when it read the file

  /// The report: file, vertices, faces, the options (effort, reproducible, method,
  /// integration, seed), every statistic of `result` (levels included), outputs, the hole
  /// fields and notes.
  nlohmann::json report() const;
};

/// Replaces `result`'s map of `in.mesh` by one with the pins of `pin_file` (vertex indices in
/// the raw input's numbering) exactly on their targets (constrain_sphere_map), and its
/// statistics by the pinned map's. Returns the constraint's statistics and fills the pinned
/// vertices and targets. Throws globe::Error "FILE:LINE: reason" for a bad pin (index out of
/// range, two pins on one vertex, a face pin: give a vertex) and what constrain_sphere_map throws.
ConstrainResult pin_sphere_map(const PreparedInput& in, const std::string& pin_file,
                               const ConstrainOptions& options, SphereParamResult& result,
                               std::vector<Index>& vertices, std::vector<Vec3>& targets,
                               const Progress& progress = {});

/// Parametrizes `in` = prepare_input(raw, options.prepare) (`raw` named `input_name`), writing
/// the files of options.output_prefix. Throws what parametrize_sphere and the writers throw.
ParamJobResult param_job(const Mesh& raw, const PreparedInput& in, std::string_view input_name,
                         const ParamJobOptions& options = {}, const Progress& progress = {});

/// read_mesh(path), prepare_input and the job above.
ParamJobResult param_job(const std::filesystem::path& input, const ParamJobOptions& options = {},
                         const Progress& progress = {});

}  // namespace globe
