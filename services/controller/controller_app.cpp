#include "controller_app.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>

#include "nadc/common/scenario_file.hpp"
#include "nadc/dds/conversions.hpp"
#include "nadc/dds/shard_filter.hpp"
#include "nadc/dds/writer_id.hpp"

namespace nadc::controller {

namespace {

StateSample toSample(const msg::RobotState& s, std::int64_t received_ns) {
  StateSample out;
  out.robot_id = s.robot_id();
  out.k = static_cast<long>(s.k());
  out.pose = Pose{s.pose()[0], s.pose()[1], s.pose()[2]};
  out.nu_radps = Vec2{s.nu_radps()[0], s.nu_radps()[1]};
  out.tau_applied_Nm = Vec2{s.tau_applied_Nm()[0], s.tau_applied_Nm()[1]};
  out.sent_ns = s.sent_ns();
  out.received_ns = received_ns;
  return out;
}

ReferenceSample toSample(const msg::Reference& r) {
  return ReferenceSample{r.robot_id(), static_cast<long>(r.k()), dds::toCore(r.ref_now()),
                         dds::toCore(r.ref_next())};
}

}  // namespace

std::string controllerIdentity(std::int32_t ownership_strength) {
  std::array<char, 256> host{};
  if (::gethostname(host.data(), host.size() - 1) != 0) host[0] = '\0';
  return fmt::format("nadc.controller strength={} host={} pid={}", ownership_strength, host.data(),
                     ::getpid());
}

ControllerApp::ControllerApp(const dds::ServiceOptions& options, ControllerKind kind,
                             int torque_observers, const CheckpointOptions& checkpoints,
                             std::optional<Shard> shard, std::int32_t ownership_strength,
                             unsigned threads)
    : scenario_(options.loadScenario()),
      options_(options),
      realtime_(scenario_.timing.mode == TimingMode::kRealtime),
      torque_observers_(torque_observers),
      started_ns_(dds::steadyNowNs()) {
  if (!realtime_ && ownership_strength != kPrimaryStrength) {
    throw ConfigError(
        "--standby and --ownership-strength need timing.mode realtime: lockstep's WheelTorque "
        "is SHARED (deploy/profiles/localhost.xml), so the plant would take every controller's "
        "commands");
  }
  if (!checkpoints.dir.empty()) {
    checkpoints_ =
        std::make_unique<CheckpointStore>(checkpoints.dir, controllerConfig(scenario_, kind));
  }
  core_ = std::make_unique<ControllerCore>(
      scenario_, kind, checkpoints_.get(), checkpoints.period_s,
      [this](std::uint32_t id) { waitForReaders(id); }, threads);
  const dds::QosProfiles qos = dds::qosProfiles(realtime_);
  // Realtime shards read content-filtered topics; a lockstep batch carries every robot of its
  // writer's pass, so a shard drops the others' here.
  const auto served_id = [shard, batched = qos.batched](std::uint32_t id) {
    return !batched || !shard || shard->owns(id);
  };
  state_listener_ = std::make_unique<dds::TakeListener<msg::RobotState>>(
      [this, served_id](const msg::RobotState& s, const dds::fdds::SampleInfo& info) {
        if (!served_id(s.robot_id())) return;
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
          inbox_.push(dds::NewPlantRun{s.robot_id(), static_cast<long>(s.k())}, false);
        }
        inbox_.push(ReceivedState{s, dds::steadyNowNs()}, false);
      },
      qos.batched, [this] { inbox_.notify(); });
  reference_listener_ = std::make_unique<dds::TakeListener<msg::Reference>>(
      [this, served_id](const msg::Reference& r, const dds::fdds::SampleInfo&) {
        if (!served_id(r.robot_id())) return;
        if (!dds::isValid(r)) {
          refused_.fetch_add(1);
          return;
        }
        inbox_.push(r, false);
      },
      qos.batched, [this] { inbox_.notify(); });
  participant_ = std::make_unique<dds::Participant>(dds::resolveProfileFile(options.profile),
                                                    options.domain, "controller", nullptr,
                                                    controllerIdentity(ownership_strength));
  auto& p = *participant_;
  auto* state_topic = dds::sampleTopicOf<msg::RobotState>(p, dds::topic::kRobotState, qos.batched);
  auto* ref_topic = dds::sampleTopicOf<msg::Reference>(p, dds::topic::kReference, qos.batched);
  auto* torque_topic = dds::topicOf<msg::WheelTorque>(p, dds::topic::kWheelTorque);
  auto* diag_topic = dds::topicOf<msg::EstimatorDiagnostics>(p, dds::topic::kDiagnostics);
  // Lockstep: the plant reads the torque batches, the observers the logs (diagnostics: only
  // they read them).
  torques_ = std::make_unique<dds::SampleWriter<msg::WheelTorque>>(
      p.writer(torque_topic, qos.torque_writer, ownership_strength),
      dds::batchWriterOf<msg::WheelTorque>(p, dds::topic::kWheelTorque, qos),
      dds::logWriterOf<msg::WheelTorque>(p, dds::topic::kWheelTorque, qos));
  diagnostics_ = std::make_unique<dds::SampleWriter<msg::EstimatorDiagnostics>>(
      p.writer(diag_topic, qos.stream_writer), nullptr,
      dds::logWriterOf<msg::EstimatorDiagnostics>(p, dds::topic::kDiagnostics, qos));
  const auto served = [&](dds::fdds::Topic* topic) -> dds::fdds::TopicDescription* {
    if (!shard || qos.batched) return topic;
    return dds::shardTopic(p.get(), topic, *shard);
  };
  const std::string& state_profile = qos.batched ? qos.batch_reader : qos.control_reader;
  const std::string& ref_profile = qos.batched ? qos.batch_reader : qos.reference_reader;
  p.reader(served(state_topic), state_profile, state_listener_.get());
  p.reader(served(ref_topic), ref_profile, reference_listener_.get());
  spdlog::info("{} controller ready ({} mode, domain {}, ownership strength {}{}{}{})",
               kind == ControllerKind::kAdaptive ? "adaptive" : "non-adaptive",
               realtime_ ? "realtime" : "lockstep", options.domain, ownership_strength,
               ownership_strength < kPrimaryStrength ? ": standby, in shadow while a stronger "
                                                       "controller is alive"
                                                     : "",
               shard ? fmt::format(", shard {}/{}: robots with robot_id mod {} = {}", shard->index,
                                   shard->count, shard->count, shard->index)
                     : std::string(),
               checkpoints_ ? fmt::format(", checkpoints every {} steps in {}",
                                          core_->checkpointEverySteps(), checkpoints.dir)
                            : std::string());
  // Equal strengths: every reader keeps the writer with the lower GUID (DDS's tie-break).
  spdlog::info("WheelTorque writer {} (ownership strength {})",
               dds::writerName(dds::writerId(*torques_->primary())), ownership_strength);
}

ControllerApp::~ControllerApp() { participant_.reset(); }

void ControllerApp::stop() {
  stopping_.store(true);
  inbox_.interrupt();
}

void ControllerApp::waitForReaders(std::uint32_t id) {
  // Lockstep: nothing may be lost, so the first answer to a new robot waits until the torque
  // writer has matched one reader per plant process (plus the observers) and the diagnostics
  // writer every recorder.
  if (realtime_) return;
  const auto keep = [this] { return !stopping_.load(); };
  const auto timeout = std::chrono::seconds(10);
  if (!torques_->waitForReaders(static_cast<int>(runs_.plants()) + torque_observers_, timeout,
                                keep) ||
      !diagnostics_->waitForReaders(options_.wait_readers, timeout, keep)) {
    spdlog::warn("robot {}: not every reader matched within 10 s", id);
  }
}

void ControllerApp::accept(const Event& event) {
  if (const auto* n = std::get_if<dds::NewPlantRun>(&event)) {
    core_->onNewRun(n->robot_id, n->k);
  } else if (const auto* s = std::get_if<ReceivedState>(&event)) {
    core_->onState(toSample(s->sample, s->received_ns));
  } else {
    core_->onReference(toSample(std::get<msg::Reference>(event)));
  }
}

void ControllerApp::publish(const StepResult& step) {
  if (step.superseded) {
    ++superseded_;
  } else {
    msg::WheelTorque torque = dds::makeWheelTorque(step.robot_id, step.k, *step.out);
    torque.state_sent_ns(step.state_sent_ns);
    torque.sent_ns(dds::steadyNowNs());
    torques_->write(torque);
  }
  if (!step.diagnostics) return;
  // The diagnostics wait until every torque of this pass is written (publishDiagnostics): the
  // plant waits for the torques, and with 100 robots a diagnostics write after each torque
  // delayed the last robots' answers past the plant's budget (late commands).
  if (diagnostics_used_ == pending_diagnostics_.size()) pending_diagnostics_.emplace_back();
  msg::EstimatorDiagnostics& diag = pending_diagnostics_[diagnostics_used_++];
  dds::fillDiagnostics(step.robot_id, step.k, *step.out, *step.state, diag);
  diag.dropped_samples(refused_.load() + dds::malformedSampleCount().load());
  diag.missing_reference(step.missing_reference);
}

void ControllerApp::publishDiagnostics() {
  for (std::size_t i = 0; i < diagnostics_used_; ++i) diagnostics_->write(pending_diagnostics_[i]);
  diagnostics_->flush();
  diagnostics_used_ = 0;
}

void ControllerApp::run() {
  std::vector<Event> events;
  while (!stopping_.load()) {
    inbox_.drain(events,
                 std::min({std::chrono::steady_clock::now() + std::chrono::milliseconds(200),
                           torques_->logDue(), diagnostics_->logDue()}));
    if (events.empty()) {  // idle: what the observers' logs hold goes out
      torques_->flushAll();
      diagnostics_->flushAll();
    }
    for (const Event& e : events) accept(e);
    core_->stepReady([this](const StepResult& step) { publish(step); }, dds::steadyNowNs());
    torques_->flush();
    publishDiagnostics();
  }
  torques_->flushAll();
  diagnostics_->flushAll();
  core_->finish();
  if (history_skipped_.load() > 0)
    spdlog::info("{} RobotState samples from before this controller started skipped",
                 history_skipped_.load());
  spdlog::info(
      "refused samples {}, malformed samples {}, inbox overflows {}, torques not sent for a "
      "state already superseded by a newer one {}",
      refused_.load(), dds::malformedSampleCount().load(), inbox_.overflowed(), superseded_);
}

}  // namespace nadc::controller
