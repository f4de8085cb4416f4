#include "bridge.h"

#include <cmath>
#include <cstdint>
#include <limits>

namespace globe::python {

namespace {

std::string shape_string(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t k = 0; k < a.ndim(); ++k) s += (k ? ", " : "") + std::to_string(a.shape(k));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

std::string dtype_string(const py::array& a) {
  return py::str(a.dtype()).cast<std::string>();
}

[[noreturn]] void value_error(const std::string& message) {
  throw py::value_error(message);
}

// np.asarray(obj) for lists and other sequences; arrays pass through unchanged.
py::array as_array(py::handle obj, const std::string& name) {
  if (obj.is_none()) value_error(name + ": expected an array, got None");
  try {
    return py::module_::import("numpy").attr("asarray")(obj).cast<py::array>();
  } catch (py::error_already_set&) {
    value_error(name + ": cannot be converted to a numpy array");
  }
}

// Checks a (rows, cols) floating array of finite values and returns it as C-order float64.
py::array_t<double, py::array::c_style> float_rows(py::handle obj, const std::string& name,
                                                   py::ssize_t cols, py::ssize_t rows,
                                                   const char* row_word) {
  py::array a = as_array(obj, name);
  const char kind = a.dtype().kind();
  if (kind != 'f')
    value_error(name + ": expected a float64 array of shape (n, " + std::to_string(cols) +
                "), got dtype " + dtype_string(a));
  if (a.ndim() != 2 || a.shape(1) != cols)
    value_error(name + ": expected shape (n, " + std::to_string(cols) + "), got " +
                shape_string(a));
  if (rows >= 0 && a.shape(0) != rows)
    value_error(name + ": has " + std::to_string(a.shape(0)) + " rows, expected " +
                std::to_string(rows) + " (one per vertex)");
  auto c = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
  const double* p = c.data();
  for (py::ssize_t i = 0; i < c.size(); ++i)
    if (!std::isfinite(p[i]))
      value_error(name + ": " + row_word + " " + std::to_string(i / cols) +
                  " has a NaN or infinite coordinate");
  return c;
}

template <class V>
std::vector<V> rows_to(const py::array_t<double, py::array::c_style>& a) {
  std::vector<V> out(static_cast<std::size_t>(a.shape(0)));
  const double* p = a.data();
  for (std::size_t i = 0; i < out.size(); ++i)
    for (int k = 0; k < V::RowsAtCompileTime; ++k)
      out[i][k] = static_cast<typename V::Scalar>(p[i * V::RowsAtCompileTime + k]);
  return out;
}

}  // namespace

Mesh mesh_from_arrays(py::handle V, py::handle F, py::handle normals, py::handle colors,
                      py::handle texcoords) {
  Mesh mesh;
  const auto v = float_rows(V, "V", 3, -1, "vertex");
  if (v.shape(0) > std::numeric_limits<Index>::max())
    value_error("V: " + std::to_string(v.shape(0)) + " vertices; at most 2^31 - 1 are supported");
  mesh.positions = rows_to<Vec3>(v);
  const auto nv = static_cast<std::int64_t>(mesh.positions.size());

  py::array f = as_array(F, "F");
  const char kind = f.dtype().kind();
  if (kind != 'i' && kind != 'u')
    value_error("F: expected an int32 or int64 array of shape (m, 3), got dtype " +
                dtype_string(f));
  if (f.ndim() != 2 || f.shape(1) != 3)
    value_error("F: expected shape (m, 3), got " + shape_string(f));
  // Unsigned indices above 2^63 wrap to negatives here and are rejected as out of range.
  auto fi = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(f);
  const std::int64_t* p = fi.data();
  mesh.faces.resize(static_cast<std::size_t>(fi.shape(0)));
  for (std::size_t t = 0; t < mesh.faces.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const std::int64_t idx = p[3 * t + k];
      if (idx < 0 || idx >= nv)
        value_error("F: face " + std::to_string(t) + ": vertex index " + std::to_string(idx) +
                    " out of range (" + std::to_string(nv) + " vertices)");
      mesh.faces[t][k] = static_cast<Index>(idx);
    }
  if (!normals.is_none())
    mesh.normals = rows_to<Vec3>(float_rows(normals, "normals", 3, nv, "vertex"));
  if (!colors.is_none())
    mesh.colors = rows_to<Vec3f>(float_rows(colors, "colors", 3, nv, "vertex"));
  if (!texcoords.is_none())
    mesh.texcoords = rows_to<Vec2>(float_rows(texcoords, "texcoords", 2, nv, "vertex"));
  return mesh;
}

std::vector<Vec3> vec3_array(py::handle obj, const char* name, py::ssize_t rows) {
  return rows_to<Vec3>(float_rows(obj, name, 3, rows, "row"));
}

py::object to_python(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null:
      return py::none();
    case nlohmann::json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float:
      return py::float_(j.get<double>());
    case nlohmann::json::value_t::string:
      return py::str(j.get_ref<const std::string&>());
    case nlohmann::json::value_t::array: {
      py::list l;
      for (const auto& e : j) l.append(to_python(e));
      return l;
    }
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (auto it = j.begin(); it != j.end(); ++it) d[py::str(it.key())] = to_python(it.value());
      return d;
    }
    default:
      return py::none();  // binary and discarded values do not occur in reports
  }
}

Progress ProgressBridge::progress() {
  return [this](std::string_view stage, double fraction) { return call(stage, fraction); };
}

bool ProgressBridge::call(std::string_view stage, double fraction) {
  if (stopped_.load()) return false;
  {
    // Library loops report often (per vertex batch); Python sees a bounded rate.
    std::lock_guard lock(mutex_);
    const auto now = std::chrono::steady_clock::now();
    const bool due =
        stage != last_stage_ || fraction >= 1.0 || now - last_ >= std::chrono::milliseconds(50);
    if (!due) return true;
    last_stage_ = std::string(stage);
    last_ = now;
  }
  py::gil_scoped_acquire gil;
  if (stopped_.load()) return false;
  if (PyErr_CheckSignals() != 0) {
    error_.emplace();
    stopped_ = true;
    return false;
  }
  if (callable_.is_none()) return true;
  try {
    py::object r = callable_(py::str(stage.data(), stage.size()), fraction);
    if (!r.is_none() && !PyObject_IsTrue(r.ptr())) {
      cancelled_ = true;
      stopped_ = true;
      return false;
    }
  } catch (py::error_already_set& e) {
    error_.emplace(std::move(e));
    stopped_ = true;
    return false;
  }
  return true;
}

void ProgressBridge::rethrow() {
  if (error_) {
    py::error_already_set e = std::move(*error_);
    error_.reset();
    throw e;
  }
  if (cancelled_) throw Cancelled("cancelled: the progress callable returned False");
}

std::shared_ptr<PyMesh> to_mesh(py::handle mesh, py::handle F) {
  if (py::isinstance<PyMesh>(mesh)) {
    if (!F.is_none()) throw py::type_error("F: must be omitted when a globe.Mesh is passed");
    return mesh.cast<std::shared_ptr<PyMesh>>();
  }
  if (!F.is_none()) {
    auto m = std::make_shared<PyMesh>();
    m->mesh = mesh_from_arrays(mesh, F);
    return m;
  }
  const py::module_ os = py::module_::import("os");
  if (py::isinstance<py::str>(mesh) || py::isinstance(mesh, os.attr("PathLike"))) {
    auto m = std::make_shared<PyMesh>();
    m->path = py::str(os.attr("fspath")(mesh)).cast<std::string>();
    ReadReport report;
    {
      py::gil_scoped_release release;
      m->mesh = read_mesh(m->path, {}, &report);
    }
    m->read = std::move(report);
    return m;
  }
  if ((py::isinstance<py::tuple>(mesh) || py::isinstance<py::list>(mesh)) && py::len(mesh) == 2) {
    auto m = std::make_shared<PyMesh>();
    const py::sequence s = mesh.cast<py::sequence>();
    m->mesh = mesh_from_arrays(s[0], s[1]);
    return m;
  }
  throw py::type_error("mesh: expected a globe.Mesh, a (V, F) pair or a file path, got " +
                       py::str(py::type::of(mesh).attr("__name__")).cast<std::string>());
}

}  // namespace globe::python
