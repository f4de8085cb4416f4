#include "globe/metrics/triangle_bvh.h"

#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "globe/core/error.h"
#include "globe/core/huge_pages.h"

namespace globe {
namespace {

constexpr std::int32_t kLeafSize = 4;
// Ranges at least this large build their two halves in parallel.
constexpr std::int32_t kParallelBuild = 8192;

// Reserves n elements for v and asks for transparent huge pages on the 2 MiB-aligned part of that
// memory before anything touches it: page faults are expensive on virtual machines, and these
// arrays are written once in full (the remesh's tree: ~25 MB, ~6000 faults of 4 KiB).
template <class T>
void reserve_huge(std::vector<T>& v, std::size_t n) {
  v.reserve(n);
  advise_huge_pages(v.data(), n * sizeof(T));
}

// Nodes of the subtree over m ≥ 1 triangles (median splits: halves ⌊m/2⌋ and ⌈m/2⌉), so that each
// subtree's place in the depth-first array is known before it is built.
std::int32_t subtree_nodes(std::int32_t m) {
  return m <= kLeafSize ? 1 : 1 + subtree_nodes(m / 2) + subtree_nodes(m - m / 2);
}

struct Hit {
  double d2;
  double x, y, z;
};

// Closest point of the segment a + t·e, t ∈ [0, 1], to p (only used for slivers, see below).
inline Hit closest_on_segment(double px, double py, double pz, double ax, double ay, double az,
                              double ex, double ey, double ez) {
  const double ee = ex * ex + ey * ey + ez * ez;
  double t = ee > 0.0 ? ((px - ax) * ex + (py - ay) * ey + (pz - az) * ez) / ee : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const double x = ax + t * ex, y = ay + t * ey, z = az + t * ez;
  const double dx = px - x, dy = py - y, dz = pz - z;
  return {dx * dx + dy * dy + dz * dz, x, y, z};
}

// Ericson, Real-Time Collision Detection §5.1.5: classify p against the Voronoi regions of the
// vertices, edges and face of the triangle (a, a + ab, a + ac) with a handful of dot products.
inline Hit closest_on_triangle(double px, double py, double pz, const double* t) {
  const double ax = t[0], ay = t[1], az = t[2];
  const double bx = t[3], by = t[4], bz = t[5];  // ab
  const double cx = t[6], cy = t[7], cz = t[8];  // ac
  auto result = [&](double x, double y, double z) {
    const double dx = px - x, dy = py - y, dz = pz - z;
    return Hit{dx * dx + dy * dy + dz * dz, x, y, z};
  };
  const double apx = px - ax, apy = py - ay, apz = pz - az;
  const double d1 = bx * apx + by * apy + bz * apz;
  const double d2 = cx * apx + cy * apy + cz * apz;
  if (d1 <= 0.0 && d2 <= 0.0) return result(ax, ay, az);
  const double bpx = apx - bx, bpy = apy - by, bpz = apz - bz;
  const double d3 = bx * bpx + by * bpy + bz * bpz;
  const double d4 = cx * bpx + cy * bpy + cz * bpz;
  if (d3 >= 0.0 && d4 <= d3) return result(ax + bx, ay + by, az + bz);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double v = d1 / (d1 - d3);
    return result(ax + v * bx, ay + v * by, az + v * bz);
  }
  const double cpx = apx - cx, cpy = apy - cy, cpz = apz - cz;
  const double d5 = bx * cpx + by * cpy + bz * cpz;
  const double d6 = cx * cpx + cy * cpy + cz * cpz;
  if (d6 >= 0.0 && d5 <= d6) return result(ax + cx, ay + cy, az + cz);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double w = d2 / (d2 - d6);
    return result(ax + w * cx, ay + w * cy, az + w * cz);
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return result(ax + bx + w * (cx - bx), ay + by + w * (cy - by), az + bz + w * (cz - bz));
  }
  const double sum = va + vb + vc;
  if (!(sum > 0.0)) {
    // A sliver so thin that rounding defeats the region tests: its closest point is on an edge.
    Hit h = closest_on_segment(px, py, pz, ax, ay, az, bx, by, bz);
    const Hit h2 = closest_on_segment(px, py, pz, ax, ay, az, cx, cy, cz);
    if (h2.d2 < h.d2) h = h2;
    const Hit h3 =
        closest_on_segment(px, py, pz, ax + bx, ay + by, az + bz, cx - bx, cy - by, cz - bz);
    if (h3.d2 < h.d2) h = h3;
    return h;
  }
  const double v = vb / sum, w = vc / sum;
  return result(ax + v * bx + w * cx, ay + v * by + w * cy, az + v * bz + w * cz);
}

inline double box_squared_distance(const double* b, double px, double py, double pz) {
  const double dx = std::max(std::max(b[0] - px, px - b[3]), 0.0);
  const double dy = std::max(std::max(b[1] - py, py - b[4]), 0.0);
  const double dz = std::max(std::max(b[2] - pz, pz - b[5]), 0.0);
  return dx * dx + dy * dy + dz * dz;
}

}  // namespace

TriangleBvh::TriangleBvh(std::span<const Vec3> positions, std::span<const Face> faces,
                         const TriangleBvhOptions& options) {
  if (!(options.grid_cell_edges >= 0.0) || !std::isfinite(options.grid_cell_edges) ||
      !(options.grid_max_cells_per_triangle >= 1.0))
    throw_invalid_input(
        "closest-point hierarchy: grid_cell_edges must be ≥ 0 and "
        "grid_max_cells_per_triangle ≥ 1");
  const auto nv = static_cast<std::int64_t>(positions.size());
  std::vector<std::int32_t> order;
  std::vector<Vec3> centroid(faces.size());
  order.reserve(faces.size());
  for (std::size_t f = 0; f < faces.size(); ++f) {
    for (Index v : faces[f])
      if (v < 0 || v >= nv)
        throw_invalid_input("closest-point hierarchy: face " + std::to_string(f) +
                            " has vertex index " + std::to_string(v) + " outside [0, " +
                            std::to_string(nv) + ")");
    const Vec3& a = positions[faces[f][0]];
    const Vec3& b = positions[faces[f][1]];
    const Vec3& c = positions[faces[f][2]];
    if (!((b - a).cross(c - a).squaredNorm() > 0.0)) continue;
    centroid[f] = (a + b + c) / 3.0;
    order.push_back(static_cast<std::int32_t>(f));
  }
  if (order.empty())
    throw_invalid_input("closest-point hierarchy: none of the " + std::to_string(faces.size()) +
                        " faces has positive area");
  if (order.size() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max() / 2))
    throw_invalid_input("closest-point hierarchy: too many faces (" + std::to_string(order.size()) +
                        ")");
  const auto nt = static_cast<std::int32_t>(order.size());
  reserve_huge(nodes_, static_cast<std::size_t>(subtree_nodes(nt)));
  reserve_huge(tri_, order.size() * 9);
  reserve_huge(box_, order.size() * 6);
  nodes_.resize(static_cast<std::size_t>(subtree_nodes(nt)));
  tri_.resize(order.size() * 9);
  box_.resize(order.size() * 6);
  face_.resize(order.size());
  build(order, centroid, positions, faces, 0, 0, nt);
  if (options.grid_cell_edges > 0.0) build_grid(options);
}

void TriangleBvh::build(std::vector<std::int32_t>& order, const std::vector<Vec3>& centroid,
                        std::span<const Vec3> positions, std::span<const Face> faces,
                        std::int32_t self, std::int32_t begin, std::int32_t end) {
  Node& node = nodes_[self];
  if (end - begin <= kLeafSize) {
    // The leaf's slots are final (later splits only permute other ranges): store the triangles
    // and their boxes now, and bound the leaf by those boxes (so pruning and the per-triangle box
    // tests see the same rounded geometry).
    for (int k = 0; k < 3; ++k) {
      node.lo[k] = std::numeric_limits<double>::infinity();
      node.hi[k] = -std::numeric_limits<double>::infinity();
    }
    for (std::int32_t i = begin; i < end; ++i) {
      const auto slot = static_cast<std::size_t>(i);
      const Face& t = faces[order[i]];
      const Vec3& a = positions[t[0]];
      const Vec3 ab = positions[t[1]] - a, ac = positions[t[2]] - a;
      double* d = &tri_[9 * slot];
      double* box = &box_[6 * slot];
      for (int k = 0; k < 3; ++k) {
        d[k] = a[k];
        d[3 + k] = ab[k];
        d[6 + k] = ac[k];
        box[k] = std::min({a[k], a[k] + ab[k], a[k] + ac[k]});
        box[3 + k] = std::max({a[k], a[k] + ab[k], a[k] + ac[k]});
        node.lo[k] = std::min(node.lo[k], box[k]);
        node.hi[k] = std::max(node.hi[k], box[3 + k]);
      }
      face_[slot] = order[i];
    }
    node.first = begin;
    node.count = end - begin;
    return;
  }
  Vec3 lo = centroid[order[begin]], hi = lo;
  for (std::int32_t i = begin + 1; i < end; ++i) {
    lo = lo.cwiseMin(centroid[order[i]]);
    hi = hi.cwiseMax(centroid[order[i]]);
  }
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  const std::int32_t mid = begin + (end - begin) / 2;
  // Ties broken by face index, so the tree (hence every answer) is the same on every platform.
  std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end,
                   [&](std::int32_t x, std::int32_t y) {
                     const double cx = centroid[x][axis], cy = centroid[y][axis];
                     return cx < cy || (cx == cy && x < y);
                   });
  // The halves touch disjoint ranges of `order`, the slots and the nodes: build them at once.
  const std::int32_t left = self + 1, right = left + subtree_nodes(mid - begin);
  if (end - begin >= kParallelBuild)
    tbb::parallel_invoke([&] { build(order, centroid, positions, faces, left, begin, mid); },
                         [&] { build(order, centroid, positions, faces, right, mid, end); });
  else {
    build(order, centroid, positions, faces, left, begin, mid);
    build(order, centroid, positions, faces, right, mid, end);
  }
  const Node &l = nodes_[left], &r = nodes_[right];
  for (int k = 0; k < 3; ++k) {
    node.lo[k] = std::min(l.lo[k], r.lo[k]);
    node.hi[k] = std::max(l.hi[k], r.hi[k]);
  }
  node.first = right;
  node.count = 0;
}

void TriangleBvh::build_grid(const TriangleBvhOptions& options) {
  // Cell width from the mean triangle area (the edge of an equilateral triangle of that area),
  // grown until the cell count is within the cap.
  const std::size_t nt = face_.size();
  double area = 0.0;
  for (std::size_t s = 0; s < nt; ++s) {
    const double* t = &tri_[9 * s];
    area += 0.5 * Vec3(t[3], t[4], t[5]).cross(Vec3(t[6], t[7], t[8])).norm();
  }
  const Node& root = nodes_[0];
  double h =
      options.grid_cell_edges * std::sqrt(4.0 * area / (std::sqrt(3.0) * static_cast<double>(nt)));
  if (!(h > 0.0) || !std::isfinite(h)) return;
  auto cells_along = [&](int k) { return std::floor((root.hi[k] - root.lo[k]) / h) + 1.0; };
  const double max_cells = options.grid_max_cells_per_triangle * static_cast<double>(nt) + 64.0;
  while (cells_along(0) * cells_along(1) * cells_along(2) > max_cells) h *= 1.25;
  for (int k = 0; k < 3; ++k) {
    grid_lo_[k] = root.lo[k];
    grid_n_[k] = static_cast<std::int32_t>(cells_along(k));
  }
  grid_h_ = h;
  grid_inv_h_ = 1.0 / h;
  const std::size_t n_cells = static_cast<std::size_t>(grid_n_[0]) * grid_n_[1] * grid_n_[2];
  // Each triangle is listed in every cell its bounding box overlaps: count, prefix sums, fill in
  // slot order (lists ascending).
  auto for_cells = [&](std::size_t s, auto&& visit) {
    const double* box = &box_[6 * s];
    std::int32_t lo[3], hi[3];
    for (int k = 0; k < 3; ++k) {
      const double top = grid_n_[k] - 1.0;
      lo[k] = static_cast<std::int32_t>(
          std::clamp(std::floor((box[k] - grid_lo_[k]) * grid_inv_h_), 0.0, top));
      hi[k] = static_cast<std::int32_t>(
          std::clamp(std::floor((box[3 + k] - grid_lo_[k]) * grid_inv_h_), 0.0, top));
    }
    for (std::int32_t z = lo[2]; z <= hi[2]; ++z)
      for (std::int32_t y = lo[1]; y <= hi[1]; ++y)
        for (std::int32_t x = lo[0]; x <= hi[0]; ++x)
          visit((static_cast<std::size_t>(z) * grid_n_[1] + y) * grid_n_[0] + x);
  };
  reserve_huge(cell_start_, n_cells + 1);
  cell_start_.assign(n_cells + 1, 0);
  for (std::size_t s = 0; s < nt; ++s) for_cells(s, [&](std::size_t c) { ++cell_start_[c + 1]; });
  for (std::size_t c = 0; c < n_cells; ++c) cell_start_[c + 1] += cell_start_[c];
  reserve_huge(cell_slots_, static_cast<std::size_t>(cell_start_[n_cells]));
  cell_slots_.resize(static_cast<std::size_t>(cell_start_[n_cells]));
  std::vector<std::int32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t s = 0; s < nt; ++s)
    for_cells(s, [&](std::size_t c) { cell_slots_[fill[c]++] = static_cast<std::int32_t>(s); });
}

ClosestPoint TriangleBvh::closest_point(const Vec3& q, Index hint) const {
  const double px = q.x(), py = q.y(), pz = q.z();
  Hit best{std::numeric_limits<double>::infinity(), 0.0, 0.0, 0.0};
  std::int32_t best_slot = -1;
  if (hint >= 0 && hint < n_triangles()) {
    best = closest_on_triangle(px, py, pz, &tri_[9 * static_cast<std::size_t>(hint)]);
    best_slot = static_cast<std::int32_t>(hint);
  }
  auto answer = [&] {
    ClosestPoint out;
    out.squared_distance = best.d2;
    out.point = Vec3(best.x, best.y, best.z);
    out.slot = best_slot;
    out.face = face_[best_slot];
    return out;
  };
  if (!cell_start_.empty()) {
    // Scan q's cell. If the best distance is below q's distance to the cell's walls (less a
    // margin of 1e-9 cell for the rounding of the cell coordinates), every triangle closer than
    // it has a point inside the cell, so its box overlaps the cell and it was scanned: the answer
    // is exact without the tree. Otherwise the tree continues from this bound.
    const double t[3] = {(px - grid_lo_[0]) * grid_inv_h_, (py - grid_lo_[1]) * grid_inv_h_,
                         (pz - grid_lo_[2]) * grid_inv_h_};
    if (t[0] >= 0.0 && t[1] >= 0.0 && t[2] >= 0.0 && t[0] < grid_n_[0] && t[1] < grid_n_[1] &&
        t[2] < grid_n_[2]) {
      std::int32_t ix[3];
      double wall = 1.0;
      for (int k = 0; k < 3; ++k) {
        ix[k] = static_cast<std::int32_t>(t[k]);
        const double f = t[k] - ix[k];
        wall = std::min({wall, f, 1.0 - f});
      }
      const std::size_t c =
          (static_cast<std::size_t>(ix[2]) * grid_n_[1] + ix[1]) * grid_n_[0] + ix[0];
      for (std::int32_t i = cell_start_[c]; i < cell_start_[c + 1]; ++i) {
        const std::int32_t s = cell_slots_[i];
        if (s == best_slot) continue;
        const auto slot = static_cast<std::size_t>(s);
        if (box_squared_distance(&box_[6 * slot], px, py, pz) >= best.d2) continue;
        const Hit h = closest_on_triangle(px, py, pz, &tri_[9 * slot]);
        if (h.d2 < best.d2) {
          best = h;
          best_slot = s;
        }
      }
      const double margin = (wall - 1e-9) * grid_h_;
      if (best_slot >= 0 && margin > 0.0 && std::sqrt(best.d2) * (1.0 + 1e-9) < margin)
        return answer();
    }
  }
  auto box_d2 = [&](const Node& n) {
    const double dx = std::max(std::max(n.lo[0] - px, px - n.hi[0]), 0.0);
    const double dy = std::max(std::max(n.lo[1] - py, py - n.hi[1]), 0.0);
    const double dz = std::max(std::max(n.lo[2] - pz, pz - n.hi[2]), 0.0);
    return dx * dx + dy * dy + dz * dz;
  };
  // Median splits keep the depth at ⌈log2(#T / 4)⌉ + 1 ≤ 32, and each level pushes ≤ 1 entry.
  struct Entry {
    std::int32_t node;
    double d2;
  };
  Entry stack[64];
  int top = 0;
  stack[top++] = {0, box_d2(nodes_[0])};
  while (top > 0) {
    const Entry e = stack[--top];
    if (e.d2 >= best.d2) continue;
    const Node& n = nodes_[e.node];
    if (n.count > 0) {
      for (std::int32_t s = n.first; s < n.first + n.count; ++s) {
        if (s == best_slot) continue;
        const Hit h = closest_on_triangle(px, py, pz, &tri_[9 * static_cast<std::size_t>(s)]);
        if (h.d2 < best.d2) {
          best = h;
          best_slot = s;
        }
      }
      continue;
    }
    const std::int32_t l = e.node + 1, r = n.first;
    const double dl = box_d2(nodes_[l]), dr = box_d2(nodes_[r]);
    if (dl <= dr) {
      if (dr < best.d2) stack[top++] = {r, dr};
      if (dl < best.d2) stack[top++] = {l, dl};
    } else {
      if (dl < best.d2) stack[top++] = {l, dl};
      if (dr < best.d2) stack[top++] = {r, dr};
    }
  }
  return answer();
}

}  // namespace globe
