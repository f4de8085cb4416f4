// Input check of the progressive-mesh stage: the simplifier needs a closed, connected,
// consistently oriented 2-manifold of genus 0 (V - E + F = 2). The pipeline entry
// (mesh/validate.h) rejects bad files earlier with richer messages; this check guards the library
// entry point itself in every build type. It reads the mesh's topology off the shared core
// (mesh/connectivity.h), which the simplifier then reuses for its vertex-face lists.
#pragma once

#include "globe/mesh/connectivity.h"
#include "globe/mesh/mesh.h"

namespace globe::detail {

/// Throws globe::Error(InvalidInput) "NAME: reason" unless `mesh` is a closed, connected,
/// consistently oriented, edge- and vertex-manifold triangle mesh with V - E + F = 2, finite
/// positions, in-range indices and no unreferenced vertex. Returns the mesh's connectivity
/// (without vertex neighbours or boundary loops: a closed mesh has none).
Connectivity require_closed_genus0(const Mesh& mesh);

}  // namespace globe::detail
