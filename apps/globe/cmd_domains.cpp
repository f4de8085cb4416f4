// `globe domains`: placeholder until its stage lands.
#include "cli_common.h"
#include "globe/core/error.h"

namespace globe::cli {

void register_domains_command(CLI::App& app) {
  auto* sub = app.add_subcommand("domains", "(not implemented yet)");
  sub->callback([] { throw_invalid_input("'globe domains' is not implemented yet"); });
}

}  // namespace globe::cli
