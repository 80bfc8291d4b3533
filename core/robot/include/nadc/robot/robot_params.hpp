#pragma once
// Physical parameters of the differential-drive robot (paper Fig. 1, Section 5).
#include <array>

namespace nadc {

/// Values: scenario keys robot.* (defaults in core/scenario/src/scenario_keys.cpp, the paper's);
/// a default-constructed RobotParams is all zero, paperScenario().robot is the paper's robot.
struct RobotParams {
  double b_m{};       ///< [m] half of the wheel track (P_o to each wheel)
  double r_m{};       ///< [m] wheel radius
  double d_m{};       ///< [m] P_o to the centre of mass P_c, along the heading
  double m_c_kg{};    ///< [kg] platform mass without wheels and motors
  double m_w_kg{};    ///< [kg] mass of one wheel with its motor
  double I_c_kgm2{};  ///< [kg·m²] platform inertia about the vertical axis through P_c
  double I_w_kgm2{};  ///< [kg·m²] wheel+motor inertia about the wheel axis
  double I_m_kgm2{};  ///< [kg·m²] wheel+motor inertia about a wheel diameter
  /// Viscous friction F_c = diag[x, y, φ, θr, θl] in N·s/m, N·s/m, N·m·s, N·m·s, N·m·s.
  std::array<double, 5> friction{};

  /// m = m_c + 2 m_w [kg]
  double totalMass() const { return m_c_kg + 2.0 * m_w_kg; }
  /// I = I_c + m_c d² + 2 (I_m + m_w b²) [kg·m²]
  double totalInertia() const {
    return I_c_kgm2 + m_c_kg * d_m * d_m + 2.0 * (I_m_kgm2 + m_w_kg * b_m * b_m);
  }
};

}  // namespace nadc
