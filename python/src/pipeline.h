// The jobs behind globe.parametrize and globe.remesh: the same sequence of library calls as
// `globe param` / `globe remesh` (prepare_input: validation, optional repairs, hole filling;
// then the parametrization and the remesh), so that Python and the CLI produce the same numbers
// and files from the same input.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "globe/mesh/prepare.h"
#include "globe/remesh/remesh.h"
#include "globe/sphere/parametrize.h"

namespace globe::python {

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
RemeshJob remesh_job(const Mesh& raw, const PrepareInputOptions& prepare,
                     const SphereParamOptions& param, const RemeshOptions& options,
                     const std::vector<Vec3>* sphere_points, const Progress& progress);

}  // namespace globe::python
