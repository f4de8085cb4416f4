// The closed-form chord derivatives of the exact stretch integral (exact_stretch_derivatives.h),
// chained to tangent coordinates as the all-vertex Newton step uses them, against an independent
// Richardson-extrapolated central difference of the public face_stretch (which agree to 1e-11
// in the gradient and 3e-7 in the Hessian; bounds 1e-8, 1e-6), on ordinary faces,
// needles, caps and large faces.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "../../src/sphere/detail/exact_stretch_derivatives.h"
#include "../../src/sphere/detail/newton_assembly.h"
#include "../../src/sphere/detail/tangent_basis.h"
#include "globe/sphere/stretch.h"

namespace globe {
namespace {

using detail::Mat6;
using detail::Vec6;

struct Face {
  Vec3 p[3];  // mesh triangle
  Vec3 s[3];  // unit sphere points, positively oriented
  Vec3 u[3], w[3];
};

Face make_face(const std::array<Vec3, 3>& mesh, const std::array<Vec3, 3>& sphere) {
  Face f;
  for (int i = 0; i < 3; ++i) {
    f.p[i] = mesh[i];
    f.s[i] = sphere[i].normalized();
  }
  if (f.s[0].dot(f.s[1].cross(f.s[2])) < 0.0) std::swap(f.s[0], f.s[1]);
  for (int i = 0; i < 3; ++i) detail::tangent_basis(f.s[i], f.u[i], f.w[i]);
  return f;
}

double energy(const Face& f, const Vec6& x, const StretchOptions& o) {
  Vec3 q[3];
  for (int i = 0; i < 3; ++i)
    q[i] = (f.s[i] + x[2 * i] * f.u[i] + x[2 * i + 1] * f.w[i]).normalized();
  return face_stretch(f.p[0], f.p[1], f.p[2], q[0], q[1], q[2], o).energy;
}

// Central differences at step h (gradient, and Hessian from the four-point mixed stencil).
void differences(const Face& f, double h, const StretchOptions& o, Vec6& g, Mat6& H) {
  const double e0 = energy(f, Vec6::Zero(), o);
  for (int k = 0; k < 6; ++k) {
    const Vec6 dk = h * Vec6::Unit(k);
    const double ep = energy(f, dk, o), em = energy(f, -dk, o);
    g[k] = (ep - em) / (2.0 * h);
    H(k, k) = (ep - 2.0 * e0 + em) / (h * h);
    for (int l = k + 1; l < 6; ++l) {
      const Vec6 dl = h * Vec6::Unit(l);
      const double pp = energy(f, dk + dl, o), pm = energy(f, dk - dl, o);
      const double mp = energy(f, -dk + dl, o), mm = energy(f, -dk - dl, o);
      H(k, l) = H(l, k) = (pp - pm - mp + mm) / (4.0 * h * h);
    }
  }
}

// Richardson extrapolation of two steps: O(h⁴).
void reference(const Face& f, double h, const StretchOptions& o, Vec6& g, Mat6& H) {
  Vec6 g1, g2;
  Mat6 h1, h2;
  differences(f, h, o, g1, h1);
  differences(f, 0.5 * h, o, g2, h2);
  g = (4.0 * g2 - g1) / 3.0;
  H = (4.0 * h2 - h1) / 3.0;
}

// How far a corner moves before the face flips (the energy's pole), and the shortest chord.
double reach(const Face& f) {
  const Vec3* s = f.s;
  const double det = s[0].dot(s[1].cross(s[2]));
  const double arm =
      std::max({s[0].cross(s[1]).norm(), s[1].cross(s[2]).norm(), s[2].cross(s[0]).norm()});
  const double chord = std::min({(s[1] - s[0]).norm(), (s[2] - s[1]).norm(), (s[0] - s[2]).norm()});
  return std::min(det / arm, chord);
}

struct Check {
  double gradient_error, hessian_error;
};

Check check(const Face& f, const StretchOptions& o) {
  Vec6 g, g_ref;
  Mat6 H, H_ref;
  EXPECT_TRUE(detail::face_derivatives(f.p, f.s, f.u, f.w, 1.0, o, nullptr,
                                       detail::FaceDerivativeMethod::ClosedForm, g, H));
  reference(f, 2e-3 * reach(f), o, g_ref, H_ref);
  return {(g - g_ref).norm() / g_ref.norm(), (H - H_ref).norm() / H_ref.norm()};
}

const std::array<Vec3, 3> kMesh = {Vec3(0.0, 0.0, 0.0), Vec3(0.31, 0.02, 0.0),
                                   Vec3(0.12, 0.27, 0.05)};

std::array<Vec3, 3> needle(double apex_deg) {
  const double half = 0.2 * std::tan(0.5 * apex_deg * M_PI / 180.0);
  return {Vec3(1.0, -half, 0.0), Vec3(1.0, half, 0.0), Vec3(1.0, 0.0, 0.2)};
}

std::array<Vec3, 3> cap(double angle_deg) {  // the planar angle at the third corner
  const double height = 0.2 * std::tan(0.5 * (M_PI - angle_deg * M_PI / 180.0));
  return {Vec3(1.0, -0.2, 0.0), Vec3(1.0, 0.2, 0.0), Vec3(1.0, 0.0, height)};
}

TEST(StretchDerivatives, ClosedFormMatchesDifferencesOfFaceStretch) {
  const std::vector<std::array<Vec3, 3>> spheres = {
      {Vec3(1.0, 0.05, 0.0), Vec3(0.98, 0.25, 0.1), Vec3(0.9, 0.1, 0.3)},    // ordinary
      {Vec3(1.0, 0.0, 0.0), Vec3(1.0, 0.01, 0.0), Vec3(1.0, 0.004, 0.009)},  // small
      needle(5.0),
      needle(1.2),
      cap(115.0),
      cap(140.0),
      cap(160.0),
      {Vec3(1.0, 0.0, 0.0), Vec3(0.2, 1.0, 0.1), Vec3(0.3, 0.2, 1.0)},  // large
  };
  const StretchOptions o;
  for (const auto& sphere : spheres) {
    const Check c = check(make_face(kMesh, sphere), o);
    EXPECT_LT(c.gradient_error, 1e-8);
    EXPECT_LT(c.hessian_error, 1e-6);
  }
}

// A needle on the mesh side too, and the mesh triangle of a cap, on random sphere triangles.
TEST(StretchDerivatives, ClosedFormMatchesDifferencesOnRandomFaces) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  auto random_point = [&] { return Vec3(unit(rng), unit(rng), unit(rng)); };
  const StretchOptions o;
  int checked = 0;
  for (int n = 0; n < 40; ++n) {
    const Vec3 centre = random_point().normalized();
    const double size = n % 2 ? 0.05 : 0.4;
    std::array<Vec3, 3> sphere, mesh;
    for (int i = 0; i < 3; ++i) {
      sphere[i] = centre + size * random_point();
      mesh[i] = random_point();
    }
    if (n % 5 == 0) mesh[2] = 0.5 * (mesh[0] + mesh[1]) + 0.02 * random_point();  // mesh needle
    const Face f = make_face(mesh, sphere);
    if (!(reach(f) > 1e-3)) continue;  // nearly flat or flipped: its differences mean nothing
    const Check c = check(f, o);
    EXPECT_LT(c.gradient_error, 1e-8) << "face " << n;
    EXPECT_LT(c.hessian_error, 1e-6) << "face " << n;
    ++checked;
  }
  EXPECT_GE(checked, 30);
}

// Slivers of 0.01°, 0.1° and 1° on the mesh side against the same on the sphere side (the test
// mesh "sliver_soup" has 0.01° angles): the closed form stays as accurate as on ordinary faces.
TEST(StretchDerivatives, ClosedFormMatchesDifferencesOnSlivers) {
  const StretchOptions o;
  for (const double mesh_deg : {0.01, 0.1, 1.0})
    for (const double sphere_deg : {0.01, 0.1, 1.0}) {
      const double half = 0.2 * std::tan(0.5 * mesh_deg * M_PI / 180.0);
      const std::array<Vec3, 3> mesh = {Vec3(0.0, -half, 0.0), Vec3(0.0, half, 0.0),
                                        Vec3(0.2, 0.0, 0.0)};
      const Check c = check(make_face(mesh, needle(sphere_deg)), o);
      EXPECT_LT(c.gradient_error, 1e-8) << mesh_deg << "° mesh, " << sphere_deg << "° sphere";
      EXPECT_LT(c.hessian_error, 1e-6) << mesh_deg << "° mesh, " << sphere_deg << "° sphere";
    }
}

// The closed form's energy is face_stretch's, with and without the regularizer and for another
// power (the jets' general power path).
TEST(StretchDerivatives, EnergyIsFaceStretchs) {
  const Face f = make_face(kMesh, needle(5.0));
  for (const double power : {6.0, 4.0}) {
    for (const double eps : {1e-4, 0.0}) {
      StretchOptions o;
      o.regularizer_power = power;
      o.regularizer_epsilon = eps;
      detail::ChordEnergyDerivatives d;
      ASSERT_TRUE(detail::exact_chord_derivatives(detail::mesh_triangle(f.p[0], f.p[1], f.p[2]),
                                                  f.s[0], f.s[1], f.s[2], o, d));
      const double e = face_stretch(f.p[0], f.p[1], f.p[2], f.s[0], f.s[1], f.s[2], o).energy;
      EXPECT_NEAR(d.energy, e, 1e-12 * e);
      const Check c = check(f, o);
      EXPECT_LT(c.gradient_error, 1e-8);
      EXPECT_LT(c.hessian_error, 1e-6);
    }
  }
}

}  // namespace
}  // namespace globe
