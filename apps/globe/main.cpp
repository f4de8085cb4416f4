// globe: spherical parametrization and geometry images (Praun & Hoppe 2003).
// Every subcommand is registered from its own cmd_*.cpp. Errors become one line on stderr and a
// non-zero exit status; no subcommand leaves a partial output file behind.
#include <cstdio>
#include <exception>

#include "cli_common.h"
#include "globe/core/error.h"

int main(int argc, char** argv) {
  CLI::App app{"globe: spherical parametrization and geometry images (Praun & Hoppe 2003)"};
  app.set_version_flag("--version", std::string("globe ") + GLOBE_VERSION);
  app.require_subcommand(1);
  globe::cli::register_info_command(app);
  globe::cli::register_pm_command(app);
  globe::cli::register_param_command(app);
  globe::cli::register_domains_command(app);
  globe::cli::register_remesh_command(app);
  globe::cli::register_compare_command(app);
  globe::cli::register_lod_command(app);
  globe::cli::register_compress_command(app);
  globe::cli::register_decompress_command(app);
  globe::cli::register_smooth_command(app);
  globe::cli::register_batch_command(app);
  globe::cli::register_morph_command(app);
  globe::cli::register_render_command(app);
  globe::cli::register_view_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const globe::Error& e) {
    std::fprintf(stderr, "globe: error: %s\n", e.what());
    return 1;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "globe: error: out of memory\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "globe: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
