// Morphable geometry images (Praun & Hoppe 2003 §6): k models remeshed over one domain and one n
// share the remesh's connectivity, so a morph is a per-sample interpolation of their geometry
// images. MorphableGeometryImage holds the shared connectivity and one position (and optional
// colour) array per model; morph_mesh() blends them with any weight vector and recomputes the
// normals; write_morph_glb() stores the set as one glTF 2.0 mesh with morph targets;
// morph_strip() draws frames along the path side by side (render stage).
// Invariant: every model has the same #V entries, in the remesh vertex order of `faces`.
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "globe/gim/domain_grid.h"
#include "globe/mesh/mesh.h"
#include "globe/remesh/sample.h"
#include "globe/render/render.h"

namespace globe {

struct MorphableGeometryImage {
  DomainGrid grid;                      ///< the unfolded sample grid every model was sampled on
  std::vector<Face> faces;              ///< #F shared remesh triangles over #V remesh vertices
  std::vector<Index> vertex_sample;     ///< #V: the grid sample each remesh vertex comes from
  std::vector<Index> sample_to_vertex;  ///< #S: remesh vertex of each grid sample
  std::vector<std::vector<Vec3>> positions;  ///< k × #V surface points
  /// k × #V colours when every model has colours, else empty.
  std::vector<std::vector<Vec3f>> colors;
  std::vector<std::string> names;  ///< k model names (for messages and reports)

  int n_models() const { return static_cast<int>(positions.size()); }
  Index n_vertices() const { return static_cast<Index>(vertex_sample.size()); }
  Index n_faces() const { return static_cast<Index>(faces.size()); }
  bool has_colors() const { return !colors.empty(); }
};

/// Builds the morphable image of k ≥ 2 models from their samples on `grid` (samples[m] has one
/// entry per grid sample, e.g. sample_surface at the grid's sphere points). The connectivity is
/// the remesh of the first model split as the domain is (CellSplit::Domain: the split does not
/// depend on any one model's surface). Throws globe::Error(InvalidInput) naming the model for
/// fewer than 2 models, a sample count other than grid.n_samples(), or invalid samples (hole
/// faces: the models would not share a connectivity).
MorphableGeometryImage make_morphable(const DomainGrid& grid,
                                      std::span<const SurfaceSamples> samples,
                                      std::span<const std::string> names);

/// The surface Σ_m weights[m] · positions[m] (colours likewise when present, clamped to [0, 1])
/// with area-weighted vertex normals recomputed. Weights need not sum to 1 (extrapolation is
/// allowed). Throws globe::Error(InvalidInput) unless weights has n_models() finite entries.
Mesh morph_mesh(const MorphableGeometryImage& morph, std::span<const double> weights);

/// Weight vectors of `frames` frames evenly spaced along the path model 0 → 1 → … → k−1 (frame 0
/// is model 0, the last frame model k−1; each frame has at most two non-zero weights). Throws
/// globe::Error(InvalidInput) for models < 2 or frames < 2.
std::vector<std::vector<double>> morph_path_weights(int models, int frames);

struct MorphGlbOptions {
  /// Seconds of the embedded animation per model-to-model transition (> 0). The animation
  /// plays the path of morph_path_weights through the targets; 0 = no animation.
  double seconds_per_transition = 2.0;
};

/// Writes `morph` as glTF 2.0 binary (atomically): one mesh whose base is model 0 (POSITION,
/// NORMAL, COLOR_0 when present) with morph targets 1 … k−1 (POSITION and NORMAL
/// displacements), and an animation of the target weights along the model path. Throws
/// globe::Error(IoError) when the file cannot be written.
void write_morph_glb(const std::filesystem::path& path, const MorphableGeometryImage& morph,
                     const MorphGlbOptions& options = {});

struct MorphStripOptions {
  /// Frames drawn, evenly spaced along the path model 0 → … → k−1 (first and last included);
  /// 0 = no strip, else ≥ 2.
  int panels = 6;
  int panel_size = 320;  ///< pixels per side of each square panel, 16 … 8192
  /// The camera of every panel (render/render.h). The default looks at the side of a model
  /// standing along +y; View::up = +z for models standing along z.
  View view = {.azimuth_degrees = 90.0, .elevation_degrees = 10.0};
  int supersample = 2;  ///< RenderOptions::supersample (1 … 4)
  int gap = 4;          ///< pixels between panels
};

/// The frames of morph_path_weights(k, options.panels) rendered left to right with one camera
/// and one frame (the union of the frames' bounding spheres), so that sizes compare; rows no
/// panel draws on are cropped (a small border kept), so the height may be below panel_size
/// (background white: RenderOptions' default). Throws
/// globe::Error(InvalidInput) for panels of 1 or below 0 and what render_mesh throws.
Picture morph_strip(const MorphableGeometryImage& morph, const MorphStripOptions& options = {});

}  // namespace globe
