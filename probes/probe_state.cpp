// The probe pipeline of one state (SCIENCE §5, §6).
#include "probes/probe_state.hpp"

#include "probes/xdmf_pictures.hpp"
#include "src/integrator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace granwave::probes {
namespace {

using clock_type = std::chrono::steady_clock;

double seconds_since(clock_type::time_point t0) {
  return std::chrono::duration<double>(clock_type::now() - t0).count();
}

std::string fmt(double v, int digits = 4) {
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}

// Least-squares line t_a = L/v + t0 through the travel points: the speed without the
// near-source delay [m/s].
double slope_speed(const std::vector<TravelPoint>& points) {
  if (points.size() < 3) return std::numeric_limits<double>::quiet_NaN();
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const TravelPoint& p : points) {
    sx += p.distance, sy += p.travel_time;
    sxx += p.distance * p.distance, sxy += p.distance * p.travel_time;
  }
  const double n = static_cast<double>(points.size());
  return (n * sxx - sx * sx) / (n * sxy - sx * sy);
}

// Highest frequency present by default: 0.05/Δt lies above the crystal-like ω_max ≈ 2/Δt_crit
// of these packings (Δt ≈ 0.3 × the P-wave estimate, Δt_crit ≈ 3–4 × that estimate).
double all_frequencies(double time_step) {
  return 0.05 / time_step;
}

ControlKey control_key(const DynamicProbeCase& dp, const PlannedRun& run, double dbar) {
  return {dp.copies, run.boundary, dp.layer_width.value_or(dbar)};
}

// Wave-speed estimate √(M/ρ_b) from the relaxed modulus at ξ = ±1e-6 (on the elastic plateau of
// these packings): below the dynamic speeds (SCIENCE §7), so run lengths derived from it are
// long enough [m/s].
double static_speed(const State& base, const Physics& physics, StrainMode mode,
                    const RelaxSettings& relax) {
  const DegradationCurve d = degradation_curve(base, physics, mode, {1e-6}, relax);
  if (!(d.modulus.front() > 0.0))
    throw std::runtime_error(
        "the relaxed " + to_string(mode) + " modulus at ξ = 1e-6 is not positive (" +
        std::to_string(d.modulus.front()) +
        " Pa): no wave-speed estimate for the run length; set dynamic[].duration");
  return std::sqrt(d.modulus.front() / d.bulk_density);
}

} // namespace

double mean_diameter(const State& s) {
  double sum = 0.0;
  for (double r : s.particles.radius)
    sum += 2.0 * r;
  return sum / static_cast<double>(s.particles.size());
}

ModeRecords mode_records(const SpatialModeRecorder& modes, double sample_interval) {
  ModeRecords r;
  r.wavenumber = modes.wavenumber;
  r.sample_interval = sample_interval;
  r.time = modes.time;
  for (int a = 0; a < 3; ++a) {
    r.velocity[a] = modes.component_records(a);
    if (!modes.spin_samples.empty()) r.spin[a] = modes.spin_records(a);
  }
  return r;
}

std::vector<bool> reciprocal_modes(std::size_t modes, int copies) {
  std::vector<bool> skip(modes, false);
  if (copies > 1)
    for (std::size_t n = 0; n < modes; ++n)
      skip[n] = (n + 1) % static_cast<std::size_t>(copies) == 0;
  return skip;
}

FrequencyDomainResult analyse_spatial_modes(const ModeRecords& records, int axis,
                                            double mean_diameter, const std::vector<bool>& skipped,
                                            const SpectralAnalysisSettings& settings) {
  FrequencyDomainResult f;
  const double dt = records.sample_interval;
  const std::vector<double>& k = records.wavenumber;
  f.samples = k.empty() ? 0 : records.velocity[2].front().size();
  const std::size_t padded = settings.padding * f.samples;
  const auto spectrum_of = [&](const auto& recs) {
    return spectrum(k, recs, dt, settings.window, padded);
  };
  f.longitudinal = spectrum_of(records.velocity[2]);
  f.transverse = add_spectra(spectrum_of(records.velocity[0]), spectrum_of(records.velocity[1]));
  if (!records.spin[0].empty()) {
    f.rotational =
        add_spectra(add_spectra(spectrum_of(records.spin[0]), spectrum_of(records.spin[1])),
                    spectrum_of(records.spin[2]));
    for (auto& p : f.rotational.power)
      for (double& v : p)
        v *= records.rotational_weight;
  }
  f.record_bin = 2.0 * std::numbers::pi / (dt * static_cast<double>(f.samples));
  f.sample_interval = dt;
  f.sample_times = records.time;
  BranchSettings b = settings.branches;
  b.min_frequency = settings.min_frequency_bins * f.record_bin;
  const bool longitudinal = axis == 2;
  std::vector<const Spectrum*> others{longitudinal ? &f.transverse : &f.longitudinal};
  if (!f.rotational.power.empty()) others.push_back(&f.rotational);
  f.branches = follow_branches(longitudinal ? f.longitudinal : f.transverse, others, skipped, b);
  f.dispersion = acoustic_dispersion(f.branches);
  // v⁰ from c(k) = v⁰ + b k² over k d̄ ≤ 0.5 (at least the first 2 points of the acoustic
  // branch): the same k range for every column length.
  const Dispersion& d = f.dispersion;
  std::size_t low = 0;
  while (low < d.wavenumber.size() &&
         d.wavenumber[low] * mean_diameter <= settings.long_wavelength_kd)
    ++low;
  f.long_wavelength_velocity =
      d.wavenumber.size() < settings.long_wavelength_points
          ? std::numeric_limits<double>::quiet_NaN()
          : long_wavelength_velocity(d.wavenumber, d.frequency,
                                     std::max(settings.long_wavelength_points, low));
  f.density_of_states = vibrational_density_of_states(f.longitudinal, f.transverse, true);
  return f;
}

TimeDomainResult analyse_layers(const LayerVelocityRecorder& layers, double sample_interval,
                                int axis, double layer_width, double column_length,
                                double rv_length) {
  TimeDomainResult t;
  std::vector<std::vector<double>> receivers;
  std::vector<double> distances;
  for (std::size_t l = 1; l + 1 < layers.layer_mass.size(); ++l) {
    const double distance = static_cast<double>(l) * layer_width;
    if (distance > column_length - rv_length - layer_width) break;
    receivers.push_back(layers.series(l, axis));
    distances.push_back(distance);
  }
  t.points =
      travel_velocities(layers.series(0, axis), receivers, distances, sample_interval, rv_length);
  t.far_velocity =
      t.points.empty() ? std::numeric_limits<double>::quiet_NaN() : t.points.back().velocity;
  t.slope_velocity = slope_speed(t.points);
  return t;
}

std::vector<PlannedRun> planned_runs(const DynamicProbeCase& dp, double rv_height, double speed_p,
                                     double speed_s, double time_step) {
  const double length = rv_height * static_cast<double>(dp.copies);
  const double speed = dp.polarisation == Polarisation::P ? speed_p : speed_s; // a lower bound
  const double period = dp.shape == SignalShape::impulse ? 0.0 : 1.0 / dp.frequency;
  std::vector<PlannedRun> runs;
  // Until the wave, faster than the static estimate, has reached the far end.
  if (dp.wants(Analysis::time_domain))
    runs.push_back({true, ColumnBoundary::held,
                    static_cast<std::int64_t>(dp.duration.value_or(1.2 * length / speed + period) /
                                              time_step)});
  // The lowest mode (ω₁ ≈ 2π v/L) completes ≈ 8 periods.
  if (dp.wants(Analysis::dispersion) || dp.wants(Analysis::vdos))
    runs.push_back({false, dp.spectral_boundary,
                    static_cast<std::int64_t>(dp.duration.value_or(8.0 * length / speed + period) /
                                              time_step)});
  return runs;
}

Controls no_signal_controls(const ProbeCase& pc, const State& base, const Physics& physics,
                            const DynamicProbeContext& context, const std::string& tag,
                            const ProbeLog& log) {
  const double dbar = context.mean_diameter;
  Controls controls;
  for (const DynamicProbeCase& dp : pc.dynamic_probes)
    for (const PlannedRun& run :
         planned_runs(dp, base.cell.h(2, 2), context.speed_p, context.speed_s, physics.time_step)) {
      ControlResult& c = controls[control_key(dp, run, dbar)];
      c.steps = std::max(c.steps, run.steps);
    }
  for (auto& [key, c] : controls) {
    const auto t0 = clock_type::now();
    const auto& [copies, boundary, width] = key;
    const State column = build_column(base, physics, copies);
    DynamicProbeSettings set;
    set.signal = {SignalShape::impulse, 0.0, 0.0,
                  Vec3::UnitZ()}; // source at rest, held as the boundary requires
    set.boundary = boundary;
    set.steps = c.steps;
    set.max_frequency = all_frequencies(physics.time_step);
    set.layer_width = width;
    set.record_layers = false;
    set.track_max_speed = true;
    set.progress = log.progress;
    set.progress_name = tag + ": no-signal control, " + std::to_string(copies) + " × RV " +
                        (boundary == ColumnBoundary::held ? "held" : "periodic") + " column";
    const DynamicProbeResult r = dynamic_probe(column, physics, set);
    c.particles = column.particles.size();
    c.max_speed = r.max_particle_speed;
    c.contacts_changed = r.contacts_opened + r.contacts_closed;
    c.wall_s = seconds_since(t0);
    log.say(tag + ": no-signal control, " + std::to_string(copies) + " × RV " +
            (boundary == ColumnBoundary::held ? "held" : "periodic") + " column, " +
            std::to_string(column.particles.size()) + " particles, " + std::to_string(c.steps) +
            " steps: max particle speed " + fmt(c.max_speed, 3) + " m/s, " +
            std::to_string(c.contacts_changed) + " contacts opened or closed, " + fmt(c.wall_s, 3) +
            " s");
  }
  return controls;
}

namespace {

// A probe with `snapshots` and a picture folder: `movie` opened on <dir>/<probe><suffix> and
// fed by the run every ⌈steps / frames⌉ steps.
void attach_snapshots(const DynamicProbeCase& dp, const std::filesystem::path& picture_dir,
                      const std::string& suffix, int axis, DynamicProbeSettings& set,
                      std::optional<SnapshotSeries>& movie) {
  if (dp.snapshot_frames <= 0 || picture_dir.empty()) return;
  movie.emplace(picture_dir / (dp.name + suffix), axis);
  set.snapshot_every = std::max<std::int64_t>(1, (set.steps + dp.snapshot_frames - 1) /
                                                     static_cast<std::int64_t>(dp.snapshot_frames));
  SnapshotSeries* series = &*movie;
  set.on_snapshot = [series](double t, const State& s) { series->append(t, s); };
}

} // namespace

DynamicProbeOutcome run_dynamic_probe(const State& base, const Physics& physics,
                                      const DynamicProbeCase& dp,
                                      const DynamicProbeContext& context, const std::string& tag,
                                      const ProbeLog& log,
                                      const std::filesystem::path& picture_dir) {
  const auto t_all = clock_type::now();
  DynamicProbeOutcome out;
  out.name = dp.name;
  const State column = build_column(base, physics, dp.copies);
  out.particles = column.particles.size();
  const double dt = physics.time_step;
  const double length = column.cell.h(2, 2);
  const double rv_length = base.cell.h(2, 2);
  const double dbar = context.mean_diameter;
  const double width = dp.layer_width.value_or(dbar);
  const int axis = dp.polarisation == Polarisation::P ? 2 : 0;
  out.axis = axis;
  Signal signal{dp.shape, dp.amplitude * amplitude_scale(column), dp.frequency, Vec3::Unit(axis)};
  const double f_all = all_frequencies(dt);
  const std::vector<PlannedRun> runs =
      planned_runs(dp, rv_length, context.speed_p, context.speed_s, dt);
  // The column must stay at rest without the signal: below 1e-2 × the source's peak speed
  // (SCIENCE §6), checked before the probe runs.
  const double source_speed = peak_source_speed(signal, dt);
  if (context.controls) {
    for (const PlannedRun& run : runs) {
      const ControlResult& c = context.controls->at(control_key(dp, run, dbar));
      out.rest_speed = std::max(out.rest_speed, c.max_speed);
      out.rest_contacts_changed = std::max(out.rest_contacts_changed, c.contacts_changed);
    }
    out.rest_ratio = out.rest_speed / source_speed;
    if (!(out.rest_ratio <= 1e-2))
      throw std::runtime_error(
          tag + ": " + dp.name +
          ": the column without signal is not at rest: its particles reach " +
          fmt(out.rest_speed, 3) + " m/s, " + fmt(out.rest_ratio, 3) +
          " × the source's peak speed " + fmt(source_speed, 3) +
          " m/s (SCIENCE §6 allows 1e-2); relax the state further (key 'relax')");
  }

  if (dp.wants(Analysis::time_domain)) {
    DynamicProbeSettings set;
    set.signal = signal;
    set.boundary = ColumnBoundary::held;
    set.layer_width = width;
    set.max_frequency = dp.max_frequency.value_or(
        dp.shape == SignalShape::impulse ? f_all : std::min(f_all, 8.0 * dp.frequency));
    set.steps = runs.front().steps;
    out.time_domain_steps = set.steps;
    std::optional<SnapshotSeries> movie;
    attach_snapshots(dp, picture_dir, "_time_domain_snapshots", axis, set, movie);
    set.progress = log.progress;
    set.progress_name = tag + ": " + dp.name + " time domain";
    const DynamicProbeResult r = dynamic_probe(column, physics, set);
    if (movie) movie->finish();
    out.contacts_changed += r.contacts_opened + r.contacts_closed;
    out.contacts = r.contacts_touching;
    out.dem_s += r.run_seconds - r.recording_seconds;
    out.recording_s += r.recording_seconds;
    const auto t0 = clock_type::now();
    out.time_domain = analyse_layers(r.layers, r.sample_interval, axis, width, length, rv_length);
    out.analysis_s += seconds_since(t0);
    log.say(tag + ": " + dp.name + " time domain: " + std::to_string(r.particles) + " particles, " +
            std::to_string(set.steps) + " steps, " +
            std::to_string(out.time_domain->points.size()) + " receivers, v(L_max) " +
            fmt(out.time_domain->far_velocity) + " m/s, slope of t_a(L) " +
            fmt(out.time_domain->slope_velocity) + " m/s, " + fmt(r.run_seconds, 3) + " s");
  }
  if (dp.wants(Analysis::dispersion) || dp.wants(Analysis::vdos)) {
    DynamicProbeSettings set;
    set.signal = signal;
    set.boundary = runs.back().boundary;
    set.layer_width = width;
    set.record_layers = false;
    set.max_frequency = dp.max_frequency.value_or(f_all);
    set.max_mode =
        dp.max_mode.value_or(std::max(1, static_cast<int>(length / (2.0 * dbar)))); // k d̄ ≤ π
    set.steps = runs.back().steps;
    out.frequency_domain_steps = set.steps;
    std::optional<SnapshotSeries> movie;
    attach_snapshots(dp, picture_dir, "_frequency_domain_snapshots", axis, set, movie);
    set.progress = log.progress;
    set.progress_name = tag + ": " + dp.name + " frequency domain";
    const DynamicProbeResult r = dynamic_probe(column, physics, set);
    if (movie) movie->finish();
    out.contacts_changed += r.contacts_opened + r.contacts_closed;
    out.contacts = r.contacts_touching;
    out.dem_s += r.run_seconds - r.recording_seconds;
    out.recording_s += r.recording_seconds;
    const auto t0 = clock_type::now();
    out.frequency_domain = analyse_spatial_modes(
        mode_records(*r.modes, r.sample_interval), axis, dbar,
        reciprocal_modes(r.modes->wavenumber.size(), dp.copies), context.spectral);
    out.analysis_s += seconds_since(t0);
    log.say(tag + ": " + dp.name + " frequency domain: " + std::to_string(r.particles) +
            " particles, " + std::to_string(set.steps) + " steps, " +
            std::to_string(r.modes->wavenumber.size()) + " modes, acoustic branch over " +
            std::to_string(out.frequency_domain->dispersion.wavenumber.size()) + ", " +
            std::to_string(out.frequency_domain->branches.size() -
                           (out.frequency_domain->dispersion.wavenumber.empty() ? 0 : 1)) +
            " optical branches, " + std::to_string(out.frequency_domain->samples) +
            " samples, v⁰ " + fmt(out.frequency_domain->long_wavelength_velocity) + " m/s, " +
            fmt(r.run_seconds, 3) + " s");
  }
  if (out.contacts_changed > out.rest_contacts_changed)
    log.warn(tag + ": " + dp.name + ": " + std::to_string(out.contacts_changed) + " of " +
             std::to_string(out.contacts) + " contacts opened or closed during the probe, " +
             std::to_string(out.rest_contacts_changed) + " without signal (the amplitude " +
             fmt(dp.amplitude, 3) + " × mean overlap is not small enough for a linear response)");
  out.wall_s = seconds_since(t_all);
  return out;
}

StateProbeResult probe_state(State base, const Physics& physics, const ProbeCase& pc,
                             const std::string& tag, const ProbeLog& log,
                             const SpectralAnalysisSettings& spectral,
                             const std::filesystem::path& picture_dir) {
  const auto t0 = clock_type::now();
  StateProbeResult res;
  res.base_relax = relax(base, physics, pc.base_relax);
  const RelaxOutcome& relaxed = res.base_relax;
  if (!relaxed.converged)
    log.warn(tag + ": base relaxation stopped at unbalanced force ratio " +
             fmt(relaxed.unbalanced_force_ratio, 3) + ", torque ratio " +
             fmt(relaxed.unbalanced_torque_ratio, 3) + " after " + std::to_string(relaxed.steps) +
             " steps (target " + fmt(pc.base_relax.unbalanced_force, 3) + ")");
  // Relaxation stops on the force and torque balance, not on the velocities: rattlers (no
  // contact, so no damping force) keep coasting, which the no-signal control would report.
  // Probes start at rest.
  std::fill(base.particles.velocity.begin(), base.particles.velocity.end(), Vec3::Zero());
  std::fill(base.particles.angular_velocity.begin(), base.particles.angular_velocity.end(),
            Vec3::Zero());
  prepare(base, physics);
  res.base = measure(base);
  res.bulk_density = bulk_density(base);
  res.mean_diameter = mean_diameter(base);
  res.rv_height = base.cell.h(2, 2);
  res.particles = base.particles.size();
  res.time_step = physics.time_step;
  res.base_relax_s = seconds_since(t0);
  log.say(tag + ": " + std::to_string(base.particles.size()) + " particles, p' " +
          fmt(res.base.mean_stress) + " Pa, relaxed to force ratio " +
          fmt(relaxed.unbalanced_force_ratio, 3) + ", torque ratio " +
          fmt(relaxed.unbalanced_torque_ratio, 3) + " in " + std::to_string(relaxed.steps) +
          " steps");
  for (const DynamicProbeCase& dp : pc.dynamic_probes) {
    if (dp.duration) continue;
    if (dp.polarisation == Polarisation::P && res.speed_p == 0.0)
      res.speed_p = static_speed(base, physics, StrainMode::axial_zz, pc.base_relax);
    if (dp.polarisation == Polarisation::S && res.speed_s == 0.0)
      res.speed_s = static_speed(base, physics, StrainMode::shear_xz, pc.base_relax);
  }
  if (pc.static_probes) {
    const StaticProbeCase& sp = *pc.static_probes;
    for (StrainMode mode : {StrainMode::axial_zz, StrainMode::shear_xz, StrainMode::shear_yz}) {
      if (std::find(sp.modes.begin(), sp.modes.end(), mode) == sp.modes.end()) continue;
      const auto ts = clock_type::now();
      StaticModeOutcome s{
          degradation_curve(base, physics, mode, sp.magnitudes, sp.relax, sp.plateau), 0.0};
      s.wall_s = seconds_since(ts);
      const DegradationCurve& d = s.curve;
      log.say(tag + ": static " + to_string(mode) + ": " +
              (d.plateau.found
                   ? "M^e " + fmt(d.plateau.modulus) + " Pa on ξ " + fmt(d.plateau.from, 2) + "–" +
                         fmt(d.plateau.to, 2) + ", v " + fmt(d.velocity) + " m/s"
                   : std::string("no plateau")) +
              ", affine " + fmt(d.affine_modulus.front()) + " Pa, " + fmt(s.wall_s, 3) + " s");
      res.statics.push_back(std::move(s));
    }
  }
  if (pc.force_chains && !picture_dir.empty()) {
    const std::size_t drawn = write_force_chains(picture_dir / "force_chains", base);
    log.say(tag + ": force chains of the relaxed state: " + std::to_string(drawn) + " contacts → " +
            (picture_dir / "force_chains.xmf").string());
  }
  DynamicProbeContext context{res.speed_p, res.speed_s, nullptr, res.mean_diameter, spectral};
  const auto t_controls = clock_type::now();
  res.controls = no_signal_controls(pc, base, physics, context, tag, log);
  res.controls_s = seconds_since(t_controls);
  context.controls = &res.controls;
  for (const DynamicProbeCase& dp : pc.dynamic_probes)
    res.dynamics.push_back(run_dynamic_probe(base, physics, dp, context, tag, log, picture_dir));
  res.wall_s = seconds_since(t0);
  return res;
}

} // namespace granwave::probes
