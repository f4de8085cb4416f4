// globe.morph and globe.align (paper §6): the morph pipeline of `globe morph` (morph/morph.h) and
// the sphere-map alignment (morph/align.h). Thin like the rest of the module: keyword arguments →
// MorphOptions / AlignOptions (defaults from the structs), one library call with the GIL released,
// the result as numpy arrays and the report of `globe morph --json` as a dict.
#include <pybind11/stl.h>

#include <filesystem>
#include <memory>

#include "bridge.h"
#include "globe/core/error.h"
#include "globe/mesh/validate.h"
#include "globe/morph/morph.h"

namespace globe::python {

namespace {

using namespace pybind11::literals;

inline constexpr const char* morph_doc =
    R"(Morphs k >= 2 models through geometry images of one domain and n (paper §6), as
`globe morph` does: each mesh is parametrized, its sphere map aligned to the first's (a rotation
of S; the surface turned in space by Kabsch), optionally constrained by features, and sampled on
one grid; every model is placed at the first's centroid, size and pose (normalize=True).

models: meshes (globe.Mesh, (V, F) pairs or file paths), globe.Parametrization objects (their
  maps are reused: no parametrization here), or geometry-image folders of `globe remesh` over
  one domain and n (morphed from their input.ply maps, or as sampled with align="none").
align: "auto" (default), "none", or a sequence of k-1 quaternions (w, x, y, z) (or one for all).
features: None, or k lists of vertex indices (or (face, b0, b1, b2) tuples), one per model,
  corresponding item by item; or k feature-file paths.
output: a folder to write frame_NNN.ply, morph.glb, strip.png and report.json (None: nothing).
Returns a Morph; .report equals `globe morph --json`. Raises ValueError with the CLI's one-line
message for input it cannot process (models of different domain or n, feature lists that do not
match) and OSError for files.)";

inline constexpr const char* morph_class_doc =
    R"(The morphable geometry image of k models (shared connectivity F, one position array per model).

Attributes: positions (k, #V, 3) float64, F (#F, 3) int32, colors (k, #V, 3) float32 or None,
names, n_models, domain, n, sphere_points (list of k (#V_m, 3) arrays; meshes only),
feature_targets ((#features, 3) or None), report (dict: `globe morph --json`), files.
mesh(t) gives the blend at t in [0, 1] along the path model 0 -> ... -> k-1, or at a weight
vector of k entries, as a globe.Mesh with recomputed normals.)";

inline constexpr const char* align_doc =
    R"(The rotation R of the sphere that best aligns b's sphere map to a's (morph/align.h):
min over R (and a rotation Q of space, rotate_surfaces=True) of the mean over sphere samples s of
|A(s) - Q B(R s)|^2 on the normalized surfaces (centroid 0, RMS radius 1).

a, b: globe.Parametrization objects (globe.parametrize) or (mesh, sphere_points) pairs.
Returns an Alignment: rotation and surface_rotation as (w, x, y, z), residual,
residual_identity, residual_search, evaluations, iterations, seconds, and sphere_points: b's
map turned to correspond to a's ((#V_b, 3) float64).)";

struct PyMorph {
  MorphResult result;
  std::vector<double> positions;  ///< k × #V × 3, one contiguous copy
  std::vector<float> colors;      ///< k × #V × 3 or empty
  nlohmann::json report;
};

struct PyAlignment {
  AlignResult result;
  std::vector<Vec3> sphere_points;
};

bool is_path(py::handle obj) {
  const py::module_ os = py::module_::import("os");
  return py::isinstance<py::str>(obj) || py::isinstance(obj, os.attr("PathLike"));
}

std::string fspath(py::handle obj) {
  const py::module_ os = py::module_::import("os");
  return py::str(os.attr("fspath")(obj)).cast<std::string>();
}

std::vector<FeaturePoint> feature_list(py::handle obj, size_t m) {
  if (is_path(obj)) return read_feature_file(fspath(obj));
  std::vector<FeaturePoint> out;
  for (py::handle item : obj.cast<py::sequence>()) {
    FeaturePoint p;
    if (py::isinstance<py::sequence>(item) && !py::isinstance<py::str>(item)) {
      const py::sequence t = item.cast<py::sequence>();
      if (py::len(t) != 4)
        throw py::value_error("features[" + std::to_string(m) +
                              "]: a face point is (face, b0, b1, b2)");
      p.face = t[0].cast<Index>();
      for (int c = 0; c < 3; ++c) p.bary[c] = t[c + 1].cast<double>();
    } else {
      p.vertex = item.cast<Index>();
      if (p.vertex < 0)
        throw py::value_error("features[" + std::to_string(m) + "]: vertex indices are >= 0");
    }
    out.push_back(p);
  }
  return out;
}

Eigen::Quaterniond quaternion_arg(py::handle obj) {
  const std::vector<double> v = obj.cast<std::vector<double>>();
  if (v.size() != 4) throw py::value_error("align: a rotation is 4 numbers (w, x, y, z)");
  return parse_quaternion(std::to_string(v[0]) + "," + std::to_string(v[1]) + "," +
                          std::to_string(v[2]) + "," + std::to_string(v[3]));
}

py::tuple quaternion_tuple(const Eigen::Quaterniond& q) {
  return py::make_tuple(q.w(), q.x(), q.y(), q.z());
}

std::shared_ptr<PyMorph> finish(MorphResult&& r) {
  auto out = std::make_shared<PyMorph>();
  out->result = std::move(r);
  const auto& morph = out->result.morph;
  for (const auto& p : morph.positions)
    for (const Vec3& v : p) out->positions.insert(out->positions.end(), {v.x(), v.y(), v.z()});
  for (const auto& c : morph.colors)
    for (const Vec3f& v : c) out->colors.insert(out->colors.end(), {v.x(), v.y(), v.z()});
  out->report = morph_report(out->result);
  return out;
}

// A map argument of globe.align: a Parametrization (its .mesh and .sphere_points) or a pair.
std::pair<std::shared_ptr<PyMesh>, std::vector<Vec3>> map_arg(py::handle obj, const char* name) {
  py::object mesh, sphere;
  if (py::hasattr(obj, "mesh") && py::hasattr(obj, "sphere_points")) {
    mesh = obj.attr("mesh");
    sphere = obj.attr("sphere_points");
  } else if (py::isinstance<py::tuple>(obj) && py::len(obj) == 2) {
    mesh = obj.cast<py::tuple>()[0];
    sphere = obj.cast<py::tuple>()[1];
  } else {
    throw py::type_error(std::string(name) +
                         ": expected a globe.Parametrization or a (mesh, sphere_points) pair");
  }
  auto m = to_mesh(mesh);
  return {m, vec3_array(sphere, name, m->mesh.n_vertices())};
}

}  // namespace

void bind_morph(py::module_& m) {
  py::class_<PyMorph, std::shared_ptr<PyMorph>>(m, "Morph", morph_class_doc)
      .def_property_readonly(
          "positions",
          [](py::object self) {
            const PyMorph& p = self.cast<PyMorph&>();
            const auto& morph = p.result.morph;
            return view(p.positions.data(), {morph.n_models(), morph.n_vertices(), 3}, self);
          })
      .def_property_readonly(
          "colors",
          [](py::object self) -> py::object {
            const PyMorph& p = self.cast<PyMorph&>();
            if (p.colors.empty()) return py::none();
            const auto& morph = p.result.morph;
            return view(p.colors.data(), {morph.n_models(), morph.n_vertices(), 3}, self);
          })
      .def_property_readonly("F",
                             [](py::object self) {
                               const auto& f = self.cast<PyMorph&>().result.morph.faces;
                               return view(reinterpret_cast<const Index*>(f.data()),
                                           {static_cast<py::ssize_t>(f.size()), 3}, self);
                             })
      .def_property_readonly("sphere_points",
                             [](py::object self) {
                               py::list out;
                               for (const auto& s : self.cast<PyMorph&>().result.sphere_points)
                                 out.append(vec_view(s, self));
                               return out;
                             })
      .def_property_readonly("feature_targets",
                             [](py::object self) -> py::object {
                               const auto& t = self.cast<PyMorph&>().result.feature_targets;
                               if (t.empty()) return py::none();
                               return vec_view(t, self);
                             })
      .def_property_readonly("names", [](const PyMorph& p) { return p.result.morph.names; })
      .def_property_readonly("n_models", [](const PyMorph& p) { return p.result.morph.n_models(); })
      .def_property_readonly("domain",
                             [](const PyMorph& p) { return domain_name(p.result.domain); })
      .def_property_readonly("n", [](const PyMorph& p) { return p.result.n; })
      .def_property_readonly("files", [](const PyMorph& p) { return p.result.files; })
      .def_property_readonly("report", [](const PyMorph& p) { return to_python(p.report); })
      .def(
          "mesh",
          [](const PyMorph& p, py::object t) {
            const int k = p.result.morph.n_models();
            std::vector<double> w;
            if (py::isinstance<py::float_>(t) || py::isinstance<py::int_>(t)) {
              const double x = t.cast<double>();
              if (!(x >= 0.0 && x <= 1.0))
                throw py::value_error("t: must be in [0, 1] (or pass k weights)");
              // The path 0 → 1 → … → k−1 at x, as morph_path_weights spaces its frames.
              const double u = x * (k - 1);
              const int seg = std::min(static_cast<int>(u), k - 2);
              w.assign(k, 0.0);
              w[seg] = 1.0 - (u - seg);
              w[seg + 1] = u - seg;
            } else {
              w = t.cast<std::vector<double>>();
            }
            auto out = std::make_shared<PyMesh>();
            {
              py::gil_scoped_release release;
              out->mesh = morph_mesh(p.result.morph, w);
            }
            out->mesh.name = "morph";
            return out;
          },
          "t"_a)
      .def("__repr__", [](const PyMorph& p) {
        return "<globe.Morph " + std::to_string(p.result.morph.n_models()) + " models over " +
               domain_name(p.result.domain) + " n=" + std::to_string(p.result.n) + ", " +
               std::to_string(p.result.morph.n_vertices()) + " vertices>";
      });

  const MorphOptions defaults;
  m.def(
      "morph",
      [](py::sequence models, const std::string& domain, int n, int frames, py::object align,
         py::object features, bool normalize, bool optimize_orientation, int effort, int threads,
         int strip, int strip_size, py::object output, py::object progress) {
        MorphOptions o;
        o.domain = parse_domain_type(domain);
        o.n = n;
        o.frames = frames;
        o.param.effort = effort;
        o.param.threads = threads;
        o.normalize = normalize;
        o.optimize_orientation = optimize_orientation;
        o.strip.panels = strip;
        o.strip.panel_size = strip_size;
        if (effort < 0 || effort > 5) throw py::value_error("effort: must be in 0..5");
        if (threads < 0) throw py::value_error("threads: must be >= 0 (0 = all cores)");
        if (py::isinstance<py::str>(align)) {
          const std::string a = align.cast<std::string>();
          if (a == "none")
            o.align = AlignMode::None;
          else if (a != "auto")
            throw py::value_error("align: 'auto', 'none' or a sequence of quaternions, not '" + a +
                                  "'");
        } else {
          o.align = AlignMode::Given;
          for (py::handle q : align.cast<py::sequence>()) o.rotations.push_back(quaternion_arg(q));
        }
        if (!features.is_none()) {
          size_t i = 0;
          for (py::handle f : features.cast<py::sequence>()) {
            o.features.push_back(feature_list(f, i++));
            o.feature_names.push_back(is_path(f) ? fspath(f) : std::string());
          }
        }
        const std::string out_dir = output.is_none() ? std::string() : fspath(output);
        // All paths: exactly `globe morph` (file names in messages and the report, folders).
        bool all_paths = true;
        for (py::handle x : models) all_paths = all_paths && is_path(x);
        bool all_maps = true;
        for (py::handle x : models)
          all_maps = all_maps && py::hasattr(x, "mesh") && py::hasattr(x, "sphere_points");
        MorphResult r;
        if (all_maps) {
          // Parametrizations (globe.parametrize): their maps are reused, not made again.
          std::vector<Mesh> meshes;
          std::vector<std::vector<Vec3>> maps;
          size_t i = 0;
          for (py::handle x : models) {
            auto [mesh, sphere] = map_arg(x, "models");
            meshes.push_back(mesh->mesh);
            if (meshes.back().name.empty()) meshes.back().name = "mesh " + std::to_string(i);
            maps.push_back(std::move(sphere));
            ++i;
          }
          r = run_released(progress, [&](const Progress& pr) {
            MorphResult res = morph_parametrized(meshes, maps, o, pr);
            if (!out_dir.empty()) write_morph_files(res, out_dir, o, pr);
            return res;
          });
        } else if (all_paths) {
          std::vector<std::filesystem::path> paths;
          for (py::handle x : models) paths.emplace_back(fspath(x));
          r = run_released(progress,
                           [&](const Progress& pr) { return morph_files(paths, out_dir, o, pr); });
        } else {
          std::vector<std::shared_ptr<PyMesh>> held;
          for (py::handle x : models) held.push_back(to_mesh(x));
          r = run_released(progress, [&](const Progress& pr) {
            std::vector<Mesh> meshes;
            for (size_t i = 0; i < held.size(); ++i) {
              Mesh mesh = held[i]->mesh;
              if (mesh.name.empty()) mesh.name = "mesh " + std::to_string(i);
              PreparedMesh prepared = prepare_pipeline_input(mesh);
              if (!prepared.vertex_map.empty() && !o.features.empty()) {
                // Features index the arrays as given: a mesh that validation renumbered would
                // move them.
                bool identity = prepared.vertex_map.size() == mesh.positions.size();
                for (size_t v = 0; identity && v < prepared.vertex_map.size(); ++v)
                  identity = prepared.vertex_map[v] == static_cast<Index>(v);
                if (!identity)
                  throw_invalid_input(mesh.name +
                                      ": validation renumbered the vertices (unreferenced ones "
                                      "removed); pass the mesh file so features follow");
              }
              meshes.push_back(std::move(prepared.mesh));
            }
            MorphResult res = morph_models(meshes, o, pr);
            if (!out_dir.empty()) write_morph_files(res, out_dir, o, pr);
            return res;
          });
        }
        return finish(std::move(r));
      },
      morph_doc, "models"_a, py::kw_only(), "domain"_a = domain_name(defaults.domain),
      "n"_a = defaults.n, "frames"_a = defaults.frames, "align"_a = "auto",
      "features"_a = py::none(), "normalize"_a = defaults.normalize,
      "optimize_orientation"_a = defaults.optimize_orientation, "effort"_a = defaults.param.effort,
      "threads"_a = defaults.param.threads, "strip"_a = defaults.strip.panels,
      "strip_size"_a = defaults.strip.panel_size, "output"_a = py::none(),
      "progress"_a = py::none());

  py::class_<PyAlignment, std::shared_ptr<PyAlignment>>(m, "Alignment", align_doc)
      .def_property_readonly(
          "rotation", [](const PyAlignment& a) { return quaternion_tuple(a.result.rotation); })
      .def_property_readonly(
          "surface_rotation",
          [](const PyAlignment& a) { return quaternion_tuple(a.result.surface_rotation); })
      .def_property_readonly("residual", [](const PyAlignment& a) { return a.result.residual; })
      .def_property_readonly("residual_identity",
                             [](const PyAlignment& a) { return a.result.residual_identity; })
      .def_property_readonly("residual_search",
                             [](const PyAlignment& a) { return a.result.residual_search; })
      .def_property_readonly("evaluations",
                             [](const PyAlignment& a) { return a.result.evaluations; })
      .def_property_readonly("iterations", [](const PyAlignment& a) { return a.result.iterations; })
      .def_property_readonly("seconds", [](const PyAlignment& a) { return a.result.seconds; })
      .def_property_readonly(
          "sphere_points",
          [](py::object self) { return vec_view(self.cast<PyAlignment&>().sphere_points, self); })
      .def("__repr__", [](const PyAlignment& a) {
        return "<globe.Alignment residual " + std::to_string(a.result.residual) + " (identity " +
               std::to_string(a.result.residual_identity) + ")>";
      });

  const AlignOptions align_defaults;
  m.def(
      "align",
      [](py::object a, py::object b, bool rotate_surfaces, int samples, int search_samples,
         int search_rotations, int candidates, int max_iterations, py::object progress) {
        auto [ma, sa] = map_arg(a, "a");
        auto [mb, sb] = map_arg(b, "b");
        AlignOptions o;
        o.rotate_surfaces = rotate_surfaces;
        o.samples = samples;
        o.search_samples = search_samples;
        o.search_rotations = search_rotations;
        o.candidates = candidates;
        o.max_iterations = max_iterations;
        auto out = std::make_shared<PyAlignment>();
        out->result = run_released(progress, [&](const Progress& pr) {
          const SphereMapSurface A(ma->mesh, sa), B(mb->mesh, sb);
          return align_sphere_maps(A, B, o, pr);
        });
        out->sphere_points = rotate_sphere_points(sb, out->result.rotation);
        return out;
      },
      align_doc, "a"_a, "b"_a, py::kw_only(), "rotate_surfaces"_a = align_defaults.rotate_surfaces,
      "samples"_a = align_defaults.samples, "search_samples"_a = align_defaults.search_samples,
      "search_rotations"_a = align_defaults.search_rotations,
      "candidates"_a = align_defaults.candidates,
      "max_iterations"_a = align_defaults.max_iterations, "progress"_a = py::none());
}

}  // namespace globe::python
