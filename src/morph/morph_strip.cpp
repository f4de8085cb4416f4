// The strip of rendered morph frames (docs/morph.md's pictures), drawn by the render stage.
#include <algorithm>

#include "globe/core/error.h"
#include "globe/morph/morphable.h"

namespace globe {

Picture morph_strip(const MorphableGeometryImage& morph, const MorphStripOptions& options) {
  if (options.panels == 0) return {};
  if (options.panels < 2)
    throw_invalid_input("morph strip: " + std::to_string(options.panels) +
                        " panels; give 0 (no strip) or at least 2");
  if (options.panel_size < 16 || options.panel_size > 8192)
    throw_invalid_input("morph strip: panel size " + std::to_string(options.panel_size) +
                        " is outside 16 … 8192 pixels");
  const auto weights = morph_path_weights(morph.n_models(), options.panels);
  std::vector<Mesh> frames;
  for (const auto& w : weights) frames.push_back(morph_mesh(morph, w));
  // One frame for all panels: the bounding box of every frame, so a model that is smaller than
  // the others looks smaller.
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (const Mesh& f : frames)
    for (const Vec3& p : f.positions) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  Frame frame;
  frame.center = 0.5 * (lo + hi);
  for (const Mesh& f : frames)
    for (const Vec3& p : f.positions)
      frame.radius = std::max(frame.radius, (p - frame.center).norm());
  RenderOptions o;
  o.width = o.height = options.panel_size;
  o.view = options.view;
  o.frame = frame;
  o.supersample = options.supersample;
  o.cull_back_faces = true;  // every frame is a closed remesh
  std::vector<Picture> pictures;
  for (const Mesh& f : frames) pictures.push_back(render_mesh(f, o).picture);
  Picture strip = side_by_side(pictures, options.gap);
  // Square panels leave empty bands above and below a long, low model: keep the rows any panel
  // draws on, with a small border.
  const auto bg = [&](int y, int x) {
    for (int c = 0; c < 3; ++c)
      if (strip.rgb[(std::size_t(y) * strip.width + x) * 3 + c] != 255) return false;
    return true;
  };
  int top = strip.height, bottom = -1;
  for (int y = 0; y < strip.height; ++y)
    for (int x = 0; x < strip.width; ++x)
      if (!bg(y, x)) {
        top = std::min(top, y);
        bottom = std::max(bottom, y);
        break;
      }
  if (bottom < 0) return strip;
  const int border = std::max(2, options.panel_size / 40);
  top = std::max(0, top - border);
  bottom = std::min(strip.height - 1, bottom + border);
  Picture out;
  out.width = strip.width;
  out.height = bottom - top + 1;
  out.rgb.assign(strip.rgb.begin() + std::size_t(top) * strip.width * 3,
                 strip.rgb.begin() + std::size_t(bottom + 1) * strip.width * 3);
  return out;
}

}  // namespace globe
