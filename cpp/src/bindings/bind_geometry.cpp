// Geometry bindings: shapes, stopping distances, wind readings, DroneProfile.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "windres/geometry/drone_profile.hpp"

namespace py = pybind11;

namespace windres::bindings {

void bind_geometry(py::module_& m) {
  py::class_<Frustum>(m, "Frustum",
                      "Vertical frustum relative to the drone centre (z up); a cylinder when r_top == r_bottom")
      .def(py::init([](double z_bottom, double z_top, double r_bottom, double r_top) {
             return Frustum{z_bottom, z_top, r_bottom, r_top};
           }),
           py::arg("z_bottom"), py::arg("z_top"), py::arg("r_bottom"), py::arg("r_top"))
      .def_readonly("z_bottom", &Frustum::z_bottom)
      .def_readonly("z_top", &Frustum::z_top)
      .def_readonly("r_bottom", &Frustum::r_bottom)
      .def_readonly("r_top", &Frustum::r_top)
      .def("__repr__", [](const Frustum& f) {
        return "Frustum(z=[" + std::to_string(f.z_bottom) + ", " + std::to_string(f.z_top) +
               "], r_bottom=" + std::to_string(f.r_bottom) + ", r_top=" + std::to_string(f.r_top) + ")";
      });

  py::class_<VerticalSolid>(m, "VerticalSolid", "Union of vertical frusta on the drone's axis (safety or wind shape)")
      .def(py::init<std::vector<Frustum>>(), py::arg("parts"))
      .def_property_readonly("parts", &VerticalSolid::parts)
      .def("contains", &VerticalSolid::contains, py::arg("local_point"))
      .def("radius_at", &VerticalSolid::radius_at, py::arg("z"))
      .def("scaled", &VerticalSolid::scaled, py::arg("factor"))
      .def("is_star_shaped_about_centre", &VerticalSolid::is_star_shaped_about_centre)
      .def_property_readonly("z_min", &VerticalSolid::z_min)
      .def_property_readonly("z_max", &VerticalSolid::z_max)
      .def_property_readonly("max_radius", &VerticalSolid::max_radius)
      .def_property_readonly("volume", &VerticalSolid::volume);

  py::class_<StoppingDistanceTable>(m, "StoppingDistanceTable",
                                    "Measured stopping distance s(speed, elevation), paper Fig. 3")
      .def(py::init<std::vector<double>, std::vector<double>, std::vector<std::vector<double>>>(), py::arg("speeds"),
           py::arg("elevations"), py::arg("distances"))
      .def("__call__", &StoppingDistanceTable::operator(), py::arg("speed"), py::arg("elevation"))
      .def_property_readonly("speeds", &StoppingDistanceTable::speeds)
      .def_property_readonly("elevations", &StoppingDistanceTable::elevations)
      .def_property_readonly("distances", &StoppingDistanceTable::distances);

  py::class_<WindReadings>(m, "WindReadings",
                           "Max wind speeds on an (height, radius) grid around a hovering drone, paper Fig. 4")
      .def(
          py::init([](std::vector<double> heights, std::vector<double> radii, std::vector<std::vector<double>> speeds) {
            WindReadings w{std::move(heights), std::move(radii), std::move(speeds)};
            w.check();
            return w;
          }),
          py::arg("heights"), py::arg("radii"), py::arg("speeds"))
      .def_readonly("heights", &WindReadings::heights)
      .def_readonly("radii", &WindReadings::radii)
      .def_readonly("speeds", &WindReadings::speeds);

  m.def("fit_wind_shape", &fit_wind_shape, py::arg("readings"), py::arg("threshold"),
        "Smallest star-shaped cylinder + cone union containing every reading above the threshold");

  py::class_<MotionLimits>(m, "MotionLimits")
      .def(py::init([](double vh, double vv, double ah, double av) {
             MotionLimits l{vh, vv, ah, av};
             l.check();
             return l;
           }),
           py::arg("v_horizontal"), py::arg("v_vertical"), py::arg("a_horizontal"), py::arg("a_vertical"))
      .def_readonly("v_horizontal", &MotionLimits::v_horizontal)
      .def_readonly("v_vertical", &MotionLimits::v_vertical)
      .def_readonly("a_horizontal", &MotionLimits::a_horizontal)
      .def_readonly("a_vertical", &MotionLimits::a_vertical);

  py::class_<RotorGeometry>(m, "RotorGeometry")
      .def(py::init([](double mass, int count, double radius, double arm) {
             RotorGeometry r{mass, count, radius, arm};
             r.check();
             return r;
           }),
           py::arg("mass"), py::arg("rotor_count"), py::arg("rotor_radius"), py::arg("arm_length"))
      .def_readonly("mass", &RotorGeometry::mass)
      .def_readonly("rotor_count", &RotorGeometry::rotor_count)
      .def_readonly("rotor_radius", &RotorGeometry::rotor_radius)
      .def_readonly("arm_length", &RotorGeometry::arm_length);

  py::class_<DroneProfile>(m, "DroneProfile",
                           "A drone type: size, limits, stopping distances, wind field and buffers (paper Sec. IV)")
      .def(py::init<std::string, double, double, double, double, MotionLimits, RotorGeometry, StoppingDistanceTable,
                    WindReadings, double, double>(),
           py::arg("name"), py::arg("body_radius"), py::arg("body_height"), py::arg("safety_radius"),
           py::arg("safety_height"), py::arg("limits"), py::arg("rotor"), py::arg("stopping"), py::arg("wind_readings"),
           py::arg("wind_threshold"), py::arg("wind_growth_per_speed"))
      .def_property_readonly("name", &DroneProfile::name)
      .def_property_readonly("body_radius", &DroneProfile::body_radius)
      .def_property_readonly("body_height", &DroneProfile::body_height)
      .def_property_readonly("safety_radius", &DroneProfile::safety_radius)
      .def_property_readonly("safety_height", &DroneProfile::safety_height)
      .def_property_readonly("limits", &DroneProfile::limits)
      .def_property_readonly("rotor", &DroneProfile::rotor)
      .def_property_readonly("stopping", &DroneProfile::stopping)
      .def_property_readonly("wind_readings", &DroneProfile::wind_readings)
      .def_property_readonly("wind_threshold", &DroneProfile::wind_threshold)
      .def_property_readonly("wind_growth_per_speed", &DroneProfile::wind_growth_per_speed)
      .def_property_readonly("safety_shape", &DroneProfile::safety_shape)
      .def_property_readonly("hover_wind_shape", &DroneProfile::hover_wind_shape)
      .def("wind_shape", &DroneProfile::wind_shape, py::arg("speed"))
      .def("wind_scale", &DroneProfile::wind_scale, py::arg("speed"))
      .def("stopping_distance", py::overload_cast<const Eigen::Vector3d&>(&DroneProfile::stopping_distance, py::const_),
           py::arg("velocity"))
      .def(
          "stopping_distances",
          [](const DroneProfile& profile,
             const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>& velocities) {
            Eigen::VectorXd out(velocities.rows());
            for (Eigen::Index k = 0; k < velocities.rows(); ++k)
              out[k] = profile.stopping_distance(Eigen::Vector3d(velocities.row(k).transpose()));
            return out;
          },
          py::arg("velocities"), "stopping_distance of each row of an (N, 3) array of velocities");
}

}  // namespace windres::bindings
