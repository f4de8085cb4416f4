// What every binding of globe._core shares: numpy views of library memory, checked conversion of
// numpy input into a globe::Mesh, the Python progress callable bridged to globe::Progress with
// the GIL released around library work, and JSON reports turned into Python dicts.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "globe/core/progress.h"
#include "globe/core/types.h"
#include "globe/mesh/io.h"
#include "globe/mesh/mesh.h"

namespace globe::python {

namespace py = pybind11;

/// Raised (as globe.Cancelled) when the progress callable returned False.
struct Cancelled : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A read-only numpy array over `data` (C order), kept alive by `base`. No copy: writes would
/// bypass the checks the library relies on (indices in range, finite values), so callers copy
/// first when they want to edit.
template <class T>
py::array view(const T* data, std::vector<py::ssize_t> shape, py::handle base) {
  py::array_t<T> a(shape, data, base);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

/// Views of the library's vectors of Eigen vectors (contiguous, no padding), shape (#, k) or the
/// given leading shape + (k,).
template <class V>
py::array vec_view(const std::vector<V>& v, py::handle base, std::vector<py::ssize_t> lead = {}) {
  static_assert(sizeof(V) == sizeof(typename V::Scalar) * V::RowsAtCompileTime);
  if (lead.empty()) lead = {static_cast<py::ssize_t>(v.size())};
  lead.push_back(V::RowsAtCompileTime);
  return view(reinterpret_cast<const typename V::Scalar*>(v.data()), lead, base);
}

/// The Python object of a globe.Mesh: the library's Mesh plus what read_mesh reported.
struct PyMesh {
  Mesh mesh;
  std::optional<ReadReport> read;  ///< set by read_mesh
  std::string path;                ///< the file read_mesh read ("" for arrays)
};

/// Builds a Mesh from numpy-compatible arrays: V floating (n, 3), F integer (m, 3) with indices
/// in [0, n), optional normals (n, 3), colors (n, 3), texcoords (n, 2). Throws ValueError naming
/// the argument for a wrong dtype, shape, NaN/Inf or out-of-range index.
Mesh mesh_from_arrays(py::handle V, py::handle F, py::handle normals = py::none(),
                      py::handle colors = py::none(), py::handle texcoords = py::none());

/// A mesh argument: a globe.Mesh, a (V, F) pair, V with F given separately, or a file path (read
/// with read_mesh). Throws TypeError for anything else.
std::shared_ptr<PyMesh> to_mesh(py::handle mesh, py::handle F = py::none());

/// (n, 3) float64 array of finite values, e.g. sphere points; ValueError naming `name` otherwise.
std::vector<Vec3> vec3_array(py::handle obj, const char* name, py::ssize_t rows = -1);

/// JSON report → dict/list/str/int/float/bool/None.
py::object to_python(const nlohmann::json& j);

/// Bridges a Python progress callable (or None) to globe::Progress for one library call. Calls
/// reach Python at most every 50 ms per stage (and at every stage change and completion), with
/// the GIL taken only then; Ctrl-C (checked at those moments on the main thread) and a callable
/// that raises or returns False stop the library at its next progress report.
class ProgressBridge {
 public:
  explicit ProgressBridge(py::object callable) : callable_(std::move(callable)) {}
  Progress progress();
  /// With the GIL held, after the library call: raises what the callable raised (or
  /// KeyboardInterrupt), then Cancelled if it returned False.
  void rethrow();

 private:
  bool call(std::string_view stage, double fraction);
  py::object callable_;
  std::mutex mutex_;
  std::string last_stage_;
  std::chrono::steady_clock::time_point last_ = {};
  std::atomic<bool> stopped_{false};
  bool cancelled_ = false;
  std::optional<py::error_already_set> error_;
};

/// Runs `work(progress)` with the GIL released, then translates the outcome: the callable's own
/// exception first, then Cancelled, then the library's error (globe::Error → ValueError / OSError
/// / RuntimeError through the registered translator).
template <class Work>
auto run_released(const py::object& callable, Work&& work) {
  ProgressBridge bridge(callable);
  using R = decltype(work(Progress{}));
  std::optional<R> result;
  std::exception_ptr error;
  {
    py::gil_scoped_release release;
    try {
      result.emplace(work(bridge.progress()));
    } catch (...) {
      error = std::current_exception();
    }
  }
  bridge.rethrow();
  if (error) std::rethrow_exception(error);
  return std::move(*result);
}

}  // namespace globe::python
