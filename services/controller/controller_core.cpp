#include "controller_core.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

#include "nadc/reference/reference_lead.hpp"

namespace nadc::controller {

ControllerCore::ControllerCore(const Scenario& scenario, ControllerKind kind,
                               CheckpointStore* checkpoints, double checkpoint_period_s,
                               NewRobotHook on_new_robot, unsigned threads)
    : scenario_(scenario),
      realtime_(scenario.timing.mode == TimingMode::kRealtime),
      controller_(controllerConfig(scenario, kind)),
      checkpoints_(checkpoints),
      on_new_robot_(std::move(on_new_robot)) {
  if (checkpoints_)
    checkpoint_every_steps_ = std::max(1L, std::lround(checkpoint_period_s / scenario.timing.T_s));
  // The planner answers state k with the reference of k + lead; a reference newer than that plus
  // the deadline's steps means the plant sampled state k + 1 + the deadline's steps at least,
  // so state k's torque would be stale when it came.
  passed_after_steps_ =
      kReferenceLeadSteps +
      static_cast<long>(std::ceil(scenario.timing.deadline_s / scenario.timing.T_s));
  deadline_ns_ = std::llround(scenario.timing.deadline_s * 1e9);
  if (threads > 1) pool_ = std::make_unique<WorkerPool>(threads);
}

ControllerCore::Robot& ControllerCore::robot(std::uint32_t id) {
  auto it = robots_.find(id);
  if (it != robots_.end()) return it->second;
  const unsigned worker = pool_ ? static_cast<unsigned>(robots_.size() % pool_->size()) : 0;
  Robot& r = robots_[id];
  r.worker = worker;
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
  r.references.erase(r.references.upper_bound(k + kReferenceLeadSteps), r.references.end());
  spdlog::info("robot {}: new plant run from k = {}, estimator kept", robot_id, k);
}

void ControllerCore::onState(const StateSample& s) {
  Robot& r = robot(s.robot_id);
  if (realtime_ && s.received_ns != 0) {
    // The least receive − send bounds the offset of the plant's clock from above (by the least
    // latency), on one host or across hosts; 1/10 000 of the time since: a drift of 100 ppm.
    const std::int64_t offset = s.received_ns - s.sent_ns;
    r.clock_offset_ns =
        r.clock_offset_ns
            ? std::min(offset, *r.clock_offset_ns + (s.received_ns - r.offset_seen_ns) / 10000)
            : offset;
    r.offset_seen_ns = s.received_ns;
  }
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

std::size_t ControllerCore::stepReady(const Publish& publish, std::int64_t now_ns) {
  now_ns_ = now_ns;
  // From a robot one further on each pass (round robin): the robots stepped last get their
  // torques last, and a fixed order made the highest ids the late ones of a loaded machine.
  const auto first = robots_.lower_bound(first_robot_);
  order_.clear();  // keeps its capacity: no allocation once every robot was seen
  for (auto it = first; it != robots_.end(); ++it) order_.emplace_back(it->first, &it->second);
  for (auto it = robots_.begin(); it != first; ++it) order_.emplace_back(it->first, &it->second);
  std::size_t steps = 0;
  if (pool_) {
    steps = stepThreaded(publish);
  } else {
    for (const auto& [id, r] : order_) {
      for (; !r->pending.empty() && stepOnce(id, *r); ++steps) publish(result(id, *r));
    }
  }
  if (first != robots_.end()) first_robot_ = first->first + 1;
  if (robots_.lower_bound(first_robot_) == robots_.end()) first_robot_ = 0;
  return steps;
}

// Rounds of one step per robot: its workers step their robots, then this thread publishes
// every step of the round, in order, before the next round. A StepResult points into its
// robot's state, so a robot with a backlog is published after each step, not after the last.
std::size_t ControllerCore::stepThreaded(const Publish& publish) {
  std::size_t steps = 0;
  const auto round = [this](unsigned worker) {
    for (auto& [id, r] : order_) {
      if (r->worker == worker) r->stepped = !r->pending.empty() && stepOnce(id, *r);
    }
  };
  for (bool any = true; any;) {
    pool_->run(round);
    any = false;
    for (const auto& [id, r] : order_) {
      if (!r->stepped) continue;
      publish(result(id, *r));
      ++steps;
      any = true;
    }
  }
  return steps;
}

StepResult ControllerCore::result(std::uint32_t id, const Robot& r) const {
  // The step's own state sample is gone from pending: `superseded` was decided at the step,
  // from what was pending then (stepOnce).
  return StepResult{id,
                    r.last_k,
                    r.last_sent_ns,
                    &r.out,
                    r.state.get(),
                    r.missing_reference,
                    r.last_superseded,
                    r.last_k % scenario_.diagnostics.every_n_steps == 0};
}

bool ControllerCore::stepOnce(std::uint32_t id, Robot& r) {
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
  r.out = controller_.step(*r.state, in);
  r.last_sent_ns = s.sent_ns;
  // Its age on the plant's clock: sent, then now − the offset (an upper bound of the offset:
  // the age is never overestimated). Older than the deadline, its torque would be refused.
  const bool too_old = now_ns_ != 0 && s.received_ns != 0 && r.clock_offset_ns &&
                       now_ns_ - *r.clock_offset_ns - s.sent_ns > deadline_ns_;
  r.last_superseded =
      realtime_ && (r.pending.size() > 1 || too_old ||
                    (r.latest_reference && r.latest_reference->k > k + passed_after_steps_));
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
