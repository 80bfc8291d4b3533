#include "nadc/reference/trajectory.hpp"

#include <cmath>
#include <numbers>

namespace nadc {
namespace {

constexpr double kPi = std::numbers::pi;

// Reference from position derivatives: v = ‖ṗ‖, φ = atan2(ẏ, ẋ) + 2π·turns,
// ω = (ẋ ÿ − ẏ ẍ)/(ẋ² + ẏ²).
ReferencePoint fromDerivatives(double x, double y, double dx, double dy, double ddx, double ddy,
                               double turns) {
  ReferencePoint r;
  const double speed2 = dx * dx + dy * dy;
  r.pose << x, y, std::atan2(dy, dx) + 2.0 * kPi * turns;
  r.v_mps = std::sqrt(speed2);
  r.omega_radps = speed2 > 0.0 ? (dx * ddy - dy * ddx) / speed2 : 0.0;
  return r;
}

// The figure-eight's heading crosses the branch cut of atan2 (ẏ = 0 with ẋ < 0) twice per
// period: downwards at a t = 3π/4 and back at a t = 5π/4 (mod 2π). Between the two the
// unwrapped heading is atan2 − 2π, so it stays continuous.
double figureEightTurns(double phase) {
  const double p = phase - 2.0 * kPi * std::floor(phase / (2.0 * kPi));
  return (p > 0.75 * kPi && p <= 1.25 * kPi) ? -1.0 : 0.0;
}

}  // namespace

double figureEightFrequency(const TrajectoryConfig& c) {
  return c.speed_mps / std::hypot(c.amplitude_x_m, 2.0 * c.amplitude_y_m);
}

ReferencePoint sampleTrajectory(const TrajectoryConfig& c, double t) {
  ReferencePoint r;
  switch (c.kind) {
    case TrajectoryKind::kFigureEight: {
      // x = A_x sin(a t), y = A_y sin(2 a t).
      const double a = figureEightFrequency(c), ph = a * t;
      const double ax = c.amplitude_x_m, ay = c.amplitude_y_m;
      r = fromDerivatives(ax * std::sin(ph), ay * std::sin(2 * ph), ax * a * std::cos(ph),
                          2 * ay * a * std::cos(2 * ph), -ax * a * a * std::sin(ph),
                          -4 * ay * a * a * std::sin(2 * ph), figureEightTurns(ph));
      break;
    }
    case TrajectoryKind::kCircle: {
      // Counter-clockwise from (0, −R) heading +x: φ_r = ω t, unwrapped by construction.
      const double w = c.speed_mps / c.radius_m;
      r.pose << c.radius_m * std::sin(w * t), -c.radius_m * std::cos(w * t), w * t;
      r.v_mps = c.speed_mps;
      r.omega_radps = w;
      break;
    }
    case TrajectoryKind::kLine:
      r.pose << c.speed_mps * t * std::cos(c.heading_rad),
          c.speed_mps * t * std::sin(c.heading_rad), c.heading_rad;
      r.v_mps = c.speed_mps;
      r.omega_radps = 0.0;
      break;
  }
  r.pose(0) += c.origin_x_m;
  r.pose(1) += c.origin_y_m;
  return r;
}

}  // namespace nadc
