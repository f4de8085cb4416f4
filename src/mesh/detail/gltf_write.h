// The glTF 2.0 binary writer behind write_mesh(…, MeshFormat::Glb) (src/mesh/io_gltf.cpp).
#pragma once

#include <string>

#include "globe/mesh/io.h"

namespace globe::detail {

/// The .glb bytes of `mesh` (checked by write_mesh's checks beforehand).
std::string format_glb(const Mesh& mesh, const WriteOptions& options);

}  // namespace globe::detail
