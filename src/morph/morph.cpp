// The morph pipeline: parametrize, align, constrain, sample, write.
#include "globe/morph/morph.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "globe/core/atomic_file.h"
#include "globe/core/error.h"
#include "globe/core/timer.h"
#include "globe/mesh/io.h"
#include "globe/mesh/validate.h"
#include "globe/remesh/orient.h"
#include "globe/remesh/remesh.h"
#include "globe/sphere/stretch.h"

namespace globe {

namespace {

// Maps a sub-task's progress into [lo, hi] of one stage.
Progress sub_progress(const Progress& progress, double lo, double hi) {
  if (!progress) return {};
  return [=](std::string_view stage, double f) { return progress(stage, lo + (hi - lo) * f); };
}

nlohmann::json quaternion_json(const Eigen::Quaterniond& q) {
  return {q.w(), q.x(), q.y(), q.z()};
}

// Feature indices are given in the file's numbering; validation may drop unreferenced vertices
// or re-orient faces, so translate them into the validated mesh's numbering.
std::vector<FeaturePoint> renumber_features(const Mesh& raw, const PreparedMesh& prepared,
                                            std::vector<FeaturePoint> features) {
  std::vector<Index> vertex(raw.n_vertices(), -1), face(raw.n_faces(), -1);
  for (size_t v = 0; v < prepared.vertex_map.size(); ++v) vertex[prepared.vertex_map[v]] = Index(v);
  for (size_t f = 0; f < prepared.face_map.size(); ++f) face[prepared.face_map[f]] = Index(f);
  for (size_t i = 0; i < features.size(); ++i) {
    FeaturePoint& p = features[i];
    const std::string what = raw.name + ": feature " + std::to_string(i) + ": ";
    if (p.vertex >= 0) {
      if (p.vertex >= raw.n_vertices())
        throw_invalid_input(what + "vertex " + std::to_string(p.vertex) +
                            " is out of range (the mesh has " + std::to_string(raw.n_vertices()) +
                            " vertices)");
      if (vertex[p.vertex] < 0)
        throw_invalid_input(what + "vertex " + std::to_string(p.vertex) +
                            " is not on the surface (unreferenced or removed by validation)");
      p.vertex = vertex[p.vertex];
    } else if (p.face >= 0) {
      if (p.face >= raw.n_faces())
        throw_invalid_input(what + "face " + std::to_string(p.face) +
                            " is out of range (the mesh has " + std::to_string(raw.n_faces()) +
                            " faces)");
      const Index nf = face[p.face];
      if (nf < 0)
        throw_invalid_input(what + "face " + std::to_string(p.face) + " was removed by validation");
      // Corners may have been re-ordered (re-oriented faces): carry each barycentric with its
      // vertex.
      std::array<double, 3> bary{0.0, 0.0, 0.0};
      const Face& old_face = raw.faces[p.face];
      const Face& new_face = prepared.mesh.faces[nf];
      for (int c = 0; c < 3; ++c)
        for (int d = 0; d < 3; ++d)
          if (vertex[old_face[c]] == new_face[d]) bary[d] = p.bary[c];
      p.face = nf;
      p.bary = bary;
    }
  }
  return features;
}

}  // namespace

Eigen::Quaterniond parse_quaternion(const std::string& text) {
  std::array<double, 4> v{};
  std::istringstream ss(text);
  char comma = 0;
  bool ok = static_cast<bool>(ss >> v[0]);
  for (int i = 1; i < 4 && ok; ++i) ok = (ss >> comma) && comma == ',' && (ss >> v[i]);
  std::string extra;
  if (!ok || (ss >> extra))
    throw_invalid_input("--rotation \"" + text + "\": expected qw,qx,qy,qz (four numbers)");
  Eigen::Quaterniond q(v[0], v[1], v[2], v[3]);
  if (!q.coeffs().allFinite() || q.norm() < 1e-12)
    throw_invalid_input("--rotation \"" + text + "\": a zero or non-finite quaternion");
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  return q;
}

MorphResult morph_models(std::span<const Mesh> meshes, const MorphOptions& options,
                         const Progress& progress) {
  Stopwatch total;
  const int k = static_cast<int>(meshes.size());
  if (k < 2)
    throw_invalid_input("morph: " + std::to_string(k) + " model(s) given; a morph needs 2 or more");
  if (options.n < 1 || options.n > 4096)
    throw_invalid_input("morph: -n " + std::to_string(options.n) + " is out of range 1 … 4096");
  if (options.frames != 0 && options.frames < 2)
    throw_invalid_input("morph: --frames " + std::to_string(options.frames) +
                        " must be 0 (none) or at least 2");
  if (options.align == AlignMode::Given && options.rotations.size() != 1 &&
      static_cast<int>(options.rotations.size()) != k - 1)
    throw_invalid_input("morph: " + std::to_string(options.rotations.size()) +
                        " rotations given for " + std::to_string(k) +
                        " models; give one, or one per model after the first");
  const bool constrained = !options.features.empty();
  if (constrained) {
    if (static_cast<int>(options.features.size()) != k)
      throw_invalid_input("morph: " + std::to_string(options.features.size()) +
                          " feature files for " + std::to_string(k) +
                          " models; give one per model, in the same order");
    for (int m = 1; m < k; ++m)
      if (options.features[m].size() != options.features[0].size())
        throw_invalid_input("morph: " + meshes[m].name + " has " +
                            std::to_string(options.features[m].size()) + " features but " +
                            meshes[0].name + " has " + std::to_string(options.features[0].size()) +
                            "; feature lists must correspond one to one");
    if (options.features[0].empty()) throw_invalid_input("morph: the feature lists are empty");
  }

  MorphResult result;
  result.domain = options.domain;
  result.n = options.n;
  result.models.resize(k);
  // Face features become vertices before parametrizing (the surface is unchanged).
  std::vector<Mesh> models(meshes.begin(), meshes.end());
  std::vector<std::vector<Index>> feature_vertices(k);
  if (constrained)
    for (int m = 0; m < k; ++m)
      feature_vertices[m] = make_feature_vertices(models[m], options.features[m]);

  // 1. Unconstrained parametrizations.
  Stopwatch clock;
  result.sphere_points.resize(k);
  for (int m = 0; m < k; ++m) {
    const SphereParamResult p = parametrize_sphere(
        models[m], options.param, sub_progress(progress, double(m) / k, double(m + 1) / k));
    auto& rep = result.models[m];
    rep.name = models[m].name;
    rep.vertices = models[m].n_vertices();
    rep.faces = models[m].n_faces();
    rep.stretch_efficiency_free = p.stretch_efficiency;
    rep.stretch_efficiency = p.stretch_efficiency;
    rep.flipped_triangles = p.flipped_triangles;
    rep.seconds_param = p.seconds_total;
    result.sphere_points[m] = p.sphere_points;
  }
  result.seconds_param = clock.seconds();

  // 2. Rigid alignment to model 0.
  clock.reset();
  if (options.align != AlignMode::None) {
    const SphereMapSurface base(models[0], result.sphere_points[0]);
    for (int m = 1; m < k; ++m) {
      Stopwatch one;
      const SphereMapSurface other(models[m], result.sphere_points[m]);
      auto& rep = result.models[m];
      AlignResult a;
      if (options.align == AlignMode::Automatic) {
        a = align_sphere_maps(base, other, options.alignment,
                              sub_progress(progress, double(m - 1) / (k - 1), double(m) / (k - 1)));
      } else {
        const auto& q =
            options.rotations.size() == 1 ? options.rotations[0] : options.rotations[m - 1];
        AlignOptions measure = options.alignment;
        measure.max_iterations = 0;
        a = refine_alignment(base, other, q, measure);
      }
      rep.rotation = a.rotation;
      rep.residual = a.residual;
      rep.residual_identity = a.residual_identity;
      result.sphere_points[m] = rotate_sphere_points(result.sphere_points[m], a.rotation);
      rep.seconds_align = one.seconds();
    }
  }
  result.seconds_align = clock.seconds();

  // 3. Features onto common points (choose_feature_targets), each map turned to meet them.
  clock.reset();
  if (constrained) {
    result.aligned_sphere_points = result.sphere_points;
    const size_t nfeat = feature_vertices[0].size();
    // Common targets with each model's map turned freely (choose_feature_targets).
    std::vector<std::vector<Vec3>> images(k, std::vector<Vec3>(nfeat));
    for (int m = 0; m < k; ++m)
      for (size_t i = 0; i < nfeat; ++i)
        images[m][i] = result.sphere_points[m][feature_vertices[m][i]];
    const FeatureTargets chosen = choose_feature_targets(images);
    result.feature_targets = chosen.targets;
    for (int m = 0; m < k; ++m)
      for (Vec3& q : result.sphere_points[m]) q = (chosen.rotations[m] * q).normalized();
    for (int m = 0; m < k; ++m) {
      auto& rep = result.models[m];
      rep.constrain = constrain_sphere_map(
          models[m], result.sphere_points[m], feature_vertices[m], result.feature_targets,
          options.constrain, sub_progress(progress, double(m) / k, double(m + 1) / k));
      rep.stretch_efficiency = rep.constrain.stretch_efficiency;
      rep.flipped_triangles = rep.constrain.flipped_triangles;
      rep.feature_max_error = rep.constrain.max_error;
    }
  }
  result.seconds_constrain = clock.seconds();

  // 4. Geometry images over one domain: model 0's D → M orientation for all.
  clock.reset();
  report_progress(progress, "sample", 0.0);
  RemeshOptions remesh_options;
  remesh_options.domain = options.domain;
  remesh_options.n = options.n;
  remesh_options.split = CellSplit::Domain;
  const RemeshDomain domain = prepare_remesh_domain(remesh_options);
  if (options.optimize_orientation) {
    const SphereLocator locator(result.sphere_points[0], models[0].faces);
    result.orientation =
        optimize_orientation(models[0], result.sphere_points[0], locator, domain.map).rotation;
  }
  std::vector<Vec3> queries(domain.sphere_points.size());
  for (size_t i = 0; i < queries.size(); ++i)
    queries[i] = (result.orientation.transpose() * domain.sphere_points[i]).normalized();
  std::vector<SurfaceSamples> samples;
  std::vector<std::string> names;
  for (int m = 0; m < k; ++m) {
    samples.push_back(sample_surface(models[m], result.sphere_points[m], queries));
    names.push_back(models[m].name);
    report_progress(progress, "sample", double(m + 1) / k);
  }
  result.morph = make_morphable(domain.grid, samples, names);
  result.seconds_sample = clock.seconds();
  result.seconds = total.seconds();
  return result;
}

MorphResult morph_files(std::span<const std::filesystem::path> inputs,
                        const std::filesystem::path& out_dir, const MorphOptions& options,
                        const Progress& progress) {
  if (inputs.size() < 2)
    throw_invalid_input("morph: " + std::to_string(inputs.size()) +
                        " model(s) given; a morph needs 2 or more");
  std::vector<Mesh> meshes;
  MorphOptions local = options;
  for (size_t m = 0; m < inputs.size(); ++m) {
    const Mesh raw = read_mesh(inputs[m]);
    PreparedMesh prepared = prepare_pipeline_input(raw);
    if (m < local.features.size())
      local.features[m] = renumber_features(raw, prepared, local.features[m]);
    meshes.push_back(std::move(prepared.mesh));
  }
  MorphResult result = morph_models(meshes, local, progress);
  Stopwatch clock;
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw_io_error(out_dir.string() + ": cannot create the output folder: " + ec.message());
  std::vector<Mesh> frames;
  if (options.frames > 0) {
    const auto weights = morph_path_weights(result.morph.n_models(), options.frames);
    for (size_t f = 0; f < weights.size(); ++f) {
      Mesh frame = morph_mesh(result.morph, weights[f]);
      char name[32];
      std::snprintf(name, sizeof name, "frame_%03zu.ply", f);
      write_mesh(frame, out_dir / name, {.binary = true});
      result.files.push_back(name);
      report_progress(progress, "write", double(f + 1) / weights.size());
      if (options.render_strip) frames.push_back(std::move(frame));
    }
  }
  write_morph_glb(out_dir / "morph.glb", result.morph, options.glb);
  result.files.push_back("morph.glb");
  if (options.render_strip && !frames.empty()) {
    options.render_strip(frames, out_dir / "strip.png");
    result.files.push_back("strip.png");
  }
  result.files.push_back("report.json");
  result.seconds_write = clock.seconds();
  write_string_atomically(out_dir / "report.json", morph_report(result).dump(2) + "\n");
  return result;
}

nlohmann::json morph_report(const MorphResult& r) {
  nlohmann::json j;
  j["domain"] = domain_name(r.domain);
  j["n"] = r.n;
  j["models"] = nlohmann::json::array();
  for (const auto& m : r.models) {
    nlohmann::json x = {
        {"name", m.name},
        {"vertices", m.vertices},
        {"faces", m.faces},
        {"stretch_efficiency_free", m.stretch_efficiency_free},
        {"stretch_efficiency", m.stretch_efficiency},
        {"stretch_ratio",
         m.stretch_efficiency_free > 0 ? m.stretch_efficiency / m.stretch_efficiency_free : 0.0},
        {"flipped_triangles", m.flipped_triangles},
        {"rotation", quaternion_json(m.rotation)},
        {"alignment_residual", m.residual},
        {"alignment_residual_identity", m.residual_identity},
        {"seconds_param", m.seconds_param},
        {"seconds_align", m.seconds_align}};
    if (!r.feature_targets.empty())
      x["constrain"] = {{"feature_max_error", m.feature_max_error},
                        {"steps", m.constrain.steps},
                        {"rejected_steps", m.constrain.rejected_steps},
                        {"vertex_visits", m.constrain.vertex_visits},
                        {"max_distance", m.constrain.max_distance},
                        {"stretch_efficiency_before", m.constrain.stretch_efficiency_before},
                        {"seconds", m.constrain.seconds}};
    j["models"].push_back(x);
  }
  if (!r.feature_targets.empty()) {
    j["feature_targets"] = nlohmann::json::array();
    for (const Vec3& t : r.feature_targets) j["feature_targets"].push_back({t.x(), t.y(), t.z()});
  }
  j["orientation"] = quaternion_json(Eigen::Quaterniond(r.orientation));
  j["remesh_vertices"] = r.morph.n_vertices();
  j["remesh_faces"] = r.morph.n_faces();
  j["colors"] = r.morph.has_colors();
  j["files"] = r.files;
  j["seconds"] = {{"param", r.seconds_param},         {"align", r.seconds_align},
                  {"constrain", r.seconds_constrain}, {"sample", r.seconds_sample},
                  {"write", r.seconds_write},         {"total", r.seconds + r.seconds_write}};
  return j;
}

}  // namespace globe
