// libFuzzer entry for the .gimz decoder (compress/compress.h): any bytes, decoded whole, as a
// prefix and at a coarser level. Anything but a globe::Error (a crash, a sanitizer report,
// another exception) is a bug; each input that found one goes to tests/robustness/regressions/.
#include <cstddef>
#include <cstdint>
#include <span>

#include "globe/compress/compress.h"
#include "globe/core/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> file(data, size);
  try {
    // Bound the work: a valid header may announce n up to 4096 (a 8193² image).
    const globe::GimzHeader h = globe::read_gimz_header(file);
    if (h.n > 64) return 0;
    globe::decompress_geometry_image(file, {.remesh = size % 2 == 0});
    globe::decompress_geometry_image(file, {.max_bytes = static_cast<std::int64_t>(size / 2) + 48,
                                            .level = h.levels > 0 ? 1 : 0,
                                            .remesh = false});
  } catch (const globe::Error&) {
  }
  return 0;
}
