// Probes on Hertz–Mindlin crystals against the Bloch matrix and the FCC closed forms
// (verification_formulas §1c–d, §4, §6 items 5–6).
#include "verification/wave_checks.hpp"

#include "probes/analysis.hpp"
#include "probes/dynamic_probe.hpp"
#include "probes/probe_state.hpp"
#include "probes/static_probe.hpp"
#include "src/contact_law.hpp"
#include "src/integrator.hpp"
#include "src/stress.hpp"
#include "src/timestep.hpp"
#include "verification/emt_checks.hpp"
#include "verification/references.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>
#include <tuple>

namespace granwave::verification {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double pi = std::numbers::pi;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Glass, R = 0.5 mm (the EMT scene's material).
constexpr double young = 70.0e9, poisson = 0.2, density = 2500.0, radius = 0.5e-3;

} // namespace

WaveColumn make_wave_column(ColumnOrientation orientation, int cells, double overlap) {
  WaveColumn w;
  const double bond = (2.0 - overlap) * radius; // nearest-neighbour distance [m]
  const bool fcc = orientation != ColumnOrientation::sc_001;
  w.cube_edge = fcc ? std::sqrt(2.0) * bond : bond;
  const double a = w.cube_edge;
  Vec3 edge = Vec3::Constant(a);
  std::vector<Vec3> basis = {Vec3::Zero()};
  Mat3 rotation = Mat3::Identity(); // rows: the column axes in crystal coordinates
  int across_x = 3, across_y = 3;   // ≥ 3 neighbour-list cells across: the cell-list search
  int planes_per_cell = 1;
  switch (orientation) {
  case ColumnOrientation::fcc_001:
    basis = {Vec3(0, 0, 0), Vec3(0.5, 0.5, 0), Vec3(0.5, 0, 0.5), Vec3(0, 0.5, 0.5)};
    planes_per_cell = 2;
    break;
  case ColumnOrientation::fcc_110:
    // x = [1−10], y = [001], z = [110]: edges A/√2, A, A/√2, sites (0,0,0), (½,½,½), which map
    // to the FCC vectors (A/2)(1,−1,0), A(0,0,1), (A/2)(1,1,0) and (A/2)(1,0,1).
    edge = Vec3(bond, a, bond);
    basis = {Vec3(0, 0, 0), Vec3(0.5, 0.5, 0.5)};
    rotation << 1 / std::sqrt(2.0), -1 / std::sqrt(2.0), 0, 0, 0, 1, 1 / std::sqrt(2.0),
        1 / std::sqrt(2.0), 0;
    across_x = 4;
    planes_per_cell = 2;
    break;
  case ColumnOrientation::sc_001:
    break;
  }
  State& s = w.state;
  s.cell.h = Vec3(across_x * edge.x(), across_y * edge.y(), cells * edge.z()).asDiagonal();
  for (int x = 0; x < across_x; ++x)
    for (int y = 0; y < across_y; ++y)
      for (int z = 0; z < cells; ++z)
        for (const Vec3& b : basis)
          s.particles.add_sphere(edge.cwiseProduct(Vec3(x, y, z) + b + Vec3::Constant(0.25)),
                                 radius, density);
  s.neighbors.skin = 0.1 * radius;
  w.planes = planes_per_cell * cells;
  w.plane_spacing = edge.z() / planes_per_cell;

  const double g = shear_modulus(young, poisson);
  w.physics.law = compose_contact_law(
      HertzNormal{effective_young_modulus(young, poisson, young, poisson)},
      MindlinTangential{effective_shear_modulus(g, poisson, g, poisson), std::tan(0.5)},
      NoRolling{}, NoTwisting{});
  prepare(s, w.physics);
  w.physics.time_step = 0.2 * stiffness_time_step(s, w.physics.law);
  prepare(s, w.physics);

  // Springs from the closed forms at the crystal's overlap δ₀ = overlap·R, not from the core's
  // contacts (so the reference does not inherit the contact law under test): Hertz with
  // R* = R/2, a = √(R*δ₀), k_n = 2E*a, F₀ = (4/3)E*√R* δ₀^{3/2}; Mindlin k_t = 8G*a; lever
  // ℓ = R − δ₀/2.
  LatticeSprings springs;
  {
    const double e_star = effective_young_modulus(young, poisson, young, poisson);
    const double g_star = effective_shear_modulus(g, poisson, g, poisson);
    const double delta0 = overlap * radius, r_star = 0.5 * radius;
    const double contact_radius = std::sqrt(r_star * delta0);
    springs.normal_stiffness = 2.0 * e_star * contact_radius;
    springs.tangential_stiffness = 8.0 * g_star * contact_radius;
    springs.normal_force = 4.0 / 3.0 * e_star * std::sqrt(r_star) * std::pow(delta0, 1.5);
    springs.lever_arm = radius - 0.5 * delta0;
  }
  const double m = s.particles.mass[0], inertia = s.particles.inertia[0];
  w.lattice =
      fcc ? fcc_lattice(a, m, inertia, springs) : simple_cubic_lattice(a, m, inertia, springs);
  for (Vec3& d : w.lattice.half_neighbors)
    d = rotation * d;
  return w;
}

double acoustic_branch_frequency(const SphereLattice& lattice, double wavenumber, int axis) {
  const BlochModes m = bloch_modes(lattice, wavenumber * Vec3::UnitZ());
  for (int b = 0; b < 6; ++b) {
    const auto u = m.amplitude.col(b);
    if (std::norm(u(axis)) > 0.5 * u.head(3).squaredNorm()) return m.frequency[b];
  }
  return -1.0;
}

namespace {

const char* orientation_label(ColumnOrientation o) {
  switch (o) {
  case ColumnOrientation::fcc_001:
    return "fcc_001";
  case ColumnOrientation::fcc_110:
    return "fcc_110";
  case ColumnOrientation::sc_001:
    return "sc_001";
  }
  return "";
}

// Highest Bloch frequency along z up to the plane zone boundary π/s, rotations included.
double top_frequency(const WaveColumn& c) {
  double top = 0.0;
  for (int k = 0; k <= 40; ++k)
    top = std::max(
        top, bloch_modes(c.lattice, k * pi / (40 * c.plane_spacing) * Vec3::UnitZ()).frequency[5]);
  return top;
}

// The acoustic branch of S(k, ω) from an impulse along `axis` (2: P, 0: S along x) through the
// shipped probe pipeline (probes/probe_state.hpp: run_dynamic_probe with a probe case of the
// column, then its spectral analysis with `spectral`, the settings every probe case gets by
// default), against the Bloch branch at the same k seen through velocity Verlet,
// ω̃ = (2/Δt) arcsin(ωΔt/2) (§1a).
struct Ridge {
  std::vector<double> wavenumber, fitted, bloch; // acoustic points: [1/m], [rad/s], [rad/s]
  std::vector<double> time;                      // sample times of the record [s]
  double sample_interval = 0.0;                  // [s]
  double bin = 0.0;                              // 2π/T of the record [rad/s]
  int modes = 0;                                 // k probed
  double wall_s = 0.0;
  long contacts_changed = 0;
};

// `sample_every_step`: the record is sampled at every step and lasts the nearest whole number
// of steps to `record_time`, so that T hits a whole number of periods to within Δt (default:
// sampled just above the highest branch).
Ridge measure_ridge(const WaveColumn& c, int axis, probes::ColumnBoundary boundary,
                    double record_time, int max_mode,
                    const probes::SpectralAnalysisSettings& spectral,
                    bool sample_every_step = false) {
  const auto start = Clock::now();
  const double dt = c.physics.time_step;
  probes::DynamicProbeCase dp;
  dp.name = "ridge";
  dp.copies = 1; // the column is the crystal itself
  dp.shape = probes::SignalShape::impulse;
  dp.polarisation = axis == 2 ? probes::Polarisation::P : probes::Polarisation::S;
  dp.amplitude = 1e-2;
  dp.analyses = {probes::Analysis::dispersion};
  // The run lasts ⌊duration/Δt⌋ steps: half a step above the nearest whole number.
  dp.duration = (static_cast<double>(std::llround(record_time / dt)) + 0.5) * dt;
  // Sampling above the highest branch (rotations included): no line aliases onto the ridge.
  dp.max_frequency = sample_every_step ? 0.5 / dt : top_frequency(c) / (2 * pi);
  dp.max_mode = max_mode;
  dp.layer_width = c.plane_spacing;
  dp.spectral_boundary = boundary;
  const probes::DynamicProbeContext context{0.0, 0.0, nullptr, 2.0 * radius, spectral};
  const probes::DynamicProbeOutcome o =
      probes::run_dynamic_probe(c.state, c.physics, dp, context, "verify", {});
  const probes::FrequencyDomainResult& f = *o.frequency_domain;
  Ridge r;
  r.time = f.sample_times;
  r.sample_interval = f.sample_interval;
  r.bin = f.record_bin;
  r.modes = max_mode;
  for (std::size_t n = 0; n < f.dispersion.wavenumber.size(); ++n) {
    const double k = f.dispersion.wavenumber[n];
    r.wavenumber.push_back(k);
    r.fitted.push_back(f.dispersion.frequency[n]);
    r.bloch.push_back(verlet_observed_frequency(acoustic_branch_frequency(c.lattice, k, axis), dt));
  }
  r.contacts_changed = o.contacts_changed;
  r.wall_s = seconds_since(start);
  return r;
}

// Relative error ω_fit/ω̃ − 1 that the shipped analysis makes on an exact line cos(ω̃ t) at
// k_n sampled at the ridge's times: its window bias alone.
double pure_line_bias(const Ridge& r, std::size_t n,
                      const probes::SpectralAnalysisSettings& spectral) {
  probes::ModeRecords records;
  records.wavenumber = {r.wavenumber[n]};
  records.sample_interval = r.sample_interval;
  for (int a = 0; a < 3; ++a)
    records.velocity[a].assign(1, std::vector<std::complex<double>>(r.time.size()));
  for (std::size_t j = 0; j < r.time.size(); ++j)
    records.velocity[2][0][j] = std::cos(r.bloch[n] * r.time[j]);
  const probes::FrequencyDomainResult f =
      probes::analyse_spatial_modes(records, 2, 2.0 * radius, {}, spectral);
  return f.dispersion.frequency.at(0) / r.bloch[n] - 1.0;
}

// ω at which the longitudinal branch reaches the plane zone boundary: the unit of record times.
double zone_boundary_frequency(const WaveColumn& c, int axis) {
  return acoustic_branch_frequency(c.lattice, pi / c.plane_spacing, axis);
}

} // namespace

CheckResult lattice_spectrum_check(const CheckOptions& options) {
  const std::string name = "lattice_spectrum";
  CheckResult result;
  const double overlap = 1e-3; // δ₀/R: glass at ≈ 0.8 MPa (F₀ = √2 R² P, §1d)
  struct Branch {
    ColumnOrientation orientation;
    int axis;
    const char* label;
  };
  // S polarisation is along x, as in every probe case (T2 of [110], along y, is not probed).
  const std::vector<Branch> branches = {
      {ColumnOrientation::fcc_001, 2, "L"}, {ColumnOrientation::fcc_001, 0, "T"},
      {ColumnOrientation::fcc_110, 2, "L"}, {ColumnOrientation::fcc_110, 0, "T1_1-10"},
      {ColumnOrientation::sc_001, 2, "L"},  {ColumnOrientation::sc_001, 0, "T"}};
  const int planes = options.quick ? 32 : 96;
  for (const Branch& b : branches) {
    const int per_cell = b.orientation == ColumnOrientation::sc_001 ? 1 : 2;
    const WaveColumn c = make_wave_column(b.orientation, planes / per_cell, overlap);
    // Record of 400/ω_L(π/s) (full: 800): the lowest line completes ≥ 3.5 periods.
    const double record = (options.quick ? 400.0 : 800.0) / zone_boundary_frequency(c, 2);
    const int modes = planes / 4;
    const Ridge r =
        measure_ridge(c, b.axis, probes::ColumnBoundary::periodic, record, modes, options.spectral);
    // Error per point in units of the bound of issue 13: 0.1 record bin or 1e-3 relative,
    // whichever is larger.
    double worst = 0.0, worst_rel = 0.0, worst_bins = 0.0;
    for (std::size_t n = 0; n < r.fitted.size(); ++n) {
      const double error = std::abs(r.fitted[n] - r.bloch[n]);
      worst = std::max(worst, error / std::max(0.1 * r.bin, 1e-3 * r.bloch[n]));
      worst_rel = std::max(worst_rel, error / r.bloch[n]);
      worst_bins = std::max(worst_bins, error / r.bin);
    }
    const std::string q = std::string(orientation_label(b.orientation)) + "." + b.label + ".";
    // The first half of the zone, n = 1 … planes/4 (k ≤ π/2s, as the probes' own test): the
    // periodic ring's normal modes are exactly these plane waves, so each v_k holds one line
    // of the branch and the lines of the modes it couples to, which the branch analysis tells
    // apart by continuity and polarisation.
    CheckRow row =
        band_row(name, q + "acoustic_branch_error_vs_bound", "-", worst, 0.0, 1.0, r.wall_s);
    char note[200];
    std::snprintf(
        note, sizeof note,
        "%zu of %d wavenumbers on the branch, bin %.4g rad/s, max error %.3g bins, %.3g relative",
        r.fitted.size(), modes, r.bin, worst_bins, worst_rel);
    row.note = note;
    result.rows.push_back(row);
    // No rolling or twisting springs here: the acoustic branch is the lowest line of its
    // polarisation at every k of the first half zone and must be followed all the way.
    result.rows.push_back(band_row(name, q + "acoustic_branch_coverage", "-",
                                   static_cast<double>(r.fitted.size()) / modes, 1.0, 1.0,
                                   r.wall_s));
    result.rows.push_back(band_row(name, q + "contacts_changed", "-",
                                   static_cast<double>(r.contacts_changed), 0.0, 0.0, r.wall_s));
  }

  // Record length (periodic FCC [001] column of 32 planes, L, the lowest line k₁ = 2π/(32 s)).
  // v_k(t) of a real field holds the line at +ω₀ and its mirror at −ω₀; the impulse starts a
  // standing wave, v_k ∝ cos ω₀t, with equal amplitudes. With the Hann window w(t) on [0, T],
  // ṽ(ω) = ½[W(ω − ω₀) + W(ω + ω₀)], W(Ω) = e^{iΩT/2} H(Ω), H(Ω) = (T/2) sinc(ΩT/2)/(1 −
  // (ΩT/2π)²), and the folded S = |ṽ(ω)|² + |ṽ(−ω)|² = ½[H(x)² + 2H(x)H(x + D) cos ω₀T + …]
  // at x = ω − ω₀, D = 2ω₀. For DT ≫ 2π, H(Ω) ≈ −4π² sin(ΩT/2)/(Ω³T²): the mirror's tail
  // oscillates on the bin scale, so across the line it is ∝ sin(xT/2 + ω₀T)/(D³T²), whose odd
  // part H(x) sin(xT/2) cos ω₀T moves the centre. Against the main lobe (T²/8) h(xT)², the shift
  // is δω ∝ cos²(ω₀T)/(D³T⁴), i.e. δω/ω₀ = −C cos²(ω₀T)/(ω₀T)⁴: order −4 in T, modulated by
  // cos²(ω₀T). (Taking the envelope's slope ∝ (DT)⁻³/D instead of the oscillation's gives
  // T⁻⁵, the order expected before. At arbitrary T the cos² factor and the line's place
  // between bins scatter the error: T = 200 and 400/ω_L(π/s) gave 2.0e-4 and 5.4e-7 on the
  // lowest line, and the maximum over lines then used was set by the L lines the band cut
  // truncated near the zone boundary, 4.2e-4 and 9.2e-5: the −3.1 and −2.2 observed.)
  // Records of m whole periods of the line (sampled every step: T within Δt of m periods) put
  // cos²(ω₀T) = 1 and the line on a bin, so the window is symmetric about it; the next term of
  // the tail, (D + x)⁻³ = D⁻³(1 − 3x/D + 6x²/D² …), moves the centre at relative O(1/m²):
  // C(m) = C∞(1 + a/m² …). An exact cosine through the same analysis gives C = 90.5, 88.6,
  // 87.6, 85.0 at m = 3, 4, 6, 8, a least-squares slope of −4.06. The lines of
  // higher k are farther from their mirrors (error ∝ (ω_n T)⁻⁴) and carry, on top, the fit
  // window's offset from a line between padded bins (≲ 1/16 bin, ~1e-6 relative, order −1):
  // they are left to the ridge rows above.
  {
    const WaveColumn c = make_wave_column(ColumnOrientation::fcc_001, 16, overlap);
    const double lowest = 2 * pi / (c.planes * c.plane_spacing);
    const double period = 2 * pi /
                          verlet_observed_frequency(acoustic_branch_frequency(c.lattice, lowest, 2),
                                                    c.physics.time_step);
    ConvergenceStudy study{name + ".fcc_001.L.record_length", "record_length_s", -4.0, {}};
    // From 3 periods (the line 3 bins above DC, 1 bin above the fit's lower end) to 8.
    // Four levels in quick mode too (a work–precision line needs them): ~60 CPU s.
    const std::vector<int> periods = {3, 4, 6, 8};
    for (const int m : periods) {
      Ridge r;
      const LevelCost cost = time_level([&] {
        r = measure_ridge(c, 2, probes::ColumnBoundary::periodic, m * period, 1, options.spectral,
                          true);
      });
      const double error = r.fitted.empty() ? 1.0 : r.fitted[0] / r.bloch[0] - 1.0;
      const double bias = r.fitted.empty() ? 0.0 : pure_line_bias(r, 0, options.spectral);
      study.points.push_back(
          {m * period, std::abs(error), cost.wall_s, cost.cpu_s, cost.repetitions});
      // The simulated line against the window bias of an exact line cos(ω̃t) at the Bloch
      // frequency: they differ by 0.4, 0.6, 1.7 and 4 % at m = 3, 4, 6, 8. A tenth of the
      // impulse leaves 0.3 and 0.2 % at m = 6, 8, so the growing part is the Hertz amplitude
      // dependence of ω (≈ 5e-7 relative at this impulse, ∝ A², against a bias ∝ m⁻⁴); the
      // rest is the line's phase at t = 0 (the impulse lasts two steps). 10 %.
      CheckRow row = compare_row(name,
                                 "fcc_001.L.record_" + std::to_string(m) +
                                     "_periods.lowest_line_error_vs_window_bias",
                                 "-", error, bias, 0.1, r.wall_s);
      char note[96];
      std::snprintf(note, sizeof note, "T = %.4g s, line at %.4f bins", m * period,
                    r.bloch[0] / r.bin);
      row.note = note;
      result.rows.push_back(row);
    }
    // −4 − O(1/m²): −4.06 over these levels for the exact line, the DEM's shift adds ≤ 0.04
    // (4 % at the longest record); ±0.2.
    result.rows.push_back(band_row(name, "fcc_001.L.record_length_order", "-",
                                   study.observed_order(), -4.2, -3.8, 0.0));
    result.studies.push_back(study);
  }

  // The held column (SCIENCE §6's time-domain boundary) is not verified here: its free part is a
  // fixed–fixed chain whose standing modes are not the probed plane waves, so every v_k holds
  // several lines (j = 2n and 2n ± 1 of the chain's jπ/((P − 1)s)) and at P = 32 the branch
  // analysis starts on the wrong one (measured: 57 % off, the fundamental j = 1). The periodic
  // column is the spectral default for that reason (probes/README.md); the held column's bias
  // is kept visible by test_dynamic_probe's ImpulseSpectrumHeld.
  return result;
}

// FCC elastic constants from the static probe (probes/static_probe.hpp) on the periodic
// Hertz–Mindlin crystal: ±ξ central differences of the relaxed Love–Weber stress change.
// One 108-sphere crystal: the same in quick and full mode.
std::vector<CheckRow> fcc_elastic_constants_check(const CheckOptions&) {
  const std::string name = "fcc_elastic_constants";
  std::vector<CheckRow> rows;
  const auto start = Clock::now();
  const double overlap = 1e-3;
  const WaveColumn c = make_wave_column(ColumnOrientation::fcc_001, 3, overlap);
  const LatticeSprings& k = c.lattice.springs;
  const CubicElasticConstants closed =
      fcc_elastic_constants(k.normal_stiffness, k.tangential_stiffness, c.cube_edge);
  // Relaxed until both the unbalanced force and the unbalanced torque (probes::relax) are below
  // 1e-9. The crystal's net forces vanish by inversion symmetry before and after an affine
  // increment, so only the torque criterion can tell whether the spins still have to move. They
  // need not: the probe turns the spins with the increment's rotation, the contacts see the
  // symmetric ε, and the tangential torques Σ_c ℓ k_t d n × (εn), i-component e_ijk ε_kl Σ n_j n_l,
  // vanish for the cubic fabric Σ n n ∝ I: the relaxations stop at once (the note gives the
  // steps), and the row below fails if one does not converge.
  probes::RelaxSettings relax;
  relax.unbalanced_force = 1e-9;
  relax.max_steps = 20000;
  State control_state = c.state;
  const probes::RelaxOutcome control_relax = probes::relax(control_state, c.physics, relax);
  const Mat3 control = love_weber_stress(control_state);
  // ξ = 1e-6: the overlaps change by ≤ ξ r/δ₀ = 2e-3 of themselves; the central difference
  // leaves O((ξ r/δ₀)²) of the Hertz curvature.
  const double xi = 1e-6;
  int unconverged = control_relax.converged ? 0 : 1;
  std::int64_t most_steps = control_relax.steps;
  const auto central = [&](probes::StrainMode mode, int a, int b) {
    const probes::StaticProbeResult plus =
        probes::static_probe(c.state, c.physics, mode, xi, relax, control);
    const probes::StaticProbeResult minus =
        probes::static_probe(c.state, c.physics, mode, -xi, relax, control);
    for (const probes::RelaxOutcome& o : {plus.relaxation, minus.relaxation}) {
      unconverged += o.converged ? 0 : 1;
      most_steps = std::max(most_steps, o.steps);
    }
    const double factor = mode == probes::StrainMode::axial_zz ? 1.0 : 0.5;
    return factor * (plus.relaxed_stress_change(a, b) - minus.relaxed_stress_change(a, b)) /
           (plus.strain - minus.strain);
  };
  const double c11 = central(probes::StrainMode::axial_zz, 2, 2);
  const double c12 = central(probes::StrainMode::axial_zz, 0, 0);
  const double c44 = central(probes::StrainMode::shear_xz, 0, 2);
  const double wall = seconds_since(start);

  // The closed forms leave out the pre-stress terms of affine_moduli.md (geometric term of F_n,
  // F ⊗ Δd, −σ tr ε; stored F_s = 0 in the crystal), each a sum of F_n ℓ n_i n_j n_k n_l-type
  // fabric terms bounded by (1/V) Σ F_n ℓ = 3P in any component: |ΔC| ≤ 9P. For Hertz
  // P/C₁₁ = 2F₀/(r(k_n + k_t)) = 0.35 δ₀/R, P/C₄₄ = 0.71 δ₀/R, and P/C₁₂ = 4F₀/(r(k_n − k_t))
  // = 12 δ₀/R (C₁₂ ∝ k_n − k_t is small for ν = 0.2).
  const double pressure = measure(c.state).mean_stress;
  const auto tol = [&](double reference) { return 9.0 * pressure / std::abs(reference); };
  rows.push_back(compare_row(name, "C11", "Pa", c11, closed.c11, tol(closed.c11), wall));
  rows.push_back(compare_row(name, "C12", "Pa", c12, closed.c12, tol(closed.c12), wall));
  rows.push_back(compare_row(name, "C44", "Pa", c44, closed.c44, tol(closed.c44), wall));
  // Axial increments of a Bravais lattice leave every particle balanced (inversion symmetry),
  // so relaxed = affine, and the affine moduli with every first-order pre-stress term
  // (affine_moduli.md) are exact: the remainder is the central difference, O((ξ r/δ₀)²/24)
  // ≈ 2e-7 at most, and rounding. Measured 4.5e-8 (C11) and 1.1e-8 (C12), quick = full (the same
  // crystal); tolerances 4e-7 and 1e-7 (margins 8.9 and 9.2; C11's also covers the bound).
  CheckRow converged =
      band_row(name, "relaxations_not_converged", "-", unconverged, 0.0, 0.0, wall);
  converged.note = "7 relaxations to force and torque ratios < 1e-9, at most " +
                   std::to_string(most_steps) + " steps";
  rows.push_back(converged);
  const ModuliMatrix full = affine_moduli_from_contacts(c.state, c.physics.law, true);
  rows.push_back(
      compare_row(name, "C11_vs_contact_sum_with_prestress", "Pa", c11, full(8, 2), 4e-7, wall));
  rows.push_back(
      compare_row(name, "C12_vs_contact_sum_with_prestress", "Pa", c12, full(0, 2), 1e-7, wall));
  return rows;
}

// Time of flight (probes' peak-to-peak analysis) of low-frequency cosine P and S pulses along
// [001] in a held FCC column of 162 planes (quick: 82) against the Bloch long-wavelength speeds.
std::vector<CheckRow> time_of_flight_check(const CheckOptions& options) {
  const std::string name = "time_of_flight";
  std::vector<CheckRow> rows;
  const WaveColumn c = make_wave_column(ColumnOrientation::fcc_001, options.quick ? 41 : 81, 1e-3);
  // Receivers up to `far` planes (before the echo of the held far end), the fit over the far
  // half, the first `skip` planes left out; quick: half the bar at twice the frequency.
  const int far = options.quick ? 55 : 110, skip = options.quick ? 15 : 30;
  const double fraction = options.quick ? 0.08 : 0.04;
  const double s = c.plane_spacing, dt = c.physics.time_step;
  const Eigen::Vector3d speeds = long_wavelength_speeds(c.lattice, Vec3::UnitZ());
  for (const auto& [axis, label, speed] :
       {std::tuple<int, const char*, double>{2, "c_L", speeds[2]},
        std::tuple<int, const char*, double>{0, "c_T", speeds[0]}}) {
    const auto start = Clock::now();
    probes::DynamicProbeSettings set;
    // ω = 0.04 (quick 0.08) × the branch's zone-boundary frequency: a wavelength of ≈ 80 (40)
    // planes, whose dispersion ω/k = c(1 − (ks)²/24 …) slows the pulse by ≈ 0.04 % (0.2 %).
    const double omega = fraction * acoustic_branch_frequency(c.lattice, pi / s, axis);
    set.signal = {probes::SignalShape::cosine, 1e-2 * probes::mean_overlap(c.state),
                  omega / (2 * pi), Vec3::Unit(axis)};
    set.layer_width = s;
    set.max_frequency = 4.0 * set.signal.frequency;
    set.steps = static_cast<std::int64_t>((far * s / speed + 1.5 / set.signal.frequency) / dt);
    const probes::DynamicProbeResult res = probes::dynamic_probe(c.state, c.physics, set);
    std::vector<std::vector<double>> receivers;
    std::vector<double> distances;
    for (int l = 1; l <= far; ++l) {
      receivers.push_back(res.layers.series(static_cast<std::size_t>(l), axis));
      distances.push_back(l * s);
    }
    const auto points = probes::travel_velocities(res.layers.series(0, axis), receivers, distances,
                                                  res.sample_interval, skip * s);
    // v from the least-squares line t_a = L/v + t₀ over the far half of the receivers: t₀
    // absorbs the near-source delay of the peak pick.
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    const std::size_t half = points.size() / 2;
    for (std::size_t i = half; i < points.size(); ++i) {
      sx += points[i].distance, sy += points[i].travel_time;
      sxx += points[i].distance * points[i].distance;
      sxy += points[i].distance * points[i].travel_time;
    }
    const double nn = static_cast<double>(points.size() - half);
    const double velocity = points.size() > 10 ? (nn * sxx - sx * sx) / (nn * sxy - sx * sy) : 0.0;
    const double wall = seconds_since(start);
    // 5 × the dispersion slow-down (quick 0.2 %: 1e-2) and 3 × it (full 0.04 %: 1.2e-3), the
    // rest the peak pick's drift as the pulse spreads. Measured here: quick 1.05e-3 (c_L) and
    // 3.6e-3 (c_T), margins 9.5 and 2.8; full 1.35e-4 and 5.3e-4, margins 8.9 and 2.3.
    const double tolerance = options.quick ? 1e-2 : 1.2e-3;
    CheckRow row =
        compare_row(name, std::string("fcc_001.") + label, "m/s", velocity, speed, tolerance, wall);
    row.note = std::to_string(points.size()) + " receivers";
    rows.push_back(row);
    rows.push_back(band_row(name, std::string("fcc_001.") + label + ".contacts_changed", "-",
                            static_cast<double>(res.contacts_opened + res.contacts_closed), 0.0,
                            0.0, wall));
  }
  return rows;
}

} // namespace granwave::verification
