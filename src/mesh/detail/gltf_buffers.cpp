#include "mesh/detail/gltf_buffers.h"

#include <algorithm>
#include <limits>

namespace globe::detail {

int add_gltf_view(tinygltf::Model& model, const void* bytes, std::size_t size, int target) {
  auto& data = model.buffers[0].data;
  data.resize((data.size() + 3) / 4 * 4, 0);
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = data.size();
  view.byteLength = size;
  view.target = target;
  const auto* p = static_cast<const unsigned char*>(bytes);
  data.insert(data.end(), p, p + size);
  model.bufferViews.push_back(view);
  return static_cast<int>(model.bufferViews.size()) - 1;
}

int add_gltf_floats(tinygltf::Model& model, const std::vector<float>& values, int components,
                    int gltf_type, int target, bool min_max) {
  tinygltf::Accessor a;
  a.bufferView = add_gltf_view(model, values.data(), values.size() * sizeof(float), target);
  a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  a.type = gltf_type;
  a.count = values.size() / components;
  if (min_max) {
    a.minValues.assign(components, std::numeric_limits<double>::infinity());
    a.maxValues.assign(components, -std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < values.size(); ++i) {
      const auto c = i % components;
      a.minValues[c] = std::min<double>(a.minValues[c], values[i]);
      a.maxValues[c] = std::max<double>(a.maxValues[c], values[i]);
    }
  }
  model.accessors.push_back(a);
  return static_cast<int>(model.accessors.size()) - 1;
}

}  // namespace globe::detail
