// Vector types used throughout sph_ale. 2D runs use the same 3-component vectors with
// z = 0, so one code path serves both dimensions.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/Cholesky>
#include <Eigen/SVD>

namespace sph_ale {
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
}  // namespace sph_ale
