// Iteration-0 designs of the iterated SIS filter in the unit cube: Halton (halton.hpp), Sobol'
// with a random digital shift (Boost.Random's sobol, Joe–Kuo direction numbers), and a Latin
// hypercube improved by random coordinate swaps that lower the centred L2 discrepancy
// (Hickernell 1998, closed form; the "random-cd" search of Damblin et al. 2013). Each is
// deterministic from the seed.
#pragma once

#include <Eigen/Dense>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace granwave::calibration {

enum class InitialDesign { halton, sobol, latin_hypercube };

// The case-file names (filter.initial_design) of the designs, in enum order.
const std::vector<std::string>& initial_design_names();
InitialDesign initial_design_from_name(const std::string& name); // throws std::invalid_argument
std::string initial_design_name(InitialDesign design);

// n × dim Sobol' points: the origin then Boost's sequence (which starts after it), so that for
// n = 2^m the points form a (t, m, s)-net; each coordinate's 64-bit integer is XORed with a
// random word drawn from mt19937_64(seed_seq{seed, 2}) (a random digital shift keeps the net
// property and makes the set an unbiased randomised QMC design). dim ≤ 3667 (Boost's table).
Eigen::MatrixXd sobol_points(std::size_t n, std::size_t dim, std::uint64_t seed);

// n × dim Latin hypercube: column j holds (π_j(i) + u_ij)/n for a random permutation π_j and
// uniform offsets u_ij (mt19937_64(seed_seq{seed, 3}), Fisher–Yates on the engine's bits, so the
// stream is the same on any standard library); then `swaps` random swaps of two entries of one
// column (the Latin property is kept), each kept only if it lowers the centred L2 discrepancy.
Eigen::MatrixXd latin_hypercube_points(std::size_t n, std::size_t dim, std::uint64_t seed,
                                       std::size_t swaps = 2000);

// The design's n × dim points in [0, 1)^dim (halton_skip: the first Halton index used).
Eigen::MatrixXd initial_design_points(InitialDesign design, std::size_t n, std::size_t dim,
                                      std::uint64_t seed, std::uint64_t halton_skip);

// Squared centred L2 discrepancy CD² of the rows of x in [0, 1]^d (Hickernell 1998, eq. 5.1c):
// (13/12)^d − (2/n) Σ_i Π_k (1 + ½|z_ik| − ½ z_ik²) + (1/n²) Σ_i Σ_j Π_k (1 + ½|z_ik| + ½|z_jk|
// − ½|x_ik − x_jk|), z = x − ½. O(n² d).
double centred_l2_discrepancy_squared(const Eigen::MatrixXd& x);

} // namespace granwave::calibration
