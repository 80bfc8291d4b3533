#pragma once
// The discrete-time dynamic control laws (32) non-adaptive and (34) adaptive, cascaded with
// the kinematic controller (29)–(31); the adaptive law is fed by the Kalman-tuned RBF network.
// Config is immutable; every mutable value lives in ControllerState (Drake style).
#include <cstdint>

#include "nadc/control/kalman_tuner.hpp"
#include "nadc/control/kinematic_controller.hpp"
#include "nadc/control/rbf_network.hpp"
#include "nadc/robot/robot_model.hpp"

namespace nadc {

enum class ControllerKind { kAdaptive, kNonAdaptive };

/// How the adaptive controller uses the estimate (scenario key controller.law).
enum class ControlLaw {
  kCertaintyEquivalence,  ///< (34): f̂, Ĝ as if exact
  kCautious,  ///< minimise E‖ν* − ν_{k+1}‖² under w ~ N(ŵ, P⁻) (docs/MODEL.md "Cautious control")
};

/// Scenario keys estimator.w0_sigma, fixed_initial_gain, g1_0, g2_0 (defaults in
/// core/scenario/src/scenario_keys.cpp: paperScenario().init).
struct EstimatorInit {
  double w0_sigma{};    ///< ŵ_0 ~ N(0, σ² I), from the scenario seed
  bool fixed_gain{};    ///< true: ĝ1, ĝ2 start at the values below instead
  double g1_0{};        ///< [N·m·s/rad] initial ĝ1 when fixed_gain
  double g2_0{};        ///< [N·m·s/rad] initial ĝ2 when fixed_gain
  bool zero_network{};  ///< true: ŵ1 = ŵ2 = 0 (deterministic mode)
};

/// A scenario's controller: controllerConfig(scenario, kind) (core/scenario) fills every field
/// that is a scenario key; a default-constructed config has zeros there.
struct ControllerConfig {
  ControllerKind kind{ControllerKind::kAdaptive};
  ControlLaw law{ControlLaw::kCertaintyEquivalence};  ///< adaptive kind only; (32) has no P
  double caution_rho_max{};  ///< cautious law: largest var(ĝ1 ± ĝ2)/(ĝ1 ± ĝ2)² it acts on
  KinematicGains kinematic{};
  double kd{};               ///< velocity-error gain of (32)/(34), |kd| < 1
  double T_s{};              ///< [s] sampling interval
  double torque_limit_Nm{};  ///< [N·m] per-wheel saturation
  RobotParams nominal{};     ///< model of (32), and r, b of (31)
  RbfGridConfig rbf{};
  KalmanTunerConfig kalman{};
  EstimatorInit init{};
  bool project_gain{};                  ///< use Ĝ projected onto ĝ1 ≥ |ĝ2| + margin in (34)
  double gain_margin{};                 ///< [N·m·s/rad] margin of that projection
  double max_wheel_speed_radps{200.0};  ///< inputs beyond this are rejected
  double max_position_m{1e4};           ///< |x|, |y| beyond this are rejected
};

/// Why a step produced the command it did.
enum class StepStatus : std::uint8_t {
  kOk,
  kRejectedInput,  ///< a non-finite or out-of-range input: state unchanged, last command kept
};

struct ControllerInput {
  Pose pose{0, 0, 0};         ///< sampled p_k
  Vec2 nu_radps{0, 0};        ///< sampled ν_k
  Vec2 tau_applied_Nm{0, 0};  ///< torque really applied on [t_{k−1}, t_k) (τ_{k−1} of (25))
  ReferencePoint ref_now{};   ///< reference at t_k (tracking error e_k, ν^c_0 at start-up)
  ReferencePoint ref_next{};  ///< reference at t_{k+1} (ν^c_{k+1})
};

struct ControllerOutput {
  Vec2 tau_cmd_Nm{0, 0};         ///< τ_k of (32)/(34) before saturation
  Vec2 tau_Nm{0, 0};             ///< saturated τ_k, to apply on [t_k, t_{k+1})
  Vec2 nu_c_now{0, 0};           ///< ν^c_k [rad/s]
  Vec2 nu_c_next{0, 0};          ///< ν^c_{k+1} [rad/s]
  Vec3 tracking_error{0, 0, 0};  ///< e_k (29) against ref_now
  Vec2 f_hat_Nm{0, 0};           ///< f̂_k (or the nominal f_k)
  Mat2 G_hat = Mat2::Zero();     ///< Ĝ_k as used in the law (after projection)
  Vec2 innovation_Nm{0, 0};      ///< i_k (zero at k = 0 and for the non-adaptive law)
  double nis{0};
  double p_trace{0};
  double p_diag_mean{0};
  StepStatus status{StepStatus::kOk};
  KalmanUpdateResult kalman{KalmanUpdateResult::kApplied};
  bool saturated{false};
};

struct ControllerState {
  KalmanTunerState kalman;
  Vec2 nu_prev{0, 0};
  RbfVector phi_prev = RbfVector::Zero();  ///< φ(ν_{k−1}), computed once at step k−1
  Pose pose_prev{0, 0, 0};
  Vec2 nu_c_now{0, 0};
  Vec2 last_tau_Nm{0, 0};
  std::uint64_t steps{0};     ///< control steps taken (k of the next step)
  std::uint64_t rejected{0};  ///< steps whose input was rejected
  /// ν_{k−1}, φ(ν_{k−1}), p_{k−1} and ν^c_k above belong to the sample right before the next
  /// one. False at start-up, and after a gap in the samples (forgetHistory): the next step
  /// then starts up like step 0 (no Kalman update) but keeps ŵ, P and the counters.
  bool has_history{false};
};

/// After a gap in the samples (a restart from a checkpoint older than the sample now
/// answered): the stored ν_{k−1}, τ_{k−1} pair no longer precedes the next sample, so the
/// next step must not form a regressor from it.
inline void forgetHistory(ControllerState& state) { state.has_history = false; }

/// The controller's immutable structure: config plus what is derived from it once.
class DynamicController {
 public:
  explicit DynamicController(const ControllerConfig& config);

  const ControllerConfig& config() const { return config_; }
  /// Initial state: ŵ_0 from `seed` (see EstimatorInit), P_0, no history.
  void initialise(ControllerState& state, std::uint64_t seed) const;
  /// One control step k (docs/MODEL.md "One control step"). No allocation, no exceptions.
  ControllerOutput step(ControllerState& state, const ControllerInput& input) const;

 private:
  bool inputIsValid(const ControllerInput& input) const;
  Mat2 usableGain(const Mat2& G) const;

  ControllerConfig config_;
  RbfNetwork network_;
  RobotDynamics nominal_;
  Mat2 nominal_G_;
};

}  // namespace nadc
