#include "plant_loop.hpp"

#include <algorithm>
#include <cmath>

#include "nadc/mujoco/plant_engine_factory.hpp"

namespace nadc::plant {

PlantLoop::PlantLoop(const Scenario& scenario, std::uint32_t robot_id)
    : robot_id_(robot_id),
      realtime_(scenario.timing.mode == TimingMode::kRealtime),
      steps_(scenario.steps()),
      robot_(simulatorConfig(scenario), mujoco::makePlantEngine(scenario, robot_id),
             noiseSeed(scenario, robot_id)),
      gate_(commandGateConfig(scenario)) {}

Admission PlantLoop::admit(const TorqueSample& w) const {
  if (w.robot_id != robot_id_) return Admission::kOtherRobot;
  if (w.k < 0 || !std::isfinite(w.tau_Nm(0)) || !std::isfinite(w.tau_Nm(1)))
    return Admission::kRefused;
  return Admission::kAccepted;
}

bool PlantLoop::noteReceived(const TorqueSample& w) {
  ++received_.commands;
  if (w.k <= newest_commanded_k_) ++received_.duplicates;
  newest_commanded_k_ = std::max(newest_commanded_k_, w.k);
  return received_.writers.update(w.writer);
}

bool PlantLoop::inject(const DisturbanceEvent& event) {
  if (!robot_.inject(event)) return false;
  ++disturbances_applied_;
  return true;
}

StateSample PlantLoop::stateSample(std::int64_t sent_ns) const {
  StateSample s;
  s.robot_id = robot_id_;
  s.k = robot_.step();
  s.t_s = robot_.time_s();
  s.measured = measured_;
  s.true_state = robot_.state();
  s.tau_applied_Nm = robot_.lastApplied();
  s.stale_intervals = gate_.counters().stale_intervals;
  s.late_commands = gate_.counters().late_commands;
  s.braked_intervals = gate_.counters().braked_intervals;
  s.disturbances_applied = disturbances_applied_;
  s.realtime = realtime_;
  s.sent_ns = sent_ns;
  return s;
}

StateSample PlantLoop::sample(double now_s, std::int64_t sent_ns) {
  measured_ = robot_.sample();
  sampled_s_ = realtime_ ? now_s : robot_.time_s();
  sampled_ = true;
  gate_.sampled(robot_.step(), sampled_s_, sent_ns);
  return stateSample(sent_ns);
}

StateSample PlantLoop::resend(std::int64_t sent_ns) {
  gate_.resent(robot_.step(), sent_ns);
  return stateSample(sent_ns);
}

namespace {
GateCommand gateCommand(const TorqueSample& w) {
  return GateCommand{w.k, w.state_sent_ns, w.tau_Nm};
}
}  // namespace

bool PlantLoop::isAnswer(const TorqueSample& w) const {
  return sampled_ && gate_.answersNewest(gateCommand(w));
}

GateOutput PlantLoop::integrate(double now_s, const TorqueSample* newest) {
  return integrateAt(realtime_ ? now_s : sampled_s_, newest, /*waited=*/false);
}

GateOutput PlantLoop::integrateAnswer(const TorqueSample& answer) {
  return integrateAt(sampled_s_, &answer, /*waited=*/true);
}

GateOutput PlantLoop::integrateAt(double t_s, const TorqueSample* newest, bool waited) {
  if (!sampled_ || done_) return GateOutput{Vec2::Zero(), gate_.level(), kGateReasonNone, false, 0};
  const GateCommand command = newest ? gateCommand(*newest) : GateCommand{};
  const GateOutput out = gate_.update(t_s, newest ? &command : nullptr, pending_requests_);
  pending_requests_ = GateRequests{};
  if (out.applied && realtime_ && !waited) applied_.add(out.age_s);
  sampled_ = false;
  if (robot_.step() < steps_) {
    robot_.advance(out.tau_Nm);
  } else {
    done_ = true;  // state n is the last one: nothing after it to integrate
  }
  return out;
}

}  // namespace nadc::plant
