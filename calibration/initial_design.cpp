// Sobol' with a random digital shift, Latin hypercube with discrepancy-lowering swaps, and the
// centred L2 discrepancy (Hickernell 1998).
#include "calibration/initial_design.hpp"

#include "calibration/halton.hpp"

#include <boost/random/sobol.hpp>
#include <cmath>
#include <random>
#include <stdexcept>

namespace granwave::calibration {
namespace {

constexpr double two_to_minus_53 = 1.0 / 9007199254740992.0;

double uniform01(std::mt19937_64& engine) {
  return static_cast<double>(engine() >> 11) * two_to_minus_53;
}

// An integer in [0, bound) without modulo bias (rejection on the top of the range).
std::uint64_t uniform_below(std::mt19937_64& engine, std::uint64_t bound) {
  const std::uint64_t limit =
      std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % bound;
  std::uint64_t v = engine();
  while (v >= limit)
    v = engine();
  return v % bound;
}

// One point's contribution to the single sum and its pair product with another: the terms of
// CD², so that a swap can update the discrepancy from the two changed rows only.
double single_term(const Eigen::MatrixXd& x, Eigen::Index i) {
  double p = 1.0;
  for (Eigen::Index k = 0; k < x.cols(); ++k) {
    const double z = std::abs(x(i, k) - 0.5);
    p *= 1.0 + 0.5 * z - 0.5 * z * z;
  }
  return p;
}
double pair_term(const Eigen::MatrixXd& x, Eigen::Index i, Eigen::Index j) {
  double p = 1.0;
  for (Eigen::Index k = 0; k < x.cols(); ++k)
    p *= 1.0 + 0.5 * std::abs(x(i, k) - 0.5) + 0.5 * std::abs(x(j, k) - 0.5) -
         0.5 * std::abs(x(i, k) - x(j, k));
  return p;
}

// The part of n²·CD²-sum that involves rows a or b: −2n (s_a + s_b) + Σ_j (2 p_aj + 2 p_bj)
// − 2 p_ab (counted twice) − p_aa − p_bb, so that Δ(CD²) of a swap is exact.
double rows_part(const Eigen::MatrixXd& x, Eigen::Index a, Eigen::Index b) {
  const auto n = static_cast<double>(x.rows());
  double s = -2.0 * n * (single_term(x, a) + single_term(x, b));
  for (Eigen::Index j = 0; j < x.rows(); ++j)
    s += 2.0 * pair_term(x, a, j) + 2.0 * pair_term(x, b, j);
  s -= 2.0 * pair_term(x, a, b) + pair_term(x, a, a) + pair_term(x, b, b);
  return s;
}

} // namespace

const std::vector<std::string>& initial_design_names() {
  static const std::vector<std::string> names{"halton", "sobol", "latin_hypercube"};
  return names;
}

InitialDesign initial_design_from_name(const std::string& name) {
  const auto& names = initial_design_names();
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<InitialDesign>(i);
  throw std::invalid_argument("unknown initial design '" + name +
                              "' (valid: halton, sobol, latin_hypercube)");
}

std::string initial_design_name(InitialDesign design) {
  return initial_design_names()[static_cast<std::size_t>(design)];
}

Eigen::MatrixXd sobol_points(std::size_t n, std::size_t dim, std::uint64_t seed) {
  std::seed_seq seq{seed, std::uint64_t{2}};
  std::mt19937_64 engine(seq);
  std::vector<std::uint64_t> shift(dim);
  for (auto& s : shift)
    s = engine();
  boost::random::sobol sequence(dim);
  static_assert(boost::random::sobol::max() == std::numeric_limits<std::uint64_t>::max(),
                "64-bit Sobol' integers: v / 2^64 in [0, 1)");
  Eigen::MatrixXd points(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(dim));
  for (std::size_t r = 0; r < n; ++r)
    for (std::size_t k = 0; k < dim; ++k) {
      const std::uint64_t v = r == 0 ? 0 : static_cast<std::uint64_t>(sequence());
      points(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(k)) =
          static_cast<double>((v ^ shift[k]) >> 11) * two_to_minus_53;
    }
  return points;
}

Eigen::MatrixXd latin_hypercube_points(std::size_t n, std::size_t dim, std::uint64_t seed,
                                       std::size_t swaps) {
  std::seed_seq seq{seed, std::uint64_t{3}};
  std::mt19937_64 engine(seq);
  const auto rows = static_cast<Eigen::Index>(n);
  Eigen::MatrixXd x(rows, static_cast<Eigen::Index>(dim));
  std::vector<std::size_t> cells(n);
  for (std::size_t k = 0; k < dim; ++k) {
    for (std::size_t i = 0; i < n; ++i)
      cells[i] = i;
    for (std::size_t i = n; i > 1; --i)
      std::swap(cells[i - 1], cells[uniform_below(engine, i)]);
    for (std::size_t i = 0; i < n; ++i)
      x(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) =
          (static_cast<double>(cells[i]) + uniform01(engine)) / static_cast<double>(n);
  }
  if (n < 2 || dim == 0) return x;
  for (std::size_t s = 0; s < swaps; ++s) {
    const auto k = static_cast<Eigen::Index>(uniform_below(engine, dim));
    const auto a = static_cast<Eigen::Index>(uniform_below(engine, n));
    auto b = static_cast<Eigen::Index>(uniform_below(engine, n - 1));
    if (b >= a) ++b;
    const double before = rows_part(x, a, b);
    std::swap(x(a, k), x(b, k));
    if (rows_part(x, a, b) >= before) std::swap(x(a, k), x(b, k)); // no gain: undo
  }
  return x;
}

Eigen::MatrixXd initial_design_points(InitialDesign design, std::size_t n, std::size_t dim,
                                      std::uint64_t seed, std::uint64_t halton_skip) {
  switch (design) {
  case InitialDesign::sobol:
    return sobol_points(n, dim, seed);
  case InitialDesign::latin_hypercube:
    return latin_hypercube_points(n, dim, seed);
  case InitialDesign::halton:
    break;
  }
  return halton_points(n, dim, halton_skip);
}

double centred_l2_discrepancy_squared(const Eigen::MatrixXd& x) {
  const Eigen::Index n = x.rows();
  const auto d = static_cast<double>(x.cols());
  double single = 0.0, pairs = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    single += single_term(x, i);
    for (Eigen::Index j = 0; j < n; ++j)
      pairs += pair_term(x, i, j);
  }
  const auto nn = static_cast<double>(n);
  return std::pow(13.0 / 12.0, d) - 2.0 / nn * single + pairs / (nn * nn);
}

} // namespace granwave::calibration
