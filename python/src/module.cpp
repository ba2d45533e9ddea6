/// The extension module chargenav._chargenav (docs/python.md): the error classes and
/// their translation, the shared conversions of common.hpp, and the registration of
/// every binding file.
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "chargenav/core/format.hpp"
#include "chargenav/core/error.hpp"
#include "common.hpp"

namespace chargenav::python {

std::string fmt(double v) {
  return fmt_g(v, 6);  // the one number formatter (core/format.hpp)
}

py::array points_view(const std::vector<Vec2>& pts, py::handle owner) {
  static_assert(sizeof(Vec2) == 2 * sizeof(double), "Vec2 must be two packed doubles");
  return view(reinterpret_cast<const double*>(pts.data()), pts.size(), 2, 2, owner);
}

py::array points_array(std::vector<Vec2>&& pts) {
  auto* owned = new std::vector<Vec2>(std::move(pts));
  py::capsule owner(owned, [](void* p) { delete static_cast<std::vector<Vec2>*>(p); });
  return points_view(*owned, owner);
}

py::array cells_array(const std::vector<Cell>& cells) {
  py::array_t<std::int32_t> a({static_cast<py::ssize_t>(cells.size()), py::ssize_t{2}});
  auto r = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < cells.size(); ++i) {
    r(static_cast<py::ssize_t>(i), 0) = cells[i].x;
    r(static_cast<py::ssize_t>(i), 1) = cells[i].y;
  }
  return a;
}

namespace {
py::array_t<double, py::array::c_style | py::array::forcecast> as_rows(py::handle obj, const char* what,
                                                                       py::ssize_t cols) {
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
  if (!a) throw py::value_error(std::string(what) + ": expected an array of numbers");
  if (a.ndim() == 1 && a.shape(0) == 0) return py::array_t<double>(std::vector<py::ssize_t>{0, cols});
  if (a.ndim() != 2 || a.shape(1) != cols) {
    std::string shape = "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) shape += (i ? ", " : "") + std::to_string(a.shape(i));
    throw py::value_error(std::string(what) + ": expected an (N, " + std::to_string(cols) + ") array, got shape " +
                          shape + (a.ndim() == 1 ? ",)" : ")"));
  }
  return a;
}
}  // namespace

std::vector<Vec2> to_points(py::handle obj, const char* what) {
  const auto a = as_rows(obj, what, 2);
  auto r = a.unchecked<2>();
  std::vector<Vec2> pts(static_cast<std::size_t>(a.shape(0)));
  for (py::ssize_t i = 0; i < a.shape(0); ++i) pts[static_cast<std::size_t>(i)] = {r(i, 0), r(i, 1)};
  return pts;
}

std::vector<Cell> to_cells(py::handle obj, const char* what) {
  const auto a = as_rows(obj, what, 2);
  auto r = a.unchecked<2>();
  std::vector<Cell> cells(static_cast<std::size_t>(a.shape(0)));
  for (py::ssize_t i = 0; i < a.shape(0); ++i) {
    const double x = r(i, 0), y = r(i, 1);
    if (x != std::floor(x) || y != std::floor(y) || std::abs(x) > 1e9 || std::abs(y) > 1e9)
      throw py::value_error(std::string(what) + ": row " + std::to_string(i) + " is not a whole column,row cell");
    cells[static_cast<std::size_t>(i)] = {static_cast<int>(x), static_cast<int>(y)};
  }
  return cells;
}

namespace {
std::vector<double> numbers(py::handle obj, const char* what, std::size_t lo, std::size_t hi, const char* expected) {
  std::vector<double> v;
  try {
    v = obj.cast<std::vector<double>>();
  } catch (const py::cast_error&) {
    throw py::value_error(std::string(what) + ": expected " + expected);
  }
  if (v.size() < lo || v.size() > hi) throw py::value_error(std::string(what) + ": expected " + expected);
  return v;
}
}  // namespace

Vec2 to_vec2(py::handle obj, const char* what) {
  const auto v = numbers(obj, what, 2, 2, "a pair of numbers (x, y)");
  return {v[0], v[1]};
}

Pose2 to_pose(py::handle obj, const char* what) {
  const auto v = numbers(obj, what, 2, 3, "a pose (x, y, theta) or a point (x, y)");
  return {v[0], v[1], v.size() == 3 ? v[2] : 0.0};
}

Twist2 to_twist(py::handle obj, const char* what) {
  const auto v = numbers(obj, what, 3, 3, "a twist (vx, vy, wz)");
  return {v[0], v[1], v[2]};
}

py::tuple pose_tuple(const Pose2& p) { return py::make_tuple(p.x, p.y, p.theta); }
py::tuple twist_tuple(const Twist2& t) { return py::make_tuple(t.vx, t.vy, t.wz); }

void Kwargs::finish() const {
  std::string unknown;
  for (auto item : kw_) {
    const std::string k = py::str(item.first);
    bool used = false;
    for (const auto& u : used_) used = used || u == k;
    if (!used) unknown += (unknown.empty() ? "'" : ", '") + k + "'";
  }
  if (unknown.empty()) return;
  // NB: keywords are the declared options' names (docs/python.md); the one spelled
  // otherwise before issue 23 gets its new name in the message.
  std::string hint;
  for (auto item : kw_)
    if (std::string(py::str(item.first)) == "robot_radius") hint = " ('robot_radius' is now 'robot_radius_m', as --robot-radius-m)";
  throw py::type_error(fn_ + "() got unexpected keyword argument(s) " + unknown + hint);
}

BusyGuard::BusyGuard(std::mutex& mu, const char* what) : mu_(mu) {
  if (!mu_.try_lock())
    throw std::runtime_error(std::string(what) +
                             " is not thread-safe and is already running in another thread: use one per thread");
}

namespace {
py::object* g_record_type = nullptr;
}  // namespace

py::object make_record(py::dict d) {
  if (g_record_type == nullptr) return d;
  return (*g_record_type)(d);
}

py::object from_json(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

namespace {
/// chargenav.ParseError (a ValueError with `file` and `line`): a file that cannot be parsed.
PyObject* g_parse_error = nullptr;

void translate(std::exception_ptr p) {
  try {
    if (p) std::rethrow_exception(p);
  } catch (const ParseError& e) {
    std::error_code ec;
    // NB: a file named inside another (a ROS yaml's image) that does not exist: the
    // loader nests the ParseError of the missing file in its own (std::throw_with_nested),
    // and that is FileNotFoundError too, with the outer message (file and line of the field).
    try {
      std::rethrow_if_nested(e);
    } catch (const ParseError& inner) {
      if (!inner.file().empty() && inner.line() == 0 && !std::filesystem::exists(inner.file(), ec)) {
        py::object err = py::reinterpret_borrow<py::object>(PyExc_FileNotFoundError)(ENOENT, e.what(), inner.file());
        PyErr_SetObject(PyExc_FileNotFoundError, err.ptr());
        return;
      }
    } catch (...) {
    }
    // NB: a file that does not exist is FileNotFoundError (errno, message, filename),
    // whatever the loader says about it; any other failure to read or parse it is a
    // ParseError with the library's message.
    if (!e.file().empty() && e.line() == 0 && !std::filesystem::exists(e.file(), ec)) {
      py::object err = py::reinterpret_borrow<py::object>(PyExc_FileNotFoundError)(ENOENT, e.what(), e.file());
      PyErr_SetObject(PyExc_FileNotFoundError, err.ptr());
      return;
    }
    py::object err = py::reinterpret_borrow<py::object>(g_parse_error)(e.what());
    err.attr("file") = e.file();
    err.attr("line") = e.line();
    PyErr_SetObject(g_parse_error, err.ptr());
  } catch (const InvalidInput& e) {
    PyErr_SetString(PyExc_ValueError, e.what());
  }
}
}  // namespace

}  // namespace chargenav::python

PYBIND11_MODULE(_chargenav, m) {
  namespace cp = chargenav::python;
  namespace py = pybind11;
  m.doc() = "chargenav's C++ library (improved A*, Bezier smoothing, improved DWA, the fused planner); "
            "import the `chargenav` package, not this module (docs/python.md)";
  m.attr("__version__") = CHARGENAV_VERSION;
  cp::g_parse_error = PyErr_NewExceptionWithDoc(
      "chargenav.ParseError",
      "A map, scenario or other file that cannot be read or parsed (a ValueError). The message is the "
      "library's: 'FILE:LINE: what was expected'; `file` and `line` (0: not tied to a line) say where.",
      PyExc_ValueError, nullptr);
  m.attr("ParseError") = py::reinterpret_borrow<py::object>(cp::g_parse_error);
  py::register_exception_translator(&cp::translate);
  m.def(
      "_set_record_type",
      [](py::object type) {
        // NB: leaked on purpose: a module-lifetime reference (no destructor at interpreter exit).
        if (cp::g_record_type == nullptr) cp::g_record_type = new py::object();
        *cp::g_record_type = std::move(type);
      },
      "Internal: the class results are returned as (chargenav.Record).");
  cp::bind_grid(m);
  cp::bind_plan(m);
  cp::bind_local(m);
  cp::bind_sim(m);
  cp::bind_sweep(m);
}
