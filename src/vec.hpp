// Small fixed-size linear algebra types shared by the whole core (Eigen value types).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace granwave {

using Vec3 = Eigen::Vector3d;   // a 3-vector in SI units of its field
using Mat3 = Eigen::Matrix3d;   // a 3x3 tensor
using IVec3 = Eigen::Vector3i;  // an integer lattice shift (periodic image)

inline Mat3 outer(const Vec3& a, const Vec3& b) { return a * b.transpose(); }

}  // namespace granwave
