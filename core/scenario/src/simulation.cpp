#include "nadc/scenario/simulation.hpp"

#include <limits>
#include <memory>

#include "nadc/robot/actuator.hpp"

namespace nadc {

TraceRow makeTraceRow(long k, double t_s, const PlantState& true_state,
                      const ReferencePoint& ref_now, const ControllerOutput& out,
                      const Vec2& tau_applied_Nm, const RobotParams& nominal) {
  TraceRow r;
  r.k = k;
  r.t = t_s;
  r.x = true_state(0);
  r.y = true_state(1);
  r.phi = true_state(2);
  r.nu_r = true_state(5);
  r.nu_l = true_state(6);
  r.tau_r = tau_applied_Nm(0);
  r.tau_l = tau_applied_Nm(1);
  r.x_r = ref_now.pose(0);
  r.y_r = ref_now.pose(1);
  r.phi_r = ref_now.pose(2);
  r.err_norm = poseErrorNorm(r.x_r, r.y_r, r.phi_r, r.x, r.y, r.phi);
  r.innov_r = out.innovation_Nm(0);
  r.innov_l = out.innovation_Nm(1);
  r.nis = out.nis;
  r.p_diag_mean = out.p_diag_mean;
  r.p_trace = out.p_trace;
  r.g1 = out.G_hat(0, 0);
  r.g2 = out.G_hat(0, 1);
  r.nu_c_r = out.nu_c_now(0);
  r.nu_c_l = out.nu_c_now(1);
  r.tau_cmd_r = out.tau_cmd_Nm(0);
  r.tau_cmd_l = out.tau_cmd_Nm(1);
  const Vec2 body = bodyVelocity(nominal, Vec2{true_state(5), true_state(6)});
  r.v = body(0);
  r.omega = body(1);
  r.v_r = ref_now.v_mps;
  r.omega_r = ref_now.omega_radps;
  return r;
}

ControllerOutput withoutDiagnostics() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ControllerOutput out;
  out.tau_cmd_Nm = Vec2::Constant(nan);
  out.nu_c_now = out.nu_c_next = Vec2::Constant(nan);
  out.tracking_error = Vec3::Constant(nan);
  out.f_hat_Nm = Vec2::Constant(nan);
  out.G_hat = Mat2::Constant(nan);
  out.innovation_Nm = Vec2::Constant(nan);
  out.nis = out.p_trace = out.p_diag_mean = nan;
  return out;
}

ClosedLoop::ClosedLoop(const Scenario& scenario, std::uint32_t robot_id,
                       const PlantEngineFactory& make_plant)
    : nominal_(scenario.robot),
      trajectory_(trajectoryForRobot(scenario, robot_id)),
      robot_(simulatorConfig(scenario), make_plant(scenario, robot_id),
             noiseSeed(scenario, robot_id)),
      T_s_(scenario.timing.T_s),
      steps_(scenario.steps()),
      ref_now_(sampleTrajectory(trajectory_, 0.0)) {}

TraceRow ClosedLoop::step(const DynamicController& controller, ControllerState& state) {
  const long k = k_;
  const Measurement m = robot_.sample();
  const ReferencePoint ref_next = sampleTrajectory(trajectory_, static_cast<double>(k + 1) * T_s_);
  const ControllerOutput out =
      controller.step(state, {m.pose, m.nu_radps, robot_.lastApplied(), ref_now_, ref_next});
  const PlantState x = robot_.state();
  const Vec2 applied =
      k < steps_ ? robot_.advance(out.tau_Nm) : saturateTorque(out.tau_Nm, robot_.torqueLimit());
  const TraceRow row =
      makeTraceRow(k, static_cast<double>(k) * T_s_, x, ref_now_, out, applied, nominal_);
  ref_now_ = ref_next;
  last_out_ = out;
  ++k_;
  return row;
}

std::vector<TraceRow> simulate(const Scenario& scenario, ControllerKind kind,
                               std::uint32_t robot_id, const PlantEngineFactory& make_plant) {
  ClosedLoop loop(scenario, robot_id, make_plant);
  const DynamicController controller(controllerConfig(scenario, kind));
  auto state = std::make_unique<ControllerState>();  // ~80 kB: P lives on the heap
  controller.initialise(*state, weightSeed(scenario, robot_id));
  std::vector<TraceRow> trace;
  trace.reserve(static_cast<std::size_t>(scenario.steps() + 1));
  while (!loop.done()) trace.push_back(loop.step(controller, *state));
  return trace;
}

}  // namespace nadc
