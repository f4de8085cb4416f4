// `globe compare A B [--samples N] [--seed N] [--json] [--quiet]`: geometric accuracy of B against
// A as in Table 3 of the paper (metrics/compare.h): one-sided rms distances over area-uniform
// samples, their symmetric combination, Hausdorff, and PSNR with A's bounding-box diagonal.
#include <cstdio>
#include <memory>

#include "cli_common.h"
#include "globe/core/error.h"
#include "globe/metrics/compare_job.h"

namespace globe::cli {

namespace {

struct CompareArgs {
  std::string a, b;
  std::int64_t samples = 1'000'000;
  std::uint64_t seed = 1;
  CommonFlags common;
};

void run_compare(const CompareArgs& args) {
  const CompareJobResult job =
      compare_job(args.a, args.b, {.samples = args.samples, .seed = args.seed},
                  make_progress_printer(args.common.quiet));
  const CompareResult& r = job.result;
  if (args.common.json) {
    print_json(job.report());
  } else {
    std::printf("%s vs %s (%lld samples per side, bbox diagonal of A %.6g)\n", args.a.c_str(),
                args.b.c_str(), static_cast<long long>(r.samples), r.bbox_diagonal);
    std::printf("  rms A->B %.6g, B->A %.6g, symmetric %.6g\n", r.rms_a_to_b, r.rms_b_to_a,
                r.rms_symmetric);
    std::printf("  hausdorff %.6g (A->B %.6g, B->A %.6g)\n", r.hausdorff, r.hausdorff_a_to_b,
                r.hausdorff_b_to_a);
    std::printf("  PSNR %.2f dB  (%.2f s)\n", r.psnr_db, r.seconds);
  }
}

}  // namespace

void register_compare_command(CLI::App& app) {
  auto args = std::make_shared<CompareArgs>();
  auto* sub = app.add_subcommand(
      "compare", "Geometric accuracy of mesh B against A: rms, Hausdorff, PSNR (paper Table 3)");
  sub->add_option("a", args->a, "Reference mesh A (the original; its bbox diagonal is the peak)")
      ->required();
  sub->add_option("b", args->b, "Mesh B (e.g. a remesh)")->required();
  sub->add_option("--samples", args->samples, "Area-uniform samples per side (default 1000000)")
      ->check(CLI::Range(std::int64_t{1}, std::int64_t{1} << 34));
  sub->add_option("--seed", args->seed, "Random seed of the samples (default 1)");
  add_common_flags(sub, args->common);
  sub->callback([args] { run_compare(*args); });
}

}  // namespace globe::cli
