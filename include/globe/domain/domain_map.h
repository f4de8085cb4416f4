// Domain → sphere parametrizations D → S (Praun & Hoppe 2003 §4.2, Table 2): procedural maps (a
// spherical triangle map per domain face, cube faces split into 2, 4 or 8 triangles) and
// stretch-optimized maps precomputed once (scripts/make-domain-maps → data/domain_maps/, compiled
// into the library at build time so an installed globe needs no data files) on the
// n_store-tessellation and sampled for any n by locating the domain point in the stored
// tessellation, interpolating the three sphere points barycentrically and renormalizing (i.e. a
// gnomonic map inside each stored triangle). Stretch is measured D → S, integrated over the sphere.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "globe/core/progress.h"
#include "globe/core/types.h"
#include "globe/domain/domain.h"
#include "globe/domain/triangle_maps.h"

namespace globe {

enum class DomainMapKind {
  Optimized,
  Gnomonic,
  TwoSlerp,
  ArvoTurk,
  BussFillmore,
  Area,
  Subdivision
};

/// Parses "optimized" or a triangle map name ("gnomonic", "2-slerp", ...).
/// Throws globe::Error(InvalidInput) naming the accepted values otherwise.
DomainMapKind parse_domain_map_kind(std::string_view name);
std::string domain_map_kind_name(DomainMapKind kind);

struct DomainMapOptions {
  DomainMapKind kind = DomainMapKind::Optimized;  ///< which D → S map
  int cube_split = 4;  ///< cube, procedural maps only: 2, 4 or 8 triangles per cube face
  /// Optimized only: a directory with <domain>.gdm files (e.g. maps made with
  /// `globe domains --make-maps DIR`); empty = the maps compiled into the library.
  std::filesystem::path data_dir = {};
};

/// A D → S map, ready to evaluate (Optimized loads its data once at construction).
/// Flat octahedron: only Optimized differs from the octahedron; procedural kinds use the
/// octahedron's faces (the flat metric only changes the stretch).
class DomainMap {
 public:
  /// Throws globe::Error(IoError) if an optimized map file is missing or corrupt,
  /// globe::Error(InvalidInput) for a bad cube_split.
  DomainMap(DomainType type, const DomainMapOptions& options = {});
  /// Wraps an explicit stored map: sphere points (#V unit vectors) of the vertices of `tess`.
  DomainMap(const DomainTessellation& tess, std::vector<Vec3> sphere_points);

  DomainType type() const { return type_; }
  DomainMapKind kind() const { return kind_; }
  /// D → S: unit vector of domain point p (p on the polyhedron surface).
  Vec3 to_sphere(const Vec3& p) const;
  /// S → D: the domain point mapping to unit vector q (inverse; to ~1e-12).
  Vec3 to_domain(const Vec3& q) const;
  /// Procedural maps: the polyhedron face containing p (the face whose triangle map applies).
  Index face_of(const Vec3& p) const;
  /// Procedural maps: D → S with the triangle map of polyhedron `face` (p on or near that face;
  /// barycentrics clamped). Only differs from to_sphere on edges of the non-C⁰ Area map.
  Vec3 to_sphere_on_face(Index face, const Vec3& p) const;
  /// Procedural maps: the polyhedron whose faces carry the triangle maps (empty when optimized).
  const DomainPolyhedron& polyhedron() const { return poly_; }
  /// Optimized maps: the stored tessellation's n (0 for procedural maps).
  int stored_n() const;

  struct Stored;  ///< implementation detail of optimized maps

 private:
  DomainType type_;
  DomainMapKind kind_;
  DomainPolyhedron poly_;
  TriangleMap tmap_ = TriangleMap::Gnomonic;
  std::vector<Mat3> inv_domain_;  ///< per face: inverse of the corner matrix (locating p)
  std::vector<Mat3> inv_sphere_;  ///< per face: inverse of the sphere-corner matrix (locating q)
  std::shared_ptr<const Stored> stored_;
};

/// Sphere points of all vertices of `tess` under `map` (#V unit vectors).
std::vector<Vec3> map_tessellation(const DomainTessellation& tess, const DomainMap& map);

/// L² stretch efficiency of D → S (§3.3 with the map direction of §4.2): each triangle t of `tess`
/// with domain layout q and sphere points s has Jacobian J_t (3 × 2, planar approximation);
/// L²² = Σ ½|J_t|²_F A_S(t) / Σ A_S(t); efficiency = (A_S / A_D) / L²². In (0, 1].
/// `sphere_points` has one unit vector per vertex of tess.
double stretch_efficiency_d2s(const DomainTessellation& tess,
                              const std::vector<Vec3>& sphere_points);

/// Efficiency of `map` integrated on the m-tessellation (m = 256 is converged to ~1e-4).
/// Procedural maps are evaluated per polyhedron face, so a map that is not C⁰ (Area) is measured
/// face by face, as Table 2 does.
double domain_map_efficiency(const DomainMap& map, int m = 256);

struct OptimizeDomainMapOptions {
  int n = 64;        ///< final tessellation (multilevel 8, 16, ..., n; n a power of two ≥ 8)
  int sweeps = 300;  ///< maximum Gauss–Seidel sweeps per level
  double tolerance = 1e-7;  ///< stop a level when the relative energy decrease per sweep is below
};
struct OptimizeDomainMapResult {
  DomainTessellation tessellation;  ///< the n-tessellation
  std::vector<Vec3> sphere_points;  ///< #V optimized unit vectors
  double efficiency = 0;            ///< stretch_efficiency_d2s at the final level
  double start_efficiency = 0;      ///< efficiency of the gnomonic start at the final level
  int total_sweeps = 0;
  double seconds = 0;
};
/// Stretch-optimizes D → S (§4.2): vertex moves on the sphere, each kept inside the kernel of its
/// 1-ring (the map stays an embedding), minimizing Σ ½|J_t|²_F A_S(t); coarse to fine.
/// Domain vertices stay fixed. Throws globe::Error(InvalidInput) for a bad n.
OptimizeDomainMapResult optimize_domain_map(DomainType type,
                                            const OptimizeDomainMapOptions& options = {},
                                            const Progress& progress = {});

/// Writes / reads a stored map (binary .gdm: magic "GDM1", domain, n, #V, #V × 3 float64).
/// Throws globe::Error(IoError).
void write_domain_map_file(const std::filesystem::path& path, DomainType type, int n,
                           const std::vector<Vec3>& sphere_points);
std::vector<Vec3> read_domain_map_file(const std::filesystem::path& path, DomainType type, int& n);

/// Central projection of a nonzero vector onto the domain polyhedron surface (the gnomonic
/// inverse; flat-octa: the octahedron).
Vec3 project_to_domain(DomainType type, const Vec3& q);

/// The .gdm bytes of `type`'s stored map compiled into the library (data/domain_maps/<domain>.gdm
/// when globe was built; empty if that file was missing then).
std::string_view embedded_domain_map(DomainType type);

}  // namespace globe
