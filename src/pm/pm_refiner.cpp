// PmRefiner: applies and undoes vsplit records on a face list + per-vertex incident-face lists
// (paper §3.5 traverses the progressive mesh coarse to fine, inserting one vertex per vsplit).
#include <algorithm>
#include <string>

#include "globe/core/error.h"
#include "globe/pm/progressive_mesh.h"
#include "pm/detail/topology_check.h"

namespace globe {
namespace {

inline int slot_of(const Face& f, Index v) {
  return f[0] == v ? 0 : (f[1] == v ? 1 : 2);
}

[[noreturn]] void corrupt(Index i, const std::string& why) {
  throw_invalid_input("progressive mesh: vsplit " + std::to_string(i) + " " + why +
                      " (corrupt progressive mesh)");
}

void erase_value(std::vector<Index>& list, Index value) {
  auto it = std::find(list.begin(), list.end(), value);
  if (it == list.end()) return;
  *it = list.back();
  list.pop_back();
}

}  // namespace

PmRefiner::PmRefiner(const ProgressiveMesh& pm) : pm_(&pm), n_vertices_(pm.n_base_vertices()) {
  const Index nb = pm.n_base_vertices();
  if (nb < 4 || pm.base.n_faces() != 2 * nb - 4)
    throw_invalid_input("progressive mesh: base has " + std::to_string(nb) + " vertices and " +
                        std::to_string(pm.base.n_faces()) +
                        " faces; a closed genus-0 base needs V >= 4 and F = 2V - 4");
  faces_.resize(pm.n_faces());
  vertex_faces_.resize(pm.n_vertices());
  for (Index f = 0; f < pm.base.n_faces(); ++f) {
    const Face& t = pm.base.faces[f];
    for (Index v : t)
      if (v < 0 || v >= nb)
        throw_invalid_input("progressive mesh: base face " + std::to_string(f) +
                            " has vertex index " + std::to_string(v) + " out of range");
    faces_[f] = t;
    for (Index v : t) vertex_faces_[v].push_back(f);
  }
}

bool PmRefiner::refine() {
  const Index i = n_applied();
  if (i >= pm_->n_vsplits()) return false;
  const Vsplit& s = pm_->vsplits[i];
  const Index vs = s.vs, vl = s.vl, vr = s.vr;
  const Index vt = n_vertices_;
  if (vs < 0 || vl < 0 || vr < 0 || vs >= vt || vl >= vt || vr >= vt || vs == vl || vs == vr ||
      vl == vr)
    corrupt(i, "has vertex ids out of range or repeated");
  const Index fl = pm_->base.n_faces() + 2 * i;
  const Index fr = fl + 1;
  std::vector<Index>& around = vertex_faces_[vs];
  std::vector<Index>& moved = vertex_faces_[vt];
  // Walk CCW around vs from the face (vs, vr, .) to the face (vs, ., vl), moving each face to vt.
  auto find_after = [&](Index b) -> std::size_t {
    for (std::size_t k = 0; k < around.size(); ++k) {
      const Face& t = faces_[around[k]];
      if (t[(slot_of(t, vs) + 1) % 3] == b) return k;
    }
    return around.size();
  };
  std::size_t k = find_after(vr);
  const std::size_t limit = around.size();
  for (std::size_t steps = 0;; ++steps) {
    if (k == around.size() || steps >= limit)
      corrupt(i, "does not match the mesh (vl, vr not neighbours of vs in order)");
    const Index g = around[k];
    Face& t = faces_[g];
    const int slot = slot_of(t, vs);
    const Index last = t[(slot + 2) % 3];
    t[slot] = vt;
    around[k] = around.back();
    around.pop_back();
    moved.push_back(g);
    if (last == vl) break;
    k = find_after(last);
  }
  if (around.empty()) corrupt(i, "leaves vertex vs with valence < 3");
  faces_[fl] = {vs, vt, vl};
  faces_[fr] = {vt, vs, vr};
  around.push_back(fl);
  around.push_back(fr);
  moved.push_back(fl);
  moved.push_back(fr);
  vertex_faces_[vl].push_back(fl);
  vertex_faces_[vr].push_back(fr);
  ++n_vertices_;
  return true;
}

bool PmRefiner::coarsen() {
  const Index i = n_applied() - 1;
  if (i < 0) return false;
  const Vsplit& s = pm_->vsplits[i];
  const Index vt = n_vertices_ - 1;
  const Index fl = pm_->base.n_faces() + 2 * i;
  const Index fr = fl + 1;
  erase_value(vertex_faces_[s.vs], fl);
  erase_value(vertex_faces_[s.vs], fr);
  erase_value(vertex_faces_[s.vl], fl);
  erase_value(vertex_faces_[s.vr], fr);
  std::vector<Index>& around = vertex_faces_[s.vs];
  for (Index g : vertex_faces_[vt]) {
    if (g == fl || g == fr) continue;
    Face& t = faces_[g];
    t[slot_of(t, vt)] = s.vs;
    around.push_back(g);
  }
  vertex_faces_[vt].clear();
  --n_vertices_;
  return true;
}

void PmRefiner::set_n_vertices(Index n_vertices) {
  n_vertices = std::clamp(n_vertices, pm_->n_base_vertices(), pm_->n_vertices());
  while (n_vertices_ < n_vertices) refine();
  while (n_vertices_ > n_vertices) coarsen();
}

std::vector<Index> PmRefiner::ring(Index v) const {
  std::vector<Index> out;
  const auto& around = vertex_faces_[v];
  if (around.empty()) return out;
  out.reserve(around.size());
  const Face& t0 = faces_[around[0]];
  const Index first = t0[(slot_of(t0, v) + 1) % 3];
  Index b = first;
  for (std::size_t steps = 0; steps < around.size(); ++steps) {
    out.push_back(b);
    Index next = -1;
    for (Index g : around) {
      const Face& t = faces_[g];
      const int k = slot_of(t, v);
      if (t[(k + 1) % 3] == b) {
        next = t[(k + 2) % 3];
        break;
      }
    }
    if (next < 0 || next == first) break;
    b = next;
  }
  return out;
}

const Vec3& PmRefiner::position(Index v) const {
  const Index nb = pm_->n_base_vertices();
  return v < nb ? pm_->base.positions[v] : pm_->vsplits[v - nb].position;
}

Mesh PmRefiner::mesh() const {
  const ProgressiveMesh& pm = *pm_;
  const Index nb = pm.n_base_vertices();
  const Index n = n_vertices_;
  Mesh out;
  out.name = pm.base.name;
  out.positions.resize(n);
  for (Index v = 0; v < n; ++v) out.positions[v] = position(v);
  out.faces.assign(faces_.begin(), faces_.begin() + n_faces());
  auto attribute = [&](const auto& base, const auto& split, auto& dst) {
    if (base.empty()) return;
    dst.resize(n);
    for (Index v = 0; v < n; ++v) dst[v] = v < nb ? base[v] : split[v - nb];
  };
  attribute(pm.base.normals, pm.vsplit_normals, out.normals);
  attribute(pm.base.colors, pm.vsplit_colors, out.colors);
  attribute(pm.base.texcoords, pm.vsplit_texcoords, out.texcoords);
  if (!pm.hole_faces.empty())
    out.hole_faces.assign(pm.hole_faces.begin(), pm.hole_faces.begin() + n_faces());
  return out;
}

Mesh expand_progressive_mesh(const ProgressiveMesh& pm, Index n_vertices) {
  PmRefiner refiner(pm);
  if (n_vertices < 0) n_vertices = pm.n_vertices();
  refiner.set_n_vertices(n_vertices);
  Mesh pm_order = refiner.mesh();
  if (refiner.n_vertices() < pm.n_vertices()) return pm_order;
  // Full expansion: back to the input's vertex order, face order and corner order.
  const Index nv = pm.n_vertices(), nf = pm.n_faces();
  Mesh out;
  out.name = pm_order.name;
  out.positions.resize(nv);
  for (Index v = 0; v < nv; ++v) out.positions[pm.vertex_to_input[v]] = pm_order.positions[v];
  auto permute = [&](const auto& src, auto& dst) {
    if (src.empty()) return;
    dst.resize(nv);
    for (Index v = 0; v < nv; ++v) dst[pm.vertex_to_input[v]] = src[v];
  };
  permute(pm_order.normals, out.normals);
  permute(pm_order.colors, out.colors);
  permute(pm_order.texcoords, out.texcoords);
  out.faces.resize(nf);
  for (Index f = 0; f < nf; ++f) {
    const Face& t = pm_order.faces[f];
    const int r = pm.face_rotation[f];
    out.faces[pm.face_to_input[f]] = {pm.vertex_to_input[t[r % 3]],
                                      pm.vertex_to_input[t[(r + 1) % 3]],
                                      pm.vertex_to_input[t[(r + 2) % 3]]};
  }
  if (!pm_order.hole_faces.empty()) {
    out.hole_faces.resize(nf);
    for (Index f = 0; f < nf; ++f) out.hole_faces[pm.face_to_input[f]] = pm_order.hole_faces[f];
  }
  return out;
}

void validate_progressive_mesh(const ProgressiveMesh& pm) {
  auto fail = [](const std::string& why) { throw_invalid_input("progressive mesh: " + why); };
  const Index nb = pm.n_base_vertices();
  const Index nv = pm.n_vertices(), nf = pm.n_faces(), ns = pm.n_vsplits();
  if (nb < 4 || pm.base.n_faces() != 2 * nb - 4)
    fail("base has " + std::to_string(nb) + " vertices and " + std::to_string(pm.base.n_faces()) +
         " faces (needs V >= 4, F = 2V - 4)");
  auto check_attr = [&](std::size_t base_n, std::size_t split_n, const char* what) {
    if (base_n == 0 && split_n == 0) return;
    if (base_n != static_cast<std::size_t>(nb) || split_n != static_cast<std::size_t>(ns))
      fail(std::string(what) + " arrays have the wrong size (base " + std::to_string(base_n) +
           ", vsplits " + std::to_string(split_n) + ")");
  };
  if (pm.base.positions.size() != static_cast<std::size_t>(nb)) fail("base positions size");
  check_attr(pm.base.normals.size(), pm.vsplit_normals.size(), "normals");
  check_attr(pm.base.colors.size(), pm.vsplit_colors.size(), "colors");
  check_attr(pm.base.texcoords.size(), pm.vsplit_texcoords.size(), "texcoords");
  if (!pm.hole_faces.empty() && pm.hole_faces.size() != static_cast<std::size_t>(nf))
    fail("hole_faces has the wrong size");
  if (pm.vertex_to_input.size() != static_cast<std::size_t>(nv) ||
      pm.face_to_input.size() != static_cast<std::size_t>(nf) ||
      pm.face_rotation.size() != static_cast<std::size_t>(nf))
    fail("vertex_to_input / face_to_input / face_rotation have the wrong size");
  auto check_permutation = [&](const std::vector<Index>& map, const char* what) {
    std::vector<std::uint8_t> seen(map.size(), 0);
    for (Index x : map) {
      if (x < 0 || x >= static_cast<Index>(map.size()) || seen[x])
        fail(std::string(what) + " is not a permutation");
      seen[x] = 1;
    }
  };
  check_permutation(pm.vertex_to_input, "vertex_to_input");
  check_permutation(pm.face_to_input, "face_to_input");
  for (std::uint8_t r : pm.face_rotation)
    if (r > 2) fail("face_rotation has a value > 2");
  for (const Vec3& p : pm.base.positions)
    if (!p.allFinite()) fail("base position is NaN or Inf");
  for (const Vsplit& s : pm.vsplits)
    if (!s.position.allFinite()) fail("vsplit position is NaN or Inf");
  detail::require_closed_genus0(pm.base);
  PmRefiner refiner(pm);
  while (refiner.refine()) {
  }
}

}  // namespace globe
