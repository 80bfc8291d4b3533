#include "plant_app.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <deque>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <thread>

#include "nadc/common/scenario_file.hpp"
#include "nadc/dds/conversions.hpp"
#include "nadc/dds/writer_id.hpp"
#include "nadc/scenario/robot_set.hpp"

namespace nadc::plant {

namespace {

using Clock = std::chrono::steady_clock;

Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

TorqueSample toSample(const msg::WheelTorque& w, const dds::fdds::SampleInfo& info) {
  return TorqueSample{w.robot_id(), static_cast<std::int64_t>(w.k()), w.state_sent_ns(),
                      Vec2{w.tau_Nm()[0], w.tau_Nm()[1]}, dds::writerId(info.publication_handle)};
}

/// How long a lockstep state waits for its answer before it is sent again.
constexpr auto kResendAfter = std::chrono::milliseconds(500);

/// Lockstep flow control: after this many RobotState batches the plant waits until every
/// reader acknowledged them. Without it a slow reader (a monitor, a recorder) of a fleet falls
/// behind without bound, and Fast DDS 2.9.1 then pays O(lag) per sample: a writer's ReaderProxy
/// keeps the reader's unacknowledged changes in a ResourceLimitedVector that grows by one
/// element at a time beyond allocated_samples (resource_limits_from_history with increment 1),
/// copying the whole vector on every write — 100 robots ran 5x slower as the run went on. Well
/// below allocated_samples (4096), so that vector never grows.
constexpr std::uint64_t kAckEveryBatches = 1024;

/// Lockstep flow control: at most this many states unanswered at once. Sent one sample per
/// state, every state fanned out to 4 readers and was answered by a reference, a torque and
/// diagnostics to 2 readers each, all as separate datagrams, and a whole fleet's burst at once
/// overflowed the slowest reader's socket: 32 was best (bench/fleet_bench.sh, 100 robots: 3480
/// robot-steps/s unbounded, 4230-4430 with 32; 1000 robots 690 and 940). Batched (batching.hpp),
/// a pass's states are a few samples, and the controller answers each batch as it steps it.
constexpr std::size_t kStatesInFlight = 1024;

}  // namespace

/// Sees the other plant processes' claims on discovery (plant_claim.hpp).
class PlantApp::ClaimListener : public dds::fdds::DomainParticipantListener {
 public:
  explicit ClaimListener(PlantApp& app) : app_(app) {}
  void on_participant_discovery(
      dds::fdds::DomainParticipant* self,
      eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
    if (info.status != Status::DISCOVERED_PARTICIPANT &&
        info.status != Status::CHANGED_QOS_PARTICIPANT)
      return;
    const auto& data = info.info.m_userData.data_vec();
    const auto other = decodeClaim(std::string_view(reinterpret_cast<const char*>(data.data()),
                                                    data.size()));  // NOLINT: octets as text
    if (!other) return;
    const std::vector<std::uint32_t> shared = sharedRobots(app_.claim_, *other);
    if (shared.empty()) return;
    const std::string name = info.info.m_participantName.to_string();
    if (givesWay(app_.claim_, *other, info.info.m_guid < self->guid())) {
      std::lock_guard lock(app_.conflict_mutex_);
      app_.conflict_ = "robots " + formatRobotSet(shared) + " are already simulated by " + name +
                       " (robots " + formatRobotSet(other->robots) +
                       "): every robot id must have one plant process only";
    } else {
      spdlog::error("{} (started later) also claims robots {}: it must refuse to run", name,
                    formatRobotSet(shared));
    }
  }

 private:
  PlantApp& app_;
};

PlantApp::PlantApp(const dds::ServiceOptions& options)
    : scenario_(options.loadScenario()),
      options_(options),
      realtime_(scenario_.timing.mode == TimingMode::kRealtime),
      ids_(options.robotIds()),
      // Lockstep: at most one answer per robot is outstanding (plus repeats); realtime about
      // one per period: a few per robot is never full.
      torques_(std::max<std::size_t>(4096, 8 * ids_.size())) {
  ids_text_ = formatRobotSet(ids_);
  for (std::uint32_t id : ids_) robots_.push_back(std::make_unique<Robot>(scenario_, id));
  claim_.robots = ids_;
  claim_.started_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                          std::chrono::system_clock::now().time_since_epoch())
                          .count();
  const dds::QosProfiles qos = dds::qosProfiles(realtime_);
  torque_listener_ = std::make_unique<dds::TakeListener<msg::WheelTorque>>(
      [this](const msg::WheelTorque& w, const dds::fdds::SampleInfo& info) {
        Robot* r = find(w.robot_id());
        if (r == nullptr) return;  // another plant's robot
        const TorqueSample sample = toSample(w, info);
        if (r->loop.admit(sample) != Admission::kAccepted || !dds::isValid(w)) {
          refused_.fetch_add(1);
          return;
        }
        torques_.push(sample, /*notify=*/false);
      },
      qos.batched, [this] { torques_.notify(); });
  disturbance_listener_ = std::make_unique<dds::TakeListener<msg::Disturbance>>(
      [this](const msg::Disturbance& d, const dds::fdds::SampleInfo&) {
        if (d.robot_id() == 0 || find(d.robot_id()) != nullptr) disturbances_.push(d);
      });
  gate_listener_ = std::make_unique<dds::TakeListener<msg::GateRequest>>(
      [this](const msg::GateRequest& r, const dds::fdds::SampleInfo&) {
        if (find(r.robot_id()) != nullptr) gate_requests_.push(r);
      });
  claim_listener_ = std::make_unique<ClaimListener>(*this);

  const std::string name = participantName("plant", ids_);
  created_ = Clock::now();
  participant_ =
      std::make_unique<dds::Participant>(dds::resolveProfileFile(options.profile), options.domain,
                                         name, claim_listener_.get(), encodeClaim(claim_));
  auto* state_topic = dds::topicOf<msg::RobotState>(*participant_, dds::topic::kRobotState);
  auto* torque_topic =
      dds::sampleTopicOf<msg::WheelTorque>(*participant_, dds::topic::kWheelTorque, qos.batched);
  auto* disturbance_topic = dds::topicOf<msg::Disturbance>(*participant_, dds::topic::kDisturbance);
  dds::fdds::DataWriter* state_writer = participant_->writer(state_topic, qos.control_writer);
  dds::requireInstances(state_writer, qos.control_writer, ids_.size());
  // Lockstep: the controller and the planner read the batches, the observers the log.
  states_ = std::make_unique<dds::SampleWriter<msg::RobotState>>(
      state_writer,
      dds::batchWriterOf<msg::RobotState>(*participant_, dds::topic::kRobotState, qos),
      dds::logWriterOf<msg::RobotState>(*participant_, dds::topic::kRobotState, qos));
  torque_reader_ = participant_->reader(
      torque_topic, qos.batched ? qos.batch_reader : qos.torque_reader, torque_listener_.get());
  participant_->reader(disturbance_topic, qos.command_reader, disturbance_listener_.get());
  participant_->reader(dds::topicOf<msg::GateRequest>(*participant_, dds::topic::kGateRequest),
                       qos.command_reader, gate_listener_.get());
  gate_writer_ = participant_->writer(
      dds::topicOf<msg::GateStatus>(*participant_, dds::topic::kGateStatus), qos.command_writer);
  dds::requireInstances(gate_writer_, qos.command_writer, ids_.size());
  spdlog::info("robot{} {} ready ({} mode, T = {} s, {} steps, engine {}, domain {})",
               ids_.size() == 1 ? "" : "s", ids_text_, realtime_ ? "realtime" : "lockstep",
               scenario_.timing.T_s, scenario_.steps(),
               scenario_.plant.kind == PlantEngineKind::kMujoco ? "mujoco" : "model",
               options.domain);
}

PlantApp::~PlantApp() { participant_.reset(); }

void PlantApp::stop() {
  stopping_.store(true);
  torques_.interrupt();
  disturbances_.interrupt();
}

PlantApp::Robot* PlantApp::find(std::uint32_t id) {
  const auto i = robotIndex(ids_, id);
  return i ? robots_[*i].get() : nullptr;
}

void PlantApp::checkClaims() const {
  std::lock_guard lock(conflict_mutex_);
  if (!conflict_.empty()) throw ConfigError(conflict_);
}

bool PlantApp::waitForPeers() {
  const auto keep = [this] {
    checkClaims();
    return !stopping_.load();
  };
  const auto timeout = std::chrono::seconds(60);
  if (!dds::waitForWriters(torque_reader_, 1, timeout, keep) ||
      !states_->waitForReaders(options_.wait_readers, timeout, keep)) {
    return false;
  }
  // Another plant's claim comes with its participant's announcements, which a running
  // participant repeats every announcement period of the profile (leaseAnnouncement; an answer
  // to a newcomer's first announcement may wait for it): a process that overlaps one already
  // running refuses before it publishes a state of a robot that is not its own.
  const auto& discovery = participant_->get()->get_qos().wire_protocol().builtin.discovery_config;
  const auto settled =
      created_ + std::chrono::nanoseconds(discovery.leaseDuration_announcementperiod.to_ns()) +
      std::chrono::milliseconds(200);
  while (Clock::now() < settled && keep())
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  return keep();
}

void PlantApp::applyDisturbances() {
  std::vector<msg::Disturbance> pending;
  disturbances_.drain(pending, Clock::now());
  for (const msg::Disturbance& d : pending) {
    for (auto& r : robots_) {
      if (d.robot_id() != 0 && d.robot_id() != r->loop.robotId()) continue;
      std::string why;
      const auto event = dds::toCore(d, r->loop.time_s(), why);
      if (!event) {
        spdlog::warn("disturbance {} refused: {}", d.request_id(), why);
        refused_.fetch_add(1);
        break;
      }
      if (!r->loop.inject(*event)) {
        spdlog::warn("robot {}: disturbance {} refused: queue full", r->loop.robotId(),
                     d.request_id());
        continue;
      }
      spdlog::info("robot {}: disturbance {} ({}) queued for t = {} s", r->loop.robotId(),
                   d.request_id(),
                   event->kind == DisturbanceEvent::Kind::kPayload ? "payload" : "friction fault",
                   event->time_s);
    }
  }
}

void PlantApp::takeGateRequests() {
  std::vector<msg::GateRequest> pending;
  gate_requests_.drain(pending, Clock::now());
  for (const msg::GateRequest& q : pending) {
    Robot* r = find(q.robot_id());
    if (r == nullptr) continue;
    if (q.action() != msg::GATE_REQUEST_ESTOP && q.action() != msg::GATE_REQUEST_CLEAR) {
      spdlog::warn("gate request {} refused: unknown action", q.request_id());
      refused_.fetch_add(1);
      continue;
    }
    const bool estop = q.action() == msg::GATE_REQUEST_ESTOP;
    const std::string reason = q.reason().to_string();
    spdlog::warn("robot {}: operator {} (request {}){}{}", q.robot_id(),
                 estop ? "E-stop" : "E-stop clear", q.request_id(), reason.empty() ? "" : ": ",
                 reason);
    r->gate_request_id = q.request_id();
    r->gate_request_estop = estop;
    r->loop.requestGate(estop);  // the newest request wins
  }
}

void PlantApp::takeTorques(Clock::time_point deadline) {
  torques_.drain(received_, deadline);
  for (const TorqueSample& w : received_) {
    Robot* r = find(w.robot_id);
    const bool first = !r->loop.received().writers.seen();
    if (r->loop.noteReceived(w) || first) {
      spdlog::info("robot {}: commands from writer {} at t = {:.2f} s (changes of writer {})",
                   w.robot_id, dds::writerName(w.writer), r->loop.time_s(),
                   r->loop.received().writers.changes());
    }
    const bool answers = r->loop.isAnswer(w);
    if (r->answered && !answers) continue;  // keep the answer to the newest state
    r->newest = w;
    r->answered = answers;
  }
}

void PlantApp::reportGate(Robot& r, const GateOutput& out, bool force) {
  const std::uint32_t id = r.loop.robotId();
  bool changed = force || r.reported_level != out.level;
  if (r.gate_request_id) {
    r.last_request_id = *r.gate_request_id;
    // An E-stop always latches; a clear is refused while something would trigger it again.
    r.last_request_done = r.gate_request_estop == (out.level == GateLevel::kEstop);
    if (!r.last_request_done) {
      spdlog::warn("robot {}: request {} not done: the gate stays {}", id, r.last_request_id,
                   gateLevelName(out.level));
    }
    r.gate_request_id.reset();
    changed = true;
  }
  if (!changed) return;
  if (r.reported_level && r.reported_level != out.level) {
    spdlog::info("robot {}: gate {} -> {} at t = {:.2f} s", id, gateLevelName(*r.reported_level),
                 gateLevelName(out.level), r.loop.time_s());
  }
  r.reported_level = out.level;
  const GateCounters& c = r.loop.gate().counters();
  msg::GateStatus g;
  g.robot_id(id);
  g.k(r.loop.step());
  g.t_s(r.loop.time_s());
  g.level(dds::toMsg(out.level));
  g.level_reasons(r.loop.gate().levelReasons());
  g.estops(c.estops);
  g.estop_clears(c.estop_clears);
  g.braked_intervals(c.braked_intervals);
  g.last_request_id(r.last_request_id);
  g.last_request_done(r.last_request_done);
  gate_writer_->write(&g);
}

void PlantApp::publish(Robot& r, const StateSample& state) {
  msg::RobotState s = dds::makeRobotState(state.robot_id, state.k, state.t_s, state.measured,
                                          state.true_state, state.tau_applied_Nm);
  s.stale_intervals(state.stale_intervals);
  s.braked_intervals(state.braked_intervals);
  s.late_commands(state.late_commands);
  s.disturbances_applied(state.disturbances_applied);
  s.realtime(state.realtime);
  s.sent_ns(state.sent_ns);
  r.sent = Clock::now();
  r.answered = false;
  states_->write(s);
}

void PlantApp::idleUntilStopped() {
  std::vector<TorqueSample> ignored;
  while (!stopping_.load()) torques_.drain(ignored, Clock::now() + std::chrono::milliseconds(200));
}

void PlantApp::logFinished(const Robot& r) const {
  const GateCounters& gate = r.loop.gate().counters();
  spdlog::info(
      "robot {}: run finished at step {} (stale intervals {}, late commands {}, "
      "refused samples {}, malformed samples {}; gate {}, braked intervals {}, E-stops {})",
      r.loop.robotId(), r.loop.step(), gate.stale_intervals, gate.late_commands, refused_.load(),
      dds::malformedSampleCount().load(), gateLevelName(r.loop.gate().level()),
      gate.braked_intervals, gate.estops);
  const PlantLoop::Received& received = r.loop.received();
  spdlog::info(
      "robot {}: commands received {}, for a step already commanded {}, changes of writer {}",
      r.loop.robotId(), received.commands, received.duplicates, received.writers.changes());
  if (!realtime_) return;
  const PlantLoop::Ages& applied = r.loop.appliedAges();
  spdlog::info(
      "robot {}: applied commands {}, age mean {:.1f} ms max {:.1f} ms (deadline {:.0f} ms)",
      r.loop.robotId(), applied.count, applied.mean_s() * 1e3, applied.max_s * 1e3,
      scenario_.timing.deadline_s * 1e3);
}

// Each robot on its own: state k published, its answer integrated, state k+1 published. A
// state unanswered for kResendAfter is sent again (the controller drops duplicates): a
// restarted controller answers only states sent after it started. At most kStatesInFlight
// states are unanswered at once; the other robots wait their turn, oldest first. Each robot's
// run is its own (its noise stream, its k), so the order changes nothing in any trace.
void PlantApp::runLockstep() {
  std::deque<Robot*> waiting;  ///< integrated (or not started): their next state waits
  for (auto& r : robots_) waiting.push_back(r.get());
  std::size_t in_flight = 0;
  std::size_t running = robots_.size();
  std::uint64_t acknowledged = 0;  ///< batches written at the last wait for acknowledgments
  bool integrated = true;          ///< something to publish: the start, or an interval integrated
  while (running > 0 && !stopping_.load()) {
    if (integrated) {
      // Between the interval integrated and the next state, as for one robot: what arrived
      // meanwhile applies from that state on.
      applyDisturbances();
      takeGateRequests();
      for (; in_flight < kStatesInFlight && !waiting.empty(); waiting.pop_front()) {
        Robot& r = *waiting.front();
        publish(r, r.loop.sample(0.0, dds::steadyNowNs()));
        ++in_flight;
      }
      states_->flush();
      if (states_->batches() - acknowledged >= kAckEveryBatches) {
        states_->waitForAcknowledgments(eprosima::fastrtps::Duration_t(5, 0));
        acknowledged = states_->batches();
      }
    }
    takeTorques(std::min(Clock::now() + kResendAfter, states_->logDue()));
    checkClaims();
    integrated = false;
    const auto now = Clock::now();
    for (auto& r : robots_) {
      if (r->loop.finished() || !r->loop.sampled()) continue;  // in `waiting`
      if (r->answered) {
        const long k = r->loop.step();
        reportGate(*r, r->loop.integrateAnswer(*r->newest), /*force=*/k == 0);
        --in_flight;
        integrated = true;
        if (r->loop.finished()) {
          --running;
          logFinished(*r);
        } else {
          waiting.push_back(r.get());
        }
      } else if (now - r->sent >= kResendAfter) {
        publish(*r, r->loop.resend(dds::steadyNowNs()));
      }
    }
    states_->flush();
  }
  states_->flushAll();
  spdlog::info(
      "RobotState: {} states sent in {} batches ({:.1f} per batch), to the observers in {} "
      "log batches",
      states_->samples(), states_->batches(),
      static_cast<double>(states_->samples()) /
          static_cast<double>(std::max<std::uint64_t>(1, states_->batches())),
      states_->logBatches());
}

// Every robot on one clock. State 0 of each waits for its answer (the wall clock starts once
// every robot's loop is closed, so start-up is never counted as stale); then every period
// each robot is sampled, and integrated with the answer to its sample if it comes within the
// budget, else with its newest command, as its gate decides (zero torque when stale or bogus).
void PlantApp::runRealtime() {
  const auto period = seconds(scenario_.timing.T_s);
  // The integration itself is instantaneous, so up to 80 % of the period can be spent waiting.
  const auto answer_budget = std::min(period * 4 / 5, seconds(scenario_.timing.deadline_s));
  const auto epoch = Clock::now();
  const auto plant_now_s = [epoch] {
    return std::chrono::duration<double>(Clock::now() - epoch).count();
  };
  applyDisturbances();
  takeGateRequests();
  for (auto& r : robots_) publish(*r, r->loop.sample(plant_now_s(), dds::steadyNowNs()));
  std::size_t closed = 0;
  while (closed < robots_.size() && !stopping_.load()) {
    takeTorques(Clock::now() + kResendAfter);
    checkClaims();
    const auto now = Clock::now();
    for (auto& r : robots_) {
      if (r->loop.step() > 0 || r->loop.finished()) continue;
      if (r->answered) {
        reportGate(*r, r->loop.integrateAnswer(*r->newest), /*force=*/true);
        ++closed;
      } else if (now - r->sent >= kResendAfter) {
        // Repeat the same sample until it is answered: a reader whose side of the match
        // completed after the first sample never got it (realtime topics are volatile).
        publish(*r, r->loop.resend(dds::steadyNowNs()));
      }
    }
  }
  const auto t0 = Clock::now();
  for (long k = 1; !robots_.front()->loop.finished() && !stopping_.load(); ++k) {
    const auto tick = t0 + k * period;
    std::this_thread::sleep_until(tick);
    applyDisturbances();
    takeGateRequests();
    checkClaims();
    // The first robot published moves on each period: the last ones' answers come last, and
    // with a fixed order the highest ids were always the late ones of a loaded machine.
    const std::size_t n = robots_.size();
    for (std::size_t i = 0; i < n; ++i) {
      Robot& r = *robots_[(i + static_cast<std::size_t>(k)) % n];
      publish(r, r.loop.sample(plant_now_s(), dds::steadyNowNs()));
    }
    const auto budget_end = tick + answer_budget;
    for (std::size_t answered = 0; answered < robots_.size() && Clock::now() < budget_end;) {
      takeTorques(budget_end);
      answered = 0;
      for (const auto& r : robots_) answered += r->answered ? 1 : 0;
    }
    for (auto& r : robots_) {
      reportGate(*r, r->loop.integrate(plant_now_s(), r->newest ? &*r->newest : nullptr));
    }
  }
  for (const auto& r : robots_) logFinished(*r);
}

void PlantApp::run() {
  if (!waitForPeers()) {
    if (stopping_.load()) return;
    throw dds::DdsError("no controller (or not every reader) matched within 60 s");
  }
  spdlog::info("robot{} {}: every peer matched, starting", ids_.size() == 1 ? "" : "s", ids_text_);
  if (realtime_) {
    runRealtime();
  } else {
    runLockstep();
  }
  if (!stopping_.load()) idleUntilStopped();
}

}  // namespace nadc::plant
