// Lattice dynamics of identical spheres with rotations (verification_formulas §1a–c, §5): the
// Bloch matrix is assembled from the 12×12 stiffness of one contact, so that it does not rest
// on the half-set algebra it is tested against.
#include "verification/lattice.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace granwave::verification {
namespace {

constexpr double pi = std::numbers::pi;

Mat3 skew(const Vec3& n) { // skew(n) v = n × v
  Mat3 s;
  s << 0.0, -n.z(), n.y(), n.z(), 0.0, -n.x(), -n.y(), n.x(), 0.0;
  return s;
}

using Mat12 = Eigen::Matrix<double, 12, 12>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

// Hessian of the contact energy with respect to (u_i, θ_i, u_j, θ_j), n from i to j.
Mat12 contact_stiffness(const LatticeSprings& s, const Vec3& d) {
  const double r = d.norm();
  const Vec3 n = d / r;
  const Mat3 nn = n * n.transpose();
  const Mat3 tangent = Mat3::Identity() - nn;
  const Mat3 lever = s.lever_arm * skew(n);
  Eigen::Matrix<double, 3, 12> b_contact; // Δ = u_j − u_i + ℓ n×θ_i + ℓ n×θ_j
  b_contact << -Mat3::Identity(), lever, Mat3::Identity(), lever;
  Eigen::Matrix<double, 3, 12> b_spin; // θ_j − θ_i
  b_spin << Mat3::Zero(), -Mat3::Identity(), Mat3::Zero(), Mat3::Identity();
  Eigen::Matrix<double, 3, 12> b_centre; // u_j − u_i
  b_centre << -Mat3::Identity(), Mat3::Zero(), Mat3::Identity(), Mat3::Zero();
  const Mat3 k_contact = s.normal_stiffness * nn + s.tangential_stiffness * tangent;
  const Mat3 k_spin = s.rolling_stiffness * tangent + s.twisting_stiffness * nn;
  const Mat3 k_geometric = -(s.normal_force / r) * tangent;
  return b_contact.transpose() * k_contact * b_contact + b_spin.transpose() * k_spin * b_spin +
         b_centre.transpose() * k_geometric * b_centre;
}

SphereLattice with_neighbors(std::vector<Vec3> half, double mass, double inertia,
                             const LatticeSprings& s) {
  SphereLattice l;
  l.half_neighbors = std::move(half);
  l.mass = mass;
  l.inertia = inertia;
  l.springs = s;
  return l;
}

} // namespace

// ---- 1D monatomic chain -----------------------------------------------------------------------

double monatomic_chain_frequency(double stiffness, double mass, double spacing, double wavenumber) {
  return 2.0 * std::sqrt(stiffness / mass) * std::abs(std::sin(0.5 * wavenumber * spacing));
}

std::vector<double> ring_frequencies(int count, double stiffness, double mass) {
  std::vector<double> w;
  for (int j = 0; j < count; ++j)
    w.push_back(monatomic_chain_frequency(stiffness, mass, 1.0, 2.0 * pi * j / count));
  std::sort(w.begin(), w.end());
  return w;
}

std::vector<double> fixed_fixed_frequencies(int count, double stiffness, double mass) {
  std::vector<double> w;
  for (int j = 1; j <= count; ++j)
    w.push_back(2.0 * std::sqrt(stiffness / mass) * std::sin(j * pi / (2.0 * (count + 1))));
  return w;
}

std::vector<double> free_free_frequencies(int count, double stiffness, double mass) {
  std::vector<double> w;
  for (int j = 0; j < count; ++j)
    w.push_back(2.0 * std::sqrt(stiffness / mass) * std::sin(j * pi / (2.0 * count)));
  return w;
}

// ---- lattices -----------------------------------------------------------------------------------

SphereLattice sphere_chain(double spacing, double mass, double inertia, const LatticeSprings& s) {
  return with_neighbors({spacing * Vec3::UnitX()}, mass, inertia, s);
}

SphereLattice simple_cubic_lattice(double spacing, double mass, double inertia,
                                   const LatticeSprings& s) {
  return with_neighbors({spacing * Vec3::UnitX(), spacing * Vec3::UnitY(), spacing * Vec3::UnitZ()},
                        mass, inertia, s);
}

SphereLattice fcc_lattice(double cube_edge, double mass, double inertia, const LatticeSprings& s) {
  const double h = 0.5 * cube_edge;
  return with_neighbors(
      {Vec3(h, h, 0), Vec3(h, -h, 0), Vec3(h, 0, h), Vec3(h, 0, -h), Vec3(0, h, h), Vec3(0, h, -h)},
      mass, inertia, s);
}

SphereLattice bcc_lattice(double cube_edge, double mass, double inertia, const LatticeSprings& s) {
  const double h = 0.5 * cube_edge;
  return with_neighbors({Vec3(h, h, h), Vec3(h, h, -h), Vec3(h, -h, h), Vec3(h, -h, -h)}, mass,
                        inertia, s);
}

// ---- Bloch matrix -----------------------------------------------------------------------------

BlochMatrix dynamical_matrix(const SphereLattice& lattice, const Vec3& wavevector) {
  // Force on particle 0 from its bond with the neighbour at d: −(K_ii x_0 + K_ij x_d), for every
  // d of the full set ±d (the energy is symmetric under i ↔ j with n → −n).
  BlochMatrix d = BlochMatrix::Zero();
  for (const Vec3& half : lattice.half_neighbors) {
    for (const double sign : {1.0, -1.0}) {
      const Vec3 branch = sign * half;
      const Mat12 k = contact_stiffness(lattice.springs, branch);
      const std::complex<double> phase = std::polar(1.0, wavevector.dot(branch));
      d += k.block<6, 6>(0, 0).cast<std::complex<double>>() +
           phase * k.block<6, 6>(0, 6).cast<std::complex<double>>();
    }
  }
  return d;
}

BlochModes bloch_modes(const SphereLattice& lattice, const Vec3& wavevector) {
  Eigen::Matrix<double, 6, 1> inv_sqrt_mass;
  inv_sqrt_mass << Vec3::Constant(1.0 / std::sqrt(lattice.mass)),
      Vec3::Constant(1.0 / std::sqrt(lattice.inertia));
  const auto scale = inv_sqrt_mass.cast<std::complex<double>>().asDiagonal();
  BlochMatrix a = scale * dynamical_matrix(lattice, wavevector) * scale;
  a = 0.5 * (a + a.adjoint()).eval(); // Hermitian to rounding
  const Eigen::SelfAdjointEigenSolver<BlochMatrix> solver(a);
  if (solver.info() != Eigen::Success) throw std::runtime_error("bloch_modes: eigen-solve failed");
  BlochModes m;
  for (int k = 0; k < 6; ++k) {
    const double w2 = solver.eigenvalues()[k];
    m.frequency[k] = w2 >= 0.0 ? std::sqrt(w2) : -std::sqrt(-w2);
  }
  m.amplitude = scale * solver.eigenvectors();
  return m;
}

std::vector<Vec3> supercell_wavevectors(int cells, double cube_edge, int period) {
  std::vector<Vec3> q;
  const int n = period * cells;
  const double unit = 2.0 * pi / (cells * cube_edge);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        q.push_back(unit * Vec3(i, j, k));
  return q;
}

MaxFrequency max_frequency(const SphereLattice& lattice, const std::vector<Vec3>& wavevectors) {
  MaxFrequency best;
  best.frequency = -std::numeric_limits<double>::infinity();
  for (const Vec3& q : wavevectors) {
    const BlochModes m = bloch_modes(lattice, q);
    if (m.frequency[5] > best.frequency) {
      best.frequency = m.frequency[5];
      best.wavevector = q;
      best.branch = 5;
    }
  }
  return best;
}

// ---- 1D sphere chain closed forms ---------------------------------------------------------------

BranchPair chain_transverse_rotational(double tangential_stiffness, double rolling_stiffness,
                                       double mass, double inertia, double lever_arm,
                                       double spacing, double wavenumber) {
  const double s = std::sin(0.5 * wavenumber * spacing);
  const double c = std::cos(0.5 * wavenumber * spacing);
  const double kt = tangential_stiffness;
  const double d11 = 4.0 * kt * s * s / mass;
  const double d22 =
      (4.0 * kt * lever_arm * lever_arm * c * c + 4.0 * rolling_stiffness * s * s) / inertia;
  const double d12 =
      2.0 * kt * lever_arm * std::sin(wavenumber * spacing) / std::sqrt(mass * inertia);
  const double mean = 0.5 * (d11 + d22);
  const double root = std::sqrt(0.25 * (d11 - d22) * (d11 - d22) + d12 * d12);
  return {std::sqrt(std::max(mean - root, 0.0)), std::sqrt(mean + root)};
}

// ---- long-wavelength limits ---------------------------------------------------------------------

Eigen::Vector3d long_wavelength_speeds(const SphereLattice& lattice, const Vec3& direction) {
  double shortest = std::numeric_limits<double>::infinity();
  for (const Vec3& d : lattice.half_neighbors)
    shortest = std::min(shortest, d.norm());
  const double q = 1e-4 * 2.0 * pi / shortest;
  const BlochModes m = bloch_modes(lattice, q * direction.normalized());
  // The acoustic modes are the three most translational ones (with k_t = 0 the rotations are
  // zero-frequency modes of their own, so "the lowest three" would pick them).
  std::vector<std::pair<double, int>> weight;
  for (int k = 0; k < 6; ++k)
    weight.emplace_back(-lattice.mass * m.amplitude.col(k).head<3>().squaredNorm(), k);
  std::sort(weight.begin(), weight.end());
  Eigen::Vector3d speeds;
  for (int k = 0; k < 3; ++k)
    speeds[k] = m.frequency[weight[k].second] / q;
  std::sort(speeds.begin(), speeds.end());
  return speeds;
}

CubicElasticConstants fcc_elastic_constants(double normal_stiffness, double tangential_stiffness,
                                            double cube_edge) {
  const double kn = normal_stiffness, kt = tangential_stiffness;
  return {2.0 * (kn + kt) / cube_edge, (kn - kt) / cube_edge, (kn + kt) / cube_edge};
}

CubicElasticConstants bcc_elastic_constants(double normal_stiffness, double tangential_stiffness,
                                            double cube_edge) {
  const double kn = normal_stiffness, kt = tangential_stiffness, a = cube_edge;
  return {(2.0 * kn + 4.0 * kt) / (3.0 * a), 2.0 * (kn - kt) / (3.0 * a),
          (2.0 * kn + kt) / (3.0 * a)};
}

CubicElasticConstants sc_elastic_constants(double normal_stiffness, double tangential_stiffness,
                                           double spacing) {
  return {normal_stiffness / spacing, 0.0, tangential_stiffness / (2.0 * spacing)};
}

CubicElasticConstants elastic_constants_from_speeds(const SphereLattice& lattice, double density) {
  const Eigen::Vector3d s100 = long_wavelength_speeds(lattice, Vec3::UnitX());
  const Eigen::Vector3d s110 = long_wavelength_speeds(lattice, Vec3(1, 1, 0));
  CubicElasticConstants c;
  c.c11 = density * s100[2] * s100[2];
  c.c44 = density * s100[0] * s100[0];
  // [110]: L gives (C₁₁+C₁₂+2C₄₄)/2. For SC and FCC the [110] longitudinal branch is the
  // fastest acoustic one.
  c.c12 = 2.0 * density * s110[2] * s110[2] - c.c11 - 2.0 * c.c44;
  return c;
}

WaveSpeeds fcc_speeds_100(double normal_stiffness, double tangential_stiffness, double mass,
                          double cube_edge) {
  const double root = std::sqrt((normal_stiffness + tangential_stiffness) / mass);
  return {cube_edge / std::sqrt(2.0) * root, 0.5 * cube_edge * root};
}

WaveSpeeds sc_speeds_100(double normal_stiffness, double tangential_stiffness, double mass,
                         double spacing) {
  return {spacing * std::sqrt(normal_stiffness / mass),
          spacing * std::sqrt(tangential_stiffness / (2.0 * mass))};
}

double verlet_true_frequency(double observed_frequency, double time_step) {
  return (2.0 / time_step) * std::sin(0.5 * observed_frequency * time_step);
}

} // namespace granwave::verification
