#include "nadc/robot/robot_simulator.hpp"

#include <cstdlib>
#include <utility>

#include "nadc/robot/actuator.hpp"

namespace nadc {

RobotSimulator::RobotSimulator(const RobotSimulatorConfig& config, const PlantState& initial,
                               std::uint64_t noise_seed)
    : RobotSimulator(config,
                     std::make_unique<AnalyticPlant>(config.params, initial, config.substep_s),
                     noise_seed) {}

RobotSimulator::RobotSimulator(const RobotSimulatorConfig& config,
                               std::unique_ptr<PlantEngine> plant, std::uint64_t noise_seed)
    : config_(config),
      params_(config.params),
      plant_(std::move(plant)),
      pending_(scheduledEvents(config.disturbances)),
      rng_(noise_seed) {
  if (!plant_) std::abort();  // a broken invariant of the caller, not user input
}

Measurement RobotSimulator::sample() {
  const PlantState& s = plant_->state();
  Measurement m{poseOf(s), wheelVelocityOf(s)};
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
  pending_.applyDue(
      step_, config_.T_s, params_,
      [this](const DisturbanceEvent& e, const RobotParams& after) { plant_->apply(e, after); });
  last_applied_ = saturateTorque(tau_cmd_Nm, config_.torque_limit_Nm);
  plant_->advance(last_applied_, config_.T_s);
  ++step_;
  return last_applied_;
}

}  // namespace nadc
