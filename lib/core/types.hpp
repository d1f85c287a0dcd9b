#pragma once
// Fixed-size Eigen types for the planar problem.

#include <Eigen/Core>

namespace tsp {

template <typename T>
using Vec2T = Eigen::Matrix<T, 2, 1>;
template <typename T>
using Mat2T = Eigen::Matrix<T, 2, 2>;
using Vec2 = Vec2T<double>;
using Mat2 = Mat2T<double>;

}  // namespace tsp
