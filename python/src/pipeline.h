// The jobs behind globe.parametrize and globe.remesh: the same sequence of library calls as
// `globe param` / `globe remesh` (validation and optional repairs, hole filling, parametrization,
// remesh), so that Python and the CLI produce the same numbers and files from the same input.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "globe/mesh/holes.h"
#include "globe/mesh/validate.h"
#include "globe/remesh/remesh.h"
#include "globe/sphere/parametrize.h"

namespace globe::python {

struct InputOptions {
  bool largest_component = false;
  bool repair_degenerate = false;
  double hole_weight = kDefaultHoleWeight;
};

/// A validated input with its holes closed (what is parametrized).
struct PreparedInput {
  PreparedMesh prepared;  ///< the validated (open) mesh
  Mesh mesh;              ///< prepared.mesh with holes closed
  Index boundary_loops = 0;
  std::vector<Index> loop_lengths;
  Index hole_faces = 0;
  Index added_vertices = 0;
  std::vector<std::string> notes;
};

PreparedInput prepare_input(const Mesh& raw, const InputOptions& options);

struct ParamJob {
  PreparedInput input;
  SphereParamResult result;
};

ParamJob parametrize_job(const Mesh& raw, const InputOptions& input, const SphereParamOptions& o,
                         const Progress& progress);

struct RemeshJob {
  std::optional<PreparedInput> input;  ///< when the job parametrized
  Mesh mesh;                           ///< the closed mesh that was remeshed
  RemeshResult result;
  double seconds_param = 0.0;
  double stretch_efficiency_sm_param = 0.0;
  std::vector<std::string> notes;
};

/// Parametrizes (unless `sphere_points` is given: then `raw` must be closed genus 0 and is
/// remeshed as is) and remeshes.
RemeshJob remesh_job(const Mesh& raw, const InputOptions& input, const SphereParamOptions& param,
                     const RemeshOptions& options, const std::vector<Vec3>* sphere_points,
                     const Progress& progress);

}  // namespace globe::python
