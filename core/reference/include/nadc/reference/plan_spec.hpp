#pragma once
// What a plan request asks for, checked in one place: the planner refuses and the `nadc plan`
// client rejects exactly the same requests, with the same reason (validatePlan).
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "nadc/base/types.hpp"
#include "nadc/reference/trajectory.hpp"
#include "nadc/reference/waypoint_trajectory.hpp"

namespace nadc {

enum class PlanKind { kFigureEight, kCircle, kLine, kWaypoints };

/// A requested plan in the robot's own area (the planner adds the robot's fleet offset).
struct PlanSpec {
  PlanKind kind{PlanKind::kCircle};
  double speed_mps{1.0};      ///< figure-eight: peak; circle, line: constant; waypoints: limit
  double accel_mps2{0.5};     ///< acceleration limit of the join and of a waypoint path [m/s²]
  double amplitude_x_m{3.0};  ///< figure-eight [m]
  double amplitude_y_m{4.0};  ///< figure-eight [m]
  double radius_m{2.0};       ///< circle [m]
  double heading_rad{0.0};    ///< line [rad]
  double origin_x_m{0.0};     ///< translation of the curve [m]
  double origin_y_m{0.0};     ///< [m]
  std::vector<Eigen::Vector2d> waypoints_m;  ///< waypoints: the path [m]
};

/// Bounds beyond which a request is absurd for this robot class.
inline constexpr double kPlanMaxSpeed_mps = 10.0;
inline constexpr double kPlanMaxAccel_mps2 = 10.0;
inline constexpr double kPlanMaxExtent_m = 1e4;  ///< amplitudes, radius, |origin|, |waypoint|
inline constexpr double kPlanMaxHeading_rad = 1e3;

/// An analytic curve or a waypoint path: what a plan follows after its join.
using PlanCurve = std::variant<TrajectoryConfig, WaypointTrajectory>;

/// The curve of `spec` translated by `offset_m` (the robot's fleet offset), or std::nullopt with
/// the reason in `why` when the request is invalid: non-finite or out-of-range numbers, a
/// radius or amplitude ≤ 0, fewer than 2 distinct waypoints, or a curve whose own acceleration
/// exceeds the acceleration limit. The only plan validation (planner and client).
std::optional<PlanCurve> makePlanCurve(const PlanSpec& spec, const Eigen::Vector2d& offset_m,
                                       std::string& why);

/// Empty when `spec` is a valid plan; otherwise the reason (what makePlanCurve says).
std::string validatePlan(const PlanSpec& spec);

/// The reference of `curve` at curve time t_s.
ReferencePoint sampleCurve(const PlanCurve& curve, double t_s);

/// The name of a kind as the client spells it (figure8, circle, line, waypoints).
const char* planKindName(PlanKind kind);

}  // namespace nadc
