#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace dembreak {
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
/// N×3 row-major array of vectors, as stored in HDF5 (/particles/position etc.).
using Vec3Array = std::vector<Vec3>;

/// The 3n doubles of a Vec3Array (x0 y0 z0 x1 …), for the SIMD loops; nullptr when it is empty
/// (a.data()->data() would dereference a null pointer then).
inline double* components(Vec3Array& a) { return a.empty() ? nullptr : a.data()->data(); }
inline const double* components(const Vec3Array& a) { return a.empty() ? nullptr : a.data()->data(); }
}  // namespace dembreak
