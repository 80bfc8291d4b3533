#pragma once
// The join from where the reference is to a new plan (docs/MODEL.md, "Reference"): a quintic
// Hermite segment p(τ), τ ∈ [0, D], that matches position, velocity and acceleration of the
// current reference at τ = 0 and of the new curve at its join time τ_j at τ = D, so p_r, v_r,
// φ_r and ω_r are continuous at both ends. D and τ_j are chosen (smallest D + skipped path
// time) so that the whole segment keeps |v| ≤ v_max, |a| ≤ a_max and |ω| ≤ ω_max, sampled
// densely, and never stops or reverses inside (φ_r stays continuous).
#include <functional>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "nadc/base/types.hpp"
#include "nadc/reference/plan_spec.hpp"
#include "nadc/reference/reference_point.hpp"

namespace nadc {

/// Position, velocity and acceleration of a reference at one time, and its unwrapped heading.
struct MotionState {
  Eigen::Vector2d p_m{0, 0};
  Eigen::Vector2d v_mps{0, 0};
  Eigen::Vector2d a_mps2{0, 0};
  double heading_rad{0};
};

/// The motion state of a reference function at t_s: v⃗ = v_r [cos φ_r, sin φ_r],
/// a⃗ = v̇_r t̂ + v_r ω_r n̂ with v̇_r by a central difference over ±1 ms.
MotionState motionOf(const std::function<ReferencePoint(double)>& reference, double t_s);

struct JoinLimits {
  double speed_mps{1.0};        ///< v_max [m/s]
  double accel_mps2{0.5};       ///< a_max, of the acceleration vector [m/s²]
  double turn_rate_radps{1.5};  ///< ω_max [rad/s]
};

/// Planner default for ω_max of a join [rad/s] (not yet a scenario key): the acceleration
/// limit bounds ω = a_n / v at speed; this bounds it at low speed, where a quintic may turn
/// sharply (half wheel track 0.25 m: ±0.75 m/s wheel speed difference at ω_max).
inline constexpr double kJoinTurnRate_radps = 3.0;

/// p(τ) = Σ c_i τ^i, τ ∈ [0, D] [s], with a table of its unwrapped heading.
class QuinticJoin {
 public:
  /// The segment from `from` to `to` in duration_s (> 0).
  QuinticJoin(const MotionState& from, const MotionState& to, double duration_s);

  ReferencePoint sample(double tau_s) const;
  double duration_s() const { return duration_s_; }
  /// True when every dense sample keeps the limits and the speed stays > 0 inside.
  bool within(const JoinLimits& limits) const;
  /// The largest |v|, |a|, |ω| over the dense samples.
  double peakSpeed() const;
  double peakAccel() const;
  double peakTurnRate() const;

 private:
  Eigen::Vector2d position(double tau) const;
  Eigen::Vector2d velocity(double tau) const;
  Eigen::Vector2d acceleration(double tau) const;

  Eigen::Vector2d c_[6];
  double duration_s_{0};
  std::vector<double> heading_table_;  ///< unwrapped φ at kTableSamples + 1 equal steps
};

/// A turn on the spot at p: φ from φ₀ to φ₁ in duration_s with the smoothstep
/// s(u) = 10u³ − 15u⁴ + 6u⁵, so ω = (φ₁ − φ₀) s'(u) / D is 0 at both ends and
/// |ω| ≤ 1.875 |φ₁ − φ₀| / D; v_r = 0 throughout.
struct TurnInPlace {
  Eigen::Vector2d p_m{0, 0};
  double from_rad{0}, to_rad{0};
  double duration_s{0};
  ReferencePoint sample(double tau_s) const;
};

/// A join found by planJoin: its pieces in order (one quintic, or the stop-and-turn fallback:
/// brake to rest, turn, drive straight to the path's start, turn to its start heading), the new
/// curve's time at its end, and the multiple of 2π added to the new curve's heading after it
/// (so φ_r stays unwrapped and continuous).
struct Join {
  std::vector<std::variant<QuinticJoin, TurnInPlace>> pieces;
  double curve_time_s{0};
  double heading_offset_rad{0};

  double duration_s() const;
  /// The reference at join time τ ∈ [0, duration_s()].
  ReferencePoint sample(double tau_s) const;
};

/// The join from `from` onto `curve` within `limits`, or std::nullopt with the reason in `why`
/// when no join duration up to 60 s and no join point keeps them and the curve does not start
/// at rest (a waypoint path does: then the stop-and-turn fallback always joins it). `limits` are
/// raised to the end states' own |v|, |a|, |ω| where those exceed them (a join cannot start below
/// them).
std::optional<Join> planJoin(const MotionState& from, const PlanCurve& curve,
                             const JoinLimits& limits, std::string& why);

}  // namespace nadc
