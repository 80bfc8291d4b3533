#include "nadc/control/dynamic_controller.hpp"

#include <cmath>

#include "nadc/base/finite.hpp"
#include "nadc/base/random.hpp"
#include "nadc/control/cautious_law.hpp"
#include "nadc/robot/actuator.hpp"

namespace nadc {

DynamicController::DynamicController(const ControllerConfig& config)
    : config_(config),
      network_(config.rbf),
      nominal_(RobotDynamics::from(config.nominal)),
      nominal_G_(nominal_.mass / config.T_s) {}  // G = M̄ / T (9)

void DynamicController::initialise(ControllerState& state, std::uint64_t seed) const {
  WeightVector w0;
  GaussianRng rng(seed);
  for (int i = 0; i < kNumWeights; ++i) w0(i) = rng.normal(config_.init.w0_sigma);
  if (config_.init.zero_network) w0.head<2 * kNumCentres>().setZero();
  if (config_.init.fixed_gain) {
    w0(2 * kNumCentres) = config_.init.g1_0;
    w0(2 * kNumCentres + 1) = config_.init.g2_0;
  }
  state.nu_prev.setZero();
  state.phi_prev.setZero();
  state.pose_prev.setZero();
  state.nu_c_now.setZero();
  state.last_tau_Nm.setZero();
  state.steps = 0;
  state.rejected = 0;
  state.has_history = false;
  resetKalmanState(config_.kalman, w0, state.kalman);
}

bool DynamicController::inputIsValid(const ControllerInput& in) const {
  const auto refOk = [&](const ReferencePoint& r) {
    return isFinite(r.pose) && std::isfinite(r.v_mps) && std::isfinite(r.omega_radps) &&
           std::abs(r.pose(0)) <= config_.max_position_m &&
           std::abs(r.pose(1)) <= config_.max_position_m;
  };
  return isFinite(in.pose) && isFinite(in.nu_radps) && isFinite(in.tau_applied_Nm) &&
         std::abs(in.pose(0)) <= config_.max_position_m &&
         std::abs(in.pose(1)) <= config_.max_position_m &&
         in.nu_radps.cwiseAbs().maxCoeff() <= config_.max_wheel_speed_radps &&
         in.tau_applied_Nm.cwiseAbs().maxCoeff() <= 1e3 * config_.torque_limit_Nm &&
         refOk(in.ref_now) && refOk(in.ref_next);
}

Mat2 DynamicController::usableGain(const Mat2& G) const {
  if (!config_.project_gain) return G;
  // Ĝ = [g1 g2; g2 g1] is positive definite iff g1 > |g2| (eigenvalues g1 ± g2). Project
  // onto g1 ≥ |g2| + margin by raising g1: the direction that keeps the learned coupling.
  double g1 = G(0, 0);
  const double g2 = G(0, 1);
  if (g1 < std::abs(g2) + config_.gain_margin) g1 = std::abs(g2) + config_.gain_margin;
  return (Mat2() << g1, g2, g2, g1).finished();
}

ControllerOutput DynamicController::step(ControllerState& s, const ControllerInput& in) const {
  ControllerOutput out;
  if (!inputIsValid(in)) {
    // State unchanged; the last good command is repeated (the plant's deadline brakes the
    // robot if bad inputs persist).
    ++s.rejected;
    out.status = StepStatus::kRejectedInput;
    out.tau_Nm = s.last_tau_Nm;
    out.tau_cmd_Nm = s.last_tau_Nm;
    out.nu_c_now = s.nu_c_now;
    out.nu_c_next = s.nu_c_now;
    out.p_trace = s.kalman.trace;
    out.p_diag_mean = s.kalman.trace / kNumWeights;
    return out;
  }

  const double r = config_.nominal.r_m, b = config_.nominal.b_m;
  const bool first = !s.has_history;
  if (first) {
    // Start-up: ν^c_0 from p_0 and p_r(0); p_{−1} = p_0; ν_{−1} = ν_0.
    s.nu_c_now = kinematicCommand(config_.kinematic, r, b, in.ref_now, in.pose);
    s.pose_prev = in.pose;
    s.nu_prev = in.nu_radps;
    s.phi_prev = network_.activations(in.nu_radps);
  }

  const bool adaptive = config_.kind == ControllerKind::kAdaptive;
  // Step 2: Kalman update with H(ν_{k−1}, ν_k) and the applied τ_{k−1} (23)–(28).
  if (adaptive && !first) {
    const Regressor H{s.phi_prev, in.nu_radps - s.nu_prev};
    out.kalman = kalmanUpdate(config_.kalman, H, in.tau_applied_Nm, s.kalman);
    out.innovation_Nm = s.kalman.innovation;
    out.nis = s.kalman.nis;
  }

  // Step 3: f̂_k, Ĝ_k from ŵ_{k+1} at ν_k (13)–(14), or the nominal model's f_k, G (8)–(9).
  Vec2 f;
  Mat2 G;
  const RbfVector phi = adaptive ? network_.activations(in.nu_radps) : RbfVector::Zero();
  if (adaptive) {
    f = estimatedF(s.kalman.w, phi);
    G = usableGain(estimatedG(s.kalman.w));
  } else {
    f = nominal_.nonInertialTorque(in.nu_radps, in.pose(2));
    G = nominal_G_;
  }

  // Step 4: ν^c_{k+1} from the reference at k+1 and the first-order-hold p̂_{k+1} = 2p_k − p_{k−1}.
  const Pose predicted = 2.0 * in.pose - s.pose_prev;
  const Vec2 nu_c_next = kinematicCommand(config_.kinematic, r, b, in.ref_next, predicted);

  // Step 5: τ_k = f + G d, d = ν^c_{k+1} − ν_k + k_d (ν^c_k − ν_k)  (32)/(34), or the cautious
  // law's f̂ + Ĝ (d + δ) with the covariance of the weights over [t_k, t_{k+1}).
  const Vec2 increment = nu_c_next - in.nu_radps + config_.kd * (s.nu_c_now - in.nu_radps);
  if (adaptive && config_.law == ControlLaw::kCautious)
    out.tau_cmd_Nm = cautiousTorque(f, G, increment, cautiousModes(s.kalman.P, phi, config_.kalman),
                                    config_.caution_rho_max);
  else
    out.tau_cmd_Nm = f + G * increment;
  out.tau_Nm = saturateTorque(out.tau_cmd_Nm, config_.torque_limit_Nm);
  out.saturated = (out.tau_Nm - out.tau_cmd_Nm).cwiseAbs().maxCoeff() > 0.0;
  out.nu_c_now = s.nu_c_now;
  out.nu_c_next = nu_c_next;
  out.tracking_error = trackingError(in.ref_now.pose, in.pose);
  out.f_hat_Nm = f;
  out.G_hat = G;
  out.p_trace = s.kalman.trace;
  out.p_diag_mean = s.kalman.trace / kNumWeights;

  s.nu_prev = in.nu_radps;
  s.phi_prev = phi;
  s.pose_prev = in.pose;
  s.nu_c_now = nu_c_next;
  s.last_tau_Nm = out.tau_Nm;
  s.has_history = true;
  ++s.steps;
  return out;
}

}  // namespace nadc
