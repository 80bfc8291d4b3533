#pragma once
// Kinematics (1)–(4) and reduced dynamics (5)–(7) of the robot.
#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "nadc/base/types.hpp"
#include "nadc/robot/robot_params.hpp"

namespace nadc {

using ConfigVector = Eigen::Matrix<double, 5, 1>;  ///< q = [x, y, φ, θr, θl]
using ConstraintMatrix = Eigen::Matrix<double, 3, 5>;
using VelocityMap = Eigen::Matrix<double, 5, 2>;

/// A(q) of the constraint A(q) q̇ = 0, (1)–(3).
ConstraintMatrix constraintMatrix(const RobotParams& params, double phi_rad);
/// S(q) of q̇ = S(q) ν, (4).
VelocityMap velocityMap(const RobotParams& params, double phi_rad);

/// Linear and angular body velocity from wheel velocities: v = r(νr+νl)/2, ω = r(νr−νl)/(2b).
inline Vec2 bodyVelocity(const RobotParams& params, const Vec2& nu_radps) {
  return {params.r_m * (nu_radps(0) + nu_radps(1)) / 2.0,
          params.r_m * (nu_radps(0) - nu_radps(1)) / (2.0 * params.b_m)};
}

/// The terms of M̄ ν̇ + V̄(φ̇) ν + F̄ = τ (7) for one parameter set, precomputed once per set.
struct RobotDynamics {
  Mat2 mass;                         ///< M̄ [kg·m²]
  Mat2 mass_inverse;                 ///< M̄⁻¹, from the Cholesky factor once per parameter set
  double coriolis_coeff{0};          ///< r² m_c d /(2b): V̄ = [0, c φ̇; −c φ̇, 0]
  Mat2 friction;                     ///< Sᵀ F_c S at φ = 0 [N·m·s]
  double friction_xy_anisotropy{0};  ///< (r/2)² (F_y − F_x): Sᵀ F_c S gains this · sin²φ · 1 1ᵀ
  double omega_per_nu{0};            ///< r/(2b): φ̇ = (r/(2b)) (νr − νl)

  static RobotDynamics from(const RobotParams& params);

  /// V̄(φ̇) ν + F̄: all of (7) except the inertial term [N·m].
  Vec2 nonInertialTorque(const Vec2& nu_radps, double phi_rad) const;
};

}  // namespace nadc
