// The input flags shared by `globe param` and `globe remesh`, bound to PrepareInputOptions
// (mesh/prepare.h) and to the hole faces' stretch weight.
#pragma once

#include <CLI/CLI.hpp>

#include "globe/mesh/prepare.h"

namespace globe::cli {

struct PipelineFlags {
  PrepareInputOptions prepare;              ///< --largest-component, --repair-degenerate
  double hole_weight = kDefaultHoleWeight;  ///< energy factor of hole faces (mesh/holes.h)
};

/// Adds --largest-component, --repair-degenerate and --hole-weight.
void add_pipeline_flags(CLI::App* sub, PipelineFlags& flags);

}  // namespace globe::cli
