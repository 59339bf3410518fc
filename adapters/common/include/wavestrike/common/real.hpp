#pragma once
#include <Eigen/Core>

namespace wavestrike {
/// Floating-point type of all physics (CONVENTIONS.md): double by default.
using Real = double;
template <int D>
using Vec = Eigen::Matrix<Real, D, 1>;
}  // namespace wavestrike
