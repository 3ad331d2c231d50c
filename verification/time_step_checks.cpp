// Stability past the limit: guarded runs above 2/ω_max with the Δt pre-check off, and the
// measured stability threshold (bisection on Δt) against the estimators of src/timestep.hpp and
// a dense eigen-solve of the closed-form contact stiffness.
#include "verification/time_step_checks.hpp"

#include "src/build_state.hpp"
#include "src/input_error.hpp"
#include "src/integrator.hpp"
#include "src/protocol.hpp"
#include "src/scene.hpp"
#include "src/timestep.hpp"
#include "verification/lattice_checks.hpp"
#include "verification/references.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <random>
#include <sstream>

namespace granwave::verification {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double inf = std::numeric_limits<double>::infinity();

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string fmt(const char* f, double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, f, v);
  return buffer;
}

Eigen::Matrix3d cross_matrix(const Vec3& n) {
  Eigen::Matrix3d m;
  m << 0, -n.z(), n.y(), n.z(), 0, -n.x(), -n.y(), n.x(), 0;
  return m;
}

// Uniform in [−1, 1] from a 64-bit generator (own mapping: independent of the library).
double symmetric_uniform(std::mt19937_64& g) {
  return 2.0 * static_cast<double>(g() >> 11) * 0x1.0p-53 - 1.0;
}

// Displaces every dynamic sphere by amplitude·u per component, u uniform in [−1, 1].
void perturb_positions(State& s, double amplitude, std::uint64_t seed) {
  std::mt19937_64 g(seed);
  for (std::size_t k = 0; k < s.particles.size(); ++k)
    for (int a = 0; a < 3; ++a)
      s.particles.position[k][a] += amplitude * symmetric_uniform(g);
}

double mean_overlap(const State& s) {
  double sum = 0.0;
  long n = 0;
  for (std::size_t c = 0; c < s.contacts.size(); ++c)
    if (s.contacts.overlap[c] > 0.0) {
      sum += s.contacts.overlap[c];
      ++n;
    }
  return n > 0 ? sum / static_cast<double>(n) : 0.0;
}

bool state_finite(const State& s, const Physics& physics) {
  const Particles& p = s.particles;
  for (std::size_t k = 0; k < p.size(); ++k)
    if (!p.position[k].allFinite() || !p.velocity[k].allFinite() ||
        !p.angular_velocity[k].allFinite() || !p.force[k].allFinite())
      return false;
  const EnergyBudget e = energy(s, physics);
  return std::isfinite(e.kinetic) && std::isfinite(e.potential);
}

// The instability test: from the perturbed state (at rest), does the energy of the
// perturbation grow ×10 within `steps` steps at Δt? The perturbation's energy is E₀ − E_eq
// (potential only: the spheres start at rest); what it grows into is measured as kinetic
// energy, which the state holds exactly (½mv² + ½Iω²): the total through the contacts'
// stored potential would add the Δt-dependent energy error of the integrator, ~1e-6 of the
// pre-stress energy, which is of the order of the perturbation's own energy and would fake a
// threshold.
bool grows_tenfold(State s, Physics ph, double time_step, double equilibrium_energy,
                   std::int64_t steps) {
  ph.time_step = time_step;
  prepare(s, ph);
  const double initial = energy(s, ph).total() - equilibrium_energy;
  for (std::int64_t k = 1; k <= steps; ++k) {
    advance(s, ph);
    if (k % 10 != 0) continue;
    const double kinetic = energy(s, ph).kinetic;
    if (!std::isfinite(kinetic) || kinetic > 10.0 * initial) return true;
  }
  return false;
}

// A random polydisperse Hertz–Mindlin packing at rest in equilibrium:
// cases/verification/polydisperse_packing.yaml (120 spheres, diameters uniform in [0.5, 1.5] mm)
// servo-compressed and relaxed frictionless, then given the scene's friction (published
// workflow, SCIENCE §4: friction lowered while compressing, then restored). Prepared with
// friction, the relaxed packing held contacts at the Coulomb cap and a mode of negative
// curvature in the stick linearisation (dense ω²_min/ω²_max = −1.1e-5 measured): any
// perturbation slid and released stored energy (−540× the perturbation's within 1e4 steps),
// so no Δt threshold exists to measure. Frictionless, the relaxed state is a minimum of the
// Hertz energy (ω²_min/ω²_max = −3e-16, rounding); the tangential springs start unloaded and a
// perturbation of 1e-3 of the overlap stays 1e3 × below the cap, so every contact sticks and
// the dynamics are the linearisation the dense solve describes. Velocities are zeroed: the
// relax stage leaves rattlers (no contact, so Cundall damping cannot act) moving.
BinaryCrystal polydisperse_packing() {
  const std::filesystem::path file = std::filesystem::path(GRANWAVE_SOURCE_DIR) / "cases" /
                                     "verification" / "polydisperse_packing.yaml";
  const Scene scene = load_scene(file);
  Scene prep = scene;
  auto* mindlin = std::get_if<MindlinTangential>(&prep.tangential);
  if (mindlin == nullptr || !std::holds_alternative<HertzNormal>(scene.normal))
    throw InputError(file.string() + ": key 'contact': the check needs hertz normal and mindlin "
                                     "tangential parts");
  mindlin->friction_angle = 0.0;
  std::ostringstream log;
  Simulation sim = build_simulation(prep, log);
  run_protocol(prep, sim, 0, {}, log);
  BinaryCrystal b;
  b.state = sim.state;
  // The servo's work on the cell belongs to the preparation, not to the runs from this state
  // (the guard adds it to its budget).
  b.state.boundary_work = 0.0;
  for (std::size_t k = 0; k < b.state.particles.size(); ++k) {
    b.state.particles.velocity[k] = Vec3::Zero();
    b.state.particles.angular_velocity[k] = Vec3::Zero();
  }
  b.physics = physics_of(scene);
  b.physics.damping = 0.0;
  b.physics.time_step = sim.physics.time_step; // replaced by every run
  const Material& m = scene.material;
  const double g = shear_modulus(m.young_modulus, m.poisson_ratio);
  b.springs.effective_young_modulus =
      effective_young_modulus(m.young_modulus, m.poisson_ratio, m.young_modulus, m.poisson_ratio);
  b.springs.effective_shear_modulus =
      effective_shear_modulus(g, m.poisson_ratio, g, m.poisson_ratio);
  prepare(b.state, b.physics);
  return b;
}

} // namespace

double DenseSpectrum::critical_time_step() const {
  return max_eigenvalue > 0.0 ? 2.0 / std::sqrt(max_eigenvalue) : inf;
}

DenseSpectrum dense_spectrum(const State& s, const ReferenceSprings& k) {
  const Particles& p = s.particles;
  const int n = static_cast<int>(p.size());
  Eigen::MatrixXd stiffness = Eigen::MatrixXd::Zero(6 * n, 6 * n);
  const ContactList& c = s.contacts;
  for (std::size_t q = 0; q < c.size(); ++q) {
    const int i = c.i[q], j = c.j[q];
    const Vec3 d =
        contact_branch(s, q); // x_j + image − x_i: the pair's geometry, not its stiffness
    const double r = d.norm();
    const double overlap = p.radius[i] + p.radius[j] - r;
    if (overlap <= 0.0 && !s.neighbors.fixed) continue;
    const Vec3 normal = d / r;
    const double r_star = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
    double kn = k.normal_stiffness, kt = k.tangential_stiffness, force = kn * overlap;
    if (k.effective_young_modulus > 0.0) {
      const double a = std::sqrt(r_star * std::max(overlap, 0.0));
      kn = 2.0 * k.effective_young_modulus * a;
      kt = 8.0 * k.effective_shear_modulus * a;
      force = 4.0 / 3.0 * k.effective_young_modulus * std::sqrt(r_star) *
              std::pow(std::max(overlap, 0.0), 1.5);
    }
    const double li = p.radius[i] - 0.5 * overlap, lj = p.radius[j] - 0.5 * overlap;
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
        slip.transpose() * (kn * nn + kt * plane) * slip +
        turn.transpose() * (k.twisting_stiffness * nn + k.rolling_stiffness * plane) * turn -
        stretch.transpose() * ((force / r) * plane) * stretch;
    const int dof[2] = {i, j};
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b)
        stiffness.block<6, 6>(6 * dof[a], 6 * dof[b]) += block.block<6, 6>(6 * a, 6 * b);
  }
  // Mass weighting; kinematic spheres are held (their rows and columns drop out).
  std::vector<int> free;
  Eigen::VectorXd scale(6 * n);
  for (int q = 0; q < n; ++q)
    for (int a = 0; a < 6; ++a) {
      scale[6 * q + a] = 1.0 / std::sqrt(a < 3 ? p.mass[q] : p.inertia[q]);
      if (p.motion[q] != Motion::kinematic) free.push_back(6 * q + a);
    }
  const int m = static_cast<int>(free.size());
  Eigen::MatrixXd weighted(m, m);
  for (int a = 0; a < m; ++a)
    for (int b = 0; b < m; ++b)
      weighted(a, b) = scale[free[a]] * stiffness(free[a], free[b]) * scale[free[b]];
  DenseSpectrum out;
  if (m == 0) return out;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(weighted, Eigen::EigenvaluesOnly);
  out.max_eigenvalue = solver.eigenvalues().maxCoeff();
  out.min_eigenvalue = solver.eigenvalues().minCoeff();
  return out;
}

GuardedRun run_guarded(State state, const Physics& physics, std::int64_t steps,
                       std::int64_t check_every, double reference_energy, double energy_growth) {
  const auto start = Clock::now();
  GuardedRun run;
  prepare(state, physics);
  StabilityGuard guard;
  guard.check_time_step = false;
  guard.check_every = check_every;
  guard.reference_energy = reference_energy;
  guard.energy_growth = energy_growth;
  run.message = "run finished without a StabilityError";
  const std::int64_t first = state.step; // a prepared packing carries its preparation's steps
  try {
    run_steps(state, physics, steps, guard);
  } catch (const StabilityError& e) {
    run.stopped = true;
    run.message = e.what();
  }
  run.stop_step = state.step - first;
  run.finite = state_finite(state, physics);
  run.wall_s = seconds_since(start);
  return run;
}

CheckRow guarded_stop_row(const std::string& name, const std::string& quantity,
                          const GuardedRun& run, std::int64_t steps) {
  CheckRow r = band_row(name, quantity, "steps", static_cast<double>(run.stop_step), 1.0,
                        static_cast<double>(steps), run.wall_s);
  r.pass = r.pass && run.stopped && run.finite;
  r.note = (run.finite ? "all values finite; " : "NON-FINITE values at the stop; ") + run.message;
  return r;
}

BinaryCrystal decorated_cubic_crystal(double size_ratio, int cells, double overlap) {
  constexpr double young = 70.0e9, poisson = 0.2, density = 2500.0, large = 1.0e-3;
  const double small = size_ratio * large;
  const double edge = 2.0 * (large + small - overlap * small); // cubic lattice constant [m]
  BinaryCrystal b;
  State& s = b.state;
  s.cell.h = Mat3::Identity() * (cells * edge);
  for (int x = 0; x < cells; ++x)
    for (int y = 0; y < cells; ++y)
      for (int z = 0; z < cells; ++z) {
        const Vec3 site = edge * (Vec3(x, y, z) + Vec3::Constant(0.25));
        s.particles.add_sphere(site, large, density);
        for (int a = 0; a < 3; ++a)
          s.particles.add_sphere(site + 0.5 * edge * Vec3::Unit(a), small, density);
      }
  s.neighbors.skin = 0.1 * small;
  const double g = shear_modulus(young, poisson);
  b.springs.effective_young_modulus = effective_young_modulus(young, poisson, young, poisson);
  b.springs.effective_shear_modulus = effective_shear_modulus(g, poisson, g, poisson);
  // Rolling and twisting springs (0.2 and 0.12 k_n R*², the §1c regression ratios at δ₀):
  // without them each small sphere, held by two collinear contacts only, can roll with its
  // neighbours' spins so that no tangential spring stretches, and the pre-force makes that
  // mode unstable (a negative eigenvalue; measured: the ×10 growth then sets a false threshold
  // ∝ 1/growth rate at 1:2 and 1:5).
  const double r_star = large * small / (large + small);
  const double kn0 = 2.0 * b.springs.effective_young_modulus * std::sqrt(r_star * overlap * small);
  b.springs.rolling_stiffness = 0.2 * kn0 * r_star * r_star;
  b.springs.twisting_stiffness = 0.12 * kn0 * r_star * r_star;
  b.physics.law =
      compose_contact_law(HertzNormal{b.springs.effective_young_modulus},
                          MindlinTangential{b.springs.effective_shear_modulus, std::tan(0.5)},
                          ElasticPlasticRolling{b.springs.rolling_stiffness, 1.0e3},
                          ElasticTwisting{b.springs.twisting_stiffness});
  b.physics.time_step = 1e-9; // replaced by every run
  prepare(s, b.physics);
  return b;
}

CheckResult time_step_threshold_check(const CheckOptions& options) {
  const std::string name = "time_step_threshold";
  CheckResult result;
  constexpr std::int64_t window = 10000; // the 1e4 steps
  // Bisection to a relative bracket width below this: the threshold is known to ±½ of it.
  const double resolution = options.quick ? 2e-3 : 2e-4;
  struct Case {
    std::string label;
    State state;
    Physics physics;
    ReferenceSprings springs;
    double perturbation; // displacement amplitude [m]
  };
  std::vector<Case> cases;
  for (const double ratio : {0.5, 0.2, 0.1}) {
    BinaryCrystal b = decorated_cubic_crystal(ratio, 2, 1e-3);
    const double amplitude = 1e-3 * mean_overlap(b.state); // the 1e-3 of the mean overlap
    cases.push_back(
        {"ratio_1_" + fmt("%.0f", 1.0 / ratio), b.state, b.physics, b.springs, amplitude});
  }
  {
    // Random polydisperse Hertz–Mindlin packing (size ratio 1:3, rotations free, every contact
    // sticking): the estimators on a disordered contact network, where the fastest mode is not
    // set by one symmetric motif.
    BinaryCrystal b = polydisperse_packing();
    const double amplitude = 1e-3 * mean_overlap(b.state);
    cases.push_back({"random_polydisperse_1_3", b.state, b.physics, b.springs, amplitude});
  }
  {
    // Zero-overlap bonded FCC crystal with tangential, rolling and twisting springs (the
    // regression ratios of lattice_mode_projection): no mean overlap, so 1e-3 of 1e-6 R, the
    // amplitude scale of the bonded mode projection (linear springs: any amplitude).
    CrystalSpec spec;
    spec.cells = 2;
    spec.overlap = 0.0;
    spec.bonded = true;
    spec.tangential_ratio = 0.8;
    spec.rolling_ratio = 0.2;
    spec.twisting_ratio = 0.12;
    const Crystal c = make_crystal(spec);
    ReferenceSprings k;
    k.normal_stiffness = spec.normal_stiffness;
    k.tangential_stiffness = spec.tangential_ratio * spec.normal_stiffness;
    k.rolling_stiffness = spec.rolling_ratio * spec.normal_stiffness * spec.radius * spec.radius;
    k.twisting_stiffness = spec.twisting_ratio * spec.normal_stiffness * spec.radius * spec.radius;
    cases.push_back({"bonded_zero_overlap_fcc", c.state, c.physics, k, 1e-9 * spec.radius});
  }
  for (Case& cs : cases) {
    const auto start = Clock::now();
    const std::string q = cs.label + ".";
    prepare(cs.state, cs.physics);
    const double equilibrium_energy = energy(cs.state, cs.physics).total();
    State perturbed = cs.state;
    perturb_positions(perturbed, cs.perturbation, 20261216);
    prepare(perturbed, cs.physics);
    const double estimate = stiffness_time_step(perturbed, cs.physics.law);
    const double gershgorin = gershgorin_time_step(perturbed, cs.physics.law);
    const DenseSpectrum dense = dense_spectrum(perturbed, cs.springs);
    // Bracket around the dense 2/ω_max, widened until it holds the threshold.
    const double guess = dense.critical_time_step();
    double stable = 0.9 * guess, unstable = 1.1 * guess;
    int runs = 0;
    while (grows_tenfold(perturbed, cs.physics, stable, equilibrium_energy, window) && runs < 8) {
      unstable = stable;
      stable *= 0.8;
      ++runs;
    }
    while (!grows_tenfold(perturbed, cs.physics, unstable, equilibrium_energy, window) &&
           runs < 16) {
      stable = unstable;
      unstable *= 1.25;
      ++runs;
    }
    while (unstable - stable > resolution * stable) {
      const double mid = 0.5 * (stable + unstable);
      (grows_tenfold(perturbed, cs.physics, mid, equilibrium_energy, window) ? unstable : stable) =
          mid;
      ++runs;
    }
    const double measured = 0.5 * (stable + unstable);
    const double wall = seconds_since(start);
    // The pass band: the estimator may be up to 10 % conservative, never above; the
    // measured threshold is only known to the bracket's half width, so "above" starts there
    // (a converged estimate equals the dense 2/ω_max, which the bracket holds to ±resolution/2).
    const double bracket = 0.5 * (unstable - stable) / measured;
    CheckRow ratio = band_row(name, q + "stiffness_estimate_over_measured", "-",
                              estimate / measured, 0.9, 1.0 + bracket, wall);
    ratio.note = "measured threshold " + fmt("%.6e", measured) + " s (bracket ±" +
                 fmt("%.1e", bracket) + ", " + std::to_string(runs) +
                 " runs of ≤ 1e4 steps), estimate " + fmt("%.6e", estimate) + " s";
    result.rows.push_back(ratio);
    // A mechanically unstable state grows at any Δt and has no threshold to measure: the
    // smallest ω² of the dense solve must not be negative (−1e-9 ω_max²: rounding of zero modes).
    result.rows.push_back(band_row(name, q + "dense_min_omega2_over_max", "-",
                                   dense.min_eigenvalue / dense.max_eigenvalue, -1e-9, 1.0, wall));
    // The Gershgorin bound is the guard's cheap first test: conservative, ≤ the threshold.
    result.rows.push_back(
        band_row(name, q + "gershgorin_over_measured", "-", gershgorin / measured, 0.0, 1.0, wall));
    // The dense eigen-solve of the closed-form springs (with the translational pre-stress term)
    // is the linear stability limit; the measurement brackets it to ±resolution/2 and the
    // ×10-within-1e4-steps criterion moves it up by ≲ 1e-6 (growth ≥ e^{1.2e-3} per step needed).
    CheckRow d = with_reference(
        compare_row(name, q + "measured_vs_dense_eigen_solve", "s", measured,
                    dense.critical_time_step(), resolution, wall),
        CheckClass::independent_numerical,
        "2/omega_max of a dense eigen-solve (Eigen) of the stiffness assembled from closed-form "
        "Hertz-Mindlin / linear springs of the overlaps (verification/time_step_checks.cpp)");
    result.rows.push_back(d);
  }
  return result;
}

std::vector<CheckRow> stability_past_limit_check(const CheckOptions&) {
  const std::string name = "stability_past_limit";
  std::vector<CheckRow> rows;
  const std::int64_t steps = 5000; // ≈ 0.1–0.5 s per run here
  // Each case starts at rest from its equilibrium displaced by `perturbation` (the instability
  // criterion of time_step_threshold: 1e-3 of the mean overlap), and the guard's budget is the
  // energy that perturbation put in, E₀ − U_eq, with the ×10 of that criterion. Why not the
  // guard's default budget (the total energy E₀ at the first check, ×1e3): near a stable
  // equilibrium U ≥ U_eq, so a stable run's kinetic energy is bounded by E₀ − U_eq, not E₀; the
  // pre-stress energy U_eq of a Hertz packing cannot turn into kinetic energy. Past the limit on
  // a pre-stressed Hertz packing the unstable period-2 motion saturates instead of diverging:
  // its growth lowers the overlaps (transverse swing of the fastest, rotational–tangential
  // modes), k_n, k_t ∝ √δ fall and ω_max drops back to 2/Δt. Measured at 1.01×: the 1:5 crystal
  // settles with every overlap 4.5 % down (k −2.3 %, ω −1.1 %: the 1 % excess) and a peak kinetic
  // energy 2e-3 E₀ (1.5e3 × E₀ − U_eq); the random packing peaks at 7.6e-4 E₀ (1e3 × E₀ − U_eq).
  // The default budget (×1e3 of E₀) never sees that: the previous design (jitter of 1e-2 of the
  // overlap plus random velocities, E₀ − U_eq = 0.43 U_eq, overlaps swinging ±30 %) ran 5000
  // steps at 1.01× unstopped, its kinetic energy falling (friction) while the Hertz amplitude
  // dependence of ω hid the limit. With the perturbation's budget the criterion is the
  // physical one and the same as the threshold measurement's; for a zero-pre-stress lattice
  // (U_eq = 0) the budget equals the default one.
  struct Case {
    std::string label;
    State state; // the equilibrium
    Physics physics;
    ReferenceSprings springs;
    double perturbation; // displacement amplitude [m]
  };
  std::vector<Case> cases;
  {
    // Bonded FCC lattice with all four springs (rotations coupled by k_t, k_r, k_tw).
    CrystalSpec spec;
    spec.cells = 2;
    spec.overlap = 0.0;
    spec.bonded = true;
    spec.tangential_ratio = 0.8;
    spec.rolling_ratio = 0.2;
    spec.twisting_ratio = 0.12;
    Crystal c = make_crystal(spec);
    ReferenceSprings k;
    k.normal_stiffness = spec.normal_stiffness;
    k.tangential_stiffness = spec.tangential_ratio * spec.normal_stiffness;
    k.rolling_stiffness = spec.rolling_ratio * spec.normal_stiffness * spec.radius * spec.radius;
    k.twisting_stiffness = spec.twisting_ratio * spec.normal_stiffness * spec.radius * spec.radius;
    cases.push_back({"bonded_fcc_lattice", c.state, c.physics, k, 1e-9 * spec.radius});
  }
  {
    // Bidisperse (1:5) decorated cubic Hertz–Mindlin crystal with rotations.
    BinaryCrystal b = decorated_cubic_crystal(0.2, 2, 1e-3);
    const double amplitude = 1e-3 * mean_overlap(b.state);
    cases.push_back({"bidisperse_1_5_hertz_mindlin", b.state, b.physics, b.springs, amplitude});
  }
  {
    // Random polydisperse (1:3) Hertz–Mindlin packing with rotations.
    BinaryCrystal b = polydisperse_packing();
    const double amplitude = 1e-3 * mean_overlap(b.state);
    cases.push_back({"random_polydisperse_1_3", b.state, b.physics, b.springs, amplitude});
  }
  constexpr double growth = 10.0; // the ×10 of the instability criterion
  for (Case& cs : cases) {
    prepare(cs.state, cs.physics);
    const double equilibrium_energy = energy(cs.state, cs.physics).total();
    State perturbed = cs.state;
    perturb_positions(perturbed, cs.perturbation, 11);
    prepare(perturbed, cs.physics);
    const double budget = energy(perturbed, cs.physics).total() - equilibrium_energy;
    const double critical = dense_spectrum(perturbed, cs.springs).critical_time_step();
    for (const double factor : {1.01, 1.5}) {
      Physics ph = cs.physics;
      ph.time_step = factor * critical;
      const GuardedRun run = run_guarded(perturbed, ph, steps, 10, budget, growth);
      CheckRow r = guarded_stop_row(
          name, cs.label + ".dt_" + fmt("%.2f", factor) + "x_guarded_stop_step", run, steps);
      r.note += "; budget E0 - U_eq = " + fmt("%.3e", budget) + " J";
      rows.push_back(r);
    }
    // Below the limit the same guard (pre-check off, same budget) lets the run finish: velocity
    // Verlet conserves ½v² + ½ω²u²(1 − (ωΔt/2)²) per linear mode, so from rest the kinetic
    // energy never exceeds the perturbation's (the Hertz amplitude dependence at 1e-3 of the
    // overlap moves ω by ~1e-6, far inside the 5 % margin).
    Physics ph = cs.physics;
    ph.time_step = 0.95 * critical;
    const GuardedRun run = run_guarded(perturbed, ph, steps, 10, budget, growth);
    CheckRow r = compare_row(name, cs.label + ".dt_0.95x_steps_completed", "steps",
                             static_cast<double>(run.stop_step), static_cast<double>(steps), 0.0,
                             run.wall_s);
    r.pass = r.pass && !run.stopped && run.finite;
    r.note = run.stopped ? run.message : "";
    rows.push_back(r);
  }
  return rows;
}

} // namespace granwave::verification
