#pragma once
// Time-parametrised reference trajectories with analytic v_r, ω_r and (unwrapped) φ_r.
#include "nadc/reference/reference_point.hpp"

namespace nadc {

enum class TrajectoryKind { kFigureEight, kCircle, kLine };

struct TrajectoryConfig {
  TrajectoryKind kind{TrajectoryKind::kFigureEight};
  double speed_mps{1.2};      ///< figure-eight: peak speed; circle, line: constant speed [m/s]
  double amplitude_x_m{3.0};  ///< figure-eight: x_r = A_x sin(a t) [m]
  double amplitude_y_m{4.0};  ///< figure-eight: y_r = A_y sin(2 a t) [m]
  double radius_m{2.0};       ///< circle radius [m] (counter-clockwise, starts heading +x)
  double heading_rad{0.0};    ///< line heading [rad]
  double origin_x_m{0.0};     ///< translation of the whole curve [m]
  double origin_y_m{0.0};     ///< [m]
};

/// The reference at time t_s.
ReferencePoint sampleTrajectory(const TrajectoryConfig& config, double t_s);

/// Figure-eight frequency a = v_peak / √(A_x² + (2 A_y)²) [rad/s] (peak speed at t = 0).
double figureEightFrequency(const TrajectoryConfig& config);

}  // namespace nadc
