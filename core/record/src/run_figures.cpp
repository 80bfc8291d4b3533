#include "nadc/record/run_figures.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "nadc/record/metrics.hpp"

namespace nadc {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Sample times are k·T; this absorbs their rounding at the window edges [s].
constexpr double kEdge_s = 1e-9;

/// RMS of err_norm over the rows with t in [t0, t1] (or [t0, t1) when !end_inclusive).
double windowRms(const std::vector<TraceRow>& trace, double t0, double t1, bool end_inclusive) {
  double sum2 = 0;
  long n = 0;
  for (const TraceRow& r : trace) {
    if (r.t < t0 - kEdge_s || (end_inclusive ? r.t > t1 + kEdge_s : r.t >= t1 - kEdge_s)) continue;
    sum2 += r.err_norm * r.err_norm;
    ++n;
  }
  return n > 0 ? std::sqrt(sum2 / static_cast<double>(n)) : kNaN;
}

}  // namespace

RunFigures computeRunFigures(const std::vector<TraceRow>& trace, std::optional<double> change_s,
                             const RunFiguresConfig& c) {
  RunFigures f;
  const double inf = std::numeric_limits<double>::infinity();
  f.rms_settled_m = windowRms(trace, c.settled_from_s, inf, true);
  const double end_s = trace.empty() ? 0 : trace.back().t;
  f.saturation_fraction = computeMetrics(trace, end_s, change_s).saturation_fraction;
  double nis_sum = 0;
  long nis_n = 0;
  for (const TraceRow& r : trace)
    if (r.t >= c.nis_from_s - kEdge_s) {
      nis_sum += r.nis;
      ++nis_n;
    }
  f.nis_mean = nis_n > 0 ? nis_sum / static_cast<double>(nis_n) : kNaN;
  if (!change_s || trace.size() < 2) {
    f.peak_after_m = f.rms_after_m = f.recovery_time_s = f.recovered = kNaN;
    return f;
  }
  const double t_d = *change_s;
  f.peak_after_m = kNaN;
  for (const TraceRow& r : trace)
    if (r.t >= t_d - kEdge_s && r.t <= t_d + c.peak_window_s + kEdge_s)
      f.peak_after_m =
          std::isnan(f.peak_after_m) ? r.err_norm : std::max(f.peak_after_m, r.err_norm);
  f.rms_after_m = windowRms(trace, t_d, t_d + c.after_window_s, false);

  // Recovery: scan the moving RMS from the end back to the last window above the threshold.
  const double threshold = c.recovery_ratio * windowRms(trace, c.baseline_from_s, t_d, false);
  const double T_s = trace[1].t - trace[0].t;
  const auto window_n =
      static_cast<std::size_t>(std::max(1.0, std::round(c.recovery_window_s / T_s)));
  std::vector<double> prefix2(trace.size() + 1, 0.0);  // Σ err² of rows [0, i)
  for (std::size_t i = 0; i < trace.size(); ++i)
    prefix2[i + 1] = prefix2[i] + trace[i].err_norm * trace[i].err_norm;
  std::optional<double> settled_at_s;  // the end of the first window of the good run to the end
  for (std::size_t k = trace.size(); k-- > window_n - 1;) {
    if (trace[k].t < t_d + c.recovery_window_s - kEdge_s) break;  // window reaches before t_d
    const double rms =
        std::sqrt((prefix2[k + 1] - prefix2[k + 1 - window_n]) / static_cast<double>(window_n));
    if (!(rms <= threshold)) break;  // NaN threshold (no pre-change samples): never recovered
    settled_at_s = trace[k].t;
  }
  f.recovered = settled_at_s ? 1.0 : 0.0;
  f.recovery_time_s = (settled_at_s ? *settled_at_s : end_s) - t_d;
  return f;
}

}  // namespace nadc
