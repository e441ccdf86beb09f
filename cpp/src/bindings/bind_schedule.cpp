// Scheduling bindings: the Formation (motions + footprints), delays, Algorithm 1.
#include <array>
#include <cmath>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "windres/schedule/bottleneck_matching.hpp"
#include "windres/schedule/formation.hpp"
#include "windres/schedule/goal_exchanges.hpp"
#include "windres/schedule/goal_swapping.hpp"
#include "windres/schedule/sequential_legs.hpp"

namespace py = pybind11;

namespace windres::bindings {

void bind_schedule(py::module_& m) {
  py::class_<PairModes>(m, "PairModes", "Compatibility per pair: a base mode and the pairs held to partial")
      .def(py::init<Compatibility, const std::vector<std::pair<int, int>>&>(), py::arg("base"),
           py::arg("relaxed") = std::vector<std::pair<int, int>>{})
      .def_property_readonly("base", &PairModes::base)
      .def_property_readonly("relaxed", &PairModes::relaxed)
      .def("of", &PairModes::of, py::arg("i"), py::arg("j"));
  py::implicitly_convertible<Compatibility, PairModes>();
  py::class_<PoseBoundPairs>(m, "PoseBoundPairs", "Pairs wind-bound at their starts (drones) and goals (goal rows)")
      .def(py::init<Compatibility, std::vector<std::pair<int, int>>, std::vector<std::pair<int, int>>>(),
           py::arg("base"), py::arg("start_drones"), py::arg("goal_rows"))
      .def("modes_for", &PoseBoundPairs::modes_for, py::arg("assignment"));
  py::implicitly_convertible<Compatibility, PoseBoundPairs>();

  py::class_<StaticClearance>(m, "StaticClearance", "Clearance checks against drones hovering where they are")
      .def(py::init<const DroneProfile&, double, double>(), py::arg("profile"), py::arg("interval"), py::arg("step"),
           py::keep_alive<1, 2>())
      .def_property_readonly("hover_reach_xy", &StaticClearance::hover_reach_xy)
      .def_property_readonly("hover_reach_z", &StaticClearance::hover_reach_z)
      .def_property_readonly("reach_xy", &StaticClearance::reach_xy)
      .def_property_readonly("reach_z", &StaticClearance::reach_z)
      .def_property_readonly("approach_reach_xy", &StaticClearance::approach_reach_xy)
      .def_property_readonly("approach_reach_z", &StaticClearance::approach_reach_z)
      .def("hover_clash", &StaticClearance::hover_clash, py::arg("p"), py::arg("q"), py::arg("mode"))
      .def(
          "flight_clash",
          [](const StaticClearance& c, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& q,
             Compatibility mode) { return c.flight_clash(StraightLineMotion(a, b, c.profile().limits()), q, mode); },
          py::arg("a"), py::arg("b"), py::arg("q"), py::arg("mode"))
      .def("arrival_clear", &StaticClearance::arrival_clear, py::arg("p"), py::arg("q"), py::arg("mode"))
      .def("departure_clear", &StaticClearance::departure_clear, py::arg("p"), py::arg("q"), py::arg("mode"))
      .def(
          "stranded_pairs",
          [](const StaticClearance& c, const Formation::Points& points,
             const Eigen::Matrix<int, Eigen::Dynamic, 2, Eigen::RowMajor>& pairs, bool arriving) {
            std::vector<bool> out(pairs.rows());
            for (Eigen::Index k = 0; k < pairs.rows(); ++k) {
              const int i = pairs(k, 0), j = pairs(k, 1);
              if (i < 0 || j < 0 || i >= points.rows() || j >= points.rows())
                throw std::invalid_argument("stranded_pairs: a pair names a point that does not exist");
              const Eigen::Vector3d p = points.row(i).transpose(), q = points.row(j).transpose();
              const Compatibility full = Compatibility::Full;
              out[k] = arriving ? !c.arrival_clear(p, q, full) && !c.arrival_clear(q, p, full)
                                : !c.departure_clear(p, q, full) && !c.departure_clear(q, p, full);
            }
            return out;
          },
          py::arg("points"), py::arg("pairs"), py::arg("arriving"),
          "For each pair (i, j): under full compatibility, can neither drone arrive (leave) while the other hovers "
          "at its point?");

  m.def(
      "find_path",
      [](const StaticClearance& c, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Formation::Points& hovers,
         const std::vector<Compatibility>& modes, const Eigen::Vector3d& low, const Eigen::Vector3d& high,
         bool lattice) {
        if (static_cast<std::size_t>(hovers.rows()) != modes.size())
          throw std::invalid_argument("find_path: one mode per hover");
        std::vector<Hover> h;
        for (Eigen::Index i = 0; i < hovers.rows(); ++i) h.push_back(Hover{hovers.row(i).transpose(), modes[i]});
        PathSearchOptions options;
        options.lattice_search = lattice;
        return find_path(c, a, b, h, Box{low, high}, options);
      },
      py::arg("clearance"), py::arg("a"), py::arg("b"), py::arg("hovers"), py::arg("modes"), py::arg("low"),
      py::arg("high"), py::arg("lattice") = true,
      "Waypoints from a to b clear of drones hovering at `hovers`, or None");

  m.def("standard_detours", &standard_detours, py::arg("a"), py::arg("b"), py::arg("limits"),
        "The standard detours from a to b (waypoint lists), quickest first");

  py::class_<Leg>(m, "Leg").def_readonly("drone", &Leg::drone).def_readonly("waypoints", &Leg::waypoints);
  py::class_<SequentialLegs>(m, "SequentialLegs")
      .def_readonly("legs", &SequentialLegs::legs)
      .def_readonly("detoured_drones", &SequentialLegs::detoured_drones)
      .def_readonly("parked_drones", &SequentialLegs::parked_drones);
  m.def(
      "sequential_legs",
      [](const StaticClearance& c, const Formation::Points& starts, const Formation::Points& goals,
         const PairModes& modes, const Eigen::Vector3d& low, const Eigen::Vector3d& high, double lattice) {
        std::vector<Eigen::Vector3d> s, g;
        for (Eigen::Index i = 0; i < starts.rows(); ++i) s.emplace_back(starts.row(i).transpose());
        for (Eigen::Index i = 0; i < goals.rows(); ++i) g.emplace_back(goals.row(i).transpose());
        SequentialOptions options;
        options.path.lattice = lattice;
        return sequential_legs(c, s, g, modes, Box{low, high}, options);
      },
      py::arg("clearance"), py::arg("starts"), py::arg("goals"), py::arg("modes"), py::arg("low"), py::arg("high"),
      py::arg("lattice") = 0.1, py::call_guard<py::gil_scoped_release>(),
      "An order of flights, one drone at a time, each clear of the others where they hover (detours, parking)");
  using IndexArray = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>;
  using WeightArray = py::array_t<double, py::array::c_style | py::array::forcecast>;
  auto to_vector = [](const auto& a) { return std::vector(a.data(), a.data() + a.size()); };
  py::class_<BottleneckMatching>(m, "BottleneckMatching")
      .def_readonly("perfect", &BottleneckMatching::perfect)
      .def_readonly("threshold", &BottleneckMatching::threshold)
      .def_readonly("col_of_row", &BottleneckMatching::col_of_row)
      .def_readonly("witness_is_columns", &BottleneckMatching::witness_is_columns)
      .def_readonly("witness", &BottleneckMatching::witness)
      .def_readonly("reached", &BottleneckMatching::reached);
  m.def(
      "bottleneck_matching",
      [to_vector](int n, const IndexArray& rows, const IndexArray& cols, const WeightArray& weights,
                  const std::vector<int>& initial) {
        auto r = to_vector(rows), c = to_vector(cols);
        auto w = to_vector(weights);
        py::gil_scoped_release release;
        return bottleneck_matching(n, r, c, w, initial);
      },
      py::arg("n"), py::arg("rows"), py::arg("cols"), py::arg("weights"), py::arg("initial") = std::vector<int>{},
      "Least threshold whose edges hold a perfect matching, the matching, and a Hall witness");
  m.def(
      "maximum_matching",
      [to_vector](int n, const IndexArray& rows, const IndexArray& cols, const WeightArray& weights, double limit,
                  const std::vector<int>& initial) {
        auto r = to_vector(rows), c = to_vector(cols);
        auto w = to_vector(weights);
        py::gil_scoped_release release;
        return maximum_matching(n, r, c, w, limit, initial);
      },
      py::arg("n"), py::arg("rows"), py::arg("cols"), py::arg("weights"), py::arg("limit") = INFINITY,
      py::arg("initial") = std::vector<int>{},
      "A maximum matching (column of each row, -1 = unmatched) of the edges with weight <= limit, grown from initial");
  m.def("exchange_goals", &exchange_goals, py::arg("starts"), py::arg("goals"), py::arg("col_of_row"),
        py::arg("candidates"), py::arg("per_row"), py::arg("limits"), py::arg("time_bound"),
        py::call_guard<py::gil_scoped_release>(),
        "Pairwise goal trades lowering the squared distances, every flight within time_bound (s)");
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
      .def("to_numpy",
           [](const DelayMatrix& d) {
             const py::ssize_t n = d.size();
             py::array_t<std::int64_t> out({n, n});
             auto a = out.mutable_unchecked<2>();
             for (py::ssize_t i = 0; i < n; ++i)
               for (py::ssize_t j = 0; j < n; ++j) a(i, j) = d.exists(i, j) ? d.at(i, j) : -1;
             return out;
           })
      .def(
          "must_precede_pairs",
          [](const DelayMatrix& d) {
            std::vector<std::array<int, 2>> pairs;
            for (int i = 0; i < d.size(); ++i)
              for (int j : d.neighbours(i))
                if (d.must_precede(i, j)) pairs.push_back({i, j});
            py::array_t<int> out({static_cast<py::ssize_t>(pairs.size()), py::ssize_t{2}});
            auto a = out.mutable_unchecked<2>();
            for (std::size_t k = 0; k < pairs.size(); ++k) a(k, 0) = pairs[k][0], a(k, 1) = pairs[k][1];
            return out;
          },
          "(i, j) rows: drone i must fly before drone j (delta_ji does not exist), over constrained pairs only");

  py::class_<GoalSwapOptions>(m, "GoalSwapOptions")
      .def(py::init([](int k_max, int candidates, std::uint64_t seed, ScheduleOptions schedule) {
             return GoalSwapOptions{k_max, candidates, seed, schedule};
           }),
           py::arg("k_max") = 40, py::arg("candidates") = 40, py::arg("seed") = 0,
           py::arg("schedule") = ScheduleOptions{});
  py::class_<GoalSwapResult>(m, "GoalSwapResult")
      .def_readonly("assignment", &GoalSwapResult::assignment)
      .def_readonly("schedule", &GoalSwapResult::schedule)
      .def_readonly("swaps_tried", &GoalSwapResult::swaps_tried)
      .def_readonly("swaps_kept", &GoalSwapResult::swaps_kept)
      .def_readonly("initial_makespan", &GoalSwapResult::initial_makespan);
  m.def("optimize_by_goal_swapping", &optimize_by_goal_swapping, py::arg("formation"), py::arg("goals"),
        py::arg("assignment"), py::arg("bound"), py::arg("options"), py::call_guard<py::gil_scoped_release>(),
        "Algorithm 2: goal swapping with rescheduling; modifies the formation to the best assignment");

  m.def("schedule_from_order", &schedule_from_order, py::arg("delays"), py::arg("order"),
        py::arg("independent_pairs") = true);

  py::class_<Formation>(m, "Formation", "The flights (straight lines or detours) and footprints of a formation plan")
      .def(py::init<DroneProfile, const Formation::Points&, const Formation::Points&, GridSpec, int>(),
           py::arg("profile"), py::arg("starts"), py::arg("goals"), py::arg("grid"), py::arg("threads") = 0,
           py::call_guard<py::gil_scoped_release>())
      .def_property_readonly("size", &Formation::size)
      .def_property_readonly("durations", &Formation::durations)
      .def_property_readonly("grid", &Formation::grid)
      .def(
          "motion", [](const Formation& f, int i) { return f.motions().at(i); }, py::arg("i"))
      .def(
          "footprint", [](const Formation& f, int i) { return f.footprints().at(i); }, py::arg("i"))
      .def("delays", &Formation::delays, py::arg("modes"), py::arg("exact_interval") = 0.0,
           py::call_guard<py::gil_scoped_release>())
      .def("brute_force_delay", &Formation::brute_force_delay, py::arg("i"), py::arg("j"), py::arg("mode"),
           py::call_guard<py::gil_scoped_release>())
      .def("validate", &Formation::validate, py::arg("start_times"), py::arg("mode"), py::arg("exact_interval") = 0.0,
           py::call_guard<py::gil_scoped_release>())
      .def("schedule", &Formation::schedule, py::arg("modes"), py::arg("options"),
           py::call_guard<py::gil_scoped_release>())
      .def("set_goal", &Formation::set_goal, py::arg("i"), py::arg("goal"))
      .def(
          "set_sampled_trajectory",
          [](Formation& f, int i,
             const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>& positions,
             double sample_dt) {
            std::vector<Eigen::Vector3d> pts;
            for (Eigen::Index k = 0; k < positions.rows(); ++k) pts.emplace_back(positions.row(k).transpose());
            f.set_sampled_trajectory(i, pts, sample_dt);
          },
          py::arg("i"), py::arg("positions"), py::arg("sample_dt"),
          "Reserve drone i along sampled positions (K, 3) every sample_dt s from its start time")
      .def("sampled", &Formation::sampled, py::arg("i"))
      .def("set_path", &Formation::set_path, py::arg("i"), py::arg("path"), py::arg("sample_dt"))
      .def("chain", &Formation::chain, py::arg("first"), py::arg("next"))
      .def("check_interval", &Formation::check_interval, py::arg("exact_interval"))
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
