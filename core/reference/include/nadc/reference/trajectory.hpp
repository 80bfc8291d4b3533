#pragma once
// Time-parametrised reference trajectories with analytic v_r, ω_r and (unwrapped) φ_r.
#include "nadc/reference/reference_point.hpp"

namespace nadc {

enum class TrajectoryKind { kFigureEight, kCircle, kLine };

/// Scenario keys trajectory.* (defaults in core/scenario/src/scenario_keys.cpp, the paper's
/// figure-eight: paperScenario().trajectory); a default-constructed config is all zero.
struct TrajectoryConfig {
  TrajectoryKind kind{};
  double speed_mps{};      ///< figure-eight: peak speed; circle, line: constant speed [m/s]
  double amplitude_x_m{};  ///< figure-eight: x_r = A_x sin(a t) [m]
  double amplitude_y_m{};  ///< figure-eight: y_r = A_y sin(2 a t) [m]
  double radius_m{};       ///< circle radius [m] (counter-clockwise, starts heading +x)
  double heading_rad{};    ///< line heading [rad]
  double origin_x_m{};     ///< translation of the whole curve [m]
  double origin_y_m{};     ///< [m]
};

/// The reference at time t_s.
ReferencePoint sampleTrajectory(const TrajectoryConfig& config, double t_s);

/// Figure-eight frequency a = v_peak / √(A_x² + (2 A_y)²) [rad/s] (peak speed at t = 0).
double figureEightFrequency(const TrajectoryConfig& config);

}  // namespace nadc
