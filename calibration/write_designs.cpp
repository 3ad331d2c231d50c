// granwave_designs N DIM SEED: the three iteration-0 designs (initial_design.hpp) as CSV on
// standard output (design, point, u_0 … u_{DIM−1}, all in [0, 1)), with each design's centred L2
// discrepancy on standard error. Input of plot_designs.py.
#include "calibration/initial_design.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

int main(int argc, char** argv) {
  using namespace granwave::calibration;
  if (argc != 4) {
    std::fprintf(stderr, "usage: granwave_designs N DIM SEED\n");
    return 2;
  }
  const auto n = std::strtoull(argv[1], nullptr, 10), dim = std::strtoull(argv[2], nullptr, 10);
  const auto seed = std::strtoull(argv[3], nullptr, 10);
  if (n < 2 || dim < 1 || dim > 64) {
    std::fprintf(stderr, "granwave_designs: need N >= 2 and 1 <= DIM <= 64, got N '%s', DIM '%s'\n",
                 argv[1], argv[2]);
    return 2;
  }
  std::printf("design,point");
  for (unsigned long long k = 0; k < dim; ++k)
    std::printf(",u_%llu", k);
  std::printf("\n");
  for (const auto& name : initial_design_names()) {
    const Eigen::MatrixXd x =
        initial_design_points(initial_design_from_name(name), n, dim, seed, 1);
    for (Eigen::Index i = 0; i < x.rows(); ++i) {
      std::printf("%s,%ld", name.c_str(), static_cast<long>(i));
      for (Eigen::Index k = 0; k < x.cols(); ++k)
        std::printf(",%.17g", x(i, k));
      std::printf("\n");
    }
    std::fprintf(stderr, "%s: CD = %.4f\n", name.c_str(),
                 std::sqrt(centred_l2_discrepancy_squared(x)));
  }
  return 0;
}
