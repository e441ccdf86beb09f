#include "windres/sim/integrator.hpp"

#include <algorithm>

#include "windres/sim/tracking_controller.hpp"

namespace windres::sim {

Integrator::Integrator(const StepSettings& settings, const Scenario& scenario, const SimConfig& config,
                       const DownwashModel& model)
    : s_(settings),
      scenario_(scenario),
      cfg_(config),
      model_(model),
      rejection_(config.rejection_reserve_horizontal > 0.0 || config.rejection_reserve_vertical > 0.0),
      rejection_gain_(std::min(1.0, config.dt / config.rejection_time_constant)) {}

RangeOutcome Integrator::step(const SwarmState& now, SwarmState& next, int begin, int end,
                              const std::vector<Command>& commands, const Disturbances& external,
                              std::vector<Eigen::Vector3d>& estimates, double t1, const SwarmState* reference) const {
  const double dt = s_.dt;
  const bool noise = cfg_.noise_std > 0.0;
  RangeOutcome out;  // kept in registers (the state arrays are written in the loop)
  for (int i = begin; i < end; ++i) {
    Eigen::Vector3d p_next, v_next;
    if (s_.scripted[i]) {
      p_next = scenario_.scripted[i].position(t1);
      v_next = scenario_.scripted[i].velocity(t1);
    } else {
      const Eigen::Vector3d pi = now.p[i];
      const Eigen::Vector3d vi = now.v[i];
      const Eigen::Vector3d di = estimates[i];
      Eigen::Vector3d a = tracking_acceleration(commands[i], pi, vi, scenario_.drone.limits, cfg_.gains, dt);
      Eigen::Vector3d push = Eigen::Vector3d::Zero();
      if (s_.wind) push += model_.push(Eigen::Vector3d(0.0, 0.0, external.air[i]));
      if (noise) push += external.noise[i];
      if (rejection_) a -= clamp_split(di, cfg_.rejection_reserve_horizontal, cfg_.rejection_reserve_vertical);
      a += push;
      if (rejection_) estimates[i] = di + rejection_gain_ * (push - di);
      v_next = vi + a * dt;
      p_next = pi + v_next * dt;
      if (out.diverged < 0 && !p_next.allFinite()) out.diverged = i;
    }
    next.p[i] = p_next;
    next.v[i] = v_next;
    if (s_.shape) next.speed[i] = v_next.norm();
    if (reference) out.drift.add(p_next - reference->p[i], v_next - reference->v[i]);
  }
  return out;
}

}  // namespace windres::sim
