#include "monitor_app.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string_view>
#include <thread>

#include "http_endpoint.hpp"
#include "nadc/dds/conversions.hpp"
#include "nadc/dds/writer_id.hpp"

namespace nadc::monitor {

namespace {

/// [s] Every robot's rules run at least this often, with or without a sample (silence, writer
/// status). Before, every robot's ran after every drain of the inbox: per sample, so the cost
/// grew with the square of the fleet.
constexpr double kSweepPeriodS = 0.02;

/// The loop takes what arrived at most this often: a wake-up per sample (4 per robot-step) was
/// a quarter of the monitor's CPU in futex wake-ups and task switches (perf, 150 realtime
/// robots). Every health threshold is 100 ms or more.
constexpr auto kDrainPeriod = std::chrono::milliseconds(5);

std::uint64_t deadlineOf(const WriterStatus& s, std::uint32_t id) {
  const auto it = s.deadline_missed.find(id);
  return it == s.deadline_missed.end() ? 0 : it->second;
}

ServiceObservation observe(const WriterStatus& s, std::uint32_t id, double last_sample_s,
                           double now_s, bool realtime, bool loop_closed) {
  ServiceObservation o;
  o.matched_writers = s.matched;
  o.alive_writers = s.alive;
  o.ever_matched = s.ever_matched;
  o.deadline_missed = deadlineOf(s, id);
  o.liveliness_lost = s.liveliness_lost;
  o.since_last_sample_s = last_sample_s < 0 ? 0.0 : now_s - last_sample_s;
  o.realtime = realtime;
  o.loop_closed = loop_closed;
  return o;
}

/// The robot's own reasons followed by its services' (code prefixed with the service).
HealthReport combined(const RobotSnapshot& r) {
  HealthReport all = r.report;
  for (const ServiceSnapshot& svc : r.services) {
    for (HealthReason reason : svc.report.reasons) {
      reason.code = svc.name + "." + reason.code;
      all.reasons.push_back(reason);
    }
    all.level = worse(all.level, svc.report.level);
  }
  return all;
}

std::string changeKey(const HealthReport& r) {
  std::string key = healthLevelName(r.level);
  for (const HealthReason& reason : r.reasons) key += " " + reason.code;
  return key;
}

std::string reasonList(const HealthReport& r) {
  std::string text;
  for (const HealthReason& reason : r.reasons)
    text += (text.empty() ? "" : "; ") + describe(reason);
  return text.empty() ? "no reason" : text;
}

}  // namespace

void ControllerDirectory::on_participant_discovery(
    fdds::DomainParticipant*, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) {
  using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
  if (info.status != Status::DISCOVERED_PARTICIPANT &&
      info.status != Status::CHANGED_QOS_PARTICIPANT)
    return;  // a participant that left keeps its name: an owner change still names the old one
  const auto& data = info.info.m_userData.data_vec();
  std::string identity = decodeControllerIdentity(
      std::string_view(reinterpret_cast<const char*>(data.data()), data.size()));  // NOLINT
  if (identity.empty()) return;
  Prefix prefix{};
  const auto& guid = info.info.m_guid.guidPrefix.value;
  std::copy(std::begin(guid), std::end(guid), prefix.begin());
  std::lock_guard lock(mutex_);
  identities_[prefix] = std::move(identity);
}

std::string ControllerDirectory::identityOf(const OwnerChanges::WriterId& writer) const {
  Prefix prefix{};
  std::copy_n(writer.begin(), prefix.size(), prefix.begin());
  std::lock_guard lock(mutex_);
  const auto it = identities_.find(prefix);
  return it == identities_.end() ? std::string() : it->second;
}

MonitorApp::MonitorApp(const MonitorOptions& options)
    : options_(options),
      scenario_(options.service.loadScenario()),
      start_(std::chrono::steady_clock::now()) {
  realtime_ = scenario_.timing.mode == TimingMode::kRealtime;
  const auto box = [this](auto sample, const fdds::InstanceHandle_t& writer) {
    if (!dds::isValid(sample)) {
      refused_.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    inbox_.push(Arrival{sample, nowS(), dds::writerId(writer)}, /*notify=*/false);
  };
  const dds::QosProfiles qos = dds::qosProfiles(realtime_);
  const auto woken = [this] { inbox_.notify(); };
  state_listener_ = std::make_unique<WatchListener<msg::RobotState>>(box, qos.batched, woken);
  reference_listener_ = std::make_unique<WatchListener<msg::Reference>>(box, qos.batched, woken);
  torque_listener_ = std::make_unique<WatchListener<msg::WheelTorque>>(box, qos.batched, woken);
  diag_listener_ =
      std::make_unique<WatchListener<msg::EstimatorDiagnostics>>(box, qos.batched, woken);

  if (options.http != "off") {
    std::string host;
    int port = 0;
    parseHostPort(options.http, host, port);
    http_ = std::make_unique<HttpEndpoint>(host, port, [this] { return snapshot(); });
    spdlog::info("HTTP on {}:{} (/healthz, /metrics)", host, http_->port());
  }

  participant_ =
      std::make_unique<dds::Participant>(dds::resolveProfileFile(options.service.profile),
                                         options.service.domain, "monitor", &controllers_);
  auto& p = *participant_;
  auto* health_topic = dds::topicOf<msg::HealthStatus>(p, dds::topic::kHealth);
  // Durable (TRANSIENT_LOCAL, keep last per robot and service): a late `nadc health` or
  // dashboard gets the current state at once.
  health_writer_ = p.writer(health_topic, qos.command_writer);
  // Lockstep: the observers' log topics (batching.hpp), all with the batch reader profile.
  const auto profile = [&qos](const std::string& realtime_profile) {
    return qos.batched ? qos.batch_reader : realtime_profile;
  };
  p.reader(dds::observerTopicOf<msg::RobotState>(p, dds::topic::kRobotState, qos.batched),
           profile(qos.control_observer_reader), state_listener_.get());
  p.reader(dds::observerTopicOf<msg::Reference>(p, dds::topic::kReference, qos.batched),
           profile(qos.observer_reader), reference_listener_.get());
  p.reader(dds::observerTopicOf<msg::WheelTorque>(p, dds::topic::kWheelTorque, qos.batched),
           profile(qos.torque_observer_reader), torque_listener_.get());
  p.reader(
      dds::observerTopicOf<msg::EstimatorDiagnostics>(p, dds::topic::kDiagnostics, qos.batched),
      profile(qos.observer_reader), diag_listener_.get());
  spdlog::info("monitor ready (domain {}, {} mode, NIS bound {}, rate window {} s)",
               options.service.domain, realtime_ ? "realtime" : "lockstep",
               scenario_.health.nis_bound, scenario_.health.nis_rate_window_s);
}

MonitorApp::~MonitorApp() {
  http_.reset();
  participant_.reset();
}

void MonitorApp::stop() {
  stopping_.store(true);
  inbox_.interrupt();
}

double MonitorApp::nowS() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void MonitorApp::handle(const Arrival& a) {
  const auto robot = [this](std::uint32_t id) -> Robot& {
    auto it = robots_.find(id);
    if (it == robots_.end()) it = robots_.emplace(id, Robot(scenario_.health)).first;
    it->second.dirty = true;
    return it->second;
  };
  const double T = scenario_.timing.T_s;
  if (const auto* s = std::get_if<msg::RobotState>(&a.sample)) {
    Robot& r = robot(s->robot_id());
    r.last_state_s = a.received_s;
    // A plant waiting for its answer repeats the same state (same k): alive, not a new sample.
    if (static_cast<long>(s->k()) == r.last_state_k) return;
    r.last_state_k = static_cast<long>(s->k());
    r.rules.addPlantSample({s->t_s(), s->stale_intervals()});
    r.arrivals.add(a.received_s);
    r.stale_intervals = s->stale_intervals();
    ++r.state_samples;
    r.t_s = std::max(r.t_s, s->t_s());
  } else if (const auto* ref = std::get_if<msg::Reference>(&a.sample)) {
    robot(ref->robot_id()).last_reference_s = a.received_s;
  } else if (const auto* w = std::get_if<msg::WheelTorque>(&a.sample)) {
    Robot& r = robot(w->robot_id());
    r.last_control_s = a.received_s;
    r.loop_closed = true;
    const bool first = !r.owner.seen();
    if (r.owner.update(a.writer) || first) {
      r.owner_identity = controllers_.identityOf(a.writer);
      const std::string who =
          r.owner_identity.empty() ? std::string("unknown controller") : r.owner_identity;
      if (first) {
        spdlog::info("robot {}: commands from controller writer {} ({})", w->robot_id(),
                     dds::writerName(a.writer), who);
      } else {
        spdlog::warn(
            "robot {}: its commands come from another controller (writer {}, {}) at t = {:.2f} "
            "s: owner change {}",
            w->robot_id(), dds::writerName(a.writer), who, r.t_s, r.owner.changes());
      }
    }
  } else if (const auto* d = std::get_if<msg::EstimatorDiagnostics>(&a.sample)) {
    Robot& r = robot(d->robot_id());
    // A primary and its standby both publish each robot's diagnostics, each with its own
    // counters (missing references, rejected inputs): only the owner's describe the estimator
    // that drives the robot. Mixed, every flip of a counter between the two was a new event.
    if (r.owner.seen() && !dds::sameParticipant(a.writer, r.owner.owner())) {
      ++r.shadow_diagnostics;
      return;
    }
    EstimatorSample e;
    e.k = static_cast<long>(d->k());
    e.t_s = static_cast<double>(d->k()) * T;
    e.innovation_norm_Nm = std::hypot(d->innovation_Nm()[0], d->innovation_Nm()[1]);
    e.nis = d->nis();
    e.p_trace = d->p_trace();
    e.p_diag_mean = d->p_diag_mean();
    const auto& te = d->tracking_error();
    e.tracking_error_norm = std::sqrt(te[0] * te[0] + te[1] * te[1] + te[2] * te[2]);
    e.saturated = d->saturated();
    e.rejected_inputs = d->rejected_inputs();
    e.missing_reference = d->missing_reference();
    e.kalman_result = d->kalman_result();
    r.rules.addEstimatorSample(e);
    r.last_control_s = a.received_s;
    r.loop_closed = true;
    r.k = std::max(r.k, e.k);
    r.t_s = std::max(r.t_s, e.t_s);
  }
}

RobotSnapshot MonitorApp::snapshotOf(std::uint32_t id, const Robot& r) const {
  RobotSnapshot s;
  s.robot_id = id;
  s.report = r.rules.report(r.t_s);
  s.figures = r.rules.figures();
  s.state_samples = r.state_samples;
  s.stale_intervals = r.stale_intervals;
  s.sample_rate_hz = r.arrivals.rateHz();
  s.period_jitter_s = r.arrivals.jitterS();
  s.t_s = r.t_s;
  const double now = nowS();
  const auto service = [&](const char* name, const ServiceHealth& h) {
    ServiceSnapshot svc;
    svc.name = name;
    svc.report = h.report(now);
    svc.observation = h.observation();
    svc.deadline_missed = h.deadlineMissed();
    return svc;
  };
  s.services = {service("plant", r.plant), service("controller", r.controller),
                service("planner", r.planner)};
  s.level = combined(s).level;
  const double newest = std::max({r.last_state_s, r.last_reference_s, r.last_control_s});
  s.owner_changes = r.owner.changes();
  if (r.owner.seen()) {
    s.owner_writer = dds::writerName(r.owner.owner());
    s.owner_controller =
        r.owner_identity.empty() ? controllers_.identityOf(r.owner.owner()) : r.owner_identity;
    s.owner_strength = identityStrength(s.owner_controller);
  }
  s.since_last_data_s = now - newest;  // the newest is ≥ 0: every robot here sent something
  s.stale_after_s = scenario_.health.stale_after_s;
  return s;
}

MonitorSnapshot MonitorApp::snapshot() const {
  MonitorSnapshot s;
  {
    std::lock_guard lock(mutex_);
    for (const auto& [id, r] : robots_) s.robots.push_back(snapshotOf(id, r));
  }
  s.dropped_samples = refused_.load() + dds::malformedSampleCount().load();
  s.uptime_s = nowS();
  return s;
}

void MonitorApp::publish(std::uint32_t id, const Robot& r, const std::string& service,
                         const HealthReport& report) {
  msg::HealthStatus h;
  h.robot_id(id);
  h.service(service);
  h.k(r.k);
  h.level(dds::toMsg(report.level));
  std::vector<msg::HealthReason> reasons;
  for (const HealthReason& reason : report.reasons) {
    if (reasons.size() == msg::HEALTH_REASONS_MAX) break;  // the IDL bounds
    msg::HealthReason m;
    m.code(reason.code.substr(0, 64));
    m.detail(describe(reason).substr(0, 256));
    reasons.push_back(std::move(m));
  }
  h.reasons(std::move(reasons));
  h.samples_seen(service == "controller" ? r.rules.figures().samples : r.state_samples);
  const ServiceHealth& svc = service == "plant"        ? r.plant
                             : service == "controller" ? r.controller
                                                       : r.planner;
  h.deadline_missed(service == "system" ? r.plant.deadlineMissed() + r.controller.deadlineMissed() +
                                              r.planner.deadlineMissed()
                                        : svc.deadlineMissed());
  h.liveliness_lost(service == "system" ? r.plant.observation().liveliness_lost +
                                              r.controller.observation().liveliness_lost +
                                              r.planner.observation().liveliness_lost
                                        : svc.observation().liveliness_lost);
  h.stale_intervals(r.stale_intervals);
  h.dropped_samples(refused_.load() + dds::malformedSampleCount().load());
  health_writer_->write(&h);
}

void MonitorApp::evaluate(double now_s, bool publish_all) {
  std::lock_guard lock(mutex_);
  const WriterStatus plant = state_listener_->status();
  const WriterStatus planner = reference_listener_->status();
  const WriterStatus controller = torque_listener_->status();
  const bool sweep = publish_all || now_s >= next_sweep_s_;
  if (sweep) next_sweep_s_ = now_s + kSweepPeriodS;
  for (auto& [id, r] : robots_) {
    if (!sweep && !r.dirty) continue;
    r.dirty = false;
    r.plant.update(observe(plant, id, r.last_state_s, now_s, realtime_, r.loop_closed), now_s);
    r.planner.update(observe(planner, id, r.last_reference_s, now_s, realtime_, r.loop_closed),
                     now_s);
    r.controller.update(observe(controller, id, r.last_control_s, now_s, realtime_, r.loop_closed),
                        now_s);
    const RobotSnapshot snap = snapshotOf(id, r);
    const HealthReport all = combined(snap);
    const std::string key = changeKey(all);
    const bool changed = key != r.published_key;
    if (changed) {
      const std::string from = !r.announced ? "(new)"
                               : r.published_level == all.level
                                   ? "reasons changed,"
                                   : healthLevelName(r.published_level);
      if (all.level > r.published_level || (!r.announced && all.level != HealthLevel::kOk)) {
        spdlog::warn("robot {}: {} -> {} at t = {:.2f} s: {}", id, from, healthLevelName(all.level),
                     r.t_s, reasonList(all));
      } else {
        spdlog::info("robot {}: {} -> {} at t = {:.2f} s: {}", id, from, healthLevelName(all.level),
                     r.t_s, reasonList(all));
      }
      r.published_key = key;
      r.published_level = all.level;
      r.announced = true;
    }
    if (changed || publish_all) {
      publish(id, r, "system", all);
      for (const ServiceSnapshot& svc : snap.services) publish(id, r, svc.name, svc.report);
    }
  }
}

void MonitorApp::run() {
  std::vector<Arrival> batch;
  double next_publish_s = 0;
  while (!stopping_.load()) {
    inbox_.drain(batch, std::chrono::steady_clock::now() + std::chrono::milliseconds(100));
    const auto drained = std::chrono::steady_clock::now();
    {
      std::lock_guard lock(mutex_);
      for (const Arrival& a : batch) handle(a);
    }
    const double now = nowS();
    const bool periodic = now >= next_publish_s;
    if (periodic) next_publish_s = now + options_.publish_period_s;
    evaluate(now, periodic);
    if (!batch.empty() && !stopping_.load()) std::this_thread::sleep_until(drained + kDrainPeriod);
  }
  // What came during the last wait counts too (interrupted: drain does not wait).
  inbox_.drain(batch, std::chrono::steady_clock::now());
  std::lock_guard lock(mutex_);
  for (const Arrival& a : batch) handle(a);
  for (const auto& [id, r] : robots_) {
    spdlog::info(
        "robot {}: {} RobotState, {} diagnostics (and {} of a controller that did not own it), "
        "final state {}, NIS mean {:.3g}",
        id, r.state_samples, r.rules.figures().samples, r.shadow_diagnostics,
        healthLevelName(r.published_level), r.rules.figures().nis_mean);
  }
}

}  // namespace nadc::monitor
