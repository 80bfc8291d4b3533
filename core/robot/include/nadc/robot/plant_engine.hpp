#pragma once
// The continuous-time robot behind the sampled-data simulator (robot_simulator.hpp): the
// analytic model (4), (6) integrated by RK4 (AnalyticPlant), or an independent physics engine
// outside the core (MuJoCo: plant_sim/mujoco). The simulator saturates the torque, applies
// the disturbances when they are due and samples with noise; an engine only integrates.
#include <cstdint>
#include <string>

#include "nadc/robot/disturbance.hpp"
#include "nadc/robot/plant.hpp"

namespace nadc {

/// Scenario key plant.engine: which engine runs the robot.
enum class PlantEngineKind { kModel, kMujoco };

/// Scenario keys plant.* (defaults in core/scenario/src/scenario_keys.cpp). All but `kind`
/// are for the MuJoCo engine: what the analytic model cannot express.
struct PlantEngineConfig {
  PlantEngineKind kind{};
  std::string mjcf_path;             ///< a user's MJCF robot; empty: generated from robot.*
  double floor_friction{};           ///< wheel–floor sliding friction coefficient
  double caster_friction{};          ///< caster–floor sliding friction coefficient (0: none)
  std::uint32_t casters{};           ///< passive casters: 1 (ahead) or 2 (ahead and behind)
  double caster_offset_m{};          ///< [m] P_o to each caster, along the heading
  double contact_time_constant_s{};  ///< [s] MuJoCo solref time constant (contact softness)
  double contact_damping_ratio{};    ///< MuJoCo solref damping ratio
};

class PlantEngine {
 public:
  virtual ~PlantEngine() = default;
  /// Integrates [t, t + T) under the held (already saturated) torque τ [N·m].
  /// No allocation, no exception.
  virtual void advance(const Vec2& tau_Nm, double T_s) = 0;
  /// A disturbance from now on; `after` is the analytic model's parameters with it applied
  /// (what the analytic engine integrates; a physics engine changes its own model instead).
  virtual void apply(const DisturbanceEvent& event, const RobotParams& after) = 0;
  /// s = [x, y, φ, θr, θl, νr, νl] of P_o now (φ continuous, not wrapped).
  virtual const PlantState& state() const = 0;
};

/// The analytic plant: (4) and (6) by RK4 with substeps no longer than substep_s.
class AnalyticPlant final : public PlantEngine {
 public:
  // PlantState is a fixed-size Eigen vector: passed by reference (Eigen's rule).
  AnalyticPlant(const RobotParams& params, const PlantState& initial, double substep_s);
  void advance(const Vec2& tau_Nm, double T_s) override;
  void apply(const DisturbanceEvent& event, const RobotParams& after) override;
  const PlantState& state() const override { return state_; }

 private:
  RobotParams params_;
  RobotDynamics dynamics_;
  PlantState state_;
  double substep_s_;
};

}  // namespace nadc
