// `globe compress (MESH | DIR) --coder image|spherical (--bytes N | --psnr DB) -o F.gimz`:
// wavelet compression of a geometry image (paper §6; compress/compress.h). A folder is an
// existing `globe remesh` output; a mesh is remeshed first on the coder's domain (flat-octa for
// image, octa for spherical) at n = 128 unless -n is given.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "cli_common.h"
#include "globe/compress/compress.h"
#include "globe/core/atomic_file.h"
#include "globe/core/error.h"
#include "globe/gim/folder.h"
#include "globe/mesh/io.h"
#include "globe/mesh/prepare.h"
#include "globe/remesh/remesh.h"
#include "globe/sphere/parametrize.h"

namespace globe::cli {

namespace {

struct CompressArgs {
  std::string input, output, coder = "image", reference;
  std::int64_t bytes = -1;
  double psnr = 0.0;
  int n = 128;
  int quantization_bits = CompressOptions{}.quantization_bits;
  int frame_planes = CompressOptions{}.frame_planes;
  std::int64_t samples = CompressJobOptions{}.compare.samples;
  CommonFlags common;
};

void run_compress(const CompressArgs& a) {
  if ((a.bytes >= 0) == (a.psnr > 0))
    throw_invalid_input(
        "compress: give exactly one of --bytes N (file size) or --psnr DB (target "
        "accuracy against the original mesh)");
  const GimzCoder coder = parse_gimz_coder(a.coder);
  const DomainType domain = gimz_coder_domain(coder);
  const Progress progress = make_progress_printer(a.common.quiet);

  DomainGrid grid;
  std::vector<Vec3> positions;
  std::vector<std::uint8_t> valid;
  Mesh reference;
  bool have_reference = false;
  std::int64_t input_vertices = 0;
  if (std::filesystem::is_directory(a.input)) {
    GeometryImageFolder f = read_geometry_image_folder(a.input);
    if (f.domain != domain)
      throw_invalid_input(a.input + ": a " + domain_name(f.domain) + " geometry image; the " +
                          a.coder + " coder needs " + domain_name(domain) +
                          " (globe remesh --domain " + domain_name(domain) + ")");
    grid = std::move(f.grid);
    positions = std::move(f.positions);
    valid = std::move(f.valid);
    std::string ref = a.reference;
    if (ref.empty() && f.report.contains("input") && f.report["input"].is_string() &&
        std::filesystem::exists(f.report["input"].get<std::string>()))
      ref = f.report["input"].get<std::string>();
    if (!ref.empty()) {
      reference = read_mesh(ref);
      have_reference = true;
    }
    if (f.report.contains("input_vertices") && f.report["input_vertices"].is_number_integer())
      input_vertices = f.report["input_vertices"].get<std::int64_t>();
  } else {
    // Remesh first: validation and hole filling as `globe remesh` does, then parametrize and
    // sample the coder's domain.
    check_compress_options({.coder = coder}, a.n);
    const Mesh raw = read_mesh(a.input);
    const PreparedInput pin = prepare_input(raw);
    RemeshOptions o;
    o.domain = domain;
    o.n = a.n;
    o.metrics = false;
    o.stretch_sm = false;
    const SphereParamResult param =
        parametrize_sphere(pin.mesh, remesh_param_options(o, {}), progress);
    RemeshResult r = remesh_geometry_image(pin.mesh, param.sphere_points, o, progress);
    grid = std::move(r.grid);
    positions = std::move(r.samples.positions);
    valid = std::move(r.samples.valid);
    reference = a.reference.empty() ? pin.prepared.mesh : read_mesh(a.reference);
    have_reference = true;
  }
  if (have_reference && input_vertices == 0) input_vertices = reference.n_vertices();

  CompressJobOptions o;
  o.compress.coder = coder;
  o.compress.max_bytes = a.bytes > 0 ? a.bytes : 0;
  o.compress.quantization_bits = a.quantization_bits;
  o.compress.frame_planes = a.frame_planes;
  o.target_psnr_db = a.psnr;
  o.compare.samples = a.samples;
  const CompressJobResult r = compress_job({grid.type, grid.n, positions, valid}, o,
                                           have_reference ? &reference : nullptr, progress);
  const std::vector<std::uint8_t>& bytes = r.compressed.bytes;
  write_string_atomically(a.output, std::string(bytes.begin(), bytes.end()));

  nlohmann::json j;
  auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  j["input"] = a.input;
  j["output"] = a.output;
  j["coder"] = a.coder;
  j["domain"] = domain_name(domain);
  j["n"] = grid.n;
  j["levels"] = r.compressed.header.levels;
  j["bytes"] = bytes.size();
  j["header_bytes"] = r.compressed.header_bytes;
  j["stream_bytes"] = r.compressed.stream_bytes;
  j["top_rate"] = !r.compressed.truncated;
  j["input_vertices"] = input_vertices;
  j["bits_per_input_vertex"] =
      input_vertices > 0 ? nlohmann::json(8.0 * bytes.size() / input_vertices) : nlohmann::json();
  j["psnr_db"] = r.measured ? number(r.accuracy.psnr_db) : nlohmann::json();
  j["rms_symmetric"] = r.measured ? nlohmann::json(r.accuracy.rms_symmetric) : nlohmann::json();
  j["hausdorff"] = r.measured ? nlohmann::json(r.accuracy.hausdorff) : nlohmann::json();
  j["target_psnr_db"] = a.psnr > 0 ? nlohmann::json(a.psnr) : nlohmann::json();
  j["search_probes"] = r.search_probes;
  j["remesh_vertices"] = r.decoded.remesh.n_vertices();
  j["remesh_faces"] = r.decoded.remesh.n_faces();
  j["seconds_encode"] = r.seconds_encode;
  j["seconds_decode"] = r.seconds_decode;
  j["seconds"] = r.seconds;
  if (a.common.json) {
    print_json(j);
  } else {
    std::printf("%s: %zu bytes (%s coder, %s n = %d)", a.output.c_str(), bytes.size(),
                a.coder.c_str(), domain_name(domain).c_str(), grid.n);
    if (r.measured) std::printf(", PSNR %.2f dB", r.accuracy.psnr_db);
    if (input_vertices > 0)
      std::printf(", %.2f bits per input vertex", 8.0 * bytes.size() / input_vertices);
    std::printf("; encode %.3f s, decode %.3f s\n", r.seconds_encode, r.seconds_decode);
  }
}

}  // namespace

void register_compress_command(CLI::App& app) {
  auto a = std::make_shared<CompressArgs>();
  auto* sub = app.add_subcommand(
      "compress", "Wavelet-compress a geometry image into a .gimz file (paper section 6)");
  sub->add_option("input", a->input,
                  "A mesh (remeshed first) or a geometry-image folder written by globe remesh")
      ->required();
  sub->add_option("-o,--output", a->output, "The .gimz file to write")->required();
  sub->add_option("--coder", a->coder,
                  "image (CDF 9/7 on the flat-octa image) or spherical (butterfly on octa)")
      ->check(CLI::IsMember({"image", "spherical"}));
  sub->add_option("--bytes", a->bytes, "File size in bytes (header included); 0 = whole stream")
      ->check(CLI::Range(std::int64_t{0}, std::int64_t{1} << 40));
  sub->add_option("--psnr", a->psnr,
                  "Smallest file whose remesh reaches this PSNR (dB) against the original mesh")
      ->check(CLI::Range(1.0, 300.0));
  sub->add_option("-n", a->n, "Tessellation when remeshing a mesh (default 128)")
      ->check(CLI::Range(1, 4096));
  sub->add_option("--reference", a->reference,
                  "Original mesh for psnr_db (default: the input mesh, or the folder's input)");
  sub->add_option("--quantization-bits", a->quantization_bits,
                  "Top-rate step = bbox diagonal x 2^-bits (default 16)")
      ->check(CLI::Range(8, 24));
  sub->add_option("--frame-planes", a->frame_planes,
                  "Bit planes in x,y,z before the local frames (default 12; 0 = no frames)")
      ->check(CLI::Range(0, 40));
  sub->add_option("--samples", a->samples, "Samples per side of the accuracy measurement")
      ->check(CLI::Range(std::int64_t{1}, std::int64_t{1} << 34));
  add_common_flags(sub, a->common);
  sub->callback([a] { run_compress(*a); });
}

}  // namespace globe::cli
