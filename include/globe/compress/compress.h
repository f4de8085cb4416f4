// Geometry-image compression (paper §6, Figures 12–13): a wavelet transform of the image alone —
// no mesh data structure — then an embedded bit-plane coder, so every prefix of the stream
// decodes to the best surface for its size, and the decoded image remeshes watertight at any
// rate because the transform keeps the boundary duplicates equal (wavelet.h).
//   image coder:     flat-octa image, separable CDF 9/7 (Davis 1996)
//   spherical coder: octa image, n = 2^k, lifted butterfly (Schröder & Sweldens 1995)
//   both:            positions → (p − centre) / bbox diagonal → wavelet → × basis weight;
//                    stage A: bit planes of (x, y, z) down to a frame plane; decoder and encoder
//                    rebuild each level's low-pass surface from stage A alone; stage B: the
//                    residual in local frames (t1, t2, n) of that surface, n weighted 3×
//                    (Khodakovsky et al. 2000); significance and refinement bits coded with an
//                    adaptive binary range coder whose contexts use the parent coefficient.
// The .gimz file (docs/compression.md): a 48-byte header with a CRC-32, the validity mask, the
// embedded stream. A cut file decodes its intact prefix.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "globe/core/progress.h"
#include "globe/domain/domain.h"
#include "globe/gim/domain_grid.h"
#include "globe/mesh/mesh.h"
#include "globe/metrics/compare.h"

namespace globe {

enum class GimzCoder : std::uint8_t {
  Image = 0,      ///< CDF 9/7 on the flat-octahedron image
  Spherical = 1,  ///< lifted butterfly on the octahedron image (n a power of two)
};

/// Parses "image" / "spherical"; throws globe::Error(InvalidInput) naming them otherwise.
GimzCoder parse_gimz_coder(std::string_view name);
/// "image" or "spherical".
std::string gimz_coder_name(GimzCoder coder);
/// The domain a coder works on: FlatOctahedron (image), Octahedron (spherical).
DomainType gimz_coder_domain(GimzCoder coder);

/// A geometry image to compress: one position per grid sample of make_domain_grid(domain, n)
/// (row-major (2n + 1)²), and optionally a validity mask (0 = sample in a hole).
struct GeometryImageView {
  DomainType domain = DomainType::FlatOctahedron;
  int n = 0;
  std::span<const Vec3> positions;      ///< (2n + 1)² surface points
  std::span<const std::uint8_t> valid;  ///< empty (all valid) or (2n + 1)²
};

struct CompressOptions {
  GimzCoder coder = GimzCoder::Image;
  /// Largest file size in bytes, header included (0: the whole embedded stream, down to the
  /// quantization step). Must leave room for the header and the mask.
  std::int64_t max_bytes = 0;
  /// Quantization step of the top rate: bbox diagonal × 2^-bits (8..24). 16 puts the top rate
  /// far below the remeshing error of an n = 128 image (~80 dB against the input mesh).
  int quantization_bits = 16;
  /// Bit planes coded in (x, y, z) before the switch to local frames (stage A); 0 disables the
  /// frames (all planes in x, y, z, no normal weighting). 12 measured best on the bunny among
  /// 0, 3, 6, 9, 12, 14, 16 (docs/compression.md): later frames are more accurate, earlier ones
  /// weight more of the stream.
  int frame_planes = 12;
  double normal_weight = 3.0;  ///< the normal component's weight in stage B (≥ 1)
  int levels = -1;             ///< wavelet levels (-1: as many as n allows)
};

/// Throws globe::Error(InvalidInput) when options cannot compress an image of this n (the
/// spherical coder needs a power of two), so a caller can check before remeshing.
void check_compress_options(const CompressOptions& options, int n);

/// The header of a .gimz file (docs/compression.md).
struct GimzHeader {
  std::uint8_t version = 1;
  GimzCoder coder = GimzCoder::Image;
  DomainType domain = DomainType::FlatOctahedron;
  std::uint8_t channels = 1;  ///< bit 0: positions; bit 1: validity mask
  int n = 0;
  int levels = 0;
  int quantization_bits = 16;
  int top_plane_a = -1;       ///< highest plane of stage A (-1: all coefficients zero)
  int frame_plane = 0;        ///< lowest plane of stage A
  int top_plane_b = -1;       ///< highest plane of stage B (-1: no stage B)
  int normal_weight_x4 = 12;  ///< normal weight × 4
  Vec3f bbox_min = Vec3f::Zero(), bbox_max = Vec3f::Zero();
  std::uint32_t mask_bytes = 0;  ///< size of the mask section after the header
};

constexpr std::size_t kGimzHeaderBytes = 48;

struct CompressResult {
  std::vector<std::uint8_t> bytes;  ///< the .gimz file
  GimzHeader header;
  std::int64_t header_bytes = 0;  ///< header + mask section
  std::int64_t stream_bytes = 0;  ///< embedded stream
  bool truncated = false;         ///< max_bytes stopped the stream before the top rate
  int lowest_plane = 0;           ///< last plane (partly) coded
  double seconds = 0.0;
};

/// Compresses `image`. Throws globe::Error(InvalidInput) when the domain is not the coder's
/// (flat-octa for image, octa for spherical), n is not a power of two for the spherical coder,
/// the arrays have the wrong size, a position is not finite, or max_bytes is smaller than the
/// header and mask (the message gives that size).
CompressResult compress_geometry_image(const GeometryImageView& image,
                                       const CompressOptions& options = {});

struct DecompressOptions {
  std::int64_t max_bytes = 0;  ///< decode only this prefix of the file (0: all of it)
  int level = 0;       ///< 0: the full image; L > 0: the low-pass image of level L (n / 2^L)
  bool remesh = true;  ///< also build the watertight remesh of the decoded image
};

struct DecompressResult {
  GimzHeader header;
  DomainGrid grid;                  ///< grid of the decoded image (n / 2^level)
  std::vector<Vec3> positions;      ///< grid.n_samples() decoded positions
  std::vector<std::uint8_t> valid;  ///< grid.n_samples() (all 1 without a mask)
  Mesh remesh;                      ///< the decoded image's remesh (closed genus 0 at every rate)
  std::int64_t bytes_used = 0;      ///< bytes of the file that were read
  bool truncated = false;           ///< the stream ended before the top rate
  double seconds = 0.0;             ///< decoding (+ remesh)
};

/// Parses and checks the header of a .gimz file. Throws globe::Error(InvalidInput) with one line
/// for a file that is not .gimz (magic), an unknown version, a header whose checksum fails, or
/// values out of range (each names what is wrong).
GimzHeader read_gimz_header(std::span<const std::uint8_t> file);

/// Decodes a .gimz file (or its first max_bytes bytes). A cut stream decodes its intact prefix.
/// Throws like read_gimz_header, and when max_bytes or the file is shorter than header + mask.
DecompressResult decompress_geometry_image(std::span<const std::uint8_t> file,
                                           const DecompressOptions& options = {});

/// The remesh of a decoded (or any) octahedral geometry image: build_remesh with the default
/// split (octa: the domain's pattern; flat-octa: the shorter diagonal). Closed genus 0.
Mesh gimz_remesh(const DomainGrid& grid, std::span<const Vec3> positions,
                 std::span<const std::uint8_t> valid);

/// What `globe compress` does: compress (to options.max_bytes, or to the smallest prefix whose
/// decoded remesh reaches `target_psnr_db` against `reference`), decode the result again and,
/// with a reference, measure the decoded remesh against it.
struct CompressJobOptions {
  CompressOptions compress;
  double target_psnr_db = 0.0;  ///< > 0: search the byte count (needs a reference)
  /// Accuracy of the report; the PSNR search uses 1/5 of the samples per probe.
  CompareOptions compare{.samples = 500'000};
};

struct CompressJobResult {
  CompressResult compressed;
  DecompressResult decoded;  ///< the file decoded back (its remesh is what the file gives)
  /// Accuracy was measured: a reference was given and the decoded remesh has area (a prefix of a
  /// few bytes decodes to the box centre).
  bool measured = false;
  CompareResult accuracy;  ///< reference vs decoded remesh
  int search_probes = 0;   ///< decodes tried by the PSNR search
  double seconds_encode = 0.0;
  double seconds_decode = 0.0;
  double seconds = 0.0;
};

/// Throws like compress_geometry_image; InvalidInput when target_psnr_db > 0 without a reference.
/// When the PSNR target is above what the whole stream reaches, the whole stream is kept (the
/// report's psnr_db says what it reached).
CompressJobResult compress_job(const GeometryImageView& image, const CompressJobOptions& options,
                               const Mesh* reference = nullptr, const Progress& progress = {});

struct DecompressJobResult {
  DecompressResult decoded;
  bool measured = false;   ///< as CompressJobResult::measured
  CompareResult accuracy;  ///< reference vs decoded remesh (when a reference was given)
  double seconds = 0.0;
};

/// What `globe decompress` does: decompress_geometry_image, then the accuracy against
/// `reference` when given. Throws like decompress_geometry_image and compare_meshes.
DecompressJobResult decompress_job(std::span<const std::uint8_t> file,
                                   const DecompressOptions& options,
                                   const Mesh* reference = nullptr,
                                   const CompareOptions& compare = {.samples = 500'000},
                                   const Progress& progress = {});

}  // namespace globe
