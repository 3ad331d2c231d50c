// Unit tests of the lattice-dynamics references (lattice.hpp) against the regression tables of
// verification_formulas §1b, §1c, §5 ([NUM] cij.cpp, lattice.cpp: 7 significant digits, so
// 1e-6 relative covers their rounding) and against the closed forms stated there (rounding
// only: 1e-12).
#include "verification/lattice.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>
#include <numbers>
#include <vector>

namespace granwave::verification {
namespace {

constexpr double pi = std::numbers::pi;
constexpr double table_tolerance = 1e-6;

// The regression parameters of §1b/§1c: k_n=1, k_t=0.8, k_r=0.05, k_tw=0.03, m=1, R=0.5,
// β=0.4 (I = 0.1), lever R.
LatticeSprings table_springs() {
  LatticeSprings s;
  s.normal_stiffness = 1.0;
  s.tangential_stiffness = 0.8;
  s.rolling_stiffness = 0.05;
  s.twisting_stiffness = 0.03;
  s.lever_arm = 0.5;
  return s;
}
constexpr double mass = 1.0;
constexpr double inertia = 0.4 * 1.0 * 0.25;

void expect_spectrum(const BlochModes& m, const std::vector<double>& expected, double tol) {
  for (int k = 0; k < 6; ++k) {
    // On ω², relative to the largest: the eigen-solver's error is absolute on the eigenvalue
    // scale, so a small ω (ω² ≈ 5e-6 of the top) carries a larger relative error.
    const double scale = expected[5] * expected[5];
    EXPECT_LE(std::abs(m.frequency[k] * m.frequency[k] - expected[k] * expected[k]),
              2.0 * tol * expected[k] * expected[k] + 1e-14 * scale)
        << "branch " << k << ": " << m.frequency[k] << " vs " << expected[k];
  }
}

TEST(Lattice, MonatomicChainAndFiniteSpectra) {
  const double k = 3.0, m = 2.0, a = 0.7;
  EXPECT_NEAR(monatomic_chain_frequency(k, m, a, pi / a), 2.0 * std::sqrt(k / m), 1e-14);
  EXPECT_NEAR(monatomic_chain_frequency(k, m, a, 0.5 * pi / a), std::sqrt(2.0 * k / m), 1e-14);
  // Finite chains against the eigenvalues of their tridiagonal stiffness matrices.
  const int n = 7;
  for (int kind = 0; kind < 3; ++kind) {
    Eigen::MatrixXd kmat = Eigen::MatrixXd::Zero(n, n);
    for (int p = 0; p < n; ++p) {
      kmat(p, p) = 2.0 * k;
      if (p + 1 < n) kmat(p, p + 1) = kmat(p + 1, p) = -k;
    }
    if (kind == 0) kmat(0, n - 1) = kmat(n - 1, 0) = -k; // ring
    if (kind == 2) kmat(0, 0) = kmat(n - 1, n - 1) = k;  // free ends
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(kmat / m);
    const std::vector<double> w = kind == 0   ? ring_frequencies(n, k, m)
                                  : kind == 1 ? fixed_fixed_frequencies(n, k, m)
                                              : free_free_frequencies(n, k, m);
    for (int p = 0; p < n; ++p)
      EXPECT_NEAR(w[p], std::sqrt(std::max(solver.eigenvalues()[p], 0.0)), 1e-7)
          << "kind " << kind << " mode " << p;
  }
}

TEST(Lattice, SphereChainRegressionTable) {
  // §1b table (a = 1), six sorted ω per qa/π.
  const SphereLattice chain = sphere_chain(1.0, mass, inertia, table_springs());
  expect_spectrum(bloch_modes(chain, Vec3::Zero()), {0, 0, 0, 0, 2.828427, 2.828427},
                  table_tolerance);
  expect_spectrum(bloch_modes(chain, 0.5 * pi * Vec3::UnitX()),
                  {0.502046, 0.502046, 0.774597, 1.414214, 2.519514, 2.519514}, table_tolerance);
  expect_spectrum(bloch_modes(chain, pi * Vec3::UnitX()),
                  {1.095445, 1.414214, 1.414214, 1.788854, 1.788854, 2.000000}, table_tolerance);
}

TEST(Lattice, SphereChainClosedForms) {
  const LatticeSprings s = table_springs();
  const SphereLattice chain = sphere_chain(1.0, mass, inertia, s);
  for (const double qa : {0.1, 0.7, 1.3, 2.9}) {
    const BlochModes m = bloch_modes(chain, qa * Vec3::UnitX());
    const BranchPair tr = chain_transverse_rotational(s.tangential_stiffness, s.rolling_stiffness,
                                                      mass, inertia, s.lever_arm, 1.0, qa);
    std::vector<double> expected = {tr.lower,
                                    tr.lower,
                                    tr.upper,
                                    tr.upper,
                                    monatomic_chain_frequency(s.normal_stiffness, mass, 1.0, qa),
                                    2.0 * std::sqrt(s.twisting_stiffness / inertia) *
                                        std::abs(std::sin(0.5 * qa))};
    std::sort(expected.begin(), expected.end());
    expect_spectrum(m, expected, 1e-12);
  }
  // k_r = 0: the rolling-without-sliding branch is identically zero, the other is
  // ω² = 4ω₀²(S² + C²/β).
  const BranchPair free_rolling =
      chain_transverse_rotational(0.8, 0.0, mass, inertia, 0.5, 1.0, 1.1);
  EXPECT_NEAR(free_rolling.lower, 0.0, 1e-7);
  const double sn = std::sin(0.55), cs = std::cos(0.55);
  EXPECT_NEAR(free_rolling.upper, std::sqrt(4.0 * 0.8 * (sn * sn + cs * cs / 0.4)), 1e-12);
}

TEST(Lattice, FccRegressionTable) {
  const double edge = std::sqrt(2.0); // nearest-neighbour distance 2R = 1
  const SphereLattice fcc = fcc_lattice(edge, mass, inertia, table_springs());
  auto q = [&](double fraction) { return (2.0 * pi * fraction / edge) * Vec3::UnitX(); };
  expect_spectrum(bloch_modes(fcc, q(0.25)),
                  {1.044885, 1.044885, 1.452182, 5.517208, 5.517208, 5.531194}, table_tolerance);
  expect_spectrum(bloch_modes(fcc, q(0.5)),
                  {2.040958, 2.040958, 2.683282, 5.121962, 5.121962, 5.215362}, table_tolerance);
  expect_spectrum(bloch_modes(fcc, q(1.0)),
                  {3.687818, 3.687818, 3.794733, 3.898718, 3.898718, 4.732864}, table_tolerance);
  // Γ: optical rotational ω² = 40 k_t/m (β = 2/5).
  EXPECT_NEAR(bloch_modes(fcc, Vec3::Zero()).frequency[5], std::sqrt(40.0 * 0.8), 1e-12);
}

TEST(Lattice, FccClosedFormsAlong100) {
  const LatticeSprings s = table_springs();
  const double edge = std::sqrt(2.0), r = s.lever_arm;
  const double kn = s.normal_stiffness, kt = s.tangential_stiffness, kr = s.rolling_stiffness,
               ktw = s.twisting_stiffness;
  const SphereLattice fcc = fcc_lattice(edge, mass, inertia, s);
  for (const double qx : {0.3, 1.7, 2.0 * pi / edge}) {
    const double sn = std::sin(qx * edge / 4.0), cs = std::cos(qx * edge / 4.0);
    const BlochModes m = bloch_modes(fcc, qx * Vec3::UnitX());
    const double lon = std::sqrt(8.0 * (kn + kt) * sn * sn / mass);
    const double rot =
        std::sqrt((8.0 * r * r * kt * (1.0 + cs * cs) + 8.0 * (kr + ktw) * sn * sn) / inertia);
    // (U_y, Θ_z) block: D_yy, |D_yz|, D_zz mass-normalised.
    const double d11 = 4.0 * (kn + 3.0 * kt) * sn * sn / mass;
    const double d22 =
        (4.0 * r * r * kt * (1.0 + 3.0 * cs * cs) + 4.0 * (3.0 * kr + ktw) * sn * sn) / inertia;
    const double d12 =
        4.0 * std::sqrt(2.0) * r * kt * std::sin(qx * edge / 2.0) / std::sqrt(mass * inertia);
    const double mean = 0.5 * (d11 + d22),
                 root = std::sqrt(0.25 * (d11 - d22) * (d11 - d22) + d12 * d12);
    std::vector<double> expected = {std::sqrt(mean - root), std::sqrt(mean - root), lon,
                                    std::sqrt(mean + root), std::sqrt(mean + root), rot};
    std::sort(expected.begin(), expected.end());
    expect_spectrum(m, expected, 1e-12);
  }
}

TEST(Lattice, ScRegressionTable) {
  const SphereLattice sc = simple_cubic_lattice(1.0, mass, inertia, table_springs());
  expect_spectrum(bloch_modes(sc, 0.25 * pi * Vec3::UnitX()),
                  {0.503389, 0.503389, 0.765367, 3.916191, 3.916191, 4.021907}, table_tolerance);
  expect_spectrum(bloch_modes(sc, pi * Vec3::UnitX()),
                  {1.788854, 1.788854, 2.000000, 3.162278, 3.162278, 4.147288}, table_tolerance);
  // Γ: ω_R0² = 20 k_t/m.
  EXPECT_NEAR(bloch_modes(sc, Vec3::Zero()).frequency[5], std::sqrt(20.0 * 0.8), 1e-12);
}

TEST(Lattice, FccNormalOnlySpeedsAndElasticConstants) {
  // §1c normal springs only: [100], [110], [111] speeds; Cauchy relation C₁₂ = C₄₄.
  LatticeSprings s;
  s.normal_stiffness = 2.5;
  s.lever_arm = 0.5;
  const double edge = std::sqrt(2.0), m = 1.3, kn = 2.5;
  const SphereLattice fcc = fcc_lattice(edge, m, 0.4 * m * 0.25, s);
  // ω/q at q = 1e-4·2π/d: relative dispersion error ~ (qd)²/24 ≈ 2e-8.
  const double tol = 1e-7;
  const Eigen::Vector3d s100 = long_wavelength_speeds(fcc, Vec3::UnitX());
  EXPECT_NEAR(s100[2] / (edge * std::sqrt(kn / (2.0 * m))), 1.0, tol);
  EXPECT_NEAR(s100[0] / (0.5 * edge * std::sqrt(kn / m)), 1.0, tol);
  const Eigen::Vector3d s110 = long_wavelength_speeds(fcc, Vec3(1, 1, 0));
  EXPECT_NEAR(s110[2] / (edge * std::sqrt(5.0 * kn / (8.0 * m))), 1.0, tol);
  EXPECT_NEAR(s110[0] / (edge * std::sqrt(kn / (8.0 * m))), 1.0, tol);
  EXPECT_NEAR(s110[1] / (edge * std::sqrt(kn / (4.0 * m))), 1.0, tol);
  const Eigen::Vector3d s111 = long_wavelength_speeds(fcc, Vec3(1, 1, 1));
  EXPECT_NEAR(s111[2] / (edge * std::sqrt(2.0 * kn / (3.0 * m))), 1.0, tol);
  EXPECT_NEAR(s111[0] / (edge * std::sqrt(kn / (6.0 * m))), 1.0, tol);
  // X: ω_L = √(8k_n/m), ω_T = 2√(k_n/m); ω_L(X) is the maximum over the zone (§5 table).
  const BlochModes x = bloch_modes(fcc, (2.0 * pi / edge) * Vec3::UnitX());
  EXPECT_NEAR(x.frequency[5], std::sqrt(8.0 * kn / m), 1e-12);
  EXPECT_NEAR(x.frequency[4], 2.0 * std::sqrt(kn / m), 1e-12);
  const MaxFrequency top = max_frequency(fcc, supercell_wavevectors(8, edge, 2));
  EXPECT_NEAR(top.frequency, std::sqrt(8.0 * kn / m), 1e-12);
  const double density = 4.0 * m / (edge * edge * edge);
  const CubicElasticConstants c = elastic_constants_from_speeds(fcc, density);
  const CubicElasticConstants ref = fcc_elastic_constants(kn, 0.0, edge);
  EXPECT_NEAR(c.c11 / ref.c11, 1.0, 2 * tol);
  EXPECT_NEAR(c.c12 / ref.c12, 1.0, 10 * tol);
  EXPECT_NEAR(c.c44 / ref.c44, 1.0, 2 * tol);
  EXPECT_DOUBLE_EQ(ref.c12, ref.c44);
}

TEST(Lattice, FrictionalElasticConstantsAndSpeeds) {
  // Rotations relax at O(q²): k_r and k_tw drop out of the speeds (§1c).
  const LatticeSprings s = table_springs();
  const double edge = std::sqrt(2.0), tol = 1e-6;
  const SphereLattice fcc = fcc_lattice(edge, mass, inertia, s);
  const WaveSpeeds w = fcc_speeds_100(1.0, 0.8, mass, edge);
  const Eigen::Vector3d s100 = long_wavelength_speeds(fcc, Vec3::UnitX());
  EXPECT_NEAR(s100[2] / w.longitudinal, 1.0, tol);
  EXPECT_NEAR(s100[0] / w.transverse, 1.0, tol);
  const CubicElasticConstants c =
      elastic_constants_from_speeds(fcc, 4.0 * mass / (edge * edge * edge));
  const CubicElasticConstants ref = fcc_elastic_constants(1.0, 0.8, edge);
  EXPECT_NEAR(c.c11 / ref.c11, 1.0, tol);
  EXPECT_NEAR(c.c12 / ref.c12, 1.0, 20 * tol); // C₁₂ = 0.2/A is a difference of larger terms
  EXPECT_NEAR(c.c44 / ref.c44, 1.0, tol);

  const SphereLattice sc = simple_cubic_lattice(1.0, mass, inertia, s);
  const WaveSpeeds ws = sc_speeds_100(1.0, 0.8, mass, 1.0);
  const Eigen::Vector3d sc100 = long_wavelength_speeds(sc, Vec3::UnitX());
  EXPECT_NEAR(sc100[2] / ws.longitudinal, 1.0, tol);
  EXPECT_NEAR(sc100[0] / ws.transverse, 1.0, tol);
  const CubicElasticConstants csc = elastic_constants_from_speeds(sc, mass);
  const CubicElasticConstants rsc = sc_elastic_constants(1.0, 0.8, 1.0);
  EXPECT_NEAR(csc.c11 / rsc.c11, 1.0, tol);
  EXPECT_NEAR(csc.c12, 0.0, 1e-6);
  EXPECT_NEAR(csc.c44 / rsc.c44, 1.0, tol);
}

TEST(Lattice, TimeStepTable) {
  // §5: FCC with k_t/k_n = 0.8 (no rolling/twisting): ω_max² = 40 k_t/m at Γ (rotational),
  // twice the translational estimate; SC: ≥ 20 k_t/m.
  LatticeSprings s;
  s.normal_stiffness = 1.0;
  s.tangential_stiffness = 0.8;
  s.lever_arm = 0.5;
  const double edge = std::sqrt(2.0);
  const MaxFrequency fcc =
      max_frequency(fcc_lattice(edge, mass, inertia, s), supercell_wavevectors(8, edge, 2));
  EXPECT_NEAR(fcc.frequency, std::sqrt(40.0 * 0.8), 1e-12);
  EXPECT_NEAR(fcc.wavevector.norm(), 0.0, 1e-15);
  EXPECT_NEAR(2.0 / fcc.frequency * std::sqrt(0.8 / mass), 0.316, 5e-4); // Δt_cr = 0.316√(m/k_t)
  const MaxFrequency sc =
      max_frequency(simple_cubic_lattice(1.0, mass, inertia, s), supercell_wavevectors(8, 1.0, 1));
  EXPECT_GE(sc.frequency, std::sqrt(20.0 * 0.8) * (1.0 - 1e-12));
  // 1D chain: ω_max² = max(4k_n/m, 10k_t/m).
  const MaxFrequency chain =
      max_frequency(sphere_chain(1.0, mass, inertia, s),
                    {Vec3::Zero(), pi * Vec3::UnitX(), 0.5 * pi * Vec3::UnitX()});
  EXPECT_NEAR(chain.frequency, std::sqrt(std::max(4.0, 10.0 * 0.8)), 1e-12);
}

TEST(Lattice, VerletCorrectionInvertsTheObservedFrequency) {
  const double w = 3.0, dt = 0.2;
  const double observed = (2.0 / dt) * std::asin(0.5 * w * dt);
  EXPECT_NEAR(verlet_true_frequency(observed, dt), w, 1e-13);
}

} // namespace
} // namespace granwave::verification
