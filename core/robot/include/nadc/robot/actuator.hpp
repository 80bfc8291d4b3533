#pragma once
// The wheel actuators' saturation, shared by the plant and the control laws (32)/(34).
#include "nadc/base/types.hpp"

namespace nadc {

/// Each wheel torque clipped to ±limit (actuator saturation). Non-finite torques give 0.
Vec2 saturateTorque(const Vec2& tau_Nm, double limit_Nm);

}  // namespace nadc
