// Morphable geometry images: shared connectivity, per-model positions, blending and glTF export.
#include "globe/morph/morphable.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

#include "globe/core/atomic_file.h"
#include "globe/core/error.h"
#include "globe/remesh/remesh.h"
#include "mesh/detail/gltf_buffers.h"

namespace globe {

MorphableGeometryImage make_morphable(const DomainGrid& grid,
                                      std::span<const SurfaceSamples> samples,
                                      std::span<const std::string> names) {
  if (samples.size() < 2)
    throw_invalid_input("morph: " + std::to_string(samples.size()) +
                        " model(s) given; a morph needs at least 2");
  auto name_of = [&](size_t m) {
    return m < names.size() && !names[m].empty() ? names[m] : "model " + std::to_string(m);
  };
  for (size_t m = 0; m < samples.size(); ++m) {
    if (static_cast<Index>(samples[m].positions.size()) != grid.n_samples())
      throw_invalid_input(name_of(m) + ": " + std::to_string(samples[m].positions.size()) +
                          " samples, the grid has " + std::to_string(grid.n_samples()) +
                          "; remesh every model over the same domain and n");
    if (samples[m].invalid_samples > 0)
      throw_invalid_input(name_of(m) + ": " + std::to_string(samples[m].invalid_samples) +
                          " samples in hole faces; morphing needs closed models without holes");
  }
  MorphableGeometryImage out;
  out.grid = grid;
  // The domain's own split: the same triangles whatever the models' surfaces are.
  const GridRemesh remesh = build_remesh(grid, samples[0], {.split = CellSplit::Domain});
  out.faces = remesh.mesh.faces;
  out.sample_to_vertex = remesh.sample_to_vertex;
  out.vertex_sample.assign(remesh.mesh.positions.size(), -1);
  for (Index s = 0; s < grid.n_samples(); ++s) {
    const Index v = remesh.sample_to_vertex[s];
    if (v >= 0 && out.vertex_sample[v] < 0) out.vertex_sample[v] = s;
  }
  bool all_colors = true;
  for (size_t m = 0; m < samples.size(); ++m) {
    out.names.push_back(name_of(m));
    std::vector<Vec3> p(out.vertex_sample.size());
    for (size_t v = 0; v < p.size(); ++v) p[v] = samples[m].positions[out.vertex_sample[v]];
    out.positions.push_back(std::move(p));
    all_colors = all_colors && !samples[m].colors.empty();
  }
  if (all_colors) {
    for (const auto& s : samples) {
      std::vector<Vec3f> c(out.vertex_sample.size());
      for (size_t v = 0; v < c.size(); ++v) c[v] = s.colors[out.vertex_sample[v]];
      out.colors.push_back(std::move(c));
    }
  }
  return out;
}

Mesh morph_mesh(const MorphableGeometryImage& morph, std::span<const double> weights) {
  const int k = morph.n_models();
  if (static_cast<int>(weights.size()) != k)
    throw_invalid_input("morph: " + std::to_string(weights.size()) + " weights for " +
                        std::to_string(k) + " models; give one weight per model");
  for (double w : weights)
    if (!std::isfinite(w)) throw_invalid_input("morph: a weight is not finite");
  Mesh mesh;
  mesh.faces = morph.faces;
  const Index nv = morph.n_vertices();
  mesh.positions.assign(nv, Vec3::Zero());
  for (int m = 0; m < k; ++m) {
    if (weights[m] == 0.0) continue;
    const auto& p = morph.positions[m];
    for (Index v = 0; v < nv; ++v) mesh.positions[v] += weights[m] * p[v];
  }
  if (morph.has_colors()) {
    mesh.colors.assign(nv, Vec3f::Zero());
    for (int m = 0; m < k; ++m) {
      const float w = static_cast<float>(weights[m]);
      if (w == 0.0f) continue;
      for (Index v = 0; v < nv; ++v) mesh.colors[v] += w * morph.colors[m][v];
    }
    for (auto& c : mesh.colors) c = c.cwiseMax(0.0f).cwiseMin(1.0f);
  }
  mesh.normals = vertex_normals(mesh);
  return mesh;
}

std::vector<std::vector<double>> morph_path_weights(int models, int frames) {
  if (models < 2) throw_invalid_input("morph: a morph needs at least 2 models");
  if (frames < 2)
    throw_invalid_input("morph: --frames must be at least 2 (got " + std::to_string(frames) + ")");
  std::vector<std::vector<double>> out;
  for (int f = 0; f < frames; ++f) {
    const double t = static_cast<double>(f) / (frames - 1) * (models - 1);
    const int seg = std::min(static_cast<int>(std::floor(t)), models - 2);
    const double u = t - seg;
    std::vector<double> w(models, 0.0);
    w[seg] = 1.0 - u;
    w[seg + 1] = u;
    out.push_back(std::move(w));
  }
  return out;
}

namespace {

// Unit float normals: renormalized after the conversion to float so that the validator's
// unit-length check (|n| − 1 < 5e-4) holds; a zero normal becomes +z.
std::vector<float> float_normals(const std::vector<Vec3>& normals) {
  std::vector<float> out(normals.size() * 3);
  for (size_t v = 0; v < normals.size(); ++v) {
    Vec3f n = normals[v].cast<float>();
    const float len = n.norm();
    n = len > 0.0f && std::isfinite(len) ? Vec3f(n / len) : Vec3f(0.0f, 0.0f, 1.0f);
    for (int c = 0; c < 3; ++c) out[3 * v + c] = n[c];
  }
  return out;
}

}  // namespace

void write_morph_glb(const std::filesystem::path& path, const MorphableGeometryImage& morph,
                     const MorphGlbOptions& options) {
  const int k = morph.n_models();
  if (k < 2) throw_invalid_input("morph: a morph needs at least 2 models");
  if (!(options.seconds_per_transition >= 0.0))
    throw_invalid_input("morph: seconds_per_transition must be ≥ 0");
  const Index nv = morph.n_vertices();

  // Positions relative to the base model's bounding-box centre (the node's translation): float
  // keeps precision on the model's own scale wherever it sits.
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const auto& p : morph.positions[0]) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Vec3 center = nv > 0 ? Vec3(0.5 * (lo + hi)) : Vec3::Zero();

  std::vector<std::vector<float>> pos(k), nrm(k);
  for (int m = 0; m < k; ++m) {
    pos[m].resize(3 * static_cast<size_t>(nv));
    for (Index v = 0; v < nv; ++v)
      for (int c = 0; c < 3; ++c)
        pos[m][3 * v + c] = static_cast<float>(morph.positions[m][v][c] - center[c]);
    Mesh mesh;
    mesh.positions = morph.positions[m];
    mesh.faces = morph.faces;
    nrm[m] = float_normals(vertex_normals(mesh));
  }

  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = std::string("globe ") + GLOBE_VERSION + " morph";
  model.buffers.resize(1);
  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  prim.attributes["POSITION"] =
      detail::add_gltf_floats(model, pos[0], 3, TINYGLTF_TYPE_VEC3, detail::kGltfArrayBuffer, true);
  prim.attributes["NORMAL"] = detail::add_gltf_floats(model, nrm[0], 3, TINYGLTF_TYPE_VEC3,
                                                      detail::kGltfArrayBuffer, false);
  if (morph.has_colors()) {
    std::vector<float> col(3 * static_cast<size_t>(nv));
    for (Index v = 0; v < nv; ++v)
      for (int c = 0; c < 3; ++c) col[3 * v + c] = std::clamp(morph.colors[0][v][c], 0.0f, 1.0f);
    prim.attributes["COLOR_0"] =
        detail::add_gltf_floats(model, col, 3, TINYGLTF_TYPE_VEC3, detail::kGltfArrayBuffer, false);
  }
  {
    std::vector<std::uint32_t> idx;
    idx.reserve(3 * morph.faces.size());
    for (const Face& f : morph.faces)
      for (Index c : f) idx.push_back(static_cast<std::uint32_t>(c));
    tinygltf::Accessor a;
    a.bufferView =
        detail::add_gltf_view(model, idx.data(), idx.size() * 4, detail::kGltfElementArrayBuffer);
    a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    a.type = TINYGLTF_TYPE_SCALAR;
    a.count = idx.size();
    model.accessors.push_back(a);
    prim.indices = static_cast<int>(model.accessors.size()) - 1;
  }
  for (int m = 1; m < k; ++m) {
    std::vector<float> dp(pos[m].size()), dn(nrm[m].size());
    for (size_t i = 0; i < dp.size(); ++i) dp[i] = pos[m][i] - pos[0][i];
    for (size_t i = 0; i < dn.size(); ++i) dn[i] = nrm[m][i] - nrm[0][i];
    std::map<std::string, int> target;
    target["POSITION"] =
        detail::add_gltf_floats(model, dp, 3, TINYGLTF_TYPE_VEC3, detail::kGltfArrayBuffer, true);
    target["NORMAL"] =
        detail::add_gltf_floats(model, dn, 3, TINYGLTF_TYPE_VEC3, detail::kGltfArrayBuffer, false);
    prim.targets.push_back(std::move(target));
  }
  tinygltf::Material mat;
  mat.name = "morph";
  mat.pbrMetallicRoughness.metallicFactor = 0.0;
  mat.pbrMetallicRoughness.roughnessFactor = 0.8;
  model.materials.push_back(mat);
  prim.material = 0;

  tinygltf::Mesh gmesh;
  gmesh.name = "morph";
  gmesh.primitives.push_back(prim);
  gmesh.weights.assign(k - 1, 0.0);
  for (const auto& name : morph.names) gmesh.name += (gmesh.name == "morph" ? ": " : " → ") + name;
  model.meshes.push_back(gmesh);
  tinygltf::Node node;
  node.mesh = 0;
  node.name = "morph";
  if (center != Vec3::Zero()) node.translation = {center.x(), center.y(), center.z()};
  model.nodes.push_back(node);
  tinygltf::Scene scene;
  scene.nodes.push_back(0);
  model.scenes.push_back(scene);
  model.defaultScene = 0;

  if (options.seconds_per_transition > 0.0) {
    // One keyframe per model: LINEAR interpolation between them is exactly the path of
    // morph_path_weights (target m−1 carries model m's weight; model 0 is the base).
    std::vector<float> times, values;
    for (int m = 0; m < k; ++m) {
      times.push_back(static_cast<float>(m * options.seconds_per_transition));
      for (int t = 1; t < k; ++t) values.push_back(t == m ? 1.0f : 0.0f);
    }
    tinygltf::AnimationSampler sampler;
    sampler.input = detail::add_gltf_floats(model, times, 1, TINYGLTF_TYPE_SCALAR, 0, true);
    sampler.output = detail::add_gltf_floats(model, values, 1, TINYGLTF_TYPE_SCALAR, 0, false);
    sampler.interpolation = "LINEAR";
    tinygltf::AnimationChannel channel;
    channel.sampler = 0;
    channel.target_node = 0;
    channel.target_path = "weights";
    tinygltf::Animation animation;
    animation.name = "morph";
    animation.samplers.push_back(sampler);
    animation.channels.push_back(channel);
    model.animations.push_back(animation);
  }
  model.buffers[0].data.resize((model.buffers[0].data.size() + 3) / 4 * 4, 0);

  std::ostringstream out;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&model, out, false, true))
    throw_io_error(path.string() + ": tinygltf could not serialize the glTF model");
  write_string_atomically(path, out.str());
}

}  // namespace globe
