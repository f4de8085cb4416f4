// Internal: face_stretch with its discrete choices frozen. The numerical integration of §3.4
// picks which edge to split (the longest) and how deep to subdivide (by chord length); both
// jump when a triangle is perturbed across a tie, and a finite difference across such a jump is
// garbage. Derivatives are therefore taken of a fixed quadrature: the plan made at the
// unperturbed point (its split edge, and each half subdivided uniformly to the deepest level
// the adaptive rule used there).
#pragma once

#include "globe/sphere/stretch.h"

namespace globe::detail {

struct FaceStretchPlan {
  int split_edge = 0;  // corners (e, e+1) are split from corner e+2 (mod 3)
  bool split = true;
  int depth[2] = {0, 0};  // uniform subdivision depth of each half (depth[0] if not split)
  // The split's foot left the split edge: false = infinite energy, true = its limit at the
  // edge's end (one half is the whole triangle), which keeps the energy continuous.
  bool continuous = false;
};

// What face_stretch needs of the mesh triangle (scaled positions p0, p1, p2): computed once per
// face and reused by the many evaluations of a Hessian, a vertex visit or a line search.
struct MeshTriangleData {
  double l01, l12, l20;  // squared edge lengths
  double area;
};

MeshTriangleData mesh_triangle(const Vec3& p0, const Vec3& p1, const Vec3& p2);

// face_stretch(p0, p1, p2, a, b, c, ...) with the mesh triangle precomputed (same result).
FaceStretch face_stretch(const MeshTriangleData& m, const Vec3& a, const Vec3& b, const Vec3& c,
                         const StretchOptions& options, const FaceMetric* metric = nullptr);

FaceStretchPlan plan_face_stretch(const MeshTriangleData& m, const Vec3& a, const Vec3& b,
                                  const Vec3& c, const StretchOptions& options,
                                  const FaceMetric* metric = nullptr);

FaceStretch face_stretch_planned(const MeshTriangleData& m, const Vec3& a, const Vec3& b,
                                 const Vec3& c, const StretchOptions& options,
                                 const FaceMetric* metric, const FaceStretchPlan& plan);

}  // namespace globe::detail
