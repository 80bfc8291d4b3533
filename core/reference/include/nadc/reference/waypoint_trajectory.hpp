#pragma once
// A waypoint path turned into a smooth, time-parametrised reference: a Catmull–Rom spline
// through the waypoints (C¹, so the heading is continuous), travelled with a speed profile
// that starts and ends at rest and respects a speed limit, a tangential acceleration limit
// and a lateral acceleration limit (v ≤ √(a_max / |κ|)).
#include <optional>
#include <string>
#include <vector>

#include "nadc/base/types.hpp"
#include "nadc/reference/reference_point.hpp"

namespace nadc {

struct WaypointLimits {
  double speed_mps{0.5};   ///< [m/s] v_max
  double accel_mps2{0.5};  ///< [m/s²] tangential and lateral acceleration limit
};

class WaypointTrajectory {
 public:
  /// The trajectory through `waypoints` (≥ 2 distinct points, finite, limits > 0);
  /// std::nullopt with the reason in `why` otherwise.
  static std::optional<WaypointTrajectory> make(const std::vector<Eigen::Vector2d>& waypoints,
                                                const WaypointLimits& limits, std::string& why);

  /// The reference at plan time t_s (before 0: the start at rest; after the end: the last
  /// waypoint at rest). φ_r is unwrapped along the path.
  ReferencePoint sample(double t_s) const;
  double duration_s() const { return time_.back(); }
  double length_m() const { return arc_.back(); }

 private:
  WaypointTrajectory() = default;

  // Tables over the path, one entry per sample point i: arc length, time, position,
  // unwrapped heading, speed and curvature.
  std::vector<double> arc_, time_, heading_, speed_, curvature_;
  std::vector<Eigen::Vector2d> point_;
};

}  // namespace nadc
