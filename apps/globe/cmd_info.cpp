// `globe info`: placeholder until its stage lands.
#include "cli_common.h"
#include "globe/core/error.h"

namespace globe::cli {

void register_info_command(CLI::App& app) {
  auto* sub = app.add_subcommand("info", "(not implemented yet)");
  sub->callback([] { throw_invalid_input("'globe info' is not implemented yet"); });
}

}  // namespace globe::cli
