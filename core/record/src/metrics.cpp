#include "nadc/record/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "nadc/base/format_number.hpp"

namespace nadc {
namespace {

// Sample times are k·T; this absorbs their rounding at the window edges [s].
constexpr double kEdge_s = 1e-9;

ErrorWindow window(WindowRole role, double t0, double t1, double duration_s) {
  ErrorWindow w;
  w.role = role;
  w.t_begin_s = t0;
  w.t_end_s = std::min(t1, duration_s);
  w.end_inclusive = t1 >= duration_s - kEdge_s;  // the last window includes t = end
  // Appended, not "[" + string: GCC 12's false -Wrestrict on that (GCC bug 105329).
  w.name.assign(1, '[').append(formatNumber(w.t_begin_s)).append(1, ',');
  w.name.append(formatNumber(w.t_end_s)).append(1, w.end_inclusive ? ']' : ')');
  return w;
}

bool inWindow(const ErrorWindow& w, double t) {
  return t >= w.t_begin_s - kEdge_s &&
         (w.end_inclusive ? t <= w.t_end_s + kEdge_s : t < w.t_end_s - kEdge_s);
}

}  // namespace

const char* windowRoleLabel(WindowRole role) {
  switch (role) {
    case WindowRole::kBefore:
      return "before the disturbance";
    case WindowRole::kAfter:
      return "just after the disturbance";
    case WindowRole::kSettled:
      return "after the recovery time";
    case WindowRole::kUndisturbed:
      return "no disturbance";
    case WindowRole::kWhole:
      return "whole run";
  }
  return "?";
}

std::optional<double> firstDisturbanceS(const DisturbanceSchedule& schedule, double duration_s) {
  std::optional<double> first;
  const auto consider = [&](bool enabled, double t_s) {
    // A disturbance at or after the end never acts within the run.
    if (!enabled || !(t_s >= 0) || t_s >= duration_s) return;
    if (!first || t_s < *first) first = t_s;
  };
  consider(schedule.payload_enabled, schedule.payload_time_s);
  consider(schedule.fault_enabled, schedule.fault_time_s);
  return first;
}

std::vector<ErrorWindow> errorWindows(double duration_s, std::optional<double> disturbance_s) {
  std::vector<ErrorWindow> windows;
  const auto add = [&](WindowRole role, double t0, double t1) {
    if (std::min(t1, duration_s) > t0 + kEdge_s)
      windows.push_back(window(role, t0, t1, duration_s));
  };
  const double inf = std::numeric_limits<double>::infinity();
  if (disturbance_s) {
    const double t_d = *disturbance_s;
    add(WindowRole::kBefore, kConvergedAfter_s, t_d);
    add(WindowRole::kAfter, t_d, t_d + kRecoveryAfter_s);
    add(WindowRole::kSettled, t_d + kRecoveryAfter_s, inf);
  } else {
    add(WindowRole::kUndisturbed, kConvergedAfter_s, inf);
  }
  if (windows.empty()) windows.push_back(window(WindowRole::kWhole, 0, inf, duration_s));
  return windows;
}

RunMetrics computeMetrics(const std::vector<TraceRow>& trace, double duration_s,
                          std::optional<double> disturbance_s) {
  RunMetrics m;
  m.disturbance_s = disturbance_s;
  std::vector<ErrorWindow> windows = errorWindows(duration_s, disturbance_s);
  std::vector<double> sum2(windows.size(), 0.0);
  double innov_sum = 0, nis_sum = 0, innov_settled2 = 0;
  long innov_n = 0, innov_settled_n = 0, saturated = 0, commanded = 0;
  const ErrorWindow& last = windows.back();
  for (const TraceRow& r : trace) {
    for (std::size_t i = 0; i < windows.size(); ++i) {
      ErrorWindow& w = windows[i];
      if (!inWindow(w, r.t)) continue;
      sum2[i] += r.err_norm * r.err_norm;
      w.max_m = std::max(w.max_m, r.err_norm);
      ++w.samples;
    }
    if (std::isfinite(r.tau_cmd_r)) {  // NaN: a row without its diagnostics
      ++commanded;
      if (std::abs(std::abs(r.tau_cmd_r) - std::abs(r.tau_r)) > 0 ||
          std::abs(std::abs(r.tau_cmd_l) - std::abs(r.tau_l)) > 0)
        ++saturated;
    }
    if (r.k >= 1 && std::isfinite(r.nis)) {  // NaN: a row without its diagnostics
      const double n = std::hypot(r.innov_r, r.innov_l);
      innov_sum += n;
      nis_sum += r.nis;
      m.innovation_norm_max_Nm = std::max(m.innovation_norm_max_Nm, n);
      ++innov_n;
      if (inWindow(last, r.t)) {
        innov_settled2 += n * n;
        ++innov_settled_n;
      }
    }
  }
  for (std::size_t i = 0; i < windows.size(); ++i) {
    if (windows[i].samples == 0) continue;  // e.g. a trace cut short: nothing to report
    windows[i].rms_m = std::sqrt(sum2[i] / static_cast<double>(windows[i].samples));
    m.windows.push_back(windows[i]);
  }
  m.samples = static_cast<long>(trace.size());
  if (innov_n > 0) {
    m.innovation_norm_mean_Nm = innov_sum / static_cast<double>(innov_n);
    m.nis_mean = nis_sum / static_cast<double>(innov_n);
  }
  if (innov_settled_n > 0)
    m.innovation_norm_rms_settled_Nm =
        std::sqrt(innov_settled2 / static_cast<double>(innov_settled_n));
  // The first after k = 0 and the last of the rows with diagnostics.
  const auto has_p = [](const TraceRow& r) { return std::isfinite(r.p_diag_mean); };
  if (const auto first = std::find_if(trace.begin() + (trace.empty() ? 0 : 1), trace.end(), has_p);
      first != trace.end())
    m.p_diag_mean_first = first->p_diag_mean;
  if (const auto newest = std::find_if(trace.rbegin(), trace.rend(), has_p); newest != trace.rend())
    m.p_diag_mean_last = newest->p_diag_mean;
  if (commanded > 0)
    m.saturation_fraction = static_cast<double>(saturated) / static_cast<double>(commanded);
  return m;
}

RunMetrics computeMetrics(const std::vector<TraceRow>& trace, double duration_s,
                          const DisturbanceSchedule& schedule) {
  return computeMetrics(trace, duration_s, firstDisturbanceS(schedule, duration_s));
}

}  // namespace nadc
