#pragma once
// The simulated robot as a sampled-data system: continuous plant (an engine:
// plant_engine.hpp), actuator saturation, zero-order-held torque, scheduled and injected
// disturbances, noisy sampling.
#include <cstdint>
#include <memory>

#include "nadc/base/random.hpp"
#include "nadc/robot/disturbance.hpp"
#include "nadc/robot/plant.hpp"
#include "nadc/robot/plant_engine.hpp"

namespace nadc {

/// Scenario keys noise.* (defaults in core/scenario/src/scenario_keys.cpp); default-constructed:
/// off.
struct MeasurementNoise {
  double sigma_xy_m{};      ///< [m] on x and y
  double sigma_phi_rad{};   ///< [rad] on φ
  double sigma_nu_radps{};  ///< [rad/s] on each wheel velocity
  bool enabled{};
};

struct RobotSimulatorConfig {
  RobotParams params{};  ///< the robot at t = 0
  DisturbanceSchedule disturbances{};
  MeasurementNoise noise{};
  double T_s{};              ///< [s] sampling interval
  double substep_s{};        ///< [s] longest RK4 substep
  double torque_limit_Nm{};  ///< [N·m] per wheel
};

struct Measurement {
  Pose pose{0, 0, 0};   ///< sampled p_k (noisy)
  Vec2 nu_radps{0, 0};  ///< sampled ν_k (noisy)
};

class RobotSimulator {
 public:
  /// The analytic plant (AnalyticPlant) from `initial`.
  RobotSimulator(const RobotSimulatorConfig& config, const PlantState& initial,
                 std::uint64_t noise_seed);
  /// Another engine (not null), already at the initial state.
  RobotSimulator(const RobotSimulatorConfig& config, std::unique_ptr<PlantEngine> plant,
                 std::uint64_t noise_seed);

  /// The noisy sample of the current state (advances the noise stream).
  Measurement sample();
  /// Saturates τ, applies due disturbances, integrates [t_k, t_{k+1}); returns the torque
  /// applied. No allocation.
  Vec2 advance(const Vec2& tau_cmd_Nm);
  /// Queues a disturbance; false when the queue is full.
  bool inject(const DisturbanceEvent& event) { return pending_.push(event); }

  const PlantState& state() const { return plant_->state(); }
  /// The analytic model's parameters with the disturbances applied so far.
  const RobotParams& params() const { return params_; }
  long step() const { return step_; }
  double time_s() const { return static_cast<double>(step_) * config_.T_s; }
  /// Torque applied on the last interval [t_{k−1}, t_k) (zero before the first).
  const Vec2& lastApplied() const { return last_applied_; }
  double torqueLimit() const { return config_.torque_limit_Nm; }

 private:
  RobotSimulatorConfig config_;
  RobotParams params_;
  std::unique_ptr<PlantEngine> plant_;
  DisturbanceQueue pending_;
  Vec2 last_applied_{0, 0};
  long step_{0};
  GaussianRng rng_;
};

}  // namespace nadc
