// The morph pipeline (paper §6, with §7's future work of consistent parametrizations): k ≥ 2
// closed genus-0 models → spherical parametrizations → rigid alignment of the maps to the first
// (align.h) or a given rotation → optionally feature constraints (features.h: every model's
// features moved to common sphere points, the maps staying embeddings) → geometry images of all
// models over one domain and n (the first model's D → M orientation shared by all), every model
// placed at the first's centroid, size and pose → a MorphableGeometryImage (morphable.h) →
// frames, morph.glb, strip.png and report.json. Geometry-image folders (`globe remesh` output,
// gim/folder.h) of one domain and n are morphed from the maps they keep (morph_parametrized) or
// as they were sampled (morph_geometry_images).
#pragma once

#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "globe/core/progress.h"
#include "globe/domain/domain.h"
#include "globe/gim/folder.h"
#include "globe/mesh/mesh.h"
#include "globe/morph/align.h"
#include "globe/morph/features.h"
#include "globe/morph/morphable.h"
#include "globe/sphere/parametrize.h"

namespace globe {

/// How the sphere maps are aligned to the first model's.
enum class AlignMode {
  Automatic,  ///< align_sphere_maps (default)
  None,       ///< the maps as parametrize_sphere returns them (canonical orientation)
  Given,      ///< MorphOptions::rotations
};

struct MorphOptions {
  DomainType domain = DomainType::Octahedron;  ///< domain of the shared geometry images
  int n = 64;       ///< tessellation: n + 1 samples per domain edge (1 … 4096)
  int frames = 30;  ///< frames along the path model 0 → … → k−1 (≥ 2; 0 = write no frames)
  SphereParamOptions param = {};  ///< every model's unconstrained parametrization
  AlignMode align = AlignMode::Automatic;
  /// AlignMode::Given: k − 1 rotations (model m's R for m = 1 … k−1, as AlignResult::rotation),
  /// or a single one applied to every model after the first.
  std::vector<Eigen::Quaterniond> rotations = {};
  AlignOptions alignment = {};  ///< the automatic search
  /// Empty, or k lists of the same length: corresponding feature points of every model
  /// (features.h). Each model's map is then constrained to put its features on common points.
  std::vector<std::vector<FeaturePoint>> features = {};
  ConstrainOptions constrain = {};  ///< the homotopy that moves features onto their targets
  /// Share the first model's D → M orientation (remesh/orient.h) with every model; false samples
  /// the aligned maps as they are.
  bool optimize_orientation = true;
  /// Names of the feature lists for messages (e.g. their files), one per model; empty: "the
  /// features of MODEL".
  std::vector<std::string> feature_names = {};
  /// Place every model at model 0's area-weighted centroid and RMS radius, turned by the
  /// alignment's surface rotation (AlignResult::surface_rotation), so that the morph changes
  /// shape, not size or pose. False: the positions as the files have them.
  bool normalize = true;
  /// Geometry-image inputs: their common domain and n are used (true), or must equal `domain`
  /// and `n` (false, e.g. when the user gave them).
  bool inputs_set_grid = true;
  MorphGlbOptions glb = {};
  MorphStripOptions strip = {};  ///< morph_files: strip.png (panels = 0: none)
};

struct MorphModelReport {
  std::string name;
  /// "mesh", "geometry-image folder (input.ply)" (its kept map) or "geometry image" (a folder
  /// used as sampled: no parametrization or alignment statistics).
  std::string input = "mesh";
  Index vertices = 0;
  Index faces = 0;
  double stretch_efficiency_free = 0.0;  ///< S → M of the unconstrained map
  double stretch_efficiency = 0.0;       ///< S → M of the map that was sampled
  Index flipped_triangles = 0;           ///< of that map (det[a, b, c] ≤ 0)
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();  ///< applied R (model 0: I)
  /// Q: the turn in space of the normalized surface (AlignResult::surface_rotation; model 0: I).
  Eigen::Quaterniond surface_rotation = Eigen::Quaterniond::Identity();
  /// MorphOptions::normalize: positions became centroid₀ + scale · Q (p − centroid).
  Vec3 centroid = Vec3::Zero();
  double scale = 1.0;
  double residual = 0.0;           ///< alignment E(R) against model 0 (0 for model 0)
  double residual_identity = 0.0;  ///< E(I)
  AlignResult alignment = {};      ///< the search's statistics (automatic alignment only)
  bool param_converged = true;     ///< SphereParamResult::converged
  double rms_stretch = 0.0;        ///< of the unconstrained map (SphereParamResult)
  double feature_max_error = 0.0;  ///< max |s(feature) − target| (0 without features)
  ConstrainResult constrain = {};  ///< the homotopy's statistics (features only)
  double seconds_param = 0.0;
  double seconds_align = 0.0;
};

struct MorphResult {
  MorphableGeometryImage morph;
  std::vector<MorphModelReport> models;
  /// Per model, the final #V sphere points (aligned, constrained) of its input mesh.
  std::vector<std::vector<Vec3>> sphere_points;
  /// The same maps after the alignment, before the feature constraints (features only; else
  /// empty: sphere_points are those).
  std::vector<std::vector<Vec3>> aligned_sphere_points;
  std::vector<Vec3> feature_targets;    ///< the common sphere points (features only)
  Mat3 orientation = Mat3::Identity();  ///< the shared D → M orientation R
  DomainType domain = DomainType::Octahedron;
  int n = 0;
  std::vector<std::string> files;   ///< written by morph_files, in order
  std::vector<std::string> notes;   ///< what the inputs made the morph do differently
  int frames = 0;                   ///< frames along the path (MorphOptions::frames)
  std::string align = "automatic";  ///< "automatic", "none", "given" or "none (geometry images)"
  bool normalized = true;           ///< MorphOptions::normalize
  double seconds_param = 0.0;
  double seconds_align = 0.0;
  double seconds_constrain = 0.0;
  double seconds_sample = 0.0;
  double seconds_write = 0.0;  ///< frames and morph.glb
  double seconds_strip = 0.0;  ///< strip.png
  double seconds = 0.0;        ///< morph_models / morph_geometry_images
};

/// Runs the pipeline on k ≥ 2 closed genus-0 meshes (validated inputs, e.g. from
/// load_pipeline_input). Progress stages "param I/K …", "align I/K", "constrain I/K", "sample".
/// Throws globe::Error(InvalidInput) with one line for fewer than 2 models, bad options, feature
/// lists that do not match (naming the list and the model: lengths, an index out of range, one
/// vertex twice), constraints that cannot be met without folding (naming the model and
/// feature), and what parametrize_sphere throws.
MorphResult morph_models(std::span<const Mesh> meshes, const MorphOptions& options = {},
                         const Progress& progress = {});

/// morph_models with the maps given (`sphere_points[m]`: #V_m unit vectors, an embedding of
/// meshes[m], e.g. a `globe param` file or the input.ply of `globe remesh`): not parametrized
/// again (their stretch is measured), then aligned, constrained and sampled as morph_models
/// does. Throws what morph_models throws, and InvalidInput for a map of the wrong size, a folded
/// map, or a face feature (give its nearest vertex).
MorphResult morph_parametrized(std::span<const Mesh> meshes,
                               std::span<const std::vector<Vec3>> sphere_points,
                               const MorphOptions& options = {}, const Progress& progress = {});

/// The morph of k ≥ 2 geometry images as they were sampled (no parametrization or alignment:
/// the pixels correspond as their remeshes made them; options.normalize places them as
/// morph_models does, without a turn). Throws globe::Error(InvalidInput) with one line naming
/// both models and the fix for images of different domain or n (or, with !inputs_set_grid,
/// other than options.domain / options.n), for features or rotations (they need meshes), and
/// for invalid (hole) samples.
MorphResult morph_geometry_images(std::span<const GeometryImageFolder> images,
                                  std::span<const std::string> names,
                                  const MorphOptions& options = {});

/// Loads `inputs` — all meshes (load_pipeline_input; morph_models) or all geometry-image folders
/// of one domain and n — and writes into `out_dir` (created). Folders that all hold input.ply
/// (`globe remesh` writes the input with its parametrization there) are morphed from those maps
/// (morph_parametrized over the folders' domain and n: aligned, not parametrized again); else,
/// or with AlignMode::None, their images are morphed as sampled (morph_geometry_images, with a
/// note). Files written:
/// frame_000.ply … (binary PLY with normals, colours when present), morph.glb, strip.png
/// (morph_strip, unless options.strip.panels = 0) and report.json (morph_report). Every write is
/// atomic; an empty `out_dir` writes nothing. Progress stages "param I/K …", "align I/K",
/// "constrain I/K", "sample", "write", "strip". Throws InvalidInput for a mix of meshes and
/// folders.
MorphResult morph_files(std::span<const std::filesystem::path> inputs,
                        const std::filesystem::path& out_dir, const MorphOptions& options = {},
                        const Progress& progress = {});

/// Writes the files of morph_files for a finished morph into `out_dir` (created) and appends
/// their names to result.files. Throws globe::Error(IoError) when a file cannot be written.
void write_morph_files(MorphResult& result, const std::filesystem::path& out_dir,
                       const MorphOptions& options = {}, const Progress& progress = {});

/// Every statistic of `result` as JSON (what report.json and `globe morph --json` print).
nlohmann::json morph_report(const MorphResult& result);

/// Parses "qw,qx,qy,qz" (normalized; w ≥ 0 after normalization). Throws
/// globe::Error(InvalidInput) for anything else or a zero quaternion.
Eigen::Quaterniond parse_quaternion(const std::string& text);

}  // namespace globe
