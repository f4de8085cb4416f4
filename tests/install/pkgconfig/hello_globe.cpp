// Built by tests/install with nothing but `c++ -std=c++20 ... $(pkg-config --cflags --libs globe)`
// against an installed, moved prefix. It checks that the optimized D -> S maps compiled into the
// library are there and are the optimized ones: on every domain their stretch efficiency beats
// the gnomonic map's (paper Table 2), which no placeholder or missing data would.
#include <cstdio>
#include <exception>

#include "globe/domain/domain_map.h"

int main() {
  try {
    for (globe::DomainType t : {globe::DomainType::Tetrahedron, globe::DomainType::Octahedron,
                                globe::DomainType::Cube, globe::DomainType::FlatOctahedron}) {
      const double optimized = globe::domain_map_efficiency(globe::DomainMap(t), 32);
      const double gnomonic = globe::domain_map_efficiency(
          globe::DomainMap(t, {.kind = globe::DomainMapKind::Gnomonic}), 32);
      std::printf("%s: optimized %.4f, gnomonic %.4f\n", globe::domain_name(t).c_str(), optimized,
                  gnomonic);
      if (!(optimized > gnomonic)) {
        std::fprintf(stderr, "%s: the embedded map is no better than gnomonic\n",
                     globe::domain_name(t).c_str());
        return 1;
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
