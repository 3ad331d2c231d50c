// Dynamic probe on Hertz–Mindlin FCC crystals (verification PackingSpec): the column keeps
// every contact with its history (same stress, same force on every copy of a particle), the
// undriven column stays at rest, a low-frequency cosine P wave along [001] travels at the
// plane-chain speed c_L = (a/2)√(2(k_n + k_t − f0/r)/m) (4 bonds to each neighbouring plane
// at 45°; f0/r the pre-force term of the tilting bonds; equal to the Bloch long-wavelength
// limit of verification_formulas §1c), and the impulse spectra S_l, S_t of the periodic column
// follow the Bloch branches over the first half of the zone.
#include "probes/analysis.hpp"
#include "probes/dynamic_probe.hpp"
#include "src/contact_law.hpp"
#include "src/integrator.hpp"
#include "src/stress.hpp"
#include "src/timestep.hpp"
#include "verification/collision_checks.hpp"
#include "verification/lattice.hpp"
#include "verification/references.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <omp.h>
#include <string>
#include <vector>

namespace granwave::probes {
namespace {

namespace ref = verification;

// Forces are bit-identical for any thread count; one thread avoids OpenMP barriers, which cost
// more than these small columns' work on a shared, loaded machine.
class Threads : public ::testing::Environment {
public:
  void SetUp() override { omp_set_num_threads(1); }
};
const auto* const threads = ::testing::AddGlobalTestEnvironment(new Threads);

struct Crystal {
  State state;
  Physics physics;
};

Crystal crystal(double jitter, double spread, double speed, int cells = 2) {
  ref::PackingSpec spec;
  spec.cells = cells;
  spec.jitter = jitter;
  spec.spread = spread;
  spec.speed = speed;
  spec.spin = speed / spec.radius;
  Crystal c;
  c.state = ref::make_fcc_packing(spec);
  const double e = 70.0e9, nu = 0.2;
  const double g = ref::shear_modulus(e, nu);
  c.physics.law = compose_contact_law(
      HertzNormal{ref::effective_young_modulus(e, nu, e, nu)},
      MindlinTangential{ref::effective_shear_modulus(g, nu, g, nu), std::tan(0.36)}, NoRolling{},
      NoTwisting{});
  prepare(c.state, c.physics);
  c.physics.time_step = 0.2 * stiffness_time_step(c.state, c.physics.law);
  prepare(c.state, c.physics);
  return c;
}

TEST(Column, KeepsEveryContactAndItsHistory) {
  Crystal c = crystal(5e-4, 0.5, 0.2);
  StabilityGuard guard;
  run_steps(c.state, c.physics, 50, guard); // shear histories build up
  const int copies = 3;
  const State col = build_column(c.state, c.physics, copies);
  const std::size_t n = c.state.particles.size();
  ASSERT_EQ(col.particles.size(), copies * n);
  EXPECT_EQ(measure(col).contacts, copies * measure(c.state).contacts);
  const Mat3 s_rv = love_weber_stress(c.state), s_col = love_weber_stress(col);
  EXPECT_LT((s_col - s_rv).norm(), 1e-10 * s_rv.norm());
  double fmax = 0.0;
  for (const Vec3& f : c.state.particles.force)
    fmax = std::max(fmax, f.norm());
  // The column is in its own spatial order: copy k of RV sphere i has id k·n + id_i.
  std::vector<std::size_t> rv_index(n);
  for (std::size_t i = 0; i < n; ++i)
    rv_index[static_cast<std::size_t>(c.state.particles.id[i])] = i;
  std::vector<bool> seen(copies * n, false);
  for (std::size_t q = 0; q < col.particles.size(); ++q) {
    const auto id = static_cast<std::size_t>(col.particles.id[q]);
    ASSERT_LT(id, seen.size());
    EXPECT_FALSE(seen[id]) << q;
    seen[id] = true;
    const std::size_t i = rv_index[id % n];
    EXPECT_LT((col.particles.force[q] - c.state.particles.force[i]).norm(), 1e-9 * fmax) << q;
    EXPECT_LT((col.particles.torque[q] - c.state.particles.torque[i]).norm(),
              1e-9 * fmax * c.state.particles.radius[i])
        << q;
  }
  EXPECT_THROW(build_column(c.state, c.physics, 0), std::invalid_argument);
}

struct ColumnSetup {
  Crystal rv;
  State column;
  double a = 0.0; // conventional cube edge [m]
};

// 3³ conventional cells per RV (108 spheres, 6 planes along z): wide enough in x, y for the
// cell-list neighbour search (2 cells would fall back to the all-images search).
ColumnSetup fcc_column(int copies) {
  ColumnSetup s;
  s.rv = crystal(0.0, 0.0, 0.0, 3); // perfect crystal: forces balance by symmetry
  s.a = s.rv.state.cell.h(0, 0) / 3.0;
  s.column = build_column(s.rv.state, s.rv.physics, copies);
  return s;
}

// A cosine of 1e-2 of the mean overlap at 0.02 of the step frequency, 600 steps, layers of half
// the lattice spacing.
DynamicProbeSettings small_cosine(const ColumnSetup& s) {
  DynamicProbeSettings set;
  set.signal = {SignalShape::cosine, 1e-2 * mean_overlap(s.column), 0.0, Vec3::UnitZ()};
  set.signal.frequency = 0.02 / s.rv.physics.time_step;
  set.steps = 600;
  set.layer_width = 0.5 * s.a;
  return set;
}

TEST(DynamicProbe, UndrivenColumnStaysAtRest) {
  ColumnSetup s = fcc_column(4);
  DynamicProbeSettings set = small_cosine(s);
  const DynamicProbeResult driven = dynamic_probe(s.column, s.rv.physics, set);
  set.signal.amplitude = 0.0;
  const DynamicProbeResult control = dynamic_probe(s.column, s.rv.physics, set);
  double vmax = 0.0;
  for (const auto& sample : control.layers.samples)
    for (const Vec3& v : sample)
      vmax = std::max(vmax, v.norm());
  EXPECT_GT(driven.max_source_speed, 0.0);
  EXPECT_LT(vmax, 1e-2 * driven.max_source_speed); // SCIENCE §6
  EXPECT_LT(vmax, 1e-9 * driven.max_source_speed); // a perfect crystal: round-off only
  EXPECT_EQ(driven.contacts_opened + driven.contacts_closed, 0);
  set.signal.frequency = 0.6 / s.rv.physics.time_step;
  set.signal.amplitude = 1.0;
  EXPECT_THROW(dynamic_probe(s.column, s.rv.physics, set), std::invalid_argument); // > Nyquist
}

// Progress lines leave the run unchanged: the same samples bit for bit, one line per check
// when the interval is zero (steps 100, …, 500 of 600; the end is the caller's own line).
TEST(DynamicProbe, ProgressLinesLeaveTheRunUnchanged) {
  ColumnSetup s = fcc_column(4);
  DynamicProbeSettings set = small_cosine(s);
  const DynamicProbeResult quiet = dynamic_probe(s.column, s.rv.physics, set);
  std::vector<std::string> lines;
  set.progress = [&](const std::string& l) { lines.push_back(l); };
  set.progress_name = "fcc";
  set.progress_interval = 0.0;
  set.progress_check_steps = 100;
  const DynamicProbeResult told = dynamic_probe(s.column, s.rv.physics, set);
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines.front().rfind("fcc: step 100/600 (16.7 %), t ", 0), 0u) << lines.front();
  EXPECT_EQ(lines.back().rfind("fcc: step 500/600 (83.3 %), t ", 0), 0u) << lines.back();
  ASSERT_EQ(quiet.layers.samples.size(), told.layers.samples.size());
  for (std::size_t i = 0; i < quiet.layers.samples.size(); ++i)
    for (std::size_t l = 0; l < quiet.layers.samples[i].size(); ++l)
      EXPECT_EQ(quiet.layers.samples[i][l], told.layers.samples[i][l]) << i << " " << l;
}

TEST(DynamicProbe, CosineTimeOfFlightMatchesPlaneChainSpeed) {
  const int copies = 27; // 162 planes along z
  ColumnSetup s = fcc_column(copies);
  const State& col = s.column;
  // Plane-chain stiffness from the contacts as evaluated (all equal in the perfect crystal).
  double kn = 0.0, kt = 0.0, f0 = 0.0, r = 0.0;
  long count = 0;
  const ContactElastic elastic = contact_elastic(col, s.rv.physics.law);
  for (std::size_t c = 0; c < col.contacts.size(); ++c)
    if (col.contacts.touching(c)) {
      kn += elastic.normal_stiffness[c];
      kt += elastic.tangential_stiffness[c];
      f0 += col.contacts.normal_force[c];
      r += contact_branch(col, c).norm();
      ++count;
    }
  kn /= count, kt /= count, f0 /= count, r /= count;
  const double m = col.particles.mass[0];
  const double spacing = 0.5 * s.a;
  const double K = 2.0 * (kn + kt - f0 / r);
  const double c_l = spacing * std::sqrt(K / m);
  const double omega_max = 2.0 * std::sqrt(K / m); // chain zone-boundary frequency
  const double dt = s.rv.physics.time_step;

  DynamicProbeSettings set;
  const double omega = 0.04 * omega_max; // λ ≈ 2π/(0.02) … ≈ 78 planes
  set.signal = {SignalShape::cosine, 1e-2 * mean_overlap(col), omega / (2 * std::numbers::pi),
                Vec3::UnitZ()};
  set.layer_width = spacing;
  set.max_frequency = 4.0 * set.signal.frequency;
  const double travel = 110 * spacing; // receivers up to 110 planes, before the far-end echo
  set.steps = static_cast<std::int64_t>((travel / c_l + 1.5 / set.signal.frequency) / dt);
  const DynamicProbeResult res = dynamic_probe(col, s.rv.physics, set);
  std::vector<std::vector<double>> receivers;
  std::vector<double> distances;
  for (std::size_t l = 1; l <= 110; ++l) {
    receivers.push_back(res.layers.series(l, 2));
    distances.push_back(static_cast<double>(l) * spacing);
  }
  const auto points = travel_velocities(res.layers.series(0, 2), receivers, distances,
                                        res.sample_interval, 30 * spacing);
  ASSERT_GT(points.size(), 50u);
  // v(L) from a least-squares line t_a = L/v + t0 over the far half: removes the near-source
  // delay, leaves dispersion (ω = 0.04 ω_max: (ω/ω_max)²/... ≪ 1 %).
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const std::size_t half = points.size() / 2;
  for (std::size_t i = half; i < points.size(); ++i) {
    sx += points[i].distance, sy += points[i].travel_time;
    sxx += points[i].distance * points[i].distance,
        sxy += points[i].distance * points[i].travel_time;
  }
  const double nn = static_cast<double>(points.size() - half);
  const double slope = (nn * sxy - sx * sy) / (nn * sxx - sx * sx);
  const double v_fit = 1.0 / slope;
  const double v_far = points.back().velocity;
  std::printf(
      "c_L %.2f m/s, time of flight: slope %.2f (%.3f %%), L/t_a at %.0f planes %.2f (%.3f %%), "
      "%zu particles, %lld steps, sample every %lld\n",
      c_l, v_fit, 100 * (v_fit / c_l - 1), points.back().distance / spacing, v_far,
      100 * (v_far / c_l - 1), res.particles, static_cast<long long>(set.steps),
      static_cast<long long>(res.sample_every));
  EXPECT_NEAR(v_fit / c_l, 1.0, 1e-2);
  EXPECT_NEAR(v_far / c_l, 1.0, 2e-2);
  EXPECT_EQ(res.contacts_opened + res.contacts_closed, 0);
}

} // namespace
} // namespace granwave::probes

namespace granwave::probes {
namespace {

// The column as a Bravais lattice for the Bloch matrix of verification_formulas §1c: springs of
// the contacts as evaluated (all equal in the perfect crystal), lever ℓ = |d|/2 = R − δ/2 and
// the pre-force F₀ (geometric stiffness −F₀/r (I − nn)).
ref::SphereLattice column_lattice(const ColumnSetup& s) {
  const State& col = s.column;
  ref::LatticeSprings springs;
  long count = 0;
  const ContactElastic elastic = contact_elastic(col, s.rv.physics.law);
  for (std::size_t c = 0; c < col.contacts.size(); ++c)
    if (col.contacts.touching(c)) {
      springs.normal_stiffness += elastic.normal_stiffness[c];
      springs.tangential_stiffness += elastic.tangential_stiffness[c];
      springs.normal_force += col.contacts.normal_force[c];
      springs.lever_arm += 0.5 * contact_branch(col, c).norm();
      ++count;
    }
  springs.normal_stiffness /= count;
  springs.tangential_stiffness /= count;
  springs.normal_force /= count;
  springs.lever_arm /= count;
  return ref::fcc_lattice(s.a, col.particles.mass[0], col.particles.inertia[0], springs);
}

// ω of the acoustic branch of q ẑ polarised along `axis` (z: longitudinal, x: transverse): the
// lowest mode whose displacement is mostly along that axis.
double acoustic_branch(const ref::SphereLattice& lattice, double q, int axis) {
  const ref::BlochModes m = ref::bloch_modes(lattice, q * Vec3::UnitZ());
  for (int b = 0; b < 6; ++b) {
    const auto u = m.amplitude.col(b);
    if (std::abs(u(axis)) * std::abs(u(axis)) > 0.5 * u.head(3).squaredNorm())
      return m.frequency[b];
  }
  return -1.0;
}

// Impulse P and S waves, modes v_k(t) recorded on the fly, S(k, ω), Lorentzian fit per k
// against the Bloch branch of §1c at the same k_n over the first half of the zone
// (k ≤ π/(2s), s = A/2 the plane spacing: n ≤ planes/4), corrected for the velocity-Verlet
// dispersion ω̃ = (2/Δt) arcsin(ωΔt/2) of §1a.
struct ImpulseFit {
  double worst = 0.0;        // max_n |ω_n/ω_Bloch − 1| [-]
  double v0 = 0.0, c0 = 0.0; // fitted long-wavelength limit and the lattice's [m/s]
  std::size_t modes = 0, samples = 0;
  std::int64_t steps = 0;
  long contacts_changed = 0;
};

ImpulseFit impulse_fit(int axis, ColumnBoundary boundary) {
  const int copies = 27; // 162 planes
  ColumnSetup s = fcc_column(copies);
  const State& col = s.column;
  const ref::SphereLattice lattice = column_lattice(s);
  const double dt = s.rv.physics.time_step;
  const double spacing = 0.5 * s.a;
  const int planes = 6 * copies;
  // Highest frequency of the crystal (rotations included) sets the sampling: no branch aliases.
  double omega_top = 0.0;
  for (double q = 0.0; q <= std::numbers::pi / spacing; q += 0.05 * std::numbers::pi / spacing)
    omega_top = std::max(omega_top, ref::bloch_modes(lattice, q * Vec3::UnitZ()).frequency[5]);
  const double omega_l_max = acoustic_branch(lattice, std::numbers::pi / spacing, 2);

  DynamicProbeSettings set;
  set.signal = {SignalShape::impulse, 1e-2 * mean_overlap(col), 0.0, Vec3::Unit(axis)};
  set.boundary = boundary;
  set.layer_width = spacing;
  set.record_layers = false;
  set.max_frequency = omega_top / (2 * std::numbers::pi);
  set.max_mode = planes / 4;
  // Record length 800/ω_L,max: the lowest mode (ω₁ ≈ ω_L,max π/324 for P, ≈ 0.7 of it for S)
  // completes about one period, the others more; one undamped line per k is located to a small
  // fraction of a bin by the symmetric fit even so.
  const double record = 800.0 / omega_l_max;
  set.steps = static_cast<std::int64_t>(record / dt);
  const DynamicProbeResult res = dynamic_probe(col, s.rv.physics, set);
  EXPECT_TRUE(res.modes.has_value());
  ImpulseFit fit;
  if (!res.modes) return fit;
  fit.samples = res.modes->time.size();
  fit.steps = set.steps;
  const Spectrum sp = spectrum(res.modes->wavenumber, res.modes->component_records(axis),
                               res.sample_interval, Window::hann, 8 * fit.samples);
  const double dw = 2 * std::numbers::pi / (res.sample_interval * static_cast<double>(fit.samples));
  const Dispersion d = dispersion(sp, 2.0 * dw);
  fit.modes = d.wavenumber.size();
  for (std::size_t n = 0; n < d.wavenumber.size(); ++n) {
    const double exact =
        ref::verlet_observed_frequency(acoustic_branch(lattice, d.wavenumber[n], axis), dt);
    fit.worst = std::max(fit.worst, std::abs(d.frequency[n] / exact - 1.0));
  }
  fit.c0 = ref::long_wavelength_speeds(lattice, Vec3::UnitZ())[axis == 2 ? 2 : 0];
  fit.v0 = long_wavelength_velocity(d.wavenumber, d.frequency, 12);
  fit.contacts_changed = res.contacts_opened + res.contacts_closed;
  return fit;
}

struct SpectrumCase {
  int axis; // source direction and recorded component: z (S_l) or x (S_t)
  const char* name;
};

// The periodic column (ColumnBoundary::periodic: after the one-step impulse nothing is held, so
// the column's normal modes are exactly the plane waves of the recorded k_n = 2πn/L).
class ImpulseSpectrum : public ::testing::TestWithParam<SpectrumCase> {};

TEST_P(ImpulseSpectrum, FollowsBlochBranchOverHalfTheZone) {
  const SpectrumCase sc = GetParam();
  const ImpulseFit fit = impulse_fit(sc.axis, ColumnBoundary::periodic);
  std::printf("%s impulse: %zu modes (k ≤ π/2s), %zu samples, %lld steps, worst |ω/ω_Bloch − 1| "
              "%.3f %%, v0 %.2f vs c %.2f m/s (%.3f %%)\n",
              sc.name, fit.modes, fit.samples, static_cast<long long>(fit.steps), 100 * fit.worst,
              fit.v0, fit.c0, 100 * (fit.v0 / fit.c0 - 1));
  ASSERT_GT(fit.modes, 30u);
  // 1 % (the target). Expected error: a single undamped line per k, whose Hann window
  // is symmetric about it, so only the tails of the folded negative-frequency image and of the
  // DC bins shift the fitted centre: ≲ 4e-4 measured at the lowest k, less above.
  EXPECT_LT(fit.worst, 1e-2) << sc.name;
  // The fit c(k) = v0 + b k² over the first 12 modes (k s ≤ 0.47): the O(k⁴) term of the
  // branch, (ks)⁴/1920 ≈ 3e-5 relative, plus the fit errors above.
  EXPECT_NEAR(fit.v0 / fit.c0, 1.0, 1e-2);
  EXPECT_EQ(fit.contacts_changed, 0);
}

INSTANTIATE_TEST_SUITE_P(Fcc001, ImpulseSpectrum,
                         ::testing::Values(SpectrumCase{2, "longitudinal"},
                                           SpectrumCase{0, "transverse"}),
                         [](const auto& info) { return std::string(info.param.name); });

// Why the frequency-domain run uses the periodic column (probes/README.md): with SCIENCE §6's
// held source and far layers the free part is a fixed–fixed column of L' = L − 2 s whose
// standing modes sin(jπz/L') are not the recorded plane waves, so every v_k(t) mixes several
// lines and the fitted ω(k) is biased. The same impulse, record and fit as above, held.
TEST(ImpulseSpectrumHeld, StandingModesBiasTheFittedBranch) {
  const ImpulseFit fit = impulse_fit(2, ColumnBoundary::held);
  std::printf(
      "longitudinal impulse, held column: %zu modes, worst |ω/ω_Bloch − 1| %.3f %%, v0 %.2f vs "
      "c %.2f m/s (%.3f %%)\n",
      fit.modes, 100 * fit.worst, fit.v0, fit.c0, 100 * (fit.v0 / fit.c0 - 1));
  ASSERT_GT(fit.modes, 30u);
  // Standing modes j and j ± 1 lie ≈ π/L' on either side of k_n = 2πn/L: the fitted centre is
  // pulled by a fraction of their spacing δω ≈ c π/L, i.e. δω/ω ≈ 1/(2n) at the lowest k —
  // above the ≲ 4e-4 of the periodic column by far; the worst k must show it (≥ 0.2 %).
  EXPECT_GT(fit.worst, 2e-3);
}

} // namespace
} // namespace granwave::probes
