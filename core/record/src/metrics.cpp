#include "nadc/record/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace nadc {
namespace {

ErrorWindow window(std::string name, double t0, double t1, bool inclusive) {
  ErrorWindow w;
  w.name = std::move(name);
  w.t_begin_s = t0;
  w.t_end_s = t1;
  w.end_inclusive = inclusive;
  return w;
}

bool inWindow(const ErrorWindow& w, double t) {
  // Sample times are k·T; 1e-9 absorbs their rounding at the window edges.
  return t >= w.t_begin_s - 1e-9 &&
         (w.end_inclusive ? t <= w.t_end_s + 1e-9 : t < w.t_end_s - 1e-9);
}

}  // namespace

RunMetrics computeMetrics(const std::vector<TraceRow>& trace, double duration_s) {
  RunMetrics m;
  const std::string end = [&] {
    std::string s = std::to_string(duration_s);
    s.erase(s.find_last_not_of('0') + 1);
    if (!s.empty() && s.back() == '.') s.pop_back();
    return s;
  }();
  m.windows = {window("[0,10)", 0, 10, false), window("[5,10)", 5, 10, false),
               window("[10,40)", 10, 40, false), window("[40," + end + "]", 40, duration_s, true)};
  std::vector<double> sum2(m.windows.size(), 0.0);
  double innov_sum = 0, nis_sum = 0, innov_after2 = 0;
  long innov_n = 0, innov_after_n = 0, saturated = 0;
  for (const TraceRow& r : trace) {
    for (std::size_t i = 0; i < m.windows.size(); ++i) {
      ErrorWindow& w = m.windows[i];
      if (!inWindow(w, r.t)) continue;
      sum2[i] += r.err_norm * r.err_norm;
      w.max_m = std::max(w.max_m, r.err_norm);
      ++w.samples;
    }
    if (std::abs(std::abs(r.tau_cmd_r) - std::abs(r.tau_r)) > 0 ||
        std::abs(std::abs(r.tau_cmd_l) - std::abs(r.tau_l)) > 0)
      ++saturated;
    if (r.k >= 1) {
      const double n = std::hypot(r.innov_r, r.innov_l);
      innov_sum += n;
      nis_sum += r.nis;
      m.innovation_norm_max_Nm = std::max(m.innovation_norm_max_Nm, n);
      ++innov_n;
      if (r.t >= 40.0 - 1e-9) {
        innov_after2 += n * n;
        ++innov_after_n;
      }
    }
  }
  for (std::size_t i = 0; i < m.windows.size(); ++i)
    if (m.windows[i].samples > 0) m.windows[i].rms_m = std::sqrt(sum2[i] / m.windows[i].samples);
  m.samples = static_cast<long>(trace.size());
  if (innov_n > 0) {
    m.innovation_norm_mean_Nm = innov_sum / innov_n;
    m.nis_mean = nis_sum / innov_n;
  }
  if (innov_after_n > 0)
    m.innovation_norm_rms_after_fault_Nm = std::sqrt(innov_after2 / innov_after_n);
  if (trace.size() > 1) m.p_diag_mean_first = trace[1].p_diag_mean;
  if (!trace.empty()) m.p_diag_mean_last = trace.back().p_diag_mean;
  if (!trace.empty()) m.saturation_fraction = static_cast<double>(saturated) / trace.size();
  return m;
}

}  // namespace nadc
