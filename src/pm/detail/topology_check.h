// Input check of the progressive-mesh stage: the simplifier needs a closed, connected,
// consistently oriented 2-manifold of genus 0 (V - E + F = 2). The pipeline entry
// (mesh/validate.h) rejects bad files earlier with richer messages; this check guards the library
// entry point itself in every build type.
#pragma once

#include "globe/mesh/mesh.h"

namespace globe::detail {

/// Throws globe::Error(InvalidInput) "NAME: reason" unless `mesh` is a closed, connected,
/// consistently oriented, edge- and vertex-manifold triangle mesh with V - E + F = 2, finite
/// positions, in-range indices and no unreferenced vertex.
void require_closed_genus0(const Mesh& mesh);

}  // namespace globe::detail
