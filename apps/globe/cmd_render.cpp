// `globe render (MESH | DIR)... -o picture.png [--view V] [--size WxH] [--frame X,Y,Z,R]
// [--wireframe] [--flat]`: a shaded picture of a mesh, or of the remesh in a `globe remesh` output
// directory; several inputs are panels side by side with one camera and frame (render/figures.h,
// render_files).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <vector>

#include "cli_common.h"
#include "globe/core/error.h"
#include "globe/render/figures.h"

namespace globe::cli {

namespace {

struct RenderArgs {
  std::vector<std::string> inputs;
  std::string output;
  std::string view = "default";
  std::string frame;
  int gap = 8;
  std::string size = "1024x1024";
  double fov = 0.0;
  bool wireframe = false;
  bool flat = false;
  int supersample = RenderOptions{}.supersample;
  CommonFlags common;
};

// "W", "WxH" or "W×H".
void parse_size(const std::string& text, int& w, int& h) {
  std::string t = text;
  const std::string times = "\u00d7";
  if (auto p = t.find(times); p != std::string::npos) t.replace(p, times.size(), "x");
  int a = 0, b = 0;
  char x = 0, rest = 0;
  const int got = std::sscanf(t.c_str(), "%d%c%d%c", &a, &x, &b, &rest);
  if (got == 1) b = a;
  if (!(got == 1 || (got == 3 && (x == 'x' || x == 'X'))) || a < 1 || b < 1 || a > 16384 ||
      b > 16384)
    throw_invalid_input("--size '" + text +
                        "': use WIDTHxHEIGHT in pixels (1 ... 16384), e.g. "
                        "1024x768, or one number for a square");
  w = a;
  h = b;
}

// "X,Y,Z,R": the centre and radius of the sphere the picture frames.
Frame parse_frame(const std::string& text) {
  double v[4] = {0, 0, 0, 0};
  char rest = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf,%lf%c", &v[0], &v[1], &v[2], &v[3], &rest) != 4 ||
      !std::isfinite(v[0] + v[1] + v[2] + v[3]) || !(v[3] > 0))
    throw_invalid_input("--frame '" + text +
                        "': use X,Y,Z,R (the centre and radius, R > 0, in model units)");
  return {Vec3(v[0], v[1], v[2]), v[3]};
}

void run_render(const RenderArgs& a) {
  RenderOptions o;
  parse_size(a.size, o.width, o.height);
  o.view = parse_view(a.view);
  o.view.fov_degrees = a.fov;
  o.wireframe = a.wireframe;
  o.shading = a.flat ? Shading::Flat : Shading::Smooth;
  o.supersample = a.supersample;
  if (!a.frame.empty()) o.frame = parse_frame(a.frame);
  const std::vector<std::filesystem::path> inputs(a.inputs.begin(), a.inputs.end());
  const RenderResult r = render_files(inputs, a.output, o, a.gap);
  const std::string input =
      a.inputs.size() == 1 ? a.inputs[0] : std::to_string(a.inputs.size()) + " inputs";
  if (a.common.json) {
    print_json(
        {{"input", a.inputs.size() == 1 ? nlohmann::json(a.inputs[0]) : nlohmann::json(a.inputs)},
         {"output", a.output},
         {"width", r.picture.width},
         {"height", r.picture.height},
         {"drawn_faces", r.drawn_faces},
         {"covered_pixels", r.covered_pixels},
         {"seconds", r.seconds}});
  } else if (!a.common.quiet) {
    std::printf("%s -> %s (%dx%d, %d faces drawn, %.3f s)\n", input.c_str(), a.output.c_str(),
                r.picture.width, r.picture.height, r.drawn_faces, r.seconds);
  }
}

}  // namespace

void register_render_command(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  auto* sub = app.add_subcommand(
      "render", "Render a mesh, or the remesh of a `globe remesh` output directory, to PNG");
  sub->add_option("input", args->inputs,
                  "Mesh file (OBJ, OFF, PLY, STL) or DIR of globe remesh; several: panels left to "
                  "right, one camera, framed by the first")
      ->required();
  sub->add_option("-o,--output", args->output, "Output picture (PNG)")->required();
  sub->add_option("--view", args->view,
                  "Camera: default (30,20), front, back, left, right, top, bottom or "
                  "AZIMUTH,ELEVATION in degrees (y up)");
  sub->add_option("--size", args->size,
                  "Picture (each panel's) size WIDTHxHEIGHT (default 1024x1024)");
  sub->add_option("--frame", args->frame,
                  "X,Y,Z,R: frame this sphere (a close-up) instead of the first mesh's bounds");
  sub->add_option("--gap", args->gap, "Pixels between panels (default 8)")
      ->check(CLI::Range(0, 4096));
  sub->add_option("--fov", args->fov,
                  "Perspective vertical field of view in degrees (default 0: orthographic)")
      ->check(CLI::Range(0.0, 120.0));
  sub->add_flag("--wireframe", args->wireframe, "Draw the triangles' edges");
  sub->add_flag("--flat", args->flat, "Flat shading (one normal per face)");
  sub->add_option("--supersample", args->supersample,
                  "Samples per pixel along each axis, 1-4 (default 2: smooth edges)")
      ->check(CLI::Range(1, 4));
  add_common_flags(sub, args->common);
  sub->callback([args] { run_render(*args); });
}

}  // namespace globe::cli
