#include "pipeline_input.h"

namespace globe::cli {

void add_pipeline_flags(CLI::App* sub, PipelineFlags& flags) {
  sub->add_flag("--largest-component", flags.prepare.largest_component,
                "Keep only the largest connected component instead of rejecting the mesh");
  sub->add_flag("--repair-degenerate", flags.prepare.repair_degenerate,
                "Repair degenerate faces (collapse zero-length edges, flip caps) instead of "
                "rejecting them");
  sub->add_option("--hole-weight", flags.hole_weight,
                  "Stretch-energy factor of the faces that close holes (paper §5 suggests 1e-6, "
                  "which lets holes collapse into slits the remesh bridges)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
}

}  // namespace globe::cli
