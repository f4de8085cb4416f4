// The remesh job (`globe remesh`, Python `remesh`): input preparation (mesh/prepare.h), the
// spherical parametrization (sphere/parametrize.h) or a given one (sphere/param_file.h), the
// geometry image and its remesh with the Table 3 metrics (remesh/remesh.h, paper §4–5) and the
// geometry-image folder (gim/folder.h). It runs its own concurrency: the domain grid and maps and
// the input's closest-point tree are built on a second thread while the parametrization's serial
// progressive-mesh build runs, and the folder is written while the metrics are measured.
// Its report() is the CLI's --json and the folder's report.json, key for key.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "globe/core/progress.h"
#include "globe/mesh/prepare.h"
#include "globe/remesh/remesh.h"
#include "globe/sphere/param_job.h"

namespace globe {

struct RemeshJobOptions {
  /// The geometry image: domain, n (0 = the paper's size for the domain), map, split, metrics,
  /// orientation; remesh.modulate_metric parametrizes with the D → M metric (ignored, with a
  /// note, when param_file is given).
  RemeshOptions remesh = {};
  PrepareInputOptions prepare = {};  ///< validation, repairs, hole filling
  /// When parametrizing here: effort, reproducible, seed, hole weight (the domain's metric is
  /// added by remesh_param_options when remesh.modulate_metric).
  SphereParamOptions param = ParamJobOptions::pipeline_param_options();
  /// Non-empty: the parametrization to use (a PREFIX.ply of `globe param`; ".ply" is appended if
  /// missing), checked against the input (match_param_file); nothing is parametrized.
  std::string param_file = {};
  /// Non-empty (and param_file empty): also write the parametrization made here to this
  /// PREFIX.ply (write_closed_param_file).
  std::string save_param = {};
  /// Non-empty: write the geometry-image folder there (write_remesh_files) and its report.json.
  std::string output_dir = {};
  /// The folder's second remesh file beside remesh.ply: remesh.obj (default), .off, .stl, .glb;
  /// Ply writes remesh.ply alone (`globe remesh --format`).
  MeshFormat mesh_format = MeshFormat::Obj;
  /// Non-empty (and param_file empty): a pin file; the parametrization made here puts each
  /// listed vertex exactly on its sphere point (pin_sphere_map, sphere/param_job.h), with `pin`.
  std::string pin_file = {};
  ConstrainOptions pin = {};
};

struct RemeshJobResult {
  std::string input;                ///< the input's name (file path as given)
  RemeshOptions options;            ///< as run: n resolved, modulate_metric as effective
  Mesh mesh;                        ///< the mesh that was remeshed (closed; hole faces flagged)
  std::vector<Vec3> sphere_points;  ///< its parametrization (#V unit vectors, `mesh`'s numbering)
  nlohmann::json holes;             ///< PreparedInput::hole_report()
  RemeshResult result;              ///< geometry image, remesh, metrics
  /// S → M efficiency from the parametrization made here (used in the report when the remesh
  /// did not measure it); 0 with param_file.
  double stretch_efficiency_sm_param = 0.0;
  /// With pin_file: the constraint's statistics and the unconstrained map's S → M efficiency.
  ConstrainResult pinned = {};
  double stretch_efficiency_free = 0.0;
  Index remesh_boundary_loops = 0;  ///< boundary loops of the remesh (0 for a closed input)
  std::string output_dir;           ///< where the folder was written (empty: not written)
  std::vector<std::string> notes;   ///< preparation notes, then the job's
  double seconds_read = 0.0;        ///< reading, preparation and reading param_file
  double seconds_param = 0.0;       ///< the parametrization made here
  double seconds_write = 0.0;       ///< the folder's files (beside the metrics)
  double seconds_total = 0.0;

  /// The report: input, counts, domain, n, map, grid, samples, hole fields, stretch
  /// efficiencies, orientation, split, accuracy (when measured), seconds, outputs, notes.
  nlohmann::json report() const;
};

/// Remeshes `raw` (named `input_name` in messages and the report). Throws globe::Error like its
/// stages: InvalidInput for a mesh that cannot be parametrized, a bad n or a param_file that does
/// not belong to the input; IoError for unreadable or unwritable files.
RemeshJobResult remesh_job(const Mesh& raw, std::string_view input_name,
                           const RemeshJobOptions& options = {}, const Progress& progress = {});

/// read_mesh(input) and the job above (seconds_read includes the reading).
RemeshJobResult remesh_job(const std::filesystem::path& input, const RemeshJobOptions& options = {},
                           const Progress& progress = {});

}  // namespace globe
