// Halton low-discrepancy points in the unit cube (radical inverse in the first prime bases
// 2, 3, 5, 7, ...): the iteration-0 ensemble of the iterated SIS filter (SCIENCE §8).
// Unscrambled and deterministic. Index 0 is the origin (a corner of the box), so points start at
// index `skip` (default 1); scrambling is not used because for the ≤ 8 dimensions of a
// calibration the correlation between neighbouring prime bases stays small at N ≈ 100.
#pragma once

#include <Eigen/Dense>
#include <cstddef>
#include <cstdint>

namespace granwave::calibration {

// φ_b(i): the digits of i in base b mirrored about the radix point, in [0, 1).
double radical_inverse(std::uint64_t index, unsigned base);

// The first prime numbers, `count` of them (throws std::invalid_argument for count > 64).
Eigen::VectorXi first_primes(std::size_t count);

// n × dim matrix; row r is the Halton point of index skip + r.
Eigen::MatrixXd halton_points(std::size_t n, std::size_t dim, std::uint64_t skip = 1);

} // namespace granwave::calibration
