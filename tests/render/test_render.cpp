// The rasterizer against independent facts: the area a framed sphere covers (πr² of the fitted
// disk), which side of the picture a point lands on (not mirrored, not upside down), the
// z-buffer's choice, Lambert's law, determinism across thread counts, and its errors.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>

#include "globe/core/error.h"
#include "globe/mesh/io.h"
#include "globe/mesh/shapes.h"
#include "globe/render/figures.h"
#include "globe/render/render.h"
#include "support/fixtures.h"

namespace globe {
namespace {

using shapes::icosphere;
using shapes::octahedron;

const std::uint8_t* pixel(const Picture& p, int x, int y) {
  return &p.rgb[(static_cast<std::size_t>(y) * p.width + x) * 3];
}

bool is_background(const Picture& p, int x, int y) {
  const std::uint8_t* c = pixel(p, x, y);
  return c[0] == 255 && c[1] == 255 && c[2] == 255;
}

// A small triangle around `c` facing +z (CCW seen from +z).
Mesh triangle_at(const Vec3& c, double r = 0.05) {
  Mesh m;
  m.positions = {c + Vec3(-r, -r, 0), c + Vec3(r, -r, 0), c + Vec3(0, r, 0)};
  m.faces = {{0, 1, 2}};
  return m;
}

RenderOptions front(int size = 200) {
  RenderOptions o;
  o.width = o.height = size;
  o.view = parse_view("front");
  o.supersample = 1;
  o.frame = {Vec3::Zero(), 1.0};
  return o;
}

TEST(Render, FramedSphereCoversTheFittedDisk) {
  const Mesh sphere = icosphere(5);
  RenderOptions o = front(400);
  o.frame = {};  // the mesh's own frame: radius 1 about the origin
  const RenderResult r = render_mesh(sphere, o);
  const double disk = 0.5 * 400 * (1.0 - 2.0 * o.view.margin);
  const double expected = kPi * disk * disk;
  EXPECT_NEAR(static_cast<double>(r.covered_pixels), expected, 0.01 * expected);
  EXPECT_GT(r.drawn_faces, sphere.n_faces() * 99 / 100);  // all but the edge-on ones
  EXPECT_TRUE(is_background(r.picture, 2, 2));
  EXPECT_FALSE(is_background(r.picture, 200, 200));
}

TEST(Render, PerspectiveFitsTheSameDisk) {
  const Mesh sphere = icosphere(5);
  RenderOptions o = front(400);
  o.view.fov_degrees = 40;
  const RenderResult r = render_mesh(sphere, o);
  const double disk = 0.5 * 400 * (1.0 - 2.0 * o.view.margin);
  // The silhouette of a sphere in perspective is a circle of the fitted angular radius, whose
  // image radius is slightly larger than tan(s) f: within a few percent at 40°.
  EXPECT_NEAR(static_cast<double>(r.covered_pixels), kPi * disk * disk, 0.05 * kPi * disk * disk);
}

TEST(Render, FrontViewIsNotMirroredOrUpsideDown) {
  // +x right, +y up in a front view (camera on +z, y up).
  const RenderResult right = render_mesh(triangle_at(Vec3(0.6, 0, 0)), front());
  const RenderResult up = render_mesh(triangle_at(Vec3(0, 0.6, 0)), front());
  EXPECT_FALSE(is_background(right.picture, 100 + 55, 100));
  EXPECT_TRUE(is_background(right.picture, 100 - 55, 100));
  EXPECT_FALSE(is_background(up.picture, 100, 100 - 55));
  EXPECT_TRUE(is_background(up.picture, 100, 100 + 55));
  // Seen from the right (azimuth 90), a point at +z (nearer the front) is on the left.
  RenderOptions side = front();
  side.view = parse_view("right");
  Mesh t = triangle_at(Vec3(0, 0, 0.6));
  for (Vec3& p : t.positions) p = Vec3(p.z(), p.y(), -p.x()) + Vec3(-0.6, 0, 0.6);  // faces +x
  const RenderResult r = render_mesh(t, side);
  EXPECT_FALSE(is_background(r.picture, 100 - 55, 100));
  EXPECT_TRUE(is_background(r.picture, 100 + 55, 100));
}

TEST(Render, NearerSurfaceWins) {
  Mesh m;
  const double z[2] = {0.2, -0.2};  // first red square in front, then a blue one behind it
  for (int k = 0; k < 2; ++k) {
    const Index b = m.n_vertices();
    for (const Vec2& c : {Vec2(-0.5, -0.5), Vec2(0.5, -0.5), Vec2(0.5, 0.5), Vec2(-0.5, 0.5)})
      m.positions.emplace_back(c.x(), c.y(), z[k]);
    m.faces.push_back({b, b + 1, b + 2});
    m.faces.push_back({b, b + 2, b + 3});
    for (int i = 0; i < 4; ++i) m.colors.push_back(k == 0 ? Vec3f(1, 0, 0) : Vec3f(0, 0, 1));
  }
  for (bool reversed : {false, true}) {
    Mesh draw = m;
    if (reversed) std::swap(draw.faces[0], draw.faces[2]), std::swap(draw.faces[1], draw.faces[3]);
    const Picture p = render_mesh(draw, front()).picture;
    const std::uint8_t* c = pixel(p, 100, 100);
    EXPECT_GT(c[0], 100) << "reversed " << reversed;
    EXPECT_LT(c[2], 40) << "reversed " << reversed;
  }
}

TEST(Render, LambertDarkensTiltedFaces) {
  // Two squares side by side: one facing the camera, one tilted 70° about the vertical axis,
  // lit by the same lights: the tilted one is darker (the key light is left of the camera, so
  // tilt it away from it).
  auto square = [](double angle, double cx) {
    Mesh m;
    const double c = std::cos(angle), s = std::sin(angle);
    for (const Vec2& q : {Vec2(-0.3, -0.3), Vec2(0.3, -0.3), Vec2(0.3, 0.3), Vec2(-0.3, 0.3)})
      m.positions.emplace_back(cx + q.x() * c, q.y(), q.x() * s);
    m.faces = {{0, 1, 2}, {0, 2, 3}};
    return m;
  };
  const Picture flat = render_mesh(square(0.0, 0.0), front()).picture;
  const Picture tilted = render_mesh(square(70 * kPi / 180, 0.0), front()).picture;
  EXPECT_GT(int(pixel(flat, 100, 100)[1]), int(pixel(tilted, 100, 100)[1]) + 30);
}

TEST(Render, WireframeAndFlatShadingChangeThePicture) {
  const Mesh sphere = icosphere(2);
  RenderOptions o = front();
  const Picture smooth = render_mesh(sphere, o).picture;
  o.shading = Shading::Flat;
  const Picture flat = render_mesh(sphere, o).picture;
  o.wireframe = true;
  const Picture wire = render_mesh(sphere, o).picture;
  EXPECT_NE(smooth.rgb, flat.rgb);
  int dark = 0, dark_flat = 0;
  for (std::size_t i = 0; i < wire.rgb.size(); i += 3) {
    dark += wire.rgb[i] < 60;
    dark_flat += flat.rgb[i] < 60;
  }
  EXPECT_GT(dark, dark_flat + 1000);  // 320 triangles' edges
}

TEST(Render, SameBytesWhateverTheThreadCount) {
  const Mesh sphere = icosphere(4);
  RenderOptions o = front(300);
  o.supersample = 2;
  o.wireframe = true;
  const Picture many = render_mesh(sphere, o).picture;
  Picture one;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = render_mesh(sphere, o).picture;
  }
  EXPECT_EQ(many.rgb, one.rgb);
}

TEST(Render, CheckerboardAlternates) {
  // A sphere coloured by its own points: the squares alternate along the equator.
  const Mesh sphere = icosphere(5);
  RenderOptions o = front(400);
  o.surface_color = sphere_checkerboard(sphere.positions, sphere.faces, 4);
  o.shading = Shading::Smooth;
  const Picture p = render_mesh(sphere, o).picture;
  // Along the equator (row 200) seen from +z, longitude runs through 4 squares of 45°.
  int changes = 0;
  for (int x = 40; x < 360; ++x) {
    const int a = pixel(p, x, 200)[2], b = pixel(p, x + 1, 200)[2];
    changes += std::abs(a - b) > 60;
  }
  EXPECT_GE(changes, 3);
  EXPECT_LE(changes, 5);
}

TEST(Render, SideBySideAndPng) {
  Picture a, b;
  a.width = 3, a.height = 2, a.rgb.assign(18, 10);
  b.width = 2, b.height = 4, b.rgb.assign(24, 20);
  const std::array<Picture, 2> both = {a, b};
  const Picture s = side_by_side(both, 1);
  EXPECT_EQ(s.width, 6);
  EXPECT_EQ(s.height, 4);
  EXPECT_EQ(pixel(s, 0, 1)[0], 10);  // a is centred vertically: rows 1-2
  EXPECT_EQ(pixel(s, 0, 0)[0], 255);
  EXPECT_EQ(pixel(s, 3, 0)[0], 255);  // the gap
  EXPECT_EQ(pixel(s, 4, 0)[0], 20);
  const std::string png = encode_png(s);
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
}

TEST(Render, ErrorsNameTheProblem) {
  Mesh m = triangle_at(Vec3::Zero());
  m.faces.push_back({0, 1, 7});
  m.name = "bad.obj";
  try {
    render_mesh(m, front());
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::InvalidInput);
    EXPECT_NE(std::string(e.what()).find("bad.obj: cannot render: face 1 has vertex index 7"),
              std::string::npos)
        << e.what();
  }
  RenderOptions o = front();
  o.width = 0;
  EXPECT_THROW(render_mesh(triangle_at(Vec3::Zero()), o), Error);
  EXPECT_THROW(parse_view("sideways"), Error);
  EXPECT_THROW(parse_view("10,100"), Error);
  const View v = parse_view("15,-30");
  EXPECT_EQ(v.azimuth_degrees, 15);
  EXPECT_EQ(v.elevation_degrees, -30);
}

TEST(Render, FiguresHaveTheirPanels) {
  const Mesh sphere = icosphere(3);
  FigureOptions f;
  f.panel_size = 64;
  f.gap = 4;
  f.supersample = 1;
  const Picture fig = sphere_figure(sphere, sphere.positions, f);
  EXPECT_EQ(fig.width, 2 * 64 + 4);
  EXPECT_EQ(fig.height, 64);
  EXPECT_THROW(sphere_figure(sphere, std::span<const Vec3>(sphere.positions).first(3), f), Error);
  const Picture rf = remesh_figure(sphere, icosphere(1), f);
  EXPECT_EQ(rf.width, 2 * 64 + 4);
}

// Panels share the first input's frame: a sphere of half the radius covers a quarter of the
// pixels the unit sphere covers, where framing each by its own bounds would draw them alike.
TEST(Render, PanelsShareOneFrame) {
  const auto dir = test::temp_dir();
  Mesh big = icosphere(4), small = big;
  for (Vec3& p : small.positions) p *= 0.5;
  write_mesh(big, dir / "big.ply");
  write_mesh(small, dir / "small.ply");
  RenderOptions o = front(120);
  o.frame = {};  // the first input's
  const std::vector<std::filesystem::path> inputs = {dir / "big.ply", dir / "small.ply"};
  const RenderResult r = render_files(inputs, dir / "both.png", o, 6);
  ASSERT_EQ(r.picture.width, 2 * 120 + 6);
  ASSERT_EQ(r.picture.height, 120);
  EXPECT_TRUE(std::filesystem::exists(dir / "both.png"));
  std::int64_t left = 0, right = 0;
  for (int y = 0; y < 120; ++y)
    for (int x = 0; x < 120; ++x) {
      left += !is_background(r.picture, x, y);
      right += !is_background(r.picture, 126 + x, y);
    }
  EXPECT_EQ(left + right, r.covered_pixels);
  EXPECT_NEAR(static_cast<double>(right) / left, 0.25, 0.02);
  // One input is render_file's picture.
  const RenderResult one = render_files(std::span(inputs).first(1), dir / "one.png", o);
  EXPECT_EQ(one.picture.rgb, render_file(inputs[0], dir / "one-file.png", o).picture.rgb);
  EXPECT_THROW(render_files({}, dir / "none.png", o), Error);
}

}  // namespace
}  // namespace globe
