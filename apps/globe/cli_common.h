// Shared plumbing of the globe CLI: flags common to every subcommand, the stderr progress line
// (stage, percent, elapsed, ETA), JSON printing. Each subcommand lives in its own cmd_*.cpp and
// registers itself through a register_*_command function called from main.cpp.
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>

#include "globe/core/progress.h"
#include "globe/mesh/io.h"

namespace globe::cli {

struct CommonFlags {
  bool json = false;   ///< print a machine-readable report on stdout instead of the summary
  bool quiet = false;  ///< no progress on stderr
};

/// Adds --json and --quiet to a subcommand.
void add_common_flags(CLI::App* sub, CommonFlags& flags);

/// Adds --format NAME (ply, obj, off, stl, glb) to a subcommand that writes meshes.
void add_mesh_format_flag(CLI::App* sub, std::string& format, const std::string& help);

/// The MeshFormat of a --format value ("" = not given: Auto). Throws a one-line
/// globe::Error(InvalidInput) naming the flag and the accepted names.
MeshFormat mesh_format_flag(const std::string& value);

/// The format of a geometry-image folder's second remesh file from a --format value: "" = obj,
/// today's default (remesh.ply is always written). Throws like mesh_format_flag.
MeshFormat folder_format(const std::string& value);

/// The --format help of the commands that write geometry-image folders.
inline constexpr const char* kFolderFormatHelp =
    "Format of the remesh file beside remesh.ply (which is always written): obj (default), off, "
    "stl, glb, or ply for remesh.ply alone";

/// A Progress callback that draws one updating line on stderr (at most ~10 updates a second), with
/// stage, percent, elapsed seconds and ETA; silent when quiet.
Progress make_progress_printer(bool quiet);

/// Prints `report` to stdout, pretty with 2-space indent.
void print_json(const nlohmann::json& report);

}  // namespace globe::cli

// Registration functions, one per cmd_*.cpp.
namespace globe::cli {
void register_info_command(CLI::App& app);
void register_pm_command(CLI::App& app);
void register_param_command(CLI::App& app);
void register_domains_command(CLI::App& app);
void register_remesh_command(CLI::App& app);
void register_compare_command(CLI::App& app);
void register_lod_command(CLI::App& app);
void register_compress_command(CLI::App& app);
void register_decompress_command(CLI::App& app);
void register_smooth_command(CLI::App& app);
void register_batch_command(CLI::App& app);
void register_morph_command(CLI::App& app);
void register_render_command(CLI::App& app);
void register_view_command(CLI::App& app);
}  // namespace globe::cli
