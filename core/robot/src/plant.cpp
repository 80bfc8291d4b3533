#include "nadc/robot/plant.hpp"

#include <algorithm>
#include <cmath>

namespace nadc {

PlantState plantDerivative(const RobotParams& p, const RobotDynamics& dyn, const PlantState& s,
                           const Vec2& tau_Nm) {
  const Vec2 nu = s.tail<2>();
  const double v = p.r_m * (nu(0) + nu(1)) / 2.0;  // (4)
  double sin_phi = 0, cos_phi = 0;
  ::sincos(s(2), &sin_phi, &cos_phi);  // one call for both (glibc; same values as sin, cos)
  PlantState ds;
  ds(0) = v * cos_phi;
  ds(1) = v * sin_phi;
  ds(2) = dyn.omega_per_nu * (nu(0) - nu(1));
  ds(3) = nu(0);
  ds(4) = nu(1);
  // (6): ν̇ = M̄⁻¹ (τ − V̄ ν − F̄).
  ds.tail<2>() = dyn.mass_inverse * (tau_Nm - dyn.nonInertialTorque(nu, s(2)));
  return ds;
}

PlantState rk4Step(const RobotParams& p, const RobotDynamics& dyn, const PlantState& s,
                   const Vec2& tau_Nm, double h_s) {
  const PlantState k1 = plantDerivative(p, dyn, s, tau_Nm);
  const PlantState k2 = plantDerivative(p, dyn, s + 0.5 * h_s * k1, tau_Nm);
  const PlantState k3 = plantDerivative(p, dyn, s + 0.5 * h_s * k2, tau_Nm);
  const PlantState k4 = plantDerivative(p, dyn, s + h_s * k3, tau_Nm);
  return s + (h_s / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

PlantState integrateInterval(const RobotParams& p, const RobotDynamics& dyn, const PlantState& s,
                             const Vec2& tau_Nm, double T_s, double substep_s) {
  // Equal substeps so that the interval ends exactly at T (1e-9 absorbs T/h rounding).
  const int n = std::max(1, static_cast<int>(std::ceil(T_s / substep_s - 1e-9)));
  const double h = T_s / n;
  PlantState x = s;
  for (int i = 0; i < n; ++i) x = rk4Step(p, dyn, x, tau_Nm, h);
  return x;
}

}  // namespace nadc
