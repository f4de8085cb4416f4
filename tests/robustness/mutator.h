// Fixed-seed file mutator shared by the in-process mutation test (tests/mesh) and the CLI
// robustness test (tests/robustness): base files of every format made from a small shape, and
// mutations (byte flips, truncation, line deletion, huge/negative indices, NaN/Inf, empty files,
// header counts, garbage, duplicated lines), plus the in-process check every mutant must pass.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "globe/core/error.h"
#include "globe/mesh/io.h"
#include "globe/mesh/shapes.h"
#include "globe/mesh/validate.h"

namespace globe::test {

namespace fs = std::filesystem;

/// Deterministic generator (xorshift64*), independent of the standard library's distributions.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : s_(seed * 0x9E3779B97F4A7C15ull + 1) {}
  std::uint64_t next() {
    s_ ^= s_ >> 12;
    s_ ^= s_ << 25;
    s_ ^= s_ >> 27;
    return s_ * 0x2545F4914F6CDD1Dull;
  }
  std::size_t below(std::size_t n) { return n == 0 ? 0 : static_cast<std::size_t>(next() % n); }

 private:
  std::uint64_t s_;
};

struct Format {
  std::string name;  // also the file stem
  std::string ext;
  bool binary;
  std::string bytes;  // the unmutated file
};

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline std::string ascii_stl(const Mesh& m) {
  std::ostringstream o;
  o.precision(9);
  o << "solid shape\n";
  for (const Face& f : m.faces) {
    o << " facet normal 0 0 0\n  outer loop\n";
    for (Index v : f)
      o << "   vertex " << m.positions[v].x() << ' ' << m.positions[v].y() << ' '
        << m.positions[v].z() << '\n';
    o << "  endloop\n endfacet\n";
  }
  o << "endsolid shape\n";
  return o.str();
}

inline std::vector<Format> base_files(const fs::path& dir) {
  const Mesh m = shapes::icosphere(1);
  std::vector<Format> formats;
  auto add = [&](const std::string& name, const std::string& ext, bool binary,
                 const WriteOptions& o) {
    fs::path p = dir / (name + ext);
    write_mesh(m, p, o);
    formats.push_back({name, ext, binary, slurp(p)});
  };
  add("obj", ".obj", false, {});
  add("off", ".off", false, {});
  add("ply-ascii", ".ply", false, {});
  add("ply-binary", ".ply", true, {.binary = true});
  formats.push_back({"stl-ascii", ".stl", false, ascii_stl(m)});
  add("stl-binary", ".stl", true, {});
  return formats;
}

inline std::vector<std::string> split_lines(const std::string& s) {
  std::vector<std::string> lines;
  std::size_t b = 0;
  while (b < s.size()) {
    std::size_t e = s.find('\n', b);
    if (e == std::string::npos) e = s.size();
    lines.push_back(s.substr(b, e - b));
    b = e + 1;
  }
  return lines;
}

inline std::string join_lines(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

/// Replaces the k-th whitespace-separated token of a random line that starts with `prefix` (or
/// any line) with `value`.
inline std::string replace_token(const std::string& text, Rng& rng, const std::string& value,
                                 bool face_line) {
  auto lines = split_lines(text);
  if (lines.empty()) return value;
  std::vector<std::size_t> candidates;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string& l = lines[i];
    if (l.empty()) continue;
    const bool is_face = l.rfind("f ", 0) == 0 || l.rfind("3 ", 0) == 0;
    const bool is_vertex = l.rfind("v ", 0) == 0 || l.find("vertex ") != std::string::npos ||
                           (l.find('.') != std::string::npos && !is_face);
    if (face_line ? is_face : is_vertex) candidates.push_back(i);
  }
  if (candidates.empty()) return text;
  std::string& line = lines[candidates[rng.below(candidates.size())]];
  std::vector<std::string> tokens;
  std::istringstream in(line);
  for (std::string t; in >> t;) tokens.push_back(t);
  if (tokens.size() < 2) return text;
  std::size_t k = 1 + rng.below(tokens.size() - 1);
  if (line.find("vertex") != std::string::npos && tokens[0] == "vertex") k = 1 + rng.below(3);
  tokens[k] = value;
  line.clear();
  for (std::size_t i = 0; i < tokens.size(); ++i) line += (i ? " " : "") + tokens[i];
  return join_lines(lines);
}

inline std::string mutate(const Format& f, std::size_t i, Rng& rng) {
  std::string s = f.bytes;
  static const char* huge[] = {"2147483647",           "2147483648", "4294967296",
                               "99999999999999999999", "1000",       "43"};
  static const char* negative[] = {"-1", "-43", "-2147483648", "-99999999999999999999"};
  static const char* bad_numbers[] = {"nan", "inf",   "-inf",  "1e999",
                                      "NaN", "0x1p3", "1.0.0", "--1"};
  const std::size_t header_end = f.ext == ".ply"               ? s.find("end_header\n") + 11
                                 : f.ext == ".stl" && f.binary ? 84
                                                               : 0;
  switch (i % 10) {
    case 0: {  // byte flips
      const std::size_t n = 1 + rng.below(8);
      for (std::size_t k = 0; k < n && !s.empty(); ++k)
        s[rng.below(s.size())] = static_cast<char>(rng.next());
      break;
    }
    case 1:  // truncation
      s.resize(rng.below(s.size()));
      break;
    case 2: {  // line deletion (text) / chunk deletion (binary)
      if (f.binary) {
        std::size_t at = rng.below(s.size()), len = 1 + rng.below(64);
        s.erase(at, len);
      } else {
        auto lines = split_lines(s);
        const std::size_t n = 1 + rng.below(3);
        for (std::size_t k = 0; k < n && !lines.empty(); ++k)
          lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(rng.below(lines.size())));
        s = join_lines(lines);
      }
      break;
    }
    case 3:
    case 4: {  // huge / negative indices
      const char* v = i % 10 == 3 ? huge[rng.below(6)] : negative[rng.below(4)];
      if (!f.binary) {
        s = replace_token(s, rng, v, true);
      } else if (f.ext == ".ply") {
        // faces follow 42 vertices of 3 doubles: 13 bytes each (uchar count + 3 int32)
        const std::size_t faces_at = header_end + 42 * 24;
        const std::size_t face = rng.below(80), corner = rng.below(3);
        std::int32_t value = i % 10 == 3 ? static_cast<std::int32_t>(0x7fffffff - rng.below(3))
                                         : -static_cast<std::int32_t>(1 + rng.below(100));
        if (rng.below(4) == 0) {  // list count instead
          s[faces_at + 13 * face] = static_cast<char>(rng.below(2) ? 0xff : 0x00);
        } else {
          std::memcpy(&s[faces_at + 13 * face + 1 + 4 * corner], &value, 4);
        }
      } else {  // binary STL: the triangle count
        std::uint32_t n = i % 10 == 3 ? 0xffffffffu - static_cast<std::uint32_t>(rng.below(5))
                                      : static_cast<std::uint32_t>(rng.below(200));
        std::memcpy(&s[80], &n, 4);
      }
      break;
    }
    case 5: {  // NaN / Inf / malformed numbers
      if (!f.binary) {
        s = replace_token(s, rng, bad_numbers[rng.below(8)], false);
      } else if (f.ext == ".ply") {
        double bad = rng.below(2) ? std::numeric_limits<double>::quiet_NaN()
                                  : -std::numeric_limits<double>::infinity();
        std::memcpy(&s[header_end + 8 * rng.below(42 * 3)], &bad, 8);
      } else {
        float bad = rng.below(2) ? std::numeric_limits<float>::quiet_NaN()
                                 : std::numeric_limits<float>::infinity();
        std::memcpy(&s[84 + 50 * rng.below(80) + 12 + 4 * rng.below(9)], &bad, 4);
      }
      break;
    }
    case 6: {  // empty-ish
      static const char* empties[] = {"",      " ",     "\n\n\n",  "\0",
                                      "ply\n", "OFF\n", "solid\n", "v 1 2 3\n"};
      s = std::string(empties[rng.below(8)]);
      if (rng.below(3) == 0) s = f.bytes.substr(0, header_end);
      break;
    }
    case 7: {  // header counts
      if (f.ext == ".ply") {
        std::size_t at = s.find(rng.below(2) ? "element vertex " : "element face ");
        at = s.find(' ', at + 8) + 1;
        std::size_t end = s.find('\n', at);
        static const char* counts[] = {"0",  "1",  "41",           "43", "79",
                                       "81", "-5", "999999999999", "abc"};
        s.replace(at, end - at, counts[rng.below(9)]);
      } else if (f.ext == ".off") {
        std::size_t at = s.find('\n') + 1;
        std::size_t end = s.find('\n', at);
        static const char* counts[] = {"42 81 0", "43 80 0", "41 80 0",         "0 0 0",
                                       "-1 80",   "42",      "99999999999 1 0", "42 80 0 7"};
        s.replace(at, end - at, counts[rng.below(8)]);
      } else if (f.binary) {
        std::uint32_t n = static_cast<std::uint32_t>(rng.next());
        std::memcpy(&s[80], &n, 4);
      } else {
        s = replace_token(s, rng, std::string(1, static_cast<char>('a' + rng.below(26))), true);
      }
      break;
    }
    case 8: {  // garbage insertion
      std::string junk;
      const std::size_t n = 1 + rng.below(40);
      for (std::size_t k = 0; k < n; ++k) junk.push_back(static_cast<char>(rng.next()));
      s.insert(rng.below(s.size() + 1), junk);
      break;
    }
    case 9: {  // duplicated / swapped lines or bytes
      if (f.binary) {
        std::size_t a = rng.below(s.size()), b = rng.below(s.size());
        std::swap(s[a], s[b]);
        s.insert(rng.below(s.size()), s.substr(rng.below(s.size()), 1 + rng.below(50)));
      } else {
        auto lines = split_lines(s);
        if (lines.size() > 2) {
          std::swap(lines[rng.below(lines.size())], lines[rng.below(lines.size())]);
          lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(rng.below(lines.size())),
                       lines[rng.below(lines.size())]);
        }
        s = join_lines(lines);
      }
      break;
    }
  }
  return s;
}

/// In-process: the reader and the validator throw only globe::Error.
inline void check_library(const std::string& bytes, MeshFormat format, const std::string& name) {
  try {
    Mesh m = parse_mesh(bytes, format, name);
    try {
      prepare_pipeline_input(
          m, {.largest_component = true, .repair_degenerate = true, .allow_boundaries = true});
      prepare_pipeline_input(m);
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::InvalidInput) << name << ": " << e.what();
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << name;
    }
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << name << ": " << e.what();
    EXPECT_EQ(std::string(e.what()).rfind(name, 0), 0u) << "message names the file: " << e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << name << ": non-globe exception " << e.what();
  }
}

constexpr std::size_t kMutationsPerFormat = 210;

}  // namespace globe::test
