#include "nadc/robot/robot_simulator.hpp"

#include "nadc/robot/actuator.hpp"

namespace nadc {

// PlantState is a fixed-size Eigen vector: nothing on the heap to move, and Eigen's rule is
// to pass it by reference.
// NOLINTNEXTLINE(modernize-pass-by-value)
RobotSimulator::RobotSimulator(const RobotSimulatorConfig& config, const PlantState& initial,
                               std::uint64_t noise_seed)
    : config_(config),
      params_(config.params),
      dynamics_(RobotDynamics::from(config.params)),
      pending_(scheduledEvents(config.disturbances)),
      state_(initial),
      rng_(noise_seed) {}

Measurement RobotSimulator::sample() {
  Measurement m{poseOf(state_), wheelVelocityOf(state_)};
  if (config_.noise.enabled) {
    m.pose(0) += rng_.normal(config_.noise.sigma_xy_m);
    m.pose(1) += rng_.normal(config_.noise.sigma_xy_m);
    m.pose(2) += rng_.normal(config_.noise.sigma_phi_rad);
    m.nu_radps(0) += rng_.normal(config_.noise.sigma_nu_radps);
    m.nu_radps(1) += rng_.normal(config_.noise.sigma_nu_radps);
  }
  return m;
}

Vec2 RobotSimulator::advance(const Vec2& tau_cmd_Nm) {
  if (pending_.applyDue(step_, config_.T_s, params_)) dynamics_ = RobotDynamics::from(params_);
  last_applied_ = saturateTorque(tau_cmd_Nm, config_.torque_limit_Nm);
  state_ =
      integrateInterval(params_, dynamics_, state_, last_applied_, config_.T_s, config_.substep_s);
  ++step_;
  return last_applied_;
}

}  // namespace nadc
