#include "nadc/reference/plan_transition.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

namespace nadc {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kTableSamples = 400;    // dense samples of a join (heading table, limit checks)
constexpr int kCoarseSamples = 24;    // the first, coarse limit check of a candidate
constexpr double kDiffStep_s = 1e-3;  // central difference of v_r
constexpr double kMinJoin_s = 0.5;
constexpr double kMinBrake_s = 0.02;  // a brake from a slow, decelerating reference is short
constexpr double kMaxJoin_s = 60.0;
constexpr double kJoinGrowth = 1.06;  // geometric grid of join durations
constexpr int kJoinPoints = 120;      // candidate join times on the new curve
constexpr double kLineHorizon_s = 40.0;
constexpr double kSlack = 1e-9;  // relative slack of the limit checks

double unwrapNear(double raw, double previous) {
  return previous + std::remainder(raw - previous, 2.0 * kPi);
}

Eigen::Vector2d unit(double heading) { return {std::cos(heading), std::sin(heading)}; }

double durationOf(const QuinticJoin& q) { return q.duration_s(); }
double durationOf(const TurnInPlace& t) { return t.duration_s; }

// The curve's period if it repeats (circle, figure-eight), else 0.
double periodOf(const PlanCurve& curve) {
  if (const auto* c = std::get_if<TrajectoryConfig>(&curve)) {
    if (c->kind == TrajectoryKind::kCircle) return 2.0 * kPi * c->radius_m / c->speed_mps;
    if (c->kind == TrajectoryKind::kFigureEight) return 2.0 * kPi / figureEightFrequency(*c);
  }
  return 0.0;
}

}  // namespace

MotionState motionOf(const std::function<ReferencePoint(double)>& reference, double t_s) {
  const ReferencePoint r = reference(t_s);
  const double v_dot = (reference(t_s + kDiffStep_s).v_mps - reference(t_s - kDiffStep_s).v_mps) /
                       (2.0 * kDiffStep_s);
  const Eigen::Vector2d t_hat = unit(r.pose(2));
  const Eigen::Vector2d n_hat{-t_hat.y(), t_hat.x()};
  MotionState m;
  m.p_m = r.pose.head<2>();
  m.v_mps = r.v_mps * t_hat;
  m.a_mps2 = v_dot * t_hat + r.v_mps * r.omega_radps * n_hat;
  m.heading_rad = r.pose(2);
  return m;
}

namespace {

std::array<Eigen::Vector2d, 6> quinticCoefficients(const MotionState& from, const MotionState& to,
                                                   double D) {
  // Quintic Hermite interpolation of (p, ṗ, p̈) at τ = 0 and τ = D.
  const double D2 = D * D, D3 = D2 * D;
  const Eigen::Vector2d dp = to.p_m - from.p_m;
  const Eigen::Vector2d &v0 = from.v_mps, &v1 = to.v_mps, &a0 = from.a_mps2, &a1 = to.a_mps2;
  return {from.p_m,
          v0,
          0.5 * a0,
          (20.0 * dp - (8.0 * v1 + 12.0 * v0) * D - (3.0 * a0 - a1) * D2) / (2.0 * D3),
          (-30.0 * dp + (14.0 * v1 + 16.0 * v0) * D + (3.0 * a0 - 2.0 * a1) * D2) / (2.0 * D3 * D),
          (12.0 * dp - 6.0 * (v1 + v0) * D - (a0 - a1) * D2) / (2.0 * D3 * D2)};
}

Eigen::Vector2d velocityOf(const std::array<Eigen::Vector2d, 6>& c, double t) {
  return c[1] + t * (2.0 * c[2] + t * (3.0 * c[3] + t * (4.0 * c[4] + t * 5.0 * c[5])));
}
Eigen::Vector2d accelerationOf(const std::array<Eigen::Vector2d, 6>& c, double t) {
  return 2.0 * c[2] + t * (6.0 * c[3] + t * (12.0 * c[4] + t * 20.0 * c[5]));
}

// Every one of `samples` + 1 equal steps keeps |v| ≤ v_max, |a| ≤ a_max, and inside the join
// v > 0 and |ω| = |v⃗ × a⃗| / v² ≤ ω_max, and φ_r turns by ≤ ω_max D / samples per step.
bool keepsLimits(const std::array<Eigen::Vector2d, 6>& c, double D, const JoinLimits& limits,
                 int samples) {
  const double v_max = limits.speed_mps * (1 + kSlack), a_max = limits.accel_mps2 * (1 + kSlack);
  const double w_max = limits.turn_rate_radps * (1 + kSlack);
  Eigen::Vector2d previous_v = velocityOf(c, 0.0);
  for (int i = 0; i <= samples; ++i) {
    const double t = D * i / samples;
    const Eigen::Vector2d v = velocityOf(c, t), a = accelerationOf(c, t);
    const double speed2 = v.squaredNorm();
    if (speed2 > v_max * v_max || a.squaredNorm() > a_max * a_max) return false;
    if (i > 0 && i < samples) {
      // No stop, no reversal inside: v ≠ 0, and from one step to the next its direction turns
      // by < 90° and by ≤ ω_max Δτ (so no fast turn near a stop hides between samples); an end
      // may be at rest (a join from or to rest starts or ends with a tiny speed).
      if (!(speed2 > 0.0)) return false;
      if (std::abs(v.x() * a.y() - v.y() * a.x()) > w_max * speed2) return false;
    }
    if (i > 0 && speed2 > 0.0 && previous_v.squaredNorm() > 0.0) {
      const double dot = v.dot(previous_v);
      const double cross = previous_v.x() * v.y() - previous_v.y() * v.x();
      if (!(dot > 0.0) || std::atan2(std::abs(cross), dot) > w_max * D / samples) return false;
    }
    previous_v = v;
  }
  return true;
}

}  // namespace

QuinticJoin::QuinticJoin(const MotionState& from, const MotionState& to, double duration_s)
    : duration_s_(duration_s) {
  const auto c = quinticCoefficients(from, to, duration_s);
  std::copy(c.begin(), c.end(), c_);
  const double D = duration_s;
  heading_table_.resize(kTableSamples + 1);
  double previous = from.heading_rad;
  for (int i = 0; i <= kTableSamples; ++i) {
    const Eigen::Vector2d v = velocity(D * i / kTableSamples);
    // At rest (an end at v = 0) the heading is the end state's own.
    const double raw = v.squaredNorm() > 1e-18 ? std::atan2(v.y(), v.x())
                       : i == kTableSamples    ? to.heading_rad
                                               : previous;
    previous = unwrapNear(raw, previous);
    heading_table_[static_cast<std::size_t>(i)] = previous;
  }
}

Eigen::Vector2d QuinticJoin::position(double t) const {
  return c_[0] + t * (c_[1] + t * (c_[2] + t * (c_[3] + t * (c_[4] + t * c_[5]))));
}
Eigen::Vector2d QuinticJoin::velocity(double t) const {
  return c_[1] + t * (2.0 * c_[2] + t * (3.0 * c_[3] + t * (4.0 * c_[4] + t * 5.0 * c_[5])));
}
Eigen::Vector2d QuinticJoin::acceleration(double t) const {
  return 2.0 * c_[2] + t * (6.0 * c_[3] + t * (12.0 * c_[4] + t * 20.0 * c_[5]));
}

ReferencePoint QuinticJoin::sample(double tau_s) const {
  const double t = std::clamp(tau_s, 0.0, duration_s_);
  const Eigen::Vector2d p = position(t), v = velocity(t), a = acceleration(t);
  const double speed2 = v.squaredNorm();
  // The table's heading nearest in time, then the sample's own direction unwrapped near it.
  const double f = t / duration_s_ * kTableSamples;
  const auto i = static_cast<std::size_t>(std::clamp(std::lround(f), 0L, long{kTableSamples}));
  const double heading =
      speed2 > 1e-18 ? unwrapNear(std::atan2(v.y(), v.x()), heading_table_[i]) : heading_table_[i];
  ReferencePoint r;
  r.pose = Pose{p.x(), p.y(), heading};
  r.v_mps = std::sqrt(speed2);
  r.omega_radps = speed2 > 1e-18 ? (v.x() * a.y() - v.y() * a.x()) / speed2 : 0.0;
  return r;
}

bool QuinticJoin::within(const JoinLimits& limits) const {
  std::array<Eigen::Vector2d, 6> c;
  std::copy(std::begin(c_), std::end(c_), c.begin());
  return keepsLimits(c, duration_s_, limits, kTableSamples);
}

double QuinticJoin::peakSpeed() const {
  double m = 0;
  for (int i = 0; i <= kTableSamples; ++i)
    m = std::max(m, velocity(duration_s_ * i / kTableSamples).norm());
  return m;
}
double QuinticJoin::peakAccel() const {
  double m = 0;
  for (int i = 0; i <= kTableSamples; ++i)
    m = std::max(m, acceleration(duration_s_ * i / kTableSamples).norm());
  return m;
}
double QuinticJoin::peakTurnRate() const {
  double m = 0;
  for (int i = 0; i <= kTableSamples; ++i)
    m = std::max(m, std::abs(sample(duration_s_ * i / kTableSamples).omega_radps));
  return m;
}

ReferencePoint TurnInPlace::sample(double tau_s) const {
  const double u = std::clamp(tau_s / duration_s, 0.0, 1.0);
  const double s = u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
  const double s_dot = 30.0 * u * u * (1.0 - u) * (1.0 - u) / duration_s;
  ReferencePoint r;
  r.pose = Pose{p_m.x(), p_m.y(), from_rad + (to_rad - from_rad) * s};
  r.v_mps = 0.0;
  r.omega_radps = (to_rad - from_rad) * s_dot;
  return r;
}

double Join::duration_s() const {
  double d = 0;
  for (const auto& piece : pieces)
    d += std::visit([](const auto& x) { return durationOf(x); }, piece);
  return d;
}

ReferencePoint Join::sample(double tau_s) const {
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const double d = std::visit([](const auto& x) { return durationOf(x); }, pieces[i]);
    if (tau_s < d || i + 1 == pieces.size())
      return std::visit([&](const auto& x) { return x.sample(tau_s); }, pieces[i]);
    tau_s -= d;
  }
  return ReferencePoint{};
}

namespace {

// The stop-and-turn fallback onto a curve that starts at rest (a waypoint path): a quintic
// brake to rest straight ahead (skipped when already at rest), a turn towards the path's start,
// a straight quintic rest-to-rest drive to it, a turn to its start heading. Every piece keeps
// `limits` (rest-to-rest over L in D: peak v = 1.875 L/D, peak a = 5.77 L/D²; a turn by Δ in
// T: peak ω = 1.875 |Δ| / T); std::nullopt only when no brake keeps them.
std::optional<Join> stopAndTurn(const MotionState& from, const PlanCurve& curve,
                                const JoinLimits& limits) {
  const ReferencePoint start = sampleCurve(curve, 0.0);
  Join join;
  join.curve_time_s = 0.0;
  MotionState rest;
  rest.p_m = from.p_m;
  rest.heading_rad = from.heading_rad;
  const double v0 = from.v_mps.norm();
  if (v0 > 0.0 || from.a_mps2.norm() > 0.0) {
    bool found = false;
    const Eigen::Vector2d ahead =
        v0 > 0.0 ? Eigen::Vector2d(from.v_mps / v0) : unit(from.heading_rad);
    const Eigen::Vector2d normal{-ahead.y(), ahead.x()};
    // Sideways the brake drifts by a_n D² / 10: the quintic from (0, 0, a_n) to (e, 0, 0) with
    // that e has v = a_n D u (1 − u)² (u + 2) / 2 ≥ 0 (u = τ/D): no sideways reversal, so
    // the heading settles smoothly as v → 0.
    const double drift = from.a_mps2.dot(normal) / 10.0;
    for (double D = kMinBrake_s; D <= kMaxJoin_s && !found; D *= kJoinGrowth) {
      for (const double f : {0.5, 0.45, 0.4, 0.55, 0.35, 0.3}) {  // stop distance f·v0·D
        MotionState to;
        to.p_m = from.p_m + f * v0 * D * ahead + drift * D * D * normal;
        to.heading_rad = from.heading_rad;
        const auto c = quinticCoefficients(from, to, D);
        if (!keepsLimits(c, D, limits, kCoarseSamples) ||
            !keepsLimits(c, D, limits, 10 * kTableSamples)) {
          continue;
        }
        // At rest its heading is the direction it stopped in (φ_r continuous at the stop).
        to.heading_rad = QuinticJoin(from, to, D).sample(D * (1.0 - 1e-6)).pose(2);
        join.pieces.emplace_back(QuinticJoin(from, to, D));
        rest.p_m = to.p_m;
        rest.heading_rad = to.heading_rad;
        found = true;
        break;
      }
    }
    if (!found) return std::nullopt;
  }
  const auto turn = [&](double from_rad, double to_rad) {
    const double T =
        std::max(kMinJoin_s, 1.875 * std::abs(to_rad - from_rad) / (0.5 * limits.turn_rate_radps));
    join.pieces.emplace_back(TurnInPlace{rest.p_m, from_rad, to_rad, T});
    rest.heading_rad = to_rad;
  };
  const Eigen::Vector2d gap = start.pose.head<2>() - rest.p_m;
  const double L = gap.norm();
  if (L > 1e-9) {
    turn(rest.heading_rad, unwrapNear(std::atan2(gap.y(), gap.x()), rest.heading_rad));
    // Rest to rest over L: D with 1.875 L/D ≤ v_max and 5.77 L/D² ≤ a_max (10/√3 = 5.77).
    const double D = std::max({kMinJoin_s, 1.875 * L / (0.999 * limits.speed_mps),
                               std::sqrt(10.0 / std::sqrt(3.0) * L / (0.999 * limits.accel_mps2))});
    MotionState to;
    to.p_m = start.pose.head<2>();
    to.heading_rad = rest.heading_rad;
    join.pieces.emplace_back(QuinticJoin(rest, to, D));
    rest.p_m = to.p_m;
  }
  turn(rest.heading_rad, unwrapNear(start.pose(2), rest.heading_rad));
  join.heading_offset_rad = rest.heading_rad - start.pose(2);
  return join;
}

}  // namespace

std::optional<Join> planJoin(const MotionState& from, const PlanCurve& curve,
                             const JoinLimits& limits, std::string& why) {
  if (!(from.p_m.allFinite() && from.v_mps.allFinite() && from.a_mps2.allFinite() &&
        std::isfinite(from.heading_rad))) {
    why = "the current reference is not finite";
    return std::nullopt;
  }
  const double period = periodOf(curve);
  double span = period;             // the join times tried on the new curve: [0, span)
  bool skip_costs = period == 0.0;  // on an open path every skipped second counts
  if (const auto* w = std::get_if<WaypointTrajectory>(&curve)) span = w->duration_s();
  if (span == 0.0) span = kLineHorizon_s;
  const auto curveAt = [&](double t) { return sampleCurve(curve, t); };
  const double speed_of = std::hypot(from.v_mps.x(), from.v_mps.y());
  std::optional<Join> best;
  double best_cost = std::numeric_limits<double>::infinity();
  for (int j = 0; j < kJoinPoints; ++j) {
    const double tau_j = span * (j + 0.5) / kJoinPoints;
    const double skip = skip_costs ? tau_j : 0.0;
    if (kMinJoin_s + skip >= best_cost) break;
    const MotionState to = motionOf(curveAt, tau_j);
    const ReferencePoint end = curveAt(tau_j);
    JoinLimits lim = limits;
    lim.speed_mps = std::max({lim.speed_mps, speed_of, to.v_mps.norm()});
    lim.accel_mps2 = std::max({lim.accel_mps2, from.a_mps2.norm(), to.a_mps2.norm()});
    const double w0 =
        speed_of > 1e-9
            ? std::abs(from.v_mps.x() * from.a_mps2.y() - from.v_mps.y() * from.a_mps2.x()) /
                  (speed_of * speed_of)
            : 0.0;
    lim.turn_rate_radps = std::max({lim.turn_rate_radps, w0, std::abs(end.omega_radps)});
    for (double D = kMinJoin_s; D <= kMaxJoin_s && D + skip < best_cost; D *= kJoinGrowth) {
      // A coarse check first (most candidates fail it), then the dense one.
      const auto c = quinticCoefficients(from, to, D);
      if (!keepsLimits(c, D, lim, kCoarseSamples) || !keepsLimits(c, D, lim, kTableSamples)) {
        continue;
      }
      QuinticJoin q(from, to, D);
      const double end_heading = q.sample(D).pose(2);
      const double offset = 2.0 * kPi * std::round((end_heading - end.pose(2)) / (2.0 * kPi));
      best = Join{{q}, tau_j, offset};
      best_cost = D + skip;
      break;
    }
  }
  const ReferencePoint start = sampleCurve(curve, 0.0);
  if (!best && start.v_mps == 0.0) {
    JoinLimits lim = limits;  // raised to the current reference's own, as above
    lim.speed_mps = std::max(lim.speed_mps, speed_of);
    lim.accel_mps2 = std::max(lim.accel_mps2, from.a_mps2.norm());
    if (speed_of > 1e-9) {
      lim.turn_rate_radps =
          std::max(lim.turn_rate_radps,
                   std::abs(from.v_mps.x() * from.a_mps2.y() - from.v_mps.y() * from.a_mps2.x()) /
                       (speed_of * speed_of));
    }
    best = stopAndTurn(from, curve, lim);
  }
  if (!best) {
    why = "no join of up to " + std::to_string(static_cast<int>(kMaxJoin_s)) +
          " s reaches the new path within the speed, acceleration and turn-rate limits";
  }
  return best;
}

}  // namespace nadc
