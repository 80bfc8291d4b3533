#pragma once
// Finiteness checks that raise no floating-point exception. Eigen's allFinite() computes
// x − x, which is an invalid operation for x = ±Inf (FE_INVALID, a SIGFPE under traps);
// std::isfinite only classifies.
#include <Eigen/Core>
#include <cmath>

namespace nadc {

template <typename Derived>
bool isFinite(const Eigen::DenseBase<Derived>& m) {
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i)
      if (!std::isfinite(m(i, j))) return false;
  return true;
}

}  // namespace nadc
