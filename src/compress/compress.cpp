// The .gimz coders (compress.h): wavelet → embedded bit-plane coding with local frames.
#include "globe/compress/compress.h"

#include <zlib.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <tuple>

#include "compress/detail/range_coder.h"
#include "globe/compress/wavelet.h"
#include "globe/core/error.h"
#include "globe/core/timer.h"
#include "globe/gim/geometry_image.h"
#include "globe/remesh/remesh.h"

namespace globe {

namespace {

constexpr std::uint8_t kVersion = 1;
constexpr int kClasses = 5;
constexpr int kSigContexts = kClasses * 3 * 8;

WaveletKind kind_of(GimzCoder coder) {
  return coder == GimzCoder::Image ? WaveletKind::Cdf97 : WaveletKind::Butterfly;
}

// What the coder needs per (coder, n, levels), shared by encoder and decoder: the transform, the
// representative of every set of grid duplicates in scan order (coarsest lattice first, then
// details from the coarsest level to the finest, row-major inside a level), and their parents.
struct Scan {
  WaveletPlan plan;
  DomainGrid grid;
  std::vector<Index> rep_grid;  // scan position → grid index of the representative
  std::vector<std::uint8_t> rep_level;
  std::vector<std::uint8_t> rep_class;  // context class: 0 coarsest lattice … 4 finest details
  std::vector<Index> rep_parent;        // scan position of the parent detail (-1: none)
  std::vector<std::uint8_t> rep_left;   // 1 when scan position − 1 is the same level
  std::vector<Index> grid_rep;          // grid index → scan position of its representative

  Scan(WaveletKind kind, DomainType domain, int n, int levels)
      : plan(kind, domain, n, levels), grid(make_domain_grid(domain, n)) {
    const int W = 2 * n + 1;
    std::vector<Index> first(grid.n_unique(), -1);
    for (Index g = 0; g < grid.n_samples(); ++g)
      if (first[grid.unique_id[g]] < 0) first[grid.unique_id[g]] = g;
    std::vector<std::tuple<int, int, int, Index>> order;  // (-level, j, i, grid)
    for (Index g : first) order.emplace_back(-plan.level_of(g % W, g / W), g / W, g % W, g);
    std::sort(order.begin(), order.end());
    std::vector<Index> unique_rep(grid.n_unique(), -1);
    for (const auto& [neg_level, j, i, g] : order) {
      unique_rep[grid.unique_id[g]] = static_cast<Index>(rep_grid.size());
      rep_grid.push_back(g);
      const int level = -neg_level;
      rep_level.push_back(static_cast<std::uint8_t>(level));
      rep_class.push_back(static_cast<std::uint8_t>(level == levels + 1 ? 0
                                                    : level >= 4        ? 1
                                                                        : 5 - level));
      rep_left.push_back(rep_level.size() >= 2 && rep_level[rep_level.size() - 2] == level);
    }
    grid_rep.resize(grid.n_samples());
    for (Index g = 0; g < grid.n_samples(); ++g) grid_rep[g] = unique_rep[grid.unique_id[g]];
    // Parent: the same subband one level coarser, at half the position (Mallat's quad tree).
    rep_parent.assign(rep_grid.size(), -1);
    for (size_t r = 0; r < rep_grid.size(); ++r) {
      const int level = rep_level[r];
      if (level >= levels) continue;
      const int s = 1 << (level - 1), i = rep_grid[r] % W, j = rep_grid[r] / W;
      auto up = [](int a) { return a % 2 ? 2 * ((a - 1) / 4) + 1 : 2 * (a / 4); };
      const int pi = up(i / s) * 2 * s, pj = up(j / s) * 2 * s;
      rep_parent[r] = grid_rep[pj * W + pi];
    }
  }
  Index n_reps() const { return static_cast<Index>(rep_grid.size()); }
};

std::shared_ptr<const Scan> scan_for(WaveletKind kind, DomainType domain, int n, int levels) {
  static std::mutex mutex;
  static std::map<std::tuple<int, int, int, int>, std::shared_ptr<const Scan>> cache;
  const auto key = std::make_tuple(static_cast<int>(kind), static_cast<int>(domain), n, levels);
  {
    std::lock_guard lock(mutex);
    if (auto it = cache.find(key); it != cache.end()) return it->second;
  }
  auto scan = std::make_shared<const Scan>(kind, domain, n, levels);
  std::lock_guard lock(mutex);
  if (cache.size() > 16) cache.clear();
  return cache.emplace(key, scan).first->second;
}

// ---- bit-plane coding of integer magnitudes (3 per representative)

constexpr Index kGroup = 8;   // representatives per group flag
constexpr Index kBlock = 64;  // representatives per block flag

struct PlaneState {
  std::vector<std::uint64_t> mag;  // encoder: the magnitudes; decoder: the bits decoded so far
  std::vector<std::uint8_t> sig;   // significant yet
  std::vector<std::uint8_t> neg;   // sign
  std::vector<Index> group_sig, block_sig;  // significant components per group / block
  std::array<std::uint16_t, kSigContexts> sig_ctx;
  std::array<std::uint16_t, 6> ref_ctx;
  std::array<std::uint16_t, 2 * kClasses> group_ctx, block_ctx;
  int cut_plane = 0;  // decoding stopped at this plane…
  Index cut_rep = 0;  // …before this representative (n_reps if the plane was completed)
  bool complete = true;

  explicit PlaneState(size_t reps)
      : mag(3 * reps, 0),
        sig(3 * reps, 0),
        neg(3 * reps, 0),
        group_sig(reps / kGroup + 1, 0),
        block_sig(reps / kBlock + 1, 0) {
    sig_ctx.fill(detail::kProbHalf);
    ref_ctx.fill(detail::kProbHalf);
    group_ctx.fill(detail::kProbHalf);
    block_ctx.fill(detail::kProbHalf);
  }
  // Lowest plane known for representative r.
  int known_plane(Index r) const {
    return complete ? cut_plane : (r < cut_rep ? cut_plane : cut_plane + 1);
  }
};

inline int sig_context(const Scan& scan, const PlaneState& st, Index r, int c) {
  const Index parent = scan.rep_parent[r];
  const int psig = parent >= 0 ? st.sig[3 * parent + c] : 0;
  const int left = scan.rep_left[r] ? st.sig[3 * (r - 1) + c] : 0;
  const int prev = c == 0 ? 0 : (st.sig[3 * r] | (c == 2 ? st.sig[3 * r + 1] : 0));
  return (((scan.rep_class[r] * 3 + c) * 2 + psig) * 2 + left) * 2 + prev;
}

// Whether any of representatives [begin, end) has bit p set in a component (encoder side).
inline int any_bit(const PlaneState& st, Index begin, Index end, int p) {
  for (size_t q = 3 * static_cast<size_t>(begin); q < 3 * static_cast<size_t>(end); ++q)
    if ((st.mag[q] >> p) & 1) return 1;
  return 0;
}

// Parent significance of a run: whether the parent of its first representative has a
// significant component (zerotree-like: a quiet parent predicts quiet children).
inline int parent_active(const Scan& scan, const PlaneState& st, Index r) {
  const Index parent = scan.rep_parent[r];
  if (parent < 0) return 0;
  return st.sig[3 * parent] | st.sig[3 * parent + 1] | st.sig[3 * parent + 2];
}

// Codes planes top..bottom. Within a plane, a block (64 representatives) or group (8) with no
// significant component yet first codes one flag "something becomes significant here", so the
// many quiet fine-level coefficients of the high planes cost almost nothing. Encoder: stops
// before a representative once the flushed stream would exceed `budget` bytes; returns false
// then. Decoder: stops at the first overrun.
template <class Coder, bool kEncode>
bool code_planes(const Scan& scan, PlaneState& st, Coder& coder, int top, int bottom,
                 std::size_t budget) {
  const Index R = scan.n_reps();
  auto stop = [&](int p, Index r) {
    bool out;
    if constexpr (kEncode)
      out = coder.size_if_flushed() + 6 > budget;
    else
      out = coder.overrun();
    if (out) st.cut_plane = p, st.cut_rep = r, st.complete = false;
    return out;
  };
  auto flag = [&](std::uint16_t& prob, Index begin, Index end, int p) {
    if constexpr (kEncode) {
      const int bit = any_bit(st, begin, end, p);
      coder.encode(prob, bit);
      return bit;
    } else {
      return coder.decode(prob);
    }
  };
  for (int p = top; p >= bottom; --p) {
    for (Index B = 0; B < R; B += kBlock) {
      const Index B1 = std::min(R, B + kBlock);
      if (stop(p, B)) return false;
      if (st.block_sig[B / kBlock] == 0 &&
          !flag(st.block_ctx[scan.rep_class[B] * 2 + parent_active(scan, st, B)], B, B1, p))
        continue;
      for (Index G = B; G < B1; G += kGroup) {
        const Index G1 = std::min(R, G + kGroup);
        if (st.group_sig[G / kGroup] == 0 &&
            !flag(st.group_ctx[scan.rep_class[G] * 2 + parent_active(scan, st, G)], G, G1, p))
          continue;
        for (Index r = G; r < G1; ++r) {
          if (stop(p, r)) return false;
          for (int c = 0; c < 3; ++c) {
            const size_t q = 3 * static_cast<size_t>(r) + c;
            if (!st.sig[q]) {
              std::uint16_t& prob = st.sig_ctx[sig_context(scan, st, r, c)];
              int bit;
              if constexpr (kEncode) {
                bit = static_cast<int>((st.mag[q] >> p) & 1);
                coder.encode(prob, bit);
                if (bit) coder.encode_direct(st.neg[q]);
              } else {
                bit = coder.decode(prob);
                if (bit) {
                  st.neg[q] = static_cast<std::uint8_t>(coder.decode_direct());
                  st.mag[q] |= std::uint64_t{1} << p;
                }
              }
              if (bit) {
                st.sig[q] = 1;
                ++st.group_sig[r / kGroup];
                ++st.block_sig[r / kBlock];
              }
            } else {
              const int first = (st.mag[q] >> (p + 1)) == 1;
              std::uint16_t& prob = st.ref_ctx[c * 2 + first];
              if constexpr (kEncode) {
                coder.encode(prob, static_cast<int>((st.mag[q] >> p) & 1));
              } else {
                if (coder.decode(prob)) st.mag[q] |= std::uint64_t{1} << p;
              }
            }
          }
        }
      }
    }
  }
  st.cut_plane = bottom, st.cut_rep = R, st.complete = true;
  return true;
}

// Reconstruction from the known bits: the middle of the remaining interval.
Vec3 reconstruct(const PlaneState& st, Index r, int known_plane) {
  Vec3 v;
  for (int c = 0; c < 3; ++c) {
    const size_t q = 3 * static_cast<size_t>(r) + c;
    if (!st.sig[q]) {
      v[c] = 0.0;
      continue;
    }
    const std::uint64_t hi = known_plane >= 64 ? 0 : (st.mag[q] >> known_plane) << known_plane;
    const double m = static_cast<double>(hi) + std::ldexp(0.5, known_plane);
    v[c] = st.neg[q] ? -m : m;
  }
  return v;
}

// ---- local frames from the low-pass surface of each level

struct Frames {
  std::vector<Mat3> rows;  // per representative: rows t1, t2, n (identity on the coarsest lattice)
};

Mat3 frame_from_normal(const Vec3& sum) {
  const double len = sum.norm();
  if (!(len > 1e-300) || !std::isfinite(len)) return Mat3::Identity();
  const Vec3 nrm = sum / len;
  int axis = 0;
  for (int a = 1; a < 3; ++a)
    if (std::abs(nrm[a]) < std::abs(nrm[axis])) axis = a;
  Vec3 e = Vec3::Zero();
  e[axis] = 1.0;
  const Vec3 t1 = (e - e.dot(nrm) * nrm).normalized();
  const Vec3 t2 = nrm.cross(t1);
  Mat3 F;
  F.row(0) = t1;
  F.row(1) = t2;
  F.row(2) = nrm;
  return F;
}

// Inverse-transforms the stage-A coefficients `coeff` (one per grid sample, in coefficient
// units) and, before each level, derives the frames of that level's details from the low-pass.
Frames compute_frames(const Scan& scan, std::vector<Vec3> grid) {
  const int n = scan.plan.n(), N = 2 * n, W = N + 1;
  const DomainType domain = scan.plan.domain();
  Frames frames;
  frames.rows.assign(scan.n_reps(), Mat3::Identity());
  // Representatives of each level, for the callback.
  std::vector<std::vector<Index>> by_level(scan.plan.levels() + 2);
  for (Index r = 0; r < scan.n_reps(); ++r) by_level[scan.rep_level[r]].push_back(r);
  auto at = [&](int i, int j) -> Index {
    if (i >= 0 && j >= 0 && i <= N && j <= N) return j * W + i;
    return extended_index(domain, n, 0, i, j);
  };
  std::vector<Vec3> normal(grid.size(), Vec3::Zero());
  std::vector<std::uint8_t> have(grid.size(), 0);
  scan.plan.inverse(grid, 0, [&](int k, std::span<const Vec3> g) {
    const int S = 1 << k;
    auto coarse_normal = [&](int X, int Y) -> const Vec3& {
      const Index id = Y * W + X;
      if (!have[id]) {
        have[id] = 1;
        normal[id] = (g[at(X + S, Y)] - g[at(X - S, Y)]).cross(g[at(X, Y + S)] - g[at(X, Y - S)]);
      }
      return normal[id];
    };
    for (Index r : by_level[k]) {
      const int x = scan.rep_grid[r] % W, y = scan.rep_grid[r] / W;
      const int X0 = x / S * S, Y0 = y / S * S;
      const int X1 = x % S ? X0 + S : X0, Y1 = y % S ? Y0 + S : Y0;
      Vec3 sum = coarse_normal(X0, Y0);
      if (X1 != X0) sum += coarse_normal(X1, Y0);
      if (Y1 != Y0) sum += coarse_normal(X0, Y1);
      if (X1 != X0 && Y1 != Y0) sum += coarse_normal(X1, Y1);
      frames.rows[r] = frame_from_normal(sum);
    }
    std::fill(have.begin(), have.end(), 0);
  });
  return frames;
}

// ---- header

void put_u16(std::uint8_t* p, std::uint32_t v) {
  p[0] = v & 0xff, p[1] = (v >> 8) & 0xff;
}
void put_u32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = (v >> (8 * i)) & 0xff;
}
std::uint32_t get_u16(const std::uint8_t* p) {
  return p[0] | (p[1] << 8);
}
std::uint32_t get_u32(const std::uint8_t* p) {
  return p[0] | (p[1] << 8) | (p[2] << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
void put_f32(std::uint8_t* p, float f) {
  put_u32(p, std::bit_cast<std::uint32_t>(f));
}
float get_f32(const std::uint8_t* p) {
  return std::bit_cast<float>(get_u32(p));
}

std::uint32_t crc_of(const std::uint8_t* p, size_t n) {
  return static_cast<std::uint32_t>(crc32(0L, p, static_cast<uInt>(n)));
}

void write_header(const GimzHeader& h, std::uint8_t* p) {
  std::memset(p, 0, kGimzHeaderBytes);
  std::memcpy(p, "GIMZ", 4);
  p[4] = h.version;
  p[5] = static_cast<std::uint8_t>(h.coder);
  p[6] = static_cast<std::uint8_t>(h.domain);
  p[7] = h.channels;
  put_u16(p + 8, static_cast<std::uint32_t>(h.n));
  p[10] = static_cast<std::uint8_t>(h.levels);
  p[11] = static_cast<std::uint8_t>(h.quantization_bits);
  p[12] = static_cast<std::uint8_t>(static_cast<std::int8_t>(h.top_plane_a));
  p[13] = static_cast<std::uint8_t>(h.frame_plane);
  p[14] = static_cast<std::uint8_t>(static_cast<std::int8_t>(h.top_plane_b));
  p[15] = static_cast<std::uint8_t>(h.normal_weight_x4);
  for (int a = 0; a < 3; ++a) put_f32(p + 16 + 4 * a, h.bbox_min[a]);
  for (int a = 0; a < 3; ++a) put_f32(p + 28 + 4 * a, h.bbox_max[a]);
  put_u32(p + 40, h.mask_bytes);
  put_u32(p + 44, crc_of(p, 44));
}

// ---- mask: run lengths of alternating valid / invalid samples (starting with valid), varints

void put_varint(std::vector<std::uint8_t>& out, std::uint64_t v) {
  while (v >= 0x80) {
    out.push_back(static_cast<std::uint8_t>(v | 0x80));
    v >>= 7;
  }
  out.push_back(static_cast<std::uint8_t>(v));
}

std::vector<std::uint8_t> encode_mask(std::span<const std::uint8_t> valid) {
  std::vector<std::uint8_t> out;
  std::uint8_t state = 1;
  std::uint64_t run = 0;
  for (std::uint8_t v : valid) {
    if ((v != 0) == (state != 0)) {
      ++run;
    } else {
      put_varint(out, run);
      state ^= 1;
      run = 1;
    }
  }
  put_varint(out, run);
  return out;
}

std::vector<std::uint8_t> decode_mask(std::span<const std::uint8_t> in, size_t samples) {
  std::vector<std::uint8_t> valid;
  valid.reserve(samples);
  std::uint8_t state = 1;
  size_t pos = 0;
  while (pos < in.size()) {
    std::uint64_t run = 0;
    int shift = 0;
    for (;;) {
      if (pos >= in.size() || shift > 56)
        throw_invalid_input(".gimz: the validity mask is damaged (a run length is cut off)");
      const std::uint8_t b = in[pos++];
      run |= static_cast<std::uint64_t>(b & 0x7f) << shift;
      shift += 7;
      if (!(b & 0x80)) break;
    }
    if (run > samples - valid.size())
      throw_invalid_input(".gimz: the validity mask is damaged (runs exceed " +
                          std::to_string(samples) + " samples)");
    valid.insert(valid.end(), run, state);
    state ^= 1;
  }
  if (valid.size() != samples)
    throw_invalid_input(".gimz: the validity mask is damaged (" + std::to_string(valid.size()) +
                        " of " + std::to_string(samples) + " samples)");
  return valid;
}

// Coefficient units: u = weight(level) × coefficient × 2^bits.
double unit_scale(const Scan& scan, Index r, int bits) {
  return scan.plan.basis_weight(scan.rep_level[r]) * std::ldexp(1.0, bits);
}

// Stage-A values of every grid sample (duplicates copied), in coefficient units ÷ unit_scale.
std::vector<Vec3> stage_a_grid(const Scan& scan, const PlaneState& st, int bits) {
  std::vector<Vec3> rep_value(scan.n_reps());
  for (Index r = 0; r < scan.n_reps(); ++r)
    rep_value[r] = reconstruct(st, r, st.known_plane(r)) / unit_scale(scan, r, bits);
  std::vector<Vec3> grid(scan.grid_rep.size());
  for (size_t g = 0; g < grid.size(); ++g) grid[g] = rep_value[scan.grid_rep[g]];
  return grid;
}

}  // namespace

GimzCoder parse_gimz_coder(std::string_view name) {
  if (name == "image") return GimzCoder::Image;
  if (name == "spherical") return GimzCoder::Spherical;
  throw_invalid_input("unknown coder '" + std::string(name) +
                      "'; use image (CDF 9/7 on flat-octa) or spherical (butterfly on octa)");
}

std::string gimz_coder_name(GimzCoder coder) {
  return coder == GimzCoder::Image ? "image" : "spherical";
}

DomainType gimz_coder_domain(GimzCoder coder) {
  return coder == GimzCoder::Image ? DomainType::FlatOctahedron : DomainType::Octahedron;
}

void check_compress_options(const CompressOptions& options, int n) {
  max_wavelet_levels(kind_of(options.coder), n);
}

CompressResult compress_geometry_image(const GeometryImageView& image,
                                       const CompressOptions& options) {
  Stopwatch clock;
  const GimzCoder coder = options.coder;
  if (image.domain != gimz_coder_domain(coder))
    throw_invalid_input("compress: the " + gimz_coder_name(coder) + " coder needs a " +
                        domain_name(gimz_coder_domain(coder)) + " geometry image, got " +
                        domain_name(image.domain) + " (remesh with --domain " +
                        domain_name(gimz_coder_domain(coder)) + ")");
  if (image.n < 1 || image.n > 4096)
    throw_invalid_input("compress: n = " + std::to_string(image.n) + " must be in 1..4096");
  const int W = 2 * image.n + 1;
  const size_t samples = static_cast<size_t>(W) * W;
  if (image.positions.size() != samples)
    throw_invalid_input("compress: " + std::to_string(image.positions.size()) +
                        " positions for a " + std::to_string(W) + " x " + std::to_string(W) +
                        " image (n = " + std::to_string(image.n) + ")");
  if (!image.valid.empty() && image.valid.size() != samples)
    throw_invalid_input("compress: mask has " + std::to_string(image.valid.size()) +
                        " entries, expected " + std::to_string(samples));
  if (options.quantization_bits < 8 || options.quantization_bits > 24)
    throw_invalid_input("compress: quantization_bits = " +
                        std::to_string(options.quantization_bits) + " must be in 8..24");
  if (options.frame_planes < 0 || options.frame_planes > 40)
    throw_invalid_input("compress: frame_planes must be in 0..40");
  if (!(options.normal_weight >= 1.0 && options.normal_weight <= 63.0))
    throw_invalid_input("compress: normal_weight must be in [1, 63]");
  const WaveletKind kind = kind_of(coder);
  const int max_levels = max_wavelet_levels(kind, image.n);
  const int levels = options.levels < 0 ? max_levels : options.levels;
  const std::shared_ptr<const Scan> scan_ptr = scan_for(kind, image.domain, image.n, levels);
  const Scan& scan = *scan_ptr;

  GimzHeader h;
  h.version = kVersion;
  h.coder = coder;
  h.domain = image.domain;
  h.n = image.n;
  h.levels = levels;
  h.quantization_bits = options.quantization_bits;
  h.normal_weight_x4 = static_cast<int>(std::lround(options.normal_weight * 4));
  Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
  for (const Vec3& p : image.positions) {
    if (!p.allFinite()) throw_invalid_input("compress: a position is not finite (NaN or inf)");
    lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  }
  h.bbox_min = lo.cast<float>();
  h.bbox_max = hi.cast<float>();
  const bool has_mask = !image.valid.empty() && std::any_of(image.valid.begin(), image.valid.end(),
                                                            [](std::uint8_t v) { return v == 0; });
  std::vector<std::uint8_t> mask;
  if (has_mask) {
    h.channels = 3;
    mask = encode_mask(image.valid);
    h.mask_bytes = static_cast<std::uint32_t>(mask.size());
  }
  const size_t head = kGimzHeaderBytes + mask.size();
  if (options.max_bytes != 0 && options.max_bytes < static_cast<std::int64_t>(head))
    throw_invalid_input("compress: " + std::to_string(options.max_bytes) +
                        " bytes cannot hold the .gimz header and mask (" + std::to_string(head) +
                        " bytes); ask for at least " + std::to_string(head + 16));
  const size_t budget = options.max_bytes == 0 ? SIZE_MAX : options.max_bytes - head;

  // Normalize: centre of the (float) box at the origin, diagonal 1.
  const Vec3 bmin = h.bbox_min.cast<double>(), bmax = h.bbox_max.cast<double>();
  const Vec3 centre = 0.5 * (bmin + bmax);
  const double diag = (bmax - bmin).norm() > 0 ? (bmax - bmin).norm() : 1.0;
  std::vector<Vec3> grid(samples);
  for (size_t g = 0; g < samples; ++g)
    grid[g] = (image.positions[scan.rep_grid[scan.grid_rep[g]]] - centre) / diag;
  scan.plan.forward(grid);

  const Index R = scan.n_reps();
  const int bits = options.quantization_bits;
  std::vector<Vec3> u(R);
  PlaneState a(R);
  std::uint64_t top_mag = 0;
  for (Index r = 0; r < R; ++r) {
    u[r] = grid[scan.rep_grid[r]] * unit_scale(scan, r, bits);
    for (int c = 0; c < 3; ++c) {
      const double x = std::abs(u[r][c]);
      const std::uint64_t m =
          x >= 0x1p62 ? (std::uint64_t{1} << 62) : static_cast<std::uint64_t>(x);
      a.mag[3 * r + c] = m;
      a.neg[3 * r + c] = u[r][c] < 0;
      top_mag = std::max(top_mag, m);
    }
  }
  h.top_plane_a = top_mag == 0 ? -1 : 63 - std::countl_zero(top_mag);
  h.frame_plane =
      options.frame_planes > 0 ? std::max(0, h.top_plane_a - options.frame_planes + 1) : 0;
  detail::RangeEncoder enc;
  CompressResult result;
  bool whole = true;
  if (h.top_plane_a >= 0)
    whole =
        code_planes<detail::RangeEncoder, true>(scan, a, enc, h.top_plane_a, h.frame_plane, budget);
  result.lowest_plane = a.cut_plane;
  // Stage B: the residual of stage A in the local frames, normal component weighted.
  PlaneState b(R);
  h.top_plane_b = -1;
  if (h.frame_plane > 0) {
    const Frames frames = compute_frames(scan, stage_a_grid(scan, a, bits));
    const double nw = h.normal_weight_x4 / 4.0;
    std::uint64_t top_b = 0;
    for (Index r = 0; r < R; ++r) {
      Vec3 z = frames.rows[r] * (u[r] - reconstruct(a, r, h.frame_plane));
      if (scan.rep_level[r] <= levels) z[2] *= nw;
      for (int c = 0; c < 3; ++c) {
        const std::uint64_t m = static_cast<std::uint64_t>(std::abs(z[c]));
        b.mag[3 * r + c] = m;
        b.neg[3 * r + c] = z[c] < 0;
        top_b = std::max(top_b, m);
      }
    }
    h.top_plane_b = top_b == 0 ? -1 : 63 - std::countl_zero(top_b);
    if (whole && h.top_plane_b >= 0) {
      whole = code_planes<detail::RangeEncoder, true>(scan, b, enc, h.top_plane_b, 0, budget);
      result.lowest_plane = b.cut_plane;
    }
  }
  std::vector<std::uint8_t> stream = enc.finish();
  if (stream.size() > budget) stream.resize(budget);  // the last flushed bytes only
  result.bytes.resize(kGimzHeaderBytes);
  write_header(h, result.bytes.data());
  result.bytes.insert(result.bytes.end(), mask.begin(), mask.end());
  result.bytes.insert(result.bytes.end(), stream.begin(), stream.end());
  result.header = h;
  result.header_bytes = static_cast<std::int64_t>(head);
  result.stream_bytes = static_cast<std::int64_t>(stream.size());
  result.truncated = !whole;
  result.seconds = clock.seconds();
  return result;
}

GimzHeader read_gimz_header(std::span<const std::uint8_t> f) {
  if (f.size() < 4 || std::memcmp(f.data(), "GIMZ", 4) != 0)
    throw_invalid_input(
        "not a .gimz file (it does not start with 'GIMZ'); compress a geometry "
        "image with globe compress");
  if (f.size() < kGimzHeaderBytes)
    throw_invalid_input(".gimz: the header is cut off (" + std::to_string(f.size()) + " of " +
                        std::to_string(kGimzHeaderBytes) + " bytes)");
  const std::uint8_t* p = f.data();
  if (p[4] != kVersion)
    throw_invalid_input(".gimz: version " + std::to_string(p[4]) +
                        " is not supported (this "
                        "globe reads version 1); decode it with the globe that wrote it");
  if (get_u32(p + 44) != crc_of(p, 44))
    throw_invalid_input(".gimz: the header is damaged (its CRC-32 does not match)");
  GimzHeader h;
  h.version = p[4];
  if (p[5] > 1) throw_invalid_input(".gimz: unknown coder " + std::to_string(p[5]));
  h.coder = static_cast<GimzCoder>(p[5]);
  if (p[6] != static_cast<std::uint8_t>(gimz_coder_domain(h.coder)))
    throw_invalid_input(".gimz: domain " + std::to_string(p[6]) + " does not match the " +
                        gimz_coder_name(h.coder) + " coder");
  h.domain = static_cast<DomainType>(p[6]);
  h.channels = p[7];
  if (h.channels != 1 && h.channels != 3)
    throw_invalid_input(".gimz: unknown channel set " + std::to_string(h.channels));
  h.n = static_cast<int>(get_u16(p + 8));
  if (h.n < 1 || h.n > 4096)
    throw_invalid_input(".gimz: n = " + std::to_string(h.n) + " out of range");
  h.levels = p[10];
  int max_levels = 0;
  try {
    max_levels = max_wavelet_levels(kind_of(h.coder), h.n);
  } catch (const Error&) {
    throw_invalid_input(".gimz: n = " + std::to_string(h.n) + " is invalid for the " +
                        gimz_coder_name(h.coder) + " coder");
  }
  if (h.levels > max_levels)
    throw_invalid_input(".gimz: " + std::to_string(h.levels) + " levels, n = " +
                        std::to_string(h.n) + " allows " + std::to_string(max_levels));
  h.quantization_bits = p[11];
  if (h.quantization_bits < 8 || h.quantization_bits > 24)
    throw_invalid_input(".gimz: quantization bits " + std::to_string(h.quantization_bits) +
                        " out of range");
  h.top_plane_a = static_cast<std::int8_t>(p[12]);
  h.frame_plane = p[13];
  h.top_plane_b = static_cast<std::int8_t>(p[14]);
  h.normal_weight_x4 = p[15];
  if (h.top_plane_a < -1 || h.top_plane_a > 62 || h.top_plane_b < -1 || h.top_plane_b > 62 ||
      h.frame_plane > std::max(0, h.top_plane_a) || h.normal_weight_x4 < 4)
    throw_invalid_input(".gimz: plane fields out of range");
  for (int a = 0; a < 3; ++a) {
    h.bbox_min[a] = get_f32(p + 16 + 4 * a);
    h.bbox_max[a] = get_f32(p + 28 + 4 * a);
  }
  if (!h.bbox_min.allFinite() || !h.bbox_max.allFinite() ||
      (h.bbox_max - h.bbox_min).minCoeff() < 0)
    throw_invalid_input(".gimz: the bounding box is not finite or empty");
  h.mask_bytes = get_u32(p + 40);
  const std::uint64_t samples = static_cast<std::uint64_t>(2 * h.n + 1) * (2 * h.n + 1);
  if ((h.channels & 2) == 0 && h.mask_bytes != 0)
    throw_invalid_input(".gimz: mask bytes without a mask channel");
  if (h.mask_bytes > samples * 10)
    throw_invalid_input(".gimz: mask of " + std::to_string(h.mask_bytes) + " bytes is too large");
  return h;
}

DecompressResult decompress_geometry_image(std::span<const std::uint8_t> file,
                                           const DecompressOptions& options) {
  Stopwatch clock;
  if (options.max_bytes < 0) throw_invalid_input("decompress: max_bytes must be ≥ 0");
  if (options.max_bytes != 0 && options.max_bytes < static_cast<std::int64_t>(kGimzHeaderBytes))
    throw_invalid_input("decompress: --bytes " + std::to_string(options.max_bytes) +
                        " is smaller than the .gimz header (" + std::to_string(kGimzHeaderBytes) +
                        " bytes)");
  if (options.max_bytes != 0 && static_cast<size_t>(options.max_bytes) < file.size())
    file = file.first(static_cast<size_t>(options.max_bytes));
  DecompressResult result;
  const GimzHeader h = read_gimz_header(file);
  result.header = h;
  const size_t head = kGimzHeaderBytes + h.mask_bytes;
  if (file.size() < head)
    throw_invalid_input(".gimz: " + std::to_string(file.size()) +
                        " bytes cannot hold the header and mask (" + std::to_string(head) +
                        " bytes); the file is cut off or --bytes is too small");
  if (options.level < 0 || options.level > h.levels)
    throw_invalid_input("decompress: level " + std::to_string(options.level) + " out of range; " +
                        "this file has levels 0.." + std::to_string(h.levels));
  const int W = 2 * h.n + 1;
  const size_t samples = static_cast<size_t>(W) * W;
  std::vector<std::uint8_t> full_valid(samples, 1);
  if (h.channels & 2)
    full_valid = decode_mask(file.subspan(kGimzHeaderBytes, h.mask_bytes), samples);

  const std::shared_ptr<const Scan> scan_ptr = scan_for(kind_of(h.coder), h.domain, h.n, h.levels);
  const Scan& scan = *scan_ptr;
  const Index R = scan.n_reps();
  const int bits = h.quantization_bits;
  detail::RangeDecoder dec(file.subspan(head));
  PlaneState a(R), b(R);
  bool whole = true;
  if (h.top_plane_a >= 0)
    whole = code_planes<detail::RangeDecoder, false>(scan, a, dec, h.top_plane_a, h.frame_plane, 0);
  std::vector<Vec3> grid = stage_a_grid(scan, a, bits);
  if (whole && h.top_plane_b >= 0) {
    const Frames frames = compute_frames(scan, grid);
    whole = code_planes<detail::RangeDecoder, false>(scan, b, dec, h.top_plane_b, 0, 0);
    const double nw = h.normal_weight_x4 / 4.0;
    std::vector<Vec3> rep_value(R);
    for (Index r = 0; r < R; ++r) {
      Vec3 z = reconstruct(b, r, b.known_plane(r));
      if (scan.rep_level[r] <= h.levels) z[2] /= nw;
      rep_value[r] = (reconstruct(a, r, h.frame_plane) + frames.rows[r].transpose() * z) /
                     unit_scale(scan, r, bits);
    }
    for (size_t g = 0; g < samples; ++g) grid[g] = rep_value[scan.grid_rep[g]];
  }
  result.truncated = !whole;
  result.bytes_used = static_cast<std::int64_t>(head + dec.consumed());
  scan.plan.inverse(grid, options.level);

  const Vec3 bmin = h.bbox_min.cast<double>(), bmax = h.bbox_max.cast<double>();
  const Vec3 centre = 0.5 * (bmin + bmax);
  const double diag = (bmax - bmin).norm() > 0 ? (bmax - bmin).norm() : 1.0;
  const int L = options.level, step = 1 << L, nl = h.n >> L;
  const double gain = scan.plan.lowpass_gain(L);
  result.grid = L == 0 ? scan.grid : make_domain_grid(h.domain, nl);
  const int WL = 2 * nl + 1;
  result.positions.resize(static_cast<size_t>(WL) * WL);
  result.valid.resize(result.positions.size());
  for (int j = 0; j < WL; ++j)
    for (int i = 0; i < WL; ++i) {
      const size_t src = static_cast<size_t>(j * step) * W + i * step;
      result.positions[j * WL + i] = centre + diag * grid[src] / gain;
      result.valid[j * WL + i] = full_valid[src];
    }
  if (options.remesh) result.remesh = gimz_remesh(result.grid, result.positions, result.valid);
  result.seconds = clock.seconds();
  return result;
}

Mesh gimz_remesh(const DomainGrid& grid, std::span<const Vec3> positions,
                 std::span<const std::uint8_t> valid) {
  if (positions.size() != static_cast<size_t>(grid.n_samples()))
    throw_invalid_input("gimz_remesh: " + std::to_string(positions.size()) +
                        " positions for a grid of " + std::to_string(grid.n_samples()));
  SurfaceSamples s;
  s.positions.assign(positions.begin(), positions.end());
  s.valid.assign(valid.begin(), valid.end());
  if (s.valid.empty()) s.valid.assign(s.positions.size(), 1);
  s.invalid_samples = static_cast<Index>(std::count(s.valid.begin(), s.valid.end(), 0));
  if (grid.type != DomainType::FlatOctahedron) return build_remesh(grid, s).mesh;
  // Flat octahedron: the shorter diagonal, except in the two cells at each side midpoint (an
  // equator vertex of only two cells): were both split away from it, the two cells, glued along
  // two edges, would fold onto each other. The default split passes through the midpoint.
  const std::vector<GridCell> cells = grid_cells(grid);
  std::vector<std::uint8_t> diag(cells.size());
  const int n = grid.n;
  for (size_t k = 0; k < cells.size(); ++k) {
    const GridCell& c = cells[k];
    const Quad& q = c.corners;
    const bool at_midpoint = ((c.j == 0 || c.j == 2 * n - 1) && (c.i == n - 1 || c.i == n)) ||
                             ((c.i == 0 || c.i == 2 * n - 1) && (c.j == n - 1 || c.j == n));
    bool d02 = c.default_diagonal_02;
    if (c.inside_face && !at_midpoint)
      d02 = (positions[q[0]] - positions[q[2]]).squaredNorm() <=
            (positions[q[1]] - positions[q[3]]).squaredNorm();
    diag[k] = d02;
  }
  return build_remesh(grid, s, {.cell_diagonal_02 = diag}).mesh;
}

namespace {
// A prefix of a few bytes leaves every sample at the box centre: nothing to measure.
bool has_area(const Mesh& m) {
  for (Index f = 0; f < m.n_faces(); ++f)
    if (face_area(m, f) > 0) return true;
  return false;
}
}  // namespace

CompressJobResult compress_job(const GeometryImageView& image, const CompressJobOptions& options,
                               const Mesh* reference, const Progress& progress) {
  Stopwatch total;
  CompressJobResult job;
  if (options.target_psnr_db > 0 && reference == nullptr)
    throw_invalid_input(
        "compress: a PSNR target needs the original mesh to measure against "
        "(compress the mesh itself, or pass --reference MESH)");
  std::optional<TriangleBvh> tree;
  if (reference) tree.emplace(compare_tree(*reference));
  if (options.target_psnr_db > 0) {
    // Bisect the prefix length of the whole stream on a log scale, then encode for that budget.
    report_progress(progress, "compress: rate search", 0.0);
    CompressOptions full = options.compress;
    full.max_bytes = 0;
    const CompressResult whole = compress_geometry_image(image, full);
    const CompareOptions probe{.samples = std::max<std::int64_t>(1, options.compare.samples / 5),
                               .seed = options.compare.seed};
    auto psnr_at = [&](std::int64_t bytes) {
      ++job.search_probes;
      const DecompressResult d = decompress_geometry_image(whole.bytes, {.max_bytes = bytes});
      try {
        return compare_meshes(*reference, *tree, d.remesh, probe).psnr_db;
      } catch (const Error&) {
        return 0.0;  // a prefix too short to leave the centre: the remesh has no area
      }
    };
    std::int64_t lo = whole.header_bytes + 8, hi = static_cast<std::int64_t>(whole.bytes.size());
    std::int64_t chosen = hi;
    if (psnr_at(hi) >= options.target_psnr_db) {
      if (psnr_at(lo) >= options.target_psnr_db) {
        chosen = lo;
      } else {
        for (int it = 0; it < 14 && hi - lo > std::max<std::int64_t>(8, lo / 100); ++it) {
          const std::int64_t mid = static_cast<std::int64_t>(std::sqrt(double(lo) * double(hi)));
          (psnr_at(mid) >= options.target_psnr_db ? hi : lo) = mid;
          report_progress(progress, "compress: rate search", (it + 1) / 14.0);
        }
        chosen = hi;
      }
    }
    CompressOptions fit = options.compress;
    fit.max_bytes = chosen == static_cast<std::int64_t>(whole.bytes.size()) ? 0 : chosen;
    job.compressed = fit.max_bytes == 0 ? whole : compress_geometry_image(image, fit);
  } else {
    job.compressed = compress_geometry_image(image, options.compress);
  }
  job.seconds_encode = job.compressed.seconds;
  report_progress(progress, "compress: decode", 0.0);
  job.decoded = decompress_geometry_image(job.compressed.bytes);
  job.seconds_decode = job.decoded.seconds;
  if (reference && has_area(job.decoded.remesh)) {
    job.accuracy = compare_meshes(*reference, *tree, job.decoded.remesh, options.compare, progress);
    job.measured = true;
  }
  job.seconds = total.seconds();
  return job;
}

DecompressJobResult decompress_job(std::span<const std::uint8_t> file,
                                   const DecompressOptions& options, const Mesh* reference,
                                   const CompareOptions& compare, const Progress& progress) {
  Stopwatch total;
  DecompressJobResult job;
  DecompressOptions o = options;
  o.remesh = true;
  job.decoded = decompress_geometry_image(file, o);
  if (reference && has_area(job.decoded.remesh)) {
    job.accuracy = compare_meshes(*reference, job.decoded.remesh, compare, progress);
    job.measured = true;
  }
  job.seconds = total.seconds();
  return job;
}

}  // namespace globe
