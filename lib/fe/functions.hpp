// Callables for data and exact solutions. x is a physical point (z = 0 in 2D); gradients and vector
// values have 3 components of which the first mesh.dim are used.
#pragma once

#include <Eigen/Core>
#include <functional>

namespace fracfsi {

using ScalarFunction = std::function<double(const Eigen::Vector3d& x)>;
using VectorFunction = std::function<Eigen::Vector3d(const Eigen::Vector3d& x)>;
using GradientFunction = std::function<Eigen::Vector3d(const Eigen::Vector3d& x)>;
// Gradient of a vector field: (i, k) = d u_i / d x_k.
using TensorFunction = std::function<Eigen::Matrix3d(const Eigen::Vector3d& x)>;

}  // namespace fracfsi
