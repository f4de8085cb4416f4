// Image files of a geometry image (paper §4.1, §5, Figure 14): float32 OpenEXR (tinyexr) for the
// XYZ geometry and normals, NumPy .npy (float32, H × W × C or K × H × W × C), 8-bit PNG
// (stb_image_write) for the mask and the preview shaded with two antipodal lights. Every writer
// goes through write_file_atomically, so no partial file is ever left behind.
// Images are row-major, row 0 at the top, interleaved channels.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

#include "globe/core/types.h"

namespace globe {

/// Interleaved float image: data[(row * width + col) * channels + c].
struct FloatImage {
  int width = 0;
  int height = 0;
  int channels = 0;
  std::vector<float> data;  ///< height × width × channels
};

/// Writes a float32 (not half) EXR with 1 (Y), 3 (RGB) or 4 (RGBA) channels, ZIP-compressed.
/// Throws globe::Error(InvalidInput) for bad sizes, IoError when the file cannot be written.
void write_exr(const std::filesystem::path& path, const FloatImage& image);

/// Reads an EXR as RGBA float (alpha = 1 when the file has none).
/// Throws globe::Error(IoError) with tinyexr's message.
FloatImage read_exr(const std::filesystem::path& path);

/// Writes a little-endian float32 .npy array of the given shape (product = data.size()).
/// Throws globe::Error(InvalidInput) if the shape does not match the data.
void write_npy(const std::filesystem::path& path, std::span<const float> data,
               const std::vector<std::int64_t>& shape);

/// Reads a float32 little-endian C-order .npy written by write_npy (or numpy.save);
/// returns the data and sets `shape`. Throws globe::Error(IoError) for any other content.
std::vector<float> read_npy(const std::filesystem::path& path, std::vector<std::int64_t>& shape);

/// Writes an 8-bit PNG with 1 (gray), 3 (RGB) or 4 (RGBA) channels, row 0 at the top.
void write_png(const std::filesystem::path& path, std::span<const std::uint8_t> pixels, int width,
               int height, int channels);

/// The Figure 14 visualisation: each sample shaded with a normal computed from the geometry image
/// alone (central differences of its neighbours inside the chart, no stored normals) and lit by two
/// antipodal directional lights (warm from +L, cool from −L). `positions` holds charts × height ×
/// width points; the charts are placed side by side (output width = charts · width). Invalid
/// samples (valid[s] == 0) are drawn yellow, as the paper draws hole samples. Returns RGB bytes.
std::vector<std::uint8_t> shade_geometry_image(std::span<const Vec3> positions,
                                               std::span<const std::uint8_t> valid, int width,
                                               int height, int charts);

}  // namespace globe
