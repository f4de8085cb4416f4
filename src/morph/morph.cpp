// The morph pipeline: parametrize, align, constrain, sample, write.
#include "globe/morph/morph.h"

#include <algorithm>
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
#include "globe/render/render.h"
#include "globe/sphere/param_file.h"
#include "globe/sphere/stretch.h"

namespace globe {

namespace {

// A per-model sub-task's progress under its own stage name ("param 2/3 optimize"), so that the
// fractions of one model's stages are not mixed with the next model's.
Progress model_progress(const Progress& progress, const std::string& prefix, int m, int k) {
  if (!progress) return {};
  const std::string head = prefix + " " + std::to_string(m + 1) + "/" + std::to_string(k);
  return [=](std::string_view stage, double f) {
    return progress(stage == prefix ? head : head + " " + std::string(stage), f);
  };
}

std::string feature_list_name(const MorphOptions& o, const std::string& model, size_t m) {
  if (m < o.feature_names.size() && !o.feature_names[m].empty()) return o.feature_names[m];
  return "the features of " + model;
}

// The feature lists against the models as given (file numbering): one list per model, equal
// lengths, every index in range, no vertex twice. One line each, naming the list and the model.
void check_feature_lists(const MorphOptions& o, std::span<const std::string> names,
                         std::span<const Index> vertices, std::span<const Index> faces) {
  const size_t k = names.size();
  if (o.features.empty()) return;
  if (o.features.size() != k)
    throw_invalid_input("morph: " + std::to_string(o.features.size()) + " feature lists for " +
                        std::to_string(k) + " models; give one per model, in the same order");
  if (o.features[0].empty())
    throw_invalid_input("morph: " + feature_list_name(o, names[0], 0) +
                        " lists no feature; give at least one point per model");
  for (size_t m = 1; m < k; ++m)
    if (o.features[m].size() != o.features[0].size())
      throw_invalid_input("morph: " + feature_list_name(o, names[m], m) + " lists " +
                          std::to_string(o.features[m].size()) + " features but " +
                          feature_list_name(o, names[0], 0) + " lists " +
                          std::to_string(o.features[0].size()) +
                          "; the lists must name corresponding points in the same order");
  for (size_t m = 0; m < k; ++m) {
    const std::string list = feature_list_name(o, names[m], m);
    std::vector<std::pair<Index, size_t>> used;
    for (size_t i = 0; i < o.features[m].size(); ++i) {
      const FeaturePoint& p = o.features[m][i];
      if (p.vertex >= 0) {
        if (p.vertex >= vertices[m])
          throw_invalid_input(list + ": feature " + std::to_string(i) + " is vertex " +
                              std::to_string(p.vertex) + " but " + names[m] + " has " +
                              std::to_string(vertices[m]) +
                              " vertices; indices count from 0 in the file's vertex order");
        used.emplace_back(p.vertex, i);
      } else if (p.face >= faces[m]) {
        throw_invalid_input(list + ": feature " + std::to_string(i) + " is in face " +
                            std::to_string(p.face) + " but " + names[m] + " has " +
                            std::to_string(faces[m]) +
                            " faces; indices count from 0 in the file's face order");
      } else if (p.face < 0) {
        throw_invalid_input(list + ": feature " + std::to_string(i) +
                            " names neither a vertex nor a face");
      }
    }
    std::sort(used.begin(), used.end());
    for (size_t j = 1; j < used.size(); ++j)
      if (used[j].first == used[j - 1].first)
        throw_invalid_input(list + ": features " + std::to_string(used[j - 1].second) + " and " +
                            std::to_string(used[j].second) + " are both vertex " +
                            std::to_string(used[j].first) + " of " + names[m] +
                            "; give each feature its own vertex");
  }
}

// Model m's positions placed at model 0's centroid and size, turned by Q.
void place(std::vector<Vec3>& positions, const SurfaceNormalization& own,
           const SurfaceNormalization& base, const Mat3& Q, MorphModelReport& rep) {
  const double scale = base.scale / own.scale;
  for (Vec3& p : positions) p = base.centroid + scale * (Q * (p - own.centroid));
  rep.centroid = own.centroid;
  rep.scale = scale;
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

namespace {

// morph_models, or morph_parametrized when `given` holds every model's map (then not
// parametrized again: its stretch is measured).
MorphResult morph_impl(std::span<const Mesh> meshes, const std::vector<std::vector<Vec3>>* given,
                       const MorphOptions& options, const Progress& progress) {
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
  {
    std::vector<std::string> names;
    std::vector<Index> nv, nf;
    for (const Mesh& mesh : meshes) {
      names.push_back(mesh.name.empty() ? "model " + std::to_string(names.size()) : mesh.name);
      nv.push_back(mesh.n_vertices());
      nf.push_back(mesh.n_faces());
    }
    check_feature_lists(options, names, nv, nf);
  }

  MorphResult result;
  result.domain = options.domain;
  result.n = options.n;
  result.frames = options.frames;
  result.align = options.align == AlignMode::Automatic ? "automatic"
                 : options.align == AlignMode::None    ? "none"
                                                       : "given";
  result.normalized = options.normalize;
  result.models.resize(k);
  if (given) {
    if (static_cast<int>(given->size()) != k)
      throw_invalid_input("morph: " + std::to_string(given->size()) + " sphere maps for " +
                          std::to_string(k) + " models; give one per model");
    for (int m = 0; m < k; ++m)
      if ((*given)[m].size() != meshes[m].positions.size())
        throw_invalid_input(meshes[m].name + ": " + std::to_string((*given)[m].size()) +
                            " sphere points for " + std::to_string(meshes[m].n_vertices()) +
                            " vertices; pass the parametrization of this mesh");
    if (constrained)
      for (const auto& list : options.features)
        for (const FeaturePoint& p : list)
          if (p.vertex < 0)
            throw_invalid_input(
                "morph: a face feature splits its face, which a given sphere "
                "map does not cover; give the nearest vertex instead");
  }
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
    SphereParamResult p;
    if (given) {
      const StretchResult st = measure_stretch(models[m], (*given)[m], options.param.stretch);
      if (st.flipped_triangles > 0)
        throw_invalid_input(models[m].name + ": the given sphere map folds " +
                            std::to_string(st.flipped_triangles) +
                            " triangles; pass an embedding (globe param / globe remesh output)");
      p.sphere_points = (*given)[m];
      p.stretch_efficiency = st.stretch_efficiency;
      p.rms_stretch = st.rms_stretch;
      p.flipped_triangles = 0;
    } else {
      p = parametrize_sphere(models[m], options.param, model_progress(progress, "param", m, k));
    }
    auto& rep = result.models[m];
    rep.name = models[m].name;
    rep.vertices = models[m].n_vertices();
    rep.faces = models[m].n_faces();
    rep.stretch_efficiency_free = p.stretch_efficiency;
    rep.stretch_efficiency = p.stretch_efficiency;
    rep.flipped_triangles = p.flipped_triangles;
    rep.seconds_param = p.seconds_total;
    rep.param_converged = p.converged;
    rep.rms_stretch = p.rms_stretch;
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
                              model_progress(progress, "align", m - 1, k - 1));
      } else {
        const auto& q =
            options.rotations.size() == 1 ? options.rotations[0] : options.rotations[m - 1];
        AlignOptions measure = options.alignment;
        measure.max_iterations = 0;
        a = refine_alignment(base, other, q, measure);
      }
      rep.rotation = a.rotation;
      rep.surface_rotation = a.surface_rotation;
      if (options.align == AlignMode::Automatic) rep.alignment = a;
      rep.residual = a.residual;
      rep.residual_identity = a.residual_identity;
      result.sphere_points[m] = rotate_sphere_points(result.sphere_points[m], a.rotation);
      rep.seconds_align = one.seconds();
    }
  }
  result.seconds_align = clock.seconds();

  // 3. Features onto common points: the normalized mean of the aligned images.
  clock.reset();
  if (constrained) {
    result.aligned_sphere_points = result.sphere_points;
    const size_t nfeat = feature_vertices[0].size();
    result.feature_targets.resize(nfeat);
    for (size_t i = 0; i < nfeat; ++i) {
      Vec3 sum = Vec3::Zero();
      for (int m = 0; m < k; ++m) sum += result.sphere_points[m][feature_vertices[m][i]];
      if (sum.norm() < 1e-6)
        throw_invalid_input("morph: feature " + std::to_string(i) +
                            " lands on opposite sides of the sphere in the models; check the "
                            "feature files' order");
      result.feature_targets[i] = sum.normalized();
    }
    for (int m = 0; m < k; ++m) {
      auto& rep = result.models[m];
      rep.constrain = constrain_sphere_map(models[m], result.sphere_points[m], feature_vertices[m],
                                           result.feature_targets, options.constrain,
                                           model_progress(progress, "constrain", m, k));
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
  const SurfaceNormalization base = surface_normalization(models[0]);
  for (int m = 0; m < k; ++m) {
    samples.push_back(sample_surface(models[m], result.sphere_points[m], queries));
    names.push_back(models[m].name);
    if (options.normalize && m > 0)
      place(samples.back().positions, surface_normalization(models[m]), base,
            result.models[m].surface_rotation.toRotationMatrix(), result.models[m]);
    report_progress(progress, "sample", double(m + 1) / k);
  }
  result.morph = make_morphable(domain.grid, samples, names);
  result.seconds_sample = clock.seconds();
  result.seconds = total.seconds();
  return result;
}

}  // namespace

MorphResult morph_models(std::span<const Mesh> meshes, const MorphOptions& options,
                         const Progress& progress) {
  return morph_impl(meshes, nullptr, options, progress);
}

MorphResult morph_parametrized(std::span<const Mesh> meshes,
                               std::span<const std::vector<Vec3>> sphere_points,
                               const MorphOptions& options, const Progress& progress) {
  const std::vector<std::vector<Vec3>> maps(sphere_points.begin(), sphere_points.end());
  return morph_impl(meshes, &maps, options, progress);
}

namespace {

// One domain and n for every folder (and the asked ones unless the folders set them).
void check_image_grids(std::span<const GeometryImageFolder> images,
                       std::span<const std::string> names, const MorphOptions& options) {
  const int k = static_cast<int>(images.size());
  auto name_of = [&](int m) {
    return m < static_cast<int>(names.size()) ? names[m] : "model " + std::to_string(m);
  };
  auto grid_of = [&](int m) {
    return domain_name(images[m].domain) + " n=" + std::to_string(images[m].n);
  };
  for (int m = 1; m < k; ++m)
    if (images[m].domain != images[0].domain || images[m].n != images[0].n)
      throw_invalid_input("morph: " + name_of(m) + " is a geometry image over " + grid_of(m) +
                          " but " + name_of(0) + " is over " + grid_of(0) +
                          "; remesh both over one domain and n (globe remesh MODEL --domain " +
                          domain_name(images[0].domain) + " -n " + std::to_string(images[0].n) +
                          " -o DIR)");
  if (!options.inputs_set_grid && (images[0].domain != options.domain || images[0].n != options.n))
    throw_invalid_input("morph: the geometry images are over " + grid_of(0) + " (" + name_of(0) +
                        ") but --domain " + domain_name(options.domain) + " -n " +
                        std::to_string(options.n) +
                        " was asked; leave out --domain and -n, or remesh the models over those");
}

}  // namespace

MorphResult morph_geometry_images(std::span<const GeometryImageFolder> images,
                                  std::span<const std::string> names, const MorphOptions& options) {
  Stopwatch total;
  const int k = static_cast<int>(images.size());
  if (k < 2)
    throw_invalid_input("morph: " + std::to_string(k) + " model(s) given; a morph needs 2 or more");
  auto name_of = [&](int m) {
    return m < static_cast<int>(names.size()) ? names[m] : "model " + std::to_string(m);
  };
  check_image_grids(images, names, options);
  if (!options.features.empty())
    throw_invalid_input(
        "morph: --features needs the meshes (their maps are constrained here); "
        "pass the models' mesh files instead of geometry-image folders");
  if (options.align == AlignMode::Given)
    throw_invalid_input(
        "morph: --rotation needs the meshes (geometry images are used as "
        "sampled); pass the models' mesh files instead of geometry-image folders");
  MorphResult result;
  result.domain = images[0].domain;
  result.n = images[0].n;
  result.frames = options.frames;
  result.align = "none (geometry images)";
  result.normalized = options.normalize;
  result.models.resize(k);
  Stopwatch clock;
  std::vector<SurfaceSamples> samples(k);
  std::vector<std::string> model_names;
  for (int m = 0; m < k; ++m) {
    samples[m].positions = images[m].positions;
    samples[m].colors = images[m].colors;
    samples[m].valid = images[m].valid;
    samples[m].invalid_samples = images[m].invalid_samples();
    model_names.push_back(name_of(m));
    auto& rep = result.models[m];
    rep.name = name_of(m);
    rep.input = "geometry image";
  }
  MorphableGeometryImage morph = make_morphable(images[0].grid, samples, model_names);
  if (options.normalize) {
    // The remesh vertices stand in for the surfaces: the images sample them densely.
    Mesh base_mesh;
    base_mesh.faces = morph.faces;
    base_mesh.positions = morph.positions[0];
    const SurfaceNormalization base = surface_normalization(base_mesh);
    for (int m = 1; m < k; ++m) {
      Mesh mesh;
      mesh.name = name_of(m);
      mesh.faces = morph.faces;
      mesh.positions = morph.positions[m];
      place(morph.positions[m], surface_normalization(mesh), base, Mat3::Identity(),
            result.models[m]);
    }
  }
  for (int m = 0; m < k; ++m) {
    result.models[m].vertices = morph.n_vertices();
    result.models[m].faces = morph.n_faces();
  }
  result.morph = std::move(morph);
  result.seconds_sample = clock.seconds();
  result.seconds = total.seconds();
  return result;
}

void write_morph_files(MorphResult& result, const std::filesystem::path& out_dir,
                       const MorphOptions& options, const Progress& progress) {
  Stopwatch clock;
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw_io_error(out_dir.string() + ": cannot create the output folder: " + ec.message());
  if (options.frames > 0) {
    const auto weights = morph_path_weights(result.morph.n_models(), options.frames);
    for (size_t f = 0; f < weights.size(); ++f) {
      const Mesh frame = morph_mesh(result.morph, weights[f]);
      char name[32];
      std::snprintf(name, sizeof name, "frame_%03zu.ply", f);
      write_mesh(frame, out_dir / name, {.binary = true});
      result.files.push_back(name);
      report_progress(progress, "write", double(f + 1) / weights.size());
    }
  }
  write_morph_glb(out_dir / "morph.glb", result.morph, options.glb);
  result.files.push_back("morph.glb");
  result.seconds_write = clock.seconds();
  if (options.strip.panels > 0) {
    clock.reset();
    report_progress(progress, "strip", 0.0);
    write_picture(out_dir / "strip.png", morph_strip(result.morph, options.strip));
    result.files.push_back("strip.png");
    result.seconds_strip = clock.seconds();
    report_progress(progress, "strip", 1.0);
  }
  result.files.push_back("report.json");
  write_string_atomically(out_dir / "report.json", morph_report(result).dump(2) + "\n");
}

namespace {

bool is_geometry_image_folder(const std::filesystem::path& p) {
  std::error_code ec;
  return std::filesystem::is_directory(p, ec);
}

}  // namespace

MorphResult morph_files(std::span<const std::filesystem::path> inputs,
                        const std::filesystem::path& out_dir, const MorphOptions& options,
                        const Progress& progress) {
  if (inputs.size() < 2)
    throw_invalid_input("morph: " + std::to_string(inputs.size()) +
                        " model(s) given; a morph needs 2 or more");
  // Options are checked before minutes of parametrization.
  if (options.strip.panels != 0 && options.strip.panels < 2)
    throw_invalid_input("morph: --strip " + std::to_string(options.strip.panels) +
                        " panels; give 0 (no strip) or at least 2");
  size_t folders = 0;
  for (const auto& p : inputs) folders += is_geometry_image_folder(p) ? 1 : 0;
  if (folders > 0 && folders < inputs.size()) {
    std::string folder, mesh;
    for (const auto& p : inputs) (is_geometry_image_folder(p) ? folder : mesh) = p.string();
    throw_invalid_input("morph: " + mesh + " is a mesh but " + folder +
                        " is a geometry-image folder; pass only meshes (parametrized and aligned "
                        "here) or only folders of `globe remesh` over one domain and n");
  }
  MorphResult result;
  if (folders > 0) {
    std::vector<GeometryImageFolder> images;
    std::vector<std::string> names;
    bool have_maps = options.align != AlignMode::None;
    std::string without;
    for (const auto& p : inputs) {
      images.push_back(read_geometry_image_folder(p));
      names.push_back(p.string());
      std::error_code ec;
      if (!std::filesystem::exists(p / "input.ply", ec)) {
        have_maps = false;
        if (without.empty()) without = p.string();
      }
    }
    if (have_maps) {
      // The folders' own parametrizations (input.ply, as `globe remesh` writes it): aligned and
      // sampled again over the folders' domain and n, so that the pixels correspond.
      check_image_grids(images, names, options);
      MorphOptions local = options;
      local.domain = images[0].domain;
      local.n = images[0].n;
      std::vector<Mesh> meshes;
      std::vector<std::vector<Vec3>> maps;
      for (size_t m = 0; m < inputs.size(); ++m) {
        ParamFile f = read_param_file(inputs[m] / "input.ply");
        f.mesh.name = names[m];
        meshes.push_back(std::move(f.mesh));
        maps.push_back(std::move(f.sphere_points));
      }
      images.clear();
      result = morph_parametrized(meshes, maps, local, progress);
      for (auto& rep : result.models) rep.input = "geometry-image folder (input.ply)";
    } else {
      result = morph_geometry_images(images, names, options);
      if (options.align != AlignMode::None)
        result.notes.push_back(without +
                               " has no input.ply (its parametrization): the geometry images are "
                               "morphed as sampled, not aligned");
    }
  } else {
    std::vector<Mesh> meshes;
    MorphOptions local = options;
    std::vector<Mesh> raws;
    for (const auto& p : inputs) raws.push_back(read_mesh(p));
    {
      std::vector<std::string> names;
      std::vector<Index> nv, nf;
      for (const Mesh& raw : raws) {
        names.push_back(raw.name);
        nv.push_back(raw.n_vertices());
        nf.push_back(raw.n_faces());
      }
      check_feature_lists(options, names, nv, nf);
    }
    for (size_t m = 0; m < raws.size(); ++m) {
      PreparedMesh prepared = prepare_pipeline_input(raws[m]);
      if (m < local.features.size())
        local.features[m] = renumber_features(raws[m], prepared, local.features[m]);
      meshes.push_back(std::move(prepared.mesh));
    }
    raws.clear();
    result = morph_models(meshes, local, progress);
  }
  if (!out_dir.empty()) write_morph_files(result, out_dir, options, progress);
  return result;
}

nlohmann::json morph_report(const MorphResult& r) {
  nlohmann::json j;
  j["domain"] = domain_name(r.domain);
  j["n"] = r.n;
  j["frames"] = r.frames;
  j["align"] = r.align;
  j["normalize"] = r.normalized;
  j["models"] = nlohmann::json::array();
  for (const auto& m : r.models) {
    nlohmann::json x = {{"name", m.name},
                        {"input", m.input},
                        {"vertices", m.vertices},
                        {"faces", m.faces},
                        {"placement",
                         {{"centroid", {m.centroid.x(), m.centroid.y(), m.centroid.z()}},
                          {"scale", m.scale},
                          {"rotation", quaternion_json(m.surface_rotation)}}}};
    if (m.input != "geometry image") {
      x["stretch_efficiency_free"] = m.stretch_efficiency_free;
      x["stretch_efficiency"] = m.stretch_efficiency;
      x["stretch_ratio"] =
          m.stretch_efficiency_free > 0 ? m.stretch_efficiency / m.stretch_efficiency_free : 0.0;
      x["rms_stretch_free"] = m.rms_stretch;
      x["param_converged"] = m.param_converged;
      x["flipped_triangles"] = m.flipped_triangles;
      x["rotation"] = quaternion_json(m.rotation);
      x["surface_rotation"] = quaternion_json(m.surface_rotation);
      x["alignment_residual"] = m.residual;
      x["alignment_residual_identity"] = m.residual_identity;
      if (m.alignment.evaluations > 0)
        x["alignment_search"] = {{"residual_search", m.alignment.residual_search},
                                 {"evaluations", m.alignment.evaluations},
                                 {"iterations", m.alignment.iterations},
                                 {"seconds", m.alignment.seconds}};
      x["seconds_param"] = m.seconds_param;
      x["seconds_align"] = m.seconds_align;
    }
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
  j["notes"] = r.notes;
  j["seconds"] = {{"param", r.seconds_param},
                  {"align", r.seconds_align},
                  {"constrain", r.seconds_constrain},
                  {"sample", r.seconds_sample},
                  {"write", r.seconds_write},
                  {"strip", r.seconds_strip},
                  {"total", r.seconds + r.seconds_write + r.seconds_strip}};
  return j;
}

}  // namespace globe
