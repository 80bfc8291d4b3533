#include "run_recorder.hpp"

#include <cmath>

#include "nadc/dds/conversions.hpp"
#include "nadc/robot/actuator.hpp"
#include "nadc/robot/plant.hpp"
#include "nadc/scenario/simulation.hpp"

namespace nadc::cli {

RunRecorder::RunRecorder(const std::string& profile_file, int domain, bool realtime,
                         const std::vector<std::uint32_t>& robot_ids, long diagnostics_every_n)
    : diagnostics_every_n_(diagnostics_every_n) {
  for (std::uint32_t id : robot_ids) robots_[id];
  const dds::QosProfiles qos = dds::qosProfiles(realtime);
  state_listener_ = std::make_unique<dds::TakeListener<msg::RobotState>>(
      [this](const msg::RobotState& s, const dds::fdds::SampleInfo&) {
        std::lock_guard lock(mutex_);
        auto it = robots_.find(s.robot_id());
        if (it == robots_.end()) return;
        last_state_at_ = std::chrono::steady_clock::now();
        it->second.states[static_cast<long>(s.k())] = s;
        updateComplete(it->second);
      },
      qos.batched);
  reference_listener_ = std::make_unique<dds::TakeListener<msg::Reference>>(
      [this](const msg::Reference& r, const dds::fdds::SampleInfo&) {
        std::lock_guard lock(mutex_);
        auto it = robots_.find(r.robot_id());
        if (it == robots_.end()) return;
        it->second.references[static_cast<long>(r.k())] = r;
        updateComplete(it->second);
      },
      qos.batched);
  diag_listener_ = std::make_unique<dds::TakeListener<msg::EstimatorDiagnostics>>(
      [this](const msg::EstimatorDiagnostics& d, const dds::fdds::SampleInfo&) {
        std::lock_guard lock(mutex_);
        auto it = robots_.find(d.robot_id());
        if (it == robots_.end()) return;
        it->second.diagnostics[static_cast<long>(d.k())] = d;
        updateComplete(it->second);
      },
      qos.batched);
  torque_listener_ = std::make_unique<dds::TakeListener<msg::WheelTorque>>(
      [this](const msg::WheelTorque& w, const dds::fdds::SampleInfo&) {
        torque_samples_.fetch_add(1);
        std::lock_guard lock(mutex_);
        auto it = robots_.find(w.robot_id());
        if (it == robots_.end()) return;
        if (static_cast<long>(w.k()) % diagnostics_every_n_ != 0) {  // a step without diagnostics
          it->second.torques_Nm[static_cast<long>(w.k())] = Vec2{w.tau_Nm()[0], w.tau_Nm()[1]};
          updateComplete(it->second);
        }
        if (w.state_sent_ns() <= 0) return;
        it->second.round_trip_us.push_back(static_cast<double>(w.sent_ns() - w.state_sent_ns()) *
                                           1e-3);
      },
      qos.batched);
  health_listener_ = std::make_unique<dds::TakeListener<msg::HealthStatus>>(
      [this](const msg::HealthStatus&, const dds::fdds::SampleInfo&) {
        health_samples_.fetch_add(1);
      });

  participant_ = std::make_unique<dds::Participant>(profile_file, domain, "recorder");
  auto& p = *participant_;
  const bool batched = qos.batched;  // lockstep: the observers' log topics (batching.hpp)
  auto* state_topic = dds::observerTopicOf<msg::RobotState>(p, dds::topic::kRobotState, batched);
  auto* ref_topic = dds::observerTopicOf<msg::Reference>(p, dds::topic::kReference, batched);
  auto* diag_topic =
      dds::observerTopicOf<msg::EstimatorDiagnostics>(p, dds::topic::kDiagnostics, batched);
  auto* torque_topic = dds::observerTopicOf<msg::WheelTorque>(p, dds::topic::kWheelTorque, batched);
  auto* health_topic = dds::topicOf<msg::HealthStatus>(p, dds::topic::kHealth);
  const std::string& observer = batched ? qos.batch_reader : qos.observer_reader;
  p.reader(state_topic, observer, state_listener_.get());
  p.reader(ref_topic, observer, reference_listener_.get());
  p.reader(diag_topic, observer, diag_listener_.get());
  p.reader(torque_topic, batched ? qos.batch_reader : qos.torque_observer_reader,
           torque_listener_.get());
  p.reader(health_topic, "realtime_reader", health_listener_.get());
}

RunRecorder::~RunRecorder() { participant_.reset(); }

bool RunRecorder::controlled(const Robot& r, long k) const {
  return r.diagnostics.count(k) || (k % diagnostics_every_n_ != 0 && r.torques_Nm.count(k));
}

void RunRecorder::updateComplete(Robot& r) {
  for (long k = r.contiguous_complete + 1;; ++k) {
    if (!r.states.count(k) || !r.references.count(k) || !controlled(r, k)) break;
    r.contiguous_complete = k;
  }
}

bool RunRecorder::complete(long last_k) const {
  std::lock_guard lock(mutex_);
  for (const auto& [id, r] : robots_) {
    if (r.contiguous_complete < last_k) return false;
  }
  return true;
}

bool RunRecorder::plantsDone(long last_k) const {
  std::lock_guard lock(mutex_);
  for (const auto& [id, r] : robots_) {
    if (!r.states.count(last_k)) return false;
  }
  return true;
}

double RunRecorder::stateSilenceS() const {
  std::lock_guard lock(mutex_);
  if (!last_state_at_) return 0.0;
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - *last_state_at_).count();
}

std::map<std::uint32_t, RobotProgress> RunRecorder::progress() const {
  std::lock_guard lock(mutex_);
  std::map<std::uint32_t, RobotProgress> out;
  for (const auto& [id, r] : robots_) {
    RobotProgress p;
    if (!r.states.empty()) {
      const msg::RobotState& s = r.states.rbegin()->second;
      p.k = static_cast<long>(s.k());
      p.t_s = s.t_s();
      p.stale_intervals = s.stale_intervals();
      p.late_commands = s.late_commands();
    }
    if (!r.diagnostics.empty()) {
      const msg::EstimatorDiagnostics& d = r.diagnostics.rbegin()->second;
      const auto& e = d.tracking_error();
      p.tracking_error = std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
      p.innovation_norm_Nm = std::hypot(d.innovation_Nm()[0], d.innovation_Nm()[1]);
    }
    out[id] = p;
  }
  return out;
}

std::vector<TraceRow> RunRecorder::trace(std::uint32_t id, const Scenario& scenario, long last_k,
                                         long& missing) const {
  std::lock_guard lock(mutex_);
  std::vector<TraceRow> rows;
  missing = 0;
  const auto rit = robots_.find(id);
  if (rit == robots_.end()) return rows;
  const Robot& r = rit->second;
  const double T = scenario.timing.T_s;
  rows.reserve(static_cast<std::size_t>(last_k + 1));
  for (long k = 0; k <= last_k; ++k) {
    const auto s = r.states.find(k);
    const auto ref = r.references.find(k);
    if (s == r.states.end() || ref == r.references.end() || !controlled(r, k)) {
      ++missing;
      continue;
    }
    const auto& xs = s->second.true_state();
    PlantState x;
    for (int i = 0; i < 7; ++i) x(i) = xs[static_cast<std::size_t>(i)];
    ControllerOutput out = withoutDiagnostics();
    if (const auto d = r.diagnostics.find(k); d != r.diagnostics.end()) {
      out.innovation_Nm = Vec2{d->second.innovation_Nm()[0], d->second.innovation_Nm()[1]};
      out.nis = d->second.nis();
      out.p_diag_mean = d->second.p_diag_mean();
      out.p_trace = d->second.p_trace();
      out.G_hat(0, 0) = d->second.g1();
      out.G_hat(0, 1) = d->second.g2();
      out.nu_c_now = Vec2{d->second.nu_c_now_radps()[0], d->second.nu_c_now_radps()[1]};
      out.tau_cmd_Nm = Vec2{d->second.tau_cmd_Nm()[0], d->second.tau_cmd_Nm()[1]};
      out.tau_Nm = Vec2{d->second.tau_Nm()[0], d->second.tau_Nm()[1]};
    } else {
      out.tau_Nm = r.torques_Nm.at(k);
    }
    // The torque applied on [t_k, t_{k+1}) is what the plant reports at k+1; after the last
    // sample nothing is integrated and the in-process loop records the saturated command.
    Vec2 applied = saturateTorque(out.tau_Nm, scenario.torque_limit_Nm);
    if (const auto next = r.states.find(k + 1); next != r.states.end()) {
      applied = Vec2{next->second.tau_applied_Nm()[0], next->second.tau_applied_Nm()[1]};
    }
    rows.push_back(makeTraceRow(k, static_cast<double>(k) * T, x,
                                dds::toCore(ref->second.ref_now()), out, applied, scenario.robot));
  }
  return rows;
}

LatencyStats RunRecorder::latency() const {
  std::lock_guard lock(mutex_);
  LatencyStats l;
  for (const auto& [id, r] : robots_) {
    l.round_trip_us.insert(l.round_trip_us.end(), r.round_trip_us.begin(), r.round_trip_us.end());
  }
  return l;
}

}  // namespace nadc::cli
