// make_large_mesh: builds a large closed mesh for scale tests (issue 6, "a 2-million-face closed
// mesh") by Loop (or midpoint) 1-to-4 subdivision of a shipped model, followed by splitting the
// longest edges until an exact face count is reached. The result stays a closed, consistently
// oriented genus-0 manifold when the input is one.
//
//   make_large_mesh IN OUT [--faces N (default 2000000)] [--midpoint]
//
// Uniform levels are applied while the face count stays ≤ N; the remaining faces come from
// splitting the longest edges at their midpoints (each split adds 2 faces; no face is split twice
// in that pass, so at most ×2 more faces can come from it).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "globe/core/error.h"
#include "globe/core/timer.h"
#include "globe/mesh/io.h"

namespace {

using globe::Face;
using globe::Index;
using globe::Mesh;
using globe::Vec3;

struct EdgeEntry {
  std::uint64_t key;  // (min << 32) | max
  Index face;
  int corner;  // edge from corner to corner + 1
  bool operator<(const EdgeEntry& o) const {
    return key != o.key ? key < o.key : (face != o.face ? face < o.face : corner < o.corner);
  }
};

std::uint64_t edge_key(Index a, Index b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
}

// Sorted half-edge table; throws unless every edge has exactly two faces.
std::vector<EdgeEntry> edge_table(const Mesh& mesh) {
  std::vector<EdgeEntry> table;
  table.reserve(3 * mesh.faces.size());
  for (Index f = 0; f < mesh.n_faces(); ++f)
    for (int c = 0; c < 3; ++c)
      table.push_back({edge_key(mesh.faces[f][c], mesh.faces[f][(c + 1) % 3]), f, c});
  std::sort(table.begin(), table.end());
  for (std::size_t i = 0; i < table.size(); i += 2)
    if (i + 1 >= table.size() || table[i].key != table[i + 1].key ||
        (i + 2 < table.size() && table[i + 2].key == table[i].key))
      globe::throw_invalid_input(mesh.name + ": not a closed edge-manifold mesh (edge " +
                                 std::to_string(table[i].key >> 32) + "-" +
                                 std::to_string(table[i].key & 0xffffffffu) +
                                 "); subdivide only closed meshes");
  return table;
}

Mesh subdivide(const Mesh& in, bool loop) {
  const auto table = edge_table(in);
  const Index nv = in.n_vertices();
  const std::size_t ne = table.size() / 2;
  Mesh out;
  out.name = in.name;
  out.positions.resize(nv + ne);
  // Face corner edge -> new vertex.
  std::vector<Index> corner_vertex(3 * in.faces.size());
  std::vector<Vec3> ring_sum(nv, Vec3::Zero());
  std::vector<int> valence(nv, 0);
  for (std::size_t e = 0; e < ne; ++e) {
    const EdgeEntry& h0 = table[2 * e];
    const EdgeEntry& h1 = table[2 * e + 1];
    const Index a = static_cast<Index>(h0.key >> 32), b = static_cast<Index>(h0.key & 0xffffffffu);
    const Index c = in.faces[h0.face][(h0.corner + 2) % 3];
    const Index d = in.faces[h1.face][(h1.corner + 2) % 3];
    const Vec3 &pa = in.positions[a], &pb = in.positions[b];
    out.positions[nv + e] =
        loop ? Vec3(0.375 * (pa + pb) + 0.125 * (in.positions[c] + in.positions[d]))
             : Vec3(0.5 * (pa + pb));
    corner_vertex[3 * h0.face + h0.corner] = corner_vertex[3 * h1.face + h1.corner] =
        nv + static_cast<Index>(e);
    ring_sum[a] += pb;
    ring_sum[b] += pa;
    ++valence[a];
    ++valence[b];
  }
  for (Index v = 0; v < nv; ++v) {
    if (!loop || valence[v] == 0) {
      out.positions[v] = in.positions[v];
      continue;
    }
    const double n = valence[v];
    const double t = 0.375 + 0.25 * std::cos(2.0 * 3.14159265358979323846 / n);
    const double beta = (0.625 - t * t) / n;
    out.positions[v] = (1.0 - n * beta) * in.positions[v] + beta * ring_sum[v];
  }
  out.faces.reserve(4 * in.faces.size());
  for (Index f = 0; f < in.n_faces(); ++f) {
    const auto [a, b, c] = in.faces[f];
    const Index ab = corner_vertex[3 * f], bc = corner_vertex[3 * f + 1],
                ca = corner_vertex[3 * f + 2];
    out.faces.push_back({a, ab, ca});
    out.faces.push_back({b, bc, ab});
    out.faces.push_back({c, ca, bc});
    out.faces.push_back({ab, bc, ca});
  }
  return out;
}

// Splits the longest edges (no face touched twice) until `target` faces or no candidate is left.
void split_longest_edges(Mesh& mesh, std::size_t target) {
  const auto table = edge_table(mesh);
  std::vector<std::pair<double, std::size_t>> order;  // (−length², edge)
  order.reserve(table.size() / 2);
  for (std::size_t e = 0; 2 * e < table.size(); ++e) {
    const Index a = static_cast<Index>(table[2 * e].key >> 32),
                b = static_cast<Index>(table[2 * e].key & 0xffffffffu);
    order.emplace_back(-(mesh.positions[a] - mesh.positions[b]).squaredNorm(), e);
  }
  std::sort(order.begin(), order.end());
  std::vector<char> touched(mesh.faces.size(), 0);
  for (const auto& [neg_len, e] : order) {
    if (mesh.faces.size() + 2 > target) break;
    const EdgeEntry& h0 = table[2 * e];
    const EdgeEntry& h1 = table[2 * e + 1];
    if (touched[h0.face] || touched[h1.face]) continue;
    touched[h0.face] = touched[h1.face] = 1;
    const Face f0 = mesh.faces[h0.face], f1 = mesh.faces[h1.face];
    const Index a = f0[h0.corner], b = f0[(h0.corner + 1) % 3], c = f0[(h0.corner + 2) % 3];
    const Index d = f1[(h1.corner + 2) % 3];  // f1 runs b -> a -> d
    const Index m = mesh.n_vertices();
    mesh.positions.push_back(0.5 * (mesh.positions[a] + mesh.positions[b]));
    mesh.faces[h0.face] = {a, m, c};
    mesh.faces.push_back({m, b, c});
    mesh.faces[h1.face] = {b, m, d};
    mesh.faces.push_back({m, a, d});
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::vector<std::string> positional;
    std::size_t target = 2000000;
    bool loop = true;
    for (int i = 1; i < argc; ++i) {
      if (!std::strcmp(argv[i], "--faces") && i + 1 < argc)
        target = std::stoull(argv[++i]);
      else if (!std::strcmp(argv[i], "--midpoint"))
        loop = false;
      else if (argv[i][0] == '-')
        throw std::invalid_argument(std::string("unknown option ") + argv[i]);
      else
        positional.emplace_back(argv[i]);
    }
    if (positional.size() != 2) {
      std::fprintf(stderr, "usage: make_large_mesh IN OUT [--faces N] [--midpoint]\n");
      return 2;
    }
    globe::Stopwatch watch;
    Mesh mesh = globe::read_mesh(positional[0]);
    int levels = 0;
    while (4 * mesh.faces.size() <= target) {
      mesh = subdivide(mesh, loop);
      ++levels;
    }
    const std::size_t before = mesh.faces.size();
    split_longest_edges(mesh, target);
    globe::write_mesh(mesh, positional[1]);
    std::printf("%s: %d %s levels, %zu faces after them, %zu edge splits -> V=%d F=%d (%.1f s)\n",
                positional[1].c_str(), levels, loop ? "Loop" : "midpoint", before,
                (mesh.faces.size() - before) / 2, mesh.n_vertices(), mesh.n_faces(),
                watch.seconds());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_large_mesh: %s\n", e.what());
    return 1;
  }
}
