// `globe view`: one self-contained HTML page of a remesh that opens from disk with no network —
// the input, its parametrization on the sphere and the remesh in orbit views with a wireframe
// toggle, the geometry image with the pixel under the cursor marked on the remesh (§4.1), an LOD
// slider (§6) and the report's numbers. three.js is compiled into the library (read from
// web/node_modules at build time, docs/render.md), so an installed globe writes pages too.
// Later stages add controls through ViewExtension (a script calling globeViewer.addSlider).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace globe {

/// A later stage's part of the page: `data` is available to `script` as
/// globeViewer.data.extensions[name]; `script` (a JavaScript module body) runs after the viewer
/// is set up and may call globeViewer.addSlider({id, label, min, max, step, value, onInput}).
struct ViewExtension {
  std::string name;
  nlohmann::json data = nlohmann::json::object();
  std::string script;
};

struct ViewOptions {
  /// The input mesh with its parametrization: a PLY with per-vertex sx sy sz (`globe remesh`
  /// writes DIR/input.ply, `globe param` PREFIX.ply). Empty: DIR/input.ply when present; without
  /// one the page shows the remesh only (noted).
  std::filesystem::path input = {};
  bool lod = true;  ///< embed the LOD levels (geometry_image_lod; n a power of two, else noted)
  std::vector<ViewExtension> extensions = {};
  std::string title = {};  ///< page title; empty: the report's input file name
};

struct ViewResult {
  std::int64_t bytes = 0;          ///< size of the page
  int lod_levels = 0;              ///< levels on the LOD slider (0: none)
  bool has_input = false;          ///< the input and its sphere are shown
  std::vector<std::string> notes;  ///< what is missing and why
  double seconds = 0.0;
};

/// True when this build embeds three.js (web/node_modules/three was there at build time).
bool viewer_available();

/// Writes the page of the geometry-image folder `dir` (gim/folder.h; also remesh.ply,
/// preview.png and the input, see ViewOptions::input) to `output`, atomically. Throws
/// globe::Error(IoError) naming a missing or unreadable file, InvalidInput when the input's
/// parametrization is missing or has the wrong size, and InvalidInput when the build has no
/// three.js (viewer_available(); the message says how to get it).
ViewResult write_view_html(const std::filesystem::path& dir, const std::filesystem::path& output,
                           const ViewOptions& options = {});

}  // namespace globe
