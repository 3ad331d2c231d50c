// Halton sequence by radical inverse (Halton 1960).
#include "calibration/halton.hpp"

#include <stdexcept>

namespace granwave::calibration {

double radical_inverse(std::uint64_t index, unsigned base) {
  double result = 0.0;
  double scale = 1.0 / base;
  while (index > 0) {
    result += static_cast<double>(index % base) * scale;
    index /= base;
    scale /= base;
  }
  return result;
}

Eigen::VectorXi first_primes(std::size_t count) {
  if (count > 64) throw std::invalid_argument("first_primes: at most 64 bases");
  Eigen::VectorXi primes(static_cast<Eigen::Index>(count));
  std::size_t found = 0;
  for (int candidate = 2; found < count; ++candidate) {
    bool prime = true;
    for (int d = 2; d * d <= candidate; ++d)
      if (candidate % d == 0) prime = false;
    if (prime) primes(static_cast<Eigen::Index>(found++)) = candidate;
  }
  return primes;
}

Eigen::MatrixXd halton_points(std::size_t n, std::size_t dim, std::uint64_t skip) {
  const Eigen::VectorXi bases = first_primes(dim);
  Eigen::MatrixXd points(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(dim));
  for (std::size_t r = 0; r < n; ++r)
    for (std::size_t d = 0; d < dim; ++d)
      points(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(d)) =
          radical_inverse(skip + r, static_cast<unsigned>(bases(static_cast<Eigen::Index>(d))));
  return points;
}

} // namespace granwave::calibration
