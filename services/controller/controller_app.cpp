#include "controller_app.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>

#include "nadc/dds/conversions.hpp"

namespace nadc::controller {

ControllerApp::ControllerApp(const dds::ServiceOptions& options, ControllerKind kind,
                             int torque_observers, const CheckpointOptions& checkpoints)
    : scenario_(options.loadScenario()),
      options_(options),
      realtime_(scenario_.timing.mode == TimingMode::kRealtime),
      torque_observers_(torque_observers),
      controller_(controllerConfig(scenario_, kind)),
      started_ns_(dds::steadyNowNs()) {
  if (!checkpoints.dir.empty()) {
    checkpoints_ = std::make_unique<CheckpointStore>(checkpoints.dir, controller_.config());
    checkpoint_every_steps_ =
        std::max(1L, std::lround(checkpoints.period_s / scenario_.timing.T_s));
  }
  state_listener_ = std::make_unique<dds::TakeListener<msg::RobotState>>(
      [this](const msg::RobotState& s, const dds::fdds::SampleInfo& info) {
        if (!dds::isValid(s)) {
          refused_.fetch_add(1);
          return;
        }
        // Lockstep: the durable history would have a restarted controller answer (and relearn
        // from) every state since k = 0. No plant waits for those: the plant repeats the state
        // it waits for, and what this controller knows of the robot comes from its checkpoint.
        if (!realtime_ && s.sent_ns() < started_ns_) {
          history_skipped_.fetch_add(1);
          return;
        }
        if (runs_.isNewRun(s.robot_id(), info)) {
          inbox_.push(dds::NewPlantRun{s.robot_id(), static_cast<long>(s.k())});
        }
        inbox_.push(s);
      });
  reference_listener_ = std::make_unique<dds::TakeListener<msg::Reference>>(
      [this](const msg::Reference& r, const dds::fdds::SampleInfo&) {
        if (!dds::isValid(r)) {
          refused_.fetch_add(1);
          return;
        }
        inbox_.push(r);
      });
  const dds::QosProfiles qos = dds::qosProfiles(realtime_);
  participant_ = std::make_unique<dds::Participant>(dds::resolveProfileFile(options.profile),
                                                    options.domain, "controller");
  auto* state_topic = dds::topicOf<msg::RobotState>(*participant_, dds::topic::kRobotState);
  auto* ref_topic = dds::topicOf<msg::Reference>(*participant_, dds::topic::kReference);
  auto* torque_topic = dds::topicOf<msg::WheelTorque>(*participant_, dds::topic::kWheelTorque);
  auto* diag_topic =
      dds::topicOf<msg::EstimatorDiagnostics>(*participant_, dds::topic::kDiagnostics);
  torque_writer_ = participant_->writer(torque_topic, qos.control_writer);
  diagnostics_writer_ = participant_->writer(diag_topic, qos.stream_writer);
  participant_->reader(state_topic, qos.control_reader, state_listener_.get());
  participant_->reader(ref_topic, qos.stream_reader, reference_listener_.get());
  spdlog::info("{} controller ready ({} mode, domain {}{})",
               kind == ControllerKind::kAdaptive ? "adaptive" : "non-adaptive",
               realtime_ ? "realtime" : "lockstep", options.domain,
               checkpoints_ ? fmt::format(", checkpoints every {} steps in {}",
                                          checkpoint_every_steps_, checkpoints.dir)
                            : std::string());
}

ControllerApp::~ControllerApp() { participant_.reset(); }

void ControllerApp::stop() {
  stopping_.store(true);
  inbox_.interrupt();
}

ControllerApp::Robot& ControllerApp::robot(std::uint32_t id) {
  auto it = robots_.find(id);
  if (it != robots_.end()) return it->second;
  Robot& r = robots_[id];
  r.state = std::make_unique<ControllerState>();
  controller_.initialise(*r.state, weightSeed(scenario_, id));
  spdlog::info("serving robot {}", id);
  if (checkpoints_) r.resume = checkpoints_->load(id);
  // Lockstep: nothing may be lost, so the first answer to a new robot waits until the torque
  // writer has matched one reader per robot (plus the observers) and the diagnostics writer every
  // recorder.
  if (!realtime_) {
    const auto keep = [this] { return !stopping_.load(); };
    const auto timeout = std::chrono::seconds(10);
    if (!dds::waitForReaders(torque_writer_, static_cast<int>(robots_.size()) + torque_observers_,
                             timeout, keep) ||
        !dds::waitForReaders(diagnostics_writer_, options_.wait_readers, timeout, keep)) {
      spdlog::warn("robot {}: not every reader matched within 10 s", id);
    }
  }
  return r;
}

void ControllerApp::accept(const Event& event) {
  if (const auto* n = std::get_if<dds::NewPlantRun>(&event)) {
    // A restarted plant: the same robot from step n->k again. What the estimator learned of
    // it (ŵ, P) still holds; the sample before the next one is not ν_{k−1}, τ_{k−1} of (25).
    Robot& r = robot(n->robot_id);
    forgetHistory(*r.state);
    r.pending.clear();
    r.last_k = n->k - 1;
    r.latest_reference.reset();
    // The old run's references ahead of its last step; the new run's first ones stay.
    r.references.erase(r.references.upper_bound(n->k + 2), r.references.end());
    spdlog::info("robot {}: new plant run from k = {}, estimator kept", n->robot_id, n->k);
    return;
  }
  if (const auto* s = std::get_if<msg::RobotState>(&event)) {
    Robot& r = robot(s->robot_id());
    if (s->k() <= r.last_k) return;  // a duplicate or an old sample
    r.pending[static_cast<long>(s->k())] = *s;
    return;
  }
  const auto& ref = std::get<msg::Reference>(event);
  Robot& r = robot(ref.robot_id());
  // Kept even if not newer than the last step: a restarted plant's first references can come
  // before its first state. The next step erases every older one.
  r.references[static_cast<long>(ref.k())] = ref;
  if (!r.latest_reference || ref.k() >= r.latest_reference->k()) r.latest_reference = ref;
}

void ControllerApp::stepWhileReady(std::uint32_t id, Robot& r) {
  while (!r.pending.empty() && stepOnce(id, r)) {
  }
}

bool ControllerApp::stepOnce(std::uint32_t id, Robot& r) {
  const msg::RobotState& s = r.pending.begin()->second;
  const long k = static_cast<long>(s.k());
  const msg::Reference* ref = nullptr;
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
  }
  const ControllerOutput out = controller_.step(*r.state, dds::makeControllerInput(s, *ref));
  msg::WheelTorque torque = dds::makeWheelTorque(id, k, out);
  torque.state_sent_ns(s.sent_ns());
  torque.sent_ns(dds::steadyNowNs());
  torque_writer_->write(&torque);
  msg::EstimatorDiagnostics diag = dds::makeDiagnostics(id, k, out, *r.state);
  diag.dropped_samples(refused_.load() + dds::malformedSampleCount().load());
  diag.missing_reference(r.missing_reference);
  diagnostics_writer_->write(&diag);
  r.last_k = k;
  if (checkpoints_ && (k + 1) % checkpoint_every_steps_ == 0) checkpoints_->offer(id, k, *r.state);
  r.references.erase(r.references.begin(), r.references.upper_bound(k));
  r.pending.erase(r.pending.begin());
  return true;
}

void ControllerApp::run() {
  std::vector<Event> events;
  while (!stopping_.load()) {
    inbox_.drain(events, std::chrono::steady_clock::now() + std::chrono::milliseconds(200));
    for (const Event& e : events) accept(e);
    for (auto& [id, r] : robots_) stepWhileReady(id, r);
  }
  for (const auto& [id, r] : robots_) {
    spdlog::info("robot {}: {} steps, {} rejected inputs, {} without their reference", id,
                 r.last_k + 1, r.state->rejected, r.missing_reference);
    // A robot never stepped keeps its loaded checkpoint (or has none worth writing).
    if (checkpoints_ && !r.resume && r.last_k >= 0) checkpoints_->save(id, r.last_k, *r.state);
  }
  if (checkpoints_) spdlog::info("{}", checkpoints_->summary());
  if (history_skipped_.load() > 0)
    spdlog::info("{} RobotState samples from before this controller started skipped",
                 history_skipped_.load());
  spdlog::info("refused samples {}, malformed samples {}, inbox overflows {}", refused_.load(),
               dds::malformedSampleCount().load(), inbox_.overflowed());
}

}  // namespace nadc::controller
