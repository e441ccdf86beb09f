// Simulator bindings (issue 3): drone parameters, downwash model, configuration, runs.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cstring>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>

#include "bindings.hpp"
#include "windres/sim/controllers.hpp"
#include "windres/sim/downwash_model.hpp"
#include "windres/sim/plan_follower.hpp"
#include "windres/sim/reference_follower.hpp"
#include "windres/sim/simulator.hpp"
#include "windres/sim/simulator.hpp"

namespace py = pybind11;

namespace windres::bindings {

namespace {

using Rows3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

std::vector<Eigen::Vector3d> to_points(const Eigen::Ref<const Rows3>& m) {
  std::vector<Eigen::Vector3d> out(m.rows());
  for (Eigen::Index i = 0; i < m.rows(); ++i) out[i] = m.row(i).transpose();
  return out;
}

py::array_t<double> frames(const sim::RunResult::Buffer& flat, size_t count, int n) {
  py::array_t<double> out({count, static_cast<size_t>(n), static_cast<size_t>(3)});
  if (!flat.empty()) std::memcpy(out.mutable_data(), flat.data(), flat.size() * sizeof(double));
  return out;
}

// {drone index: (T, 3) positions} sampled every dt from t = 0 -> per-drone scripted trajectories.
std::vector<sim::SampledTrajectory> scripted_from(
    const std::map<int, py::array_t<double, py::array::c_style | py::array::forcecast>>& scripted, double dt,
    size_t n) {
  std::vector<sim::SampledTrajectory> out;
  if (scripted.empty()) return out;
  out.resize(n);
  for (const auto& [i, arr] : scripted) {
    if (i < 0 || static_cast<size_t>(i) >= n)
      throw std::invalid_argument("scripted drone " + std::to_string(i) + " does not exist (" + std::to_string(n) +
                                  " drones)");
    if (arr.ndim() != 2 || arr.shape(1) != 3 || arr.shape(0) < 1)
      throw std::invalid_argument("scripted drone " + std::to_string(i) + ": positions must have shape (T, 3)");
    auto a = arr.unchecked<2>();
    std::vector<Eigen::Vector3d> pts(arr.shape(0));
    for (py::ssize_t k = 0; k < arr.shape(0); ++k) pts[k] = Eigen::Vector3d(a(k, 0), a(k, 1), a(k, 2));
    out[i] = sim::SampledTrajectory(0.0, dt, pts);
  }
  return out;
}

sim::RunResult run_references(const sim::DroneParams& drone,
                              py::array_t<double, py::array::c_style | py::array::forcecast> refs, double ref_dt,
                              std::vector<int> scripted_mask, const sim::SimConfig& config) {
  if (refs.ndim() != 3 || refs.shape(2) != 3) throw std::invalid_argument("references must have shape (T, n, 3)");
  const size_t T = refs.shape(0), n = refs.shape(1);
  if (T < 1) throw std::invalid_argument("references need at least one sample");
  if (!scripted_mask.empty() && scripted_mask.size() != n)
    throw std::invalid_argument("scripted mask has " + std::to_string(scripted_mask.size()) + " entries for " +
                                std::to_string(n) + " drones");
  auto r = refs.unchecked<3>();
  std::vector<sim::SampledTrajectory> trajs;
  trajs.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    std::vector<Eigen::Vector3d> pts(T);
    for (size_t k = 0; k < T; ++k) pts[k] = Eigen::Vector3d(r(k, i, 0), r(k, i, 1), r(k, i, 2));
    trajs.emplace_back(0.0, ref_dt, std::move(pts));
  }
  sim::Scenario sc;
  sc.drone = drone;
  for (size_t i = 0; i < n; ++i) {
    sc.starts.push_back(trajs[i].position(0.0));
    sc.goals.push_back(trajs[i].position(trajs[i].end_time()));
  }
  if (!scripted_mask.empty()) {
    sc.scripted.resize(n);
    for (size_t i = 0; i < n; ++i)
      if (scripted_mask[i]) sc.scripted[i] = trajs[i];
  }
  sim::ReferenceFollower follower(std::move(trajs));
  py::gil_scoped_release release;
  return sim::simulate(sc, follower, config);
}

}  // namespace

void bind_sim(py::module_& m) {
  py::class_<sim::DroneParams>(m, "SimDrone", "Physical data of a simulated drone (from a DroneProfile)")
      .def(py::init<>())
      .def_readwrite("limits", &sim::DroneParams::limits)
      .def_readwrite("mass", &sim::DroneParams::mass)
      .def_readwrite("rotor_count", &sim::DroneParams::rotor_count)
      .def_readwrite("rotor_radius", &sim::DroneParams::rotor_radius)
      .def_readwrite("arm_length", &sim::DroneParams::arm_length)
      .def_readwrite("body_radius", &sim::DroneParams::body_radius)
      .def_readwrite("body_height", &sim::DroneParams::body_height)
      .def_readwrite("safety_radius", &sim::DroneParams::safety_radius)
      .def_readwrite("safety_height", &sim::DroneParams::safety_height)
      .def_readwrite("wind_shape", &sim::DroneParams::wind_shape)
      .def_readwrite("wind_growth_per_speed", &sim::DroneParams::wind_growth_per_speed)
      .def("stopping_distance", &sim::DroneParams::stopping_distance, py::arg("velocity"))
      .def("in_wind_buffer", &sim::DroneParams::in_wind_buffer, py::arg("local_point"), py::arg("speed"))
      .def("check", &sim::DroneParams::check)
      .def("copy", [](const sim::DroneParams& d) { return d; }, "An independent copy");
  m.def("sim_drone_from_profile", &sim::params_from_profile, py::arg("profile"));
  m.def("sim_threads_for", &sim::threads_for, py::arg("threads"), py::arg("drones"),
        "threads a simulation of `drones` drones uses when SimConfig.threads = `threads` (0: automatic)");

  py::class_<sim::DownwashParams>(m, "DownwashParams", "Jet model parameters (docs/simulator.md)")
      .def(py::init<>())
      .def_readwrite("air_density", &sim::DownwashParams::air_density)
      .def_readwrite("gravity", &sim::DownwashParams::gravity)
      .def_readwrite("spreading_rate", &sim::DownwashParams::spreading_rate)
      .def_readwrite("push_coefficient", &sim::DownwashParams::push_coefficient)
      .def_readwrite("push_exponent", &sim::DownwashParams::push_exponent)
      .def_readwrite("cutoff_speed", &sim::DownwashParams::cutoff_speed);

  py::class_<sim::DownwashModel>(m, "DownwashModel", "Momentum-theory round jet below a drone")
      .def(py::init<const sim::DroneParams&, const sim::DownwashParams&>(), py::arg("drone"), py::arg("params"))
      .def_property_readonly("hover_induced_velocity", &sim::DownwashModel::hover_induced_velocity)
      .def_property_readonly("exit_velocity", &sim::DownwashModel::exit_velocity)
      .def_property_readonly("core_radius", &sim::DownwashModel::core_radius)
      .def_property_readonly("push_gain", &sim::DownwashModel::push_gain)
      .def_property_readonly("reach_below", &sim::DownwashModel::reach_below)
      .def_property_readonly("reach_above", &sim::DownwashModel::reach_above)
      .def_property_readonly("reach_radius_hover", &sim::DownwashModel::reach_radius_hover)
      .def("half_width", &sim::DownwashModel::half_width, py::arg("depth"))
      .def("centreline_speed", &sim::DownwashModel::centreline_speed, py::arg("depth"))
      .def("travel_time", &sim::DownwashModel::travel_time, py::arg("depth"))
      .def("air_velocity", &sim::DownwashModel::air_velocity, py::arg("source"), py::arg("source_velocity"),
           py::arg("point"))
      .def("hover_speed", &sim::DownwashModel::hover_speed, py::arg("height"), py::arg("radius"))
      .def(
          "hover_speeds",
          [](const sim::DownwashModel& model, const Eigen::VectorXd& heights, const Eigen::VectorXd& radii) {
            Eigen::MatrixXd out(heights.size(), radii.size());
            for (Eigen::Index i = 0; i < heights.size(); ++i)
              for (Eigen::Index j = 0; j < radii.size(); ++j) out(i, j) = model.hover_speed(heights[i], radii[j]);
            return out;
          },
          py::arg("heights"), py::arg("radii"));

  py::class_<sim::TrackingGains>(m, "TrackingGains", "PD gains of the tracking controller (1/s^2, 1/s)")
      .def(py::init<>())
      .def_readwrite("kp_horizontal", &sim::TrackingGains::kp_horizontal)
      .def_readwrite("kd_horizontal", &sim::TrackingGains::kd_horizontal)
      .def_readwrite("kp_vertical", &sim::TrackingGains::kp_vertical)
      .def_readwrite("kd_vertical", &sim::TrackingGains::kd_vertical)
      .def_static("from_frequency", &sim::TrackingGains::from_frequency, py::arg("omega_h"), py::arg("zeta_h"),
                  py::arg("omega_v"), py::arg("zeta_v"));

  py::enum_<sim::NeighborMode>(m, "NeighborMode")
      .value("auto", sim::NeighborMode::Auto)
      .value("grid", sim::NeighborMode::Grid)
      .value("all_pairs", sim::NeighborMode::AllPairs);

  py::class_<sim::SimConfig>(m, "SimConfig", "Simulation settings")
      .def(py::init<>())
      .def_readwrite("dt", &sim::SimConfig::dt)
      .def_readwrite("max_time", &sim::SimConfig::max_time)
      .def_readwrite("wind", &sim::SimConfig::wind)
      .def_readwrite("noise_std", &sim::SimConfig::noise_std)
      .def_readwrite("seed", &sim::SimConfig::seed)
      .def_readwrite("goal_tolerance", &sim::SimConfig::goal_tolerance)
      .def_readwrite("settle_time", &sim::SimConfig::settle_time)
      .def_readwrite("stop_when_done", &sim::SimConfig::stop_when_done)
      .def_readwrite("deadlock_window", &sim::SimConfig::deadlock_window)
      .def_readwrite("deadlock_distance", &sim::SimConfig::deadlock_distance)
      .def_readwrite("record_interval", &sim::SimConfig::record_interval)
      .def_readwrite("record", &sim::SimConfig::record)
      .def_readwrite("separation_radius", &sim::SimConfig::separation_radius)
      .def_readwrite("neighbors", &sim::SimConfig::neighbors)
      .def_readwrite("neighbor_skin", &sim::SimConfig::neighbor_skin)
      .def_readwrite("threads", &sim::SimConfig::threads, "threads that share each step (0: automatic)")
      .def_readwrite("rejection_time_constant", &sim::SimConfig::rejection_time_constant)
      .def_readwrite("rejection_reserve_horizontal", &sim::SimConfig::rejection_reserve_horizontal)
      .def_readwrite("rejection_reserve_vertical", &sim::SimConfig::rejection_reserve_vertical)
      .def_readwrite("gains", &sim::SimConfig::gains)
      .def_readwrite("downwash", &sim::SimConfig::downwash);

  py::class_<sim::RunResult>(m, "RunResult", "Raw outcome of one simulation run")
      .def_readonly("n", &sim::RunResult::n)
      .def_readonly("dt", &sim::RunResult::dt)
      .def_property_readonly(
          "times", [](const sim::RunResult& r) { return py::array_t<double>(r.times.size(), r.times.data()); })
      .def_property_readonly("positions",
                             [](const sim::RunResult& r) { return frames(r.positions, r.times.size(), r.n); })
      .def_property_readonly("velocities",
                             [](const sim::RunResult& r) { return frames(r.velocities, r.times.size(), r.n); })
      .def_readonly("makespan", &sim::RunResult::makespan)
      .def_readonly("reached", &sim::RunResult::reached)
      .def_readonly("deadlock", &sim::RunResult::deadlock)
      .def_readonly("deadlock_time", &sim::RunResult::deadlock_time)
      .def_readonly("timed_out", &sim::RunResult::timed_out)
      .def_readonly("end_time", &sim::RunResult::end_time)
      .def_readonly("steps", &sim::RunResult::steps)
      .def_readonly("wall_seconds", &sim::RunResult::wall_seconds)
      .def_readonly("neighbor_builds", &sim::RunResult::neighbor_builds,
                    "steps that rebuilt the neighbour grid and candidate lists (grid mode; the lists are reused while "
                    "the skin lasts)")
      .def_property_readonly("collisions",
                             [](const sim::RunResult& r) {
                               py::list out;
                               for (const auto& c : r.collisions)
                                 out.append(py::make_tuple(c.i, c.j, c.t_begin, c.t_end, c.min_distance));
                               return out;
                             })
      .def_readonly("min_separation", &sim::RunResult::min_separation)
      .def_readonly("min_separation_i", &sim::RunResult::min_separation_i)
      .def_readonly("min_separation_j", &sim::RunResult::min_separation_j)
      .def_readonly("min_separation_time", &sim::RunResult::min_separation_time)
      .def_readonly("wind_time", &sim::RunResult::wind_time)
      .def_readonly("controller", &sim::RunResult::controller);

  m.def("sim_run_references", &run_references, py::arg("drone"), py::arg("references"), py::arg("dt"),
        py::arg("scripted") = std::vector<int>{}, py::arg("config") = sim::SimConfig{},
        "Every drone tracks its sampled reference (T, n, 3) (or replays it exactly where scripted[i])");

  m.def(
      "sim_run_plan",
      [](const sim::DroneParams& drone, const Eigen::Ref<const Rows3>& starts, const Eigen::Ref<const Rows3>& goals,
         const std::vector<double>& start_times, const std::vector<PolynomialTrajectory>& trajectories,
         const sim::SimConfig& config,
         const std::map<int, py::array_t<double, py::array::c_style | py::array::forcecast>>& scripted,
         double scripted_dt) {
        sim::Scenario sc;
        sc.drone = drone;
        sc.starts = to_points(starts);
        sc.goals = to_points(goals);
        sc.scripted = scripted_from(scripted, scripted_dt, sc.starts.size());
        sim::PlanFollower follower(sc.starts, start_times, trajectories);
        py::gil_scoped_release release;
        return sim::simulate(sc, follower, config);
      },
      py::arg("drone"), py::arg("starts"), py::arg("goals"), py::arg("start_times"), py::arg("trajectories"),
      py::arg("config") = sim::SimConfig{}, py::arg("scripted") = std::map<int, py::array_t<double>>{},
      py::arg("scripted_dt") = 0.01,
      "Execute a timed plan (hover, track the polynomials, hold the goal); scripted drones replay positions");

  m.def(
      "sim_run_reactive",
      [](const sim::DroneParams& drone, const std::string& controller, const Eigen::Ref<const Rows3>& starts,
         const Eigen::Ref<const Rows3>& goals, const sim::SimConfig& config,
         const std::map<std::string, double>& options,
         const std::map<int, py::array_t<double, py::array::c_style | py::array::forcecast>>& scripted,
         double scripted_dt) {
        sim::Scenario sc;
        sc.drone = drone;
        sc.starts = to_points(starts);
        sc.goals = to_points(goals);
        sc.scripted = scripted_from(scripted, scripted_dt, sc.starts.size());
        std::unique_ptr<sim::Controller> ctrl = sim::make_reactive_controller(controller, drone, options);
        py::gil_scoped_release release;
        return sim::simulate(sc, *ctrl, config);
      },
      py::arg("drone"), py::arg("controller"), py::arg("starts"), py::arg("goals"),
      py::arg("config") = sim::SimConfig{}, py::arg("options") = std::map<std::string, double>{},
      py::arg("scripted") = std::map<int, py::array_t<double>>{}, py::arg("scripted_dt") = 0.01,
      "Run a reactive baseline: 'im', 'bvc' or 'apf'; scripted drones replay positions");
}

}  // namespace windres::bindings
