// Scene helpers that do not read YAML (scene.hpp).
#include "scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace granwave {

bool insert_strain_checkpoint(StrainPathStage& st, const StrainCheckpoint& cp) {
  const std::vector<int> branch = strain_path_branches(st.points);
  for (std::size_t q = 1; q < st.points.size(); ++q) {
    if (branch[q] != cp.branch) continue;
    const double a = st.points[q - 1], b = st.points[q];
    if (cp.axial_strain < std::min(a, b) || cp.axial_strain > std::max(a, b)) continue;
    if (std::abs(cp.axial_strain - a) > 1e-12 && std::abs(cp.axial_strain - b) > 1e-12)
      st.points.insert(st.points.begin() + static_cast<std::ptrdiff_t>(q), cp.axial_strain);
    st.checkpoints.push_back(cp);
    return true;
  }
  return false;
}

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

} // namespace granwave
