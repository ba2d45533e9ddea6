#pragma once
/// Shared pieces of the Python bindings (docs/python.md): numpy conversions, keyword
/// option parsing, and the registration functions of each binding file.
///
/// Conventions:
/// - Points cross the boundary as (N, 2) float64 arrays (x, y in world metres), poses
///   as (x, y, theta) and twists as (vx, vy, wz).
/// - Arrays handed out are either views into memory a Python object owns (fields,
///   results: `base` is that object, so it stays alive as long as the array does), or
///   vectors moved into a capsule: never a copy where the layout allows one to be avoided.
///   Views are read-only (the library shares its maps and fields read-only).
/// - Long calls release the GIL (py::gil_scoped_release) around the library call only;
///   nothing touches Python objects while it is released.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstddef>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "chargenav/core/geometry.hpp"
#include "chargenav/grid/grid_map.hpp"
#include "chargenav/local/obstacles.hpp"
#include "chargenav/robot/kinematics.hpp"

namespace chargenav::python {

namespace py = pybind11;

// --- registration (one per binding file) ---
void bind_grid(py::module_& m);
void bind_plan(py::module_& m);
void bind_local(py::module_& m);
void bind_sim(py::module_& m);
void bind_sweep(py::module_& m);

// --- numpy ---

/// A read-only numpy view of `count` rows of `cols` values of T at `data` (row stride
/// `row_stride` elements), kept alive by `owner`. cols == 0: a 1-D array of `count`.
template <class T>
py::array view(const T* data, std::size_t count, std::size_t cols, std::size_t row_stride, py::handle owner) {
  std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(count)};
  std::vector<py::ssize_t> strides{static_cast<py::ssize_t>(row_stride * sizeof(T))};
  if (cols > 0) {
    shape.push_back(static_cast<py::ssize_t>(cols));
    strides.push_back(static_cast<py::ssize_t>(sizeof(T)));
  }
  py::array a(py::dtype::of<T>(), shape, strides, data, owner);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

/// (N, 2) float64 view of a vector of points owned by `owner` (Vec2 is two doubles).
py::array points_view(const std::vector<Vec2>& pts, py::handle owner);
/// (N, 2) float64 array that takes over `pts` (moved into a capsule: no copy).
py::array points_array(std::vector<Vec2>&& pts);
/// (N, 2) int32 array of cells (x = column, y = row), a copy.
py::array cells_array(const std::vector<Cell>& cells);
/// An (N, 2) array-like of numbers as points; ValueError naming `what` otherwise.
std::vector<Vec2> to_points(py::handle obj, const char* what);
/// An (N, 2) array-like of integers as cells.
std::vector<Cell> to_cells(py::handle obj, const char* what);
/// A pair of numbers (x, y).
Vec2 to_vec2(py::handle obj, const char* what);
/// (x, y, theta); (x, y) gives theta 0.
Pose2 to_pose(py::handle obj, const char* what);
/// (vx, vy, wz).
Twist2 to_twist(py::handle obj, const char* what);
py::tuple pose_tuple(const Pose2& p);
py::tuple twist_tuple(const Twist2& t);

// --- keyword options ---

/// Reads keyword options one by one and complains about the ones nobody read
/// (TypeError naming them, as Python does for an unexpected keyword argument).
class Kwargs {
 public:
  Kwargs(const py::kwargs& kw, std::string fn) : kw_(kw), fn_(std::move(fn)) {}
  /// Sets `out` from the keyword `name` when given (and not None).
  template <class T>
  void get(const char* name, T& out) {
    if (auto v = opt<T>(name)) out = std::move(*v);
  }
  /// The keyword's value (unset or None: nullopt); TypeError naming it when it does not
  /// convert to T (e.g. a negative number for an unsigned count, a string for a number).
  template <class T>
  std::optional<T> opt(const char* name) {
    std::optional<T> r;
    if (!kw_.contains(name)) return r;
    used_.push_back(name);
    py::object v = kw_[name];
    if (v.is_none()) return r;
    try {
      r = v.cast<T>();
    } catch (const py::cast_error&) {
      throw py::type_error(fn_ + "(): keyword '" + name + "' cannot be " + std::string(py::repr(v)));
    }
    return r;
  }
  bool has(const char* name) const { return kw_.contains(name) && !kw_[name].is_none(); }
  /// The raw object (marks it read).
  py::object raw(const char* name) {
    used_.push_back(name);
    return kw_.contains(name) ? py::reinterpret_borrow<py::object>(kw_[name]) : py::none();
  }
  /// TypeError for every keyword not read.
  void finish() const;

 private:
  const py::kwargs& kw_;
  std::string fn_;
  std::vector<std::string> used_;
};

/// Guards an object the library says is not thread-safe (Planner, DwaPlanner,
/// FusedController): a second thread calling it while the first has released the GIL
/// gets RuntimeError instead of a data race.
class BusyGuard {
 public:
  BusyGuard(std::mutex& mu, const char* what);
  ~BusyGuard() { mu_.unlock(); }
  BusyGuard(const BusyGuard&) = delete;
  BusyGuard& operator=(const BusyGuard&) = delete;

 private:
  std::mutex& mu_;
};

/// A chargenav.Record (a dict with attribute access, set by the package's __init__.py
/// through _set_record_type) holding `d`; `d` itself before that.
py::object make_record(py::dict d);
/// Moving obstacles from MovingObstacle objects or an (M, 5) array x, y, vx, vy, radius
/// (circles); None: none.
std::vector<MovingObstacle> to_moving(py::handle obj);
/// Parsed JSON text (Python's json.loads): the library's own JSON writers give dicts
/// with exactly the CLI's keys.
py::object from_json(const std::string& text);

/// "x, y" with repr precision for __repr__.
std::string fmt(double v);

}  // namespace chargenav::python
