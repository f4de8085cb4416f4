// The page is the template web/viewer.html with three placeholders filled: the import map
// (three.js and its OrbitControls as base64 data: URLs, which module imports resolve from a
// file:// page without any server or network), the data (JSON; meshes as base64 float32 /
// uint32 arrays, which the page decodes straight into typed arrays) and the extensions' scripts.
#include "globe/render/view.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <span>

#include "globe/core/atomic_file.h"
#include "globe/core/error.h"
#include "globe/core/timer.h"
#include "globe/gim/folder.h"
#include "globe/gim/image_io.h"
#include "globe/mesh/io.h"
#include "globe/remesh/lod.h"
#include "globe/remesh/remesh.h"
#include "globe/remesh/sample.h"
#include "globe/render/render.h"
#include "render/detail/viewer_assets.h"

namespace globe {

namespace {

namespace fs = std::filesystem;

std::string base64(const void* data, std::size_t size) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* p = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < size; i += 3) {
    const unsigned v = (p[i] << 16) | (p[i + 1] << 8) | p[i + 2];
    for (int k = 3; k >= 0; --k) out.push_back(kAlphabet[(v >> (6 * k)) & 63]);
  }
  if (i < size) {
    const unsigned v = (p[i] << 16) | (i + 1 < size ? p[i + 1] << 8 : 0);
    out.push_back(kAlphabet[(v >> 18) & 63]);
    out.push_back(kAlphabet[(v >> 12) & 63]);
    out.push_back(i + 1 < size ? kAlphabet[(v >> 6) & 63] : '=');
    out.push_back('=');
  }
  return out;
}

std::string base64(std::string_view s) {
  return base64(s.data(), s.size());
}

std::string floats_base64(std::span<const Vec3> v) {
  std::vector<float> p;
  p.reserve(v.size() * 3);
  for (const Vec3& x : v)
    for (int k = 0; k < 3; ++k) p.push_back(static_cast<float>(x[k]));
  return base64(p.data(), p.size() * sizeof(float));
}

nlohmann::json mesh_json(std::span<const Vec3> positions, std::span<const Face> faces, int n,
                         std::span<const Vec3> normals = {}) {
  std::vector<float> p;
  p.reserve(positions.size() * 3);
  for (const Vec3& v : positions)
    for (int k = 0; k < 3; ++k) p.push_back(static_cast<float>(v[k]));
  std::vector<std::uint32_t> idx;
  idx.reserve(faces.size() * 3);
  for (const Face& f : faces)
    for (Index v : f) idx.push_back(static_cast<std::uint32_t>(v));
  nlohmann::json j = {{"vertices", positions.size()},
                      {"faces", faces.size()},
                      {"positions", base64(p.data(), p.size() * sizeof(float))},
                      {"indices", base64(idx.data(), idx.size() * sizeof(std::uint32_t))}};
  if (n > 0) j["n"] = n;
  if (normals.size() == positions.size() && !normals.empty()) j["normals"] = floats_base64(normals);
  return j;
}

std::string html_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out.push_back(c);
    }
  }
  return out;
}

void replace_once(std::string& page, const std::string& key, const std::string& value) {
  const auto at = page.find(key);
  if (at == std::string::npos)
    throw_numerical_error("viewer template: placeholder " + key + " missing (a build error)");
  page.replace(at, key.size(), value);
}

void replace_all(std::string& page, const std::string& key, const std::string& value) {
  for (auto at = page.find(key); at != std::string::npos; at = page.find(key, at + value.size()))
    page.replace(at, key.size(), value);
}

std::string format_number(double v) {
  if (!std::isfinite(v)) return "-";
  char buf[32];
  if (v == std::floor(v) && std::abs(v) < 1e15)
    std::snprintf(buf, sizeof buf, "%.0f", v);
  else
    std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// The report's scalar entries, and the seconds' total, as [name, text] rows.
nlohmann::json report_rows(const nlohmann::json& report) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& [key, value] : report.items()) {
    if (value.is_number())
      rows.push_back({key, format_number(value.get<double>())});
    else if (value.is_string() && key != "outputs")
      rows.push_back({key, value.get<std::string>()});
    else if (value.is_boolean())
      rows.push_back({key, value.get<bool>() ? "yes" : "no"});
    else if (key == "grid" && value.is_object())
      rows.push_back({key, std::to_string(value.value("width", 0)) + " x " +
                               std::to_string(value.value("height", 0)) +
                               (value.value("charts", 1) > 1 ? " x 6" : "")});
  }
  if (report.contains("seconds") && report["seconds"].contains("total") &&
      report["seconds"]["total"].is_number())
    rows.push_back({"seconds total", format_number(report["seconds"]["total"].get<double>())});
  return rows;
}

bool is_power_of_two(int n) {
  return n > 0 && (n & (n - 1)) == 0;
}

}  // namespace

bool viewer_available() {
  return !detail::viewer_three_module().empty();
}

ViewResult write_view_html(const fs::path& dir, const fs::path& output,
                           const ViewOptions& options) {
  Stopwatch watch;
  if (!viewer_available())
    throw_invalid_input(
        "globe view: this globe was built without three.js (web/node_modules/three was missing "
        "at configure time); run `npm ci` in web/ (scripts/setup does) and rebuild");
  ViewResult result;
  const GeometryImageFolder folder = read_geometry_image_folder(dir);
  const DomainGrid& grid = folder.grid;
  nlohmann::json data;
  data["report"] = folder.report;
  data["numbers"] = report_rows(folder.report);

  // The input and its parametrization.
  fs::path input_path = options.input;
  std::error_code ec;
  if (input_path.empty() && fs::exists(dir / "input.ply", ec)) input_path = dir / "input.ply";
  Frame frame;
  if (!input_path.empty()) {
    ReadReport rep;
    const Mesh input = read_mesh(input_path, {}, &rep);
    const auto& props = rep.vertex_properties;
    if (!props.count("sx") || !props.count("sy") || !props.count("sz"))
      throw_invalid_input(
          input_path.string() +
          ": has no per-vertex sx sy sz (its parametrization); pass the "
          "input.ply that `globe remesh` writes or the PREFIX.ply of `globe param`");
    std::vector<Vec3> sphere(input.positions.size());
    for (std::size_t v = 0; v < sphere.size(); ++v)
      sphere[v] = Vec3(props.at("sx")[v], props.at("sy")[v], props.at("sz")[v]);
    // Colours from the input's normals, the same on the sphere: where each part of the model went.
    const std::vector<Vec3> normals = vertex_normals(input);
    std::vector<Vec3> colors(normals.size());
    for (std::size_t v = 0; v < normals.size(); ++v)
      colors[v] = Vec3::Constant(0.35) + 0.55 * (0.5 * (normals[v] + Vec3::Ones()));
    data["input"] = mesh_json(input.positions, input.faces, 0);
    data["input"]["colors"] = floats_base64(colors);
    data["sphere"] = mesh_json(sphere, input.faces, 0, sphere);
    data["sphere"]["colors"] = data["input"]["colors"];
    data["input_caption"] = "coloured by its normals";
    data["sphere_caption"] = "the input's vertices on the sphere, same colours";
    frame = frame_of(input);
    result.has_input = true;
  } else {
    data["input_note"] = "no input.ply in " + dir.string() + " (remeshed by an older globe)";
    data["sphere_note"] = "no parametrization: pass --input PREFIX.ply of globe param";
    result.notes.push_back("no input.ply in " + dir.string() + ": the page shows the remesh only");
  }

  // The remesh and its levels of detail.
  const Mesh remesh = read_mesh(dir / "remesh.ply");
  if (frame.radius <= 0.0) frame = frame_of(remesh);
  data["frame"] = {{"center", {frame.center.x(), frame.center.y(), frame.center.z()}},
                   {"radius", frame.radius}};
  data["lod"] = nlohmann::json::array();
  if (options.lod && is_power_of_two(folder.n)) {
    BuildRemeshOptions bo;
    if (folder.report.contains("split"))
      bo.split = parse_cell_split(folder.report["split"].get<std::string>());
    bo.cell_diagonal_02 = folder.cell_diagonal_02;
    std::vector<LodLevel> levels =
        geometry_image_lod(grid, folder.positions, folder.valid, folder.normals, bo);
    std::sort(levels.begin(), levels.end(), [](const auto& a, const auto& b) { return a.n < b.n; });
    for (const LodLevel& l : levels)
      data["lod"].push_back(
          mesh_json(l.remesh.mesh.positions, l.remesh.mesh.faces, l.n, l.remesh.mesh.normals));
    result.lod_levels = static_cast<int>(levels.size());
  } else {
    const std::string why = options.lod ? "n = " + std::to_string(folder.n) +
                                              " is not a power of two: no levels of detail (§6)"
                                        : "levels of detail not embedded";
    data["lod_note"] = why;
    result.notes.push_back(why);
  }
  // Without levels the slider's only position is the remesh (with them, the finest level is it).
  if (data["lod"].empty())
    data["remesh"] = mesh_json(remesh.positions, remesh.faces, folder.n, remesh.normals);

  // The geometry image: Figure 14's shading and, per pixel, the surface point it stores.
  const int image_width = grid.width * grid.charts;
  std::vector<float> pixels(static_cast<std::size_t>(image_width) * grid.height * 3);
  for (int y = 0; y < grid.height; ++y)
    for (int x = 0; x < image_width; ++x) {
      const Vec3& p = folder.positions[grid.index(x / grid.width, x % grid.width, y)];
      for (int k = 0; k < 3; ++k)
        pixels[(static_cast<std::size_t>(y) * image_width + x) * 3 + k] = static_cast<float>(p[k]);
    }
  Picture preview;
  preview.width = image_width;
  preview.height = grid.height;
  preview.rgb =
      shade_geometry_image(folder.positions, folder.valid, grid.width, grid.height, grid.charts);
  data["image"] = {{"width", image_width},
                   {"height", grid.height},
                   {"charts", grid.charts},
                   {"png", "data:image/png;base64," + base64(encode_png(preview))},
                   {"positions", base64(pixels.data(), pixels.size() * sizeof(float))}};

  data["extensions"] = nlohmann::json::object();
  std::string scripts;
  for (const ViewExtension& e : options.extensions) {
    if (e.name.empty()) throw_invalid_input("globe view: an extension has no name");
    if (e.script.find("</script") != std::string::npos)
      throw_invalid_input("globe view: extension '" + e.name + "' contains </script");
    data["extensions"][e.name] = e.data;
    scripts += "<script type=\"module\">\n" + e.script + "\n</script>\n";
  }

  std::string title = options.title;
  if (title.empty())
    title = fs::path(folder.report.value("input", dir.string())).filename().string() + ", " +
            domain_name(folder.domain) + " n = " + std::to_string(folder.n);

  const nlohmann::json imports = {
      {"imports",
       {{"three", "data:text/javascript;base64," + base64(detail::viewer_three_module())},
        {"three/addons/controls/OrbitControls.js",
         "data:text/javascript;base64," + base64(detail::viewer_orbit_controls())}}}};
  std::string json = data.dump();
  replace_all(json, "</", "<\\/");  // keeps the JSON from closing its <script> element
  std::string page(detail::viewer_page_template());
  replace_once(page, "<!--@GLOBE_IMPORTMAP@-->",
               "<script type=\"importmap\">" + imports.dump() + "</script>");
  replace_once(page, "@GLOBE_DATA@", json);
  replace_once(page, "<!--@GLOBE_EXTENSIONS@-->", scripts);
  replace_all(page, "@GLOBE_TITLE@", html_escape(title));
  write_string_atomically(output, page);
  result.bytes = static_cast<std::int64_t>(page.size());
  result.seconds = watch.seconds();
  return result;
}

}  // namespace globe
