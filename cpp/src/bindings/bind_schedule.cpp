// Scheduling bindings: the Formation (motions + footprints), delays, Algorithm 1.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "windres/schedule/formation.hpp"
#include "windres/schedule/goal_swapping.hpp"

namespace py = pybind11;

namespace windres::bindings {

void bind_schedule(py::module_& m) {
  py::class_<ScheduleOptions>(m, "ScheduleOptions")
      .def(py::init([](int k_max, int restarts, std::uint64_t seed, bool independent_pairs, double exact_interval) {
             return ScheduleOptions{k_max, restarts, seed, independent_pairs, exact_interval};
           }),
           py::arg("k_max") = 200, py::arg("restarts") = 8, py::arg("seed") = 0, py::arg("independent_pairs") = true,
           py::arg("exact_interval") = 0.02)
      .def_readonly("exact_interval", &ScheduleOptions::exact_interval)
      .def_readonly("k_max", &ScheduleOptions::k_max)
      .def_readonly("restarts", &ScheduleOptions::restarts)
      .def_readonly("seed", &ScheduleOptions::seed)
      .def_readonly("independent_pairs", &ScheduleOptions::independent_pairs);

  py::class_<Schedule>(m, "Schedule")
      .def_readonly("start_steps", &Schedule::start_steps)
      .def_readonly("order", &Schedule::order)
      .def_readonly("makespan", &Schedule::makespan)
      .def_readonly("lower_bound", &Schedule::lower_bound)
      .def_readonly("evaluations", &Schedule::evaluations)
      .def_readonly("improvements", &Schedule::improvements);

  py::class_<DelayMatrix>(m, "DelayMatrix", "delta_ij in grid steps; -1 where it does not exist")
      .def_property_readonly("size", &DelayMatrix::size)
      .def_property_readonly("constrained_pairs", &DelayMatrix::constrained_pairs)
      .def("to_numpy", [](const DelayMatrix& d) {
        const py::ssize_t n = d.size();
        py::array_t<std::int64_t> out({n, n});
        auto a = out.mutable_unchecked<2>();
        for (py::ssize_t i = 0; i < n; ++i)
          for (py::ssize_t j = 0; j < n; ++j) a(i, j) = d.exists(i, j) ? d.at(i, j) : -1;
        return out;
      });

  py::class_<GoalSwapOptions>(m, "GoalSwapOptions")
      .def(py::init([](int k_max, int candidates, std::uint64_t seed, ScheduleOptions schedule) {
             return GoalSwapOptions{k_max, candidates, seed, schedule};
           }),
           py::arg("k_max") = 40, py::arg("candidates") = 40, py::arg("seed") = 0, py::arg("schedule") = ScheduleOptions{});
  py::class_<GoalSwapResult>(m, "GoalSwapResult")
      .def_readonly("assignment", &GoalSwapResult::assignment)
      .def_readonly("schedule", &GoalSwapResult::schedule)
      .def_readonly("swaps_tried", &GoalSwapResult::swaps_tried)
      .def_readonly("swaps_kept", &GoalSwapResult::swaps_kept)
      .def_readonly("initial_makespan", &GoalSwapResult::initial_makespan);
  m.def("optimize_by_goal_swapping", &optimize_by_goal_swapping, py::arg("formation"), py::arg("goals"),
        py::arg("assignment"), py::arg("mode"), py::arg("options"), py::call_guard<py::gil_scoped_release>(),
        "Algorithm 2: goal swapping with rescheduling; modifies the formation to the best assignment");

  m.def("schedule_from_order", &schedule_from_order, py::arg("delays"), py::arg("order"), py::arg("independent_pairs") = true);

  py::class_<Formation>(m, "Formation", "Straight-line motions and footprints of a formation plan")
      .def(py::init<DroneProfile, const Formation::Points&, const Formation::Points&, GridSpec, int>(), py::arg("profile"),
           py::arg("starts"), py::arg("goals"), py::arg("grid"), py::arg("threads") = 0,
           py::call_guard<py::gil_scoped_release>())
      .def_property_readonly("size", &Formation::size)
      .def_property_readonly("durations", &Formation::durations)
      .def_property_readonly("grid", &Formation::grid)
      .def("motion", [](const Formation& f, int i) { return f.motions().at(i); }, py::arg("i"))
      .def("footprint", [](const Formation& f, int i) { return f.footprints().at(i); }, py::arg("i"))
      .def("delays", &Formation::delays, py::arg("mode"), py::arg("exact_interval") = 0.0,
           py::call_guard<py::gil_scoped_release>())
      .def("brute_force_delay", &Formation::brute_force_delay, py::arg("i"), py::arg("j"), py::arg("mode"),
           py::call_guard<py::gil_scoped_release>())
      .def("validate", &Formation::validate, py::arg("start_times"), py::arg("mode"), py::arg("exact_interval") = 0.0,
           py::call_guard<py::gil_scoped_release>())
      .def("schedule", &Formation::schedule, py::arg("mode"), py::arg("options"), py::call_guard<py::gil_scoped_release>())
      .def("set_goal", &Formation::set_goal, py::arg("i"), py::arg("goal"))
      .def(
          "set_sampled_trajectory",
          [](Formation& f, int i, const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>& positions,
             double sample_dt) {
            std::vector<Eigen::Vector3d> pts;
            for (Eigen::Index k = 0; k < positions.rows(); ++k) pts.emplace_back(positions.row(k).transpose());
            f.set_sampled_trajectory(i, pts, sample_dt);
          },
          py::arg("i"), py::arg("positions"), py::arg("sample_dt"),
          "Reserve drone i along sampled positions (K, 3) every sample_dt s from its start time")
      .def("sampled", &Formation::sampled, py::arg("i"))
      .def("footprint_runs", [](const Formation& f) {
        std::size_t s = 0, w = 0;
        for (const auto& fp : f.footprints()) {
          s += fp.safety.size();
          w += fp.wind.size();
        }
        return std::make_pair(s, w);
      });
}

}  // namespace windres::bindings
