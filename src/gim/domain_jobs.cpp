#include "globe/gim/domain_jobs.h"

#include <stb_image_write.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "globe/core/atomic_file.h"
#include "globe/core/error.h"
#include "globe/core/timer.h"
#include "globe/gim/domain_grid.h"

namespace globe {

nlohmann::json domain_table2(int integration_n, const Progress& progress) {
  struct Row {
    std::string name;
    DomainType type;
    int split;
    bool procedural, optimized;
  };
  const Row rows[] = {{"tetra", DomainType::Tetrahedron, 4, true, true},
                      {"octa", DomainType::Octahedron, 4, true, true},
                      {"cube2", DomainType::Cube, 2, true, false},
                      {"cube4", DomainType::Cube, 4, true, true},
                      {"cube8", DomainType::Cube, 8, true, false},
                      {"flat-octa", DomainType::FlatOctahedron, 4, false, true}};
  nlohmann::json table = nlohmann::json::object(), timings = nlohmann::json::object();
  const int total = 5 * 6 + 4;
  int done = 0;
  for (const Row& r : rows) {
    for (int k = 0; k <= 6; ++k) {
      if (k == 0 && !r.optimized) continue;
      if (k > 0 && !r.procedural) continue;
      Stopwatch w;
      DomainMap map(r.type, {.kind = static_cast<DomainMapKind>(k), .cube_split = r.split});
      double e = domain_map_efficiency(map, integration_n);
      std::string key = domain_map_kind_name(map.kind());
      table[r.name][key] = std::round(e * 1e4) / 1e4;
      timings[r.name][key] = std::round(w.seconds() * 1e3) / 1e3;
      report_progress(progress, "table 2", double(++done) / total);
    }
  }
  return {{"table2", table}, {"seconds", timings}, {"integration_n", integration_n}};
}

namespace {

void write_obj(const std::string& path, const DomainTessellation& tess,
               const std::vector<Vec3>& sphere) {
  std::ostringstream out;
  out.precision(12);
  out << "# globe domains: " << domain_name(tess.type) << " n=" << tess.n
      << " mapped to the sphere\n";
  for (const Vec3& p : sphere) out << "v " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  for (const Face& t : tess.triangles)
    out << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
  write_string_atomically(path, out.str());
}

// ---- pictures (docs/images/domain-*.png): a tiny software rasterizer.
struct Canvas {
  int w, h;
  std::vector<unsigned char> rgb;
  Canvas(int w_, int h_) : w(w_), h(h_), rgb(size_t(w_) * h_ * 3, 255) {}
  void fill(Vec2 a, Vec2 b, Vec2 c, const Vec3& col) {
    int x0 = std::max(0, int(std::floor(std::min({a.x(), b.x(), c.x()}))));
    int x1 = std::min(w - 1, int(std::ceil(std::max({a.x(), b.x(), c.x()}))));
    int y0 = std::max(0, int(std::floor(std::min({a.y(), b.y(), c.y()}))));
    int y1 = std::min(h - 1, int(std::ceil(std::max({a.y(), b.y(), c.y()}))));
    double area = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
    if (std::abs(area) < 1e-12) return;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        Vec2 p(x + 0.5, y + 0.5);
        double u = ((b - p).x() * (c - p).y() - (b - p).y() * (c - p).x()) / area;
        double v = ((c - p).x() * (a - p).y() - (c - p).y() * (a - p).x()) / area;
        if (u < -1e-9 || v < -1e-9 || u + v > 1 + 1e-9) continue;
        put(x, y, col);
      }
  }
  void put(int x, int y, const Vec3& col) {
    if (x < 0 || y < 0 || x >= w || y >= h) return;
    for (int k = 0; k < 3; ++k)
      rgb[(size_t(y) * w + x) * 3 + k] =
          static_cast<unsigned char>(std::clamp(col[k], 0.0, 1.0) * 255 + 0.5);
  }
  void line(Vec2 a, Vec2 b, const Vec3& col) {
    int steps = int(std::ceil((b - a).norm())) + 1;
    for (int k = 0; k <= steps; ++k) {
      Vec2 p = a + (b - a) * (double(k) / steps);
      put(int(p.x()), int(p.y()), col);
    }
  }
};

Vec3 face_color(int k) {
  static const Vec3 pal[8] = {Vec3(0.95, 0.55, 0.45), Vec3(0.55, 0.8, 0.5),  Vec3(0.5, 0.65, 0.95),
                              Vec3(0.95, 0.85, 0.4),  Vec3(0.75, 0.55, 0.9), Vec3(0.45, 0.85, 0.85),
                              Vec3(0.9, 0.6, 0.8),    Vec3(0.7, 0.7, 0.6)};
  return pal[k % 8];
}

}  // namespace

void write_domain_picture(const std::filesystem::path& file, DomainType t, int n) {
  const int P = 420, pad = 20;
  Canvas cv(3 * P, P);
  DomainGrid g = make_domain_grid(t, n);
  std::vector<Face> tris = grid_triangles(g);
  DomainPolyhedron poly = domain_polyhedron(t, 4);
  std::vector<int> tri_face(tris.size());
  for (size_t k = 0; k < tris.size(); ++k) {
    Vec3 c = (g.points[tris[k][0]] + g.points[tris[k][1]] + g.points[tris[k][2]]) / 3;
    Vec3 bary;
    Index f = locate_on_polyhedron(poly, c, bary);
    tri_face[k] = t == DomainType::Cube ? f / 4 : f;
  }
  // Panel 1: the unfolded grid (cube: the 6 charts in a 3 × 2 block).
  auto grid_xy = [&](Index s) {
    int c = s / (g.width * g.height), r = s % (g.width * g.height);
    double i = r % g.width, j = r / g.width;
    if (t == DomainType::Tetrahedron) {
      double sc = (P - 2 * pad) / double(2 * n);
      return Vec2(pad + i * sc, P / 2.0 + (n / 2.0 - j) * sc);
    }
    if (t == DomainType::Cube) {
      double cell = (P - 2 * pad) / 3.0, sc = cell * 0.92 / n;
      return Vec2(pad + (c % 3) * cell + i * sc, P / 2.0 - cell + (c / 3) * cell + (n - j) * sc);
    }
    double sc = (P - 2 * pad) / double(2 * n);
    return Vec2(pad + i * sc, P - pad - j * sc);
  };
  for (size_t k = 0; k < tris.size(); ++k) {
    Vec2 a = grid_xy(tris[k][0]), b = grid_xy(tris[k][1]), c = grid_xy(tris[k][2]);
    if (t == DomainType::Tetrahedron) {
      // The last column wraps to column 0: draw it at column 2n.
      double right = pad + (P - 2 * pad);
      for (Vec2* v : {&a, &b, &c})
        if (std::max({a.x(), b.x(), c.x()}) - v->x() > (P - 2 * pad) / 2.0) v->x() = right;
    }
    cv.fill(a, b, c, face_color(tri_face[k]));
    cv.line(a, b, Vec3::Zero() * 0.3), cv.line(b, c, Vec3::Zero()), cv.line(c, a, Vec3::Zero());
  }
  // Panels 2 and 3: the samples on the sphere, gnomonic and optimized maps.
  const Vec3 view = Vec3(0.55, 0.45, 0.7).normalized();
  const Vec3 ex = Vec3(0, 0, 1).cross(view).normalized(), ey = view.cross(ex);
  for (int panel = 1; panel <= 2; ++panel) {
    DomainMap map(t, {.kind = panel == 1 ? DomainMapKind::Gnomonic : DomainMapKind::Optimized});
    std::vector<Vec3> s = grid_sphere_points(g, map);
    auto proj = [&](const Vec3& q) {
      return Vec2(panel * P + P / 2.0 + q.dot(ex) * (P / 2.0 - pad),
                  P / 2.0 - q.dot(ey) * (P / 2.0 - pad));
    };
    for (size_t k = 0; k < tris.size(); ++k) {
      const Vec3 &a = s[tris[k][0]], &b = s[tris[k][1]], &c = s[tris[k][2]];
      Vec3 nrm = (a + b + c).normalized();
      if (nrm.dot(view) <= 0) continue;
      double shade = 0.45 + 0.55 * nrm.dot(view);
      cv.fill(proj(a), proj(b), proj(c), face_color(tri_face[k]) * shade);
    }
    for (size_t k = 0; k < tris.size(); ++k)
      for (int e = 0; e < 3; ++e) {
        const Vec3 &a = s[tris[k][e]], &b = s[tris[k][(e + 1) % 3]];
        if ((a + b).dot(view) <= 0) continue;
        cv.line(proj(a), proj(b), Vec3(0.15, 0.15, 0.15));
      }
  }
  write_file_atomically(file, [&](const std::filesystem::path& tmp) {
    if (!stbi_write_png(tmp.c_str(), cv.w, cv.h, 3, cv.rgb.data(), cv.w * 3))
      throw_io_error(tmp.string() + ": cannot write PNG");
  });
}

MappedDomainResult write_mapped_domain(const std::filesystem::path& output, DomainType domain,
                                       int n, const DomainMapOptions& map_options) {
  const DomainMap map(domain, map_options);
  const DomainTessellation tess = tessellate_domain(domain, n);
  const std::vector<Vec3> sphere = map_tessellation(tess, map);
  write_obj(output.string(), tess, sphere);
  MappedDomainResult r;
  r.domain = domain;
  r.map = domain_map_kind_name(map_options.kind);
  r.n = n;
  r.vertices = tess.n_vertices();
  r.triangles = tess.triangles.size();
  r.efficiency = stretch_efficiency_d2s(tess, sphere);
  r.output = output.string();
  return r;
}

nlohmann::json MappedDomainResult::report() const {
  return {{"domain", domain_name(domain)},
          {"map", map},
          {"n", n},
          {"vertices", vertices},
          {"triangles", triangles},
          {"efficiency", efficiency},
          {"output", output}};
}

nlohmann::json make_domain_maps(const std::filesystem::path& dir,
                                const std::vector<DomainType>& domains,
                                const OptimizeDomainMapOptions& options, const Progress& progress) {
  nlohmann::json report = nlohmann::json::object();
  for (DomainType t : domains) {
    const OptimizeDomainMapResult r = optimize_domain_map(t, options, progress);
    const std::filesystem::path file = dir / (domain_name(t) + ".gdm");
    write_domain_map_file(file, t, options.n, r.sphere_points);
    report[domain_name(t)] = {
        {"file", file.string()},      {"n", options.n},
        {"efficiency", r.efficiency}, {"gnomonic_efficiency", r.start_efficiency},
        {"sweeps", r.total_sweeps},   {"seconds", r.seconds}};
  }
  return report;
}

}  // namespace globe
