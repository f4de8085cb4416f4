// `globe decompress F.gimz -o remesh.ply [--format F] [--bytes N] [--level L] [--reference MESH]`:
// decodes a .gimz file, a prefix of it or a coarser level, into its watertight remesh (compress.h).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <memory>

#include "cli_common.h"
#include "globe/compress/compress.h"
#include "globe/core/error.h"
#include "globe/mesh/io.h"

namespace globe::cli {

namespace {

struct DecompressArgs {
  std::string input, output, reference, format;
  std::int64_t bytes = 0;
  int level = 0;
  std::int64_t samples = 500'000;
  CommonFlags common;
};

std::vector<std::uint8_t> read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw_io_error(path + ": cannot open the file for reading");
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), {});
}

void run_decompress(const DecompressArgs& a) {
  // A wrong format or a name that contradicts it fails before any work.
  const MeshFormat format = output_mesh_format(a.output, mesh_format_flag(a.format));
  const std::vector<std::uint8_t> file = read_file(a.input);
  Mesh reference;
  if (!a.reference.empty()) reference = read_mesh(a.reference);
  DecompressJobResult r;
  try {
    r = decompress_job(file, {.max_bytes = a.bytes, .level = a.level},
                       a.reference.empty() ? nullptr : &reference, {.samples = a.samples},
                       make_progress_printer(a.common.quiet));
  } catch (const Error& e) {
    throw Error(e.kind(), a.input + ": " + e.what());
  }
  write_mesh(r.decoded.remesh, a.output, {.format = format});
  const std::int64_t used = r.decoded.bytes_used;
  nlohmann::json j;
  auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  j["input"] = a.input;
  j["output"] = a.output;
  j["format"] = mesh_format_name(format);
  j["coder"] = gimz_coder_name(r.decoded.header.coder);
  j["domain"] = domain_name(r.decoded.header.domain);
  j["n"] = r.decoded.grid.n;
  j["level"] = a.level;
  j["file_bytes"] = file.size();
  j["bytes"] = used;
  j["top_rate"] = !r.decoded.truncated;
  j["remesh_vertices"] = r.decoded.remesh.n_vertices();
  j["remesh_faces"] = r.decoded.remesh.n_faces();
  j["bits_per_input_vertex"] =
      r.measured ? nlohmann::json(8.0 * used / reference.n_vertices()) : nlohmann::json();
  j["psnr_db"] = r.measured ? number(r.accuracy.psnr_db) : nlohmann::json();
  j["rms_symmetric"] = r.measured ? nlohmann::json(r.accuracy.rms_symmetric) : nlohmann::json();
  j["hausdorff"] = r.measured ? nlohmann::json(r.accuracy.hausdorff) : nlohmann::json();
  j["seconds_decode"] = r.decoded.seconds;
  j["seconds"] = r.seconds;
  if (a.common.json) {
    print_json(j);
  } else {
    std::printf("%s: %lld of %zu bytes decoded, n = %d, %d vertices", a.output.c_str(),
                static_cast<long long>(used), file.size(), r.decoded.grid.n,
                r.decoded.remesh.n_vertices());
    if (r.measured) std::printf(", PSNR %.2f dB", r.accuracy.psnr_db);
    std::printf(" (%.3f s)\n", r.decoded.seconds);
  }
}

}  // namespace

void register_decompress_command(CLI::App& app) {
  auto a = std::make_shared<DecompressArgs>();
  auto* sub = app.add_subcommand("decompress", "Decode a .gimz file into its watertight remesh");
  sub->add_option("input", a->input, "The .gimz file")->required();
  sub->add_option("-o,--output", a->output, "Remesh to write (.ply, .obj, .off, .stl, .glb)")
      ->required();
  add_mesh_format_flag(sub, a->format, "Format of the remesh (default: from the -o extension)");
  sub->add_option("--bytes", a->bytes, "Decode only the first N bytes of the file (0 = all)")
      ->check(CLI::Range(std::int64_t{0}, std::int64_t{1} << 40));
  sub->add_option("--level", a->level, "Decode the coarser image of level L (n / 2^L)")
      ->check(CLI::Range(0, 12));
  sub->add_option("--reference", a->reference, "Original mesh: report psnr_db against it");
  sub->add_option("--samples", a->samples, "Samples per side of the accuracy measurement")
      ->check(CLI::Range(std::int64_t{1}, std::int64_t{1} << 34));
  add_common_flags(sub, a->common);
  sub->callback([a] { run_decompress(*a); });
}

}  // namespace globe::cli
