#include "nadc/robot/robot_model.hpp"

#include <cmath>

namespace nadc {

ConstraintMatrix constraintMatrix(const RobotParams& p, double phi_rad) {
  const double c = std::cos(phi_rad), s = std::sin(phi_rad);
  ConstraintMatrix A;
  A << -s, c, 0.0, 0.0, 0.0,     //
      c, s, p.b_m, -p.r_m, 0.0,  //
      c, s, -p.b_m, 0.0, -p.r_m;
  return A;
}

VelocityMap velocityMap(const RobotParams& p, double phi_rad) {
  const double c = std::cos(phi_rad), s = std::sin(phi_rad);
  const double half_r = p.r_m / 2.0, turn = p.r_m / (2.0 * p.b_m);
  VelocityMap S;
  S << half_r * c, half_r * c,  //
      half_r * s, half_r * s,   //
      turn, -turn,              //
      1.0, 0.0,                 //
      0.0, 1.0;
  return S;
}

RobotDynamics RobotDynamics::from(const RobotParams& p) {
  RobotDynamics dyn;
  // (7): M̄ = [k(mb² + I) + I_w, k(mb² − I); k(mb² − I), k(mb² + I) + I_w], k = r²/(4b²).
  const double k = p.r_m * p.r_m / (4.0 * p.b_m * p.b_m);
  const double mb2 = p.totalMass() * p.b_m * p.b_m, inertia = p.totalInertia();
  dyn.mass << k * (mb2 + inertia) + p.I_w_kgm2, k * (mb2 - inertia),  //
      k * (mb2 - inertia), k * (mb2 + inertia) + p.I_w_kgm2;
  // Solved once per parameter set (M̄ is SPD), so each plant derivative is a 2×2 product
  // instead of two triangular solves with divisions.
  dyn.mass_inverse = dyn.mass.llt().solve(Mat2::Identity());
  dyn.coriolis_coeff = p.r_m * p.r_m * p.m_c_kg * p.d_m / (2.0 * p.b_m);
  // F̄ = Sᵀ F_c S ν: (r/2)² (F_x cos²φ + F_y sin²φ) in every entry, plus the spin and wheel
  // terms. With F_x = F_y (the paper's robot) the φ-dependence cancels.
  const double half_r = p.r_m / 2.0, turn = p.r_m / (2.0 * p.b_m);
  const double common = half_r * half_r * p.friction[0], spin = turn * turn * p.friction[2];
  dyn.friction_xy_anisotropy = half_r * half_r * (p.friction[1] - p.friction[0]);
  dyn.friction << common + spin + p.friction[3], common - spin,  //
      common - spin, common + spin + p.friction[4];
  dyn.omega_per_nu = turn;
  return dyn;
}

Vec2 RobotDynamics::nonInertialTorque(const Vec2& nu, double phi_rad) const {
  const double phidot = omega_per_nu * (nu(0) - nu(1));
  Vec2 torque =
      Vec2{coriolis_coeff * phidot * nu(1), -coriolis_coeff * phidot * nu(0)} + friction * nu;
  if (friction_xy_anisotropy != 0.0) {
    const double s = std::sin(phi_rad);
    torque.array() += friction_xy_anisotropy * s * s * (nu(0) + nu(1));
  }
  return torque;
}

}  // namespace nadc
