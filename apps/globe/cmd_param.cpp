// `globe param`: placeholder until its stage lands.
#include "cli_common.h"
#include "globe/core/error.h"

namespace globe::cli {

void register_param_command(CLI::App& app) {
  auto* sub = app.add_subcommand("param", "(not implemented yet)");
  sub->callback([] { throw_invalid_input("'globe param' is not implemented yet"); });
}

}  // namespace globe::cli
