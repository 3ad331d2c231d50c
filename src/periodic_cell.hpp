// Periodic cell with a full 3x3 matrix h (columns = cell vectors) and velocity gradient L,
// ḣ = L h (SCIENCE §3). Shear and any affine deformation are allowed.
#pragma once

#include "vec.hpp"

#include <cmath>

namespace granwave {

struct PeriodicCell {
  Mat3 h = Mat3::Identity();             // cell vectors as columns [m]
  Mat3 velocity_gradient = Mat3::Zero(); // L [1/s]; the affine velocity field is L x

  double volume() const { return std::abs(h.determinant()); }
  Vec3 to_fractional(const Vec3& x) const { return h.lu().solve(x); }
  Vec3 to_cartesian(const Vec3& s) const { return times(h, s); }
  // Perpendicular width of the cell along each cell vector: V / |b × c| etc. [m]
  Vec3 perpendicular_widths() const {
    const double v = volume();
    return {v / h.col(1).cross(h.col(2)).norm(), v / h.col(2).cross(h.col(0)).norm(),
            v / h.col(0).cross(h.col(1)).norm()};
  }
  Vec3 image_offset(const IVec3& shift) const { return times(h, shift.cast<double>()); }
  // Advances h over dt with constant L (explicit, as the particle positions). The products in
  // vec.hpp's fixed order, here and above: the same bits in every build.
  void advance(double dt) { h += matrix_times(dt * velocity_gradient, h); }
};

} // namespace granwave
