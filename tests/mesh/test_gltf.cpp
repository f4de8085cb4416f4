// The .glb writer, read back with tinygltf's own loader: the same vertices (float precision, about
// the node's translation), the same faces, accessor bounds equal to the data, unit normals,
// texcoords flipped to glTF's top-left origin, an embedded texture; and its errors. The Khronos
// validator runs on real remeshes in tests/browser (gltf-validator from npm).
#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <cstring>

#include "globe/core/error.h"
#include "globe/mesh/io.h"
#include "globe/mesh/shapes.h"
#include "support/fixtures.h"

namespace globe {
namespace {

using shapes::icosphere;
using shapes::octahedron;

template <typename T>
std::vector<T> accessor_data(const tinygltf::Model& m, int index, int components) {
  const tinygltf::Accessor& a = m.accessors[index];
  const tinygltf::BufferView& v = m.bufferViews[a.bufferView];
  std::vector<T> out(a.count * components);
  std::memcpy(out.data(), m.buffers[v.buffer].data.data() + v.byteOffset + a.byteOffset,
              out.size() * sizeof(T));
  return out;
}

tinygltf::Model load(const std::filesystem::path& path) {
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  EXPECT_TRUE(loader.LoadBinaryFromFile(&model, &err, &warn, path.string())) << err;
  EXPECT_EQ(err, "");
  return model;
}

TEST(Gltf, RoundTripsPositionsFacesAndBounds) {
  Mesh mesh = icosphere(3);
  for (Vec3& p : mesh.positions) p = 2.0 * p + Vec3(1e4, -3, 7);  // far from the origin
  mesh.normals.clear();
  for (const Vec3& p : mesh.positions) mesh.normals.push_back(3.0 * (p - Vec3(1e4, -3, 7)));
  mesh.normals[5] = Vec3::Zero();  // replaced by the faces' normal
  const auto path = test::temp_dir() / "sphere.glb";
  write_mesh(mesh, path);
  const tinygltf::Model m = load(path);
  ASSERT_EQ(m.meshes.size(), 1u);
  const tinygltf::Primitive& prim = m.meshes[0].primitives[0];
  EXPECT_EQ(prim.mode, TINYGLTF_MODE_TRIANGLES);
  ASSERT_EQ(m.nodes[0].translation.size(), 3u);
  const Vec3 t(m.nodes[0].translation[0], m.nodes[0].translation[1], m.nodes[0].translation[2]);
  EXPECT_NEAR((t - Vec3(1e4, -3, 7)).norm(), 0.0, 1e-9);

  const int pos = prim.attributes.at("POSITION");
  const auto xyz = accessor_data<float>(m, pos, 3);
  ASSERT_EQ(xyz.size(), mesh.positions.size() * 3);
  double max_err = 0;
  for (std::size_t v = 0; v < mesh.positions.size(); ++v)
    for (int k = 0; k < 3; ++k)
      max_err = std::max(max_err, std::abs(xyz[v * 3 + k] + t[k] - mesh.positions[v][k]));
  EXPECT_LT(max_err, 1e-6);  // float of a radius-2 model, not of 1e4
  for (int k = 0; k < 3; ++k) {
    float lo = 1e30f, hi = -1e30f;
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
      lo = std::min(lo, xyz[v * 3 + k]);
      hi = std::max(hi, xyz[v * 3 + k]);
    }
    EXPECT_EQ(m.accessors[pos].minValues[k], lo);
    EXPECT_EQ(m.accessors[pos].maxValues[k], hi);
  }

  const auto nrm = accessor_data<float>(m, prim.attributes.at("NORMAL"), 3);
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    const Vec3 n(nrm[v * 3], nrm[v * 3 + 1], nrm[v * 3 + 2]);
    EXPECT_NEAR(n.norm(), 1.0, 1e-6);
    EXPECT_GT(n.dot((mesh.positions[v] - t).normalized()), 0.99);  // outward, also vertex 5
  }

  ASSERT_GE(prim.indices, 0);
  EXPECT_EQ(m.accessors[prim.indices].componentType, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT);
  const auto idx = accessor_data<std::uint16_t>(m, prim.indices, 1);
  ASSERT_EQ(idx.size(), mesh.faces.size() * 3);
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(idx[f * 3 + k], mesh.faces[f][k]);
}

TEST(Gltf, LargeMeshesUse32BitIndices) {
  const Mesh mesh = icosphere(7);  // 163842 vertices
  const auto path = test::temp_dir() / "big.glb";
  write_mesh(mesh, path, {.format = MeshFormat::Glb});
  const tinygltf::Model m = load(path);
  const tinygltf::Primitive& prim = m.meshes[0].primitives[0];
  EXPECT_EQ(m.accessors[prim.indices].componentType, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT);
  const auto idx = accessor_data<std::uint32_t>(m, prim.indices, 1);
  EXPECT_EQ(idx.back(), static_cast<std::uint32_t>(mesh.faces.back()[2]));
}

TEST(Gltf, ColorsTexcoordsAndTexture) {
  Mesh mesh = octahedron();
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    mesh.colors.emplace_back(1.5f, 0.25f * v, -1.0f);  // clamped into [0, 1]
    mesh.texcoords.emplace_back(0.1 * v, 0.2);
  }
  const auto dir = test::temp_dir();
  // A 1x1 PNG (the bytes any encoder writes for one red pixel are not needed: tinygltf only
  // stores the image's buffer view when asked not to decode).
  WriteOptions wo;
  wo.gltf_texture_png = std::string("\x89PNG\r\n\x1a\n", 8) + "not decoded here";
  write_mesh(mesh, dir / "tex.glb", wo);
  tinygltf::Model m;
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader([](tinygltf::Image*, const int, std::string*, std::string*, int, int,
                           const unsigned char*, int, void*) { return true; },
                        nullptr);
  std::string err, warn;
  ASSERT_TRUE(loader.LoadBinaryFromFile(&m, &err, &warn, (dir / "tex.glb").string())) << err;
  const tinygltf::Primitive& prim = m.meshes[0].primitives[0];
  const auto rgb = accessor_data<float>(m, prim.attributes.at("COLOR_0"), 3);
  EXPECT_EQ(rgb[0], 1.0f);
  EXPECT_EQ(rgb[2], 0.0f);
  EXPECT_FLOAT_EQ(rgb[3 * 3 + 1], 0.75f);
  const auto uv = accessor_data<float>(m, prim.attributes.at("TEXCOORD_0"), 2);
  EXPECT_FLOAT_EQ(uv[2 * 2], 0.2f);
  EXPECT_FLOAT_EQ(uv[2 * 2 + 1], 0.8f);  // v flipped
  ASSERT_EQ(m.images.size(), 1u);
  EXPECT_EQ(m.images[0].mimeType, "image/png");
  EXPECT_EQ(m.materials[0].pbrMetallicRoughness.baseColorTexture.index, 0);
  const auto& view = m.bufferViews[m.images[0].bufferView];
  EXPECT_EQ(view.byteLength, wo.gltf_texture_png.size());
}

TEST(Gltf, Errors) {
  const auto dir = test::temp_dir();
  WriteOptions wo;
  wo.gltf_texture_png = "png";
  try {
    write_mesh(octahedron(), dir / "x.glb", wo);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no texture coordinates"), std::string::npos);
  }
  EXPECT_THROW(write_mesh(octahedron(), dir / "x.ply", wo), Error);
  EXPECT_FALSE(std::filesystem::exists(dir / "x.glb"));
  EXPECT_THROW(write_mesh(Mesh{}, dir / "empty.glb"), Error);
  EXPECT_EQ(parse_mesh_format("GLB"), MeshFormat::Glb);
  EXPECT_EQ(format_from_extension("a/b.GLB"), MeshFormat::Glb);
  EXPECT_THROW(parse_mesh_format("fbx"), Error);
  // globe writes glTF but does not read it: a clear message, not a parse error.
  write_mesh(octahedron(), dir / "o.glb");
  try {
    read_mesh(dir / "o.glb");
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("does not read it"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace globe
