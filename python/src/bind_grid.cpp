/// Maps and fields (docs/python.md, "Maps" and "Fields"): GridMap (a LoadedMap: the
/// grid with the start and goal its file marks), load_map, numpy in and out, and the
/// distance field, Ob (SPEC Eq. 3) and E (SPEC Eq. 7) as numpy views of the library's
/// own buffers.
#include <algorithm>
#include <cmath>
#include <limits>

#include "chargenav/core/error.hpp"
#include "chargenav/grid/fields.hpp"
#include "chargenav/grid/map_io.hpp"
#include "common.hpp"

namespace chargenav::python {

namespace {

/// A view (height, width) of a padded per-cell buffer (GridMap::index layout: one border
/// cell on every side, row stride = width + 2), row 0 at the bottom.
template <class T>
py::array interior_view(const T* padded, int width, int height, py::handle owner) {
  const auto stride = static_cast<std::size_t>(width) + 2;
  const auto* first = padded + stride + 1;  // cell (0, 0)
  return view(first, static_cast<std::size_t>(height), static_cast<std::size_t>(width), stride, owner);
}

/// Shape-checked occupancy from a 2-D bool or integer array: nonzero = blocked.
LoadedMap from_numpy(const py::array& occupied, double resolution, py::handle origin, bool image_order) {
  if (occupied.ndim() != 2)
    throw py::value_error("GridMap.from_numpy: expected a 2-D array (rows, columns), got " +
                          std::to_string(occupied.ndim()) + " dimensions");
  const char kind = occupied.dtype().kind();
  if (kind != 'b' && kind != 'u' && kind != 'i')
    throw py::value_error(std::string("GridMap.from_numpy: expected a bool or integer array (nonzero = obstacle), "
                                      "got dtype ") +
                          std::string(py::str(occupied.dtype())));
  const auto h = occupied.shape(0), w = occupied.shape(1);
  if (h > std::numeric_limits<int>::max() || w > std::numeric_limits<int>::max())
    throw py::value_error("GridMap.from_numpy: the array is too large for a grid");
  // NB: one conversion to uint8 (0/1) in C order, whatever the input's dtype and strides.
  auto u8 = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(
      occupied.attr("astype")(py::dtype("bool")));
  const Vec2 o = to_vec2(origin, "origin");
  LoadedMap m;
  m.grid = GridMap(static_cast<int>(w), static_cast<int>(h), resolution, o);
  m.source = "<numpy>";
  auto r = u8.unchecked<2>();
  for (py::ssize_t row = 0; row < h; ++row) {
    const int y = image_order ? static_cast<int>(h - 1 - row) : static_cast<int>(row);
    for (py::ssize_t x = 0; x < w; ++x)
      if (r(row, x) != 0) m.grid.set_blocked(Cell{static_cast<int>(x), y});
  }
  return m;
}

py::array to_numpy(const LoadedMap& m, bool image_order, const std::string& dtype) {
  if (dtype != "bool" && dtype != "uint8")
    throw py::value_error("GridMap.to_numpy: dtype must be 'bool' or 'uint8', got '" + dtype + "'");
  const int w = m.grid.width(), h = m.grid.height();
  py::array_t<std::uint8_t> a({static_cast<py::ssize_t>(h), static_cast<py::ssize_t>(w)});
  auto r = a.mutable_unchecked<2>();
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* row = m.grid.occupancy() + m.grid.index(Cell{0, y});
    const py::ssize_t out = image_order ? h - 1 - y : y;
    for (int x = 0; x < w; ++x) r(out, x) = row[x];
  }
  return dtype == "bool" ? py::array(a.attr("astype")(py::dtype("bool"))) : py::array(a);
}

std::optional<py::tuple> cell_tuple(const std::optional<Cell>& c) {
  if (!c) return std::nullopt;
  return py::make_tuple(c->x, c->y);
}

FieldMethod parse_method(const std::string& s) {
  if (s == "automatic") return FieldMethod::automatic;
  if (s == "direct") return FieldMethod::direct;
  if (s == "fft") return FieldMethod::fft;
  throw InvalidInput("method: expected 'automatic', 'direct' or 'fft', got '" + s + "'");
}

ObScaling parse_scaling(const std::string& s) {
  if (s == "per_cell") return ObScaling::per_cell;
  if (s == "area_fraction") return ObScaling::area_fraction;
  throw InvalidInput("scaling: expected 'per_cell' or 'area_fraction', got '" + s + "'");
}

std::uintptr_t address(const void* p) { return reinterpret_cast<std::uintptr_t>(p); }

}  // namespace

void bind_grid(py::module_& m) {
  py::class_<LoadedMap> gm(m, "GridMap", R"doc(
An occupancy grid, row 0 at the bottom (world y grows with the row), with the start and
goal cells its file marks (text grids, the paper maps), if any.

Cell (x, y) covers [origin_x + x*res, origin_x + (x+1)*res) x [origin_y + y*res, ...).
Immutable: build one with load_map() or GridMap.from_numpy(). Planners, fields and
controllers share it read-only (so it can be used from several threads at once).
)doc");
  gm.def_static("from_numpy", &from_numpy, py::arg("occupied"), py::arg("resolution") = 1.0,
                py::arg("origin") = py::make_tuple(0.0, 0.0), py::arg("image_order") = false,
                R"doc(
A map from a 2-D bool or integer array (nonzero = obstacle) of shape (height, width).

resolution: metres per cell; origin: world (x, y) of the corner of cell (0, 0).
image_order=False (default): array row 0 is grid row 0, the *bottom* of the world
(numpy's natural order for y-up data, e.g. matplotlib with origin='lower').
image_order=True: array row 0 is the *top* row (an image, a PGM, a MovingAI file).
Raises ValueError for a bad shape or dtype, a non-positive resolution, a bad origin.
)doc");
  gm.def("to_numpy", &to_numpy, py::arg("image_order") = false, py::arg("dtype") = "bool",
         "The occupancy as a new (height, width) array of `dtype` 'bool' or 'uint8' (1 = obstacle); "
         "row 0 is the bottom row unless image_order=True. from_numpy(to_numpy()) gives the map back.");
  gm.def(
      "occupancy_view",
      [](py::object self) {
        const auto& lm = self.cast<const LoadedMap&>();
        return interior_view(lm.grid.occupancy(), lm.grid.width(), lm.grid.height(), self);
      },
      "A read-only (height, width) uint8 view of the map's own occupancy buffer (1 = obstacle, row 0 at the "
      "bottom): no copy; it keeps the map alive.");
  gm.def_property_readonly("width", [](const LoadedMap& lm) { return lm.grid.width(); }, "Columns.");
  gm.def_property_readonly("height", [](const LoadedMap& lm) { return lm.grid.height(); }, "Rows.");
  gm.def_property_readonly(
      "shape", [](const LoadedMap& lm) { return py::make_tuple(lm.grid.height(), lm.grid.width()); },
      "(height, width), the shape of to_numpy() and of the fields' arrays.");
  gm.def_property_readonly("resolution", [](const LoadedMap& lm) { return lm.grid.resolution(); }, "Metres per cell.");
  gm.def_property_readonly(
      "origin", [](const LoadedMap& lm) { return py::make_tuple(lm.grid.origin().x, lm.grid.origin().y); },
      "World (x, y) of the corner of cell (0, 0), metres.");
  gm.def_property_readonly(
      "extent",
      [](const LoadedMap& lm) {
        const auto& g = lm.grid;
        return py::make_tuple(g.origin().x, g.origin().x + g.width() * g.resolution(), g.origin().y,
                              g.origin().y + g.height() * g.resolution());
      },
      "(x_min, x_max, y_min, y_max) in metres: matplotlib's imshow(extent=..., origin='lower').");
  gm.def_property_readonly("start", [](const LoadedMap& lm) { return cell_tuple(lm.start); },
                           "The start cell (x, y) the file marks (S), or None.");
  gm.def_property_readonly("goal", [](const LoadedMap& lm) { return cell_tuple(lm.goal); },
                           "The goal cell (x, y) the file marks (G), or None.");
  gm.def_property_readonly("source", [](const LoadedMap& lm) { return lm.source; }, "The file it was read from.");
  gm.def_property_readonly("obstacle_ratio", [](const LoadedMap& lm) { return lm.grid.obstacle_ratio(); },
                           "Share of cells that are obstacles, in [0, 1].");
  gm.def_property_readonly("obstacle_count", [](const LoadedMap& lm) { return lm.grid.obstacle_count(); });
  gm.def_property_readonly("fingerprint", [](const LoadedMap& lm) { return lm.grid.fingerprint(); },
                           "A 64-bit hash of the size, resolution, origin and every cell.");
  gm.def(
      "blocked", [](const LoadedMap& lm, int x, int y) { return lm.grid.blocked(Cell{x, y}); }, py::arg("x"),
      py::arg("y"), "True for an obstacle cell and for every cell outside the map.");
  gm.def(
      "cell_center",
      [](const LoadedMap& lm, int x, int y) {
        const Vec2 c = lm.grid.cell_center(Cell{x, y});
        return py::make_tuple(c.x, c.y);
      },
      py::arg("x"), py::arg("y"), "World (x, y) of the centre of cell (x, y).");
  gm.def(
      "world_to_cell",
      [](const LoadedMap& lm, double x, double y) {
        const Cell c = lm.grid.world_to_cell(Vec2{x, y});
        return py::make_tuple(c.x, c.y);
      },
      py::arg("x"), py::arg("y"), "The cell containing world point (x, y) (may lie outside the map).");
  gm.def("__eq__", [](const LoadedMap& a, const LoadedMap& b) { return a.grid == b.grid; });
  gm.def("__repr__", [](const LoadedMap& lm) {
    const auto& g = lm.grid;
    return "GridMap(" + std::to_string(g.width()) + "x" + std::to_string(g.height()) + " cells of " +
           fmt(g.resolution()) + " m, origin (" + fmt(g.origin().x) + ", " + fmt(g.origin().y) + "), " +
           fmt(100.0 * g.obstacle_ratio()) + " % obstacles, source '" + lm.source + "')";
  });

  m.def(
      "load_map",
      [](const std::string& path, const std::string& unknown, double npy_resolution, double movingai_resolution,
         std::size_t max_cells, std::size_t max_file_bytes) {
        MapLoadOptions o;
        if (unknown != "blocked" && unknown != "free")
          throw InvalidInput("unknown: expected 'blocked' or 'free', got '" + unknown + "'");
        o.unknown = unknown == "free" ? UnknownCells::free : UnknownCells::blocked;
        o.npy_resolution_m = npy_resolution;
        o.movingai_resolution_m = movingai_resolution;
        o.max_cells = max_cells;
        o.max_file_bytes = max_file_bytes;
        py::gil_scoped_release nogil;
        return load_map(path, o);
      },
      py::arg("path"), py::arg("unknown") = "blocked", py::arg("npy_resolution") = MapLoadOptions{}.npy_resolution_m,
      py::arg("movingai_resolution") = MapLoadOptions{}.movingai_resolution_m,
      py::arg("max_cells") = MapLoadOptions::kDefaultMaxCells,
      py::arg("max_file_bytes") = MapLoadOptions::kDefaultMaxFileBytes,
      R"doc(
Reads a map by its extension: MovingAI .map, ROS map_server .yaml (+ its PGM), BARN .npy,
chargenav's text grid .txt/.grid (docs/formats.md). Rows are flipped so that row 0 is the
bottom of the world.

unknown: ROS maps' unknown cells are 'blocked' (default) or 'free'.
npy_resolution, movingai_resolution: metres per cell of formats that carry none.
max_cells, max_file_bytes: size limits checked before anything is allocated.
Raises FileNotFoundError for a missing file, chargenav.ParseError (a ValueError) with the
library's 'FILE:LINE: ...' message for a file that cannot be parsed.
)doc");

  // --- fields ---
  py::class_<DistanceField> df(m, "DistanceField", R"doc(
Exact clearance of every cell centre (m): the distance to the nearest point of any
obstacle cell's square; 0 in obstacle cells; +inf everywhere on a map without obstacles
(docs/fields.md). `values` is a read-only (height, width) float64 view of the field's own
buffer (no copy), row 0 at the bottom; np.flipud(values) is the image-order view.
)doc");
  df.def_property_readonly(
      "values",
      [](py::object self) {
        const auto& f = self.cast<const DistanceField&>();
        const int w = f.stride() - 2;
        const int h = w > 0 ? static_cast<int>(f.values().size() / static_cast<std::size_t>(f.stride())) - 2 : 0;
        return interior_view(f.values().data(), w, h, self);
      },
      "Read-only (height, width) float64 view, metres.");
  df.def_property_readonly(
      "padded",
      [](py::object self) {
        const auto& f = self.cast<const DistanceField&>();
        return view(f.values().data(), f.values().size() / static_cast<std::size_t>(f.stride()),
                    static_cast<std::size_t>(f.stride()), static_cast<std::size_t>(f.stride()), self);
      },
      "The whole padded buffer (height + 2, width + 2), border entries 0, as the library stores it.");
  df.def_property_readonly("has_obstacles", &DistanceField::has_obstacles);
  df.def_property_readonly(
      "data_address", [](const DistanceField& f) { return address(f.values().data()); },
      "Address of the library's buffer (for checking that `padded` is a view: "
      "padded.__array_interface__['data'][0] equals it).");
  df.def("__repr__", [](const DistanceField& f) {
    return "DistanceField(" + std::to_string(f.stride() - 2) + " columns, has_obstacles=" +
           (f.has_obstacles() ? "True" : "False") + ")";
  });
  m.def(
      "distance_field",
      [](const LoadedMap& lm) {
        py::gil_scoped_release nogil;
        return DistanceField::compute(lm.grid);
      },
      py::arg("map"), "The exact DistanceField of `map` (O(W*H); the GIL is released).");

  py::class_<ObstacleInfluence> ob(m, "ObstacleInfluence", R"doc(
The obstacle influence Ob of SPEC Eq. 3 (docs/fields.md): `values` is a read-only
(height, width) float64 view of the library's buffer (no copy), row 0 at the bottom.
)doc");
  ob.def_property_readonly("values", [](py::object self) {
    const auto& f = self.cast<const ObstacleInfluence&>();
    const int w = f.stride() - 2;
    const int h = w > 0 ? static_cast<int>(f.size() / static_cast<std::size_t>(f.stride())) - 2 : 0;
    return interior_view(f.values().data(), w, h, self);
  });
  ob.def_property_readonly("data_address", [](const ObstacleInfluence& f) { return address(f.values().data()); });
  ob.def_property_readonly("truncation_radius_m",
                           [](const ObstacleInfluence& f) { return f.options().truncation_radius_m; });
  ob.def("__repr__", [](const ObstacleInfluence& f) {
    return "ObstacleInfluence(truncation_radius_m=" + fmt(f.options().truncation_radius_m) + ", scaling='" +
           (f.options().scaling == ObScaling::per_cell ? "per_cell" : "area_fraction") + "')";
  });
  m.def(
      "obstacle_influence",
      [](const LoadedMap& lm, double truncation_radius_m, const std::string& method, const std::string& scaling,
         bool outside_is_obstacle) {
        ObstacleInfluenceOptions o;
        o.truncation_radius_m = truncation_radius_m;
        o.method = parse_method(method);
        o.scaling = parse_scaling(scaling);
        o.outside_is_obstacle = outside_is_obstacle;
        py::gil_scoped_release nogil;
        return ObstacleInfluence::compute(lm.grid, o);
      },
      py::arg("map"), py::arg("truncation_radius_m") = 0.0, py::arg("method") = "automatic",
      py::arg("scaling") = "per_cell", py::arg("outside_is_obstacle") = false,
      R"doc(
Ob of SPEC Eq. 3. Defaults: the literal Eq. 3 (every obstacle cell adds 1/(1+d), d in m).
truncation_radius_m > 0: only obstacles within it; scaling='area_fraction': the
physical-units reading in [0, 1] (needs a radius); outside_is_obstacle: the map edge
repels like a wall (needs a radius). method: 'automatic', 'direct' or 'fft'.
The improved planner's defaults: truncation_radius_m=1.5, scaling='area_fraction',
outside_is_obstacle=True. Raises ValueError for bad options; the GIL is released.
)doc");

  py::class_<ObstacleDensity> od(m, "ObstacleDensity", R"doc(
The local obstacle density E of SPEC Eq. 7 for a radius r (docs/fields.md). The library
stores the exact integer counts N_obs: `counts` is a read-only (height, width) uint32
view of that buffer (no copy); `values` = counts * scale (E as float64) is computed, so
it is a new array.
)doc");
  od.def_property_readonly("counts", [](py::object self) {
    const auto& f = self.cast<const ObstacleDensity&>();
    const int w = f.stride() - 2;
    const int h = w > 0 ? static_cast<int>(f.size() / static_cast<std::size_t>(f.stride())) - 2 : 0;
    return interior_view(f.counts().data(), w, h, self);
  });
  od.def_property_readonly("values", [](const ObstacleDensity& f) {
    const int w = f.stride() - 2;
    const int h = w > 0 ? static_cast<int>(f.size() / static_cast<std::size_t>(f.stride())) - 2 : 0;
    py::array_t<double> a({static_cast<py::ssize_t>(std::max(h, 0)), static_cast<py::ssize_t>(std::max(w, 0))});
    auto r = a.mutable_unchecked<2>();
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) r(y, x) = f.at(Cell{x, y});
    return a;
  });
  od.def_property_readonly("scale", &ObstacleDensity::scale, "res^2 / (pi r^2): E = N_obs * scale.");
  od.def_property_readonly("radius_m", &ObstacleDensity::radius_m);
  od.def_property_readonly("data_address", [](const ObstacleDensity& f) { return address(f.counts().data()); });
  od.def("__repr__",
         [](const ObstacleDensity& f) { return "ObstacleDensity(radius_m=" + fmt(f.radius_m()) + ")"; });
  m.def(
      "obstacle_density",
      [](const LoadedMap& lm, double radius_m, const std::string& method, bool outside_is_obstacle) {
        DensityOptions o;
        o.radius_m = radius_m;
        o.method = parse_method(method);
        o.outside_is_obstacle = outside_is_obstacle;
        py::gil_scoped_release nogil;
        return ObstacleDensity::compute(lm.grid, o);
      },
      py::arg("map"), py::arg("radius_m"), py::arg("method") = "automatic", py::arg("outside_is_obstacle") = false,
      "E of SPEC Eq. 7 for radius r = radius_m (> 0, finite); ValueError otherwise. The GIL is released.");
}

}  // namespace chargenav::python
