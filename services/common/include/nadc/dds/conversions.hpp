#pragma once
// IDL ↔ core conversions, and the validation of incoming samples: a non-finite or absurd
// value is refused at the adapter (and counted by the caller), never handed to core.
#include <cstdint>
#include <optional>
#include <string>

#include "diagnostics.h"
#include "disturbance.h"
#include "gate_status.h"
#include "health_status.h"
#include "nadc/control/dynamic_controller.hpp"
#include "nadc/control/kinematic_controller.hpp"
#include "nadc/health/command_gate.hpp"
#include "nadc/health/health_rules.hpp"
#include "nadc/reference/plan_spec.hpp"
#include "nadc/reference/trajectory.hpp"
#include "nadc/robot/plant.hpp"
#include "nadc/robot/robot_simulator.hpp"
#include "plan_request.h"
#include "reference.h"
#include "robot_state.h"
#include "wheel_torque.h"

namespace nadc::dds {

/// Upper bounds of what a sample may carry (far beyond any sane robot).
inline constexpr double kMaxPosition_m = 1e6;
inline constexpr double kMaxAngle_rad = 1e6;  ///< φ_r is unwrapped
inline constexpr double kMaxSpeed = 1e4;      ///< [m/s], [rad/s]
inline constexpr double kMaxTorque_Nm = 1e6;

msg::GateLevelCode toMsg(GateLevel level);
/// nullopt for a code this build does not know (a newer peer's, or garbage).
std::optional<GateLevel> toCore(msg::GateLevelCode code);

msg::HealthLevel toMsg(HealthLevel level);
/// nullopt for a level this build does not know (a newer peer's, or garbage).
std::optional<HealthLevel> toCore(msg::HealthLevel level);

msg::ReferencePoint toMsg(const ReferencePoint& ref);
ReferencePoint toCore(const msg::ReferencePoint& ref);

/// The RobotState of step k (sampled measurement, true state, torque applied before t_k).
msg::RobotState makeRobotState(std::uint32_t robot_id, long k, double t_s, const Measurement& m,
                               const PlantState& true_state, const Vec2& tau_applied_Nm);
/// The controller input of a state and reference.
ControllerInput makeControllerInput(const msg::RobotState& state, const msg::Reference& ref);
msg::WheelTorque makeWheelTorque(std::uint32_t robot_id, long k, const ControllerOutput& out);
/// Step k's diagnostics into `d`, every field but dropped_samples and missing_reference (the
/// adapter's). Reuses d's diag(P) storage: no allocation once `d` has held one.
void fillDiagnostics(std::uint32_t robot_id, long k, const ControllerOutput& out,
                     const ControllerState& state, msg::EstimatorDiagnostics& d);

bool isValid(const msg::RobotState& s);
bool isValid(const msg::Reference& r);
bool isValid(const msg::WheelTorque& w);
bool isValid(const msg::EstimatorDiagnostics& d);

/// The core event of a Disturbance (`now_s`: the plant's current time, used when d.now);
/// std::nullopt (with the reason in `why`) when a value is out of range.
std::optional<DisturbanceEvent> toCore(const msg::Disturbance& d, double now_s, std::string& why);

/// The plan a PlanRequest asks for (the robot's own area, before its fleet offset), or
/// std::nullopt with the reason in `why` for an unknown kind; the values are checked by
/// makePlanCurve/validatePlan (planner and client alike).
std::optional<PlanSpec> toCore(const msg::PlanRequest& p, std::string& why);
/// The PlanRequest of `spec`; robot_id and plan_id are the caller's. At most
/// msg::WAYPOINTS_MAX waypoints (the caller checks).
msg::PlanRequest toMsg(const PlanSpec& spec);

}  // namespace nadc::dds
