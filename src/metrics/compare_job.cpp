#include "globe/metrics/compare_job.h"

#include <cmath>

#include "globe/mesh/io.h"

namespace globe {

nlohmann::json CompareJobResult::report() const {
  const CompareResult& r = result;
  nlohmann::json j;
  j["a"] = a;
  j["b"] = b;
  j["rms_a_to_b"] = r.rms_a_to_b;
  j["rms_b_to_a"] = r.rms_b_to_a;
  j["rms_symmetric"] = r.rms_symmetric;
  j["hausdorff"] = r.hausdorff;
  j["hausdorff_a_to_b"] = r.hausdorff_a_to_b;
  j["hausdorff_b_to_a"] = r.hausdorff_b_to_a;
  j["mean_a_to_b"] = r.mean_a_to_b;
  j["mean_b_to_a"] = r.mean_b_to_a;
  j["psnr_db"] = std::isfinite(r.psnr_db) ? nlohmann::json(r.psnr_db) : nlohmann::json(nullptr);
  j["bbox_diagonal"] = r.bbox_diagonal;
  j["samples"] = r.samples;
  j["seed"] = options.seed;
  j["seconds"] = r.seconds;
  return j;
}

CompareJobResult compare_job(const std::filesystem::path& a, const std::filesystem::path& b,
                             const CompareOptions& options, const Progress& progress) {
  CompareJobResult r;
  r.a = a.string();
  r.b = b.string();
  r.options = options;
  const Mesh ma = read_mesh(a);
  const Mesh mb = read_mesh(b);
  r.result = compare_meshes(ma, mb, options, progress);
  return r;
}

}  // namespace globe
