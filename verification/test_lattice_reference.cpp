// Unit tests of the Bloch reference of lattice case files (lattice_reference.hpp) and of the BCC
// lattice: against the closed forms of lattice.hpp (sc_speeds_100, fcc_speeds_100, the cubic
// elastic constants), against the crystals of make_crystal (lattice_checks.hpp) rotated into
// the case's frame, and against the contacts of the states the scenes build.
#include "src/build_state.hpp"
#include "src/scene.hpp"
#include "verification/lattice_case_checks.hpp"
#include "verification/lattice_checks.hpp"
#include "verification/lattice_reference.hpp"
#include "verification/references.hpp"

#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>
#include <numbers>
#include <sstream>
#include <string>

namespace granwave::verification {
namespace {

constexpr double pi = std::numbers::pi;

Scene lattice_scene(const std::string& name) {
  return load_scene("cases/verification/lattices/lattice_" + name + ".yaml");
}

// Long-wavelength speeds at q = 1e-4 × 2π/|d|: O(q²) dispersion, ≲ 1e-8 relative; on ρc² twice
// that, and C₁₂ is a difference of such terms of C₁₁'s size: 1e-7 of C₁₁.
TEST(LatticeReference, BccElasticConstantsFromSpeeds) {
  for (const double kt : {0.0, 0.8}) {
    LatticeSprings s;
    s.normal_stiffness = 1.0;
    s.tangential_stiffness = kt;
    s.rolling_stiffness = 0.05;
    s.twisting_stiffness = 0.03;
    s.lever_arm = 0.5;
    const double a = 2.0 / std::sqrt(3.0); // r_nn = 1
    const SphereLattice bcc = bcc_lattice(a, 1.0, 0.1, s);
    const double density = 2.0 / (a * a * a); // two spheres of unit mass per cube
    const CubicElasticConstants got = elastic_constants_from_speeds(bcc, density);
    const CubicElasticConstants want = bcc_elastic_constants(1.0, kt, a);
    EXPECT_NEAR(got.c11, want.c11, 1e-7 * want.c11) << "k_t " << kt;
    EXPECT_NEAR(got.c12, want.c12, 1e-7 * want.c11) << "k_t " << kt;
    EXPECT_NEAR(got.c44, want.c44, 1e-7 * want.c11) << "k_t " << kt;
    if (kt == 0.0) { // central forces: the Cauchy relation C₁₁ = C₁₂ = C₄₄ = 2k_n/(3a)
      EXPECT_NEAR(want.c12, want.c11, 1e-15);
      EXPECT_NEAR(want.c44, want.c11, 1e-15);
    }
    // Cubic symmetry of the neighbour set: [111] L from the same constants,
    // ρc² = (C₁₁ + 2C₁₂ + 4C₄₄)/3.
    const double c111 = long_wavelength_speeds(bcc, Vec3(1, 1, 1))[2];
    EXPECT_NEAR(density * c111 * c111, (want.c11 + 2 * want.c12 + 4 * want.c44) / 3.0,
                1e-7 * want.c11);
  }
}

// The bonded SC [001] case: linear springs as written, lever R, no pre-force; speeds along the
// column against sc_speeds_100 (1e-8 of the O(q²) dispersion, see above).
TEST(LatticeReference, BondedScCaseAgainstClosedForms) {
  const LatticeReference ref = lattice_reference(lattice_scene("sc_001_bonded"));
  const LatticeSprings& s = ref.lattice.springs;
  EXPECT_EQ(s.normal_stiffness, 1e5);
  EXPECT_EQ(s.tangential_stiffness, 8e4);
  EXPECT_EQ(s.rolling_stiffness, 0.0);
  EXPECT_EQ(s.twisting_stiffness, 3e-3);
  EXPECT_EQ(s.normal_force, 0.0);
  EXPECT_NEAR(ref.overlap, 0.0, 1e-18);
  EXPECT_NEAR(s.lever_arm, 0.5e-3, 1e-15);
  const double mass = 2500.0 * 4.0 / 3.0 * pi * std::pow(0.5e-3, 3);
  EXPECT_NEAR(ref.lattice.mass, mass, 1e-15 * mass);
  const WaveSpeeds c = sc_speeds_100(1e5, 8e4, mass, 1e-3);
  const Eigen::Vector3d v = long_wavelength_speeds(ref.lattice, Vec3::UnitZ());
  EXPECT_NEAR(v[2], c.longitudinal, 1e-7 * c.longitudinal);
  EXPECT_NEAR(v[0], c.transverse, 1e-7 * c.transverse);
  EXPECT_NEAR(v[1], c.transverse, 1e-7 * c.transverse);
}

// The Hertz FCC [001] case: the springs from the glass of the case file, written out here
// (verification_formulas §0), and the [001] speeds against fcc_speeds_100 with these springs.
// The pre-force's geometric term −(F₀/r)(I − nn) and the lever R − δ₀/2 move the speeds by
// O(δ₀/R) = 1e-3 (lattice_mode_projection bounds it by 2δ₀/R); the textbook lattice (lever R, no
// pre-force) matches to the 1e-7 of the long-wavelength limit.
TEST(LatticeReference, HertzFccCaseAgainstClosedForms) {
  const LatticeReference ref = lattice_reference(lattice_scene("fcc_001_hertz"));
  const double r = 0.5e-3, e = 7e10, nu = 0.2;
  const double delta = 2 * r - ref.cube_edge / std::sqrt(2.0);
  EXPECT_NEAR(delta, 1e-3 * r, 1e-9 * r); // the case's r_nn = (2 − 1e-3) R to its 11 digits
  const double e_star = e / (2 * (1 - nu * nu)), g_star = e / (2 * (1 + nu)) / (2 * (2 - nu));
  const double contact = std::sqrt(0.5 * r * delta);
  const LatticeSprings& s = ref.lattice.springs;
  EXPECT_NEAR(s.normal_stiffness, 2 * e_star * contact, 1e-12 * s.normal_stiffness);
  EXPECT_NEAR(s.tangential_stiffness, 8 * g_star * contact, 1e-12 * s.tangential_stiffness);
  EXPECT_NEAR(s.normal_force, 4.0 / 3.0 * e_star * std::sqrt(0.5 * r) * std::pow(delta, 1.5),
              1e-12 * s.normal_force);
  EXPECT_EQ(s.rolling_stiffness, 0.04);
  EXPECT_EQ(s.twisting_stiffness, 0.025);
  EXPECT_NEAR(s.lever_arm, r - 0.5 * delta, 1e-15);
  SphereLattice textbook = ref.lattice;
  textbook.springs.lever_arm = r;
  textbook.springs.normal_force = 0.0;
  const WaveSpeeds c =
      fcc_speeds_100(s.normal_stiffness, s.tangential_stiffness, ref.lattice.mass, ref.cube_edge);
  const Eigen::Vector3d v = long_wavelength_speeds(textbook, Vec3::UnitZ());
  EXPECT_NEAR(v[2], c.longitudinal, 1e-7 * c.longitudinal);
  EXPECT_NEAR(v[0], c.transverse, 1e-7 * c.transverse);
  const Eigen::Vector3d pre = long_wavelength_speeds(ref.lattice, Vec3::UnitZ());
  EXPECT_NEAR(pre[2], c.longitudinal, 2e-3 * c.longitudinal);
  EXPECT_NEAR(pre[0], c.transverse, 2e-3 * c.transverse);
  EXPECT_GT(std::abs(pre[0] / c.transverse - 1.0), 1e-5); // the pre-stress terms are there
}

// Every case, rotated into its frame, against the unrotated crystal at q along the case's axis:
// SC and FCC from make_crystal (the crystals of lattice_mode_projection, same springs), BCC
// from bcc_lattice. The six frequencies agree to rounding (1e-10 of the highest).
TEST(LatticeReference, RotatedCasesEqualMakeCrystal) {
  for (const char* type : {"sc", "bcc", "fcc"})
    for (const char* orientation : {"001", "110", "111"})
      for (const char* variant : {"bonded", "hertz"}) {
        const std::string name = std::string(type) + "_" + orientation + "_" + variant;
        const LatticeReference ref = lattice_reference(lattice_scene(name));
        const LatticeSprings& s = ref.lattice.springs;
        SphereLattice crystal;
        if (std::string(type) == "bcc") {
          crystal = bcc_lattice(ref.cube_edge, ref.lattice.mass, ref.lattice.inertia, s);
        } else {
          CrystalSpec spec;
          spec.kind = std::string(type) == "sc" ? CrystalKind::simple_cubic : CrystalKind::fcc;
          spec.cells = 1;
          spec.radius = ref.radius;
          spec.density = 2500.0;
          spec.overlap = ref.overlap / ref.radius;
          spec.normal_stiffness = s.normal_stiffness;
          spec.tangential_ratio = s.tangential_stiffness / s.normal_stiffness;
          spec.rolling_ratio = s.rolling_stiffness / (s.normal_stiffness * ref.radius * ref.radius);
          spec.twisting_ratio =
              s.twisting_stiffness / (s.normal_stiffness * ref.radius * ref.radius);
          crystal = make_crystal(spec).lattice;
          // make_crystal's linear springs carry F₀ = k_n δ₀; the Hertz case carries (2/3) k_n δ₀.
          crystal.springs.normal_force = s.normal_force;
        }
        const Vec3 axis = ref.axes.row(2).transpose();
        const double zone = pi / ref.nearest;
        for (const double fraction : {0.05, 0.3, 0.7, 1.0}) {
          const double k = fraction * zone;
          const std::array<ColumnMode, 6> got = column_modes(ref.lattice, k);
          const BlochModes want = bloch_modes(crystal, k * axis);
          for (int b = 0; b < 6; ++b)
            EXPECT_NEAR(got[b].frequency, want.frequency[b], 1e-10 * want.frequency[5])
                << name << " k/zone " << fraction << " branch " << b;
        }
      }
}

// The scene-built states: every contact's branch vector is ± a neighbour vector of the
// reference (the core's cell and the reference's axes agree), each sphere has 2 |N/2| contacts,
// and the overlap is δ₀ (positions in 1e-3 m cells: 1e-15 m rounding).
TEST(LatticeReference, BuiltStatesHoldTheReferenceNeighbours) {
  for (const char* type : {"sc", "bcc", "fcc"})
    for (const char* orientation : {"001", "110", "111"})
      for (const char* variant : {"bonded", "hertz"}) {
        const std::string name = std::string(type) + "_" + orientation + "_" + variant;
        const Scene scene = lattice_scene(name);
        const LatticeReference ref = lattice_reference(scene);
        std::ostringstream log;
        const Simulation sim = build_simulation(scene, log);
        const ContactList& c = sim.state.contacts;
        std::size_t touching = 0;
        for (std::size_t k = 0; k < c.size(); ++k) {
          if (!c.touching(k)) continue;
          ++touching;
          const Vec3 d = contact_branch(sim.state, k);
          double best = 1.0;
          for (const Vec3& h : ref.lattice.half_neighbors)
            best = std::min({best, (d - h).norm(), (d + h).norm()});
          EXPECT_LT(best, 1e-12) << name << " contact " << k;
          EXPECT_NEAR(c.overlap[k], ref.overlap, 1e-15) << name << " contact " << k;
        }
        EXPECT_EQ(touching, sim.state.particles.size() * ref.lattice.half_neighbors.size()) << name;
        EXPECT_EQ(sim.state.neighbors.fixed, std::string(variant) == "bonded") << name;
      }
}

// Acoustic branches: at small k the lowest polarised mode has the long-wavelength speeds.
TEST(LatticeReference, AcousticBranchesStartWithTheLongWavelengthSpeeds) {
  for (const char* name : {"sc_110_hertz", "bcc_111_bonded", "fcc_110_hertz"}) {
    const LatticeReference ref = lattice_reference(lattice_scene(name));
    const double k = 1e-4 * 2 * pi / ref.nearest;
    const Eigen::Vector3d v = long_wavelength_speeds(ref.lattice, Vec3::UnitZ());
    std::vector<double> got;
    for (int axis = 0; axis < 3; ++axis)
      got.push_back(acoustic_frequency(ref.lattice, k, axis) / k);
    std::sort(got.begin(), got.end());
    for (int a = 0; a < 3; ++a)
      EXPECT_NEAR(got[a], v[a], 1e-9 * v[2]) << name;
  }
}

// classify_ridge: a point at the Verlet-observed acoustic line is on the acoustic branch, one at
// the rotational optical line of the transverse record is not, and a P point is compared with
// the longitudinal line only.
TEST(LatticeReference, ClassifyRidgeTellsAcousticFromOptical) {
  const LatticeReference ref = lattice_reference(lattice_scene("sc_001_hertz"));
  const double dt = 6e-8, k = 0.6 * pi / ref.nearest;
  const double acoustic = verlet_observed_frequency(acoustic_frequency(ref.lattice, k, 0), dt);
  double optical = 0.0; // the other line of the x record (U_x with Θ_y)
  for (const ColumnMode& m : column_modes(ref.lattice, k))
    if (m.translation[0] > polarisation_threshold &&
        std::abs(verlet_observed_frequency(m.frequency, dt) - acoustic) > 1e-6 * acoustic)
      optical = std::max(optical, verlet_observed_frequency(m.frequency, dt));
  ASSERT_GT(optical, 1.5 * acoustic); // the twisting and rolling springs lift it well above
  const std::vector<RidgePoint> s = classify_ridge(
      ref.lattice, dt, 0, {0, 1}, {k, k}, {acoustic * (1 + 1e-4), optical}, {1.0, 1.0}, {});
  EXPECT_TRUE(s[0].on_acoustic);
  EXPECT_FALSE(s[1].on_acoustic);
  EXPECT_NEAR(s[1].nearest, optical, 1e-9 * optical);
  EXPECT_NEAR(s[0].acoustic, acoustic, 1e-12 * acoustic);
  EXPECT_GT(s[0].nearest_gap, 0.5 * acoustic);
  const double longitudinal = verlet_observed_frequency(acoustic_frequency(ref.lattice, k, 2), dt);
  const std::vector<RidgePoint> p =
      classify_ridge(ref.lattice, dt, 2, {2}, {k}, {optical}, {1.0}, {});
  EXPECT_NEAR(p[0].acoustic, longitudinal, 1e-12 * longitudinal);
  EXPECT_TRUE(p[0].on_acoustic); // the P record holds the longitudinal line alone
}

} // namespace
} // namespace granwave::verification
