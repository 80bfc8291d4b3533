#include "nadc/health/health_rules.hpp"

#include <cmath>

namespace nadc {

namespace {

void add(HealthReport& r, const char* code, HealthLevel level, double value, double threshold) {
  r.reasons.push_back(HealthReason{code, level, value, threshold});
  r.level = worse(r.level, level);
}

}  // namespace

const char* healthLevelName(HealthLevel level) {
  switch (level) {
    case HealthLevel::kOk:
      return "OK";
    case HealthLevel::kDegraded:
      return "DEGRADED";
    case HealthLevel::kFault:
      return "FAULT";
  }
  return "?";
}

const char* conditionName(Condition condition) {
  switch (condition) {
    case Condition::kOk:
      return "OK";
    case Condition::kWarn:
      return "WARN";
    case Condition::kError:
      return "ERROR";
    case Condition::kStale:
      return "STALE";
  }
  return "?";
}

Condition condition(HealthLevel level, double since_last_data_s, double stale_after_s) {
  if (!(since_last_data_s < stale_after_s)) return Condition::kStale;  // NaN age: stale too
  switch (level) {
    case HealthLevel::kOk:
      return Condition::kOk;
    case HealthLevel::kDegraded:
      return Condition::kWarn;
    case HealthLevel::kFault:
      return Condition::kError;
  }
  return Condition::kError;
}

double LowPass::update(double x, double t_s) {
  if (!started_) {
    started_ = true;
    last_t_s_ = t_s;
    // The first sample counts as one sampling interval of unknown length: weigh it like a
    // sample 1/20 of the time constant after the start, so a single outlier cannot set y.
    y_ += (1.0 - std::exp(-0.05)) * (x - y_);
    return y_;
  }
  const double dt = t_s - last_t_s_;
  last_t_s_ = t_s;
  if (!(dt > 0)) return y_;  // repeated or out-of-order time: no information about the rate
  y_ += (1.0 - std::exp(-dt / tau_s_)) * (x - y_);
  return y_;
}

bool Hysteresis::update(double value, double t_s) {
  if (!std::isfinite(value)) return active_;  // the caller reports non-finite values itself
  if (value > set_above_) {
    active_ = true;
    below_ = false;
    return active_;
  }
  if (!active_) return false;
  if (value < clear_below_) {
    if (!below_) {
      below_ = true;
      below_since_s_ = t_s;
    }
    if (t_s - below_since_s_ >= hold_s_) {
      active_ = false;
      below_ = false;
    }
  } else {
    below_ = false;  // between the two levels: keep the state, restart the hold
  }
  return active_;
}

bool EventHold::update(std::uint64_t total, double t_s) {
  if (total > total_) {
    // The first observation of a non-zero total is also an increase (from the unseen zero).
    last_increase_s_ = t_s;
    seen_ = true;
  }
  total_ = total;
  return active(t_s);
}

bool OwnerChanges::update(const WriterId& writer) {
  const bool changed = seen_ && writer != owner_;
  if (changed) ++changes_;
  owner_ = writer;
  seen_ = true;
  return changed;
}

RobotHealth::RobotHealth(const HealthConfig& c)
    : config_(c),
      nis_rate_(c.nis_rate_window_s, 0.0),
      innovation_(c.innovation_window_s, 0.0),
      saturation_(c.saturation_window_s, 0.0),
      p_trend_(c.innovation_window_s * 5.0, 0.0),
      nis_high_(c.nis_rate_degraded, c.nis_rate_clear, c.clear_hold_s),
      innovation_high_(c.innovation_degraded_Nm, c.innovation_clear_Nm, c.clear_hold_s),
      tracking_degraded_(c.tracking_error_degraded_m, c.clear_ratio * c.tracking_error_degraded_m,
                         c.clear_hold_s),
      tracking_fault_(c.tracking_error_fault_m, c.clear_ratio * c.tracking_error_fault_m,
                      c.clear_hold_s),
      saturation_high_(c.saturation_degraded, c.clear_ratio * c.saturation_degraded,
                       c.clear_hold_s),
      rejected_(c.event_hold_s),
      missing_reference_(c.event_hold_s),
      resets_(c.event_hold_s),
      stale_(c.event_hold_s) {}

void RobotHealth::addEstimatorSample(const EstimatorSample& s) {
  RobotFigures& f = figures_;
  f.k = s.k;
  f.innovation_norm_Nm = s.innovation_norm_Nm;
  f.nis = s.nis;
  f.p_trace = s.p_trace;
  f.p_diag_mean = s.p_diag_mean;
  f.tracking_error_norm = s.tracking_error_norm;
  ++f.samples;
  // A non-finite figure means the estimator (or the controller's output) is broken: a fault
  // that stays until the monitor restarts, and the filters are not fed with it.
  if (!std::isfinite(s.nis) || !std::isfinite(s.innovation_norm_Nm) || !std::isfinite(s.p_trace) ||
      !std::isfinite(s.tracking_error_norm)) {
    non_finite_ = true;
    return;
  }
  const bool exceeded = s.nis > config_.nis_bound;
  if (exceeded) ++f.nis_exceedances;
  f.nis_sum += s.nis;
  f.nis_mean = f.nis_sum / static_cast<double>(f.samples);
  f.nis_exceedance_rate = nis_rate_.update(exceeded ? 1.0 : 0.0, s.t_s);
  // An innovation the estimator gated is an outlier it refused: the gate counts it, a run of
  // them resets the estimator (estimator_reset) and raises the NIS rate; it does not feed the
  // innovation level, which measures the model the estimator did accept.
  if (s.kalman_result != kKalmanGated)
    f.innovation_norm_filtered_Nm = innovation_.update(s.innovation_norm_Nm, s.t_s);
  if (s.saturated) ++f.saturated_samples;
  f.saturation_ratio = saturation_.update(s.saturated ? 1.0 : 0.0, s.t_s);
  if (f.samples > 1 && s.t_s > last_p_t_s_) {
    f.p_trace_trend_per_s =
        p_trend_.update((s.p_trace - last_p_trace_) / (s.t_s - last_p_t_s_), s.t_s);
  }
  last_p_trace_ = s.p_trace;
  last_p_t_s_ = s.t_s;
  if (s.kalman_result == kKalmanReset) ++f.kalman_resets;

  nis_high_.update(f.nis_exceedance_rate, s.t_s);
  innovation_high_.update(f.innovation_norm_filtered_Nm, s.t_s);
  tracking_degraded_.update(s.tracking_error_norm, s.t_s);
  tracking_fault_.update(s.tracking_error_norm, s.t_s);
  saturation_high_.update(f.saturation_ratio, s.t_s);
  rejected_.update(s.rejected_inputs, s.t_s);
  missing_reference_.update(s.missing_reference, s.t_s);
  resets_.update(f.kalman_resets, s.t_s);
}

void RobotHealth::addPlantSample(const PlantSample& s) { stale_.update(s.stale_intervals, s.t_s); }

HealthReport RobotHealth::report(double t_s) const {
  HealthReport r;
  const RobotFigures& f = figures_;
  if (non_finite_) add(r, "estimator_non_finite", HealthLevel::kFault, f.nis, 0);
  if (tracking_fault_.active()) {
    add(r, "tracking_error_fault", HealthLevel::kFault, f.tracking_error_norm,
        config_.tracking_error_fault_m);
  } else if (tracking_degraded_.active()) {
    add(r, "tracking_error_high", HealthLevel::kDegraded, f.tracking_error_norm,
        config_.tracking_error_degraded_m);
  }
  if (nis_high_.active()) {
    add(r, "nis_rate_high", HealthLevel::kDegraded, f.nis_exceedance_rate,
        config_.nis_rate_degraded);
  }
  if (innovation_high_.active()) {
    add(r, "innovation_high", HealthLevel::kDegraded, f.innovation_norm_filtered_Nm,
        config_.innovation_degraded_Nm);
  }
  if (saturation_high_.active()) {
    add(r, "saturation_high", HealthLevel::kDegraded, f.saturation_ratio,
        config_.saturation_degraded);
  }
  if (rejected_.active(t_s)) {
    add(r, "input_rejected", HealthLevel::kDegraded, static_cast<double>(rejected_.total()), 0);
  }
  if (missing_reference_.active(t_s)) {
    add(r, "reference_missing", HealthLevel::kDegraded,
        static_cast<double>(missing_reference_.total()), 0);
  }
  if (resets_.active(t_s)) {
    add(r, "estimator_reset", HealthLevel::kDegraded, static_cast<double>(resets_.total()), 0);
  }
  if (stale_.active(t_s)) {
    add(r, "stale_commands", HealthLevel::kDegraded, static_cast<double>(stale_.total()), 0);
  }
  return r;
}

ServiceHealth::ServiceHealth(const HealthConfig& c)
    : config_(c), deadline_(c.event_hold_s), liveliness_(c.event_hold_s) {}

void ServiceHealth::update(const ServiceObservation& o, double now_s) {
  last_ = o;
  // Until the loop closes every miss is start-up (a plant repeats its first state until it is
  // answered): misses count from the total seen when the loop is first seen closed.
  if (!closed_ || o.deadline_missed < deadline_at_close_) deadline_at_close_ = o.deadline_missed;
  closed_ = closed_ || o.loop_closed;
  deadline_.update(deadlineMissed(), now_s);
  liveliness_.update(o.liveliness_lost, now_s);
}

HealthReport ServiceHealth::report(double now_s) const {
  HealthReport r;
  const ServiceObservation& o = last_;
  if (o.ever_matched && o.matched_writers == 0) {
    add(r, "service_gone", HealthLevel::kFault, 0, 1);
  } else if (o.ever_matched && o.alive_writers == 0) {
    add(r, "not_alive", HealthLevel::kFault, 0, 1);
  }
  if (o.realtime && o.ever_matched && o.since_last_sample_s > config_.silence_fault_s) {
    add(r, "silent", HealthLevel::kFault, o.since_last_sample_s, config_.silence_fault_s);
  }
  if (deadline_.active(now_s)) {
    add(r, "deadline_missed", HealthLevel::kDegraded, static_cast<double>(deadline_.total()), 0);
  }
  if (liveliness_.active(now_s)) {
    add(r, "liveliness_lost", HealthLevel::kDegraded, static_cast<double>(liveliness_.total()), 0);
  }
  return r;
}

}  // namespace nadc
