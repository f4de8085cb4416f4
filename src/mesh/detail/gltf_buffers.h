// glTF buffer building shared by the mesh stage's .glb writer and morph.glb (src/morph): buffer
// views appended to buffer 0 with the 4-byte alignment the Khronos validator requires, and float
// accessors with the min/max it requires for POSITION and animation inputs.
#pragma once

#include <tiny_gltf.h>

#include <cstddef>
#include <vector>

namespace globe::detail {

inline constexpr int kGltfArrayBuffer = 34962;         // GL_ARRAY_BUFFER
inline constexpr int kGltfElementArrayBuffer = 34963;  // GL_ELEMENT_ARRAY_BUFFER

/// Appends `size` bytes to buffer 0 (padded to a multiple of 4 first) as a new buffer view with
/// `target` (0: none); returns the view's index.
int add_gltf_view(tinygltf::Model& model, const void* bytes, std::size_t size, int target);

/// A float accessor over `values` (`components` per element, glTF type `gltf_type`) in a new view
/// with `target`; with min_max its per-component minimum and maximum. Returns its index.
int add_gltf_floats(tinygltf::Model& model, const std::vector<float>& values, int components,
                    int gltf_type, int target, bool min_max);

}  // namespace globe::detail
