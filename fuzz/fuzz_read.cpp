// libFuzzer entry for one mesh reader (the format is chosen at compile time by
// GLOBE_FUZZ_FORMAT_<fmt>): parse the bytes, and when they form a mesh, run the analysis and the
// pipeline entry too. Anything but a globe::Error (a crash, a sanitizer report, another
// exception) is a bug; each input that found one goes to tests/robustness/regressions/.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "globe/core/error.h"
#include "globe/mesh/analysis.h"
#include "globe/mesh/io.h"
#include "globe/mesh/validate.h"

namespace {
#if defined(GLOBE_FUZZ_FORMAT_obj)
constexpr globe::MeshFormat kFormat = globe::MeshFormat::Obj;
#elif defined(GLOBE_FUZZ_FORMAT_off)
constexpr globe::MeshFormat kFormat = globe::MeshFormat::Off;
#elif defined(GLOBE_FUZZ_FORMAT_ply)
constexpr globe::MeshFormat kFormat = globe::MeshFormat::Ply;
#else
constexpr globe::MeshFormat kFormat = globe::MeshFormat::Stl;
#endif
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  globe::ReadOptions options;
  options.max_elements = 1 << 20;  // keep memory bounded under the fuzzer's RSS limit
  try {
    globe::Mesh mesh = globe::parse_mesh(bytes, kFormat, "fuzz", options);
    globe::analyze_mesh(mesh);
    try {
      globe::prepare_pipeline_input(
          mesh, {.largest_component = true, .repair_degenerate = true, .allow_boundaries = true});
    } catch (const globe::Error&) {
    }
  } catch (const globe::Error&) {
  }
  return 0;
}
