#include "controller_core.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

namespace nadc::controller {

ControllerCore::ControllerCore(const Scenario& scenario, ControllerKind kind,
                               CheckpointStore* checkpoints, double checkpoint_period_s,
                               NewRobotHook on_new_robot)
    : scenario_(scenario),
      realtime_(scenario.timing.mode == TimingMode::kRealtime),
      controller_(controllerConfig(scenario, kind)),
      checkpoints_(checkpoints),
      on_new_robot_(std::move(on_new_robot)) {
  if (checkpoints_)
    checkpoint_every_steps_ = std::max(1L, std::lround(checkpoint_period_s / scenario.timing.T_s));
}

ControllerCore::Robot& ControllerCore::robot(std::uint32_t id) {
  auto it = robots_.find(id);
  if (it != robots_.end()) return it->second;
  Robot& r = robots_[id];
  r.state = std::make_unique<ControllerState>();
  controller_.initialise(*r.state, weightSeed(scenario_, id));
  spdlog::info("serving robot {}", id);
  if (checkpoints_) r.resume = checkpoints_->load(id);
  if (on_new_robot_) on_new_robot_(id);
  return r;
}

const ControllerState* ControllerCore::estimator(std::uint32_t id) const {
  const auto it = robots_.find(id);
  return it == robots_.end() ? nullptr : it->second.state.get();
}

long ControllerCore::lastStep(std::uint32_t id) const {
  const auto it = robots_.find(id);
  return it == robots_.end() ? -1 : it->second.last_k;
}

void ControllerCore::onNewRun(std::uint32_t robot_id, long k) {
  // A restarted plant: the same robot from step k again. What the estimator learned of it
  // (ŵ, P) still holds; the sample before the next one is not ν_{k−1}, τ_{k−1} of (25).
  Robot& r = robot(robot_id);
  forgetHistory(*r.state);
  r.pending.clear();
  r.last_k = k - 1;
  r.latest_reference.reset();
  // The old run's references ahead of its last step; the new run's first ones stay.
  r.references.erase(r.references.upper_bound(k + 2), r.references.end());
  spdlog::info("robot {}: new plant run from k = {}, estimator kept", robot_id, k);
}

void ControllerCore::onState(const StateSample& s) {
  Robot& r = robot(s.robot_id);
  if (s.k <= r.last_k) return;  // a duplicate or an old sample
  r.pending[s.k] = s;
}

void ControllerCore::onReference(const ReferenceSample& ref) {
  Robot& r = robot(ref.robot_id);
  // Kept even if not newer than the last step: a restarted plant's first references can come
  // before its first state. The next step erases every older one.
  r.references[ref.k] = ref;
  if (!r.latest_reference || ref.k >= r.latest_reference->k) r.latest_reference = ref;
}

std::size_t ControllerCore::stepReady(const Publish& publish) {
  std::size_t steps = 0;
  for (auto& [id, r] : robots_) {
    while (!r.pending.empty() && stepOnce(id, r, publish)) ++steps;
  }
  return steps;
}

bool ControllerCore::stepOnce(std::uint32_t id, Robot& r, const Publish& publish) {
  const StateSample& s = r.pending.begin()->second;
  const long k = s.k;
  const ReferenceSample* ref = nullptr;
  if (auto it = r.references.find(k); it != r.references.end()) {
    ref = &it->second;
  } else if (realtime_ && r.latest_reference) {
    // Realtime: a late reference must not stall the loop; the newest one is used (counted).
    ref = &*r.latest_reference;
    ++r.missing_reference;
  } else {
    return false;  // lockstep: wait for Reference k
  }
  if (r.resume) {
    importCheckpoint(*r.resume, k, *r.state);
    spdlog::info("robot {}: first step k = {}, checkpoint k = {}{}", id, k, r.resume->k,
                 k != r.resume->k + 1 ? ": samples missed, history restarted" : "");
    r.resume.reset();
  } else if (r.last_k < 0) {
    spdlog::info("robot {}: first step k = {}", id, k);
  } else if (k != r.last_k + 1) {
    // States lost on the way (realtime keeps the newest) or a stall: ν_{k−1}, τ_{k−1} of (25)
    // are not those of the sample before this one, so no regressor is formed from them.
    forgetHistory(*r.state);
    ++r.state_gaps;
  }
  ControllerInput in;
  in.pose = s.pose;
  in.nu_radps = s.nu_radps;
  in.tau_applied_Nm = s.tau_applied_Nm;
  in.ref_now = ref->ref_now;
  in.ref_next = ref->ref_next;
  last_out_ = controller_.step(*r.state, in);
  publish(StepResult{id, k, s.sent_ns, &last_out_, r.state.get(), r.missing_reference,
                     realtime_ && r.pending.size() > 1});
  r.last_k = k;
  if (checkpoints_ && (k + 1) % checkpoint_every_steps_ == 0) checkpoints_->offer(id, k, *r.state);
  r.references.erase(r.references.begin(), r.references.upper_bound(k));
  r.pending.erase(r.pending.begin());
  return true;
}

void ControllerCore::finish() {
  for (const auto& [id, r] : robots_) {
    spdlog::info(
        "robot {}: {} steps, {} rejected inputs, {} without their reference, {} gaps in its "
        "states (history restarted)",
        id, r.last_k + 1, r.state->rejected, r.missing_reference, r.state_gaps);
    // A robot never stepped keeps its loaded checkpoint (or has none worth writing).
    if (checkpoints_ && !r.resume && r.last_k >= 0) checkpoints_->save(id, r.last_k, *r.state);
  }
  if (checkpoints_) spdlog::info("{}", checkpoints_->summary());
}

}  // namespace nadc::controller
