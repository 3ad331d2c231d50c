// Hertzian EMT checks (verification_formulas §2): P = (1/3V) Σ_c F_c·ℓ_c (identity, rounding)
// and P = φ_s Z ⟨F_n⟩/(4πR²) (O(δ/R): ℓ_c = 2R − δ_c) on a jittered FCC Hertz packing; affine
// moduli of random isotropic packings from the core against their contact sums (derivation in
// affine_moduli.md); relaxed moduli against Walton's EMT; the EMT pressure exponent.
#include "verification/emt_checks.hpp"

#include "src/integrator.hpp"
#include "src/physics.hpp"
#include "src/protocol.hpp"
#include "src/scene.hpp"
#include "src/stress.hpp"
#include "verification/collision_checks.hpp"
#include "verification/emt.hpp"
#include "verification/references.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace granwave::verification {

std::vector<CheckRow> emt_pressure_identity_check(const CheckOptions& options) {
  const std::string name = "emt_pressure_identity";
  const auto start = std::chrono::steady_clock::now();
  PackingSpec spec;
  spec.cells = options.quick ? 2 : 3;
  spec.spread = 0.0; // identical radii: the monodisperse form applies
  spec.jitter = 1e-3;
  spec.seed = 7;
  State s = make_fcc_packing(spec);
  Physics ph;
  ph.law = compose_contact_law(HertzNormal{effective_young_modulus(70e9, 0.2, 70e9, 0.2)},
                               NoTangential{}, NoRolling{}, NoTwisting{});
  prepare(s, ph);
  const Measures m = measure(s);
  const ContactList& c = s.contacts;
  const double volume = s.cell.volume();
  double virial = 0.0, force_sum = 0.0, max_overlap = 0.0;
  long touching = 0;
  for (std::size_t k = 0; k < c.size(); ++k) {
    if (c.overlap[k] <= 0.0) continue;
    virial += c.force(k).dot(contact_branch(s, k)); // F_c·ℓ_c, ℓ_c = d_c (frictionless: F ∥ d)
    force_sum += c.normal_force[k];
    max_overlap = std::max(max_overlap, c.overlap[k]);
    ++touching;
  }
  const double pressure = virial / (3.0 * volume);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::vector<CheckRow> rows;
  // tr σ/3 of the Love–Weber stress is the same sum in another order: rounding (≤ 1e-13 for a
  // few hundred positive terms); 1e-10 as in the issue.
  rows.push_back(
      compare_row(name, "love_weber_mean_stress", "Pa", m.mean_stress, pressure, 1e-10, wall));
  const double radius = s.particles.radius[0];
  const double n = static_cast<double>(s.particles.size());
  const double solid_fraction = n * 4.0 / 3.0 * std::numbers::pi * std::pow(radius, 3) / volume;
  const double z = 2.0 * static_cast<double>(touching) / n;
  const double emt = solid_fraction * z * (force_sum / static_cast<double>(touching)) /
                     (4.0 * std::numbers::pi * radius * radius);
  // φ_s Z⟨F⟩/(4πR²) = (2R/3V) Σ F_c, while the virial uses ℓ_c = 2R − δ_c: they differ by
  // Σ F_c δ_c / Σ F_c 2R ≤ δ_max/(2R).
  rows.push_back(compare_row(name, "phi_z_mean_force_form", "Pa", emt, pressure,
                             0.5 * max_overlap / radius, wall));
  return rows;
}

// ---- affine moduli ---------------------------------------------------------------------------

Mat3 unit_strain(int mode) {
  static constexpr int pairs[6][2] = {{0, 0}, {1, 1}, {2, 2}, {1, 2}, {0, 2}, {0, 1}};
  const int a = pairs[mode][0], b = pairs[mode][1];
  Mat3 e = Mat3::Zero();
  e(a, b) += 0.5;
  e(b, a) += 0.5;
  return e;
}

IsotropicModuli isotropic_projection(const ModuliMatrix& c) {
  double iijj = 0.0, ijij = 0.0;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k)
      iijj += c(3 * i + i, k);
  for (int mode = 0; mode < 6; ++mode) {
    const Mat3 e = unit_strain(mode);
    // Σ_ij C_ijij of the tensor symmetrised in (kl): the diagonal modes once, each off-diagonal
    // mode for (ab) and (ba).
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        if (e(i, j) != 0.0) ijij += c(3 * i + j, mode);
  }
  return {iijj / 9.0, (ijij - iijj / 3.0) / 10.0};
}

namespace {

// σ of a copy strained by (I + e) through the cell, forces evaluated once (see header).
Mat3 strained_stress(const State& state, const Physics& physics, const Mat3& e) {
  State s = state;
  Physics ph = physics;
  set_friction_coefficient(ph.law, std::numeric_limits<double>::infinity());
  ph.damping = 0.0;
  ph.time_step = 1.0; // any: the increment is L d Δt = e d
  const Mat3 f = Mat3::Identity() + e;
  for (Vec3& x : s.particles.position)
    x = f * x;
  for (Vec3& v : s.particles.velocity)
    v.setZero();
  for (Vec3& w : s.particles.angular_velocity)
    w.setZero();
  s.cell.h = f * s.cell.h;
  s.cell.velocity_gradient = e / ph.time_step;
  compute_forces(s, ph);
  return love_weber_stress(s);
}

} // namespace

ModuliMatrix affine_moduli_from_core(const State& state, const Physics& physics, double strain) {
  ModuliMatrix c;
  for (int mode = 0; mode < 6; ++mode) {
    const Mat3 e = strain * unit_strain(mode);
    const Mat3 plus = strained_stress(state, physics, e);
    const Mat3 minus = strained_stress(state, physics, -e);
    const Mat3 response = -(plus - minus) / (2.0 * strain);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        c(3 * i + j, mode) = response(i, j);
  }
  return c;
}

ModuliMatrix affine_moduli_from_contacts(const State& state, const ContactLawVariant& law,
                                         bool with_prestress) {
  const ContactList& c = state.contacts;
  const ContactElastic elastic = contact_elastic(state, law);
  const double volume = state.cell.volume();
  const Mat3 sigma = love_weber_stress(state);
  ModuliMatrix out;
  for (int mode = 0; mode < 6; ++mode) {
    const Mat3 e = unit_strain(mode);
    Mat3 change = Mat3::Zero(); // Δσ per unit strain
    for (std::size_t k = 0; k < c.size(); ++k) {
      if (c.overlap[k] <= 0.0) continue;
      const Vec3 d = contact_branch(state, k);
      const double l = d.norm();
      const Vec3 n = d / l;
      const Vec3 w = e * n;
      const double enn = n.dot(w);
      const Vec3 wt = w - enn * n;
      change -= (elastic.normal_stiffness[k] * l * l * enn) * outer(n, n) +
                (elastic.tangential_stiffness[k] * l * l) * outer(wt, n);
      if (with_prestress) {
        const Vec3 force = c.force(k);
        const Vec3 shear = force - c.normal_force[k] * n;
        change += (c.normal_force[k] * l) * outer(wt, n) - (l * shear.dot(wt)) * outer(n, n) +
                  outer(force, e * d);
      }
    }
    change /= volume;
    if (with_prestress) change -= sigma * e.trace();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        out(3 * i + j, mode) = -change(i, j);
  }
  return out;
}

double linear_strain_amplitude(const State& state, double relative_change, double floor) {
  const ContactList& c = state.contacts;
  double amplitude = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < c.size(); ++k) {
    const double l = contact_branch(state, k).norm();
    // Touching: |Δδ| ≤ η ℓ must stay below relative_change·δ; open: below half the gap.
    const double allowed =
        c.overlap[k] > 0.0 ? relative_change * c.overlap[k] : -0.5 * c.overlap[k];
    amplitude = std::min(amplitude, allowed / l);
  }
  return std::max(amplitude, floor);
}

// ---- random isotropic packings ------------------------------------------------------------

namespace {

// The scene of cases/verification/emt_packing.yaml with the count, seed and isotropic target
// of one packing.
Scene emt_scene(std::int64_t count, double pressure, std::uint64_t seed) {
  Scene scene = load_scene(std::filesystem::path(GRANWAVE_SOURCE_DIR) / "cases" / "verification" /
                           "emt_packing.yaml");
  auto& generate = std::get<GeneratePacking>(scene.packing);
  if (generate.diameter.distribution != "list" || generate.diameter.values.size() != 1)
    throw InputError(scene.file.string() +
                     ": key 'packing.generate.diameter': the EMT check needs one diameter "
                     "(monodisperse list)");
  if (count > 0) generate.count = count;
  scene.seed = seed;
  bool compressed = false;
  for (Stage& stage : scene.stages)
    if (auto* compress = std::get_if<CompressStage>(&stage)) {
      compress->target_stress = Vec3::Constant(pressure);
      compressed = true;
    }
  if (!compressed)
    throw InputError(scene.file.string() + ": key 'stages': the EMT check needs a compress stage");
  return scene;
}

// σ after relaxing (damping 0.9, unbalanced force 1e-5) a copy of the packing strained by e
// (applied at a constant rate over 100 steps); the same relaxation of the unstrained copy is
// subtracted, so creep of the packing itself does not enter.
Mat3 relaxed_stress_change(const EmtPacking& packing, const Mat3& e) {
  Scene scene = emt_scene(0, packing.pressure, 0);
  RunStage strain;
  strain.steps = 100;
  strain.damping = 0.9;
  RelaxStage relax;
  relax.unbalanced_force = 1e-5;
  relax.damping = 0.9;
  relax.max_steps = 200000;
  std::ostringstream log;
  Mat3 out[2];
  for (int k = 0; k < 2; ++k) {
    Simulation sim = packing.simulation;
    strain.velocity_gradient =
        k == 0 ? Mat3(Mat3::Zero()) : Mat3(e / (100.0 * sim.physics.time_step));
    scene.stages = {strain, relax};
    run_protocol(scene, sim, 0, {}, log);
    out[k] = love_weber_stress(sim.state);
  }
  return out[1] - out[0];
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// ‖C − C_iso‖/‖C_iso‖ (Frobenius, moduli-matrix form) with C_iso the isotropic tensor of the
// same K and G: the fabric anisotropy of the packing seen by its Born moduli.
double anisotropy(const ModuliMatrix& c) {
  const IsotropicModuli iso = isotropic_projection(c);
  const double lame = iso.bulk - 2.0 * iso.shear / 3.0;
  ModuliMatrix c_iso;
  for (int mode = 0; mode < 6; ++mode) {
    const Mat3 e = unit_strain(mode);
    const Mat3 sigma = lame * e.trace() * Mat3::Identity() + 2.0 * iso.shear * e;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        c_iso(3 * i + j, mode) = sigma(i, j);
  }
  return (c - c_iso).norm() / c_iso.norm();
}

} // namespace

EmtPacking make_emt_packing(std::int64_t count, double pressure, std::uint64_t seed) {
  const auto start = std::chrono::steady_clock::now();
  const Scene scene = emt_scene(count, pressure, seed);
  std::ostringstream log;
  EmtPacking p;
  p.simulation = build_simulation(scene, log);
  run_protocol(scene, p.simulation, 0, {}, log);
  p.pressure = pressure;
  p.material = scene.material;
  p.radius = 0.5 * std::get<GeneratePacking>(scene.packing).diameter.values[0];
  const Measures m = measure(p.simulation.state);
  p.solid_fraction = 1.0 - m.porosity;
  p.coordination = m.coordination;
  p.wall_s = seconds_since(start);
  return p;
}

CheckResult emt_packing_check(const CheckOptions& options) {
  const std::string name = "emt_packings";
  CheckResult result;
  std::vector<CheckRow>& rows = result.rows;
  const std::int64_t count = options.quick ? 100 : 400;
  const std::vector<double> pressures = {1e5, 1e6, 1e7};
  std::vector<double> log_pressure, log_bulk;
  // Fabric anisotropy of the Born tensor against particle count at 1 MPa: a statistically
  // isotropic packing's anisotropic part is a sum of N_c random contact terms, so it falls as
  // N^{-1/2} (the isotropic EMT tensor is the N → ∞ limit of the affine moduli).
  ConvergenceStudy isotropy{name + ".born_anisotropy_1MPa", "particles", -0.5, {}};
  for (std::size_t k = 0; k < pressures.size(); ++k) {
    const double target = pressures[k];
    EmtPacking packing = make_emt_packing(count, target, 100 + k);
    const State& s = packing.simulation.state;
    const Measures m = measure(s);
    char label[32];
    std::snprintf(label, sizeof label, "P%.0e.", target);
    const std::string prefix = label;
    const auto start = std::chrono::steady_clock::now();

    // P = (1/3V) Σ F_c·ℓ_c against tr σ/3 is a bookkeeping identity (class d): its unit test
    // is EmtChecks.PressureIdentityQuick (test_lattice_checks.cpp), not a row here.
    double max_overlap = 0.0;
    for (std::size_t c = 0; c < s.contacts.size(); ++c)
      if (s.contacts.overlap[c] > 0.0) max_overlap = std::max(max_overlap, s.contacts.overlap[c]);
    // A packing without contacts would make every row below 0 = 0: stop instead.
    if (max_overlap <= 0.0)
      throw std::runtime_error("emt_packings: the packing for " + prefix +
                               " has no touching contact (the servo did not reach its target)");
    // The servo stops within 0.5 % of the target near equilibrium (unbalanced force 1e-4), so
    // the relaxation at fixed cell moves p by ≲ 1 % (measured ≤ 0.7 %); 5 % flags a packing
    // that is not at the pressure the row names.
    rows.push_back(band_row(name, prefix + "pressure_over_target", "-", m.mean_stress / target,
                            0.95, 1.05, packing.wall_s));

    // Affine moduli from the core against the full contact sums (affine_moduli.md). The core's
    // are a central difference at a strain that changes no touching overlap by more than 1e-3
    // of itself: the Hertz curvature leaves ≲ (1e-3)²/24 ≈ 4e-8 on the weakest contact, less on
    // the sums, plus rounding (the strain floor 1e-9 is not reached). Measured worst 4.3e-8
    // (quick) and 4.6e-8 (full), the tensor at 0.1 MPa; ≤ 2.7e-9 at 1 and 10 MPa. Tolerance
    // 4e-7: 10× the bound, margin 8.7 on the worst.
    const double floor = 1e-9;
    const double strain = linear_strain_amplitude(s, 1e-3, floor);
    const ModuliMatrix core = affine_moduli_from_core(s, packing.simulation.physics, strain);
    const ContactLawVariant& law = packing.simulation.physics.law;
    const ModuliMatrix full = affine_moduli_from_contacts(s, law, true);
    const ModuliMatrix born = affine_moduli_from_contacts(s, law, false);
    const double affine_wall = seconds_since(start);
    if (target == 1e6)
      isotropy.points.push_back(
          {static_cast<double>(count), anisotropy(born), packing.wall_s + affine_wall});
    const double scale = full.cwiseAbs().maxCoeff();
    CheckRow tensor =
        compare_row(name, prefix + "affine_tensor_max_abs_diff_over_max", "-",
                    (core - full).cwiseAbs().maxCoeff() / scale, 0.0, 4e-7, affine_wall);
    char note[96];
    std::snprintf(note, sizeof note, "strain amplitude %.3g", strain);
    tensor.note = note;
    rows.push_back(tensor);
    const IsotropicModuli core_iso = isotropic_projection(core);
    const IsotropicModuli full_iso = isotropic_projection(full);
    const IsotropicModuli born_iso = isotropic_projection(born);
    rows.push_back(compare_row(name, prefix + "affine_K_vs_contact_sum", "Pa", core_iso.bulk,
                               full_iso.bulk, 4e-7, affine_wall));
    rows.push_back(compare_row(name, prefix + "affine_G_vs_contact_sum", "Pa", core_iso.shear,
                               full_iso.shear, 4e-7, affine_wall));
    // Born alone: K = K_Born + (2/3)P, G = G_Born − (4/5)P, both below δ_max/R relative
    // (affine_moduli.md).
    const double bound = max_overlap / packing.radius;
    rows.push_back(compare_row(name, prefix + "born_K_vs_affine", "Pa", born_iso.bulk,
                               core_iso.bulk, bound, affine_wall));
    rows.push_back(compare_row(name, prefix + "born_G_vs_affine", "Pa", born_iso.shear,
                               core_iso.shear, bound, affine_wall));

    // Relaxed moduli against Walton's EMT with the packing's own φ_s, Z and P (sanity bands,
    // formulas §2: K_DEM/K_EMT ≈ 0.8–1, G_DEM/G_EMT ≈ 0.3–0.6 for frictional spheres).
    const auto relax_start = std::chrono::steady_clock::now();
    const double eta = 1e-6; // ≤ 2e-3 of δ/R at 0.1 MPa: linear
    const Mat3 dk = relaxed_stress_change(packing, -eta * Mat3::Identity());
    const double bulk = dk.trace() / 3.0 / (3.0 * eta);
    Mat3 shear_strain = Mat3::Zero();
    shear_strain(0, 0) = eta;
    shear_strain(1, 1) = -eta;
    const Mat3 dg = relaxed_stress_change(packing, shear_strain);
    const double shear = -(dg(0, 0) - dg(1, 1)) / (4.0 * eta);
    const double relax_wall = seconds_since(relax_start);
    const granwave::Material& mat = packing.material;
    const double g_s = shear_modulus(mat.young_modulus, mat.poisson_ratio);
    const EmtModuli walton = walton_emt(g_s, mat.poisson_ratio, 1.0 - packing.solid_fraction,
                                        packing.coordination, m.mean_stress);
    rows.push_back(band_row(name, prefix + "relaxed_K_over_walton", "-", bulk / walton.bulk, 0.7,
                            1.3, relax_wall));
    rows.push_back(band_row(name, prefix + "relaxed_G_over_walton_rough", "-",
                            shear / walton.shear_rough, 0.0, 1.0, relax_wall));
    log_pressure.push_back(std::log(m.mean_stress));
    log_bulk.push_back(
        std::log(bulk / std::pow(packing.solid_fraction * packing.coordination, 2.0 / 3.0)));
  }
  // K/(φ_s Z)^{2/3} ∝ P^{1/3} (formulas §2 scalings): least-squares exponent over the three
  // pressures, band 1/3 ± 0.05.
  double mx = 0.0, my = 0.0;
  for (std::size_t k = 0; k < log_pressure.size(); ++k) {
    mx += log_pressure[k] / static_cast<double>(log_pressure.size());
    my += log_bulk[k] / static_cast<double>(log_pressure.size());
  }
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t k = 0; k < log_pressure.size(); ++k) {
    sxy += (log_pressure[k] - mx) * (log_bulk[k] - my);
    sxx += (log_pressure[k] - mx) * (log_pressure[k] - mx);
  }
  rows.push_back(band_row(name, "relaxed_K_pressure_exponent", "-", sxy / sxx, 1.0 / 3.0 - 0.05,
                          1.0 / 3.0 + 0.05, 0.0));

  // Several packings (seeds) per size: one packing per size scatters by about a factor 2
  // (single-seed runs measured 0.056, 0.018, 0.015, 0.029 at N = 100, 400, 800, 1600, order
  // −0.30), so the study takes the mean over seeds per size; the 1 MPa packing of the pressure
  // loop is one of the seeds of its size.
  const std::vector<std::int64_t> sizes = options.quick
                                              ? std::vector<std::int64_t>{50, 100}
                                              : std::vector<std::int64_t>{100, 200, 400, 800};
  const int seeds = options.quick ? 2 : 4;
  std::vector<std::vector<double>> samples(sizes.size());
  std::vector<double> size_wall(sizes.size(), 0.0);
  for (std::size_t i = 0; i < sizes.size(); ++i)
    for (const ConvergencePoint& p : isotropy.points)
      if (p.parameter == static_cast<double>(sizes[i])) {
        samples[i].push_back(p.error);
        size_wall[i] += p.wall_s;
      }
  isotropy.points.clear();
  double wall = 0.0;
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    const std::int64_t n = sizes[i];
    for (int seed = 0; static_cast<int>(samples[i].size()) < seeds; ++seed) {
      const EmtPacking packing = make_emt_packing(
          n, 1e6, 200 + 10 * static_cast<std::uint64_t>(n) + static_cast<std::uint64_t>(seed));
      // As for the pressure rows: a packing off its target is not the study's packing.
      rows.push_back(band_row(
          name, "N" + std::to_string(n) + ".seed" + std::to_string(seed) + ".pressure_over_target",
          "-", measure(packing.simulation.state).mean_stress / 1e6, 0.95, 1.05, packing.wall_s));
      const auto start = std::chrono::steady_clock::now();
      samples[i].push_back(anisotropy(affine_moduli_from_contacts(
          packing.simulation.state, packing.simulation.physics.law, false)));
      size_wall[i] += packing.wall_s + seconds_since(start);
    }
    double mean = 0.0;
    for (const double a : samples[i])
      mean += a / static_cast<double>(samples[i].size());
    isotropy.points.push_back({static_cast<double>(n), mean, size_wall[i]});
    wall += size_wall[i];
  }
  // Independent contact orientations give N^{-1/2} (the expected order of the study). The
  // tolerance is the scatter of the fitted slope propagated from the seeds: with s_i the
  // standard error of the mean at size i, σ(log ā_i) = s_i/ā_i and, for the unweighted
  // least-squares slope over x_i = log N_i, σ² = Σ (x_i − x̄)² σ_i² / (Σ (x_i − x̄)²)²; the
  // order must lie within 3σ of −0.5. Two sizes with two seeds (quick) do not resolve it.
  double mean_x = 0.0;
  for (const std::int64_t n : sizes)
    mean_x += std::log(static_cast<double>(n)) / static_cast<double>(sizes.size());
  double spread_x = 0.0, variance = 0.0;
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    const double dx = std::log(static_cast<double>(sizes[i])) - mean_x;
    const double m = isotropy.points[i].error;
    double ss = 0.0;
    for (const double a : samples[i])
      ss += (a - m) * (a - m);
    const double count = static_cast<double>(samples[i].size());
    const double relative_se = std::sqrt(ss / (count - 1.0) / count) / m;
    spread_x += dx * dx;
    variance += dx * dx * relative_se * relative_se;
  }
  const double sigma = std::sqrt(variance) / spread_x;
  if (!options.quick) {
    CheckRow order = band_row(name, "born_anisotropy_order_in_N", "-", isotropy.observed_order(),
                              -0.5 - 3.0 * sigma, -0.5 + 3.0 * sigma, wall);
    char note[96];
    std::snprintf(note, sizeof note, "%d seeds per size, slope standard error %.3f", seeds, sigma);
    order.note = note;
    rows.push_back(order);
  }
  result.studies.push_back(isotropy);
  return result;
}

} // namespace granwave::verification
