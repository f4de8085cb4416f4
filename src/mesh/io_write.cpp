// Mesh writers: the whole file is formatted in memory with std::to_chars (shortest round-trip
// representation of doubles by default) and written through write_file_atomically, so a failure
// never leaves a partial file.
#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <cstring>
#include <fstream>
#include <limits>

#include "globe/core/atomic_file.h"
#include "globe/core/error.h"
#include "globe/mesh/io.h"
#include "mesh/detail/gltf_write.h"

namespace globe {

namespace fs = std::filesystem;

namespace {

/// double -> float without undefined behaviour beyond the float range (gives ±infinity).
float to_float(double x) {
  constexpr double kMax = static_cast<double>(std::numeric_limits<float>::max());
  if (x > kMax) return std::numeric_limits<float>::infinity();
  if (x < -kMax) return -std::numeric_limits<float>::infinity();
  return static_cast<float>(x);
}

class Out {
 public:
  explicit Out(int precision) : precision_(precision) {}
  Out& num(double v) {
    char buf[64];
    auto r = precision_ >= 17
                 ? std::to_chars(buf, buf + sizeof buf, v)
                 : std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, precision_);
    s_.append(buf, r.ptr);
    return *this;
  }
  Out& num(float v) {  // shortest representation that round-trips in float
    char buf[64];
    auto r = precision_ >= 9
                 ? std::to_chars(buf, buf + sizeof buf, v)
                 : std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, precision_);
    s_.append(buf, r.ptr);
    return *this;
  }
  Out& integer(std::int64_t v) {
    char buf[32];
    auto r = std::to_chars(buf, buf + sizeof buf, v);
    s_.append(buf, r.ptr);
    return *this;
  }
  Out& str(std::string_view t) {
    s_.append(t);
    return *this;
  }
  Out& ch(char c) {
    s_.push_back(c);
    return *this;
  }
  template <typename T>
  Out& raw(T v) {  // little endian
    static_assert(std::is_arithmetic_v<T>);
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if constexpr (std::endian::native == std::endian::big) std::reverse(b, b + sizeof(T));
    s_.append(b, sizeof(T));
    return *this;
  }
  std::string& data() { return s_; }

 private:
  int precision_;
  std::string s_;
};

void check_mesh(const Mesh& mesh, const std::string& name, const WriteOptions& options) {
  const auto nv = mesh.positions.size();
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    for (Index v : mesh.faces[f]) {
      if (v < 0 || static_cast<std::size_t>(v) >= nv) {
        throw_invalid_input(name + ": cannot write: face " + std::to_string(f) + " has index " +
                            std::to_string(v) + " (" + std::to_string(nv) + " vertices)");
      }
    }
  }
  auto check = [&](std::size_t n, const char* what) {
    if (n != 0 && n != nv) {
      throw_invalid_input(name + ": cannot write: " + what + " has " + std::to_string(n) +
                          " entries for " + std::to_string(nv) + " vertices");
    }
  };
  check(mesh.normals.size(), "normals");
  check(mesh.colors.size(), "colors");
  check(mesh.texcoords.size(), "texcoords");
  for (const auto& [key, values] : options.vertex_properties) {
    if (values.size() != nv) {
      throw_invalid_input(name + ": cannot write: vertex property '" + key + "' has " +
                          std::to_string(values.size()) + " values for " + std::to_string(nv) +
                          " vertices");
    }
    if (key.empty() || key.find_first_of(" \t\r\n") != std::string::npos)
      throw_invalid_input(name + ": cannot write: bad vertex property name '" + key + "'");
  }
}

std::string format_obj(const Mesh& mesh, const WriteOptions& options) {
  Out o(options.precision);
  const bool n = options.write_attributes && mesh.has_normals();
  const bool c = options.write_attributes && mesh.has_colors();
  const bool t = options.write_attributes && mesh.has_texcoords();
  o.data().reserve(mesh.positions.size() * 60 + mesh.faces.size() * 30);
  o.str("# written by globe\n");
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    const Vec3& p = mesh.positions[v];
    o.str("v ").num(p.x()).ch(' ').num(p.y()).ch(' ').num(p.z());
    if (c) {
      const Vec3f& col = mesh.colors[v];
      o.ch(' ').num(col.x()).ch(' ').num(col.y()).ch(' ').num(col.z());
    }
    o.ch('\n');
  }
  if (t)
    for (const Vec2& uv : mesh.texcoords) o.str("vt ").num(uv.x()).ch(' ').num(uv.y()).ch('\n');
  if (n)
    for (const Vec3& nn : mesh.normals)
      o.str("vn ").num(nn.x()).ch(' ').num(nn.y()).ch(' ').num(nn.z()).ch('\n');
  for (const Face& f : mesh.faces) {
    o.ch('f');
    for (Index v : f) {
      o.ch(' ').integer(v + 1);
      if (t || n) {
        o.ch('/');
        if (t) o.integer(v + 1);
        if (n) o.ch('/').integer(v + 1);
      }
    }
    o.ch('\n');
  }
  return std::move(o.data());
}

std::string format_off(const Mesh& mesh, const WriteOptions& options) {
  Out o(options.precision);
  const bool n = options.write_attributes && mesh.has_normals();
  const bool c = options.write_attributes && mesh.has_colors();
  const bool t = options.write_attributes && mesh.has_texcoords();
  o.data().reserve(mesh.positions.size() * 60 + mesh.faces.size() * 30);
  o.str(t ? "ST" : "").str(c ? "C" : "").str(n ? "N" : "").str("OFF\n");
  o.integer(static_cast<std::int64_t>(mesh.positions.size())).ch(' ');
  o.integer(static_cast<std::int64_t>(mesh.faces.size())).str(" 0\n");
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    const Vec3& p = mesh.positions[v];
    o.num(p.x()).ch(' ').num(p.y()).ch(' ').num(p.z());
    if (n)
      o.ch(' ')
          .num(mesh.normals[v].x())
          .ch(' ')
          .num(mesh.normals[v].y())
          .ch(' ')
          .num(mesh.normals[v].z());
    if (c)
      o.ch(' ')
          .num(mesh.colors[v].x())
          .ch(' ')
          .num(mesh.colors[v].y())
          .ch(' ')
          .num(mesh.colors[v].z());
    if (t) o.ch(' ').num(mesh.texcoords[v].x()).ch(' ').num(mesh.texcoords[v].y());
    o.ch('\n');
  }
  for (const Face& f : mesh.faces)
    o.str("3 ").integer(f[0]).ch(' ').integer(f[1]).ch(' ').integer(f[2]).ch('\n');
  return std::move(o.data());
}

std::string format_ply(const Mesh& mesh, const WriteOptions& options) {
  Out o(options.precision);
  const bool n = options.write_attributes && mesh.has_normals();
  const bool c = options.write_attributes && mesh.has_colors();
  const bool t = options.write_attributes && mesh.has_texcoords();
  const bool bin = options.binary;
  o.str("ply\nformat ")
      .str(bin ? "binary_little_endian" : "ascii")
      .str(" 1.0\ncomment written by globe\n");
  o.str("element vertex ").integer(static_cast<std::int64_t>(mesh.positions.size())).ch('\n');
  o.str("property double x\nproperty double y\nproperty double z\n");
  if (n) o.str("property float nx\nproperty float ny\nproperty float nz\n");
  if (c) o.str("property uchar red\nproperty uchar green\nproperty uchar blue\n");
  if (t) o.str("property float s\nproperty float t\n");
  for (const auto& [key, values] : options.vertex_properties)
    o.str("property float ").str(key).ch('\n');
  o.str("element face ").integer(static_cast<std::int64_t>(mesh.faces.size())).ch('\n');
  o.str("property list uchar int vertex_indices\nend_header\n");
  auto color_byte = [](float x) {
    float y = (x >= 0.0f ? std::min(x, 1.0f) : 0.0f) * 255.0f + 0.5f;  // NaN -> 0
    return static_cast<std::uint8_t>(y);
  };
  std::vector<const std::vector<double>*> extras;
  for (const auto& [key, values] : options.vertex_properties) extras.push_back(&values);
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    const Vec3& p = mesh.positions[v];
    if (bin) {
      o.raw(p.x()).raw(p.y()).raw(p.z());
      if (n)
        o.raw(to_float(mesh.normals[v].x()))
            .raw(to_float(mesh.normals[v].y()))
            .raw(to_float(mesh.normals[v].z()));
      if (c)
        o.raw(color_byte(mesh.colors[v].x()))
            .raw(color_byte(mesh.colors[v].y()))
            .raw(color_byte(mesh.colors[v].z()));
      if (t) o.raw(to_float(mesh.texcoords[v].x())).raw(to_float(mesh.texcoords[v].y()));
      for (const auto* e : extras) o.raw(to_float((*e)[v]));
    } else {
      o.num(p.x()).ch(' ').num(p.y()).ch(' ').num(p.z());
      if (n)
        o.ch(' ')
            .num(to_float(mesh.normals[v].x()))
            .ch(' ')
            .num(to_float(mesh.normals[v].y()))
            .ch(' ')
            .num(to_float(mesh.normals[v].z()));
      if (c)
        o.ch(' ')
            .integer(color_byte(mesh.colors[v].x()))
            .ch(' ')
            .integer(color_byte(mesh.colors[v].y()))
            .ch(' ')
            .integer(color_byte(mesh.colors[v].z()));
      if (t)
        o.ch(' ').num(to_float(mesh.texcoords[v].x())).ch(' ').num(to_float(mesh.texcoords[v].y()));
      // Extra channels are float in the file: print the float value so reading it back is exact.
      for (const auto* e : extras) o.ch(' ').num(to_float((*e)[v]));
      o.ch('\n');
    }
  }
  for (const Face& f : mesh.faces) {
    if (bin) {
      o.raw(std::uint8_t{3})
          .raw(std::int32_t{f[0]})
          .raw(std::int32_t{f[1]})
          .raw(std::int32_t{f[2]});
    } else {
      o.str("3 ").integer(f[0]).ch(' ').integer(f[1]).ch(' ').integer(f[2]).ch('\n');
    }
  }
  return std::move(o.data());
}

std::string format_stl(const Mesh& mesh) {
  Out o(17);
  std::string header = "binary STL written by globe";
  header.resize(80, ' ');
  o.str(header).raw(static_cast<std::uint32_t>(mesh.faces.size()));
  for (const Face& f : mesh.faces) {
    const Vec3 &a = mesh.positions[f[0]], &b = mesh.positions[f[1]], &c = mesh.positions[f[2]];
    Vec3 nrm = (b - a).cross(c - a);
    const double len = nrm.norm();
    if (len > 0) nrm /= len;
    for (int k = 0; k < 3; ++k) o.raw(to_float(nrm[k]));
    for (const Vec3* p : {&a, &b, &c})
      for (int k = 0; k < 3; ++k) o.raw(to_float((*p)[k]));
    o.raw(std::uint16_t{0});
  }
  return std::move(o.data());
}

}  // namespace

MeshFormat parse_mesh_format(const std::string& name) {
  std::string n = name;
  for (char& c : n) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (n == "obj") return MeshFormat::Obj;
  if (n == "off") return MeshFormat::Off;
  if (n == "ply") return MeshFormat::Ply;
  if (n == "stl") return MeshFormat::Stl;
  if (n == "glb" || n == "gltf") return MeshFormat::Glb;
  throw_invalid_input("unknown mesh format '" + printable_excerpt(name) +
                      "' (use obj, off, ply, stl or glb)");
}

std::string mesh_format_extension(MeshFormat format) {
  switch (format) {
    case MeshFormat::Obj:
      return ".obj";
    case MeshFormat::Off:
      return ".off";
    case MeshFormat::Ply:
      return ".ply";
    case MeshFormat::Stl:
      return ".stl";
    case MeshFormat::Glb:
      return ".glb";
    case MeshFormat::Auto:
      break;
  }
  return "";
}

std::string mesh_format_name(MeshFormat format) {
  return format == MeshFormat::Auto ? "auto" : mesh_format_extension(format).substr(1);
}

MeshFormat output_mesh_format(const fs::path& path, MeshFormat requested) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (requested == MeshFormat::Auto) {
    // Not format_from_extension: its message lists what can be read, and .glb can be written.
    for (MeshFormat f :
         {MeshFormat::Obj, MeshFormat::Off, MeshFormat::Ply, MeshFormat::Stl, MeshFormat::Glb})
      if (ext == mesh_format_extension(f)) return f;
    throw_invalid_input(path.string() + ": unknown mesh format '" + printable_excerpt(ext) +
                        "' for writing (use .obj, .off, .ply, .stl or .glb)");
  }
  for (MeshFormat f :
       {MeshFormat::Obj, MeshFormat::Off, MeshFormat::Ply, MeshFormat::Stl, MeshFormat::Glb})
    if (f != requested && ext == mesh_format_extension(f)) {
      fs::path fixed = path;
      fixed.replace_extension(mesh_format_extension(requested));
      throw_invalid_input(path.string() + ": the name ends in " + path.extension().string() +
                          " but the format asked for is " + mesh_format_name(requested) +
                          "; name the file " + fixed.filename().string() + " or ask for " +
                          mesh_format_name(f));
    }
  return requested;
}

void write_mesh(const Mesh& mesh, const fs::path& path, const WriteOptions& options) {
  const std::string name = path.string();
  const MeshFormat format = output_mesh_format(path, options.format);
  check_mesh(mesh, name, options);
  if (format != MeshFormat::Ply && !options.vertex_properties.empty()) {
    throw_invalid_input(name + ": extra vertex properties can only be written to PLY");
  }
  if (format != MeshFormat::Glb && !options.gltf_texture_png.empty())
    throw_invalid_input(name + ": a texture can only be embedded in glTF (.glb)");
  std::string bytes;
  switch (format) {
    case MeshFormat::Obj:
      bytes = format_obj(mesh, options);
      break;
    case MeshFormat::Off:
      bytes = format_off(mesh, options);
      break;
    case MeshFormat::Ply:
      bytes = format_ply(mesh, options);
      break;
    case MeshFormat::Stl:
      bytes = format_stl(mesh);
      break;
    case MeshFormat::Glb:
      bytes = detail::format_glb(mesh, options);
      break;
    case MeshFormat::Auto:
      break;
  }
  write_string_atomically(path, bytes);
}

}  // namespace globe
