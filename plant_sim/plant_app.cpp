#include "plant_app.hpp"

#include <spdlog/spdlog.h>

#include <array>
#include <chrono>
#include <optional>
#include <thread>

#include "nadc/dds/conversions.hpp"

namespace nadc::plant {

namespace {

using Clock = std::chrono::steady_clock;

Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

}  // namespace

PlantApp::PlantApp(const dds::ServiceOptions& options)
    : scenario_(options.loadScenario()),
      options_(options),
      realtime_(scenario_.timing.mode == TimingMode::kRealtime) {
  const std::uint32_t id = options.robot_id;
  torque_listener_ = std::make_unique<dds::TakeListener<msg::WheelTorque>>(
      [this, id](const msg::WheelTorque& w, const dds::fdds::SampleInfo&) {
        if (w.robot_id() != id) return;
        if (!dds::isValid(w)) {
          refused_.fetch_add(1);
          return;
        }
        torque_.put(w);
      });
  disturbance_listener_ = std::make_unique<dds::TakeListener<msg::Disturbance>>(
      [this, id](const msg::Disturbance& d, const dds::fdds::SampleInfo&) {
        if (d.robot_id() == id || d.robot_id() == 0) disturbances_.push(d);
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

void PlantApp::applyDisturbances(RobotSimulator& robot) {
  std::vector<msg::Disturbance> pending;
  disturbances_.drain(pending, Clock::now());
  for (const msg::Disturbance& d : pending) {
    std::string why;
    const auto event = dds::toCore(d, robot.time_s(), why);
    if (!event) {
      spdlog::warn("disturbance {} refused: {}", d.request_id(), why);
      refused_.fetch_add(1);
      continue;
    }
    if (!robot.inject(*event)) {
      spdlog::warn("disturbance {} refused: queue full", d.request_id());
      continue;
    }
    ++disturbances_applied_;
    spdlog::info("disturbance {} ({}) queued for t = {} s", d.request_id(),
                 event->kind == DisturbanceEvent::Kind::kPayload ? "payload" : "friction fault",
                 event->time_s);
  }
}

std::int64_t PlantApp::publishState(const RobotSimulator& robot, const Measurement& m) {
  msg::RobotState s = dds::makeRobotState(options_.robot_id, robot.step(), robot.time_s(), m,
                                          robot.state(), robot.lastApplied());
  s.stale_intervals(stale_intervals_);
  s.late_commands(late_commands_);
  s.disturbances_applied(disturbances_applied_);
  s.realtime(realtime_);
  s.sent_ns(dds::steadyNowNs());
  state_writer_->write(&s);
  return s.sent_ns();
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
  RobotSimulator robot(simulatorConfig(scenario_), initialPlantState(scenario_, id),
                       noiseSeed(scenario_, id));
  const long n = scenario_.steps();
  const double T = scenario_.timing.T_s;
  const auto period = seconds(T);
  const auto deadline = seconds(scenario_.timing.deadline_s);
  // Realtime: how long after sampling the plant waits for the answer to this very sample
  // before it integrates with the newest command it has.
  // The integration itself is instantaneous, so up to 80 % of the period can be spent waiting.
  const auto answer_budget = std::min(period * 4 / 5, deadline);
  spdlog::info("robot {}: every peer matched, starting", id);

  auto t0 = Clock::now();
  // State k % 256: when it was sampled, and its sent_ns (which its answer echoes).
  std::array<Clock::time_point, 256> sampled_at{};
  std::array<std::int64_t, 256> sent_ns{};
  for (long k = 0; k <= n && !stopping_.load(); ++k) {
    const auto tick = t0 + k * period;
    if (realtime_) std::this_thread::sleep_until(tick);
    applyDisturbances(robot);
    const std::size_t slot = static_cast<std::size_t>(k) % sampled_at.size();
    sampled_at[slot] = Clock::now();
    const Measurement m = robot.sample();
    sent_ns[slot] = publishState(robot, m);
    const auto is_answer = [k](const msg::WheelTorque& w) { return w.k() == k; };
    // Lockstep, and the first sample of a realtime run: wait for the answer (realtime: the
    // wall clock starts once the loop is closed, so start-up is never counted as stale).
    if (!realtime_ || k == 0) {
      std::optional<dds::LatestValue<msg::WheelTorque>::Stamped> answer;
      while (!answer && !stopping_.load()) {
        answer = torque_.waitFor(is_answer, Clock::now() + std::chrono::milliseconds(500));
        // Repeat the same sample (the controller drops duplicates) until it is answered.
        // Realtime topics are volatile: a reader whose side of the match completed after the
        // first sample never gets it, and the loop would never close. Lockstep: a restarted
        // controller answers only states sent after it started.
        if (!answer && !stopping_.load()) publishState(robot, m);
      }
      if (!answer) break;
      if (k < n) robot.advance(Vec2{answer->value.tau_Nm()[0], answer->value.tau_Nm()[1]});
      if (realtime_) t0 = Clock::now();
      continue;
    }
    // Realtime: the newest command, unless it is older than the deadline (safe stop).
    auto newest = torque_.waitFor(is_answer, tick + answer_budget);
    if (!newest) {
      ++late_commands_;
      newest = torque_.peek();
    }
    // A command is as old as the sample it answers: one answering state j was computed from
    // what the plant saw when it sampled j, however recently it arrived. A command for a step
    // not yet sampled (or too old to remember), or for step j of another run of this robot (a
    // plant restarted at k = 0 sees its old k again: the echoed sent_ns tells), is bogus.
    Vec2 tau{0, 0};
    const auto age_of = [&](const msg::WheelTorque& w) -> std::optional<Clock::duration> {
      const long j = static_cast<long>(w.k());
      if (j < 0 || j > k || k - j >= static_cast<long>(sampled_at.size())) return std::nullopt;
      const std::size_t at = static_cast<std::size_t>(j) % sampled_at.size();
      if (w.state_sent_ns() != sent_ns[at]) return std::nullopt;
      return Clock::now() - sampled_at[at];
    };
    const auto age = newest ? age_of(newest->value) : std::nullopt;
    if (age && *age <= deadline) {
      tau = Vec2{newest->value.tau_Nm()[0], newest->value.tau_Nm()[1]};
      applied_.add(std::chrono::duration<double>(*age).count());
    } else {
      ++stale_intervals_;
    }
    if (k < n) robot.advance(tau);
  }
  spdlog::info(
      "robot {}: run finished at step {} (stale intervals {}, late commands {}, "
      "refused samples {}, malformed samples {})",
      id, robot.step(), stale_intervals_, late_commands_, refused_.load(),
      dds::malformedSampleCount().load());
  if (realtime_) {
    spdlog::info(
        "robot {}: applied commands {}, age mean {:.1f} ms max {:.1f} ms (deadline {:.0f} ms)", id,
        applied_.count, applied_.mean_s() * 1e3, applied_.max_s * 1e3,
        scenario_.timing.deadline_s * 1e3);
  }
  idleUntilStopped();
}

}  // namespace nadc::plant
