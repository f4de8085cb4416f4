// Spherical remeshing (paper §4–§5): compose the surface parametrization M → S with a domain map
// D → S and the unfolding D → I to get a geometry image — a completely regular grid of surface
// samples — and the watertight remesh it encodes, with the paper's Table 3 quality numbers.
//   for each grid sample: domain point → D → S → containing spherical triangle of S (locate.h)
//     → barycentrics through the inverse gnomonic map → surface point (+ normal, color, uv)
//   weld grid duplicates (DomainGrid::unique_id); every grid cell inside a domain face split
//   along the diagonal that best interpolates the surface at the cell's centre (CellSplit; the
//   paper's rule, the shorter diagonal for the cube, is an option).
// The remesh of a closed input is a closed genus-0 2-manifold; samples in hole faces are invalid
// and the faces touching them are dropped. Beyond the paper: remesh_param_options lets the
// parametrization minimize the stretch of D → M directly (domain/metric_field.h).
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "globe/core/progress.h"
#include "globe/domain/domain_map.h"
#include "globe/gim/domain_grid.h"
#include "globe/mesh/io.h"
#include "globe/mesh/mesh.h"
#include "globe/metrics/compare.h"
#include "globe/metrics/stretch_dm.h"
#include "globe/metrics/triangle_bvh.h"
#include "globe/remesh/orient.h"
#include "globe/remesh/sample.h"
#include "globe/sphere/parametrize.h"

namespace globe {

/// The remesh encoded by a sampled grid.
struct GridRemesh {
  /// One vertex per unique valid domain sample (first grid duplicate's values), with the
  /// resampled normals / colors / texcoords when the samples have them.
  Mesh mesh;
  /// #S: remesh vertex of each grid sample (-1 for invalid samples).
  std::vector<Index> sample_to_vertex;
  /// The remesh faces in grid sample indices (before welding): domain triangles of D → M.
  std::vector<Face> sample_faces;
  Index dropped_faces = 0;  ///< faces with an invalid corner (in hole faces)
  /// Per grid cell (grid_cells order): 1 if it was split along corners 0–2, 0 for 1–3. Empty
  /// when the grid's own triangles were used (CellSplit::Domain on tetra / octa).
  std::vector<std::uint8_t> cell_diagonal_02;
};

/// How the remesh splits the grid cells that lie inside one domain face (gim/domain_grid.h,
/// GridCell::inside_face; the other cells always keep the diagonal on the domain edge).
enum class CellSplit {
  /// Tetra and octa: the domain's pattern (grid.triangles: in the domain every cell is a 60°
  /// rhombus split along its short diagonal, equilateral triangles). Cube and flat-octa: the
  /// diagonal shorter on the sampled surface (the paper's rule for the cube).
  Domain,
  /// Every domain: the diagonal shorter on the sampled surface.
  ShorterDiagonal,
  /// Every domain: the diagonal whose chord midpoint is closer to the surface sampled at the
  /// cell's centre (the remesh then interpolates the surface best at the centre, where both
  /// diagonals meet in the domain). Needs BuildRemeshOptions::cell_centers; cells without a
  /// valid centre fall back to ShorterDiagonal.
  CenterSample,
};

/// Parses "domain", "shorter" (ShorterDiagonal) or "center" (CenterSample); throws
/// globe::Error(InvalidInput) naming them otherwise.
CellSplit parse_cell_split(std::string_view name);
/// "domain", "shorter" or "center".
std::string cell_split_name(CellSplit split);

struct BuildRemeshOptions {
  CellSplit split = CellSplit::Domain;  ///< how cells inside one domain face are split
  /// CenterSample only: one surface point per grid cell (grid_cells order), the surface at the
  /// cell's domain centre; `cell_center_valid` (same size, or empty = all valid) flags those that
  /// exist. Empty: CenterSample behaves like ShorterDiagonal.
  std::span<const Vec3> cell_centers = {};
  std::span<const std::uint8_t> cell_center_valid = {};
  /// If non-empty (one per cell, grid_cells order): the diagonal of every cell inside a face
  /// (1: corners 0–2), overriding `split` — GridRemesh::cell_diagonal_02 of an earlier build, to
  /// rebuild the same remesh from its files (diagonals.npy).
  std::span<const std::uint8_t> cell_diagonal_02 = {};
};

/// Welds and triangulates `samples` (one per grid sample) over `grid`, splitting cells as
/// options.split says (default: tetra / octa as the domain, cube and flat-octa quads along the
/// diagonal shorter between the sampled surface points). Every split keeps each triangle inside
/// one domain face, so the remesh of a closed input stays a closed genus-0 2-manifold. Throws
/// globe::Error(InvalidInput) if the sample count is not grid.n_samples() or cell_centers has
/// the wrong size.
GridRemesh build_remesh(const DomainGrid& grid, const SurfaceSamples& samples,
                        const BuildRemeshOptions& options = {});

/// Domain points for measuring D → M stretch: the polyhedron points for tetra, octa and cube;
/// for the flat octahedron, whose metric is that of the unfolded square, the image position
/// (i, j, 0) / (2n). (A_D is then the polyhedron's area, or the square's.)
std::vector<Vec3> stretch_domain_points(const DomainGrid& grid);

/// The paper's Table 3 size for a domain (about 65K unique samples each): tetra 181, octa 128,
/// cube 104, flat-octa 128.
int default_n(DomainType domain);

struct RemeshOptions {
  /// The largest tessellation accepted (the domain stage's limit, domain/domain.h): a cube
  /// geometry image of n = 4096 already has 6 · 4097² ≈ 100M samples.
  static constexpr int kMaxN = kMaxTessellation;
  DomainType domain = DomainType::Octahedron;  ///< tetra, octa, cube or flat-octa
  /// Tessellation: n + 1 samples per domain edge, 1 ≤ n ≤ kMaxN; 0 = default_n(domain).
  int n = 0;
  DomainMapOptions map;  ///< D → S map (optimized by default)
  SampleOptions sample;  ///< resampled channels, locator resolution
  bool metrics = true;   ///< compute PSNR / rms / Hausdorff against the input (~0.5 s, bunny)
  /// Samples and seed of the accuracy measurement. 500,000 samples per side keep PSNR within
  /// 0.02 dB of 10^6 samples on the Table 3 models (worst of the cells measured: 0.018 dB; 250,000
  /// gave up to 0.046 dB; docs/remesh.md).
  CompareOptions compare{.samples = 500'000};
  bool stretch_sm = true;  ///< measure the S → M efficiency of the parametrization
  /// Rotate the parametrization to the orientation that maximizes the D → M stretch efficiency
  /// of this domain and map (remesh/orient.h; ~0.1 s) before sampling. The parametrization is
  /// only defined up to a rotation; false samples it as given.
  bool optimize_orientation = true;
  OrientOptions orient;  ///< the search's coarse grid and steps
  /// How grid cells inside a domain face are split into the remesh's triangles (CellSplit).
  /// CenterSample (default) samples the surface once more at every such cell's centre and
  /// keeps the diagonal that interpolates it best: +0.3 to +1.5 dB PSNR on all 24 Table 3 cells
  /// over Domain (docs/remesh.md); D → M efficiency within ±0.005.
  CellSplit split = CellSplit::CenterSample;
  /// Beyond the paper (§7): when the pipeline parametrizes for this remesh, minimize the stretch
  /// of D → M instead of S → M by modulating the sphere optimizer's metric with this domain's
  /// D → S map (remesh_param_options). remesh_geometry_image itself ignores it.
  bool modulate_metric = false;
  /// Inputs with hole faces: also invalidate the corner samples of every grid cell whose corners
  /// are all on real faces while the hole faces with their spherical centroid in it cover at least
  /// one mean cell area (4π / number of cells).
  /// Down-weighted hole faces shrink on the sphere and can fall between samples; without this the
  /// remesh bridges such holes with long triangles.
  bool open_hole_cells = true;

  /// n, or default_n(domain) when n is 0. Throws globe::Error(InvalidInput) unless the result is
  /// in [1, kMaxN] — the one place the remesh checks its n.
  int resolved_n() const;
};

/// Parametrization options for remeshing over options.domain: `base`, plus, when
/// options.modulate_metric, sphere_metric = the DomainMetricField (domain/metric_field.h) of the
/// D → S map options.domain / options.map, and canonical_orientation = false (rotating the sphere
/// after the optimization would misalign it from the map the metric came from). Throws what
/// DomainMap throws (IoError for a missing optimized map file).
SphereParamOptions remesh_param_options(const RemeshOptions& options, SphereParamOptions base = {});

/// What a remesh needs that depends only on the domain, n and map — not on the mesh or its
/// parametrization — so that it can be prepared while the parametrization runs (its
/// progressive-mesh build is serial and leaves a core free).
struct RemeshDomain {
  DomainType domain = DomainType::Octahedron;
  int n = 0;
  DomainMap map;    ///< D → S (options.map)
  DomainGrid grid;  ///< the unfolded sample grid (D → I)
  /// #S: ψ(d) of every grid sample, in the map's own frame (before any orientation).
  std::vector<Vec3> sphere_points = {};
  /// CellSplit::CenterSample only (else empty): grid_cells(grid), and per cell ψ of its domain
  /// centre (the midpoint of the default diagonal's domain points; +z for cells not inside a
  /// domain face, which are never split by the centre rule).
  std::vector<GridCell> cells = {};
  std::vector<Vec3> cell_center_points = {};
  std::vector<Vec3> stretch_domain = {};  ///< stretch_domain_points(grid)
  double stretch_efficiency_ds = 0.0;     ///< D → S on the n-tessellation
  double seconds = 0.0;                   ///< wall-clock time of prepare_remesh_domain
};

/// Builds the RemeshDomain of options.domain / options.n / options.map / options.split. Throws
/// globe::Error(InvalidInput) for a bad n, IoError when an optimized domain map file is missing.
RemeshDomain prepare_remesh_domain(const RemeshOptions& options);

/// The input side of the accuracy measurement, which depends only on the input: its real surface
/// (`mesh` without hole faces) and that surface's closest-point tree.
struct AccuracyReference {
  Mesh surface;
  TriangleBvh tree;
};

/// Builds the AccuracyReference of `mesh`. Throws globe::Error(InvalidInput) if it has no face of
/// positive area outside its hole faces or a face index is out of range.
AccuracyReference accuracy_reference(const Mesh& mesh);

struct RemeshResult {
  DomainGrid grid;  ///< the unfolded sample grid (D → I)
  /// #S sphere points of the grid samples on the given parametrization's sphere: Rᵀ ψ(d) for
  /// the D → S map ψ and the orientation R (identity unless optimize_orientation).
  std::vector<Vec3> sphere_points;
  OrientResult orientation;             ///< R and the coarse D → M efficiency before / after
  CellSplit split = CellSplit::Domain;  ///< the split the remesh was built with
  SurfaceSamples samples;               ///< #S surface samples (the geometry image channels)
  /// CellSplit::CenterSample only (else empty): the surface at each grid cell's centre
  /// (grid_cells order) and whether it is valid (0 also for cells not inside a domain face).
  std::vector<Vec3> cell_centers;
  std::vector<std::uint8_t> cell_center_valid;
  GridRemesh remesh;                   ///< the watertight remesh
  StretchDmResult stretch_dm;          ///< L² stretch of D → M (Table 3)
  double stretch_efficiency_ds = 0.0;  ///< D → S on the n-tessellation
  /// S → M of the input parametrization over its non-hole faces (0 if not asked).
  double stretch_efficiency_sm = 0.0;
  /// Embedding check of the parametrization (if stretch_sm): faces with det[a, b, c] ≤ 0 (0 for an
  /// embedding) and the sum of signed spherical areas (4π for an embedding).
  Index flipped_triangles = 0;
  double spherical_area = 0.0;
  /// Samples invalidated by open_hole_cells (included in samples.invalid_samples).
  Index hole_cell_samples = 0;
  CompareResult accuracy;         ///< input (non-hole faces) vs remesh; zeros if metrics == false
  double seconds_domain = 0.0;    ///< grid + D → S
  double seconds_locator = 0.0;   ///< spatial structure
  double seconds_orient = 0.0;    ///< orientation search
  double seconds_sampling = 0.0;  ///< locating and interpolating
  double seconds_remesh = 0.0;    ///< welding + triangulating
  double seconds_stretch = 0.0;   ///< D → M, D → S and S → M stretch (beside the comparison)
  double seconds_compare = 0.0;   ///< the accuracy measurement (compare_meshes)
  double seconds_metrics = 0.0;   ///< stretch and accuracy together (wall clock)
  double seconds = 0.0;           ///< total
};

/// Work done before remesh_geometry_image (every member optional).
struct RemeshPrepared {
  /// prepare_remesh_domain(options) for the same options (checked: domain, n, map kind, split).
  const RemeshDomain* domain = nullptr;
  /// accuracy_reference(mesh) of the mesh being remeshed; used when options.metrics.
  const AccuracyReference* accuracy = nullptr;
  /// Run on a worker while the stretch and the accuracy are measured, given the result without
  /// its metrics (those fields are being written meanwhile): e.g. writing the files. Its error
  /// is rethrown after the measurements' (fixed order).
  std::function<void(const RemeshResult&)> beside_metrics = {};
};

/// Remeshes `mesh`, parametrized by `sphere_points` (#V unit vectors, an embedding), into a
/// geometry image over options.domain. Throws globe::Error(InvalidInput) for a bad n or a
/// parametrization of the wrong size, IoError when an optimized domain map file is missing.
/// `prepared` supplies work done earlier (RemeshPrepared). The stretch measures, the accuracy
/// (this thread, which reports its progress) and prepared.beside_metrics run concurrently.
RemeshResult remesh_geometry_image(const Mesh& mesh, std::span<const Vec3> sphere_points,
                                   const RemeshOptions& options = {}, const Progress& progress = {},
                                   const RemeshPrepared& prepared = {});

/// The accuracy of a remesh: compare_meshes (metrics/compare.h) of the input's real surface
/// (`mesh` without its hole faces) against result.remesh.mesh. `mesh` must be the mesh that was
/// remeshed. Throws like compare_meshes.
CompareResult remesh_accuracy(const Mesh& mesh, const RemeshResult& result,
                              const CompareOptions& options = {}, const Progress& progress = {});
/// The same from the input's prebuilt AccuracyReference (identical numbers).
CompareResult remesh_accuracy(const AccuracyReference& reference, const RemeshResult& result,
                              const CompareOptions& options = {}, const Progress& progress = {});

/// Writes geometry.exr (float32 RGB = XYZ, RGBA with A = mask when some samples are invalid),
/// geometry.npy (float32 H × W × 3, or 6 × H × W × 3 for the cube), normals.exr, colors.exr /
/// texcoords.exr when present, mask.png when some samples are invalid, preview.png, remesh.ply
/// and remesh.obj (or remesh<ext> in `mesh_format`, none for Ply: write_geometry_image_folder)
/// into `dir` (created if needed); for CellSplit::CenterSample also diagonals.npy
/// (float32 [6 ×] cells_y × cells_x, 1 = the cell is split along corners 0–2; that split used
/// samples that are not in the image). EXR and PNG place the cube's 6 charts side by
/// side left to right in the order +x, −x, +y, −y, +z, −z (image 6W × H). All writes are atomic.
void write_remesh_files(const std::filesystem::path& dir, const RemeshResult& result,
                        MeshFormat mesh_format = MeshFormat::Obj);

/// The same from a grid and its samples (used by LOD and tests).
void write_geometry_image_files(const std::filesystem::path& dir, const DomainGrid& grid,
                                const SurfaceSamples& samples, const Mesh& remesh,
                                MeshFormat mesh_format = MeshFormat::Obj);

}  // namespace globe
