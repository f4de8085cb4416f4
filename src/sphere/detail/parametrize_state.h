// Internal: the state of one coarse-to-fine run of parametrize_sphere (paper §3.5), shared by its
// parts — vertex insertion (parametrize_insert.h), the levels' healing and relaxation
// (parametrize_level.h) and the level loop (parametrize.cpp). Everything is in PM numbering;
// vertices [0, refiner.n_vertices()) exist, and their map is an embedding between the parts.
#pragma once

#include <vector>

#include "globe/pm/progressive_mesh.h"
#include "globe/sphere/parametrize.h"
#include "sphere/detail/relax.h"

namespace globe::detail {

/// Random directions per visit of VertexOptimizer::PaperLineSearch (the paper's optimizer; as
/// SphereOptimizeOptions::line_search_directions' default).
constexpr int kPaperLineSearchDirections = 4;
/// The progressive mesh's base is a tetrahedron (build_progressive_mesh ends there).
constexpr Index kBaseVertices = 4;

struct ParamState {
  /// Sets up the arrays of `pm` (positions scaled so that A_M = 4π) and maps the base
  /// tetrahedron onto the regular one. `stretch` is the optimization's metric.
  ParamState(const Mesh& mesh, const ProgressiveMesh& pm, const SphereParamOptions& options,
             const ParamSchedule& schedule, const StretchOptions& stretch, int threads);
  ParamState(const ParamState&) = delete;
  ParamState& operator=(const ParamState&) = delete;

  /// Evaluates SphereParamOptions::sphere_metric at the spherical centroid of every face from
  /// `first_face` on (all faces at each level, the two new ones after each vsplit).
  void update_metric(Index first_face);

  const ProgressiveMesh& pm;
  const SphereParamOptions& options;
  const ParamSchedule& schedule;
  const StretchOptions stretch;
  const int threads;
  const std::string name;  ///< the mesh's name, for error messages

  PmRefiner refiner;
  std::vector<Vec3> positions;          ///< #V scaled mesh positions
  std::vector<Vec3> sphere;             ///< #V sphere points (the map; valid for existing vertices)
  std::vector<double> weight;           ///< per PM face (hole weights)
  std::vector<FaceMetric> face_metric;  ///< per face, with a sphere_metric
  const FaceMetric* metric = nullptr;   ///< face_metric.data() or null (identity)
  VertexRelaxer relaxer;                ///< the calling thread's
  RelaxProblem relax_problem;           ///< the current mesh, for relax_vertices
  SphereParamResult result;             ///< statistics, filled as the run goes
};

}  // namespace globe::detail
