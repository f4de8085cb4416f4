// `globe compare`: placeholder until its stage lands.
#include "cli_common.h"
#include "globe/core/error.h"

namespace globe::cli {

void register_compare_command(CLI::App& app) {
  auto* sub = app.add_subcommand("compare", "(not implemented yet)");
  sub->callback([] { throw_invalid_input("'globe compare' is not implemented yet"); });
}

}  // namespace globe::cli
