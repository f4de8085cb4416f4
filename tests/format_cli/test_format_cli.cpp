// `--format` on every command that writes meshes (globe pm --expand, smooth, decompress, remesh,
// lod): with glb each writes a .glb that tinygltf's own loader reads back into the same vertices
// and faces as the command's PLY, and a bad value or a name that contradicts it is one line,
// exit 1, before any work. The Khronos validator checks such files in tests/browser.
#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <cstring>
#include <nlohmann/json.hpp>

#include "globe/mesh/io.h"
#include "support/fixtures.h"

namespace globe {
namespace {

namespace fs = std::filesystem;

// The first primitive of a .glb as a Mesh: positions (float, plus the node's translation, where
// the writer moves the bounding-box centre) and triangles.
Mesh load_glb(const fs::path& path) {
  tinygltf::Model m;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  EXPECT_TRUE(loader.LoadBinaryFromFile(&m, &err, &warn, path.string())) << path << ": " << err;
  Mesh out;
  if (m.meshes.size() != 1 || m.meshes[0].primitives.size() != 1) {
    ADD_FAILURE() << path << ": expected one mesh with one primitive";
    return out;
  }
  const tinygltf::Primitive& prim = m.meshes[0].primitives[0];
  EXPECT_EQ(prim.mode, TINYGLTF_MODE_TRIANGLES);
  Vec3 t = Vec3::Zero();
  for (const tinygltf::Node& n : m.nodes)
    if (n.mesh == 0 && n.translation.size() == 3)
      t = Vec3(n.translation[0], n.translation[1], n.translation[2]);
  auto bytes = [&](int index) {
    const tinygltf::Accessor& a = m.accessors[index];
    const tinygltf::BufferView& v = m.bufferViews[a.bufferView];
    return std::pair{m.buffers[v.buffer].data.data() + v.byteOffset + a.byteOffset, a};
  };
  const auto [pos, pa] = bytes(prim.attributes.at("POSITION"));
  EXPECT_EQ(pa.componentType, TINYGLTF_COMPONENT_TYPE_FLOAT);
  for (std::size_t v = 0; v < pa.count; ++v) {
    float p[3];
    std::memcpy(p, pos + 12 * v, 12);
    out.positions.push_back(t + Vec3(p[0], p[1], p[2]));
  }
  const auto [idx, ia] = bytes(prim.indices);
  for (std::size_t k = 0; k + 2 < ia.count; k += 3) {
    Face f;
    for (int c = 0; c < 3; ++c) {
      if (ia.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
        std::uint32_t i;
        std::memcpy(&i, idx + 4 * (k + c), 4);
        f[c] = static_cast<Index>(i);
      } else {
        EXPECT_EQ(ia.componentType, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT);
        std::uint16_t i;
        std::memcpy(&i, idx + 2 * (k + c), 2);
        f[c] = i;
      }
    }
    out.faces.push_back(f);
  }
  return out;
}

// `glb` holds the mesh of `ply`: the same counts, faces and (to float precision) positions.
void expect_same_mesh(const fs::path& glb, const fs::path& ply) {
  SCOPED_TRACE(glb.string());
  ASSERT_TRUE(fs::exists(glb));
  const Mesh a = load_glb(glb);
  const Mesh b = read_mesh(ply);
  ASSERT_EQ(a.n_vertices(), b.n_vertices());
  ASSERT_EQ(a.n_faces(), b.n_faces());
  EXPECT_GT(a.n_faces(), 0);
  double scale = 0.0;
  for (const Vec3& p : b.positions) scale = std::max(scale, p.cwiseAbs().maxCoeff());
  double worst = 0.0;
  for (Index v = 0; v < a.n_vertices(); ++v)
    worst = std::max(worst, (a.positions[v] - b.positions[v]).norm());
  EXPECT_LT(worst, 1e-6 * scale + 1e-7);
  EXPECT_EQ(a.faces, b.faces);
}

void expect_ok(const test::CommandResult& r) {
  ASSERT_EQ(r.exit_code, 0) << r.err;
}

TEST(FormatCli, EveryMeshWritingCommandWritesGlb) {
  const fs::path dir = test::temp_dir();
  const std::string spot = (test::data_dir() / "spot.obj").string();
  const std::string q = " --quiet";
  // remesh: remesh.ply stays (what the folder's readers load); remesh.glb replaces remesh.obj.
  const fs::path fo = dir / "fo";
  expect_ok(test::run_cli("remesh " + spot + " -o " + fo.string() +
                          " --domain flat-octa -n 16 --effort 0 --no-metrics --format glb" + q));
  expect_same_mesh(fo / "remesh.glb", fo / "remesh.ply");
  EXPECT_FALSE(fs::exists(fo / "remesh.obj"));
  // lod: every level's remesh.glb.
  const fs::path lod = dir / "lod";
  auto r = test::run_cli("lod " + fo.string() + " -o " + lod.string() + " --format glb --json" + q);
  expect_ok(r);
  const auto levels = nlohmann::json::parse(r.out)["levels"];
  ASSERT_EQ(levels.size(), 5u);  // n = 16, 8, 4, 2, 1
  for (const auto& l : levels) {
    const fs::path ld = l["dir"].get<std::string>();
    EXPECT_EQ(l["mesh"].get<std::string>(), (ld / "remesh.glb").string());
    expect_same_mesh(ld / "remesh.glb", ld / "remesh.ply");
    EXPECT_FALSE(fs::exists(ld / "remesh.obj"));
  }
  // smooth: the tessellation as .glb, against the same run written as .ply.
  for (const std::string out : {"s.glb --format glb", "s.ply"})
    expect_ok(test::run_cli("smooth " + fo.string() + " -o " + (dir / out).string() +
                            " --resolution 17" + q));
  expect_same_mesh(dir / "s.glb", dir / "s.ply");
  EXPECT_TRUE(fs::exists(dir / "s.control.npy"));
  // decompress: a prefix of a .gimz.
  const fs::path gimz = dir / "fo.gimz";
  expect_ok(test::run_cli("compress " + fo.string() + " --bytes 3000 -o " + gimz.string() + q));
  for (const std::string out : {"d.glb --format glb", "d.ply"})
    expect_ok(test::run_cli("decompress " + gimz.string() + " --bytes 1500 -o " +
                            (dir / out).string() + q));
  expect_same_mesh(dir / "d.glb", dir / "d.ply");
  // pm --expand: a partly refined mesh; "gltf" is accepted for glb, and a name without a mesh
  // extension is written as asked.
  const fs::path pm = dir / "spot.pm";
  expect_ok(test::run_cli("pm " + spot + " -o " + pm.string() + q));
  for (const std::string out : {"e.glb --format glb", "e --format gltf", "e.ply"})
    expect_ok(test::run_cli("pm --expand " + pm.string() + " --vertices 700 -o " +
                            (dir / out).string() + q));
  expect_same_mesh(dir / "e.glb", dir / "e.ply");
  expect_same_mesh(dir / "e", dir / "e.ply");
}

TEST(FormatCli, OneLineErrorsBeforeAnyWork) {
  const fs::path dir = test::temp_dir();
  const std::string spot = (test::data_dir() / "spot.obj").string();
  const std::string unknown =
      "globe: error: --format: unknown mesh format 'xyz' (use obj, off, ply, stl or glb)\n";
  const std::string x = (dir / "x.obj").string();
  const std::string contradicts = "globe: error: " + x +
                                  ": the name ends in .obj but the format asked for is glb; name "
                                  "the file x.glb or ask for obj\n";
  // Inputs that do not exist: the format is checked first, so its error is the one printed.
  const std::string none = (dir / "none").string();
  for (const std::string& cmd :
       {"pm --expand " + none + ".pm -o " + x, "smooth " + none + " -o " + x,
        "decompress " + none + ".gimz -o " + x}) {
    auto r = test::run_cli(cmd + " --format xyz");
    EXPECT_EQ(r.exit_code, 1) << cmd;
    EXPECT_EQ(r.err, unknown) << cmd;
    r = test::run_cli(cmd + " --format glb");
    EXPECT_EQ(r.exit_code, 1) << cmd;
    EXPECT_EQ(r.err, contradicts) << cmd;
  }
  for (const std::string& cmd : {"remesh " + none + ".obj -o " + (dir / "r").string(),
                                 "lod " + none + " -o " + (dir / "l").string()}) {
    const auto r = test::run_cli(cmd + " --format xyz");
    EXPECT_EQ(r.exit_code, 1) << cmd;
    EXPECT_EQ(r.err, unknown) << cmd;
  }
  // An output name with no mesh extension and no --format: the message lists what can be
  // written, .glb included (reading refuses .glb).
  const std::string xyz = (dir / "x.xyz").string();
  for (const std::string& cmd :
       {"pm --expand " + none + ".pm -o " + xyz, "decompress " + none + ".gimz -o " + xyz}) {
    const auto w = test::run_cli(cmd);
    EXPECT_EQ(w.exit_code, 1) << cmd;
    EXPECT_EQ(w.err, "globe: error: " + xyz +
                         ": unknown mesh format '.xyz' for writing (use .obj, .off, .ply, .stl "
                         "or .glb)\n")
        << cmd;
  }
  const auto r = test::run_cli("pm " + spot + " -o " + (dir / "s.pm").string() + " --format glb");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "globe: error: globe pm: --format needs --expand (a .pm file has one format)\n");
  EXPECT_FALSE(fs::exists(dir / "s.pm"));
  EXPECT_FALSE(fs::exists(dir / "r"));
  EXPECT_FALSE(fs::exists(dir / "l"));
}

}  // namespace
}  // namespace globe
