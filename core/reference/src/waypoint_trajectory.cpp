#include "nadc/reference/waypoint_trajectory.hpp"

#include <algorithm>
#include <cmath>

namespace nadc {

namespace {

constexpr int kSamplesPerSegment = 200;

/// Uniform Catmull–Rom point and first two derivatives on segment p1 → p2, u ∈ [0, 1].
void catmullRom(const Eigen::Vector2d& p0, const Eigen::Vector2d& p1, const Eigen::Vector2d& p2,
                const Eigen::Vector2d& p3, double u, Eigen::Vector2d& p, Eigen::Vector2d& dp,
                Eigen::Vector2d& ddp) {
  const Eigen::Vector2d a = 2.0 * p1;
  const Eigen::Vector2d b = p2 - p0;
  const Eigen::Vector2d c = 2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3;
  const Eigen::Vector2d d = -p0 + 3.0 * p1 - 3.0 * p2 + p3;
  p = 0.5 * (a + b * u + c * u * u + d * u * u * u);
  dp = 0.5 * (b + 2.0 * c * u + 3.0 * d * u * u);
  ddp = 0.5 * (2.0 * c + 6.0 * d * u);
}

double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

}  // namespace

std::optional<WaypointTrajectory> WaypointTrajectory::make(
    const std::vector<Eigen::Vector2d>& waypoints, const WaypointLimits& limits, std::string& why) {
  if (!(std::isfinite(limits.speed_mps) && limits.speed_mps > 0 &&
        std::isfinite(limits.accel_mps2) && limits.accel_mps2 > 0)) {
    why = "speed and acceleration limits must be finite and > 0";
    return std::nullopt;
  }
  std::vector<Eigen::Vector2d> pts;
  for (const Eigen::Vector2d& p : waypoints) {
    if (!p.allFinite()) {
      why = "waypoints must be finite";
      return std::nullopt;
    }
    if (pts.empty() || (p - pts.back()).norm() > 1e-6) pts.push_back(p);  // drop repeats
  }
  if (pts.size() < 2) {
    why = "a waypoint path needs at least 2 distinct points";
    return std::nullopt;
  }
  // Phantom end points continue the first and last segments straight.
  std::vector<Eigen::Vector2d> ext;
  ext.emplace_back(2.0 * pts.front() - pts[1]);
  ext.insert(ext.end(), pts.begin(), pts.end());
  ext.emplace_back(2.0 * pts.back() - pts[pts.size() - 2]);

  WaypointTrajectory w;
  double heading_prev = 0;
  for (std::size_t seg = 0; seg + 1 < pts.size(); ++seg) {
    for (int j = (seg == 0 ? 0 : 1); j <= kSamplesPerSegment; ++j) {
      const double u = static_cast<double>(j) / kSamplesPerSegment;
      Eigen::Vector2d p, dp, ddp;
      catmullRom(ext[seg], ext[seg + 1], ext[seg + 2], ext[seg + 3], u, p, dp, ddp);
      const double speed2 = dp.squaredNorm();
      const double kappa =
          speed2 > 1e-18 ? (dp.x() * ddp.y() - dp.y() * ddp.x()) / std::pow(speed2, 1.5) : 0.0;
      const double raw_heading = std::atan2(dp.y(), dp.x());
      const double heading =
          w.heading_.empty() ? raw_heading : heading_prev + wrap(raw_heading - heading_prev);
      heading_prev = heading;
      w.arc_.push_back(w.point_.empty() ? 0.0 : w.arc_.back() + (p - w.point_.back()).norm());
      w.point_.push_back(p);
      w.heading_.push_back(heading);
      w.curvature_.push_back(kappa);
    }
  }
  // Speed profile: the curvature limit, then forward and backward passes of v² ≤ v0² + 2 a Δs
  // so the profile starts and ends at rest and never asks for more than a_max.
  const std::size_t n = w.arc_.size();
  const double a = limits.accel_mps2;
  w.speed_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double k = std::abs(w.curvature_[i]);
    w.speed_[i] = k > 1e-9 ? std::min(limits.speed_mps, std::sqrt(a / k)) : limits.speed_mps;
  }
  w.speed_.front() = 0;
  w.speed_.back() = 0;
  for (std::size_t i = 1; i < n; ++i) {
    const double ds = w.arc_[i] - w.arc_[i - 1];
    w.speed_[i] = std::min(w.speed_[i], std::sqrt(w.speed_[i - 1] * w.speed_[i - 1] + 2 * a * ds));
  }
  for (std::size_t i = n - 1; i-- > 0;) {
    const double ds = w.arc_[i + 1] - w.arc_[i];
    w.speed_[i] = std::min(w.speed_[i], std::sqrt(w.speed_[i + 1] * w.speed_[i + 1] + 2 * a * ds));
  }
  // Time along the path: Δt = 2 Δs / (v_i + v_{i+1}) (constant acceleration on each piece).
  w.time_.resize(n);
  w.time_[0] = 0;
  for (std::size_t i = 1; i < n; ++i) {
    const double ds = w.arc_[i] - w.arc_[i - 1];
    const double v_sum = w.speed_[i - 1] + w.speed_[i];
    w.time_[i] = w.time_[i - 1] + (v_sum > 1e-12 ? 2 * ds / v_sum : 0.0);
  }
  return w;
}

ReferencePoint WaypointTrajectory::sample(double t_s) const {
  ReferencePoint r;
  if (!(t_s > 0)) {
    r.pose = Pose{point_.front().x(), point_.front().y(), heading_.front()};
    return r;
  }
  if (t_s >= time_.back()) {
    r.pose = Pose{point_.back().x(), point_.back().y(), heading_.back()};
    return r;
  }
  const auto it = std::upper_bound(time_.begin(), time_.end(), t_s);
  const std::size_t i = static_cast<std::size_t>(it - time_.begin()) - 1;
  const double dt = time_[i + 1] - time_[i];
  // Constant acceleration on the piece: s(τ) = v_i τ + ½ α τ², α = (v_{i+1} − v_i)/Δt.
  const double tau = t_s - time_[i];
  const double alpha = dt > 0 ? (speed_[i + 1] - speed_[i]) / dt : 0.0;
  const double ds = arc_[i + 1] - arc_[i];
  const double s = std::min(ds, speed_[i] * tau + 0.5 * alpha * tau * tau);
  const double f = ds > 0 ? s / ds : 0.0;
  const Eigen::Vector2d p = point_[i] + f * (point_[i + 1] - point_[i]);
  const double v = speed_[i] + alpha * tau;
  const double kappa = curvature_[i] + f * (curvature_[i + 1] - curvature_[i]);
  r.pose = Pose{p.x(), p.y(), heading_[i] + f * (heading_[i + 1] - heading_[i])};
  r.v_mps = v;
  r.omega_radps = v * kappa;
  return r;
}

}  // namespace nadc
