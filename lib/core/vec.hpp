#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace dembreak {
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
/// N×3 row-major array of vectors, as stored in HDF5 (/particles/position etc.).
using Vec3Array = std::vector<Vec3>;
}  // namespace dembreak
