// glTF 2.0 binary (.glb) writing through tinygltf. What the Khronos validator checks, and so
// what is done here: POSITION has min/max; NORMAL is unit length (renormalized in float, a zero
// normal replaced by its faces' normal); COLOR_0 in [0, 1]; buffer views 4-byte aligned. The
// positions are stored relative to their bounding-box centre, which becomes the node's
// translation, so a model far from the origin keeps float precision on its own scale.
#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

#include "globe/core/error.h"
#include "globe/mesh/io.h"
#include "mesh/detail/gltf_buffers.h"
#include "mesh/detail/gltf_write.h"

namespace globe::detail {

std::string format_glb(const Mesh& mesh, const WriteOptions& options) {
  const std::size_t nv = mesh.positions.size();
  if (nv == 0) throw_invalid_input(mesh.name + ": cannot write glTF: the mesh has no vertices");
  const bool write_normals = options.write_attributes && mesh.has_normals();
  const bool write_colors = options.write_attributes && mesh.has_colors();
  const bool texture = !options.gltf_texture_png.empty();
  const bool write_texcoords = (options.write_attributes || texture) && mesh.has_texcoords();
  if (texture && !mesh.has_texcoords())
    throw_invalid_input(mesh.name +
                        ": cannot embed a glTF texture: the mesh has no texture coordinates");

  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = std::string("globe ") + GLOBE_VERSION;
  model.buffers.emplace_back();

  Vec3 lo = mesh.positions[0], hi = lo;
  for (const Vec3& p : mesh.positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Vec3 center = 0.5 * (lo + hi);

  tinygltf::Primitive prim;
  std::vector<float> xyz(nv * 3);
  for (std::size_t v = 0; v < nv; ++v)
    for (int k = 0; k < 3; ++k)
      xyz[v * 3 + k] = static_cast<float>(mesh.positions[v][k] - center[k]);
  prim.attributes["POSITION"] =
      add_gltf_floats(model, xyz, 3, TINYGLTF_TYPE_VEC3, kGltfArrayBuffer, true);

  if (write_normals) {
    // Face normals summed per vertex stand in for zero or non-finite stored normals.
    std::vector<Vec3> fallback;
    std::vector<float> nrm(nv * 3);
    for (std::size_t v = 0; v < nv; ++v) {
      Vec3f n = mesh.normals[v].cast<float>();
      float len = n.norm();
      if (!(len > 1e-20f) || !std::isfinite(len)) {
        if (fallback.empty()) {
          fallback.assign(nv, Vec3::Zero());
          for (const Face& f : mesh.faces) {
            const Vec3 fn = (mesh.positions[f[1]] - mesh.positions[f[0]])
                                .cross(mesh.positions[f[2]] - mesh.positions[f[0]]);
            for (Index w : f) fallback[w] += fn;
          }
        }
        n = fallback[v].cast<float>();
        len = n.norm();
        if (!(len > 1e-20f) || !std::isfinite(len)) n = Vec3f::UnitZ(), len = 1.0f;
      }
      n /= len;
      for (int k = 0; k < 3; ++k) nrm[v * 3 + k] = n[k];
    }
    prim.attributes["NORMAL"] =
        add_gltf_floats(model, nrm, 3, TINYGLTF_TYPE_VEC3, kGltfArrayBuffer, false);
  }
  if (write_colors) {
    std::vector<float> rgb(nv * 3);
    for (std::size_t v = 0; v < nv; ++v)
      for (int k = 0; k < 3; ++k) {
        const float c = mesh.colors[v][k];
        rgb[v * 3 + k] = c >= 0.0f ? std::min(c, 1.0f) : 0.0f;  // NaN -> 0
      }
    prim.attributes["COLOR_0"] =
        add_gltf_floats(model, rgb, 3, TINYGLTF_TYPE_VEC3, kGltfArrayBuffer, false);
  }
  if (write_texcoords) {
    // globe's texture coordinates have v up (OBJ, PLY); glTF's image origin is the top left.
    std::vector<float> uv(nv * 2);
    for (std::size_t v = 0; v < nv; ++v) {
      uv[v * 2] = static_cast<float>(mesh.texcoords[v].x());
      uv[v * 2 + 1] = static_cast<float>(1.0 - mesh.texcoords[v].y());
    }
    prim.attributes["TEXCOORD_0"] =
        add_gltf_floats(model, uv, 2, TINYGLTF_TYPE_VEC2, kGltfArrayBuffer, false);
  }

  if (mesh.faces.empty()) {
    prim.mode = TINYGLTF_MODE_POINTS;
  } else {
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    tinygltf::Accessor a;
    a.count = mesh.faces.size() * 3;
    a.type = TINYGLTF_TYPE_SCALAR;
    if (nv <= 65535) {
      std::vector<std::uint16_t> idx;
      idx.reserve(a.count);
      for (const Face& f : mesh.faces)
        for (Index v : f) idx.push_back(static_cast<std::uint16_t>(v));
      a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
      a.bufferView = add_gltf_view(model, idx.data(), idx.size() * 2, kGltfElementArrayBuffer);
    } else {
      std::vector<std::uint32_t> idx;
      idx.reserve(a.count);
      for (const Face& f : mesh.faces)
        for (Index v : f) idx.push_back(static_cast<std::uint32_t>(v));
      a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
      a.bufferView = add_gltf_view(model, idx.data(), idx.size() * 4, kGltfElementArrayBuffer);
    }
    model.accessors.push_back(a);
    prim.indices = static_cast<int>(model.accessors.size() - 1);
  }

  tinygltf::Material mat;
  mat.name = "surface";
  mat.pbrMetallicRoughness.baseColorFactor = {0.8, 0.8, 0.8, 1.0};
  mat.pbrMetallicRoughness.metallicFactor = 0.0;
  mat.pbrMetallicRoughness.roughnessFactor = 0.7;
  if (texture) {
    tinygltf::Image image;
    image.mimeType = "image/png";
    image.bufferView =
        add_gltf_view(model, options.gltf_texture_png.data(), options.gltf_texture_png.size(), 0);
    model.bufferViews.back().target = 0;  // image data is no vertex or index buffer
    model.images.push_back(image);
    tinygltf::Sampler sampler;
    sampler.magFilter = TINYGLTF_TEXTURE_FILTER_NEAREST;  // show the samples, not a blur
    sampler.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
    sampler.wrapS = TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE;
    sampler.wrapT = TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE;
    model.samplers.push_back(sampler);
    tinygltf::Texture tex;
    tex.source = 0;
    tex.sampler = 0;
    model.textures.push_back(tex);
    mat.pbrMetallicRoughness.baseColorFactor = {1.0, 1.0, 1.0, 1.0};
    mat.pbrMetallicRoughness.baseColorTexture.index = 0;
  }
  model.materials.push_back(mat);
  prim.material = 0;

  tinygltf::Mesh gmesh;
  gmesh.name = mesh.name;
  gmesh.primitives.push_back(prim);
  model.meshes.push_back(gmesh);
  tinygltf::Node node;
  node.mesh = 0;
  node.name = mesh.name;
  if (center != Vec3::Zero()) node.translation = {center.x(), center.y(), center.z()};
  model.nodes.push_back(node);
  tinygltf::Scene scene;
  scene.nodes.push_back(0);
  model.scenes.push_back(scene);
  model.defaultScene = 0;
  model.buffers[0].data.resize((model.buffers[0].data.size() + 3) / 4 * 4, 0);

  std::ostringstream out;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&model, out, false, true))
    throw_io_error(mesh.name + ": tinygltf could not serialize the glTF model");
  return out.str();
}

}  // namespace globe::detail
