// The stored D → S maps (data/domain_maps/*.gdm) compiled into globe_domain: the definition is
// generated at build time by cmake/EmbedDomainMaps.cmake, so an installed library needs no data
// directory and cannot read maps from a tree that has moved.
#pragma once

#include <string_view>

namespace globe::detail {

/// The .gdm bytes of domain `name` ("tetra", "octa", "cube", "flat-octa"); empty if the file was
/// missing at build time or the name is unknown.
std::string_view embedded_domain_map(std::string_view name);

}  // namespace globe::detail
