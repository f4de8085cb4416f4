#include "globe/metrics/compare.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "globe/core/error.h"
#include "globe/core/random.h"
#include "globe/core/timer.h"
#include "globe/metrics/triangle_bvh.h"

namespace globe {
namespace {

void check_faces(const Mesh& m, const char* role) {
  const auto nv = static_cast<std::size_t>(m.n_vertices());
  for (std::size_t f = 0; f < m.faces.size(); ++f)
    for (Index v : m.faces[f])
      if (v < 0 || static_cast<std::size_t>(v) >= nv)
        throw_invalid_input(std::string(role) + " '" + m.name + "': face " + std::to_string(f) +
                            " has vertex index " + std::to_string(v) + " outside [0, " +
                            std::to_string(nv) + ")");
}

// The target's hierarchy, with the error message compare gives when it has no usable face.
TriangleBvh target_tree(const Mesh& y) {
  try {
    return TriangleBvh(y.positions, y.faces);
  } catch (const Error&) {  // indices were checked: the only failure left is "no positive area"
    throw_invalid_input("compare: mesh '" + y.name + "' has no face of positive area");
  }
}

void check_options(const CompareOptions& options) {
  if (options.samples < 1)
    throw_invalid_input("compare: samples must be at least 1 (got " +
                        std::to_string(options.samples) + ")");
}

// One one-sided pass X → Y cut into fixed blocks of consecutive faces (~4096 samples each,
// independent of the thread count), so that both passes of compare_meshes can share one parallel
// loop and the sums, taken in block order, are deterministic.
class DistancePass {
 public:
  DistancePass(const Mesh& x, const TriangleBvh& tree_y, const CompareOptions& options)
      : x_(x), tree_(tree_y), options_(options) {
    // Face f has the real share s_f = n A_f / A of the n samples: ⌈s_f⌉ samples, all of weight
    // 1 but the last, which weighs what is left (s_f − ⌊s_f⌋). Stratified, and a continuous
    // function of the geometry: a face whose share grows past an integer gains a sample of
    // weight ~0. Integer counts (cumulative rounding) moved a sample between faces whenever an
    // area changed in the last bits: the same remesh, its vertices moved by 1e-9, changed
    // rms_b_to_a by 1.2e-5 (knight octa n = 128; PSNR 5.5e-5 dB; issue 6). Costs at most one
    // sample per face more (≤ n + #F).
    const Index nf = x.n_faces();
    share_.assign(nf, 0.0);
    double total = 0.0;
    for (Index f = 0; f < nf; ++f) total += (share_[f] = face_area(x, f));
    if (!(total > 0.0))
      throw_invalid_input("compare: mesh '" + x.name + "' has no face of positive area");
    first_.assign(nf + 1, 0);  // first sample index of each face
    const auto n = static_cast<double>(options.samples);
    for (Index f = 0; f < nf; ++f) {
      share_[f] *= n / total;
      weight_ += share_[f];
      first_[f + 1] = first_[f] + static_cast<std::int64_t>(std::ceil(share_[f]));
    }
    constexpr std::int64_t kBlockSamples = 4096;
    block_begin_.push_back(0);
    for (Index f = 0; f < nf; ++f)
      if (first_[f + 1] - first_[block_begin_.back()] >= kBlockSamples)
        block_begin_.push_back(f + 1);
    if (block_begin_.back() != nf) block_begin_.push_back(nf);
    const std::size_t nb = n_blocks();
    block_sq_.assign(nb, 0.0);
    block_sum_.assign(nb, 0.0);
    block_max_.assign(nb, 0.0);
  }

  std::size_t n_blocks() const { return block_begin_.size() - 1; }

  void run_block(std::size_t b) {
    const Mesh& x = x_;
    double sq = 0.0, sum = 0.0, mx = 0.0;
    Index hint = -1;
    for (Index f = block_begin_[b]; f < block_begin_[b + 1]; ++f) {
      const std::int64_t count = first_[f + 1] - first_[f];
      if (count <= 0) continue;
      const Face& t = x.faces[f];
      const Vec3& a = x.positions[t[0]];
      const Vec3 e1 = x.positions[t[1]] - a, e2 = x.positions[t[2]] - a;
      SplitMix rng{options_.seed * 0xD1B54A32D192ED03ull ^
                   (static_cast<std::uint64_t>(f) + 1) * 0x9E3779B97F4A7C15ull};
      for (std::int64_t k = 0; k < count; ++k) {
        double r1 = rng.uniform(), r2 = rng.uniform();
        if (r1 + r2 > 1.0) {  // fold the unit square onto the triangle: area-uniform
          r1 = 1.0 - r1;
          r2 = 1.0 - r2;
        }
        // The previous sample's closest triangle is a good hint: it bounds the search radius.
        const ClosestPoint cp = tree_.closest_point(a + r1 * e1 + r2 * e2, hint);
        hint = cp.slot;
        const double d = std::sqrt(cp.squared_distance);
        const double w = std::min(1.0, share_[f] - static_cast<double>(k));
        sq += w * cp.squared_distance;
        sum += w * d;
        mx = std::max(mx, d);
      }
    }
    block_sq_[b] = sq;
    block_sum_[b] = sum;
    block_max_[b] = mx;
  }

  SurfaceDistance result() const {
    double sq = 0.0, sum = 0.0, mx = 0.0;
    for (std::size_t b = 0; b < n_blocks(); ++b) {
      sq += block_sq_[b];
      sum += block_sum_[b];
      mx = std::max(mx, block_max_[b]);
    }
    SurfaceDistance out;
    out.samples = first_.back();
    out.rms = std::sqrt(sq / weight_);
    out.mean = sum / weight_;
    out.max = mx;
    return out;
  }

 private:
  const Mesh& x_;
  const TriangleBvh& tree_;
  const CompareOptions& options_;
  std::vector<double> share_;  // n A_f / A: face f's (real) share of the samples
  double weight_ = 0.0;        // their sum (n up to rounding)
  std::vector<std::int64_t> first_;
  std::vector<Index> block_begin_;
  std::vector<double> block_sq_, block_sum_, block_max_;
};

// Runs every block of `passes` in one parallel loop (so the two directions of compare_meshes
// overlap instead of each ending on a serial tail, and no barrier waits for a slow block).
// Progress is reported, and cancellation honoured, only from the calling thread: whenever it
// finishes a block, with the fraction of blocks done by all threads.
void run_passes(std::span<DistancePass* const> passes, const Progress& progress) {
  std::vector<std::pair<DistancePass*, std::size_t>> jobs;
  for (DistancePass* p : passes)
    for (std::size_t b = 0; b < p->n_blocks(); ++b) jobs.emplace_back(p, b);
  const double n = static_cast<double>(jobs.size());
  const std::thread::id caller = std::this_thread::get_id();
  std::atomic<std::size_t> done{0};
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, jobs.size(), 1),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t k = range.begin(); k != range.end(); ++k) {
                        jobs[k].first->run_block(jobs[k].second);
                        const std::size_t d = done.fetch_add(1, std::memory_order_relaxed) + 1;
                        if (progress && std::this_thread::get_id() == caller)
                          report_progress(progress, "surface distance", static_cast<double>(d) / n);
                      }
                    });
  report_progress(progress, "surface distance", 1.0);
}

SurfaceDistance distance_to_tree(const Mesh& x, const TriangleBvh& tree_y,
                                 const CompareOptions& options, const Progress& progress) {
  DistancePass pass(x, tree_y, options);
  DistancePass* passes[] = {&pass};
  run_passes(passes, progress);
  return pass.result();
}

}  // namespace

SurfaceDistance surface_distance(const Mesh& x, const Mesh& y, const CompareOptions& options,
                                 const Progress& progress) {
  check_options(options);
  check_faces(x, "mesh");
  check_faces(y, "mesh");
  return distance_to_tree(x, target_tree(y), options, progress);
}

namespace {

// Both passes against prebuilt trees (tree_a over a's faces, tree_b over b's).
CompareResult compare_with_trees(const Mesh& a, const TriangleBvh& tree_a, const Mesh& b,
                                 const TriangleBvh& tree_b, const CompareOptions& options,
                                 const Progress& progress, const Stopwatch& watch) {
  DistancePass pass_ab(a, tree_b, options), pass_ba(b, tree_a, options);
  DistancePass* passes[] = {&pass_ab, &pass_ba};
  run_passes(passes, progress ? Progress([&progress](std::string_view, double fraction) {
               return progress("compare", fraction);
             })
                              : Progress{});
  const SurfaceDistance ab = pass_ab.result(), ba = pass_ba.result();
  CompareResult r;
  r.rms_a_to_b = ab.rms;
  r.rms_b_to_a = ba.rms;
  r.rms_symmetric = std::sqrt(0.5 * (ab.rms * ab.rms + ba.rms * ba.rms));
  r.hausdorff_a_to_b = ab.max;
  r.hausdorff_b_to_a = ba.max;
  r.hausdorff = std::max(ab.max, ba.max);
  r.mean_a_to_b = ab.mean;
  r.mean_b_to_a = ba.mean;
  r.bbox_diagonal = bbox_diagonal(a);
  r.psnr_db = r.rms_symmetric > 0.0 ? 20.0 * std::log10(r.bbox_diagonal / r.rms_symmetric)
                                    : std::numeric_limits<double>::infinity();
  r.samples = options.samples;
  r.seconds = watch.seconds();
  return r;
}

}  // namespace

CompareResult compare_meshes(const Mesh& a, const Mesh& b, const CompareOptions& options,
                             const Progress& progress) {
  Stopwatch watch;
  check_options(options);
  check_faces(a, "mesh");
  check_faces(b, "mesh");
  // Both hierarchies at once; the distances are parallel inside.
  std::optional<TriangleBvh> tree_a, tree_b;
  std::exception_ptr error_a, error_b;  // rethrown in a fixed order: same message every run
  tbb::parallel_invoke(
      [&] {
        try {
          tree_b.emplace(target_tree(b));
        } catch (...) {
          error_b = std::current_exception();
        }
      },
      [&] {
        try {
          tree_a.emplace(target_tree(a));
        } catch (...) {
          error_a = std::current_exception();
        }
      });
  if (error_b) std::rethrow_exception(error_b);
  if (error_a) std::rethrow_exception(error_a);
  return compare_with_trees(a, *tree_a, b, *tree_b, options, progress, watch);
}

TriangleBvh compare_tree(const Mesh& mesh) {
  check_faces(mesh, "mesh");
  return target_tree(mesh);
}

CompareResult compare_meshes(const Mesh& a, const TriangleBvh& tree_a, const Mesh& b,
                             const CompareOptions& options, const Progress& progress) {
  Stopwatch watch;
  check_options(options);
  check_faces(a, "mesh");
  check_faces(b, "mesh");
  const TriangleBvh tree_b = target_tree(b);
  return compare_with_trees(a, tree_a, b, tree_b, options, progress, watch);
}

}  // namespace globe
