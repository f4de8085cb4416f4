// `globe remesh`: placeholder until its stage lands.
#include "cli_common.h"
#include "globe/core/error.h"

namespace globe::cli {

void register_remesh_command(CLI::App& app) {
  auto* sub = app.add_subcommand("remesh", "(not implemented yet)");
  sub->callback([] { throw_invalid_input("'globe remesh' is not implemented yet"); });
}

}  // namespace globe::cli
