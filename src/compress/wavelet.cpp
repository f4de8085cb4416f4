// CDF 9/7 and lifted-butterfly wavelets on the octahedral geometry-image lattice (wavelet.h).
#include "globe/compress/wavelet.h"

#include <bit>
#include <cmath>
#include <string>
#include <unordered_map>

#include "globe/core/error.h"
#include "globe/gim/domain_grid.h"
#include "globe/gim/geometry_image.h"

namespace globe {

namespace {

// CDF 9/7 lifting coefficients (Daubechies & Sweldens 1998). With low ×K and high ÷K the
// low-pass has DC gain √2 and the steps are near-orthonormal, so one quantization step fits all
// subbands.
constexpr double kAlpha = -1.586134342059924;
constexpr double kBeta = -0.052980118572961;
constexpr double kGamma = 0.882911075530934;
constexpr double kDelta = 0.443506852043971;
constexpr double kK = 1.149604398860241;

bool is_power_of_two(int n) {
  return n >= 1 && (n & (n - 1)) == 0;
}

// One butterfly level: predict every new sample from 8 coarse ones, then update every coarse
// sample by 1/8 of its incident details (which preserves the surface's mean to first order).
struct ButterflyLevel {
  std::vector<Index> odd;                  // targets (every grid position, duplicates included)
  std::vector<std::array<Index, 8>> taps;  // per target: a, b, c, d, 4 wings (grid indices)
  std::vector<Index> even;                 // coarse grid positions (duplicates included)
  std::vector<Index> even_first;           // CSR into even_details, per entry of `even`
  std::vector<Index> even_details;         // representative grid index of incident details
};

}  // namespace

struct WaveletPlan::Impl {
  WaveletKind kind = WaveletKind::Cdf97;
  DomainType domain = DomainType::FlatOctahedron;
  int n = 0;
  int levels = 0;
  std::vector<ButterflyLevel> butterfly;  // index k - 1

  int side() const { return 2 * n + 1; }
  Index at(int i, int j) const {
    const int N = 2 * n;
    if (i >= 0 && j >= 0 && i <= N && j <= N) return j * (N + 1) + i;
    return extended_index(domain, n, 0, i, j);
  }

  // One symmetric lifting step along x (axis 0) or y (axis 1) on the lattice of step s: every
  // sample of lattice parity `parity` along the axis gets c × (sum of its two axis neighbours).
  void lift(std::span<Vec3> g, int s, int axis, int parity, double c) const {
    const int M = 2 * n / s;
    for (int b = 0; b <= M; ++b)
      for (int a = parity; a <= M; a += 2) {
        const int x = axis == 0 ? a * s : b * s, y = axis == 0 ? b * s : a * s;
        const int dx = axis == 0 ? s : 0, dy = axis == 0 ? 0 : s;
        g[at(x, y)] += c * (g[at(x - dx, y - dy)] + g[at(x + dx, y + dy)]);
      }
  }
  void scale(std::span<Vec3> g, int s, int axis) const {
    const int M = 2 * n / s;
    for (int b = 0; b <= M; ++b)
      for (int a = 0; a <= M; ++a) {
        const int x = axis == 0 ? a * s : b * s, y = axis == 0 ? b * s : a * s;
        g[at(x, y)] *= (a % 2 == 0) ? kK : 1.0 / kK;
      }
  }
  void unscale(std::span<Vec3> g, int s, int axis) const {
    const int M = 2 * n / s;
    for (int b = 0; b <= M; ++b)
      for (int a = 0; a <= M; ++a) {
        const int x = axis == 0 ? a * s : b * s, y = axis == 0 ? b * s : a * s;
        g[at(x, y)] *= (a % 2 == 0) ? 1.0 / kK : kK;
      }
  }
  void cdf_forward_axis(std::span<Vec3> g, int s, int axis) const {
    lift(g, s, axis, 1, kAlpha);
    lift(g, s, axis, 0, kBeta);
    lift(g, s, axis, 1, kGamma);
    lift(g, s, axis, 0, kDelta);
    scale(g, s, axis);
  }
  void cdf_inverse_axis(std::span<Vec3> g, int s, int axis) const {
    unscale(g, s, axis);
    lift(g, s, axis, 0, -kDelta);
    lift(g, s, axis, 1, -kGamma);
    lift(g, s, axis, 0, -kBeta);
    lift(g, s, axis, 1, -kAlpha);
  }

  Vec3 predict(std::span<const Vec3> g, const std::array<Index, 8>& t) const {
    return 0.5 * (g[t[0]] + g[t[1]]) + 0.125 * (g[t[2]] + g[t[3]]) -
           0.0625 * ((g[t[4]] + g[t[5]]) + (g[t[6]] + g[t[7]]));
  }
  Vec3 update(std::span<const Vec3> g, const ButterflyLevel& L, size_t e) const {
    Vec3 sum = Vec3::Zero();
    for (Index q = L.even_first[e]; q < L.even_first[e + 1]; ++q) sum += g[L.even_details[q]];
    return 0.125 * sum;
  }

  void build_butterfly();
};

void WaveletPlan::Impl::build_butterfly() {
  butterfly.resize(levels);
  const int W = side();
  for (int k = 1; k <= levels; ++k) {
    const int s = 1 << (k - 1), S = 2 * s;
    const int nc = n / S;
    const DomainGrid cg = make_domain_grid(DomainType::Octahedron, nc);
    auto full = [&](Index c) {
      const int ci = c % cg.width, cj = c / cg.width;
      return (S * cj) * W + S * ci;
    };
    std::vector<Index> rep(cg.n_unique(), -1);  // unique coarse id → full grid index
    for (Index c = 0; c < cg.n_samples(); ++c)
      if (rep[cg.unique_id[c]] < 0) rep[cg.unique_id[c]] = full(c);
    auto key = [](Index a, Index b) {
      if (a > b) std::swap(a, b);
      return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
    };
    struct EdgeInfo {
      Index opp[2] = {-1, -1};
      Index mid = -1;  // representative full index of the midpoint
    };
    std::unordered_map<std::uint64_t, EdgeInfo> edges;
    edges.reserve(cg.triangles.size() * 2);
    for (const Face& f : cg.triangles)
      for (int e = 0; e < 3; ++e) {
        const Index p = f[e], q = f[(e + 1) % 3], r = f[(e + 2) % 3];
        EdgeInfo& info = edges[key(cg.unique_id[p], cg.unique_id[q])];
        (info.opp[0] < 0 ? info.opp[0] : info.opp[1]) = cg.unique_id[r];
        if (info.mid < 0) {
          const int pi = p % cg.width, pj = p / cg.width, qi = q % cg.width, qj = q / cg.width;
          info.mid = (s * (pj + qj)) * W + s * (pi + qi);
        }
      }
    auto other_opp = [&](Index a, Index b, Index not_this) {
      const EdgeInfo& info = edges.at(key(a, b));
      return info.opp[0] == not_this ? info.opp[1] : info.opp[0];
    };
    ButterflyLevel& L = butterfly[k - 1];
    std::vector<std::uint8_t> seen(static_cast<size_t>(W) * W, 0);
    std::vector<std::vector<Index>> incident(cg.n_unique());
    for (const auto& [ek, info] : edges) {
      const Index a = static_cast<Index>(ek >> 32), b = static_cast<Index>(ek & 0xffffffffu);
      incident[a].push_back(info.mid);
      incident[b].push_back(info.mid);
    }
    for (auto& list : incident) std::sort(list.begin(), list.end());
    for (const Face& f : cg.triangles)
      for (int e = 0; e < 3; ++e) {
        const Index p = f[e], q = f[(e + 1) % 3];
        const int pi = p % cg.width, pj = p / cg.width, qi = q % cg.width, qj = q / cg.width;
        const Index target = (s * (pj + qj)) * W + s * (pi + qi);
        if (seen[target]) continue;
        seen[target] = 1;
        // The stencil is a function of the welded edge alone, so both grid copies of a boundary
        // edge's midpoint get bit-identical predictions.
        Index a = cg.unique_id[p], b = cg.unique_id[q];
        if (a > b) std::swap(a, b);
        const EdgeInfo& info = edges.at(key(a, b));
        const Index c = std::min(info.opp[0], info.opp[1]), d = std::max(info.opp[0], info.opp[1]);
        const Index w0 = other_opp(a, c, b), w1 = other_opp(b, c, a);
        const Index w2 = other_opp(a, d, b), w3 = other_opp(b, d, a);
        L.odd.push_back(target);
        L.taps.push_back({rep[a], rep[b], rep[c], rep[d], rep[w0], rep[w1], rep[w2], rep[w3]});
      }
    L.even_first.push_back(0);
    for (Index c = 0; c < cg.n_samples(); ++c) {
      L.even.push_back(full(c));
      for (Index m : incident[cg.unique_id[c]]) L.even_details.push_back(m);
      L.even_first.push_back(static_cast<Index>(L.even_details.size()));
    }
  }
}

int max_wavelet_levels(WaveletKind kind, int n) {
  if (n < 1) throw_invalid_input("wavelet: n = " + std::to_string(n) + " must be at least 1");
  if (kind == WaveletKind::Butterfly) {
    if (!is_power_of_two(n))
      throw_invalid_input("spherical wavelet: n = " + std::to_string(n) +
                          " is not a power of two; the octahedron's 1-to-4 subdivision hierarchy "
                          "needs n = 2^k (use -n 128 or 64, or the image coder)");
    return std::countr_zero(static_cast<unsigned>(n));
  }
  int levels = 0;
  for (int N = 2 * n; N % 2 == 0 && N / 2 >= 2; N /= 2) ++levels;
  return levels;
}

WaveletPlan::WaveletPlan(WaveletKind kind, DomainType domain, int n, int levels)
    : impl_(std::make_unique<Impl>()) {
  if (domain != DomainType::Octahedron && domain != DomainType::FlatOctahedron)
    throw_invalid_input("wavelet: the " + domain_name(domain) +
                        " image is not supported; the coders work on octa and flat-octa images");
  const int max_levels = max_wavelet_levels(kind, n);
  if (levels < 0 || levels > max_levels)
    throw_invalid_input("wavelet: " + std::to_string(levels) + " levels requested, n = " +
                        std::to_string(n) + " allows 0.." + std::to_string(max_levels));
  impl_->kind = kind;
  impl_->domain = domain;
  impl_->n = n;
  impl_->levels = levels;
  if (kind == WaveletKind::Butterfly) impl_->build_butterfly();
}

WaveletPlan::~WaveletPlan() = default;
WaveletPlan::WaveletPlan(WaveletPlan&&) noexcept = default;
WaveletPlan& WaveletPlan::operator=(WaveletPlan&&) noexcept = default;
WaveletKind WaveletPlan::kind() const {
  return impl_->kind;
}
DomainType WaveletPlan::domain() const {
  return impl_->domain;
}
int WaveletPlan::n() const {
  return impl_->n;
}
int WaveletPlan::levels() const {
  return impl_->levels;
}

int WaveletPlan::level_of(int i, int j) const {
  const unsigned bits = static_cast<unsigned>(i) | static_cast<unsigned>(j);
  if (bits == 0) return impl_->levels + 1;
  const int tz = std::countr_zero(bits);
  return tz >= impl_->levels ? impl_->levels + 1 : tz + 1;
}

double WaveletPlan::basis_weight(int level) const {
  if (impl_->kind == WaveletKind::Cdf97) return 1.0;
  // Interpolating basis functions of level k cover ~4^(k-1) samples: L² norm ∝ 2^(k-1).
  return std::ldexp(1.0, level - 1);
}

double WaveletPlan::lowpass_gain(int level) const {
  return impl_->kind == WaveletKind::Cdf97 ? std::ldexp(1.0, level) : 1.0;
}

void WaveletPlan::forward(std::span<Vec3> g) const {
  const Impl& m = *impl_;
  if (static_cast<int>(g.size()) != m.side() * m.side())
    throw_invalid_input("wavelet: grid has " + std::to_string(g.size()) + " samples, expected " +
                        std::to_string(m.side() * m.side()));
  for (int k = 1; k <= m.levels; ++k) {
    const int s = 1 << (k - 1);
    if (m.kind == WaveletKind::Cdf97) {
      m.cdf_forward_axis(g, s, 0);
      m.cdf_forward_axis(g, s, 1);
    } else {
      const ButterflyLevel& L = m.butterfly[k - 1];
      for (size_t t = 0; t < L.odd.size(); ++t) g[L.odd[t]] -= m.predict(g, L.taps[t]);
      // Updates read only details, so in-place order does not matter.
      for (size_t e = 0; e < L.even.size(); ++e) g[L.even[e]] += m.update(g, L, e);
    }
  }
}

void WaveletPlan::inverse(
    std::span<Vec3> g, int stop_level,
    const std::function<void(int level, std::span<const Vec3> grid)>& before_level) const {
  const Impl& m = *impl_;
  if (static_cast<int>(g.size()) != m.side() * m.side())
    throw_invalid_input("wavelet: grid has " + std::to_string(g.size()) + " samples, expected " +
                        std::to_string(m.side() * m.side()));
  for (int k = m.levels; k > stop_level; --k) {
    if (before_level) before_level(k, g);
    const int s = 1 << (k - 1);
    if (m.kind == WaveletKind::Cdf97) {
      m.cdf_inverse_axis(g, s, 1);
      m.cdf_inverse_axis(g, s, 0);
    } else {
      const ButterflyLevel& L = m.butterfly[k - 1];
      for (size_t e = 0; e < L.even.size(); ++e) g[L.even[e]] -= m.update(g, L, e);
      for (size_t t = 0; t < L.odd.size(); ++t) g[L.odd[t]] += m.predict(g, L.taps[t]);
    }
  }
}

}  // namespace globe
