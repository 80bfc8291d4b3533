#include "nadc/control/kinematic_controller.hpp"

#include <cmath>

#include "nadc/base/angle.hpp"

namespace nadc {

Vec3 trackingError(const Pose& reference, const Pose& pose) {
  const double c = std::cos(pose(2)), s = std::sin(pose(2));
  const double dx = reference(0) - pose(0), dy = reference(1) - pose(1);
  return {c * dx + s * dy, -s * dx + c * dy, wrapAngle(reference(2) - pose(2))};  // (29)
}

Vec2 kinematicCommand(const KinematicGains& g, double r_m, double b_m, const ReferencePoint& ref,
                      const Pose& pose) {
  const Vec3 e = trackingError(ref.pose, pose);
  const double v_c = ref.v_mps * std::cos(e(2)) + g.k1_per_s * e(0);  // (30)
  const double w_c =
      ref.omega_radps + g.k2_per_m2 * ref.v_mps * e(1) + g.k3_per_m * ref.v_mps * std::sin(e(2));
  return {(v_c + b_m * w_c) / r_m, (v_c - b_m * w_c) / r_m};  // (31)
}

}  // namespace nadc
