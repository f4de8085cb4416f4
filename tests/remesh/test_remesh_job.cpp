// The remesh job's options and entry (remesh/remesh_job.h): the per-domain default n, the one
// tessellation limit, and a small end-to-end job whose report is the folder's report.json and
// whose folder reads back (gim/folder.h) as the geometry image it returned.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "globe/core/error.h"
#include "globe/gim/folder.h"
#include "globe/mesh/shapes.h"
#include "globe/remesh/remesh_job.h"
#include "support/fixtures.h"

namespace globe {
namespace {

namespace fs = std::filesystem;

std::string error_of(const auto& f) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::InvalidInput);
    return e.what();
  }
  return "no error";
}

TEST(RemeshOptions, DefaultNIsThePapersSizePerDomain) {
  EXPECT_EQ(default_n(DomainType::Tetrahedron), 181);
  EXPECT_EQ(default_n(DomainType::Octahedron), 128);
  EXPECT_EQ(default_n(DomainType::Cube), 104);
  EXPECT_EQ(default_n(DomainType::FlatOctahedron), 128);
  for (DomainType t : {DomainType::Tetrahedron, DomainType::Octahedron, DomainType::Cube,
                       DomainType::FlatOctahedron}) {
    RemeshOptions o;
    o.domain = t;
    EXPECT_EQ(o.n, 0);
    EXPECT_EQ(o.resolved_n(), default_n(t));
    o.n = 7;
    EXPECT_EQ(o.resolved_n(), 7);
  }
}

TEST(RemeshOptions, OneLimitForN) {
  EXPECT_EQ(RemeshOptions::kMaxN, 4096);
  EXPECT_EQ(RemeshOptions::kMaxN, kMaxTessellation);
  RemeshOptions o;
  o.n = RemeshOptions::kMaxN;
  EXPECT_EQ(o.resolved_n(), 4096);
  for (int bad : {RemeshOptions::kMaxN + 1, -1}) {
    o.n = bad;
    const std::string want = "remesh: n must be in [1, 4096] (got " + std::to_string(bad) + ")";
    EXPECT_EQ(error_of([&] { (void)o.resolved_n(); }), want);
    EXPECT_EQ(error_of([&] { (void)prepare_remesh_domain(o); }), want);
    const Mesh m = shapes::octahedron();
    std::vector<Vec3> s;
    for (const Vec3& p : m.positions) s.push_back(p.normalized());
    EXPECT_EQ(error_of([&] { (void)remesh_geometry_image(m, s, o); }), want);
  }
  // The domain stage's own checks use the same constant.
  EXPECT_EQ(error_of([&] { (void)make_domain_grid(DomainType::Cube, 4097); }),
            "domain tessellation n = 4097 is out of range; use 1 <= n <= 4096");
}

TEST(RemeshJob, SmallJobWritesTheFolderItReports) {
  Mesh m = shapes::icosphere(2);
  m.name = "ico";
  const fs::path dir = test::temp_dir() / "job";
  RemeshJobOptions o;
  o.remesh.n = 8;
  o.remesh.compare.samples = 2000;
  o.param.effort = 0;
  o.output_dir = dir.string();
  const RemeshJobResult r = remesh_job(m, "ico.obj", o);
  EXPECT_EQ(r.options.n, 8);
  EXPECT_EQ(r.remesh_boundary_loops, 0);
  EXPECT_GT(r.stretch_efficiency_sm_param, 0.5);
  const nlohmann::json j = r.report();
  EXPECT_EQ(j["input"], "ico.obj");
  EXPECT_EQ(j["domain"], "octa");
  EXPECT_EQ(j["n"], 8);
  EXPECT_EQ(j["unique_vertices"], 4 * 8 * 8 + 2);
  EXPECT_EQ(j["outputs"], dir.string());
  for (const char* key : {"psnr_db", "stretch_efficiency_dm", "orientation", "seconds",
                          "boundary_loops", "hole_faces", "notes", "split"})
    EXPECT_TRUE(j.contains(key)) << key;
  // report.json is the report (its timings are the job's own, written once).
  std::ifstream in(dir / "report.json");
  const nlohmann::json written = nlohmann::json::parse(in);
  EXPECT_EQ(written, j);
  const GeometryImageFolder f = read_geometry_image_folder(dir);
  EXPECT_EQ(f.n, 8);
  ASSERT_EQ(f.positions.size(), r.result.samples.positions.size());
  for (std::size_t s = 0; s < f.positions.size(); ++s)
    for (int k = 0; k < 3; ++k)
      ASSERT_EQ(f.positions[s][k], double(float(r.result.samples.positions[s][k])));
  EXPECT_EQ(f.cell_diagonal_02, r.result.remesh.cell_diagonal_02);
}

TEST(RemeshJob, ModulateMetricWithAGivenParametrizationIsANote) {
  Mesh m = shapes::icosphere(1);
  const fs::path dir = test::temp_dir();
  RemeshJobOptions o;
  o.remesh.n = 4;
  o.remesh.metrics = false;
  o.param.effort = 0;
  o.save_param = (dir / "p").string();
  (void)remesh_job(m, "ico.obj", o);
  ASSERT_TRUE(fs::exists(dir / "p.ply"));
  o.save_param.clear();
  o.param_file = (dir / "p").string();
  o.remesh.modulate_metric = true;
  const RemeshJobResult r = remesh_job(m, "ico.obj", o);
  EXPECT_FALSE(r.options.modulate_metric);
  EXPECT_EQ(r.seconds_param, 0.0);
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_EQ(r.notes[0],
            "--modulate-metric has no effect with --param (the parametrization is given); run "
            "without --param to parametrize with the D->M-modulated metric");
  EXPECT_FALSE(fs::exists(dir / "report.json"));  // no output_dir: no files
}

}  // namespace
}  // namespace globe
