// In-process robustness: >= 200 mutated files of each format (tests/robustness/mutator.h) through
// parse_mesh and prepare_pipeline_input: only globe::Error, one-line messages naming the file.
// The same mutants go through the CLI in tests/robustness; this suite runs under ASan/UBSan in
// scripts/ci-sanitize without building the whole pipeline.
#include <gtest/gtest.h>

#include "robustness/mutator.h"
#include "support/fixtures.h"

namespace globe {
namespace {

namespace fs = std::filesystem;
using namespace globe::test;

TEST(Robustness, MutatedFilesInProcess) {
  const fs::path dir = test::temp_dir();
  for (const Format& f : base_files(dir)) {
    Rng rng(std::hash<std::string>{}(f.name) ^ 12345);
    const MeshFormat format = format_from_extension("x" + f.ext);
    std::size_t read_ok = 0;
    for (std::size_t i = 0; i < kMutationsPerFormat; ++i) {
      const std::string bytes = mutate(f, i, rng);
      const std::string name = f.name + "-" + std::to_string(i) + f.ext;
      check_library(bytes, format, name);
      try {
        parse_mesh(bytes, format, name);
        ++read_ok;
      } catch (const Error&) {
      }
    }
    // The mutator must actually break most files (else the test tests nothing).
    EXPECT_LT(read_ok, kMutationsPerFormat * 3 / 4) << f.name;
    EXPECT_GT(read_ok, 0u) << f.name << ": no mutation left the file readable";
  }
}

TEST(Robustness, RegressionFilesInProcess) {
  const fs::path dir = fs::path(GLOBE_SOURCE_DIR) / "tests" / "robustness" / "regressions";
  std::size_t n = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const fs::path p = entry.path();
    if (p.extension() == ".md") continue;
    check_library(slurp(p), format_from_extension(p), p.filename().string());
    ++n;
  }
  EXPECT_GT(n, 0u);
}

}  // namespace
}  // namespace globe
