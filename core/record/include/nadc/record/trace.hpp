#pragma once
// One row of a run's trace (docs/MODEL.md "trace format"), and the closed-loop simulation.
#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

namespace nadc {

struct TraceRow {
  long k{0};
  double t{0};
  double x{0}, y{0}, phi{0}, nu_r{0}, nu_l{0};  ///< TRUE state at t_k
  double tau_r{0}, tau_l{0};                    ///< saturated torque applied on [t_k, t_{k+1})
  double x_r{0}, y_r{0}, phi_r{0};              ///< reference at t_k
  double err_norm{0};                           ///< ‖p_r − p‖, angle error wrapped
  double innov_r{0}, innov_l{0}, nis{0}, p_diag_mean{0}, p_trace{0}, g1{0}, g2{0};
  double nu_c_r{0}, nu_c_l{0}, tau_cmd_r{0}, tau_cmd_l{0}, v{0}, omega{0};
  double v_r{0}, omega_r{0};
};

/// Column names in file order (the first 12 are docs/MODEL.md's required ones).
inline constexpr std::array<std::string_view, 28> kTraceColumns{
    "k",       "t",         "x",           "y",       "phi",   "nu_r",     "nu_l",
    "tau_r",   "tau_l",     "x_r",         "y_r",     "phi_r", "err_norm", "innov_r",
    "innov_l", "nis",       "p_diag_mean", "p_trace", "g1",    "g2",       "nu_c_r",
    "nu_c_l",  "tau_cmd_r", "tau_cmd_l",   "v",       "omega", "v_r",      "omega_r"};

/// The row's values in kTraceColumns order.
std::array<double, kTraceColumns.size()> traceValues(const TraceRow& row);

/// ‖p_r − p‖ with the angle difference wrapped to (−π, π].
double poseErrorNorm(double x_r, double y_r, double phi_r, double x, double y, double phi);

}  // namespace nadc
