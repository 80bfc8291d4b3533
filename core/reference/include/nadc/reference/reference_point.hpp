#pragma once
// One sample of a reference trajectory: what the planner publishes and (29)–(31) track.
#include "nadc/base/types.hpp"

namespace nadc {

/// One sample of a reference trajectory.
struct ReferencePoint {
  Pose pose{0, 0, 0};     ///< p_r = [x_r m, y_r m, φ_r rad] (φ_r unwrapped)
  double v_mps{0};        ///< v_r [m/s]
  double omega_radps{0};  ///< ω_r [rad/s]
};

}  // namespace nadc
