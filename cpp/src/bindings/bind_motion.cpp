// Motion bindings: trapezoidal straight-line flights and polynomial trajectories.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "windres/motion/straight_line_motion.hpp"
#include "windres/motion/waypoint_path.hpp"

namespace py = pybind11;

namespace windres::bindings {

void bind_motion(py::module_& m) {
  py::class_<PolynomialTrajectory>(m, "PolynomialTrajectory", "Piecewise polynomial (degree <= 7, ascending powers)")
      .def(py::init([](const std::vector<std::pair<double, Eigen::Matrix<double, 4, 8>>>& pieces,
                       const Eigen::Vector3d& hold) {
             std::vector<PolynomialPiece> ps;
             for (const auto& [duration, coeffs] : pieces) ps.push_back(PolynomialPiece{duration, coeffs});
             return PolynomialTrajectory(std::move(ps), hold);
           }),
           py::arg("pieces"), py::arg("hold"))
      .def_property_readonly("duration", &PolynomialTrajectory::duration)
      .def_property_readonly("pieces",
                             [](const PolynomialTrajectory& t) {
                               std::vector<std::pair<double, Eigen::Matrix<double, 4, 8>>> out;
                               for (const auto& p : t.pieces()) out.emplace_back(p.duration, p.coeffs);
                               return out;
                             })
      .def("position", &PolynomialTrajectory::position, py::arg("t"))
      .def("velocity", &PolynomialTrajectory::velocity, py::arg("t"))
      .def("acceleration", &PolynomialTrajectory::acceleration, py::arg("t"));

  py::class_<StraightLineMotion>(m, "StraightLineMotion",
                                 "Rest-to-rest straight-line flight within the limits (trapezoidal)")
      .def(py::init<const Eigen::Vector3d&, const Eigen::Vector3d&, const MotionLimits&>(), py::arg("start"),
           py::arg("goal"), py::arg("limits"))
      .def_property_readonly("start", &StraightLineMotion::start)
      .def_property_readonly("goal", &StraightLineMotion::goal)
      .def_property_readonly("duration", &StraightLineMotion::duration)
      .def_property_readonly("length", &StraightLineMotion::length)
      .def_property_readonly("peak_speed", [](const StraightLineMotion& s) { return s.profile().peak_speed(); })
      .def("position", &StraightLineMotion::position, py::arg("t"))
      .def("velocity", &StraightLineMotion::velocity, py::arg("t"))
      .def("to_polynomial", &StraightLineMotion::to_polynomial);

  py::class_<WaypointPath>(m, "WaypointPath", "Rest-to-rest straight segments through waypoints, with holds")
      .def(py::init<const std::vector<Eigen::Vector3d>&, const MotionLimits&, const std::vector<double>&>(),
           py::arg("waypoints"), py::arg("limits"), py::arg("holds") = std::vector<double>{})
      .def_static("step_aligned", &WaypointPath::step_aligned, py::arg("waypoints"), py::arg("limits"), py::arg("step"),
                  "The path holding at each inner waypoint until the next multiple of step")
      .def("aligned_to", &WaypointPath::aligned_to, py::arg("step"))
      .def_property_readonly("waypoints", &WaypointPath::waypoints)
      .def_property_readonly("holds", &WaypointPath::holds)
      .def_property_readonly("duration", &WaypointPath::duration)
      .def_property_readonly("segments", &WaypointPath::segments)
      .def("position", &WaypointPath::position, py::arg("t"))
      .def("to_polynomial", &WaypointPath::to_polynomial);

  m.def(
      "straight_line_durations",
      [](const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>& starts,
         const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>& goals,
         const MotionLimits& limits) {
        if (starts.rows() != goals.rows()) throw std::invalid_argument("starts and goals need the same number of rows");
        Eigen::VectorXd out(starts.rows());
        for (Eigen::Index i = 0; i < starts.rows(); ++i)
          out[i] = StraightLineMotion(starts.row(i).transpose(), goals.row(i).transpose(), limits).duration();
        return out;
      },
      py::arg("starts"), py::arg("goals"), py::arg("limits"), "|Traj_i| for every start/goal row");
}

}  // namespace windres::bindings
