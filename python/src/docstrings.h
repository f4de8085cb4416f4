// Docstrings of globe._core (pybind11 prepends each function's signature, with the defaults
// taken from the library's Options structs). Shapes use #V / #F / H × W as in the C++ headers.
#pragma once

namespace globe::python::doc {

inline constexpr const char* mesh_class =
    R"(A triangle mesh: the library's Mesh, with numpy views of its arrays.

Mesh(V, F, *, normals=None, colors=None, texcoords=None, name="")
  V: floating (#V, 3), stored as float64; F: integer (#F, 3), zero-based, stored as int32;
  normals (#V, 3), colors (#V, 3) in [0, 1], texcoords (#V, 2).
  Raises ValueError naming the argument for a wrong dtype or shape, a NaN/Inf coordinate or a
  vertex index out of range.

Attributes are read-only views of the library's memory (no copy; copy to edit):
  V (#V, 3) float64, F (#F, 3) int32, normals / colors / texcoords (None when absent),
  hole_faces (#F,) uint8 (faces added by hole filling) or None, name, n_vertices, n_faces,
  read_report (dict, read_mesh only), vertex_properties (dict of (#V,) float64 arrays, e.g. the
  sx sy sz of a `globe param` PLY). `V, F = mesh` unpacks.)";

inline constexpr const char* read_mesh =
    R"(Reads an OBJ, OFF, PLY (ascii / binary) or STL file into a Mesh.

Faces keep the file's order and indices (no silent repair); polygons are fan-triangulated.
Raises OSError for an unreadable, truncated or malformed file (the CLI's one-line message),
ValueError for an unknown extension.)";

inline constexpr const char* write_mesh =
    R"(Writes a mesh (a Mesh, a (V, F) pair, or V with F) atomically; the format follows the
extension (.obj .off .ply .stl). binary: PLY only. vertex_properties: PLY only, {name: (#V,)}.
Raises ValueError for an unknown extension or bad arrays, OSError when the file cannot be written.)";

inline constexpr const char* info =
    R"(Topology and quality of a mesh (what `globe info` prints): counts of components, boundary
loops, non-manifold edges and vertices, duplicate and degenerate faces, Euler characteristic,
genus, size and triangle quality. No repair. Returns a MeshInfo.)";

inline constexpr const char* parametrize =
    R"(Spherical parametrization M → S (paper §3.5), as `globe param` computes it.

The mesh is validated (one closed genus-0 2-manifold; largest_component / repair_degenerate as
the CLI flags), holes are closed (paper §5, their faces weighted by hole_weight), then the
stretch-minimizing embedding is computed coarse-to-fine. effort 0..5 trades time for quality;
results do not depend on `threads`. progress(stage: str, fraction: float) is called from time to
time; returning False cancels (globe.Cancelled). The GIL is released meanwhile.
pin: a pin file (`globe param --pin`, docs/morph.md "Pin files"): each listed vertex lands exactly
on its sphere point; report["pin"] has the constraint's statistics.
Returns a Parametrization: mesh (the closed mesh parametrized), sphere_points (#V, 3) float64,
stretch_efficiency, ... Raises ValueError with the CLI's message for input that cannot be
parametrized or a bad pin file (not genus 0, several components, non-manifold, degenerate faces).)";

inline constexpr const char* remesh =
    R"(Spherical remeshing into a geometry image (paper §4–§5), as `globe remesh` computes it.

Without sphere_points the mesh is prepared and parametrized first (as globe.parametrize, with
effort / reproducible / seed / threads); with sphere_points (#V, 3) the mesh must be the closed
genus-0 mesh they belong to (e.g. a Parametrization's mesh). domain: tetra, octa, cube or
flat-octa; n: tessellation (n + 1 samples per domain edge; 0 = the paper's size for the domain:
tetra 181, octa 128, cube 104, flat-octa 128); map: the D → S map; split: how grid cells are
triangulated (center, shorter, domain); metrics: PSNR / rms / Hausdorff against the input
(`samples` per side, `seed`). progress and the GIL as in globe.parametrize.
Returns a GeometryImage.)";

inline constexpr const char* image_class =
    R"(A geometry image: a regular grid of surface samples over a spherical domain and the watertight
remesh it encodes.

positions: H × W × 3 float32 (6 × H × W × 3 for the cube), the values of geometry.npy;
normals likewise (or None); colors float32, texcoords H × W × 2 float32 (or None); mask: bool
H × W (6 × H × W), False for samples in hole faces; sphere_points: float64, the sample's point
on the parametrization's sphere (remesh results only). All are read-only arrays that share the
image's memory (converted to float32 once, when the image was made). mesh() returns the remesh
(V float64 (#V, 3), F int32 (#F, 3)) as views of the library's arrays. Statistics
(stretch_efficiency_dm, psnr_db, ...) are None for images that were not remeshed here.)";

inline constexpr const char* lod =
    R"(Levels of detail (paper §6): the geometry image subsampled by 2 down to n = 1 (n must be a
power of two). Returns a list of GeometryImage, finest first; each level's mesh() is closed
genus 0 when the image has no invalid sample. Uses the image as stored (float32), so the levels
equal those `globe lod` writes from the image's folder.)";

inline constexpr const char* read_geometry_image =
    R"(Reads a geometry-image folder (what `globe remesh -o DIR` or GeometryImage.save writes: its
report.json names the domain and n) into a GeometryImage: positions, normals, colors, texcoords
and mask from the image files (float32), mesh() rebuilt from them with the folder's cell split
(diagonals.npy), report = the folder's report.json. Raises OSError for a missing or unreadable
file, ValueError when an image does not match the report's domain and n.)";

inline constexpr const char* compare =
    R"(Geometric accuracy of mesh b against mesh a (paper Table 3): one-sided rms distances over
area-uniform samples (`samples` per side, `seed`), their symmetric combination, Hausdorff and
PSNR with a's bounding-box diagonal as the peak. Returns a CompareResult.)";

inline constexpr const char* domain =
    R"(A remeshing domain (paper §4): the regular n-tessellation of tetra, octa, cube or flat-octa
mapped onto the sphere by `map` (optimized, gnomonic, 2-slerp, arvo-turk, buss-fillmore, area,
subdivision), with its D → S stretch efficiency. Returns a Domain (points, sphere_points,
triangles, efficiency, mesh()).)";

inline constexpr const char* info_class =
    R"(What globe.info reports (`globe info`): vertices, faces, edges, components and their sizes,
boundary loops and their lengths, non-manifold edges / vertices, duplicate and degenerate faces,
unreferenced and coincident vertices, orientation, Euler characteristic, genus (None when
undefined), closed_genus0 (what the spherical pipeline needs), bbox_diagonal, area,
min_angle_deg, signed_volume.)";

inline constexpr const char* param_class =
    R"(What globe.parametrize returns: `mesh`, the closed mesh that was parametrized (the validated
input, its holes closed: added vertices and faces come last and hole_faces flags the faces),
`sphere_points` (#V, 3) float64 unit vectors (a view), and the S → M statistics
(stretch_efficiency, rms_stretch, linf_stretch, flipped_triangles = 0, spherical_area = 4π,
converged, threads, seconds).)";

inline constexpr const char* compare_class =
    R"(What globe.compare returns: rms_a_to_b, rms_b_to_a, rms_symmetric, hausdorff (and per side),
mean distances, bbox_diagonal of a (the PSNR peak), psnr_db (inf for identical surfaces),
samples per side, seconds.)";

inline constexpr const char* domain_class =
    R"(What globe.domain returns: the domain's n-tessellation (`points` on the polyhedron,
`triangles` (#T, 3) int32), its vertices mapped onto the sphere (`sphere_points`) and the D → S
stretch efficiency of the map on it; mesh() = (sphere_points, triangles).)";

}  // namespace globe::python::doc
