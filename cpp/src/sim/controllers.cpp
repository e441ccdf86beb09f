#include "windres/sim/controllers.hpp"

#include <stdexcept>

#include "windres/sim/buffered_voronoi.hpp"
#include "windres/sim/intersection_manager.hpp"
#include "windres/sim/potential_field.hpp"

namespace windres::sim {

namespace {
struct OptionReader {
  std::map<std::string, double> left;
  const std::string& who;
  void take(const char* key, double& into) {
    auto it = left.find(key);
    if (it != left.end()) {
      into = it->second;
      left.erase(it);
    }
  }
  void finish() const {
    if (!left.empty()) throw std::invalid_argument(who + ": unknown option '" + left.begin()->first + "'");
  }
};
}  // namespace

std::unique_ptr<Controller> make_reactive_controller(const std::string& name, const DroneParams& drone,
                                                     const std::map<std::string, double>& options) {
  OptionReader r{options, name};
  if (name == "im") {
    IntersectionManager::Options o;
    r.take("speed_scale", o.speed_scale);
    r.take("lookahead_scale", o.lookahead_scale);
    r.take("arrive_radius", o.arrive_radius);
    r.finish();
    return std::make_unique<IntersectionManager>(drone, o);
  }
  if (name == "apf") {
    PotentialField::Options o;
    r.take("k_attract", o.k_attract);
    r.take("k_repulse", o.k_repulse);
    r.take("influence", o.influence);
    r.take("vertical_scale", o.vertical_scale);
    r.take("arrive_radius", o.arrive_radius);
    r.take("max_speed", o.max_speed);
    r.finish();
    return std::make_unique<PotentialField>(drone, o);
  }
  if (name == "bvc") {
    BufferedVoronoi::Options o;
    r.take("ellipsoid_x", o.ellipsoid_radii.x());
    r.take("ellipsoid_y", o.ellipsoid_radii.y());
    r.take("ellipsoid_z", o.ellipsoid_radii.z());
    r.take("horizon", o.horizon);
    r.take("max_speed", o.max_speed);
    r.take("sidestep_threshold", o.sidestep_threshold);
    r.take("gain", o.gain);
    r.take("arrive_radius", o.arrive_radius);
    double iters = o.max_iterations;
    r.take("max_iterations", iters);
    o.max_iterations = static_cast<int>(iters);
    r.finish();
    return std::make_unique<BufferedVoronoi>(drone, o);
  }
  throw std::invalid_argument("unknown controller '" + name + "' (expected im, bvc or apf)");
}

}  // namespace windres::sim
