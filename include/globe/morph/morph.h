// The morph pipeline (paper §6, with §7's future work of consistent parametrizations): k ≥ 2
// closed genus-0 models → spherical parametrizations → rigid alignment of the maps to the first
// (align.h) or a given rotation → optionally feature constraints (features.h: every model's
// features moved to common sphere points, the maps staying embeddings) → geometry images of all
// models over one domain and n (the first model's D → M orientation shared by all) → a
// MorphableGeometryImage (morphable.h) → frames, morph.glb and report.json.
#pragma once

#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "globe/core/progress.h"
#include "globe/domain/domain.h"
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
  MorphGlbOptions glb = {};
  /// morph_files only: draws the PNG strip of the frames (e.g. with the render stage); empty =
  /// no strip. Called with the frame meshes and the path to write.
  std::function<void(std::span<const Mesh> frames, const std::filesystem::path& png)> render_strip =
      {};
};

struct MorphModelReport {
  std::string name;
  Index vertices = 0;
  Index faces = 0;
  double stretch_efficiency_free = 0.0;  ///< S → M of the unconstrained map
  double stretch_efficiency = 0.0;       ///< S → M of the map that was sampled
  Index flipped_triangles = 0;           ///< of that map (det[a, b, c] ≤ 0)
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();  ///< applied R (model 0: I)
  double residual = 0.0;           ///< alignment E(R) against model 0 (0 for model 0)
  double residual_identity = 0.0;  ///< E(I)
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
  std::vector<std::string> files;  ///< written by morph_files, in order
  double seconds_param = 0.0;
  double seconds_align = 0.0;
  double seconds_constrain = 0.0;
  double seconds_sample = 0.0;
  double seconds_write = 0.0;
  double seconds = 0.0;
};

/// Runs the pipeline on k ≥ 2 closed genus-0 meshes (validated inputs, e.g. from
/// load_pipeline_input). Progress stages "param", "align", "constrain", "sample". Throws
/// globe::Error(InvalidInput) with one line for fewer than 2 models, bad options, feature lists
/// that do not match (features.h), constraints that cannot be met without folding (naming the
/// model and feature), and what parametrize_sphere throws.
MorphResult morph_models(std::span<const Mesh> meshes, const MorphOptions& options = {},
                         const Progress& progress = {});

/// Loads `inputs` (load_pipeline_input), runs morph_models and writes into `out_dir` (created):
/// frame_000.ply … (binary PLY with normals, colours when present), morph.glb, strip.png
/// (when options.render_strip is set) and report.json (morph_report). Every write is atomic.
MorphResult morph_files(std::span<const std::filesystem::path> inputs,
                        const std::filesystem::path& out_dir, const MorphOptions& options = {},
                        const Progress& progress = {});

/// Every statistic of `result` as JSON (what report.json and `globe morph --json` print).
nlohmann::json morph_report(const MorphResult& result);

/// Parses "qw,qx,qy,qz" (normalized; w ≥ 0 after normalization). Throws
/// globe::Error(InvalidInput) for anything else or a zero quaternion.
Eigen::Quaterniond parse_quaternion(const std::string& text);

}  // namespace globe
