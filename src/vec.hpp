// Small fixed-size linear algebra types shared by the whole core (Eigen value types).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace granwave {

using Vec3 = Eigen::Vector3d;  // a 3-vector in SI units of its field
using Mat3 = Eigen::Matrix3d;  // a 3x3 tensor
using IVec3 = Eigen::Vector3i; // an integer lattice shift (periodic image)
// A contact's image shift as stored (6 bytes): a neighbour search reaches a few images, and
// ±32767 would need a cell 16,000 times narrower than a sphere (contacts.hpp narrows, checked).
using ImageShift = Eigen::Matrix<std::int16_t, 3, 1>;

inline Mat3 outer(const Vec3& a, const Vec3& b) {
  return a * b.transpose();
}

// Row r of A·(b0, b1, b2) as a_r0 b0 + (a_r1 b1 + a_r2 b2), in every build: Eigen's own order
// where it does not vectorise. Its vectorised product takes fused multiply-adds where the
// instruction set has them, so a native and a generic build rounded a product with a
// non-diagonal matrix differently; and written on plain doubles, the loops around it vectorise.
inline double row_times(const Mat3& a, int r, double b0, double b1, double b2) {
  return a(r, 0) * b0 + (a(r, 1) * b1 + a(r, 2) * b2);
}

// A·b with row_times' order.
inline Vec3 times(const Mat3& a, const Vec3& b) {
  return {row_times(a, 0, b.x(), b.y(), b.z()), row_times(a, 1, b.x(), b.y(), b.z()),
          row_times(a, 2, b.x(), b.y(), b.z())};
}

// A·B with row_times' order, column by column.
inline Mat3 matrix_times(const Mat3& a, const Mat3& b) {
  Mat3 product;
  for (int c = 0; c < 3; ++c)
    product.col(c) = times(a, Vec3(b.col(c)));
  return product;
}

// An array of 3-vectors stored as three component arrays, so that a loop over the entries
// loads and stores whole SIMD vectors of one component. Entries are read by value (a const
// Vec3, so that assigning to one does not compile) and written with set().
class Vec3Array {
public:
  std::vector<double> x, y, z;

  std::size_t size() const { return x.size(); }
  bool empty() const { return x.empty(); }
  const Vec3 operator[](std::size_t k) const { return {x[k], y[k], z[k]}; }
  void set(std::size_t k, const Vec3& v) {
    x[k] = v.x();
    y[k] = v.y();
    z[k] = v.z();
  }
  void push_back(const Vec3& v) {
    x.push_back(v.x());
    y.push_back(v.y());
    z.push_back(v.z());
  }
  void resize(std::size_t n) {
    x.resize(n, 0.0);
    y.resize(n, 0.0);
    z.resize(n, 0.0);
  }
  void assign(const std::vector<Vec3>& values) {
    resize(values.size());
    for (std::size_t k = 0; k < values.size(); ++k)
      set(k, values[k]);
  }
  bool operator==(const Vec3Array&) const = default; // exact, component by component
  std::vector<Vec3> to_vectors() const {
    std::vector<Vec3> values(size());
    for (std::size_t k = 0; k < size(); ++k)
      values[k] = (*this)[k];
    return values;
  }
};

} // namespace granwave
