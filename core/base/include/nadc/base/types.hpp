#pragma once
// Fixed-size Eigen types shared by the whole core. Sizes follow docs/MODEL.md:
// L = 49 RBF centres (7×7 grid), 2L + 2 = 100 network weights.
#include <Eigen/Core>

namespace nadc {

inline constexpr int kGridPerAxis = 7;                           ///< RBF centres per input axis
inline constexpr int kNumCentres = kGridPerAxis * kGridPerAxis;  ///< L
inline constexpr int kNumWeights = 2 * kNumCentres + 2;          ///< [ŵ1; ŵ2; ĝ1; ĝ2]

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat2 = Eigen::Matrix2d;
using Mat3 = Eigen::Matrix3d;
using Pose = Eigen::Vector3d;                                ///< [x m, y m, φ rad]
using RbfVector = Eigen::Matrix<double, kNumCentres, 1>;     ///< φ(x), (12)
using WeightVector = Eigen::Matrix<double, kNumWeights, 1>;  ///< w, (20)
using WeightCovariance = Eigen::Matrix<double, kNumWeights, kNumWeights>;
using WeightGain = Eigen::Matrix<double, kNumWeights, 2>;

}  // namespace nadc
