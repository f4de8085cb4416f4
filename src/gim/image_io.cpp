#include "globe/gim/image_io.h"

#include <tinyexr.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include "globe/core/atomic_file.h"
#include "globe/core/error.h"

// stb_image_write's implementation lives in Debian's libstb; only the declaration is needed here.
#include <stb_image_write.h>

namespace globe {

void write_exr(const std::filesystem::path& path, const FloatImage& image) {
  if (image.width <= 0 || image.height <= 0 ||
      !(image.channels == 1 || image.channels == 3 || image.channels == 4) ||
      image.data.size() != static_cast<std::size_t>(image.width) * image.height * image.channels)
    throw_invalid_input(path.string() + ": EXR image " + std::to_string(image.width) + "x" +
                        std::to_string(image.height) + "x" + std::to_string(image.channels) +
                        " does not match its " + std::to_string(image.data.size()) +
                        " values (channels must be 1, 3 or 4)");
  write_file_atomically(path, [&](const std::filesystem::path& temp) {
    const char* err = nullptr;
    const int rc = SaveEXR(image.data.data(), image.width, image.height, image.channels,
                           /*save_as_fp16=*/0, temp.string().c_str(), &err);
    if (rc != TINYEXR_SUCCESS) {
      const std::string msg = err ? err : "unknown error";
      if (err) FreeEXRErrorMessage(err);
      throw_io_error(path.string() + ": cannot write EXR (" + msg + ")");
    }
  });
}

FloatImage read_exr(const std::filesystem::path& path) {
  float* rgba = nullptr;
  int w = 0, h = 0;
  const char* err = nullptr;
  const int rc = LoadEXR(&rgba, &w, &h, path.string().c_str(), &err);
  if (rc != TINYEXR_SUCCESS) {
    const std::string msg = err ? err : "unknown error";
    if (err) FreeEXRErrorMessage(err);
    throw_io_error(path.string() + ": cannot read EXR (" + msg + ")");
  }
  FloatImage img;
  img.width = w;
  img.height = h;
  img.channels = 4;
  img.data.assign(rgba, rgba + static_cast<std::size_t>(w) * h * 4);
  std::free(rgba);
  return img;
}

void write_npy(const std::filesystem::path& path, std::span<const float> data,
               const std::vector<std::int64_t>& shape) {
  std::int64_t count = 1;
  std::string dims;
  for (std::size_t k = 0; k < shape.size(); ++k) {
    count *= shape[k];
    dims += std::to_string(shape[k]) + (shape.size() == 1 || k + 1 < shape.size() ? "," : "");
    if (k + 1 < shape.size()) dims += " ";
  }
  if (shape.empty() || count != static_cast<std::int64_t>(data.size()))
    throw_invalid_input(path.string() + ": npy shape does not match " +
                        std::to_string(data.size()) + " values");
  // Format 1.0: magic, version, little-endian header length, then a dict padded with spaces so
  // that the data starts at a multiple of 64 bytes.
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (" + dims + "), }";
  const std::size_t unpadded = 10 + header.size() + 1;
  header.append((64 - unpadded % 64) % 64, ' ');
  header.push_back('\n');
  std::string bytes = "\x93NUMPY";
  bytes.push_back('\x01');
  bytes.push_back('\x00');
  bytes.push_back(static_cast<char>(header.size() & 0xff));
  bytes.push_back(static_cast<char>((header.size() >> 8) & 0xff));
  bytes += header;
  const std::size_t offset = bytes.size();
  bytes.resize(offset + data.size() * sizeof(float));
  std::memcpy(bytes.data() + offset, data.data(), data.size() * sizeof(float));  // x86: LE
  write_string_atomically(path, bytes);
}

std::vector<float> read_npy(const std::filesystem::path& path, std::vector<std::int64_t>& shape) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw_io_error(path.string() + ": cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string bytes = ss.str();
  auto fail = [&](const std::string& why) -> std::vector<float> {
    throw_io_error(path.string() + ": not a float32 .npy file (" + why + ")");
  };
  if (bytes.size() < 10 || bytes.compare(0, 6, "\x93NUMPY") != 0) return fail("bad magic");
  const auto hlen = static_cast<std::size_t>(static_cast<unsigned char>(bytes[8])) |
                    (static_cast<std::size_t>(static_cast<unsigned char>(bytes[9])) << 8);
  if (bytes[6] != 1 || 10 + hlen > bytes.size()) return fail("unsupported version");
  const std::string header = bytes.substr(10, hlen);
  if (header.find("'<f4'") == std::string::npos) return fail("dtype is not <f4");
  if (header.find("'fortran_order': False") == std::string::npos) return fail("Fortran order");
  const std::size_t open = header.find('(', header.find("'shape'"));
  const std::size_t close = header.find(')', open);
  if (open == std::string::npos || close == std::string::npos) return fail("no shape");
  shape.clear();
  std::int64_t count = 1;
  std::stringstream dims(header.substr(open + 1, close - open - 1));
  std::string tok;
  while (std::getline(dims, tok, ',')) {
    if (tok.find_first_not_of(' ') == std::string::npos) continue;
    shape.push_back(std::stoll(tok));
    count *= shape.back();
  }
  const std::size_t offset = 10 + hlen;
  if (shape.empty() || bytes.size() - offset != static_cast<std::size_t>(count) * sizeof(float))
    return fail("size does not match shape");
  std::vector<float> data(static_cast<std::size_t>(count));
  std::memcpy(data.data(), bytes.data() + offset, data.size() * sizeof(float));
  return data;
}

void write_png(const std::filesystem::path& path, std::span<const std::uint8_t> pixels, int width,
               int height, int channels) {
  if (width <= 0 || height <= 0 || channels < 1 || channels > 4 ||
      pixels.size() != static_cast<std::size_t>(width) * height * channels)
    throw_invalid_input(path.string() + ": PNG size does not match its pixels");
  write_file_atomically(path, [&](const std::filesystem::path& temp) {
    if (!stbi_write_png(temp.string().c_str(), width, height, channels, pixels.data(),
                        width * channels))
      throw_io_error(path.string() + ": cannot write PNG");
  });
}

std::vector<std::uint8_t> shade_geometry_image(std::span<const Vec3> positions,
                                               std::span<const std::uint8_t> valid, int width,
                                               int height, int charts) {
  const std::size_t n = static_cast<std::size_t>(width) * height * charts;
  if (width <= 0 || height <= 0 || charts <= 0 || positions.size() != n ||
      (!valid.empty() && valid.size() != n))
    throw_invalid_input("shade_geometry_image: image size does not match the samples");
  const int out_w = width * charts;
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(out_w) * height * 3, 0);
  const Vec3 light = Vec3(0.45, 0.6, 0.66).normalized();
  const Vec3 warm(1.0, 0.85, 0.7), cool(0.55, 0.7, 1.0);
  auto ok = [&](std::size_t s) { return valid.empty() || valid[s] != 0; };
  for (int c = 0; c < charts; ++c)
    for (int j = 0; j < height; ++j)
      for (int i = 0; i < width; ++i) {
        const std::size_t s = (static_cast<std::size_t>(c) * height + j) * width + i;
        std::uint8_t* px = &rgb[(static_cast<std::size_t>(j) * out_w + c * width + i) * 3];
        if (!ok(s)) {
          px[0] = 240, px[1] = 220, px[2] = 40;
          continue;
        }
        auto at = [&](int ii, int jj) {
          ii = std::clamp(ii, 0, width - 1);
          jj = std::clamp(jj, 0, height - 1);
          const std::size_t t = (static_cast<std::size_t>(c) * height + jj) * width + ii;
          return ok(t) ? positions[t] : positions[s];
        };
        const Vec3 du = at(i + 1, j) - at(i - 1, j);
        const Vec3 dv = at(i, j + 1) - at(i, j - 1);
        Vec3 nrm = du.cross(dv);
        const double len = nrm.norm();
        double a = 0.0, b = 0.0;
        if (len > 0.0) {
          nrm /= len;
          a = std::max(0.0, nrm.dot(light));
          b = std::max(0.0, -nrm.dot(light));
        }
        for (int k = 0; k < 3; ++k) {
          const double v = 0.08 + 0.9 * (a * warm[k] + b * cool[k]);
          px[k] = static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(v, 0.0, 1.0)));
        }
      }
  return rgb;
}

}  // namespace globe
