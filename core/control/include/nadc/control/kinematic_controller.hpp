#pragma once
// Kanayama et al. (1990) kinematic tracking controller, discrete form (29)–(31).
#include "nadc/base/types.hpp"
#include "nadc/reference/reference_point.hpp"

namespace nadc {

/// Scenario keys controller.k1_per_s, k2_per_m2, k3_per_m (defaults in
/// core/scenario/src/scenario_keys.cpp: paperScenario().kinematic).
struct KinematicGains {
  double k1_per_s{};   ///< [1/s]
  double k2_per_m2{};  ///< [1/m²]
  double k3_per_m{};   ///< [1/m]
};

/// e = Rot(φ)ᵀ (p_r − p) with e3 wrapped to (−π, π]  (29).
Vec3 trackingError(const Pose& reference, const Pose& pose);

/// ν^c = [1/r b/r; 1/r −b/r][v_c; ω_c] with v_c, ω_c from (30)  (31) [rad/s].
Vec2 kinematicCommand(const KinematicGains& gains, double r_m, double b_m,
                      const ReferencePoint& reference, const Pose& pose);

}  // namespace nadc
