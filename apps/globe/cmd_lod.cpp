// `globe lod`: placeholder until its stage lands.
#include "cli_common.h"
#include "globe/core/error.h"

namespace globe::cli {

void register_lod_command(CLI::App& app) {
  auto* sub = app.add_subcommand("lod", "(not implemented yet)");
  sub->callback([] { throw_invalid_input("'globe lod' is not implemented yet"); });
}

}  // namespace globe::cli
