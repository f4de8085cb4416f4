// .pm reader/writer; the byte layout is specified in docs/pm.md (keep the two in sync).
#include "globe/pm/pm_file.h"

#include <algorithm>
#include <bit>
#include <cstring>
#include <fstream>
#include <sstream>

#include "globe/core/atomic_file.h"
#include "globe/core/error.h"

namespace globe {
namespace {

constexpr char kMagic[8] = {'G', 'L', 'O', 'B', 'E', 'P', 'M', '\0'};
constexpr std::uint32_t kFlagNormals = 1, kFlagColors = 2, kFlagTexcoords = 4, kFlagHoles = 8;
constexpr std::uint32_t kKnownFlags = 15;
constexpr std::uint64_t kMaxVertices = std::uint64_t{1} << 29;
constexpr std::size_t kHeaderBytes = 24;

std::uint64_t fnv1a(std::string_view bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

class Writer {
 public:
  template <typename T>
  void put(T value) {
    char buf[sizeof(T)];
    std::memcpy(buf, &value, sizeof(T));
    if constexpr (std::endian::native == std::endian::big) std::reverse(buf, buf + sizeof(T));
    out_.append(buf, sizeof(T));
  }
  void put_bytes(const char* p, std::size_t n) { out_.append(p, n); }
  std::string& str() { return out_; }

 private:
  std::string out_;
};

class Reader {
 public:
  Reader(std::string_view bytes, const std::string& name) : bytes_(bytes), name_(name) {}
  template <typename T>
  T get() {
    if (pos_ + sizeof(T) > bytes_.size()) fail("truncated file");
    char buf[sizeof(T)];
    std::memcpy(buf, bytes_.data() + pos_, sizeof(T));
    if constexpr (std::endian::native == std::endian::big) std::reverse(buf, buf + sizeof(T));
    pos_ += sizeof(T);
    T value;
    std::memcpy(&value, buf, sizeof(T));
    return value;
  }
  [[noreturn]] void fail(const std::string& why) const {
    throw_io_error(name_ + ": " + why + " (not a valid .pm file)");
  }
  std::size_t pos() const { return pos_; }

 private:
  std::string_view bytes_;
  const std::string& name_;
  std::size_t pos_ = 0;
};

}  // namespace

std::string encode_progressive_mesh(const ProgressiveMesh& pm) {
  const Index nb = pm.n_base_vertices(), ns = pm.n_vsplits();
  const Index nv = pm.n_vertices(), nf = pm.n_faces();
  std::uint32_t flags = 0;
  if (pm.base.has_normals()) flags |= kFlagNormals;
  if (pm.base.has_colors()) flags |= kFlagColors;
  if (pm.base.has_texcoords()) flags |= kFlagTexcoords;
  if (!pm.hole_faces.empty()) flags |= kFlagHoles;
  Writer w;
  w.put_bytes(kMagic, sizeof(kMagic));
  w.put<std::uint32_t>(kPmFormatVersion);
  w.put<std::uint32_t>(flags);
  w.put<std::uint32_t>(static_cast<std::uint32_t>(nb));
  w.put<std::uint32_t>(static_cast<std::uint32_t>(ns));
  for (const Vec3& p : pm.base.positions)
    for (int c = 0; c < 3; ++c) w.put<double>(p[c]);
  for (const Face& t : pm.base.faces)
    for (Index v : t) w.put<std::int32_t>(v);
  for (const Vsplit& s : pm.vsplits) {
    w.put<std::int32_t>(s.vs);
    w.put<std::int32_t>(s.vl);
    w.put<std::int32_t>(s.vr);
    for (int c = 0; c < 3; ++c) w.put<double>(s.position[c]);
  }
  auto put_attr = [&](const auto& base, const auto& split, int dims, auto tag) {
    using T = decltype(tag);
    for (Index v = 0; v < nv; ++v) {
      const auto& a = v < nb ? base[v] : split[v - nb];
      for (int c = 0; c < dims; ++c) w.put<T>(static_cast<T>(a[c]));
    }
  };
  if (flags & kFlagNormals) put_attr(pm.base.normals, pm.vsplit_normals, 3, double{});
  if (flags & kFlagColors) put_attr(pm.base.colors, pm.vsplit_colors, 3, float{});
  if (flags & kFlagTexcoords) put_attr(pm.base.texcoords, pm.vsplit_texcoords, 2, double{});
  for (Index v = 0; v < nv; ++v) w.put<std::int32_t>(pm.vertex_to_input[v]);
  for (Index f = 0; f < nf; ++f) w.put<std::int32_t>(pm.face_to_input[f]);
  for (Index f = 0; f < nf; ++f) w.put<std::uint8_t>(pm.face_rotation[f]);
  if (flags & kFlagHoles)
    for (Index f = 0; f < nf; ++f) w.put<std::uint8_t>(pm.hole_faces[f]);
  w.put<std::uint64_t>(fnv1a(w.str()));
  return std::move(w.str());
}

ProgressiveMesh decode_progressive_mesh(std::string_view bytes, const std::string& name) {
  Reader r(bytes, name);
  if (bytes.size() < kHeaderBytes || std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0)
    r.fail("missing the GLOBEPM signature");
  for (std::size_t i = 0; i < sizeof(kMagic); ++i) r.get<char>();
  const std::uint32_t version = r.get<std::uint32_t>();
  if (version != kPmFormatVersion)
    r.fail("format version " + std::to_string(version) + " is not supported (this globe reads " +
           std::to_string(kPmFormatVersion) + ")");
  const std::uint32_t flags = r.get<std::uint32_t>();
  if (flags & ~kKnownFlags) r.fail("unknown flags " + std::to_string(flags));
  const std::uint64_t nb = r.get<std::uint32_t>();
  const std::uint64_t ns = r.get<std::uint32_t>();
  if (nb < 4) r.fail("base has " + std::to_string(nb) + " vertices (at least 4 needed)");
  if (nb + ns > kMaxVertices) r.fail("vertex count " + std::to_string(nb + ns) + " is too large");
  const std::uint64_t nv = nb + ns, nf = 2 * nv - 4, nbf = 2 * nb - 4;
  std::uint64_t expected = kHeaderBytes + nb * 24 + nbf * 12 + ns * 36 + nv * 4 + nf * 5 + 8;
  if (flags & kFlagNormals) expected += nv * 24;
  if (flags & kFlagColors) expected += nv * 12;
  if (flags & kFlagTexcoords) expected += nv * 16;
  if (flags & kFlagHoles) expected += nf;
  if (bytes.size() != expected)
    r.fail((bytes.size() < expected ? "truncated: " : "trailing data: ") +
           std::to_string(bytes.size()) + " bytes where the header implies " +
           std::to_string(expected));
  std::uint64_t stored_sum;
  std::memcpy(&stored_sum, bytes.data() + bytes.size() - 8, 8);
  if constexpr (std::endian::native == std::endian::big) stored_sum = __builtin_bswap64(stored_sum);
  if (stored_sum != fnv1a(bytes.substr(0, bytes.size() - 8))) r.fail("checksum mismatch");

  ProgressiveMesh pm;
  pm.base.name = name;
  pm.base.positions.resize(nb);
  for (Vec3& p : pm.base.positions)
    for (int c = 0; c < 3; ++c) p[c] = r.get<double>();
  pm.base.faces.resize(nbf);
  for (Face& t : pm.base.faces)
    for (Index& v : t) v = r.get<std::int32_t>();
  pm.vsplits.resize(ns);
  for (Vsplit& s : pm.vsplits) {
    s.vs = r.get<std::int32_t>();
    s.vl = r.get<std::int32_t>();
    s.vr = r.get<std::int32_t>();
    for (int c = 0; c < 3; ++c) s.position[c] = r.get<double>();
  }
  auto get_attr = [&](auto& base, auto& split, int dims, auto tag) {
    using T = decltype(tag);
    base.resize(nb);
    split.resize(ns);
    for (std::uint64_t v = 0; v < nv; ++v) {
      auto& a = v < nb ? base[v] : split[v - nb];
      for (int c = 0; c < dims; ++c) a[c] = r.get<T>();
    }
  };
  if (flags & kFlagNormals) get_attr(pm.base.normals, pm.vsplit_normals, 3, double{});
  if (flags & kFlagColors) get_attr(pm.base.colors, pm.vsplit_colors, 3, float{});
  if (flags & kFlagTexcoords) get_attr(pm.base.texcoords, pm.vsplit_texcoords, 2, double{});
  pm.vertex_to_input.resize(nv);
  for (Index& x : pm.vertex_to_input) x = r.get<std::int32_t>();
  pm.face_to_input.resize(nf);
  for (Index& x : pm.face_to_input) x = r.get<std::int32_t>();
  pm.face_rotation.resize(nf);
  for (std::uint8_t& x : pm.face_rotation) x = r.get<std::uint8_t>();
  if (flags & kFlagHoles) {
    pm.hole_faces.resize(nf);
    for (std::uint8_t& x : pm.hole_faces) x = r.get<std::uint8_t>();
    pm.base.hole_faces.assign(pm.hole_faces.begin(), pm.hole_faces.begin() + nbf);
  }
  try {
    validate_progressive_mesh(pm);
  } catch (const Error& e) {
    r.fail(e.what());
  }
  return pm;
}

void write_progressive_mesh(const ProgressiveMesh& pm, const std::filesystem::path& path) {
  write_string_atomically(path, encode_progressive_mesh(pm));
}

ProgressiveMesh read_progressive_mesh(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw_io_error(path.string() + ": cannot open for reading");
  std::stringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw_io_error(path.string() + ": read error");
  const std::string bytes = ss.str();
  return decode_progressive_mesh(bytes, path.filename().string());
}

}  // namespace globe
