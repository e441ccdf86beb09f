// Reservation grid bindings: grid spec, footprints, reservations, validation reports.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "windres/grid/compatibility.hpp"
#include "windres/grid/continuous_validation.hpp"
#include "windres/grid/plan_validation.hpp"
#include "windres/grid/reservation_grid.hpp"

namespace py = pybind11;

namespace windres::bindings {

namespace {

template <class Grid>
void bind_reservation_grid(py::module_& m, const char* name) {
  py::class_<Grid>(m, name, "Space-time reservation grid (paper Sec. V); tiles are (OctoMap cell, step)")
      .def(py::init<const GridSpec&>(), py::arg("grid"))
      .def(
          "reserve",
          [](Grid& g, const Eigen::Vector3d& point, std::int64_t first, std::int64_t last, int drone,
             ReservationKind kind) {
            if (last < first) throw std::invalid_argument("reserve: last step must be >= first step");
            return g.reserve(g.grid().key_of(point), first, last, drone, kind);
          },
          py::arg("point"), py::arg("first"), py::arg("last"), py::arg("drone"), py::arg("kind"),
          "Reserve the tiles (cell containing point, step) for step in [first, last]")
      .def_property_readonly("cell_count", &Grid::cell_count)
      .def_property_readonly_static("backend", [](py::object) { return std::string(Grid::backend()); });
}

py::dict runs_to_numpy(const GridSpec& grid, const std::vector<StepRun>& runs) {
  py::array_t<double> centres({static_cast<py::ssize_t>(runs.size()), static_cast<py::ssize_t>(3)});
  py::array_t<std::int64_t> first(static_cast<py::ssize_t>(runs.size())), last(static_cast<py::ssize_t>(runs.size()));
  auto c = centres.mutable_unchecked<2>();
  auto f = first.mutable_unchecked<1>();
  auto l = last.mutable_unchecked<1>();
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const Eigen::Vector3d p = grid.cell_center(unpack(runs[i].cell));
    for (int a = 0; a < 3; ++a) c(i, a) = p[a];
    f(i) = runs[i].first;
    l(i) = runs[i].last;
  }
  py::dict d;
  d["centres"] = centres;
  d["first"] = first;
  d["last"] = last;
  return d;
}

}  // namespace

void bind_grid(py::module_& m) {
  py::class_<GridSpec>(m, "GridSpec", "Reservation grid resolution: cell size (m) and time step (s)")
      .def(py::init<double, double>(), py::arg("cell"), py::arg("dt"))
      .def_property_readonly("cell", &GridSpec::cell_size)
      .def_property_readonly("dt", &GridSpec::step)
      .def(
          "cell_center", [](const GridSpec& g, const Eigen::Vector3d& p) { return g.cell_center(g.key_of(p)); },
          py::arg("point"))
      .def(
          "key",
          [](const GridSpec& g, const Eigen::Vector3d& p) {
            const auto k = g.key_of(p);
            return std::array<unsigned, 3>{k[0], k[1], k[2]};
          },
          py::arg("point"), "OctoMap key (OcTreeKey) of the cell containing point");

  py::enum_<BufferKind>(m, "BufferKind").value("SAFETY", BufferKind::Safety).value("WIND", BufferKind::Wind);
  py::enum_<Compatibility>(m, "Compatibility")
      .value("PARTIAL", Compatibility::Partial)
      .value("FULL", Compatibility::Full);
  py::enum_<ReservationKind>(m, "ReservationKind")
      .value("EXCLUSIVE", ReservationKind::Exclusive)
      .value("NON_EXCLUSIVE", ReservationKind::NonExclusive)
      .value("WIND_RECORD", ReservationKind::WindRecord);
  py::enum_<ReservationStatus>(m, "ReservationStatus")
      .value("OK", ReservationStatus::Ok)
      .value("CONFLICT", ReservationStatus::Conflict)
      .value("WIND_ENTRY", ReservationStatus::WindEntry);

  py::class_<ReservationResult>(m, "ReservationResult")
      .def_readonly("status", &ReservationResult::status)
      .def_readonly("other", &ReservationResult::other)
      .def_readonly("step", &ReservationResult::step)
      .def_readonly("other_kind", &ReservationResult::other_kind)
      .def_readonly("entering", &ReservationResult::entering)
      .def("__repr__", [](const ReservationResult& r) {
        static const char* names[] = {"ok", "conflict", "wind entry"};
        return std::string("ReservationResult(") + names[static_cast<int>(r.status)] +
               ", other=" + std::to_string(r.other) + ", step=" + std::to_string(r.step) + ")";
      });

  bind_reservation_grid<ReservationGrid>(m, "ReservationGrid");
  bind_reservation_grid<OctreeReservationGrid>(m, "OctreeReservationGrid");

  py::class_<Footprint>(m, "Footprint", "Safety and wind footprints of one flight (runs of steps per cell)")
      .def_readonly("flight_steps", &Footprint::flight_steps)
      .def_property_readonly_static("BEFORE_START", [](py::object) { return StepRun::kBeforeStart; })
      .def_property_readonly_static("AFTER_ARRIVAL", [](py::object) { return StepRun::kAfterArrival; })
      .def(
          "runs", [](const Footprint& f, const GridSpec& g, BufferKind k) { return runs_to_numpy(g, f.runs(k)); },
          py::arg("grid"), py::arg("kind"), "dict of numpy arrays: centres (k,3), first (k,), last (k,)")
      .def_property_readonly("safety_run_count", [](const Footprint& f) { return f.safety.size(); })
      .def_property_readonly("wind_run_count", [](const Footprint& f) { return f.wind.size(); });

  m.def("compute_footprint", &compute_footprint, py::arg("profile"), py::arg("motion"), py::arg("grid"),
        py::arg("with_wind") = true, py::call_guard<py::gil_scoped_release>());
  m.def("swept_cylinder_overlaps_box", &swept_cylinder_overlaps_box, py::arg("a"), py::arg("b"), py::arg("radius"),
        py::arg("z_low"), py::arg("z_high"), py::arg("box_min"), py::arg("box_max"));

  py::class_<Violation>(m, "Violation")
      .def_readonly("drone_a", &Violation::drone_a)
      .def_readonly("drone_b", &Violation::drone_b)
      .def_readonly("time", &Violation::time)
      .def_readonly("place", &Violation::place)
      .def_readonly("wind", &Violation::wind)
      .def("__repr__", [](const Violation& v) {
        return std::string(v.wind ? "WindViolation" : "SafetyViolation") + "(drones " + std::to_string(v.drone_a) +
               ", " + std::to_string(v.drone_b) + ", t=" + std::to_string(v.time) + ")";
      });
  py::class_<ValidationReport>(m, "ValidationReport")
      .def_readonly("valid", &ValidationReport::valid)
      .def_readonly("mode", &ValidationReport::mode)
      .def_readonly("violations", &ValidationReport::violations)
      .def_readonly("wind_entries", &ValidationReport::wind_entries)
      .def_readonly("unconfirmed", &ValidationReport::unconfirmed)
      .def_readonly("reservations", &ValidationReport::reservations)
      .def_readonly("cells", &ValidationReport::cells);

  m.def("validate_continuous", &validate_continuous, py::arg("profile"), py::arg("trajectories"),
        py::arg("start_times"), py::arg("sample_dt"), py::arg("mode"), py::arg("report_wind_entries") = true,
        py::arg("threads") = 0, py::call_guard<py::gil_scoped_release>(),
        "Sample every trajectory every sample_dt seconds and test the buffers' exact geometry");

  py::class_<BufferShape>(m, "BufferShape", "A buffer at one instant (exact geometry; FCL for wind shapes)")
      .def_static("safety", &BufferShape::safety, py::arg("profile"), py::arg("position"), py::arg("velocity"),
                  py::arg("sides") = 32)
      .def_static("wind", &BufferShape::wind, py::arg("profile"), py::arg("position"), py::arg("velocity"),
                  py::arg("sides") = 32)
      .def("overlaps", &BufferShape::overlaps, py::arg("other"));
}

}  // namespace windres::bindings
