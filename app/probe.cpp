// `granwave probe PROBES.yaml`: static and dynamic probes (SCIENCE §5, §6) at every checkpoint of
// a probe case. States are probed in parallel (std::threads, one OpenMP thread each); each
// finished state's folder appears at once (written as <stem>.partial/ and renamed), so --resume
// skips the finished ones. Every input is checked before anything is written.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <mutex>
#include <numbers>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <tuple>

#include <omp.h>

#include "app/commands.hpp"
#include "granwave_version.hpp"
#include "probes/analysis.hpp"
#include "probes/probe_case.hpp"
#include "src/build_state.hpp"
#include "src/checkpoint.hpp"
#include "src/integrator.hpp"
#include "src/results_writer.hpp"
#include "src/stress.hpp"

namespace granwave::app {
namespace {

namespace fs = std::filesystem;
using namespace granwave::probes;
using clock_type = std::chrono::steady_clock;

const char* probe_help =
    "usage: granwave probe PROBES.yaml [--out DIR] [--resume]\n\n"
    "Static and dynamic probes at the checkpoints listed in a probe case (keys: cases/README.md).\n"
    "Output folder (default out/<name>):\n"
    "  summary.csv / .h5          one row per state: p', ρ_b, moduli, v_p, v_s (static), v⁰\n"
    "                             and time-domain speeds per dynamic probe, the no-signal\n"
    "                             control (<probe>_rest_ratio), cost and wall times\n"
    "  <state>/static_<mode>.*    degradation curve: modulus vs ξ (relaxed, affine, ±ξ)\n"
    "  <state>/<probe>_travel.*   time domain: travel time and v = L/t_a vs distance\n"
    "  <state>/<probe>_dispersion.*  ω(k), γ(k), phase and group velocity, fit quality\n"
    "  <state>/<probe>_spectrum.* S_l(k, ω), S_t(k, ω) (long form)\n"
    "  <state>/<probe>_vdos.*     D(ω), normalised\n"
    "  *.png                      spectra, v(L), v(k), normalised dispersion, vDOS, v vs p'\n"
    "Before the dynamic probes of a state, each column runs without signal for its longest probe;\n"
    "a probe stops with an error when that control exceeds 1e-2 × its source's peak speed.\n"
    "Affine moduli: see the 'affine_modulus' attribute of static_<mode>.h5 and probes/README.md.\n"
    "--resume skips the states whose folder is complete.\n";

double seconds_since(clock_type::time_point t0) {
  return std::chrono::duration<double>(clock_type::now() - t0).count();
}

std::mutex log_mutex;
void say(const std::string& line) {
  const std::lock_guard<std::mutex> lock(log_mutex);
  std::cout << line << std::endl;
}
void warn(const std::string& line) {
  const std::lock_guard<std::mutex> lock(log_mutex);
  std::cerr << "granwave probe: warning: " << line << std::endl;
}

std::string fmt(double v, int digits = 4) {
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}

// A checkpoint read and prepared with the scene's physics and time step.
struct LoadedState {
  fs::path file;
  Simulation sim;
  int branch = 0;             // from a strain-path checkpoint name state_b<branch>_e<e_a>
  double axial_strain = std::numeric_limits<double>::quiet_NaN();
};

LoadedState load_state(const fs::path& file, std::size_t index, const Scene& scene, const ProbeCase& pc) {
  CheckpointMeta meta;
  State state;
  try {
    state = read_checkpoint(file, &meta);
  } catch (const InputError& e) {  // missing, not HDF5, not a checkpoint
    throw InputError(pc.file.string() + ": key 'checkpoints[" + std::to_string(index) + "]': " + e.what());
  }
  if (meta.scene_name != scene.name)
    throw InputError(file.string() + ": checkpoint of scene '" + meta.scene_name + "', not of '" +
                     scene.name + "' (" + pc.scene.string() + ", key 'scene' of " +
                     pc.file.string() + ")");
  LoadedState l;
  l.file = file;
  std::ostringstream log;  // Δt estimates: Δt itself is printed and goes to the summary
  l.sim = simulation_from_state(scene, std::move(state), log);
  check_frequencies(pc, l.sim.physics.time_step, file);
  static const std::regex name(R"(state_b(\d+)_e([0-9.eE+-]+))");
  std::smatch m;
  const std::string stem = file.stem().string();
  if (std::regex_match(stem, m, name)) {
    l.branch = std::stoi(m[1]);
    l.axial_strain = std::stod(m[2]);
  }
  return l;
}

// Mean diameter d̄ [m].
double mean_diameter(const State& s) {
  double sum = 0.0;
  for (double r : s.particles.radius) sum += 2.0 * r;
  return sum / static_cast<double>(s.particles.size());
}

// Wave-speed estimate √(M/ρ_b) from the relaxed modulus at ξ = ±1e-6 (on the elastic plateau of
// these packings): below the dynamic speeds (SCIENCE §7), so run lengths derived from it are
// long enough [m/s].
double static_speed(const State& base, const Physics& physics, StrainMode mode, const RelaxSettings& relax) {
  const DegradationCurve d = degradation_curve(base, physics, mode, {1e-6}, relax);
  if (!(d.modulus.front() > 0.0))
    throw std::runtime_error("the relaxed " + to_string(mode) + " modulus at ξ = 1e-6 is not positive (" +
                             std::to_string(d.modulus.front()) +
                             " Pa): no wave-speed estimate for the run length; set dynamic[].duration");
  return std::sqrt(d.modulus.front() / d.bulk_density);
}

// The summary row of one state: (column, value) in a fixed order for a given probe case.
struct Summary {
  std::vector<Column> columns;
  std::vector<double> values;
  void add(const std::string& name, const std::string& unit, double v) {
    columns.push_back({name, unit});
    values.push_back(v);
  }
};

std::map<std::string, std::string> attributes(const ProbeCase& pc, const fs::path& state) {
  return {{"probe_case", pc.file.string()},  {"scene", pc.scene.string()},
          {"checkpoint", state.string()},   {"git_hash", git_hash},
          {"created_by", std::string("granwave ") + version_string}};
}

// What the affine columns are (probes/README.md, verification/affine_moduli.md).
const char* affine_moduli_meaning =
    "unrelaxed (affine) modulus of the same ±ξ increment: every particle held at the affine "
    "position, spinning with the increment's rigid rotation W = (L - L^T)/2, contacts evaluated "
    "once, no relaxation. The contacts see the symmetric strain only, so this is the modulus of "
    "verification/affine_moduli.md (Born term plus pre-force terms of the contact sums, as the "
    "verification rows check them) plus the turn of the pre-stress by W (G_xz: -(sigma_zz - "
    "sigma_xx)/2, G_yz: -(sigma_zz - sigma_yy)/2; M_z: none)";

std::map<std::string, std::string> static_attributes(const ProbeCase& pc, const fs::path& state) {
  std::map<std::string, std::string> a = attributes(pc, state);
  a["affine_modulus"] = affine_moduli_meaning;
  return a;
}

void static_probes(const ProbeCase& pc, const State& base, const Physics& physics,
                   const fs::path& dir, const std::string& tag, Summary& sum) {
  const StaticProbeCase& sp = *pc.static_probes;
  for (StrainMode mode : {StrainMode::axial_zz, StrainMode::shear_xz, StrainMode::shear_yz}) {
    const std::string m = to_string(mode);
    if (std::find(sp.modes.begin(), sp.modes.end(), mode) == sp.modes.end()) continue;
    const auto t0 = clock_type::now();
    const DegradationCurve d = degradation_curve(base, physics, mode, sp.magnitudes, sp.relax, sp.plateau);
    const double wall = seconds_since(t0);
    ResultsTable t(dir, "static_" + m,
                   {{"xi", "1"}, {"modulus", "Pa"}, {"affine_modulus", "Pa"}, {"modulus_plus", "Pa"},
                    {"modulus_minus", "Pa"}, {"degradation", "1"}},
                   static_attributes(pc, tag));
    for (std::size_t i = 0; i < d.magnitude.size(); ++i)
      t.append({d.magnitude[i], d.modulus[i], d.affine_modulus[i], d.modulus_plus[i], d.modulus_minus[i],
                d.degradation.empty() ? std::numeric_limits<double>::quiet_NaN() : d.degradation[i]});
    t.close();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    sum.add(m + "_modulus", "Pa", d.plateau.found ? d.plateau.modulus : nan);
    sum.add(m + "_affine_modulus", "Pa", d.affine_modulus.front());
    sum.add(m + "_plateau_from", "1", d.plateau.found ? d.plateau.from : nan);
    sum.add(m + "_plateau_to", "1", d.plateau.found ? d.plateau.to : nan);
    sum.add(m + "_noise_floor", "Pa", d.noise_floor);
    sum.add(m + "_velocity", "m/s", d.plateau.found ? d.velocity : nan);
    sum.add(m + "_affine_velocity", "m/s", std::sqrt(d.affine_modulus.front() / d.bulk_density));
    sum.add(m + "_wall_s", "s", wall);
    say(tag + ": static " + m + ": " +
        (d.plateau.found ? "M^e " + fmt(d.plateau.modulus) + " Pa on ξ " + fmt(d.plateau.from, 2) + "–" +
                               fmt(d.plateau.to, 2) + ", v " + fmt(d.velocity) + " m/s"
                         : std::string("no plateau")) +
        ", affine " + fmt(d.affine_modulus.front()) + " Pa, " + fmt(wall, 3) + " s");
  }
}

struct DynamicTimes {
  double dem = 0.0, recording = 0.0, analysis = 0.0;
};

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
double all_frequencies(double time_step) { return 0.05 / time_step; }

// The runs of one dynamic probe: time domain (held column) and/or frequency domain (the case's
// spectral_boundary), each with its length from the static speed estimate unless the case
// sets a duration.
struct PlannedRun {
  bool time_domain = true;
  ColumnBoundary boundary = ColumnBoundary::held;
  std::int64_t steps = 0;
};

std::vector<PlannedRun> planned_runs(const DynamicProbeCase& dp, double rv_height, double speed_p,
                                     double speed_s, double time_step) {
  const double length = rv_height * static_cast<double>(dp.copies);
  const double speed = dp.polarisation == Polarisation::P ? speed_p : speed_s;  // a lower bound
  const double period = dp.shape == SignalShape::impulse ? 0.0 : 1.0 / dp.frequency;
  std::vector<PlannedRun> runs;
  // Until the wave, faster than the static estimate, has reached the far end.
  if (dp.wants(Analysis::time_domain))
    runs.push_back({true, ColumnBoundary::held,
                    static_cast<std::int64_t>(dp.duration.value_or(1.2 * length / speed + period) / time_step)});
  // The lowest mode (ω₁ ≈ 2π v/L) completes ≈ 8 periods.
  if (dp.wants(Analysis::dispersion) || dp.wants(Analysis::vdos))
    runs.push_back({false, dp.spectral_boundary,
                    static_cast<std::int64_t>(dp.duration.value_or(8.0 * length / speed + period) / time_step)});
  return runs;
}

// No-signal control (SCIENCE §6): the column of each (N_RV, boundary, layer width) that a probe
// runs on, without a signal, for the longest run on it; the highest free-particle speed seen.
using ControlKey = std::tuple<int, ColumnBoundary, double>;
struct Control {
  std::int64_t steps = 0;
  double max_speed = 0.0;           // [m/s]
  long contacts_changed = 0;        // touching status changed between start and end [-]
  double seconds = 0.0;             // wall time [s]
};

ControlKey control_key(const DynamicProbeCase& dp, const PlannedRun& run, double dbar) {
  return {dp.copies, run.boundary, dp.layer_width.value_or(dbar)};
}

std::map<ControlKey, Control> no_signal_controls(const ProbeCase& pc, const State& base, const Physics& physics,
                                                 double speed_p, double speed_s, const std::string& tag) {
  const double dbar = mean_diameter(base);
  std::map<ControlKey, Control> controls;
  for (const DynamicProbeCase& dp : pc.dynamic_probes)
    for (const PlannedRun& run : planned_runs(dp, base.cell.h(2, 2), speed_p, speed_s, physics.time_step)) {
      Control& c = controls[control_key(dp, run, dbar)];
      c.steps = std::max(c.steps, run.steps);
    }
  for (auto& [key, c] : controls) {
    const auto t0 = clock_type::now();
    const auto& [copies, boundary, width] = key;
    const State column = build_column(base, physics, copies);
    DynamicProbeSettings set;
    set.signal = {SignalShape::impulse, 0.0, 0.0, Vec3::UnitZ()};  // source at rest, held as the boundary requires
    set.boundary = boundary;
    set.steps = c.steps;
    set.max_frequency = all_frequencies(physics.time_step);
    set.layer_width = width;
    set.record_layers = false;
    set.track_max_speed = true;
    const DynamicProbeResult r = dynamic_probe(column, physics, set);
    c.max_speed = r.max_particle_speed;
    c.contacts_changed = r.contacts_opened + r.contacts_closed;
    c.seconds = seconds_since(t0);
    say(tag + ": no-signal control, " + std::to_string(copies) + " × RV " +
        (boundary == ColumnBoundary::held ? "held" : "periodic") + " column, " +
        std::to_string(column.particles.size()) + " particles, " + std::to_string(c.steps) +
        " steps: max particle speed " + fmt(c.max_speed, 3) + " m/s, " + std::to_string(c.contacts_changed) +
        " contacts opened or closed, " + fmt(c.seconds, 3) + " s");
  }
  return controls;
}

void dynamic_probe_of_state(const ProbeCase& pc, const DynamicProbeCase& dp, const State& base,
                            const Physics& physics, double speed_p, double speed_s,
                            const std::map<ControlKey, Control>& controls,
                            const fs::path& dir, const std::string& tag, Summary& sum) {
  const auto t_all = clock_type::now();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const State column = build_column(base, physics, dp.copies);
  const double dt = physics.time_step;
  const double length = column.cell.h(2, 2);
  const double rv_length = base.cell.h(2, 2);
  const double dbar = mean_diameter(base);
  const double width = dp.layer_width.value_or(dbar);
  const int axis = dp.polarisation == Polarisation::P ? 2 : 0;
  Signal signal{dp.shape, dp.amplitude * amplitude_scale(column), dp.frequency, Vec3::Unit(axis)};
  const double f_all = all_frequencies(dt);
  const std::vector<PlannedRun> runs = planned_runs(dp, rv_length, speed_p, speed_s, dt);
  // The column must stay at rest without the signal: below 1e-2 × the source's peak speed
  // (SCIENCE §6), checked before the probe runs.
  const double source_speed = peak_source_speed(signal, dt);
  double rest_speed = 0.0;
  long rest_changed = 0;  // contacts the residual imbalance alone opens or closes: not the signal's doing
  for (const PlannedRun& run : runs) {
    const Control& c = controls.at(control_key(dp, run, dbar));
    rest_speed = std::max(rest_speed, c.max_speed);
    rest_changed = std::max(rest_changed, c.contacts_changed);
  }
  const double rest_ratio = rest_speed / source_speed;
  if (!(rest_ratio <= 1e-2))
    throw std::runtime_error(tag + ": " + dp.name + ": the column without signal is not at rest: its particles reach " +
                             fmt(rest_speed, 3) + " m/s, " + fmt(rest_ratio, 3) +
                             " × the source's peak speed " + fmt(source_speed, 3) +
                             " m/s (SCIENCE §6 allows 1e-2); relax the state further (key 'relax')");
  DynamicTimes times;
  long changed = 0;
  std::size_t touching = 0;  // contacts of the column at the start [-]
  double v_far = nan, v_fit = nan, v0 = nan;

  if (dp.wants(Analysis::time_domain)) {
    DynamicProbeSettings set;
    set.signal = signal;
    set.boundary = ColumnBoundary::held;
    set.layer_width = width;
    set.max_frequency = dp.max_frequency.value_or(
        dp.shape == SignalShape::impulse ? f_all : std::min(f_all, 8.0 * dp.frequency));
    set.steps = runs.front().steps;
    const DynamicProbeResult r = dynamic_probe(column, physics, set);
    changed += r.contacts_opened + r.contacts_closed;
    touching = r.contacts_touching;
    times.dem += r.run_seconds - r.recording_seconds;
    times.recording += r.recording_seconds;
    const auto t0 = clock_type::now();
    std::vector<std::vector<double>> receivers;
    std::vector<double> distances;
    // Receivers from the source to one RV before the held layer, whose reflection (and the
    // first RV's near field, skipped below) would distort the first peak.
    for (std::size_t l = 1; l + 1 < r.layers.layer_mass.size(); ++l) {
      const double distance = static_cast<double>(l) * width;
      if (distance > length - rv_length - width) break;
      receivers.push_back(r.layers.series(l, axis));
      distances.push_back(distance);
    }
    const auto points = travel_velocities(r.layers.series(0, axis), receivers, distances,
                                          r.sample_interval, rv_length);
    times.analysis += seconds_since(t0);
    ResultsTable t(dir, dp.name + "_travel", {{"distance", "m"}, {"travel_time", "s"}, {"velocity", "m/s"}},
                   attributes(pc, tag));
    for (const TravelPoint& p : points) t.append({p.distance, p.travel_time, p.velocity});
    t.close();
    if (!points.empty()) v_far = points.back().velocity;
    v_fit = slope_speed(points);
    say(tag + ": " + dp.name + " time domain: " + std::to_string(r.particles) + " particles, " +
        std::to_string(set.steps) + " steps, " + std::to_string(points.size()) + " receivers, v(L_max) " +
        fmt(v_far) + " m/s, slope of t_a(L) " + fmt(v_fit) + " m/s, " + fmt(r.run_seconds, 3) + " s");
  }
  if (dp.wants(Analysis::dispersion) || dp.wants(Analysis::vdos)) {
    DynamicProbeSettings set;
    set.signal = signal;
    set.boundary = runs.back().boundary;
    set.layer_width = width;
    set.record_layers = false;
    set.max_frequency = dp.max_frequency.value_or(f_all);
    set.max_mode = dp.max_mode.value_or(std::max(1, static_cast<int>(length / (2.0 * dbar))));  // k d̄ ≤ π
    set.steps = runs.back().steps;
    const DynamicProbeResult r = dynamic_probe(column, physics, set);
    changed += r.contacts_opened + r.contacts_closed;
    touching = r.contacts_touching;
    times.dem += r.run_seconds - r.recording_seconds;
    times.recording += r.recording_seconds;
    const auto t0 = clock_type::now();
    const std::size_t samples = r.modes->time.size();
    const std::size_t padded = 4 * samples;
    const Spectrum sl = spectrum(r.modes->wavenumber, r.modes->component_records(2), r.sample_interval,
                                 Window::hann, padded);
    const Spectrum st = add_spectra(
        spectrum(r.modes->wavenumber, r.modes->component_records(0), r.sample_interval, Window::hann, padded),
        spectrum(r.modes->wavenumber, r.modes->component_records(1), r.sample_interval, Window::hann, padded));
    const double dw = 2.0 * std::numbers::pi / (r.sample_interval * static_cast<double>(samples));
    const Dispersion d = dispersion(axis == 2 ? sl : st, 2.0 * dw);
    // v⁰ from c(k) = v⁰ + b k² over k d̄ ≤ 0.5 (at least the first 2 modes): the same k range
    // for every column length.
    std::size_t low = 0;
    while (low < d.wavenumber.size() && d.wavenumber[low] * dbar <= 0.5) ++low;
    v0 = long_wavelength_velocity(d.wavenumber, d.frequency, std::max<std::size_t>(2, low));
    const std::vector<double> dos = vibrational_density_of_states(sl, st, true);
    times.analysis += seconds_since(t0);
    if (dp.wants(Analysis::dispersion)) {
      ResultsTable t(dir, dp.name + "_dispersion",
                     {{"k", "1/m"}, {"omega", "rad/s"}, {"gamma", "rad/s"}, {"phase_velocity", "m/s"},
                      {"group_velocity", "m/s"}, {"r_squared", "1"}},
                     attributes(pc, tag));
      for (std::size_t n = 0; n < d.wavenumber.size(); ++n)
        t.append({d.wavenumber[n], d.frequency[n], d.attenuation[n], d.phase_velocity[n],
                  d.group_velocity[n], d.r_squared[n]});
      t.close();
      // S(k, ω) up to 1.5 × the highest fitted ω, at most ~400 ω bins: enough for the heat map.
      const double top = 1.5 * *std::max_element(d.frequency.begin(), d.frequency.end());
      std::size_t bins = 0;
      while (bins < sl.frequency.size() && sl.frequency[bins] <= top) ++bins;
      const std::size_t stride = std::max<std::size_t>(1, bins / 400);
      ResultsTable s(dir, dp.name + "_spectrum",
                     {{"k", "1/m"}, {"omega", "rad/s"}, {"S_l", "m2/s"}, {"S_t", "m2/s"}},
                     attributes(pc, tag));
      for (std::size_t n = 0; n < sl.wavenumber.size(); ++n)
        for (std::size_t m = 0; m < bins; m += stride)
          s.append({sl.wavenumber[n], sl.frequency[m], sl.power[n][m], st.power[n][m]});
      s.close();
    }
    if (dp.wants(Analysis::vdos)) {
      const std::size_t stride = std::max<std::size_t>(1, dos.size() / 2000);
      ResultsTable t(dir, dp.name + "_vdos", {{"omega", "rad/s"}, {"D", "s/rad"}}, attributes(pc, tag));
      for (std::size_t m = 0; m < dos.size(); m += stride) t.append({sl.frequency[m], dos[m]});
      t.close();
    }
    say(tag + ": " + dp.name + " frequency domain: " + std::to_string(r.particles) + " particles, " +
        std::to_string(set.steps) + " steps, " + std::to_string(d.wavenumber.size()) + " modes, " +
        std::to_string(samples) + " samples, v⁰ " + fmt(v0) + " m/s, " + fmt(r.run_seconds, 3) + " s");
  }
  if (changed > rest_changed)
    warn(tag + ": " + dp.name + ": " + std::to_string(changed) + " of " + std::to_string(touching) +
         " contacts opened or closed during the probe, " +
         std::to_string(rest_changed) + " without signal (the amplitude " + fmt(dp.amplitude, 3) +
         " × mean overlap is not small enough for a linear response)");
  const double wall = seconds_since(t_all);
  const std::string p = dp.name;
  sum.add(p + "_particles", "1", static_cast<double>(column.particles.size()));
  sum.add(p + "_shear", "1", axis == 0 ? 1.0 : 0.0);  // 1: S wave (x), 0: P wave (z)
  sum.add(p + "_v0", "m/s", v0);
  sum.add(p + "_v_far", "m/s", v_far);
  sum.add(p + "_v_slope", "m/s", v_fit);
  sum.add(p + "_contacts", "1", static_cast<double>(touching));
  sum.add(p + "_contacts_changed", "1", static_cast<double>(changed));
  sum.add(p + "_rest_contacts_changed", "1", static_cast<double>(rest_changed));
  sum.add(p + "_rest_speed", "m/s", rest_speed);
  sum.add(p + "_rest_ratio", "1", rest_ratio);
  sum.add(p + "_dem_s", "s", times.dem);
  sum.add(p + "_recording_s", "s", times.recording);
  sum.add(p + "_analysis_s", "s", times.analysis);
  sum.add(p + "_cost_fraction", "1", (times.recording + times.analysis) / times.dem);
  sum.add(p + "_wall_s", "s", wall);
}

// Runs every probe of one state into `dir` (a fresh folder) and returns its summary row.
Summary probe_state(const ProbeCase& pc, LoadedState& ls, std::size_t index, const fs::path& dir) {
  const auto t0 = clock_type::now();
  const std::string tag = ls.file.stem().string();
  State& base = ls.sim.state;
  const Physics& physics = ls.sim.physics;
  const RelaxOutcome relaxed = relax(base, physics, pc.base_relax);
  if (!relaxed.converged)
    warn(tag + ": base relaxation stopped at unbalanced force ratio " + fmt(relaxed.unbalanced_force_ratio, 3) +
         ", torque ratio " + fmt(relaxed.unbalanced_torque_ratio, 3) + " after " + std::to_string(relaxed.steps) +
         " steps (target " + fmt(pc.base_relax.unbalanced_force, 3) + ")");
  // Relaxation stops on the force and torque balance, not on the velocities: rattlers (no contact, so no
  // damping force) keep coasting — up to 0.23 m/s in the demo state at ε_a = 0.11 %, which the
  // no-signal control reports as 0.16 × an impulse's peak source speed. Probes start at rest.
  std::fill(base.particles.velocity.begin(), base.particles.velocity.end(), Vec3::Zero());
  std::fill(base.particles.angular_velocity.begin(), base.particles.angular_velocity.end(), Vec3::Zero());
  prepare(base, physics);
  const Measures m = measure(base);
  Summary sum;
  sum.add("state_index", "1", static_cast<double>(index));
  sum.add("branch", "1", ls.branch);
  sum.add("axial_strain", "1", ls.axial_strain);
  sum.add("p", "Pa", m.mean_stress);
  sum.add("q", "Pa", m.deviatoric_stress);
  sum.add("sigma_zz", "Pa", m.stress(2, 2));
  sum.add("porosity", "1", m.porosity);
  sum.add("bulk_density", "kg/m3", bulk_density(base));
  sum.add("mean_overlap", "m", m.mean_overlap);
  sum.add("mean_diameter", "m", mean_diameter(base));
  sum.add("rv_height", "m", base.cell.h(2, 2));
  sum.add("particles", "1", static_cast<double>(base.particles.size()));
  sum.add("time_step", "s", physics.time_step);
  sum.add("base_unbalanced_force", "1", relaxed.unbalanced_force_ratio);
  sum.add("base_unbalanced_torque", "1", relaxed.unbalanced_torque_ratio);
  sum.add("base_relax_steps", "1", static_cast<double>(relaxed.steps));
  sum.add("base_relax_s", "s", seconds_since(t0));
  say(tag + ": " + std::to_string(base.particles.size()) + " particles, p' " + fmt(m.mean_stress) +
      " Pa, relaxed to force ratio " + fmt(relaxed.unbalanced_force_ratio, 3) + ", torque ratio " +
      fmt(relaxed.unbalanced_torque_ratio, 3) + " in " + std::to_string(relaxed.steps) +
      " steps");
  double speed_p = 0.0, speed_s = 0.0;
  for (const DynamicProbeCase& dp : pc.dynamic_probes) {
    if (dp.duration) continue;
    if (dp.polarisation == Polarisation::P && speed_p == 0.0)
      speed_p = static_speed(base, physics, StrainMode::axial_zz, pc.base_relax);
    if (dp.polarisation == Polarisation::S && speed_s == 0.0)
      speed_s = static_speed(base, physics, StrainMode::shear_xz, pc.base_relax);
  }
  sum.add("estimated_p_speed", "m/s", speed_p);
  sum.add("estimated_s_speed", "m/s", speed_s);
  if (pc.static_probes) static_probes(pc, base, physics, dir, tag, sum);
  const auto t_controls = clock_type::now();
  const auto controls = no_signal_controls(pc, base, physics, speed_p, speed_s, tag);
  sum.add("control_s", "s", seconds_since(t_controls));
  for (const DynamicProbeCase& dp : pc.dynamic_probes)
    dynamic_probe_of_state(pc, dp, base, physics, speed_p, speed_s, controls, dir, tag, sum);
  sum.add("wall_s", "s", seconds_since(t0));
  ResultsTable t(dir, "summary", sum.columns, static_attributes(pc, ls.file));
  t.append(sum.values);
  t.close();
  return sum;
}

// The summary row of a finished state folder (its summary.csv: header, one row).
bool read_summary(const fs::path& dir, Summary& sum) {
  std::ifstream in(dir / "summary.csv");
  std::string header, row;
  if (!std::getline(in, header) || !std::getline(in, row)) return false;
  std::stringstream hs(header), rs(row);
  for (std::string cell; std::getline(hs, cell, ',');) {
    const auto open = cell.rfind(" [");
    sum.columns.push_back({cell.substr(0, open), cell.substr(open + 2, cell.size() - open - 3)});
  }
  for (std::string cell; std::getline(rs, cell, ',');) sum.values.push_back(std::stod(cell));
  return sum.values.size() == sum.columns.size();
}

std::string quoted(const fs::path& p) {
  std::string s = "'";  // built by appends: g++ 12 warns falsely (-Wrestrict) on "'" + string
  s += p.string();
  s += '\'';
  return s;
}

}  // namespace

int probe_command(const std::vector<std::string>& args) {
  const Options o = parse_options("probe", args, {"--out"}, {"--resume", "--help"});
  if (o.has("--help")) {
    std::cout << probe_help;
    return 0;
  }
  if (o.positional.size() != 1) throw InputError("granwave probe: expected one probe case file (see --help)");
  const ProbeCase pc = load_probe_case(o.positional[0]);
  const Scene scene = [&] {
    try {
      return load_scene(pc.scene);
    } catch (const InputError& e) {
      throw InputError(pc.file.string() + ": key 'scene': " + e.what());
    }
  }();
  const fs::path out = o.value("--out", (fs::path("out") / pc.name).string());
  const bool resume = o.has("--resume");

  // Every checkpoint is read and checked (scene, Nyquist) before any output is written.
  std::vector<LoadedState> states;
  for (std::size_t i = 0; i < pc.checkpoints.size(); ++i)
    states.push_back(load_state(pc.checkpoints[i], i, scene, pc));

  std::vector<Summary> rows(states.size());
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < states.size(); ++i) {
    const fs::path dir = out / states[i].file.stem();
    if (resume && read_summary(dir, rows[i])) {
      say(states[i].file.stem().string() + ": finished earlier, skipped (--resume)");
      continue;
    }
    rows[i] = {};
    todo.push_back(i);
  }
  fs::create_directories(out);
  say(pc.name + ": " + std::to_string(states.size()) + " states (" + std::to_string(todo.size()) +
      " to probe), Δt " + fmt(states.front().sim.physics.time_step) + " s, output in " + out.string());

  const int workers = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(pc.threads), todo.size()));
  std::atomic<std::size_t> next{0};
  std::mutex error_mutex;
  std::exception_ptr error;
  auto work = [&] {
    if (workers > 1) omp_set_num_threads(1);  // states in parallel, each on one core
    while (true) {
      const std::size_t k = next.fetch_add(1);
      if (k >= todo.size()) return;
      {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (error) return;
      }
      const std::size_t i = todo[k];
      const fs::path final_dir = out / states[i].file.stem();
      const fs::path partial = out / (states[i].file.stem().string() + ".partial");
      try {
        fs::remove_all(partial);
        fs::create_directories(partial);
        rows[i] = probe_state(pc, states[i], i, partial);
        fs::remove_all(final_dir);
        fs::rename(partial, final_dir);
        say(states[i].file.stem().string() + ": done → " + final_dir.string());
      } catch (...) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w) pool.emplace_back(work);
  if (workers > 0) work();
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);

  std::string list;
  for (const LoadedState& s : states) list += s.file.string() + "\n";
  std::map<std::string, std::string> attrs = static_attributes(pc, "");
  attrs["checkpoints"] = list;
  ResultsTable summary(out, "summary", rows.front().columns, attrs);
  for (const Summary& r : rows) summary.append(r.values);
  summary.close();
  std::string cmd = "/usr/bin/python3 " + quoted(fs::path(GRANWAVE_SOURCE_DIR) / "probes" / "plot_probes.py") +
                    " " + quoted(out) + " > /dev/null 2>&1";
  if (std::system(cmd.c_str()) != 0)
    warn("could not plot with probes/plot_probes.py (needs /usr/bin/python3 with matplotlib)");
  say("wrote " + (out / "summary.csv").string() + ", per-state folders and PNG plots");
  return 0;
}

}  // namespace granwave::app
