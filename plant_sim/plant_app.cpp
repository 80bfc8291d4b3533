#include "plant_app.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <optional>
#include <thread>
#include <vector>

#include "nadc/dds/conversions.hpp"

namespace nadc::plant {

namespace {

using Clock = std::chrono::steady_clock;

Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

static_assert(msg::GATE_LEVEL_NOMINAL == static_cast<int>(GateLevel::kNominal) &&
              msg::GATE_LEVEL_DEGRADED == static_cast<int>(GateLevel::kDegraded) &&
              msg::GATE_LEVEL_STOP == static_cast<int>(GateLevel::kStop) &&
              msg::GATE_LEVEL_ESTOP == static_cast<int>(GateLevel::kEstop));

TorqueSample toSample(const msg::WheelTorque& w) {
  return TorqueSample{w.robot_id(), static_cast<std::int64_t>(w.k()), w.state_sent_ns(),
                      Vec2{w.tau_Nm()[0], w.tau_Nm()[1]}};
}

}  // namespace

PlantApp::PlantApp(const dds::ServiceOptions& options)
    : scenario_(options.loadScenario()),
      options_(options),
      realtime_(scenario_.timing.mode == TimingMode::kRealtime),
      loop_(scenario_, options.robot_id) {
  const std::uint32_t id = options.robot_id;
  torque_listener_ = std::make_unique<dds::TakeListener<msg::WheelTorque>>(
      [this](const msg::WheelTorque& w, const dds::fdds::SampleInfo&) {
        const Admission a = loop_.admit(toSample(w));
        if (a == Admission::kOtherRobot) return;
        if (a == Admission::kRefused || !dds::isValid(w)) {
          refused_.fetch_add(1);
          return;
        }
        torque_.put(w);
      });
  disturbance_listener_ = std::make_unique<dds::TakeListener<msg::Disturbance>>(
      [this, id](const msg::Disturbance& d, const dds::fdds::SampleInfo&) {
        if (d.robot_id() == id || d.robot_id() == 0) disturbances_.push(d);
      });

  gate_listener_ = std::make_unique<dds::TakeListener<msg::GateRequest>>(
      [this, id](const msg::GateRequest& r, const dds::fdds::SampleInfo&) {
        if (r.robot_id() == id) gate_requests_.push(r);
      });

  const dds::QosProfiles qos = dds::qosProfiles(realtime_);
  participant_ = std::make_unique<dds::Participant>(dds::resolveProfileFile(options.profile),
                                                    options.domain, "plant_" + std::to_string(id));
  auto* state_topic = dds::topicOf<msg::RobotState>(*participant_, dds::topic::kRobotState);
  auto* torque_topic = dds::topicOf<msg::WheelTorque>(*participant_, dds::topic::kWheelTorque);
  auto* disturbance_topic = dds::topicOf<msg::Disturbance>(*participant_, dds::topic::kDisturbance);
  state_writer_ = participant_->writer(state_topic, qos.control_writer);
  torque_reader_ = participant_->reader(torque_topic, qos.control_reader, torque_listener_.get());
  participant_->reader(disturbance_topic, qos.command_reader, disturbance_listener_.get());
  participant_->reader(dds::topicOf<msg::GateRequest>(*participant_, dds::topic::kGateRequest),
                       qos.command_reader, gate_listener_.get());
  gate_writer_ = participant_->writer(
      dds::topicOf<msg::GateStatus>(*participant_, dds::topic::kGateStatus), qos.command_writer);
  spdlog::info("robot {} ready ({} mode, T = {} s, {} steps, domain {})", id,
               realtime_ ? "realtime" : "lockstep", scenario_.timing.T_s, scenario_.steps(),
               options.domain);
}

PlantApp::~PlantApp() { participant_.reset(); }

void PlantApp::stop() {
  stopping_.store(true);
  torque_.interrupt();
  disturbances_.interrupt();
}

bool PlantApp::waitForPeers() {
  const auto keep = [this] { return !stopping_.load(); };
  const auto timeout = std::chrono::seconds(60);
  if (!dds::waitForWriters(torque_reader_, 1, timeout, keep)) return false;
  return dds::waitForReaders(state_writer_, options_.wait_readers, timeout, keep);
}

void PlantApp::applyDisturbances() {
  std::vector<msg::Disturbance> pending;
  disturbances_.drain(pending, Clock::now());
  for (const msg::Disturbance& d : pending) {
    std::string why;
    const auto event = dds::toCore(d, loop_.time_s(), why);
    if (!event) {
      spdlog::warn("disturbance {} refused: {}", d.request_id(), why);
      refused_.fetch_add(1);
      continue;
    }
    if (!loop_.inject(*event)) {
      spdlog::warn("disturbance {} refused: queue full", d.request_id());
      continue;
    }
    spdlog::info("disturbance {} ({}) queued for t = {} s", d.request_id(),
                 event->kind == DisturbanceEvent::Kind::kPayload ? "payload" : "friction fault",
                 event->time_s);
  }
}

void PlantApp::takeGateRequests() {
  std::vector<msg::GateRequest> pending;
  gate_requests_.drain(pending, Clock::now());
  for (const msg::GateRequest& r : pending) {
    if (r.action() != msg::GATE_REQUEST_ESTOP && r.action() != msg::GATE_REQUEST_CLEAR) {
      spdlog::warn("gate request {} refused: unknown action", r.request_id());
      refused_.fetch_add(1);
      continue;
    }
    const bool estop = r.action() == msg::GATE_REQUEST_ESTOP;
    const std::string reason = r.reason().to_string();
    spdlog::warn("robot {}: operator {} (request {}){}{}", options_.robot_id,
                 estop ? "E-stop" : "E-stop clear", r.request_id(), reason.empty() ? "" : ": ",
                 reason);
    gate_request_ = PendingGateRequest{r.request_id(), estop};
    loop_.requestGate(estop);  // the newest request wins
  }
}

void PlantApp::reportGate(const GateOutput& out, bool force) {
  bool changed = force || reported_level_ != out.level;
  if (gate_request_) {
    last_request_id_ = gate_request_->id;
    // An E-stop always latches; a clear is refused while something would trigger it again.
    last_request_done_ = gate_request_->estop == (out.level == GateLevel::kEstop);
    if (!last_request_done_) {
      spdlog::warn("robot {}: request {} not done: the gate stays {}", options_.robot_id,
                   last_request_id_, gateLevelName(out.level));
    }
    gate_request_.reset();
    changed = true;
  }
  if (!changed) return;
  if (reported_level_ && reported_level_ != out.level) {
    spdlog::info("robot {}: gate {} -> {} at t = {:.2f} s", options_.robot_id,
                 gateLevelName(*reported_level_), gateLevelName(out.level), loop_.time_s());
  }
  reported_level_ = out.level;
  const GateCounters& c = loop_.gate().counters();
  msg::GateStatus g;
  g.robot_id(options_.robot_id);
  g.k(loop_.step());
  g.t_s(loop_.time_s());
  g.level(static_cast<msg::GateLevelCode>(static_cast<std::uint32_t>(out.level)));
  g.level_reasons(loop_.gate().levelReasons());
  g.estops(c.estops);
  g.estop_clears(c.estop_clears);
  g.braked_intervals(c.braked_intervals);
  g.last_request_id(last_request_id_);
  g.last_request_done(last_request_done_);
  gate_writer_->write(&g);
}

void PlantApp::publishState(const StateSample& state) {
  msg::RobotState s = dds::makeRobotState(state.robot_id, state.k, state.t_s, state.measured,
                                          state.true_state, state.tau_applied_Nm);
  s.stale_intervals(state.stale_intervals);
  s.late_commands(state.late_commands);
  s.disturbances_applied(state.disturbances_applied);
  s.realtime(state.realtime);
  s.sent_ns(state.sent_ns);
  state_writer_->write(&s);
}

void PlantApp::idleUntilStopped() {
  while (!stopping_.load()) {
    torque_.waitFor([](const msg::WheelTorque&) { return false; },
                    Clock::now() + std::chrono::milliseconds(200));
  }
}

void PlantApp::run() {
  if (!waitForPeers()) {
    if (stopping_.load()) return;
    throw dds::DdsError("no controller (or not every reader) matched within 60 s");
  }
  const std::uint32_t id = options_.robot_id;
  const auto period = seconds(scenario_.timing.T_s);
  const auto deadline = seconds(scenario_.timing.deadline_s);
  // Realtime: how long after sampling the plant waits for the answer to this very sample
  // before it integrates with the newest command it has.
  // The integration itself is instantaneous, so up to 80 % of the period can be spent waiting.
  const auto answer_budget = std::min(period * 4 / 5, deadline);
  spdlog::info("robot {}: every peer matched, starting", id);

  // Realtime plant time: seconds on the steady clock since the run started.
  const auto epoch = Clock::now();
  const auto plant_now_s = [epoch] {
    return std::chrono::duration<double>(Clock::now() - epoch).count();
  };
  const auto is_answer = [this](const msg::WheelTorque& w) { return loop_.isAnswer(toSample(w)); };
  auto t0 = epoch;
  while (!loop_.finished() && !stopping_.load()) {
    const long k = loop_.step();
    const auto tick = t0 + k * period;
    if (realtime_) std::this_thread::sleep_until(tick);
    applyDisturbances();
    takeGateRequests();
    publishState(loop_.sample(plant_now_s(), dds::steadyNowNs()));
    // Lockstep, and the first sample of a realtime run: wait for the answer (realtime: the
    // wall clock starts once the loop is closed, so start-up is never counted as stale).
    if (loop_.waitsForAnswer()) {
      std::optional<dds::LatestValue<msg::WheelTorque>::Stamped> answer;
      while (!answer && !stopping_.load()) {
        answer = torque_.waitFor(is_answer, Clock::now() + std::chrono::milliseconds(500));
        // Repeat the same sample (the controller drops duplicates) until it is answered.
        // Realtime topics are volatile: a reader whose side of the match completed after the
        // first sample never gets it, and the loop would never close. Lockstep: a restarted
        // controller answers only states sent after it started.
        if (!answer && !stopping_.load()) publishState(loop_.resend(dds::steadyNowNs()));
      }
      if (!answer) break;
      reportGate(loop_.integrateAnswer(toSample(answer->value)), /*force=*/k == 0);
      if (realtime_) t0 = Clock::now() - k * period;
      continue;
    }
    // Realtime: the answer to this sample if it comes within the budget, else the newest
    // command; the gate decides whether it is applied (zero torque when stale or bogus).
    auto newest = torque_.waitFor(is_answer, tick + answer_budget);
    if (!newest) newest = torque_.peek();
    const TorqueSample command = newest ? toSample(newest->value) : TorqueSample{};
    reportGate(loop_.integrate(plant_now_s(), newest ? &command : nullptr));
  }
  const GateCounters& gate = loop_.gate().counters();
  spdlog::info(
      "robot {}: run finished at step {} (stale intervals {}, late commands {}, "
      "refused samples {}, malformed samples {}; gate {}, braked intervals {}, E-stops {})",
      id, loop_.step(), gate.stale_intervals, gate.late_commands, refused_.load(),
      dds::malformedSampleCount().load(), gateLevelName(loop_.gate().level()),
      gate.braked_intervals, gate.estops);
  if (realtime_) {
    const PlantLoop::Ages& applied = loop_.appliedAges();
    spdlog::info(
        "robot {}: applied commands {}, age mean {:.1f} ms max {:.1f} ms (deadline {:.0f} ms)", id,
        applied.count, applied.mean_s() * 1e3, applied.max_s * 1e3,
        std::chrono::duration<double, std::milli>(deadline).count());
  }
  idleUntilStopped();
}

}  // namespace nadc::plant
