#include "nadc/robot/actuator.hpp"

#include <algorithm>
#include <cmath>

namespace nadc {

Vec2 saturateTorque(const Vec2& tau_Nm, double limit_Nm) {
  Vec2 out;
  for (int i = 0; i < 2; ++i)
    out(i) = std::isfinite(tau_Nm(i)) ? std::clamp(tau_Nm(i), -limit_Nm, limit_Nm) : 0.0;
  return out;
}

}  // namespace nadc
