#include "nadc/record/trace.hpp"

#include <cmath>

#include "nadc/base/angle.hpp"

namespace nadc {

std::array<double, kTraceColumns.size()> traceValues(const TraceRow& r) {
  return {static_cast<double>(r.k),
          r.t,
          r.x,
          r.y,
          r.phi,
          r.nu_r,
          r.nu_l,
          r.tau_r,
          r.tau_l,
          r.x_r,
          r.y_r,
          r.phi_r,
          r.err_norm,
          r.innov_r,
          r.innov_l,
          r.nis,
          r.p_diag_mean,
          r.p_trace,
          r.g1,
          r.g2,
          r.nu_c_r,
          r.nu_c_l,
          r.tau_cmd_r,
          r.tau_cmd_l,
          r.v,
          r.omega,
          r.v_r,
          r.omega_r};
}

double poseErrorNorm(double x_r, double y_r, double phi_r, double x, double y, double phi) {
  const double dx = x_r - x, dy = y_r - y, dphi = wrapAngle(phi_r - phi);
  return std::sqrt(dx * dx + dy * dy + dphi * dphi);
}

}  // namespace nadc
