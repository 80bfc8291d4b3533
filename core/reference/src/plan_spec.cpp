#include "nadc/reference/plan_spec.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

namespace nadc {
namespace {

bool within(double v, double bound) { return std::isfinite(v) && std::abs(v) <= bound; }
bool positiveWithin(double v, double bound) { return within(v, bound) && v > 0; }

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// The largest acceleration magnitude along one period of the figure-eight
// x = A_x sin(a t), y = A_y sin(2 a t): |p̈|² = a⁴ (A_x² sin² θ + 16 A_y² sin² 2θ), θ = a t,
// sampled over a quarter period (it is symmetric) finely enough for a 1e-4 relative error.
double figureEightPeakAccel(const TrajectoryConfig& c) {
  const double a = figureEightFrequency(c);
  constexpr int kSamples = 2000;
  double peak2 = 0;
  for (int i = 0; i <= kSamples; ++i) {
    const double th = 0.5 * std::numbers::pi * i / kSamples;
    const double ax = c.amplitude_x_m * std::sin(th);
    const double ay = 4.0 * c.amplitude_y_m * std::sin(2.0 * th);
    peak2 = std::max(peak2, ax * ax + ay * ay);
  }
  return a * a * std::sqrt(peak2);
}

}  // namespace

const char* planKindName(PlanKind kind) {
  switch (kind) {
    case PlanKind::kFigureEight:
      return "figure8";
    case PlanKind::kCircle:
      return "circle";
    case PlanKind::kLine:
      return "line";
    case PlanKind::kWaypoints:
      return "waypoints";
  }
  return "?";
}

std::optional<PlanCurve> makePlanCurve(const PlanSpec& s, const Eigen::Vector2d& offset_m,
                                       std::string& why) {
  const std::string kind = planKindName(s.kind);
  const auto refuse = [&](const std::string& reason) -> std::optional<PlanCurve> {
    why = kind + ": " + reason;
    return std::nullopt;
  };
  if (!positiveWithin(s.speed_mps, kPlanMaxSpeed_mps)) {
    return refuse("speed " + number(s.speed_mps) + " m/s is not in (0, " +
                  number(kPlanMaxSpeed_mps) + "]");
  }
  if (!positiveWithin(s.accel_mps2, kPlanMaxAccel_mps2)) {
    return refuse("acceleration limit " + number(s.accel_mps2) + " m/s^2 is not in (0, " +
                  number(kPlanMaxAccel_mps2) + "]");
  }
  if (!offset_m.allFinite()) return refuse("the fleet offset is not finite");
  if (s.kind == PlanKind::kWaypoints) {
    std::vector<Eigen::Vector2d> points;
    for (std::size_t i = 0; i < s.waypoints_m.size(); ++i) {
      const Eigen::Vector2d& p = s.waypoints_m[i];
      if (!within(p.x(), kPlanMaxExtent_m) || !within(p.y(), kPlanMaxExtent_m)) {
        return refuse("point " + std::to_string(i + 1) + " (" + number(p.x()) + ", " +
                      number(p.y()) + ") is not finite within " + number(kPlanMaxExtent_m) + " m");
      }
      points.emplace_back(p + offset_m);
    }
    std::string path_why;
    auto path =
        WaypointTrajectory::make(points, WaypointLimits{s.speed_mps, s.accel_mps2}, path_why);
    if (!path) return refuse(path_why);
    return PlanCurve{std::move(*path)};
  }
  if (!within(s.origin_x_m, kPlanMaxExtent_m) || !within(s.origin_y_m, kPlanMaxExtent_m)) {
    return refuse("origin (" + number(s.origin_x_m) + ", " + number(s.origin_y_m) +
                  ") is not finite within " + number(kPlanMaxExtent_m) + " m");
  }
  TrajectoryConfig c;
  c.speed_mps = s.speed_mps;
  c.origin_x_m = s.origin_x_m + offset_m.x();
  c.origin_y_m = s.origin_y_m + offset_m.y();
  switch (s.kind) {
    case PlanKind::kFigureEight: {
      if (!positiveWithin(s.amplitude_x_m, kPlanMaxExtent_m) ||
          !positiveWithin(s.amplitude_y_m, kPlanMaxExtent_m)) {
        return refuse("amplitudes (" + number(s.amplitude_x_m) + ", " + number(s.amplitude_y_m) +
                      ") m are not in (0, " + number(kPlanMaxExtent_m) + "]");
      }
      c.kind = TrajectoryKind::kFigureEight;
      c.amplitude_x_m = s.amplitude_x_m;
      c.amplitude_y_m = s.amplitude_y_m;
      const double peak = figureEightPeakAccel(c);
      if (peak > s.accel_mps2) {
        return refuse("its peak acceleration " + number(peak) +
                      " m/s^2 exceeds the acceleration limit " + number(s.accel_mps2) +
                      " m/s^2 (lower the speed, raise the amplitudes or the limit)");
      }
      return PlanCurve{c};
    }
    case PlanKind::kCircle: {
      if (!positiveWithin(s.radius_m, kPlanMaxExtent_m)) {
        return refuse("radius " + number(s.radius_m) + " m is not in (0, " +
                      number(kPlanMaxExtent_m) + "]");
      }
      c.kind = TrajectoryKind::kCircle;
      c.radius_m = s.radius_m;
      const double centripetal = s.speed_mps * s.speed_mps / s.radius_m;  // v²/R
      if (centripetal > s.accel_mps2) {
        return refuse("its centripetal acceleration v^2/R = " + number(centripetal) +
                      " m/s^2 exceeds the acceleration limit " + number(s.accel_mps2) +
                      " m/s^2 (lower the speed, raise the radius or the limit)");
      }
      return PlanCurve{c};
    }
    case PlanKind::kLine:
      if (!within(s.heading_rad, kPlanMaxHeading_rad)) {
        return refuse("heading " + number(s.heading_rad) + " rad is not finite within " +
                      number(kPlanMaxHeading_rad));
      }
      c.kind = TrajectoryKind::kLine;
      c.heading_rad = s.heading_rad;
      return PlanCurve{c};
    case PlanKind::kWaypoints:
      break;
  }
  return refuse("unknown plan kind");
}

std::string validatePlan(const PlanSpec& spec) {
  std::string why;
  if (!makePlanCurve(spec, Eigen::Vector2d::Zero(), why) && why.empty()) why = "invalid plan";
  return why;
}

ReferencePoint sampleCurve(const PlanCurve& curve, double t_s) {
  if (const auto* c = std::get_if<TrajectoryConfig>(&curve)) return sampleTrajectory(*c, t_s);
  return std::get<WaypointTrajectory>(curve).sample(t_s);
}

}  // namespace nadc
