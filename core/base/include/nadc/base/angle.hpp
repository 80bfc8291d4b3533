#pragma once
#include <cmath>
#include <numbers>

namespace nadc {

/// Wraps an angle to (−π, π] (used for e3 in (29) and for the angle error in metrics).
inline double wrapAngle(double angle_rad) {
  double wrapped = std::remainder(angle_rad, 2.0 * std::numbers::pi);  // in [−π, π]
  if (wrapped <= -std::numbers::pi) wrapped += 2.0 * std::numbers::pi;
  return wrapped;
}

}  // namespace nadc
