// The rasterizer is deferred: a first pass over screen tiles (in parallel, each tile owning its
// pixels, so no locks) keeps per sample only the nearest face and its screen-space barycentric
// coordinates; a second pass shades every sample once. Shading cost is then independent of
// overdraw, and the per-pixel colour callback is called once per visible sample.
#include "globe/render/render.h"

#include <stb/stb_image_write.h>
#include <tbb/blocked_range.h>
#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

#include "globe/core/atomic_file.h"
#include "globe/core/error.h"
#include "globe/core/timer.h"

namespace globe {

namespace {

// Output pixels per tile side: 1024 tiles at 1024², each few faces and cache-resident buffers.
constexpr int kTile = 32;

Vec3f to_f(const Vec3& v) {
  return v.cast<float>();
}

std::uint8_t to_byte(float x) {
  const float y = (x >= 0.0f ? std::min(x, 1.0f) : 0.0f) * 255.0f + 0.5f;  // NaN -> 0
  return static_cast<std::uint8_t>(y);
}

struct Camera {
  Vec3 center, x, y, z;  // z points toward the viewer
  bool perspective = false;
  double scale = 1.0;     // orthographic: samples per model unit
  double focal = 1.0;     // perspective: samples per unit of x / depth
  double distance = 0.0;  // perspective: camera distance from the centre
  double cx = 0.0, cy = 0.0;
};

Camera make_camera(const View& v, const Frame& frame, int w, int h) {
  if (!(v.up.norm() > 0.0) || !v.up.allFinite())
    throw_invalid_input("render: View::up must be a non-zero direction");
  if (!(v.elevation_degrees >= -90.0 && v.elevation_degrees <= 90.0))
    throw_invalid_input("render: elevation " + std::to_string(v.elevation_degrees) +
                        " degrees is outside -90 ... 90");
  if (!(v.fov_degrees == 0.0 || (v.fov_degrees >= 1.0 && v.fov_degrees <= 120.0)))
    throw_invalid_input("render: fov " + std::to_string(v.fov_degrees) +
                        " degrees; use 0 (orthographic) or 1 ... 120");
  if (!(v.margin >= 0.0 && v.margin < 0.5))
    throw_invalid_input("render: margin must be in [0, 0.5)");
  const Vec3 up = v.up.normalized();
  // The front direction: +z made perpendicular to `up` (or +x when up is nearly z).
  Vec3 front = std::abs(up.z()) < 0.9 ? Vec3::UnitZ() : Vec3::UnitX();
  front = (front - front.dot(up) * up).normalized();
  const Vec3 side = up.cross(front);
  const double a = v.azimuth_degrees * kPi / 180.0, e = v.elevation_degrees * kPi / 180.0;
  Camera c;
  c.center = frame.center;
  c.z = (std::cos(e) * (std::cos(a) * front + std::sin(a) * side) + std::sin(e) * up).normalized();
  // At the poles `up` is parallel to the view direction; keep the picture's up on `front`'s side.
  Vec3 x = up.cross(c.z);
  if (x.norm() < 1e-9) x = (e > 0 ? -front : front).cross(c.z);
  c.x = x.normalized();
  c.y = c.z.cross(c.x);
  const double half = 0.5 * std::min(w, h) * (1.0 - 2.0 * v.margin);
  const double r = frame.radius > 0.0 ? frame.radius : 1.0;
  c.cx = 0.5 * w;
  c.cy = 0.5 * h;
  if (v.fov_degrees > 0.0) {
    const double t = std::tan(0.5 * v.fov_degrees * kPi / 180.0);
    // The framed sphere's silhouette fills `half`: its tangent cone has half-angle asin(r / d).
    const double s = std::atan(t * (w < h ? double(w) / h : 1.0) * (1.0 - 2.0 * v.margin));
    c.perspective = true;
    c.distance = r / std::sin(s);
    c.focal = 0.5 * h / t;
  } else {
    c.scale = half / r;
  }
  return c;
}

void check_inputs(const Mesh& mesh, const RenderOptions& o) {
  auto in = [](int v, int lo, int hi) { return v >= lo && v <= hi; };
  if (!in(o.width, 1, 16384) || !in(o.height, 1, 16384))
    throw_invalid_input("render: picture size " + std::to_string(o.width) + "x" +
                        std::to_string(o.height) + " is outside 1 ... 16384 pixels per side");
  if (!in(o.supersample, 1, 4))
    throw_invalid_input("render: supersample " + std::to_string(o.supersample) +
                        " is outside 1 ... 4");
  if (!(o.wire_width > 0.0f && o.wire_width <= 64.0f))
    throw_invalid_input("render: wire_width must be in (0, 64] pixels");
  const auto nv = mesh.positions.size();
  for (const Vec3& p : mesh.positions)
    if (!p.allFinite()) throw_invalid_input(mesh.name + ": cannot render non-finite positions");
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    for (Index v : mesh.faces[f])
      if (v < 0 || static_cast<std::size_t>(v) >= nv)
        throw_invalid_input(mesh.name + ": cannot render: face " + std::to_string(f) +
                            " has vertex index " + std::to_string(v) + " (" + std::to_string(nv) +
                            " vertices)");
  auto check = [&](std::size_t n, const char* what) {
    if (n != 0 && n != nv)
      throw_invalid_input(mesh.name + ": cannot render: " + what + " has " + std::to_string(n) +
                          " entries for " + std::to_string(nv) + " vertices");
  };
  check(mesh.normals.size(), "normals");
  check(mesh.colors.size(), "colors");
}

}  // namespace

Frame frame_of(const Mesh& mesh) {
  Frame f;
  if (mesh.positions.empty()) return f;
  Vec3 lo = mesh.positions[0], hi = lo;
  for (const Vec3& p : mesh.positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  f.center = 0.5 * (lo + hi);
  double r2 = 0.0;
  for (const Vec3& p : mesh.positions) r2 = std::max(r2, (p - f.center).squaredNorm());
  f.radius = r2 > 0.0 ? std::sqrt(r2) : 1.0;
  return f;
}

View parse_view(const std::string& text) {
  View v;
  if (text == "default" || text.empty()) return v;
  struct Named {
    const char* name;
    double az, el;
  };
  static const Named named[] = {{"front", 0, 0},  {"back", 180, 0}, {"left", -90, 0},
                                {"right", 90, 0}, {"top", 0, 90},   {"bottom", 0, -90}};
  for (const Named& n : named)
    if (text == n.name) {
      v.azimuth_degrees = n.az;
      v.elevation_degrees = n.el;
      return v;
    }
  const auto comma = text.find(',');
  bool ok = comma != std::string::npos;
  if (ok) {
    try {
      std::size_t used_a = 0, used_e = 0;
      const std::string a = text.substr(0, comma), e = text.substr(comma + 1);
      v.azimuth_degrees = std::stod(a, &used_a);
      v.elevation_degrees = std::stod(e, &used_e);
      ok = used_a == a.size() && used_e == e.size() && std::isfinite(v.azimuth_degrees) &&
           v.elevation_degrees >= -90.0 && v.elevation_degrees <= 90.0;
    } catch (const std::exception&) {
      ok = false;
    }
  }
  if (!ok)
    throw_invalid_input("--view '" + text +
                        "': use front, back, left, right, top, bottom, default or "
                        "AZIMUTH,ELEVATION in degrees (elevation -90 ... 90), e.g. 30,20");
  return v;
}

RenderResult render_mesh(const Mesh& mesh, const RenderOptions& o) {
  Stopwatch watch;
  check_inputs(mesh, o);
  const int ss = o.supersample;
  const int W = o.width * ss, H = o.height * ss;
  Frame frame = o.frame.radius > 0.0 ? o.frame : frame_of(mesh);
  if (!(frame.radius > 0.0)) frame.radius = 1.0;
  const Camera cam = make_camera(o.view, frame, W, H);

  // Screen positions: x right, y down (row), depth larger = nearer. Perspective keeps 1/depth,
  // which is affine in screen space, for the depth test and the attribute correction.
  const std::size_t nv = mesh.positions.size(), nf = mesh.faces.size();
  std::vector<float> sx(nv), sy(nv), sz(nv);
  std::vector<std::uint8_t> behind(nv, 0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nv, 4096), [&](const auto& r) {
    for (std::size_t v = r.begin(); v < r.end(); ++v) {
      const Vec3 q = mesh.positions[v] - cam.center;
      const double x = q.dot(cam.x), y = q.dot(cam.y), z = q.dot(cam.z);
      if (cam.perspective) {
        const double d = cam.distance - z;  // distance in front of the camera
        if (!(d > 1e-6 * cam.distance)) behind[v] = 1;
        const double inv = 1.0 / std::max(d, 1e-6 * cam.distance);
        sx[v] = static_cast<float>(cam.cx + cam.focal * x * inv);
        sy[v] = static_cast<float>(cam.cy - cam.focal * y * inv);
        sz[v] = static_cast<float>(inv);
      } else {
        sx[v] = static_cast<float>(cam.cx + cam.scale * x);
        sy[v] = static_cast<float>(cam.cy - cam.scale * y);
        sz[v] = static_cast<float>(z);
      }
    }
  });

  // Bin faces into tiles (of kTile × kTile output pixels) by their screen bounding box.
  const int tile = kTile * ss;  // tile side in samples
  const int tiles_x = (W + tile - 1) / tile, tiles_y = (H + tile - 1) / tile;
  std::vector<std::vector<Index>> bins(static_cast<std::size_t>(tiles_x) * tiles_y);
  Index drawn = 0;
  for (std::size_t f = 0; f < nf; ++f) {
    const Face& t = mesh.faces[f];
    if (behind[t[0]] || behind[t[1]] || behind[t[2]]) continue;
    const float ax = sx[t[0]], ay = sy[t[0]], bx = sx[t[1]], by = sy[t[1]], cx = sx[t[2]],
                cy = sy[t[2]];
    const float area = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
    if (!(std::abs(area) > 1e-12f)) continue;
    // Screen rows go down, so a face CCW seen from outside has area < 0 when it faces the
    // camera.
    if (o.cull_back_faces && area > 0.0f) continue;
    const float x0 = std::min({ax, bx, cx}), x1 = std::max({ax, bx, cx});
    const float y0 = std::min({ay, by, cy}), y1 = std::max({ay, by, cy});
    if (x1 < 0.0f || y1 < 0.0f || x0 >= W || y0 >= H) continue;
    const int tx0 = std::max(0, static_cast<int>(x0) / tile);
    const int tx1 = std::min(tiles_x - 1, static_cast<int>(x1) / tile);
    const int ty0 = std::max(0, static_cast<int>(y0) / tile);
    const int ty1 = std::min(tiles_y - 1, static_cast<int>(y1) / tile);
    for (int ty = ty0; ty <= ty1; ++ty)
      for (int tx = tx0; tx <= tx1; ++tx)
        bins[static_cast<std::size_t>(ty) * tiles_x + tx].push_back(static_cast<Index>(f));
    ++drawn;
  }

  // Per-vertex normals for smooth shading: the mesh's own when present, else area-weighted.
  std::vector<Vec3f> face_normal(nf);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nf, 4096), [&](const auto& r) {
    for (std::size_t f = r.begin(); f < r.end(); ++f) {
      const Face& t = mesh.faces[f];
      const Vec3 n = (mesh.positions[t[1]] - mesh.positions[t[0]])
                         .cross(mesh.positions[t[2]] - mesh.positions[t[0]]);
      face_normal[f] = to_f(n);  // area-weighted; normalized when used
    }
  });
  std::vector<Vec3f> vertex_normal;
  if (o.shading == Shading::Smooth) {
    vertex_normal.assign(nv, Vec3f::Zero());
    if (mesh.has_normals()) {
      for (std::size_t v = 0; v < nv; ++v) vertex_normal[v] = to_f(mesh.normals[v]);
    } else {
      for (std::size_t f = 0; f < nf; ++f)
        for (Index v : mesh.faces[f]) vertex_normal[v] += face_normal[f];
    }
  }
  const bool vertex_colors = o.use_vertex_colors && mesh.has_colors() && !o.surface_color;

  // Lights in camera space (x right, y up, z toward the viewer): a key light from the upper
  // left, a weaker fill from the right, a soft specular highlight.
  const Vec3f key = Vec3f(-0.45f, 0.6f, 0.66f).normalized();
  const Vec3f fill = Vec3f(0.7f, -0.15f, 0.7f).normalized();
  const Vec3f half_vec = (key + Vec3f::UnitZ()).normalized();
  const Vec3f cam_x = to_f(cam.x), cam_y = to_f(cam.y), cam_z = to_f(cam.z);
  const float wire_px = o.wire_width * ss;

  // Colour of the sample at barycentrics (l1, l2) of face f.
  auto shade = [&](Index f, float l1, float l2) -> Vec3f {
    const Face& t = mesh.faces[f];
    float l0 = 1.0f - l1 - l2;
    const float screen_l[3] = {l0, l1, l2};
    if (cam.perspective) {  // perspective-correct barycentrics for the attributes
      const float w0 = l0 * sz[t[0]], w1 = l1 * sz[t[1]], w2 = l2 * sz[t[2]];
      const float sum = w0 + w1 + w2;
      l0 = w0 / sum;
      l1 = w1 / sum;
      l2 = w2 / sum;
    }
    Vec3f n =
        o.shading == Shading::Smooth
            ? Vec3f(l0 * vertex_normal[t[0]] + l1 * vertex_normal[t[1]] + l2 * vertex_normal[t[2]])
            : face_normal[f];
    if (!(n.squaredNorm() > 0.0f)) n = face_normal[f];
    Vec3f nc(n.dot(cam_x), n.dot(cam_y), n.dot(cam_z));
    const float len = nc.norm();
    nc = len > 0.0f ? Vec3f(nc / len) : Vec3f::UnitZ();
    if (nc.z() < 0.0f) nc = -nc;  // two-sided lighting
    Vec3f base;
    if (o.surface_color) {
      base = o.surface_color(f, Vec3f(l0, l1, l2));
    } else if (vertex_colors) {
      base = l0 * mesh.colors[t[0]] + l1 * mesh.colors[t[1]] + l2 * mesh.colors[t[2]];
    } else {
      base = o.color;
    }
    const float diffuse =
        0.22f + 0.68f * std::max(0.0f, nc.dot(key)) + 0.22f * std::max(0.0f, nc.dot(fill));
    const float spec = 0.18f * std::pow(std::max(0.0f, nc.dot(half_vec)), 40.0f);
    Vec3f col = base * diffuse + Vec3f::Constant(spec);
    if (o.wireframe) {
      // Distance in samples to the nearest edge: barycentric times that corner's height.
      const float ax = sx[t[0]], ay = sy[t[0]], bx = sx[t[1]], by = sy[t[1]], qx = sx[t[2]],
                  qy = sy[t[2]];
      const float twice = std::abs((bx - ax) * (qy - ay) - (by - ay) * (qx - ax));
      const float h0 = twice / std::hypot(qx - bx, qy - by);
      const float h1 = twice / std::hypot(ax - qx, ay - qy);
      const float h2 = twice / std::hypot(bx - ax, by - ay);
      const float d = std::min({screen_l[0] * h0, screen_l[1] * h1, screen_l[2] * h2});
      const float a = std::clamp(0.5f * wire_px + 0.5f - d, 0.0f, 1.0f);
      col = (1.0f - a) * col + a * o.wire_color;
    }
    return col;
  };

  RenderResult result;
  Picture& pic = result.picture;
  pic.width = o.width;
  pic.height = o.height;
  pic.rgb.resize(static_cast<std::size_t>(o.width) * o.height * 3);
  std::atomic<std::int64_t> covered_pixels{0};
  // Each tile rasterizes its faces into tile-sized buffers (cache-resident, ~100 KB at 2x2
  // samples), shades its samples and box-filters them into its output pixels.
  tbb::parallel_for(tbb::blocked_range<int>(0, tiles_x * tiles_y, 1), [&](const auto& r) {
    const std::size_t n_local = static_cast<std::size_t>(tile) * tile;
    std::vector<float> depth(n_local), b1(n_local), b2(n_local);
    std::vector<Index> face(n_local);
    std::int64_t covered = 0;
    const float inv_samples = 1.0f / static_cast<float>(ss * ss);
    for (int t_index = r.begin(); t_index < r.end(); ++t_index) {
      const int px0 = (t_index % tiles_x) * tile, py0 = (t_index / tiles_x) * tile;
      const int px1 = std::min(W, px0 + tile) - 1, py1 = std::min(H, py0 + tile) - 1;
      std::fill(depth.begin(), depth.end(), -std::numeric_limits<float>::infinity());
      std::fill(face.begin(), face.end(), Index{-1});
      for (Index f : bins[t_index]) {
        const Face& t = mesh.faces[f];
        const float ax = sx[t[0]], ay = sy[t[0]], bx = sx[t[1]], by = sy[t[1]], cx = sx[t[2]],
                    cy = sy[t[2]];
        const float area = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
        const float inv_area = 1.0f / area;
        const int x0 = std::max(px0, static_cast<int>(std::floor(std::min({ax, bx, cx}))));
        const int x1 = std::min(px1, static_cast<int>(std::ceil(std::max({ax, bx, cx}))));
        const int y0 = std::max(py0, static_cast<int>(std::floor(std::min({ay, by, cy}))));
        const int y1 = std::min(py1, static_cast<int>(std::ceil(std::max({ay, by, cy}))));
        const float za = sz[t[0]], zb = sz[t[1]], zc = sz[t[2]];
        // Barycentric l1 (of b) and l2 (of c) are affine in the sample position.
        const float l1dx = (cy - ay) * inv_area, l1dy = -(cx - ax) * inv_area;
        const float l2dx = -(by - ay) * inv_area, l2dy = (bx - ax) * inv_area;
        for (int y = y0; y <= y1; ++y) {
          const float py = y + 0.5f - ay;
          for (int x = x0; x <= x1; ++x) {
            const float pxf = x + 0.5f - ax;
            const float l1 = pxf * l1dx + py * l1dy;
            const float l2 = pxf * l2dx + py * l2dy;
            const float l0 = 1.0f - l1 - l2;
            // A small tolerance closes cracks between neighbours from float rounding.
            if (l0 < -1e-5f || l1 < -1e-5f || l2 < -1e-5f) continue;
            const float z = l0 * za + l1 * zb + l2 * zc;
            const std::size_t s = static_cast<std::size_t>(y - py0) * tile + (x - px0);
            if (z <= depth[s]) continue;
            depth[s] = z;
            face[s] = f;
            b1[s] = l1;
            b2[s] = l2;
          }
        }
      }
      for (int y = py0 / ss; y <= py1 / ss; ++y)
        for (int x = px0 / ss; x <= px1 / ss; ++x) {
          Vec3f sum = Vec3f::Zero();
          bool any = false;
          for (int j = 0; j < ss; ++j)
            for (int i = 0; i < ss; ++i) {
              const std::size_t s =
                  static_cast<std::size_t>(y * ss + j - py0) * tile + (x * ss + i - px0);
              if (face[s] < 0) {
                sum += o.background;
              } else {
                sum += shade(face[s], b1[s], b2[s]);
                any = true;
              }
            }
          covered += any ? 1 : 0;
          std::uint8_t* out = &pic.rgb[(static_cast<std::size_t>(y) * o.width + x) * 3];
          for (int c = 0; c < 3; ++c) out[c] = to_byte(sum[c] * inv_samples);
        }
    }
    covered_pixels += covered;
  });
  result.drawn_faces = drawn;
  result.covered_pixels = covered_pixels.load();
  result.seconds = watch.seconds();
  return result;
}

Picture side_by_side(std::span<const Picture> pictures, int gap, const Vec3f& background) {
  Picture out;
  for (const Picture& p : pictures) {
    out.width += p.width;
    out.height = std::max(out.height, p.height);
  }
  if (pictures.empty()) return out;
  gap = std::max(0, gap);
  out.width += gap * static_cast<int>(pictures.size() - 1);
  out.rgb.resize(static_cast<std::size_t>(out.width) * out.height * 3);
  const std::uint8_t bg[3] = {to_byte(background.x()), to_byte(background.y()),
                              to_byte(background.z())};
  for (std::size_t i = 0; i < out.rgb.size(); ++i) out.rgb[i] = bg[i % 3];
  int x0 = 0;
  for (const Picture& p : pictures) {
    const int y0 = (out.height - p.height) / 2;
    for (int y = 0; y < p.height; ++y)
      std::copy_n(&p.rgb[static_cast<std::size_t>(y) * p.width * 3], p.width * 3,
                  &out.rgb[(static_cast<std::size_t>(y0 + y) * out.width + x0) * 3]);
    x0 += p.width + gap;
  }
  return out;
}

std::string encode_png(const Picture& picture) {
  if (picture.width <= 0 || picture.height <= 0 ||
      picture.rgb.size() != static_cast<std::size_t>(picture.width) * picture.height * 3)
    throw_invalid_input("encode_png: picture of " + std::to_string(picture.width) + "x" +
                        std::to_string(picture.height) + " pixels holds " +
                        std::to_string(picture.rgb.size()) + " bytes");
  std::string bytes;
  auto append = [](void* context, void* data, int size) {
    static_cast<std::string*>(context)->append(static_cast<const char*>(data),
                                               static_cast<std::size_t>(size));
  };
  if (!stbi_write_png_to_func(append, &bytes, picture.width, picture.height, 3, picture.rgb.data(),
                              picture.width * 3))
    throw_io_error("encode_png: stb_image_write failed");
  return bytes;
}

void write_picture(const std::filesystem::path& path, const Picture& picture) {
  write_string_atomically(path, encode_png(picture));
}

SurfaceColor sphere_checkerboard(std::span<const Vec3> sphere_points, std::span<const Face> faces,
                                 int cells) {
  if (cells < 1) throw_invalid_input("sphere_checkerboard: cells must be at least 1");
  const double step = kPi / cells;
  return [sphere_points, faces, step](Index f, const Vec3f& l) -> Vec3f {
    const Face& t = faces[f];
    const Vec3 s =
        l.x() * sphere_points[t[0]] + l.y() * sphere_points[t[1]] + l.z() * sphere_points[t[2]];
    const double lon = std::atan2(s.y(), s.x());
    const double lat = std::atan2(s.z(), std::hypot(s.x(), s.y()));
    const int u = static_cast<int>(std::floor(lon / step));
    const int v = static_cast<int>(std::floor(lat / step));
    return ((u + v) & 1) != 0 ? Vec3f(0.86f, 0.36f, 0.2f) : Vec3f(0.96f, 0.93f, 0.86f);
  };
}

}  // namespace globe
