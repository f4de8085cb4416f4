// Feature points and pin files (the constraint itself: constrain.cpp).
#include "globe/sphere/constrain.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "globe/core/error.h"

namespace globe {

namespace {

std::string strip_comment(const std::string& line) {
  const auto hash = line.find('#');
  return hash == std::string::npos ? line : line.substr(0, hash);
}

bool blank(const std::string& s) {
  return std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isspace(c); });
}

// Calls fn(line, text, number) for every line of `path` that has content once its '#' comment
// is cut (text: the line without it; number counts from 1). Feature and pin files share this.
template <class Fn>
void for_each_content_line(const std::filesystem::path& path, const std::string& kind, Fn&& fn) {
  std::ifstream in(path);
  if (!in) throw_io_error(path.string() + ": cannot open the " + kind + " file");
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::string text = strip_comment(line);
    if (!blank(text)) fn(line, text, number);
  }
}

// A vertex or face index token: a whole non-negative number that fits an Index.
std::optional<Index> parse_index(const std::string& token) {
  std::size_t used = 0;
  long long v = -1;
  try {
    v = std::stoll(token, &used);
  } catch (const std::logic_error&) {
    return std::nullopt;
  }
  if (used != token.size() || v < 0 || v > 2147483647) return std::nullopt;
  return static_cast<Index>(v);
}

// A coordinate token: a whole finite number.
std::optional<double> parse_number(const std::string& token) {
  std::size_t used = 0;
  double x = 0.0;
  try {
    x = std::stod(token, &used);
  } catch (const std::logic_error&) {
    return std::nullopt;
  }
  if (used != token.size() || !std::isfinite(x)) return std::nullopt;
  return x;
}

}  // namespace

std::vector<FeaturePoint> read_feature_file(const std::filesystem::path& path) {
  std::vector<FeaturePoint> out;
  for_each_content_line(
      path, "feature", [&](const std::string&, const std::string& text, int number) {
        auto bad = [&](const std::string& why) {
          throw_io_error(path.string() + ":" + std::to_string(number) + ": " + why +
                         " (expected \"v INDEX\", \"INDEX\" or \"f FACE b0 b1 b2\")");
        };
        auto index = [&](const std::string& token) {
          const std::optional<Index> i = parse_index(token);
          if (!i) bad("bad index \"" + printable_excerpt(token) + "\"");
          return *i;
        };
        std::istringstream ss(text);
        std::string head;
        ss >> head;
        FeaturePoint p;
        if (head == "f") {
          std::string f;
          if (!(ss >> f)) bad("missing face index");
          p.face = index(f);
          for (double& b : p.bary)
            if (!(ss >> b) || !std::isfinite(b)) bad("missing or bad barycentric coordinate");
        } else if (head == "v") {
          std::string v;
          if (!(ss >> v)) bad("missing vertex index");
          p.vertex = index(v);
        } else {
          p.vertex = index(head);
        }
        std::string extra;
        if (ss >> extra) bad("unexpected \"" + printable_excerpt(extra) + "\"");
        out.push_back(p);
      });
  if (out.empty()) throw_io_error(path.string() + ": no feature points in the file");
  return out;
}

std::vector<PinPoint> read_pin_file(const std::filesystem::path& path) {
  std::vector<PinPoint> out;
  for_each_content_line(
      path, "pin", [&](const std::string& line, const std::string& text, int number) {
        auto bad = [&](const std::string& why) {
          throw_io_error(
              path.string() + ":" + std::to_string(number) + ": " + why + " in '" +
              printable_excerpt(line) +
              "' (expected \"v INDEX x y z\", \"INDEX x y z\" or \"f FACE b0 b1 b2 x y z\")");
        };
        std::istringstream ss(text);
        std::vector<std::string> tokens;
        for (std::string t; ss >> t;) tokens.push_back(t);
        auto index = [&](const std::string& token) {
          const std::optional<Index> i = parse_index(token);
          if (!i) bad("bad index '" + printable_excerpt(token) + "'");
          return *i;
        };
        auto number_at = [&](std::size_t i) {
          const std::optional<double> x = parse_number(tokens[i]);
          if (!x) bad("bad number '" + printable_excerpt(tokens[i]) + "'");
          return *x;
        };
        PinPoint p;
        p.line = number;
        std::size_t at = 0;
        if (tokens[0] == "f") {
          if (tokens.size() != 8) bad(std::to_string(tokens.size()) + " fields");
          p.point.face = index(tokens[1]);
          for (int c = 0; c < 3; ++c) p.point.bary[c] = number_at(2 + c);
          at = 5;
        } else {
          at = tokens[0] == "v" ? 1 : 0;
          if (tokens.size() != at + 4) bad(std::to_string(tokens.size()) + " fields");
          p.point.vertex = index(tokens[at]);
          ++at;
        }
        const Vec3 t(number_at(at), number_at(at + 1), number_at(at + 2));
        if (t.norm() < 1e-12) bad("the target point is zero");
        p.target = t.normalized();
        out.push_back(p);
      });
  if (out.empty()) throw_io_error(path.string() + ": no pins in the file");
  return out;
}

void resolve_pins(Mesh& mesh, const std::filesystem::path& path, std::span<const PinPoint> pins,
                  std::vector<Index>& vertices, std::vector<Vec3>& targets) {
  const std::string file = path.string();
  auto where = [&](std::size_t i) { return file + ":" + std::to_string(pins[i].line) + ": "; };
  const Index nv = mesh.n_vertices(), nf = mesh.n_faces();
  std::map<Index, std::size_t> by_vertex, by_face;
  for (std::size_t i = 0; i < pins.size(); ++i) {
    const FeaturePoint& p = pins[i].point;
    if (p.vertex >= 0) {
      if (p.vertex >= nv)
        throw_invalid_input(where(i) + "vertex " + std::to_string(p.vertex) + " is out of range (" +
                            mesh.name + " has " + std::to_string(nv) + " vertices, 0.." +
                            std::to_string(nv - 1) + ")");
      if (const auto [it, fresh] = by_vertex.emplace(p.vertex, i); !fresh)
        throw_invalid_input(where(i) + "vertex " + std::to_string(p.vertex) +
                            " is already pinned on line " + std::to_string(pins[it->second].line) +
                            "; pin each vertex once");
    } else {
      if (p.face >= nf)
        throw_invalid_input(where(i) + "face " + std::to_string(p.face) + " is out of range (" +
                            mesh.name + " has " + std::to_string(nf) + " faces, 0.." +
                            std::to_string(nf - 1) + ")");
      const double lo = *std::min_element(p.bary.begin(), p.bary.end());
      if (std::abs(p.bary[0] + p.bary[1] + p.bary[2] - 1.0) > 1e-6 || lo < 1e-6)
        throw_invalid_input(where(i) +
                            "barycentrics must be > 0 and sum to 1 (a point inside "
                            "face " +
                            std::to_string(p.face) +
                            "; pin a vertex for a point on "
                            "its boundary)");
      if (const auto [it, fresh] = by_face.emplace(p.face, i); !fresh)
        throw_invalid_input(where(i) + "face " + std::to_string(p.face) +
                            " already has a pin on line " + std::to_string(pins[it->second].line) +
                            "; pin one point per face (or give a vertex)");
    }
    for (std::size_t j = 0; j < i; ++j)
      if ((pins[i].target - pins[j].target).norm() < 1e-6)
        throw_invalid_input(where(i) + "the same target as line " + std::to_string(pins[j].line) +
                            "; pins need distinct target points");
  }
  std::vector<FeaturePoint> points;
  for (const PinPoint& p : pins) points.push_back(p.point);
  vertices = make_feature_vertices(mesh, points);
  targets.clear();
  for (const PinPoint& p : pins) targets.push_back(p.target);
}

std::vector<Index> make_feature_vertices(Mesh& mesh, std::span<const FeaturePoint> features) {
  const Index nf = mesh.n_faces();
  std::vector<Index> out;
  std::set<Index> split_faces;
  for (size_t i = 0; i < features.size(); ++i) {
    const FeaturePoint& p = features[i];
    const std::string what = mesh.name + ": feature " + std::to_string(i);
    if (p.vertex >= 0) {
      if (p.vertex >= mesh.n_vertices())
        throw_invalid_input(what + ": vertex " + std::to_string(p.vertex) +
                            " is out of range (the mesh has " + std::to_string(mesh.n_vertices()) +
                            " vertices)");
      out.push_back(p.vertex);
      continue;
    }
    if (p.face < 0 || p.face >= nf)
      throw_invalid_input(what + ": face " + std::to_string(p.face) +
                          " is out of range (the mesh has " + std::to_string(nf) + " faces)");
    const double sum = p.bary[0] + p.bary[1] + p.bary[2];
    if (std::abs(sum - 1.0) > 1e-6 || *std::min_element(p.bary.begin(), p.bary.end()) < 0.0)
      throw_invalid_input(what + ": barycentrics must be ≥ 0 and sum to 1");
    if (*std::min_element(p.bary.begin(), p.bary.end()) < 1e-6)
      throw_invalid_input(what + ": the point is on an edge of face " + std::to_string(p.face) +
                          "; give the nearest vertex or a point inside the face");
    if (!split_faces.insert(p.face).second)
      throw_invalid_input(what + ": a second feature in face " + std::to_string(p.face) +
                          "; give one of them as a vertex");
    const Face f = mesh.faces[p.face];
    const Index v = mesh.n_vertices();
    auto blend3 = [&](const auto& a) {
      return (p.bary[0] * a[f[0]] + p.bary[1] * a[f[1]] + p.bary[2] * a[f[2]]).eval();
    };
    mesh.positions.push_back(blend3(mesh.positions));
    if (mesh.has_normals()) mesh.normals.push_back(blend3(mesh.normals).normalized());
    if (mesh.has_colors()) {
      const Vec3f c = static_cast<float>(p.bary[0]) * mesh.colors[f[0]] +
                      static_cast<float>(p.bary[1]) * mesh.colors[f[1]] +
                      static_cast<float>(p.bary[2]) * mesh.colors[f[2]];
      mesh.colors.push_back(c);
    }
    if (mesh.has_texcoords()) mesh.texcoords.push_back(blend3(mesh.texcoords));
    mesh.faces[p.face] = {f[0], f[1], v};
    mesh.faces.push_back({f[1], f[2], v});
    mesh.faces.push_back({f[2], f[0], v});
    if (!mesh.hole_faces.empty()) {
      const std::uint8_t h = mesh.hole_faces[p.face];
      mesh.hole_faces.push_back(h);
      mesh.hole_faces.push_back(h);
    }
    out.push_back(v);
  }
  std::map<Index, size_t> seen;
  for (size_t i = 0; i < out.size(); ++i) {
    const auto [it, fresh] = seen.emplace(out[i], i);
    if (!fresh)
      throw_invalid_input(mesh.name + ": features " + std::to_string(it->second) + " and " +
                          std::to_string(i) + " are both on vertex " + std::to_string(out[i]) +
                          "; each feature needs its own vertex");
  }
  return out;
}

}  // namespace globe
