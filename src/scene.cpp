// Scene helpers that do not read YAML (scene.hpp).
#include "scene.hpp"

namespace granwave {

std::vector<int> strain_path_branches(const std::vector<double>& points) {
  std::vector<int> branch(points.size(), 1);
  int b = 1;
  double direction = 0.0;
  for (std::size_t k = 1; k < points.size(); ++k) {
    const double d = points[k] - points[k - 1];
    if (d != 0.0 && direction != 0.0 && (d > 0.0) != (direction > 0.0)) ++b;
    if (d != 0.0) direction = d;
    branch[k] = b;
  }
  return branch;
}

}  // namespace granwave
