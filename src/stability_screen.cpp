// Mechanical-instability screen: dense eigen-solve of the mass-weighted tangent stiffness.
#include "stability_screen.hpp"

#include "forces.hpp"
#include "input_error.hpp"
#include "integrator.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <vector>

namespace granwave {
namespace {

Eigen::Matrix3d cross_matrix(const Vec3& n) {
  Eigen::Matrix3d m;
  m << 0, -n.z(), n.y(), n.z(), 0, -n.x(), -n.y(), n.x(), 0;
  return m;
}

} // namespace

std::string StabilityScreenResult::describe() const {
  char line[320];
  std::snprintf(line, sizeof line,
                "smallest eigenvalue omega^2 = %.6e rad^2/s^2 (largest %.6e); mode: sphere %d "
                "moves most, %s along (%.3f, %.3f, %.3f), translation share %.3f",
                min_eigenvalue, max_eigenvalue, particle,
                translation_share >= 0.5 ? "translating" : "rotating", direction.x(), direction.y(),
                direction.z(), translation_share);
  return line;
}

StabilityScreenResult stability_screen(const State& s, const ContactLawVariant& law) {
  const Particles& p = s.particles;
  if (p.size() > max_screen_spheres)
    throw InputError("stability screen: " + std::to_string(p.size()) +
                     " spheres, more than the dense screen's limit of " +
                     std::to_string(max_screen_spheres));
  const int n = static_cast<int>(p.size());
  const auto [rolling, twisting] = std::visit(
      [](const auto& l) {
        using L = std::decay_t<decltype(l)>;
        double kr = 0.0, ktw = 0.0;
        if constexpr (L::has_rolling) kr = l.rolling.rolling_stiffness;
        if constexpr (L::has_twisting) ktw = l.twisting.twisting_stiffness;
        return std::pair{kr, ktw};
      },
      law);
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(6 * n, 6 * n);
  const ContactList& c = s.contacts;
  const ContactElastic elastic = contact_elastic(s, law);
  for (std::size_t q = 0; q < c.size(); ++q) {
    if (c.overlap[q] <= 0.0 && !s.neighbors.fixed) continue; // apart (bonded: a spring at δ ≤ 0)
    const int i = c.i[q], j = c.j[q];
    const Vec3 d = contact_branch(s, q);
    const double r = d.norm();
    const Vec3 normal = d / r;
    const double li = p.radius[i] - 0.5 * c.overlap[q], lj = p.radius[j] - 0.5 * c.overlap[q];
    const Eigen::Matrix3d nn = normal * normal.transpose();
    const Eigen::Matrix3d plane = Eigen::Matrix3d::Identity() - nn;
    const Eigen::Matrix3d cross = cross_matrix(normal);
    // Δ = u_j − u_i + n × (ℓ_i θ_i + ℓ_j θ_j), Δθ = θ_j − θ_i on (u_i, θ_i, u_j, θ_j).
    Eigen::Matrix<double, 3, 12> slip = Eigen::Matrix<double, 3, 12>::Zero();
    slip.block<3, 3>(0, 0) = -Eigen::Matrix3d::Identity();
    slip.block<3, 3>(0, 3) = li * cross;
    slip.block<3, 3>(0, 6) = Eigen::Matrix3d::Identity();
    slip.block<3, 3>(0, 9) = lj * cross;
    Eigen::Matrix<double, 3, 12> turn = Eigen::Matrix<double, 3, 12>::Zero();
    turn.block<3, 3>(0, 3) = -Eigen::Matrix3d::Identity();
    turn.block<3, 3>(0, 9) = Eigen::Matrix3d::Identity();
    Eigen::Matrix<double, 3, 12> stretch = Eigen::Matrix<double, 3, 12>::Zero();
    stretch.block<3, 3>(0, 0) = -Eigen::Matrix3d::Identity();
    stretch.block<3, 3>(0, 6) = Eigen::Matrix3d::Identity();
    const Eigen::Matrix<double, 12, 12> block =
        slip.transpose() *
            (elastic.normal_stiffness[q] * nn + elastic.tangential_stiffness[q] * plane) * slip +
        turn.transpose() * (twisting * nn + rolling * plane) * turn -
        stretch.transpose() * ((c.normal_force[q] / r) * plane) * stretch;
    const int dof[2] = {i, j};
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b)
        k.block<6, 6>(6 * dof[a], 6 * dof[b]) += block.block<6, 6>(6 * a, 6 * b);
  }
  std::vector<int> free;
  std::vector<double> scale(6 * n);
  for (int q = 0; q < n; ++q)
    for (int a = 0; a < 6; ++a) {
      scale[6 * q + a] = 1.0 / std::sqrt(a < 3 ? p.mass[q] : p.inertia[q]);
      if (p.motion[q] != Motion::kinematic) free.push_back(6 * q + a);
    }
  StabilityScreenResult out;
  const int m = static_cast<int>(free.size());
  if (m == 0) return out;
  Eigen::MatrixXd weighted(m, m);
  for (int a = 0; a < m; ++a)
    for (int b = 0; b < m; ++b)
      weighted(a, b) = scale[free[a]] * k(free[a], free[b]) * scale[free[b]];
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(weighted);
  out.min_eigenvalue = solver.eigenvalues()(0);
  out.max_eigenvalue = solver.eigenvalues()(m - 1);
  const Eigen::VectorXd mode = solver.eigenvectors().col(0);
  double translation = 0.0, largest = -1.0;
  for (int a = 0; a < m; ++a) {
    if (free[a] % 6 < 3) translation += mode[a] * mode[a];
  }
  for (int a = 0; a < m; a += 3) { // free DOF come in triples (one sphere's u or θ)
    const Vec3 v(mode[a], mode[a + 1], mode[a + 2]);
    if (v.squaredNorm() > largest) {
      largest = v.squaredNorm();
      out.particle = free[a] / 6;
      out.direction = v.normalized();
    }
  }
  out.translation_share = translation / mode.squaredNorm();
  out.unstable = out.min_eigenvalue < -screen_tolerance * std::abs(out.max_eigenvalue);
  return out;
}

StabilityScreenResult require_mechanical_stability(const State& state, const ContactLawVariant& law,
                                                   const std::string& where) {
  const StabilityScreenResult r = stability_screen(state, law);
  if (r.unstable)
    throw StabilityError("mechanical-instability screen: " + where +
                         " is unstable: " + r.describe());
  return r;
}

} // namespace granwave
