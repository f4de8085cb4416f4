// The viewer's JavaScript and page template, compiled into the library from a source generated
// at build time (cmake/embed_viewer.cmake): three.js's module build and OrbitControls from
// web/node_modules/three, and web/viewer.html.
#pragma once

#include <string_view>

namespace globe::detail {

/// three.module.min.js; empty when the build found no web/node_modules/three.
std::string_view viewer_three_module();
/// examples/jsm/controls/OrbitControls.js (imports 'three').
std::string_view viewer_orbit_controls();
/// web/viewer.html with its @GLOBE_…@ placeholders.
std::string_view viewer_page_template();

}  // namespace globe::detail
