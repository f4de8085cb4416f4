// Mesh readers. They are hand-written on purpose (docs/mesh.md, "Why our own parsers"): OpenMesh's
// importers feed faces through add_face(), which drops or duplicates non-manifold faces and
// vertices, so counts of non-manifold edges/vertices and duplicate faces could not be reported
// exactly, and its readers accept truncated or garbage files without an error that names the line.
#include <algorithm>
#include <array>
#include <bit>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <unordered_map>

#include "detail/text_scan.h"
#include "globe/core/error.h"
#include "globe/core/timer.h"
#include "globe/mesh/io.h"

namespace globe {

namespace fs = std::filesystem;
using detail::fail;
using detail::fail_at;
using detail::TextCursor;

namespace {

constexpr std::int64_t kMaxIndex = std::numeric_limits<Index>::max() - 1;

/// double -> float without undefined behaviour for values beyond the float range (they become
/// ±infinity, which the callers reject or clamp).
float to_float(double x) {
  constexpr double kMax = static_cast<double>(std::numeric_limits<float>::max());
  if (x > kMax) return std::numeric_limits<float>::infinity();
  if (x < -kMax) return -std::numeric_limits<float>::infinity();
  return static_cast<float>(x);
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

/// Appends a polygon as a triangle fan (v0, vi, vi+1), counting the split in the report.
void add_polygon(Mesh& mesh, const std::vector<Index>& poly, ReadReport& report) {
  for (std::size_t i = 1; i + 1 < poly.size(); ++i)
    mesh.faces.push_back({poly[0], poly[i], poly[i + 1]});
  if (poly.size() > 3) {
    ++report.polygons_triangulated;
    report.triangles_added += static_cast<Index>(poly.size() - 3);
  }
}

void note_polygons(ReadReport& report) {
  if (report.polygons_triangulated > 0) {
    report.notes.push_back(std::to_string(report.polygons_triangulated) +
                           " polygons with more than 3 vertices were fan-triangulated (+" +
                           std::to_string(report.triangles_added) + " triangles)");
  }
}

void require_nonempty(const Mesh& mesh, const std::string& name) {
  if (mesh.positions.empty()) fail(name, "no vertices (not a mesh file?)");
  if (mesh.faces.empty())
    fail(name, "no faces (" + std::to_string(mesh.positions.size()) +
                   " vertices but no triangles; a point cloud is not a mesh)");
}

// ---------------------------------------------------------------------------------------------
// OBJ

Mesh parse_obj(std::string_view bytes, const std::string& name, const ReadOptions& options,
               ReadReport& report) {
  report.format = "obj";
  Mesh mesh;
  mesh.positions.reserve(bytes.size() / 40);
  mesh.faces.reserve(bytes.size() / 20);
  std::vector<Vec3f> colors;
  std::int64_t colored = 0;
  std::vector<Vec2> vts;
  std::vector<Vec3> vns;
  // Per-vertex attribute index chosen from face corners (-1: none yet).
  std::vector<std::int32_t> vertex_vt, vertex_vn;
  std::int64_t vt_conflicts = 0, vn_conflicts = 0;
  std::int64_t ignored_statements = 0;
  std::string first_ignored;
  // Forward references (a face using a vertex defined later) are allowed by most readers; the
  // range check then happens at the end, reporting the line of the first offending face.
  std::int64_t pending_bad_line = 0, pending_bad_index = 0;

  std::vector<Index> poly, poly_vt, poly_vn;
  TextCursor in(bytes, name);
  while (!in.at_end()) {
    in.skip_blanks();
    char c = in.peek();
    if (c == '\n' || c == '#' || c == '\0') {
      in.skip_line();
      continue;
    }
    std::string_view key = in.token();
    if (key == "v") {
      Vec3 p;
      for (int k = 0; k < 3; ++k) {
        if (!in.read_double(p[k])) fail_at(name, in.line(), "vertex needs 3 numeric coordinates");
      }
      double rgb[3];
      if (in.read_double(rgb[0])) {
        // "v x y z w" (rational weight) or "v x y z r g b" (vertex colors, common extension)
        if (in.read_double(rgb[1])) {
          if (!in.read_double(rgb[2])) fail_at(name, in.line(), "vertex color needs 3 components");
          if (colors.size() < mesh.positions.size())
            colors.resize(mesh.positions.size(), Vec3f::Zero());
          colors.push_back(Vec3f(to_float(rgb[0]), to_float(rgb[1]), to_float(rgb[2])));
          ++colored;
        }
      }
      if (!in.at_eol()) fail_at(name, in.line(), "unexpected text after vertex coordinates");
      mesh.positions.push_back(p);
      if (static_cast<std::int64_t>(mesh.positions.size()) > kMaxIndex)
        fail_at(name, in.line(), "too many vertices");
    } else if (key == "f") {
      poly.clear();
      poly_vt.clear();
      poly_vn.clear();
      const std::int64_t nv = static_cast<std::int64_t>(mesh.positions.size());
      while (!in.at_eol()) {
        std::int64_t idx[3] = {0, 0, 0};
        bool has[3] = {false, false, false};
        if (!in.read_int_raw(idx[0])) {
          fail_at(name, in.line(), "bad face corner '" + printable_excerpt(in.token()) + "'");
        }
        has[0] = true;
        for (int k = 1; k < 3 && in.peek() == '/'; ++k) {
          in.advance();
          if (in.peek() == '/') continue;  // "v//vn"
          if (!in.read_int_raw(idx[k])) fail_at(name, in.line(), "bad face corner");
          has[k] = true;
        }
        if (!TextCursor::is_space(in.peek()) && in.peek() != '\0') {
          fail_at(name, in.line(), "bad face corner");
        }
        // OBJ indices are 1-based; negative ones count back from the last vertex defined so far.
        std::int64_t v = idx[0];
        if (v == 0) fail_at(name, in.line(), "face index 0 is invalid (OBJ indices start at 1)");
        if (v < 0) {
          if (-v > nv) {
            fail_at(name, in.line(),
                    "face index " + std::to_string(v) + " out of range (" + std::to_string(nv) +
                        " vertices defined so far)");
          }
          v = nv + v;
        } else {
          if (v > kMaxIndex) {
            fail_at(name, in.line(),
                    "face index " + std::to_string(v) + " out of range (" + std::to_string(nv) +
                        " vertices)");
          }
          if (v > nv && pending_bad_line == 0) {
            pending_bad_line = in.line();
            pending_bad_index = v;
          }
          v = v - 1;
        }
        poly.push_back(static_cast<Index>(v));
        if (options.read_attributes) {
          auto resolve = [&](std::int64_t i, std::size_t count) -> std::int32_t {
            const auto n = static_cast<std::int64_t>(count);
            if (i < 0)
              i = n + i;
            else
              i = i - 1;
            if (i < 0 || i >= n) {
              fail_at(name, in.line(),
                      "texture/normal index out of range (" + std::to_string(n) + " defined)");
            }
            return static_cast<std::int32_t>(i);
          };
          poly_vt.push_back(has[1] ? resolve(idx[1], vts.size()) : -1);
          poly_vn.push_back(has[2] ? resolve(idx[2], vns.size()) : -1);
        }
      }
      if (poly.size() < 3) {
        fail_at(name, in.line(),
                "face with " + std::to_string(poly.size()) + " vertices (need at least 3)");
      }
      if (options.read_attributes) {
        for (std::size_t k = 0; k < poly.size(); ++k) {
          auto assign = [&](std::vector<std::int32_t>& per_vertex, std::int32_t value,
                            std::int64_t& conflicts) {
            if (value < 0) return;
            auto v = static_cast<std::size_t>(poly[k]);
            // A vertex defined later takes at least 7 more bytes ("v 0 0 0"), so a forward
            // reference beyond that can never resolve (the range check at the end rejects the
            // file); it must not size the per-vertex table (1e9 would allocate 4 GB).
            if (v >= mesh.positions.size() + in.remaining() / 7 + 1) return;
            if (per_vertex.size() <= v)
              per_vertex.resize(std::max(v + 1, mesh.positions.size()), -1);
            if (per_vertex[v] < 0)
              per_vertex[v] = value;
            else if (per_vertex[v] != value)
              ++conflicts;
          };
          assign(vertex_vt, poly_vt[k], vt_conflicts);
          assign(vertex_vn, poly_vn[k], vn_conflicts);
        }
      }
      add_polygon(mesh, poly, report);
    } else if (key == "vt") {
      Vec2 t;
      if (!in.read_double(t[0])) fail_at(name, in.line(), "texture coordinate needs a number");
      if (!in.read_double(t[1])) t[1] = 0.0;
      double w;
      in.read_double(w);
      if (!in.at_eol()) fail_at(name, in.line(), "unexpected text after texture coordinate");
      if (options.read_attributes) vts.push_back(t);
    } else if (key == "vn") {
      Vec3 n;
      for (int k = 0; k < 3; ++k)
        if (!in.read_double(n[k])) fail_at(name, in.line(), "normal needs 3 numbers");
      if (!in.at_eol()) fail_at(name, in.line(), "unexpected text after normal");
      if (options.read_attributes) vns.push_back(n);
    } else {
      // Other statements (o, g, s, usemtl, mtllib, l, p, vp, curves...) carry no triangle data.
      bool word = !key.empty();
      for (char ch : key) {
        if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_')) word = false;
      }
      if (!word) {
        if (mesh.positions.empty())
          fail(name, "not a mesh file (not an OBJ: line " + std::to_string(in.line()) + ")");
        fail_at(name, in.line(), "unexpected text (not an OBJ statement)");
      }
      if (ignored_statements++ == 0) first_ignored = std::string(key);
    }
    in.skip_line();
  }
  const auto nv = static_cast<std::int64_t>(mesh.positions.size());
  if (pending_bad_line != 0) {
    // Some forward reference may still be valid; find the first that is not.
    if (pending_bad_index > nv) {
      fail_at(name, pending_bad_line,
              "face index " + std::to_string(pending_bad_index) + " out of range (" +
                  std::to_string(nv) + " vertices)");
    }
    for (const Face& f : mesh.faces) {
      for (Index v : f) {
        if (v >= nv) {
          fail(name, "face index " + std::to_string(v + 1) + " out of range (" +
                         std::to_string(nv) + " vertices)");
        }
      }
    }
  }
  require_nonempty(mesh, name);
  if (options.read_attributes) {
    if (colored > 0) {
      if (colored == nv) {
        mesh.colors = std::move(colors);
      } else {
        report.notes.push_back("vertex colors on only " + std::to_string(colored) + " of " +
                               std::to_string(nv) + " vertices: colors dropped");
      }
    }
    auto finish = [&](std::vector<std::int32_t>& per_vertex, auto& values, auto& out,
                      std::int64_t conflicts, const char* what) {
      if (per_vertex.empty()) return;
      per_vertex.resize(static_cast<std::size_t>(nv), -1);
      std::int64_t missing = 0;
      out.assign(static_cast<std::size_t>(nv), std::decay_t<decltype(values[0])>::Zero());
      for (std::size_t v = 0; v < per_vertex.size(); ++v) {
        if (per_vertex[v] < 0)
          ++missing;
        else
          out[v] = values[static_cast<std::size_t>(per_vertex[v])];
      }
      if (conflicts > 0) {
        report.notes.push_back(std::string(what) + " seams: " + std::to_string(conflicts) +
                               " face corners disagree with their vertex; kept the first value");
      }
      if (missing > 0) {
        report.notes.push_back(std::to_string(missing) + " vertices have no " + what +
                               " (set to zero)");
      }
    };
    finish(vertex_vt, vts, mesh.texcoords, vt_conflicts, "texcoord");
    finish(vertex_vn, vns, mesh.normals, vn_conflicts, "normal");
  }
  if (ignored_statements > 0) {
    report.notes.push_back(std::to_string(ignored_statements) +
                           " OBJ statements without triangle data ignored (first: '" +
                           printable_excerpt(first_ignored) + "')");
  }
  return mesh;
}

// ---------------------------------------------------------------------------------------------
// OFF

Mesh parse_off(std::string_view bytes, const std::string& name, const ReadOptions& options,
               ReadReport& report) {
  report.format = "off";
  TextCursor in(bytes, name);
  in.skip_whitespace_and_comments();
  std::string_view key = in.token();
  bool has_st = false, has_c = false, has_n = false;
  std::int64_t counts[3] = {-1, -1, 0};
  int n_counts = 0;
  {
    std::string k(key);
    std::size_t pos = k.rfind("OFF");
    if (pos == std::string::npos || pos + 3 != k.size()) {
      // Headerless OFF starts directly with the counts.
      if (key.empty() || !std::isdigit(static_cast<unsigned char>(key[0])))
        fail(name, "not a mesh file (no OFF header)");
      auto r = std::from_chars(key.data(), key.data() + key.size(), counts[0]);
      if (r.ec != std::errc() || r.ptr != key.data() + key.size())
        fail(name, "not a mesh file (no OFF header)");
      n_counts = 1;
    } else {
      std::string prefix = k.substr(0, pos);
      if (prefix.rfind("ST", 0) == 0) {
        has_st = true;
        prefix = prefix.substr(2);
      }
      if (!prefix.empty() && prefix[0] == 'C') {
        has_c = true;
        prefix = prefix.substr(1);
      }
      if (!prefix.empty() && prefix[0] == 'N') {
        has_n = true;
        prefix = prefix.substr(1);
      }
      if (!prefix.empty())
        fail(name, "unsupported OFF variant '" + printable_excerpt(k) + "' (only [ST][C][N]OFF)");
      if (in.token() == "BINARY") fail(name, "binary OFF is not supported");
    }
  }
  for (; n_counts < 2; ++n_counts) {
    in.skip_whitespace_and_comments();
    if (in.at_end()) fail(name, "truncated OFF header (missing vertex/face counts)");
    if (!in.read_int(counts[n_counts]))
      fail_at(name, in.line(), "expected vertex and face counts after the OFF header");
  }
  if (!in.at_eol() && in.peek() != '#' && !in.read_int(counts[2]))
    fail_at(name, in.line(), "bad edge count in OFF header");
  const std::int64_t nv = counts[0], nf = counts[1];
  if (nv < 0 || nf < 0) fail(name, "negative vertex or face count in OFF header");
  if (nv > options.max_elements || nf > options.max_elements || nv > kMaxIndex)
    fail(name, "OFF header declares too many elements (" + std::to_string(nv) + " vertices, " +
                   std::to_string(nf) + " faces)");
  if (nv == 0) fail(name, "no vertices (not a mesh file?)");
  // Each vertex line needs at least ~6 bytes ("0 0 0\n"): reject absurd headers before reserving.
  if (nv > static_cast<std::int64_t>(bytes.size()) / 6 + 1 ||
      nf > static_cast<std::int64_t>(bytes.size()) / 6 + 1) {
    fail(name, "truncated OFF (header declares " + std::to_string(nv) + " vertices and " +
                   std::to_string(nf) + " faces, file too short)");
  }
  in.skip_line();
  Mesh mesh;
  mesh.positions.resize(static_cast<std::size_t>(nv));
  if (has_n && options.read_attributes) mesh.normals.resize(static_cast<std::size_t>(nv));
  if (has_c && options.read_attributes) mesh.colors.resize(static_cast<std::size_t>(nv));
  if (has_st && options.read_attributes) mesh.texcoords.resize(static_cast<std::size_t>(nv));
  float max_color = 0.0f;
  for (std::int64_t v = 0; v < nv; ++v) {
    in.skip_whitespace_and_comments();
    if (in.at_end()) {
      fail(name, "truncated OFF (expected " + std::to_string(nv) + " vertices, got " +
                     std::to_string(v) + ")");
    }
    Vec3& p = mesh.positions[static_cast<std::size_t>(v)];
    for (int k = 0; k < 3; ++k)
      if (!in.read_double(p[k])) fail_at(name, in.line(), "vertex needs 3 numeric coordinates");
    if (has_n) {
      Vec3 n;
      for (int k = 0; k < 3; ++k)
        if (!in.read_double(n[k])) fail_at(name, in.line(), "NOFF vertex needs a normal");
      if (options.read_attributes) mesh.normals[static_cast<std::size_t>(v)] = n;
    }
    // The rest of the line: [r g b [a]] [s t]; extra trailing numbers are ignored.
    double rest[8];
    int n_rest = 0;
    while (n_rest < 8 && in.read_double(rest[n_rest])) ++n_rest;
    if (!in.at_eol() && in.peek() != '#') fail_at(name, in.line(), "unexpected text after vertex");
    const int need = (has_c ? 3 : 0) + (has_st ? 2 : 0);
    if (n_rest < need) {
      fail_at(name, in.line(),
              std::string("vertex needs ") + (has_c ? "a color " : "") +
                  (has_st ? "a texture coordinate" : ""));
    }
    const int color_n = has_c ? (has_st ? n_rest - 2 : n_rest) : 0;
    if (has_c) {
      Vec3f col(to_float(rest[0]), to_float(rest[1]), to_float(rest[2]));
      max_color = std::max(max_color, col.maxCoeff());
      if (options.read_attributes) mesh.colors[static_cast<std::size_t>(v)] = col;
    }
    if (has_st && options.read_attributes) {
      const int at = has_c ? std::min(color_n, 4) : 0;
      mesh.texcoords[static_cast<std::size_t>(v)] = Vec2(rest[at], rest[at + 1]);
    }
    in.skip_line();
  }
  if (max_color > 1.0f) {
    for (Vec3f& c : mesh.colors) c /= 255.0f;
  }
  mesh.faces.reserve(static_cast<std::size_t>(nf));
  std::vector<Index> poly;
  for (std::int64_t f = 0; f < nf; ++f) {
    in.skip_whitespace_and_comments();
    if (in.at_end()) {
      fail(name, "truncated OFF (expected " + std::to_string(nf) + " faces, got " +
                     std::to_string(f) + ")");
    }
    std::int64_t n;
    if (!in.read_int(n)) fail_at(name, in.line(), "expected a face (vertex count, then indices)");
    if (n < 3)
      fail_at(name, in.line(), "face with " + std::to_string(n) + " vertices (need at least 3)");
    if (n > nv)
      fail_at(name, in.line(),
              "face with " + std::to_string(n) + " vertices (more than the mesh has)");
    poly.clear();
    for (std::int64_t k = 0; k < n; ++k) {
      std::int64_t idx;
      if (!in.read_int(idx)) {
        if (in.at_eol())
          fail_at(name, in.line(), "face has fewer indices than its count " + std::to_string(n));
        fail_at(name, in.line(), "bad face index '" + printable_excerpt(in.token()) + "'");
      }
      if (idx < 0 || idx >= nv) {
        fail_at(name, in.line(),
                "face index " + std::to_string(idx) + " out of range (" + std::to_string(nv) +
                    " vertices)");
      }
      poly.push_back(static_cast<Index>(idx));
    }
    add_polygon(mesh, poly, report);
    in.skip_line();  // per-face colors are ignored
  }
  require_nonempty(mesh, name);
  return mesh;
}

// ---------------------------------------------------------------------------------------------
// PLY

enum class PlyType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64, Invalid };

PlyType ply_type(std::string_view s) {
  if (s == "char" || s == "int8") return PlyType::Int8;
  if (s == "uchar" || s == "uint8") return PlyType::UInt8;
  if (s == "short" || s == "int16") return PlyType::Int16;
  if (s == "ushort" || s == "uint16") return PlyType::UInt16;
  if (s == "int" || s == "int32") return PlyType::Int32;
  if (s == "uint" || s == "uint32") return PlyType::UInt32;
  if (s == "float" || s == "float32") return PlyType::Float32;
  if (s == "double" || s == "float64") return PlyType::Float64;
  return PlyType::Invalid;
}

int ply_size(PlyType t) {
  switch (t) {
    case PlyType::Int8:
    case PlyType::UInt8:
      return 1;
    case PlyType::Int16:
    case PlyType::UInt16:
      return 2;
    case PlyType::Int32:
    case PlyType::UInt32:
    case PlyType::Float32:
      return 4;
    case PlyType::Float64:
      return 8;
    default:
      return 0;
  }
}

bool ply_is_integer(PlyType t) {
  return t != PlyType::Float32 && t != PlyType::Float64;
}

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::Invalid;
  bool is_list = false;
  PlyType count_type = PlyType::Invalid;
};

struct PlyElement {
  std::string name;
  std::int64_t count = 0;
  std::vector<PlyProperty> properties;
};

/// Reads one binary value of type t at p (which has at least ply_size(t) bytes).
template <bool kSwap>
double ply_binary_value(const unsigned char* p, PlyType t) {
  unsigned char b[8];
  const int n = ply_size(t);
  if constexpr (kSwap) {
    for (int i = 0; i < n; ++i) b[i] = p[n - 1 - i];
  } else {
    std::memcpy(b, p, static_cast<std::size_t>(n));
  }
  switch (t) {
    case PlyType::Int8: {
      std::int8_t v;
      std::memcpy(&v, b, 1);
      return v;
    }
    case PlyType::UInt8:
      return b[0];
    case PlyType::Int16: {
      std::int16_t v;
      std::memcpy(&v, b, 2);
      return v;
    }
    case PlyType::UInt16: {
      std::uint16_t v;
      std::memcpy(&v, b, 2);
      return v;
    }
    case PlyType::Int32: {
      std::int32_t v;
      std::memcpy(&v, b, 4);
      return v;
    }
    case PlyType::UInt32: {
      std::uint32_t v;
      std::memcpy(&v, b, 4);
      return v;
    }
    case PlyType::Float32: {
      float v;
      std::memcpy(&v, b, 4);
      return v;
    }
    case PlyType::Float64: {
      double v;
      std::memcpy(&v, b, 8);
      return v;
    }
    default:
      return 0.0;
  }
}

/// Where a vertex property goes.
enum class VSlot { X, Y, Z, NX, NY, NZ, R, G, B, U, V, Extra, Ignore };

VSlot vertex_slot(const std::string& n) {
  if (n == "x") return VSlot::X;
  if (n == "y") return VSlot::Y;
  if (n == "z") return VSlot::Z;
  if (n == "nx") return VSlot::NX;
  if (n == "ny") return VSlot::NY;
  if (n == "nz") return VSlot::NZ;
  if (n == "red" || n == "r" || n == "diffuse_red") return VSlot::R;
  if (n == "green" || n == "g" || n == "diffuse_green") return VSlot::G;
  if (n == "blue" || n == "b" || n == "diffuse_blue") return VSlot::B;
  if (n == "alpha" || n == "a" || n == "diffuse_alpha") return VSlot::Ignore;
  if (n == "s" || n == "u" || n == "texture_u" || n == "texture_s") return VSlot::U;
  if (n == "t" || n == "v" || n == "texture_v" || n == "texture_t") return VSlot::V;
  return VSlot::Extra;
}

/// A source of PLY values: ascii tokens or binary bytes, with the counters a truncation message
/// needs.
class PlyReader {
 public:
  enum class Mode { Ascii, BinaryLE, BinaryBE };
  PlyReader(std::string_view body, Mode mode, const std::string& name, std::int64_t first_line)
      : mode_(mode), text_(body, name), name_(name), line_offset_(first_line - 1) {
    bin_ = reinterpret_cast<const unsigned char*>(body.data());
    bin_end_ = bin_ + body.size();
  }

  /// Reads one value; returns false when the data ends (truncation).
  bool value(PlyType t, double& out) {
    if (mode_ == Mode::Ascii) {
      text_.skip_whitespace();
      if (text_.at_end()) return false;
      if (ply_is_integer(t)) {
        std::int64_t i;
        if (!text_.read_int(i)) {
          double d;
          if (!text_.read_double(d) || d != std::floor(d) || std::fabs(d) > 9e18)
            fail_at(name_, line(),
                    "expected an integer, got '" + printable_excerpt(text_.token()) + "'");
          i = static_cast<std::int64_t>(d);
        }
        out = static_cast<double>(i);
      } else {
        if (!text_.read_double(out))
          fail_at(name_, line(),
                  "expected a number, got '" + printable_excerpt(text_.token()) + "'");
        // Same value as the binary encoding of this property would give.
        if (t == PlyType::Float32) out = static_cast<double>(to_float(out));
      }
      return true;
    }
    const int n = ply_size(t);
    if (bin_end_ - bin_ < n) return false;
    out = mode_ == Mode::BinaryBE ? ply_binary_value<true>(bin_, t)
                                  : ply_binary_value<false>(bin_, t);
    bin_ += n;
    return true;
  }
  bool ascii() const { return mode_ == Mode::Ascii; }
  std::int64_t line() const { return text_.line() + line_offset_; }
  std::size_t bytes_left() const { return static_cast<std::size_t>(bin_end_ - bin_); }

 private:
  Mode mode_;
  TextCursor text_;
  std::string name_;
  std::int64_t line_offset_;
  const unsigned char* bin_;
  const unsigned char* bin_end_;
};

Mesh parse_ply(std::string_view bytes, const std::string& name, const ReadOptions& options,
               ReadReport& report) {
  if (bytes.substr(0, 3) != "ply" || (bytes.size() > 3 && bytes[3] != '\n' && bytes[3] != '\r'))
    fail(name, "not a mesh file (no 'ply' header)");
  // Header: up to "end_header\n".
  std::size_t header_end = std::string_view::npos;
  for (std::size_t pos = bytes.find("end_header"); pos != std::string_view::npos;
       pos = bytes.find("end_header", pos + 1)) {
    if (pos > 0 && bytes[pos - 1] != '\n') continue;
    std::size_t e = pos + 10;
    while (e < bytes.size() && (bytes[e] == ' ' || bytes[e] == '\t' || bytes[e] == '\r')) ++e;
    if (e < bytes.size() && bytes[e] == '\n') {
      header_end = e + 1;
      break;
    }
    if (e == bytes.size()) {
      header_end = e;
      break;
    }
  }
  if (header_end == std::string_view::npos) fail(name, "truncated PLY header (no end_header)");
  std::string_view header = bytes.substr(0, header_end);
  TextCursor h(header, name);
  h.skip_line();  // "ply"
  PlyReader::Mode mode = PlyReader::Mode::Ascii;
  bool have_format = false;
  std::vector<PlyElement> elements;
  while (!h.at_end()) {
    std::string_view key = h.token();
    if (key.empty()) {
      h.skip_line();
      continue;
    }
    if (key == "format") {
      std::string_view f = h.token();
      if (f == "ascii")
        mode = PlyReader::Mode::Ascii;
      else if (f == "binary_little_endian")
        mode = PlyReader::Mode::BinaryLE;
      else if (f == "binary_big_endian")
        mode = PlyReader::Mode::BinaryBE;
      else
        fail_at(name, h.line(), "unknown PLY format '" + printable_excerpt(f) + "'");
      have_format = true;
    } else if (key == "element") {
      PlyElement e;
      e.name = std::string(h.token());
      if (!h.read_int(e.count) || e.count < 0)
        fail_at(name, h.line(), "bad element count for '" + printable_excerpt(e.name) + "'");
      if (e.count > options.max_elements)
        fail_at(name, h.line(),
                "element '" + printable_excerpt(e.name) + "' count " + std::to_string(e.count) +
                    " exceeds the limit");
      elements.push_back(std::move(e));
    } else if (key == "property") {
      if (elements.empty()) fail_at(name, h.line(), "property before any element");
      PlyProperty p;
      std::string_view t = h.token();
      if (t == "list") {
        p.is_list = true;
        p.count_type = ply_type(h.token());
        p.type = ply_type(h.token());
        if (p.count_type == PlyType::Invalid || p.type == PlyType::Invalid ||
            !ply_is_integer(p.count_type))
          fail_at(name, h.line(), "bad list property types");
      } else {
        p.type = ply_type(t);
        if (p.type == PlyType::Invalid)
          fail_at(name, h.line(), "unknown property type '" + printable_excerpt(t) + "'");
      }
      p.name = std::string(h.token());
      if (p.name.empty()) fail_at(name, h.line(), "property without a name");
      elements.back().properties.push_back(std::move(p));
    } else if (key == "comment" || key == "obj_info" || key == "end_header") {
    } else {
      fail_at(name, h.line(), "unknown PLY header line '" + printable_excerpt(key) + "'");
    }
    h.skip_line();
  }
  if (!have_format) fail(name, "PLY header has no format line");
  report.format = mode == PlyReader::Mode::Ascii      ? "ply-ascii"
                  : mode == PlyReader::Mode::BinaryLE ? "ply-binary-le"
                                                      : "ply-binary-be";
  std::int64_t body_line = 1;
  for (char c : header)
    if (c == '\n') ++body_line;
  PlyReader r(bytes.substr(header_end), mode, name, body_line);

  Mesh mesh;
  const PlyElement* vertex_el = nullptr;
  const PlyElement* face_el = nullptr;
  for (const auto& e : elements) {
    if (e.name == "vertex" && !vertex_el) vertex_el = &e;
    if (e.name == "face" && !face_el) face_el = &e;
  }
  if (!vertex_el) fail(name, "PLY has no vertex element");
  if (vertex_el->count > kMaxIndex) fail(name, "too many vertices");
  // Binary: every element has a minimum byte size; reject absurd counts before allocating.
  if (mode != PlyReader::Mode::Ascii) {
    long double min_bytes = 0;
    for (const auto& e : elements) {
      std::int64_t per = 0;
      for (const auto& p : e.properties)
        per += p.is_list ? ply_size(p.count_type) : ply_size(p.type);
      min_bytes += static_cast<long double>(per) * static_cast<long double>(e.count);
    }
    if (min_bytes > static_cast<long double>(r.bytes_left())) {
      // Find which element runs out, for the message.
      long double left = static_cast<long double>(r.bytes_left());
      for (const auto& e : elements) {
        std::int64_t per = 0;
        for (const auto& p : e.properties)
          per += p.is_list ? ply_size(p.count_type) : ply_size(p.type);
        long double need = static_cast<long double>(per) * static_cast<long double>(e.count);
        if (need > left) {
          auto got = per > 0 ? static_cast<std::int64_t>(left / per) : 0;
          std::string what = e.name == "vertex" ? "vertices"
                             : e.name == "face" ? "faces"
                                                : ("'" + printable_excerpt(e.name) + "' elements");
          bool lists = false;
          for (const auto& p : e.properties) lists = lists || p.is_list;
          fail(name, "truncated binary PLY (expected " + std::to_string(e.count) + " " + what +
                         ", got " + (lists ? "at most " : "") + std::to_string(got) + ")");
        }
        left -= need;
      }
    }
  } else {
    if (vertex_el->count > static_cast<std::int64_t>(bytes.size()) ||
        (face_el && face_el->count > static_cast<std::int64_t>(bytes.size()))) {
      fail(name, "truncated PLY (header declares more elements than the file has bytes)");
    }
  }
  const std::int64_t nv = vertex_el->count;
  std::vector<VSlot> slots;
  bool has_xyz[3] = {false, false, false};
  bool has_normal = false, has_color = false, has_uv = false;
  bool color_is_int = false;
  for (const auto& p : vertex_el->properties) {
    VSlot s = p.is_list ? VSlot::Ignore : vertex_slot(p.name);
    if (s == VSlot::X) has_xyz[0] = true;
    if (s == VSlot::Y) has_xyz[1] = true;
    if (s == VSlot::Z) has_xyz[2] = true;
    if (s == VSlot::NX || s == VSlot::NY || s == VSlot::NZ) has_normal = true;
    if (s == VSlot::R || s == VSlot::G || s == VSlot::B) {
      has_color = true;
      color_is_int = ply_is_integer(p.type);
    }
    if (s == VSlot::U || s == VSlot::V) has_uv = true;
    if (s == VSlot::Extra) report.vertex_properties[p.name].reserve(static_cast<std::size_t>(nv));
    slots.push_back(s);
  }
  if (!has_xyz[0] || !has_xyz[1] || !has_xyz[2]) fail(name, "PLY vertex element lacks x, y or z");
  const bool attrs = options.read_attributes;
  mesh.positions.resize(static_cast<std::size_t>(nv), Vec3::Zero());
  if (attrs && has_normal) mesh.normals.resize(static_cast<std::size_t>(nv), Vec3::Zero());
  if (attrs && has_color) mesh.colors.resize(static_cast<std::size_t>(nv), Vec3f::Zero());
  if (attrs && has_uv) mesh.texcoords.resize(static_cast<std::size_t>(nv), Vec2::Zero());
  const float color_scale = color_is_int ? 1.0f / 255.0f : 1.0f;
  std::vector<Index> poly;
  std::int64_t faces_read = 0;
  for (const auto& e : elements) {
    const bool is_vertex = &e == vertex_el, is_face = &e == face_el;
    int face_prop = -1;
    if (is_face) {
      for (std::size_t k = 0; k < e.properties.size(); ++k) {
        const auto& p = e.properties[k];
        if (p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index")) {
          face_prop = static_cast<int>(k);
          break;
        }
      }
      if (face_prop < 0) fail(name, "PLY face element has no vertex_indices list");
      if (!ply_is_integer(e.properties[static_cast<std::size_t>(face_prop)].type))
        fail(name, "PLY vertex_indices must be an integer list");
      mesh.faces.reserve(static_cast<std::size_t>(e.count));
    }
    for (std::int64_t i = 0; i < e.count; ++i) {
      auto truncated = [&]() {
        std::string what = is_vertex ? "vertices"
                           : is_face ? "faces"
                                     : ("'" + printable_excerpt(e.name) + "' elements");
        fail(name, std::string(r.ascii() ? "truncated PLY" : "truncated binary PLY") +
                       " (expected " + std::to_string(e.count) + " " + what + ", got " +
                       std::to_string(i) + ")");
      };
      for (std::size_t k = 0; k < e.properties.size(); ++k) {
        const auto& p = e.properties[k];
        if (p.is_list) {
          double cnt;
          if (!r.value(p.count_type, cnt)) truncated();
          if (cnt < 0 || cnt > 1e7)
            fail_at(name, r.line(), "bad list length " + std::to_string(cnt));
          const auto n = static_cast<std::int64_t>(cnt);
          const bool indices = is_face && static_cast<int>(k) == face_prop;
          if (indices) {
            if (n < 3)
              fail_at(name, r.line(),
                      "face with " + std::to_string(n) + " vertices (need at least 3)");
            poly.clear();
          }
          for (std::int64_t j = 0; j < n; ++j) {
            double v;
            if (!r.value(p.type, v)) truncated();
            if (indices) {
              if (v < 0 || v >= static_cast<double>(nv)) {
                std::string where = r.ascii() ? "" : " (face " + std::to_string(i) + ")";
                std::string msg = "face index " + std::to_string(static_cast<std::int64_t>(v)) +
                                  " out of range (" + std::to_string(nv) + " vertices)" + where;
                if (r.ascii()) fail_at(name, r.line(), msg);
                fail(name, msg);
              }
              poly.push_back(static_cast<Index>(v));
            }
          }
          if (indices) {
            add_polygon(mesh, poly, report);
            ++faces_read;
          }
        } else {
          double v;
          if (!r.value(p.type, v)) truncated();
          if (!is_vertex) continue;
          const auto vi = static_cast<std::size_t>(i);
          switch (slots[k]) {
            case VSlot::X:
            case VSlot::Y:
            case VSlot::Z:
              if (!std::isfinite(v)) {
                std::string msg =
                    "vertex " + std::to_string(i) + " has a NaN or infinite coordinate";
                if (r.ascii()) fail_at(name, r.line(), msg);
                fail(name, msg);
              }
              mesh.positions[vi][static_cast<int>(slots[k]) - static_cast<int>(VSlot::X)] = v;
              break;
            case VSlot::NX:
            case VSlot::NY:
            case VSlot::NZ:
              if (attrs)
                mesh.normals[vi][static_cast<int>(slots[k]) - static_cast<int>(VSlot::NX)] = v;
              break;
            case VSlot::R:
            case VSlot::G:
            case VSlot::B:
              if (attrs)
                mesh.colors[vi][static_cast<int>(slots[k]) - static_cast<int>(VSlot::R)] =
                    to_float(v) * color_scale;
              break;
            case VSlot::U:
            case VSlot::V:
              if (attrs)
                mesh.texcoords[vi][static_cast<int>(slots[k]) - static_cast<int>(VSlot::U)] = v;
              break;
            case VSlot::Extra:
              report.vertex_properties[p.name].push_back(v);
              break;
            case VSlot::Ignore:
              break;
          }
        }
      }
    }
  }
  if (!face_el) fail(name, "PLY has no face element (a point cloud is not a mesh)");
  (void)faces_read;
  require_nonempty(mesh, name);
  return mesh;
}

// ---------------------------------------------------------------------------------------------
// STL

struct PositionHash {
  std::size_t operator()(const Vec3& p) const noexcept {
    std::uint64_t h = 1469598103934665603ull;
    for (int k = 0; k < 3; ++k) {
      double d = p[k] == 0.0 ? 0.0 : p[k];  // +0 and -0 weld
      std::uint64_t b = std::bit_cast<std::uint64_t>(d);
      h ^= b + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
    }
    return static_cast<std::size_t>(h);
  }
};
struct PositionEq {
  bool operator()(const Vec3& a, const Vec3& b) const noexcept { return a == b; }
};

class StlBuilder {
 public:
  StlBuilder(Mesh& mesh, bool weld, std::size_t expected) : mesh_(mesh), weld_(weld) {
    if (weld_) map_.reserve(expected / 2 + 16);
  }
  Index add(const Vec3& p) {
    if (!weld_) {
      mesh_.positions.push_back(p);
      return static_cast<Index>(mesh_.positions.size() - 1);
    }
    auto [it, inserted] = map_.try_emplace(p, static_cast<Index>(mesh_.positions.size()));
    if (inserted)
      mesh_.positions.push_back(p);
    else
      ++welded_;
    return it->second;
  }
  Index welded() const { return welded_; }

 private:
  Mesh& mesh_;
  bool weld_;
  Index welded_ = 0;
  std::unordered_map<Vec3, Index, PositionHash, PositionEq> map_;
};

Mesh parse_stl_binary(std::string_view bytes, const std::string& name, const ReadOptions& options,
                      ReadReport& report) {
  report.format = "stl-binary";
  if (bytes.size() < 84) fail(name, "truncated binary STL (shorter than its 84-byte header)");
  std::uint32_t n;
  std::memcpy(&n, bytes.data() + 80, 4);
  if constexpr (std::endian::native == std::endian::big) n = __builtin_bswap32(n);
  const std::uint64_t have = (bytes.size() - 84) / 50;
  if (have < n) {
    fail(name, "truncated binary STL (expected " + std::to_string(n) + " triangles, got " +
                   std::to_string(have) + ")");
  }
  if (n == 0) fail(name, "no faces (binary STL with 0 triangles)");
  if (static_cast<std::int64_t>(n) > options.max_elements) fail(name, "too many triangles");
  Mesh mesh;
  mesh.faces.reserve(n);
  StlBuilder b(mesh, options.weld_stl, std::size_t{n} * 3);
  const char* p = bytes.data() + 84;
  for (std::uint32_t t = 0; t < n; ++t, p += 50) {
    Face f;
    for (int c = 0; c < 3; ++c) {
      Vec3 v;
      for (int k = 0; k < 3; ++k) {
        float x;
        std::memcpy(&x, p + 12 + 12 * c + 4 * k, 4);
        if (!std::isfinite(x))
          fail(name, "triangle " + std::to_string(t) + " has a NaN or infinite coordinate");
        v[k] = x;
      }
      f[static_cast<std::size_t>(c)] = b.add(v);
    }
    mesh.faces.push_back(f);
  }
  report.welded_vertices = b.welded();
  if (b.welded() > 0)
    report.notes.push_back("STL: welded " + std::to_string(b.welded()) + " coincident corners");
  return mesh;
}

Mesh parse_stl_ascii(std::string_view bytes, const std::string& name, const ReadOptions& options,
                     ReadReport& report) {
  report.format = "stl-ascii";
  Mesh mesh;
  StlBuilder b(mesh, options.weld_stl, bytes.size() / 40);
  TextCursor in(bytes, name);
  Face f{};
  int corner = 0;
  bool in_facet = false;
  std::int64_t facet_line = 0;
  while (!in.at_end()) {
    in.skip_whitespace();
    if (in.at_end()) break;
    std::string_view key = in.token();
    if (key == "vertex") {
      if (!in_facet) fail_at(name, in.line(), "vertex outside a facet");
      if (corner >= 3) fail_at(name, in.line(), "facet with more than 3 vertices");
      Vec3 v;
      for (int k = 0; k < 3; ++k)
        if (!in.read_double(v[k])) fail_at(name, in.line(), "vertex needs 3 numeric coordinates");
      f[static_cast<std::size_t>(corner++)] = b.add(v);
    } else if (key == "facet") {
      if (in_facet) fail_at(name, in.line(), "facet inside a facet (missing endfacet)");
      in_facet = true;
      corner = 0;
      facet_line = in.line();
    } else if (key == "endfacet") {
      if (!in_facet) fail_at(name, in.line(), "endfacet without facet");
      if (corner != 3)
        fail_at(name, in.line(), "facet with " + std::to_string(corner) + " vertices (need 3)");
      mesh.faces.push_back(f);
      in_facet = false;
    } else if (key == "solid" || key == "endsolid") {
      if (in_facet) fail_at(name, in.line(), "'" + printable_excerpt(key) + "' inside a facet");
    } else if (key == "outer" || key == "endloop") {
    } else {
      fail_at(name, in.line(), "unexpected text in ASCII STL '" + printable_excerpt(key) + "'");
    }
    in.skip_line();
    if (static_cast<std::int64_t>(mesh.faces.size()) > options.max_elements)
      fail(name, "too many triangles");
  }
  if (in_facet) fail_at(name, facet_line, "truncated ASCII STL (facet not closed)");
  require_nonempty(mesh, name);
  report.welded_vertices = b.welded();
  if (b.welded() > 0)
    report.notes.push_back("STL: welded " + std::to_string(b.welded()) + " coincident corners");
  return mesh;
}

Mesh parse_stl(std::string_view bytes, const std::string& name, const ReadOptions& options,
               ReadReport& report) {
  // Binary files may also start with "solid": decide by the size the header's count implies.
  if (bytes.size() >= 84) {
    std::uint32_t n;
    std::memcpy(&n, bytes.data() + 80, 4);
    if (84 + 50 * static_cast<std::uint64_t>(n) == bytes.size())
      return parse_stl_binary(bytes, name, options, report);
  }
  std::size_t i = 0;
  while (i < bytes.size() && TextCursor::is_space(bytes[i])) ++i;
  if (bytes.substr(i, 5) == "solid" && !detail::looks_binary(bytes))
    return parse_stl_ascii(bytes, name, options, report);
  return parse_stl_binary(bytes, name, options, report);
}

}  // namespace

MeshFormat format_from_extension(const fs::path& path) {
  std::string ext = lower(path.extension().string());
  if (ext == ".obj") return MeshFormat::Obj;
  if (ext == ".off") return MeshFormat::Off;
  if (ext == ".ply") return MeshFormat::Ply;
  if (ext == ".stl") return MeshFormat::Stl;
  if (ext == ".glb") return MeshFormat::Glb;
  throw_invalid_input(path.string() + ": unknown mesh format '" + printable_excerpt(ext) +
                      "' (use .obj, .off, .ply or .stl)");
}

Mesh parse_mesh(std::string_view bytes, MeshFormat format, const std::string& name,
                const ReadOptions& options, ReadReport* report) {
  Stopwatch timer;
  ReadReport local;
  ReadReport& rep = report ? *report : local;
  rep = ReadReport{};
  if (format == MeshFormat::Glb)
    throw_invalid_input(name +
                        ": globe writes glTF (.glb) but does not read it; convert it to "
                        ".obj, .off, .ply or .stl");
  if (detail::is_blank(bytes)) fail(name, "empty file");
  if (format != MeshFormat::Stl && format != MeshFormat::Ply && detail::looks_binary(bytes))
    fail(name, "not a mesh file (binary data)");
  Mesh mesh;
  switch (format) {
    case MeshFormat::Obj:
      mesh = parse_obj(bytes, name, options, rep);
      break;
    case MeshFormat::Off:
      mesh = parse_off(bytes, name, options, rep);
      break;
    case MeshFormat::Ply:
      mesh = parse_ply(bytes, name, options, rep);
      break;
    case MeshFormat::Stl:
      mesh = parse_stl(bytes, name, options, rep);
      break;
    case MeshFormat::Glb:  // rejected above
    case MeshFormat::Auto:
      throw_invalid_input(name + ": parse_mesh needs an explicit format");
  }
  note_polygons(rep);
  mesh.name = name;
  rep.seconds = timer.seconds();
  return mesh;
}

Mesh read_mesh(const fs::path& path, const ReadOptions& options, ReadReport* report) {
  Stopwatch timer;
  const std::string name = path.string();
  MeshFormat format =
      options.format == MeshFormat::Auto ? format_from_extension(path) : options.format;
  std::error_code ec;
  if (fs::is_directory(path, ec)) fail(name, "is a directory, not a mesh file");
  std::FILE* file = std::fopen(name.c_str(), "rb");
  if (!file) fail(name, std::string("cannot open (") + std::strerror(errno) + ")");
  std::string bytes;
  char buffer[1 << 16];
  std::size_t got;
  while ((got = std::fread(buffer, 1, sizeof buffer, file)) > 0) bytes.append(buffer, got);
  const bool bad = std::ferror(file) != 0;
  std::fclose(file);
  if (bad) fail(name, "read error");
  Mesh mesh = parse_mesh(bytes, format, name, options, report);
  if (report) report->seconds = timer.seconds();
  return mesh;
}

}  // namespace globe
