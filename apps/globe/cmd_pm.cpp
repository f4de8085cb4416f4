// `globe pm`: placeholder until its stage lands.
#include "cli_common.h"
#include "globe/core/error.h"

namespace globe::cli {

void register_pm_command(CLI::App& app) {
  auto* sub = app.add_subcommand("pm", "(not implemented yet)");
  sub->callback([] { throw_invalid_input("'globe pm' is not implemented yet"); });
}

}  // namespace globe::cli
