// globe._core: the pybind11 extension behind the `globe` package (python/globe/__init__.py).
// Thin by design: keyword arguments → the library's Options (same names, defaults taken from the
// Options structs themselves), one library job with the GIL released, Result → attributes,
// numpy views of the library's arrays and the job's JSON report as a dict.
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>

#include "bridge.h"
#include "docstrings.h"
#include "globe/core/error.h"
#include "globe/core/timer.h"
#include "globe/domain/domain_map.h"
#include "globe/gim/domain_grid.h"
#include "globe/gim/folder.h"
#include "globe/mesh/analysis.h"
#include "globe/mesh/info_job.h"
#include "globe/mesh/io.h"
#include "globe/mesh/prepare.h"
#include "globe/metrics/compare.h"
#include "globe/metrics/compare_job.h"
#include "globe/remesh/lod.h"
#include "globe/remesh/remesh.h"
#include "globe/remesh/remesh_job.h"
#include "globe/sphere/param_job.h"

namespace globe::python {

void bind_morph(py::module_& m);  // morph.cpp: globe.morph, globe.align

namespace {

using namespace pybind11::literals;

// ---------------------------------------------------------------- geometry images

/// The Python object of a globe.GeometryImage: the library's grid, samples and remesh (moved out
/// of the job's result, whose statistics are kept beside them), plus the float32 copies of the
/// image channels — the precision of geometry.npy / the EXR files — made once at creation.
struct PyImage {
  DomainType domain = DomainType::Octahedron;
  int n = 0;
  CellSplit split = CellSplit::Domain;
  DomainGrid grid;
  SurfaceSamples samples;
  GridRemesh remesh;
  std::vector<Vec3> sphere_points;    ///< remesh results only
  std::optional<RemeshResult> stats;  ///< remesh results only (grid, samples, remesh moved out)
  nlohmann::json report;
  std::vector<float> positions32, normals32, texcoords32;
  std::vector<std::uint8_t> mask;  ///< 0/1 per sample
  double seconds = 0.0;            ///< the library job that made it (wall clock, GIL released)

  void finish() {
    auto to_float = [](const auto& src, int k) {
      std::vector<float> out(src.size() * k);
      for (std::size_t s = 0; s < src.size(); ++s)
        for (int c = 0; c < k; ++c) out[s * k + c] = static_cast<float>(src[s][c]);
      return out;
    };
    positions32 = to_float(samples.positions, 3);
    normals32 = to_float(samples.normals, 3);
    texcoords32 = to_float(samples.texcoords, 2);
    mask.assign(samples.positions.size(), 1);
    for (std::size_t s = 0; s < samples.valid.size(); ++s) mask[s] = samples.valid[s] ? 1 : 0;
  }

  std::vector<py::ssize_t> shape(int channels) const {
    std::vector<py::ssize_t> s;
    if (grid.charts > 1) s.push_back(grid.charts);
    s.push_back(grid.height);
    s.push_back(grid.width);
    if (channels > 0) s.push_back(channels);
    return s;
  }
};
using ImagePtr = std::shared_ptr<PyImage>;

ImagePtr image_from_level(LodLevel&& level, DomainType domain, CellSplit split) {
  auto img = std::make_shared<PyImage>();
  img->domain = domain;
  img->n = level.n;
  img->split = split;
  img->grid = std::move(level.grid);
  img->samples = std::move(level.samples);
  img->remesh = std::move(level.remesh);
  img->finish();
  return img;
}

// ---------------------------------------------------------------- option parsing

std::shared_ptr<PyMesh> make_mesh(py::handle V, py::handle F, py::handle normals, py::handle colors,
                                  py::handle texcoords, const std::string& name) {
  auto m = std::make_shared<PyMesh>();
  m->mesh = mesh_from_arrays(V, F, normals, colors, texcoords);
  m->mesh.name = name;
  return m;
}

// The name the library's messages and reports use: the path as given, the mesh's own name, or
// the library's default for unnamed meshes.
std::string input_name(const PyMesh& m) {
  if (!m.path.empty()) return m.path;
  return m.mesh.name.empty() ? std::string("mesh") : m.mesh.name;
}

// remesh with a given parametrization: the closed genus-0 mesh it belongs to is remeshed as is;
// the report is the remesh job's, with no holes closed and no parametrization made here.
RemeshJobResult remesh_given(const Mesh& mesh, const std::string& name, const RemeshJobOptions& jo,
                             const std::vector<Vec3>& sphere, const Progress& progress) {
  Stopwatch total;
  if (!analyze_mesh(mesh).is_closed_genus0())
    throw_invalid_input(name +
                        ": sphere_points need the closed genus-0 mesh they parametrize (the "
                        "`mesh` of globe.parametrize's result)");
  RemeshJobResult out;
  out.input = name;
  out.options = jo.remesh;
  out.options.n = jo.remesh.resolved_n();
  if (out.options.modulate_metric) {
    out.notes.push_back(
        "modulate_metric has no effect with sphere_points (the parametrization is given)");
    out.options.modulate_metric = false;
  }
  out.mesh = mesh;
  out.holes = PreparedInput{}.hole_report();
  out.result = remesh_geometry_image(mesh, sphere, out.options, progress);
  out.seconds_total = total.seconds();
  return out;
}

std::vector<Vec3> sphere_points_arg(py::handle obj, Index n_vertices) {
  std::vector<Vec3> s = vec3_array(obj, "sphere_points", n_vertices);
  for (std::size_t v = 0; v < s.size(); ++v) {
    const double len = s[v].norm();
    if (!(len > 0.5 && len < 2.0))
      throw py::value_error("sphere_points: row " + std::to_string(v) +
                            " is not a unit vector; pass the sphere_points of globe.parametrize");
    s[v] /= len;
  }
  return s;
}

}  // namespace

void bind_all(py::module_& m) {
  m.attr("__version__") = GLOBE_VERSION;

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Error& e) {
      switch (e.kind()) {
        case ErrorKind::InvalidInput:
          PyErr_SetString(PyExc_ValueError, e.what());
          break;
        case ErrorKind::IoError:
          PyErr_SetString(PyExc_OSError, e.what());
          break;
        default:
          PyErr_SetString(PyExc_RuntimeError, e.what());
      }
    }
  });

  py::register_exception<Cancelled>(m, "Cancelled", PyExc_RuntimeError).attr("__doc__") =
      "Raised when a progress callable returned False: the job stopped at its next progress "
      "report and left no partial output.";

  // ---- Mesh
  py::class_<PyMesh, std::shared_ptr<PyMesh>>(m, "Mesh", doc::mesh_class)
      .def(py::init(&make_mesh), "V"_a, "F"_a, py::kw_only(), "normals"_a = py::none(),
           "colors"_a = py::none(), "texcoords"_a = py::none(), "name"_a = "")
      .def_property_readonly(
          "V", [](py::object self) { return vec_view(self.cast<PyMesh&>().mesh.positions, self); })
      .def_property_readonly("F",
                             [](py::object self) {
                               const Mesh& mesh = self.cast<PyMesh&>().mesh;
                               static_assert(sizeof(Face) == 3 * sizeof(Index));
                               return view(reinterpret_cast<const Index*>(mesh.faces.data()),
                                           {mesh.n_faces(), 3}, self);
                             })
      .def_property_readonly("normals",
                             [](py::object self) -> py::object {
                               const Mesh& mesh = self.cast<PyMesh&>().mesh;
                               if (!mesh.has_normals()) return py::none();
                               return vec_view(mesh.normals, self);
                             })
      .def_property_readonly("colors",
                             [](py::object self) -> py::object {
                               const Mesh& mesh = self.cast<PyMesh&>().mesh;
                               if (!mesh.has_colors()) return py::none();
                               return vec_view(mesh.colors, self);
                             })
      .def_property_readonly("texcoords",
                             [](py::object self) -> py::object {
                               const Mesh& mesh = self.cast<PyMesh&>().mesh;
                               if (!mesh.has_texcoords()) return py::none();
                               return vec_view(mesh.texcoords, self);
                             })
      .def_property_readonly("hole_faces",
                             [](py::object self) -> py::object {
                               const Mesh& mesh = self.cast<PyMesh&>().mesh;
                               if (mesh.hole_faces.empty()) return py::none();
                               return view(mesh.hole_faces.data(),
                                           {static_cast<py::ssize_t>(mesh.hole_faces.size())},
                                           self);
                             })
      .def_property_readonly("name", [](const PyMesh& p) { return p.mesh.name; })
      .def_property_readonly("n_vertices", [](const PyMesh& p) { return p.mesh.n_vertices(); })
      .def_property_readonly("n_faces", [](const PyMesh& p) { return p.mesh.n_faces(); })
      .def_property_readonly("read_report",
                             [](const PyMesh& p) -> py::object {
                               if (!p.read) return py::none();
                               py::list notes;
                               for (const auto& s : p.read->notes) notes.append(s);
                               return py::dict(
                                   "format"_a = p.read->format,
                                   "polygons_triangulated"_a = p.read->polygons_triangulated,
                                   "triangles_added"_a = p.read->triangles_added,
                                   "welded_vertices"_a = p.read->welded_vertices, "notes"_a = notes,
                                   "seconds"_a = p.read->seconds);
                             })
      .def_property_readonly("vertex_properties",
                             [](py::object self) {
                               py::dict d;
                               const PyMesh& p = self.cast<PyMesh&>();
                               if (p.read)
                                 for (const auto& [name, values] : p.read->vertex_properties)
                                   d[py::str(name)] =
                                       view(values.data(),
                                            {static_cast<py::ssize_t>(values.size())}, self);
                               return d;
                             })
      .def("__iter__",
           [](py::object self) { return py::iter(py::make_tuple(self.attr("V"), self.attr("F"))); })
      .def("__repr__", [](const PyMesh& p) {
        return "<globe.Mesh " + (p.mesh.name.empty() ? std::string() : "'" + p.mesh.name + "' ") +
               std::to_string(p.mesh.n_vertices()) + " vertices, " +
               std::to_string(p.mesh.n_faces()) + " faces>";
      });

  m.def(
      "read_mesh",
      [](py::object path, bool weld_stl, bool read_attributes, std::int64_t max_elements) {
        const py::module_ os = py::module_::import("os");
        auto p = std::make_shared<PyMesh>();
        p->path = py::str(os.attr("fspath")(path)).cast<std::string>();
        ReadOptions o;
        o.weld_stl = weld_stl;
        o.read_attributes = read_attributes;
        o.max_elements = max_elements;
        ReadReport report;
        {
          py::gil_scoped_release release;
          p->mesh = read_mesh(p->path, o, &report);
        }
        p->read = std::move(report);
        return p;
      },
      doc::read_mesh, "path"_a, py::kw_only(), "weld_stl"_a = ReadOptions{}.weld_stl,
      "read_attributes"_a = ReadOptions{}.read_attributes,
      "max_elements"_a = ReadOptions{}.max_elements);

  m.def(
      "write_mesh",
      [](py::object path, py::object mesh, py::object F, bool binary, bool write_attributes,
         int precision, py::object vertex_properties) {
        const std::shared_ptr<PyMesh> p = to_mesh(mesh, F);
        const py::module_ os = py::module_::import("os");
        const std::string file = py::str(os.attr("fspath")(path)).cast<std::string>();
        WriteOptions o;
        o.binary = binary;
        o.write_attributes = write_attributes;
        o.precision = precision;
        if (!vertex_properties.is_none())
          for (auto [key, value] : vertex_properties.cast<py::dict>()) {
            const std::string name = py::str(key).cast<std::string>();
            auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
            if (!a || a.ndim() != 1)
              throw py::value_error("vertex_properties['" + name +
                                    "']: expected a 1-d float array with one value per vertex");
            o.vertex_properties[name].assign(a.data(), a.data() + a.size());
          }
        py::gil_scoped_release release;
        write_mesh(p->mesh, file, o);
      },
      doc::write_mesh, "path"_a, "mesh"_a, "F"_a = py::none(), py::kw_only(),
      "binary"_a = WriteOptions{}.binary, "write_attributes"_a = WriteOptions{}.write_attributes,
      "precision"_a = WriteOptions{}.precision, "vertex_properties"_a = py::none());

  // ---- info
  py::class_<MeshInfo>(m, "MeshInfo", py::dynamic_attr(), doc::info_class)
      .def_readonly("vertices", &MeshInfo::vertices)
      .def_readonly("referenced_vertices", &MeshInfo::referenced_vertices)
      .def_readonly("faces", &MeshInfo::faces)
      .def_readonly("edges", &MeshInfo::edges)
      .def_readonly("components", &MeshInfo::components)
      .def_readonly("component_sizes", &MeshInfo::component_sizes)
      .def_readonly("boundary_edges", &MeshInfo::boundary_edges)
      .def_readonly("boundary_loops", &MeshInfo::boundary_loops)
      .def_readonly("boundary_loop_lengths", &MeshInfo::boundary_loop_lengths)
      .def_readonly("non_manifold_edges", &MeshInfo::non_manifold_edges)
      .def_readonly("non_manifold_vertices", &MeshInfo::non_manifold_vertices)
      .def_readonly("non_manifold_vertex_ids", &MeshInfo::non_manifold_vertex_ids)
      .def_readonly("duplicate_faces", &MeshInfo::duplicate_faces)
      .def_readonly("degenerate_faces", &MeshInfo::degenerate_faces)
      .def_readonly("repeated_index_faces", &MeshInfo::repeated_index_faces)
      .def_readonly("zero_area_faces", &MeshInfo::zero_area_faces)
      .def_readonly("unreferenced_vertices", &MeshInfo::unreferenced_vertices)
      .def_readonly("coincident_vertices", &MeshInfo::coincident_vertices)
      .def_readonly("consistently_oriented", &MeshInfo::consistently_oriented)
      .def_readonly("euler_characteristic", &MeshInfo::euler_characteristic)
      .def_readonly("genus", &MeshInfo::genus)
      .def_readonly("bbox_diagonal", &MeshInfo::bbox_diagonal)
      .def_readonly("area", &MeshInfo::area)
      .def_readonly("min_angle_deg", &MeshInfo::min_angle_deg)
      .def_readonly("faces_min_angle_below_1deg", &MeshInfo::faces_min_angle_below_1deg)
      .def_readonly("signed_volume", &MeshInfo::signed_volume)
      .def_readonly("seconds", &MeshInfo::seconds)
      .def_property_readonly("closed_genus0", &MeshInfo::is_closed_genus0)
      .def("__repr__", [](const MeshInfo& i) {
        return "<globe.MeshInfo " + std::to_string(i.vertices) + " vertices, " +
               std::to_string(i.faces) + " faces, genus " +
               (i.genus ? std::to_string(*i.genus) : std::string("undefined")) + ">";
      });

  m.def(
      "info",
      [](py::object mesh, py::object F) {
        // A path goes through info_job(path) so that .report is the CLI's --json key for key
        // (file, format, reader notes); arrays and Mesh objects report as an unnamed mesh.
        const py::module_ os = py::module_::import("os");
        const bool is_path = F.is_none() && (py::isinstance<py::str>(mesh) ||
                                             py::isinstance(mesh, os.attr("PathLike")));
        InfoJobResult r;
        if (is_path) {
          const std::string path = py::str(os.attr("fspath")(mesh));
          py::gil_scoped_release release;
          r = info_job(std::filesystem::path(path));
        } else {
          const std::shared_ptr<PyMesh> p = to_mesh(mesh, F);
          py::gil_scoped_release release;
          r = info_job(p->mesh, "");
        }
        py::object out = py::cast(r.info);
        out.attr("report") = to_python(r.report());
        return out;
      },
      doc::info, "mesh"_a, "F"_a = py::none());

  // ---- parametrize
  struct PyParam {
    std::shared_ptr<PyMesh> mesh;  // the closed mesh that was parametrized
    SphereParamResult result;
    nlohmann::json report;
  };
  py::class_<PyParam, std::shared_ptr<PyParam>>(m, "Parametrization", doc::param_class)
      .def_property_readonly("mesh", [](const PyParam& p) { return p.mesh; })
      .def_property_readonly("sphere_points",
                             [](py::object self) {
                               return vec_view(self.cast<PyParam&>().result.sphere_points, self);
                             })
      .def_property_readonly("stretch_efficiency",
                             [](const PyParam& p) { return p.result.stretch_efficiency; })
      .def_property_readonly("rms_stretch", [](const PyParam& p) { return p.result.rms_stretch; })
      .def_property_readonly("linf_stretch", [](const PyParam& p) { return p.result.linf_stretch; })
      .def_property_readonly("flipped_triangles",
                             [](const PyParam& p) { return p.result.flipped_triangles; })
      .def_property_readonly("spherical_area",
                             [](const PyParam& p) { return p.result.spherical_area; })
      .def_property_readonly("converged", [](const PyParam& p) { return p.result.converged; })
      .def_property_readonly("threads", [](const PyParam& p) { return p.result.threads; })
      .def_property_readonly("seconds", [](const PyParam& p) { return p.result.seconds_total; })
      .def_property_readonly("report", [](const PyParam& p) { return to_python(p.report); })
      .def("__repr__", [](const PyParam& p) {
        return "<globe.Parametrization " + std::to_string(p.mesh->mesh.n_vertices()) +
               " vertices, stretch efficiency " + std::to_string(p.result.stretch_efficiency) + ">";
      });

  const SphereParamOptions param_defaults;
  const double hole_weight_default = kDefaultHoleWeight;
  m.def(
      "parametrize",
      [](py::object mesh, py::object F, int effort, bool reproducible, int threads,
         std::uint64_t seed, const std::string& method, const std::string& integration,
         bool largest_component, bool repair_degenerate, double hole_weight, py::object pin,
         py::object progress) {
        const std::shared_ptr<PyMesh> p = to_mesh(mesh, F);
        SphereParamOptions o;
        o.effort = effort;
        o.reproducible = reproducible;
        o.threads = threads;
        o.seed = seed;
        if (method == "paper")
          o.method = VertexOptimizer::PaperLineSearch;
        else if (method != "newton")
          throw py::value_error("method: must be 'newton' or 'paper', not '" + method + "'");
        if (integration == "paper")
          o.stretch.integration = StretchIntegration::PaperPieces;
        else if (integration != "exact")
          throw py::value_error("integration: must be 'exact' or 'paper', not '" + integration +
                                "'");
        if (effort < 0 || effort > 5) throw py::value_error("effort: must be in 0..5");
        if (threads < 0) throw py::value_error("threads: must be >= 0 (0 = all cores)");
        ParamJobOptions jo;
        jo.prepare.largest_component = largest_component;
        jo.prepare.repair_degenerate = repair_degenerate;
        o.stretch.hole_face_weight = hole_weight;
        jo.param = o;
        if (!pin.is_none()) jo.pin_file = py::str(pin).cast<std::string>();
        auto out = std::make_shared<PyParam>();
        out->mesh = std::make_shared<PyMesh>();
        const std::string name = input_name(*p);
        ParamJobResult job = run_released(progress, [&](const Progress& pr) {
          PreparedInput in = prepare_input(p->mesh, jo.prepare);
          ParamJobResult r = param_job(p->mesh, in, name, jo, pr);
          out->mesh->mesh = std::move(in.mesh);
          return r;
        });
        out->report = job.report();
        out->result = std::move(job.result);
        return out;
      },
      doc::parametrize, "mesh"_a, "F"_a = py::none(), py::kw_only(),
      "effort"_a = param_defaults.effort, "reproducible"_a = param_defaults.reproducible,
      "threads"_a = param_defaults.threads, "seed"_a = param_defaults.seed, "method"_a = "newton",
      "integration"_a = "exact", "largest_component"_a = false, "repair_degenerate"_a = false,
      "hole_weight"_a = hole_weight_default, "pin"_a = py::none(), "progress"_a = py::none());

  // ---- geometry images
  py::class_<PyImage, ImagePtr>(m, "GeometryImage", doc::image_class)
      .def_property_readonly("domain", [](const PyImage& i) { return domain_name(i.domain); })
      .def_property_readonly("n", [](const PyImage& i) { return i.n; })
      .def_property_readonly("split", [](const PyImage& i) { return cell_split_name(i.split); })
      .def_property_readonly("shape",
                             [](const PyImage& i) { return py::tuple(py::cast(i.shape(0))); })
      .def_property_readonly("positions",
                             [](py::object self) {
                               const PyImage& i = self.cast<PyImage&>();
                               return view(i.positions32.data(), i.shape(3), self);
                             })
      .def_property_readonly("normals",
                             [](py::object self) -> py::object {
                               const PyImage& i = self.cast<PyImage&>();
                               if (i.normals32.empty()) return py::none();
                               return view(i.normals32.data(), i.shape(3), self);
                             })
      .def_property_readonly("colors",
                             [](py::object self) -> py::object {
                               const PyImage& i = self.cast<PyImage&>();
                               if (i.samples.colors.empty()) return py::none();
                               return vec_view(i.samples.colors, self, i.shape(0));
                             })
      .def_property_readonly("texcoords",
                             [](py::object self) -> py::object {
                               const PyImage& i = self.cast<PyImage&>();
                               if (i.texcoords32.empty()) return py::none();
                               return view(i.texcoords32.data(), i.shape(2), self);
                             })
      .def_property_readonly("mask",
                             [](py::object self) {
                               const PyImage& i = self.cast<PyImage&>();
                               static_assert(sizeof(bool) == 1);
                               return view(reinterpret_cast<const bool*>(i.mask.data()), i.shape(0),
                                           self);
                             })
      .def_property_readonly("sphere_points",
                             [](py::object self) -> py::object {
                               const PyImage& i = self.cast<PyImage&>();
                               if (i.sphere_points.empty()) return py::none();
                               return vec_view(i.sphere_points, self, i.shape(0));
                             })
      .def(
          "mesh",
          [](py::object self) {
            const Mesh& r = self.cast<PyImage&>().remesh.mesh;
            return py::make_tuple(
                vec_view(r.positions, self),
                view(reinterpret_cast<const Index*>(r.faces.data()), {r.n_faces(), 3}, self));
          },
          "The watertight remesh the image encodes: (V float64 (n, 3), F int32 (m, 3)), "
          "read-only views of the library's arrays.")
      .def_property_readonly("stretch_efficiency_dm",
                             [](const PyImage& i) -> py::object {
                               if (!i.stats) return py::none();
                               return py::float_(i.stats->stretch_dm.efficiency);
                             })
      .def_property_readonly("stretch_efficiency_ds",
                             [](const PyImage& i) -> py::object {
                               if (!i.stats) return py::none();
                               return py::float_(i.stats->stretch_efficiency_ds);
                             })
      .def_property_readonly("psnr_db",
                             [](const PyImage& i) -> py::object {
                               if (!i.stats || i.stats->accuracy.samples == 0) return py::none();
                               return py::float_(i.stats->accuracy.psnr_db);
                             })
      .def_property_readonly("hausdorff",
                             [](const PyImage& i) -> py::object {
                               if (!i.stats || i.stats->accuracy.samples == 0) return py::none();
                               return py::float_(i.stats->accuracy.hausdorff);
                             })
      .def_property_readonly("seconds", [](const PyImage& i) { return i.seconds; })
      .def_property_readonly("invalid_samples",
                             [](const PyImage& i) { return i.samples.invalid_samples; })
      .def_property_readonly("report", [](const PyImage& i) { return to_python(i.report); })
      .def(
          "save",
          [](const PyImage& i, py::object dir) {
            const py::module_ os = py::module_::import("os");
            const std::string d = py::str(os.attr("fspath")(dir)).cast<std::string>();
            py::gil_scoped_release release;
            GeometryImageChannels c;
            c.positions = i.samples.positions;
            c.valid = i.samples.valid;
            c.normals = i.samples.normals;
            c.colors = i.samples.colors;
            c.texcoords = i.samples.texcoords;
            c.cell_diagonal_02 = i.remesh.cell_diagonal_02;
            write_geometry_image_folder(d, i.grid, c, &i.remesh.mesh);
            nlohmann::json report = i.report;
            if (report.is_null()) report = {{"domain", domain_name(i.domain)}, {"n", i.n}};
            report["split"] = cell_split_name(i.split);
            write_geometry_image_report(d, report);
          },
          "dir"_a,
          "Writes the geometry-image folder (the files of `globe remesh -o DIR`, report.json "
          "included), atomically; read it back with globe.read_geometry_image.")
      .def("__repr__", [](const PyImage& i) {
        return "<globe.GeometryImage " + domain_name(i.domain) + " n=" + std::to_string(i.n) +
               ", " + std::to_string(i.grid.width) + "x" + std::to_string(i.grid.height) +
               (i.grid.charts > 1 ? "x6" : "") + ">";
      });

  const RemeshOptions remesh_defaults;
  m.def(
      "remesh",
      [](py::object mesh, py::object F, py::object sphere_points, const std::string& domain, int n,
         const std::string& map, const std::string& split, bool metrics, std::int64_t samples,
         std::uint64_t seed, bool optimize_orientation, int orient_starts, bool modulate_metric,
         int effort, bool reproducible, int threads, bool largest_component, bool repair_degenerate,
         double hole_weight, py::object progress) {
        const std::shared_ptr<PyMesh> p = to_mesh(mesh, F);
        RemeshJobOptions jo;
        RemeshOptions& o = jo.remesh;
        o.domain = parse_domain_type(domain);
        if (n < 0 || n > kMaxTessellation)
          throw py::value_error("n: must be in 1.." + std::to_string(kMaxTessellation) +
                                " (0 = the domain's default)");
        o.n = n;
        o.map.kind = parse_domain_map_kind(map);
        o.split = parse_cell_split(split);
        o.metrics = metrics;
        if (samples < 1) throw py::value_error("samples: must be >= 1");
        o.compare.samples = samples;
        o.compare.seed = seed;
        o.optimize_orientation = optimize_orientation;
        if (orient_starts < 1) throw py::value_error("orient_starts: must be >= 1");
        o.orient.starts = orient_starts;
        o.modulate_metric = modulate_metric;
        if (effort < 0 || effort > 5) throw py::value_error("effort: must be in 0..5");
        if (threads < 0) throw py::value_error("threads: must be >= 0 (0 = all cores)");
        jo.param.effort = effort;
        jo.param.reproducible = reproducible;
        jo.param.seed = seed;
        jo.param.threads = threads;
        jo.param.stretch.hole_face_weight = hole_weight;
        jo.prepare.largest_component = largest_component;
        jo.prepare.repair_degenerate = repair_degenerate;
        std::optional<std::vector<Vec3>> given;
        if (!sphere_points.is_none())
          given = sphere_points_arg(sphere_points, p->mesh.n_vertices());
        const std::string name = input_name(*p);
        double seconds = 0.0;
        RemeshJobResult job = run_released(progress, [&](const Progress& pr) {
          Stopwatch w;
          RemeshJobResult r = given ? remesh_given(p->mesh, name, jo, *given, pr)
                                    : remesh_job(p->mesh, name, jo, pr);
          seconds = w.seconds();
          return r;
        });
        auto img = std::make_shared<PyImage>();
        img->report = job.report();
        img->domain = job.options.domain;
        img->n = job.options.n;
        img->split = job.result.split;
        img->grid = std::move(job.result.grid);
        img->samples = std::move(job.result.samples);
        img->remesh = std::move(job.result.remesh);
        img->sphere_points = std::move(job.result.sphere_points);
        img->stats = std::move(job.result);
        img->seconds = seconds;
        img->finish();
        return img;
      },
      doc::remesh, "mesh"_a, "F"_a = py::none(), py::kw_only(), "sphere_points"_a = py::none(),
      "domain"_a = domain_name(remesh_defaults.domain), "n"_a = remesh_defaults.n,
      "map"_a = domain_map_kind_name(remesh_defaults.map.kind),
      "split"_a = cell_split_name(remesh_defaults.split), "metrics"_a = remesh_defaults.metrics,
      "samples"_a = remesh_defaults.compare.samples, "seed"_a = param_defaults.seed,
      "optimize_orientation"_a = remesh_defaults.optimize_orientation,
      "orient_starts"_a = remesh_defaults.orient.starts,
      "modulate_metric"_a = remesh_defaults.modulate_metric, "effort"_a = param_defaults.effort,
      "reproducible"_a = param_defaults.reproducible, "threads"_a = param_defaults.threads,
      "largest_component"_a = false, "repair_degenerate"_a = false,
      "hole_weight"_a = hole_weight_default, "progress"_a = py::none());

  // ---- lod
  m.def(
      "lod",
      [](const ImagePtr& image) {
        // The image as stored (float32), so that the levels equal those `globe lod` computes
        // from the folder's files.
        std::vector<Vec3> positions(image->samples.positions.size()), normals;
        for (std::size_t s = 0; s < positions.size(); ++s)
          for (int k = 0; k < 3; ++k) positions[s][k] = image->positions32[3 * s + k];
        if (!image->normals32.empty()) {
          normals.resize(positions.size());
          for (std::size_t s = 0; s < normals.size(); ++s)
            for (int k = 0; k < 3; ++k) normals[s][k] = image->normals32[3 * s + k];
        }
        BuildRemeshOptions bo;
        bo.split = image->split;
        bo.cell_diagonal_02 = image->remesh.cell_diagonal_02;
        std::vector<LodLevel> levels;
        {
          py::gil_scoped_release release;
          levels = geometry_image_lod(image->grid, positions, image->samples.valid, normals, bo);
        }
        py::list out;
        for (LodLevel& l : levels)
          out.append(image_from_level(std::move(l), image->domain, image->split));
        return out;
      },
      doc::lod, "image"_a);

  m.def(
      "read_geometry_image",
      [](py::object dir) {
        const py::module_ os = py::module_::import("os");
        const std::string d = py::str(os.attr("fspath")(dir)).cast<std::string>();
        auto img = std::make_shared<PyImage>();
        {
          py::gil_scoped_release release;
          GeometryImageFolder f = read_geometry_image_folder(d);
          img->domain = f.domain;
          img->n = f.n;
          img->split = f.report.contains("split")
                           ? parse_cell_split(f.report["split"].get<std::string>())
                           : CellSplit::Domain;
          img->samples.positions = std::move(f.positions);
          img->samples.valid = std::move(f.valid);
          img->samples.normals = std::move(f.normals);
          img->samples.colors = std::move(f.colors);
          img->samples.texcoords = std::move(f.texcoords);
          img->samples.invalid_samples = static_cast<Index>(
              std::count(img->samples.valid.begin(), img->samples.valid.end(), 0));
          BuildRemeshOptions bo;
          bo.split = img->split == CellSplit::CenterSample && f.cell_diagonal_02.empty()
                         ? CellSplit::ShorterDiagonal
                         : img->split;
          bo.cell_diagonal_02 = f.cell_diagonal_02;
          img->remesh = build_remesh(f.grid, img->samples, bo);
          img->grid = std::move(f.grid);
          img->report = std::move(f.report);
        }
        img->finish();
        return img;
      },
      "dir"_a, doc::read_geometry_image);

  // ---- compare
  py::class_<CompareResult>(m, "CompareResult", py::dynamic_attr(), doc::compare_class)
      .def_readonly("rms_a_to_b", &CompareResult::rms_a_to_b)
      .def_readonly("rms_b_to_a", &CompareResult::rms_b_to_a)
      .def_readonly("rms_symmetric", &CompareResult::rms_symmetric)
      .def_readonly("hausdorff", &CompareResult::hausdorff)
      .def_readonly("hausdorff_a_to_b", &CompareResult::hausdorff_a_to_b)
      .def_readonly("hausdorff_b_to_a", &CompareResult::hausdorff_b_to_a)
      .def_readonly("mean_a_to_b", &CompareResult::mean_a_to_b)
      .def_readonly("mean_b_to_a", &CompareResult::mean_b_to_a)
      .def_readonly("bbox_diagonal", &CompareResult::bbox_diagonal)
      .def_readonly("psnr_db", &CompareResult::psnr_db)
      .def_readonly("samples", &CompareResult::samples)
      .def_readonly("seconds", &CompareResult::seconds)
      .def("__repr__", [](const CompareResult& r) {
        return "<globe.CompareResult PSNR " + std::to_string(r.psnr_db) + " dB, hausdorff " +
               std::to_string(r.hausdorff) + ">";
      });
  const CompareOptions compare_defaults;
  m.def(
      "compare",
      [](py::object a, py::object b, std::int64_t samples, std::uint64_t seed,
         py::object progress) {
        const std::shared_ptr<PyMesh> ma = to_mesh(a), mb = to_mesh(b);
        if (samples < 1) throw py::value_error("samples: must be >= 1");
        CompareJobResult job;
        job.a = py::str(a);
        job.b = py::str(b);
        job.options = {.samples = samples, .seed = seed};
        job.result = run_released(progress, [&](const Progress& pr) {
          return compare_meshes(ma->mesh, mb->mesh, job.options, pr);
        });
        py::object out = py::cast(job.result);
        out.attr("report") = to_python(job.report());  // the CLI's --json, key for key
        return out;
      },
      doc::compare, "a"_a, "b"_a, py::kw_only(), "samples"_a = compare_defaults.samples,
      "seed"_a = compare_defaults.seed, "progress"_a = py::none());

  // ---- domains
  struct PyDomain {
    DomainTessellation tess;
    std::vector<Vec3> sphere;
    std::string map;
    double efficiency = 0.0;
  };
  py::class_<PyDomain, std::shared_ptr<PyDomain>>(m, "Domain", doc::domain_class)
      .def_property_readonly("domain", [](const PyDomain& d) { return domain_name(d.tess.type); })
      .def_property_readonly("n", [](const PyDomain& d) { return d.tess.n; })
      .def_property_readonly("map", [](const PyDomain& d) { return d.map; })
      .def_property_readonly("efficiency", [](const PyDomain& d) { return d.efficiency; })
      .def_property_readonly(
          "points",
          [](py::object self) { return vec_view(self.cast<PyDomain&>().tess.points, self); })
      .def_property_readonly(
          "sphere_points",
          [](py::object self) { return vec_view(self.cast<PyDomain&>().sphere, self); })
      .def_property_readonly("triangles",
                             [](py::object self) {
                               const auto& t = self.cast<PyDomain&>().tess.triangles;
                               return view(reinterpret_cast<const Index*>(t.data()),
                                           {static_cast<py::ssize_t>(t.size()), 3}, self);
                             })
      .def("mesh",
           [](py::object self) {
             return py::make_tuple(self.attr("sphere_points"), self.attr("triangles"));
           })
      .def("__repr__", [](const PyDomain& d) {
        return "<globe.Domain " + domain_name(d.tess.type) + " n=" + std::to_string(d.tess.n) +
               ", " + d.map + " map, D->S efficiency " + std::to_string(d.efficiency) + ">";
      });
  m.def(
      "domain",
      [](const std::string& domain, int n, const std::string& map, int cube_split) {
        const DomainType t = parse_domain_type(domain);
        const DomainMapKind kind = parse_domain_map_kind(map);
        if (n < 1 || n > 4096) throw py::value_error("n: must be in 1..4096");
        py::gil_scoped_release release;
        auto d = std::make_shared<PyDomain>();
        const DomainMap dm(t, {.kind = kind, .cube_split = cube_split});
        d->tess = tessellate_domain(t, n);
        d->sphere = map_tessellation(d->tess, dm);
        d->map = domain_map_kind_name(kind);
        d->efficiency = stretch_efficiency_d2s(d->tess, d->sphere);
        return d;
      },
      doc::domain, "domain"_a, py::kw_only(), "n"_a = 64, "map"_a = "optimized",
      "cube_split"_a = DomainMapOptions{}.cube_split);

  // ---- benchmark hook: the remesh job timed inside C++ (bench/python compares the same job
  // through the Python API with this, in one process).
  m.def(
      "_remesh_seconds_cpp",
      [](py::object mesh, const std::string& domain, int n, bool metrics) {
        const std::shared_ptr<PyMesh> p = to_mesh(mesh);
        py::gil_scoped_release release;
        RemeshJobOptions jo;
        jo.remesh.domain = parse_domain_type(domain);
        jo.remesh.n = n;
        jo.remesh.metrics = metrics;
        Stopwatch w;
        const RemeshJobResult job = remesh_job(p->mesh, input_name(*p), jo, {});
        return w.seconds();
      },
      "mesh"_a, "domain"_a, "n"_a, "metrics"_a);
}

}  // namespace globe::python

PYBIND11_MODULE(_core, m) {
  m.doc() = "globe's compiled core (use the `globe` package)";
  globe::python::bind_all(m);
  globe::python::bind_morph(m);
}
