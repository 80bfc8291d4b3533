#include "monitor_app.hpp"

#include <spdlog/spdlog.h>

#include "nadc/dds/conversions.hpp"

namespace nadc::monitor {

namespace {
constexpr double kNisDegraded = 50.0;  ///< NIS far above its mean of 2 (χ², 2 dof)
constexpr auto kStateSilence = std::chrono::seconds(2);
}  // namespace

MonitorApp::MonitorApp(const dds::ServiceOptions& options) : scenario_(options.loadScenario()) {
  state_listener_ = std::make_unique<dds::TakeListener<msg::RobotState>>(
      [this](const msg::RobotState& s, const dds::fdds::SampleInfo&) {
        if (!dds::isValid(s)) return;
        std::lock_guard lock(mutex_);
        Seen& seen = robots_[s.robot_id()];
        seen.state = s;
        seen.state_received = std::chrono::steady_clock::now();
        ++seen.samples;
      });
  diag_listener_ = std::make_unique<dds::TakeListener<msg::EstimatorDiagnostics>>(
      [this](const msg::EstimatorDiagnostics& d, const dds::fdds::SampleInfo&) {
        if (!dds::isValid(d)) return;
        std::lock_guard lock(mutex_);
        robots_[d.robot_id()].diagnostics = d;
      });
  const bool realtime = scenario_.timing.mode == TimingMode::kRealtime;
  const dds::QosProfiles qos = dds::qosProfiles(realtime);
  participant_ = std::make_unique<dds::Participant>(dds::resolveProfileFile(options.profile),
                                                    options.domain, "monitor");
  auto* state_topic = dds::topicOf<msg::RobotState>(*participant_, dds::topic::kRobotState);
  auto* diag_topic =
      dds::topicOf<msg::EstimatorDiagnostics>(*participant_, dds::topic::kDiagnostics);
  auto* health_topic = dds::topicOf<msg::HealthStatus>(*participant_, dds::topic::kHealth);
  health_writer_ = participant_->writer(health_topic, "realtime_writer");
  participant_->reader(state_topic, qos.control_reader, state_listener_.get());
  participant_->reader(diag_topic, qos.stream_reader, diag_listener_.get());
  spdlog::info("monitor ready (domain {})", options.domain);
}

MonitorApp::~MonitorApp() { participant_.reset(); }

void MonitorApp::stop() {
  stopping_.store(true);
  wake_.notify_all();
}

msg::HealthStatus MonitorApp::assess(std::uint32_t id, const Seen& seen) const {
  msg::HealthStatus h;
  h.robot_id(id);
  h.service("system");
  h.level(msg::HEALTH_OK);
  h.samples_seen(seen.samples);
  h.deadline_missed(state_listener_->deadlineMissed());
  h.liveliness_lost(state_listener_->livelinessLost());
  std::vector<msg::HealthReason> reasons;
  const auto reason = [&](const char* code, const std::string& detail, msg::HealthLevel level) {
    msg::HealthReason r;
    r.code(code);
    r.detail(detail.substr(0, 255));
    reasons.push_back(r);
    if (level > h.level()) h.level(level);
  };
  if (seen.state) {
    h.k(seen.state->k());
    h.stale_intervals(seen.state->stale_intervals());
    if (seen.state->stale_intervals() > 0) {
      reason("stale_commands",
             std::to_string(seen.state->stale_intervals()) + " intervals without a fresh command",
             msg::HEALTH_DEGRADED);
    }
    if (std::chrono::steady_clock::now() - seen.state_received > kStateSilence &&
        seen.state->realtime()) {
      reason("state_silent", "no RobotState for 2 s", msg::HEALTH_FAULT);
    }
  }
  if (seen.diagnostics) {
    h.dropped_samples(seen.diagnostics->dropped_samples());
    if (seen.diagnostics->nis() > kNisDegraded) {
      reason("nis_high", "NIS " + std::to_string(seen.diagnostics->nis()), msg::HEALTH_DEGRADED);
    }
  }
  if (h.deadline_missed() > 0) {
    reason("deadline_missed", std::to_string(h.deadline_missed()), msg::HEALTH_DEGRADED);
  }
  if (h.liveliness_lost() > 0) {
    reason("liveliness_lost", std::to_string(h.liveliness_lost()), msg::HEALTH_DEGRADED);
  }
  if (reasons.size() > 16) reasons.resize(16);
  h.reasons(std::move(reasons));
  return h;
}

void MonitorApp::run() {
  std::unique_lock lock(mutex_);
  while (!stopping_.load()) {
    wake_.wait_for(lock, std::chrono::seconds(1), [this] { return stopping_.load(); });
    for (const auto& [id, seen] : robots_) {
      msg::HealthStatus h = assess(id, seen);
      health_writer_->write(&h);
    }
  }
}

}  // namespace nadc::monitor
