// The smooth programme's pair geometry (windres/motion/smooth_pairs.hpp), on numpy arrays.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <string>
#include <tuple>

#include "bindings.hpp"
#include "windres/motion/smooth_pairs.hpp"

namespace py = pybind11;

namespace windres::bindings {

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;
using Flags = py::array_t<bool, py::array::c_style | py::array::forcecast>;

void check_shape(const py::buffer_info& info, std::vector<py::ssize_t> shape, const char* name) {
  if (info.shape != shape) {
    std::string want;
    for (auto d : shape) {
      if (!want.empty()) want += ", ";
      want += std::to_string(d);
    }
    throw py::value_error(std::string("SmoothPairs: ") + name + " must have shape (" + want + ")");
  }
}

// The arrays of one iterate, checked against the programme's drones and samples.
SampledDrones sampled(const SmoothPairs& pairs, const Array& positions, const Array& velocities, const Array& kappas) {
  const py::ssize_t s = pairs.samples(), n = pairs.drones();
  check_shape(positions.request(), {s, n, 3}, "positions");
  check_shape(velocities.request(), {s, n, 3}, "velocities");
  check_shape(kappas.request(), {s, n}, "kappas");
  return {positions.data(), velocities.data(), kappas.data(), static_cast<int>(s), static_cast<int>(n)};
}

template <class T, class A>
std::vector<T> per_pair(const A& array, py::ssize_t n, py::ssize_t s, const char* name) {
  check_shape(array.request(), {n, n, s}, name);
  return std::vector<T>(array.data(), array.data() + n * n * s);
}

}  // namespace

void bind_smooth_pairs(py::module_& m) {
  py::class_<GrowingCylinder>(m, "GrowingCylinder", "A vertical cylinder (radius, half height) growing with speed")
      .def(py::init([](double radius, double half_height, double radius_per_speed, double half_height_per_speed) {
             return GrowingCylinder{radius, half_height, radius_per_speed, half_height_per_speed};
           }),
           py::arg("radius"), py::arg("half_height"), py::arg("radius_per_speed") = 0.0,
           py::arg("half_height_per_speed") = 0.0);

  py::class_<SmoothPairs>(m, "SmoothPairs", "The smooth programme's pair gaps and rows for one horizon")
      .def(py::init([](const GrowingCylinder& partial, const GrowingCylinder& full, double level_band, double margin,
                       double near, double prune_slack, double accept, const Array& cap_radius, const Array& cap_half,
                       const Array& margin_radius, const Array& margin_half, const Flags& both, const Flags& relaxed) {
             const py::buffer_info caps = cap_radius.request();
             if (caps.ndim != 3) throw py::value_error("SmoothPairs: cap_radius must be (drones, drones, samples)");
             const py::ssize_t n = caps.shape[0], s = caps.shape[2];
             check_shape(relaxed.request(), {n, n}, "relaxed");
             std::vector<std::uint8_t> relaxed_flags(relaxed.data(), relaxed.data() + n * n);
             return SmoothPairs(
                 SmoothPairSettings{partial, full, level_band, margin, near, prune_slack, accept}, static_cast<int>(n),
                 static_cast<int>(s), per_pair<double>(cap_radius, n, s, "cap_radius"),
                 per_pair<double>(cap_half, n, s, "cap_half"), per_pair<double>(margin_radius, n, s, "margin_radius"),
                 per_pair<double>(margin_half, n, s, "margin_half"), per_pair<std::uint8_t>(both, n, s, "both"),
                 std::move(relaxed_flags));
           }),
           py::arg("partial"), py::arg("full"), py::arg("level_band"), py::arg("margin"), py::arg("near"),
           py::arg("prune_slack"), py::arg("accept"), py::arg("cap_radius"), py::arg("cap_half"),
           py::arg("margin_radius"), py::arg("margin_half"), py::arg("both"), py::arg("relaxed"))
      .def(
          "near_drones",
          [](const SmoothPairs& p, int i, const Array& pos, const Array& vel, const Array& kappa) {
            return p.near_drones(i, sampled(p, pos, vel, kappa));
          },
          py::arg("i"), py::arg("positions"), py::arg("velocities"), py::arg("kappas"))
      .def(
          "gaps",
          [](const SmoothPairs& p, int i, const Array& pos, const Array& vel, const Array& kappa,
             const std::vector<int>& others) {
            const std::vector<double> g = p.gaps(i, sampled(p, pos, vel, kappa), others);
            Array out({static_cast<py::ssize_t>(p.samples()), static_cast<py::ssize_t>(others.size())});
            std::copy(g.begin(), g.end(), out.mutable_data());
            return out;
          },
          py::arg("i"), py::arg("positions"), py::arg("velocities"), py::arg("kappas"), py::arg("others"),
          "Drone i's gap to each of others at every sample, (samples, len(others))")
      .def(
          "shortfalls",
          [](const SmoothPairs& p, const Array& pos, const Array& vel, const Array& kappa, int threads) {
            const SampledDrones at = sampled(p, pos, vel, kappa);
            std::vector<double> s;
            {
              py::gil_scoped_release release;
              s = p.all_shortfalls(at, threads);
            }
            Array out({static_cast<py::ssize_t>(p.drones()), py::ssize_t{2}});
            std::copy(s.begin(), s.end(), out.mutable_data());
            return out;
          },
          py::arg("positions"), py::arg("velocities"), py::arg("kappas"), py::arg("threads") = 0,
          "(drones, 2): each drone's largest shortfall beyond clear and beyond accept of the margin")
      .def(
          "rows",
          [](const SmoothPairs& p, int i, const Array& pos, const Array& vel, const Array& kappa) {
            const PairRows r = p.rows(i, sampled(p, pos, vel, kappa));
            const auto m = static_cast<py::ssize_t>(r.lows.size());
            py::array_t<std::int64_t> samples(m);
            std::copy(r.samples.begin(), r.samples.end(), samples.mutable_data());
            Array weights({m, py::ssize_t{3}}), kappas(m), lows(m);
            std::copy(r.weights.begin(), r.weights.end(), weights.mutable_data());
            std::copy(r.kappas.begin(), r.kappas.end(), kappas.mutable_data());
            std::copy(r.lows.begin(), r.lows.end(), lows.mutable_data());
            return std::make_tuple(samples, weights, kappas, lows);
          },
          py::arg("i"), py::arg("positions"), py::arg("velocities"), py::arg("kappas"),
          "Drone i's rows (samples, weights (m, 3), kappas, lows): weights . (p + kappa v) >= low");
}

}  // namespace windres::bindings
