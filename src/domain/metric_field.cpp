#include "globe/domain/metric_field.h"

#include <Eigen/Dense>
#include <cmath>
#include <optional>
#include <string>

#include "globe/core/error.h"
#include "globe/core/spherical.h"
#include "globe/sphere/locate.h"

namespace globe {

struct DomainMetricField::Data {
  int n = 0;
  double scale = 1.0;
  std::vector<Vec3> sphere;    // #V
  std::vector<Face> faces;     // #T
  std::vector<Mat3> T_face;    // #T
  std::vector<Mat3> T_vertex;  // #V (smooth only)
  bool smooth = true;
  bool fill_normal = false;
  std::optional<SphereLocator> locator;
};

namespace {

Mat3 project_tangent(const Mat3& T, const Vec3& s) {
  const Mat3 P = Mat3::Identity() - s * s.transpose();
  const Mat3 out = P * T * P;
  return 0.5 * (out + out.transpose());
}

}  // namespace

double tangent_determinant(const Mat3& T) {
  const double tr = T.trace();
  return 0.5 * (tr * tr - (T * T).trace());
}

DomainMetricField::DomainMetricField(const DomainMap& map,
                                     const DomainMetricFieldOptions& options) {
  int n = options.n;
  if (n == 0) n = map.stored_n() > 0 ? map.stored_n() : 64;
  if (n < 1 || n > 1024)
    throw_invalid_input("domain metric field: n must be in [1, 1024] (got " + std::to_string(n) +
                        ")");
  auto d = std::make_shared<Data>();
  d->n = n;
  d->smooth = options.smooth;
  d->fill_normal = options.fill_normal;
  const DomainTessellation tess = tessellate_domain(map.type(), n);
  d->sphere = map_tessellation(tess, map);
  d->faces = tess.triangles;
  const auto nt = static_cast<Index>(tess.triangles.size());

  double raw_area = 0.0;
  for (const auto& L : tess.layout) {
    const Vec2 e1 = L[1] - L[0], e2 = L[2] - L[0];
    raw_area += 0.5 * std::abs(e1.x() * e2.y() - e1.y() * e2.x());
  }
  if (!(raw_area > 0.0))
    throw_invalid_input("domain metric field: the " + domain_name(map.type()) +
                        " tessellation has zero area");
  d->scale = std::sqrt(kFourPi / raw_area);

  d->T_face.resize(nt);
  std::vector<double> face_area(nt, 0.0);
  for (Index t = 0; t < nt; ++t) {
    const Face& f = tess.triangles[t];
    const Vec3& a = d->sphere[f[0]];
    const Vec3& b = d->sphere[f[1]];
    const Vec3& c = d->sphere[f[2]];
    const auto& L = tess.layout[t];
    Eigen::Matrix2d Q;
    Q.col(0) = (L[1] - L[0]) * d->scale;
    Q.col(1) = (L[2] - L[0]) * d->scale;
    const double area_d = 0.5 * std::abs(Q.determinant());
    const double area_s = spherical_triangle_area(a, b, c);
    Eigen::Matrix<double, 3, 2> E;
    E.col(0) = b - a;
    E.col(1) = c - a;
    const Vec3 centre = (a + b + c).normalized();
    const Mat3 P = Mat3::Identity() - centre * centre.transpose();
    // K of the chord map, seen in the tangent plane at the centroid; only its shape is used,
    // the scale comes from the exact spherical area (so ∫ 1/√det T dA_S = Σ A_D = 4π).
    const Eigen::Matrix<double, 3, 2> K = P * E * Q.inverse();
    const double det_k = std::sqrt(std::max(0.0, (K.transpose() * K).determinant()));
    if (!(area_s > 0.0) || !(area_d > 0.0) || !(det_k > 0.0))
      throw_invalid_input("domain metric field: triangle " + std::to_string(t) + " of the " +
                          domain_name(map.type()) + " n=" + std::to_string(n) +
                          " tessellation is degenerate or inverted on the sphere; the D->S map "
                          "must be an embedding");
    const double alpha2 = (area_s / area_d) / det_k;
    const Mat3 T = alpha2 * (K * K.transpose());
    d->T_face[t] = 0.5 * (T + T.transpose());
    face_area[t] = area_s;
  }
  if (d->smooth) {
    d->T_vertex.assign(d->sphere.size(), Mat3::Zero());
    std::vector<double> w(d->sphere.size(), 0.0);
    for (Index t = 0; t < nt; ++t)
      for (Index v : tess.triangles[t]) {
        d->T_vertex[v] += face_area[t] * d->T_face[t];
        w[v] += face_area[t];
      }
    for (std::size_t v = 0; v < w.size(); ++v)
      if (w[v] > 0.0) d->T_vertex[v] /= w[v];
  }
  d->locator.emplace(d->sphere, d->faces);
  data_ = std::move(d);
}

Mat3 DomainMetricField::operator()(const Vec3& s) const {
  const double len = s.norm();
  const Vec3 p = len > 0.0 ? Vec3(s / len) : Vec3(Vec3::UnitZ());
  const SphereLocation loc = data_->locator->locate(p);
  Mat3 T;
  if (!data_->smooth) {
    T = project_tangent(data_->T_face[loc.face], p);
  } else {
    const Face& f = data_->faces[loc.face];
    T = project_tangent(loc.bary[0] * data_->T_vertex[f[0]] + loc.bary[1] * data_->T_vertex[f[1]] +
                            loc.bary[2] * data_->T_vertex[f[2]],
                        p);
  }
  if (data_->fill_normal)
    T += std::sqrt(std::max(0.0, tangent_determinant(T))) * (p * p.transpose());
  return T;
}

Index DomainMetricField::n_triangles() const {
  return static_cast<Index>(data_->faces.size());
}
int DomainMetricField::n() const {
  return data_->n;
}
double DomainMetricField::domain_scale() const {
  return data_->scale;
}

}  // namespace globe
