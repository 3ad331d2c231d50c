// The probe pipeline of one checkpointed state (SCIENCE §5, §6): base relaxation, static
// probes, no-signal controls, dynamic probes and their analyses, as plain result structs.
// `granwave probe`, `granwave propagate` and `granwave verify` all call these entry points, so
// what is verified is what users run.
#pragma once

#include "probes/analysis.hpp"
#include "probes/branches.hpp"
#include "probes/dynamic_probe.hpp"
#include "probes/probe_case.hpp"
#include "probes/static_probe.hpp"
#include "src/stress.hpp"

#include <array>
#include <complex>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

namespace granwave::probes {

// Progress lines and warnings of a pipeline run (one line each, no trailing newline).
struct ProbeLog {
  std::function<void(const std::string&)> say = [](const std::string&) {};
  std::function<void(const std::string&)> warn = [](const std::string&) {};
  // Progress lines of the long dynamic runs (probes, controls), ~every 10 s of wall time;
  // empty: the runs neither time nor print their progress.
  std::function<void(const std::string&)> progress;
};

// ---- frequency domain ---------------------------------------------------------------------

// The analysis of a spatial-mode record, as every probe case gets it unless a test or a
// verification row asks otherwise: Hann window, 4× zero padding, Lorentzian fits above two
// record bins (the window's DC leakage), v⁰ over k d̄ ≤ 0.5 (at least 2 modes).
struct SpectralAnalysisSettings {
  Window window = Window::hann;
  std::size_t padding = 4;                // padded length / record length [-]
  double min_frequency_bins = 2.0;        // fits start this many record bins 2π/T above 0 [-]
  double long_wavelength_kd = 0.5;        // v⁰ from the modes with k d̄ ≤ this [-]
  std::size_t long_wavelength_points = 2; // and at least this many modes [-]
  BranchSettings branches;                // (min_frequency is set from min_frequency_bins)
};

struct FrequencyDomainResult {
  Spectrum longitudinal, transverse; // S_l(k, ω), S_t(k, ω)
  Spectrum rotational;               // β Σ_axes |(Rω)_k(ω)|², the rotational kinetic energy
  std::vector<Branch> branches;      // of S_l (P) or S_t (S): acoustic first, then optical
  Dispersion dispersion;             // the acoustic branch
  double sample_interval = 0.0;      // [s]
  std::vector<double> sample_times;  // [s]
  double long_wavelength_velocity = 0.0; // v⁰ [m/s]
  std::vector<double> density_of_states; // D(ω) on longitudinal.frequency, normalised [s/rad]
  std::size_t samples = 0;               // record length [-]
  double record_bin = 0.0;               // 2π/T [rad/s]
};

// The records of one run: per wavenumber k_n, the three components of v_k(t) and of the
// surface-speed modes (Rω)_k(t) (may be empty), sampled at `sample_interval`.
struct ModeRecords {
  std::vector<double> wavenumber;                                         // k [1/m]
  std::array<std::vector<std::vector<std::complex<double>>>, 3> velocity; // [axis][k][t] [m/s]
  std::array<std::vector<std::vector<std::complex<double>>>, 3> spin;     // [axis][k][t] [m/s]
  double sample_interval = 0.0;                                           // [s]
  std::vector<double> time;                                               // sample times [s]
  double rotational_weight = 0.4; // β = I/(m R²): 2/5 for solid spheres [-]
};
ModeRecords mode_records(const SpatialModeRecorder& modes, double sample_interval);

// S_l, S_t, the rotational spectrum, the branches of the polarisation's spectrum (the acoustic
// one gives the dispersion and v⁰) and the vDOS of one run. `axis`: 2 for P (longitudinal), 0
// for S (transverse). `mean_diameter` d̄ [m] sets the k range of v⁰. `skipped` marks the k that
// are reciprocal vectors 2πm/L_RV of a stacked RV (all copies in phase: the RV's own modes, no
// line of the column's branches): the branches pass over them.
FrequencyDomainResult analyse_spatial_modes(const ModeRecords& records, int axis,
                                            double mean_diameter, const std::vector<bool>& skipped,
                                            const SpectralAnalysisSettings& settings = {});

// The modes 2πm/L_RV of a column of `copies` RVs among k_n = 2πn/L, n = 1 … modes.
std::vector<bool> reciprocal_modes(std::size_t modes, int copies);

// ---- time domain --------------------------------------------------------------------------

struct TimeDomainResult {
  std::vector<TravelPoint> points; // peak-to-peak t_a and v = L/t_a per receiver
  double far_velocity = 0.0;       // v at the farthest receiver [m/s] (NaN: none)
  double slope_velocity = 0.0;     // 1/slope of t_a(L) by least squares [m/s] (NaN: < 3)
};

// Receivers from the source to one RV before the held layer (its reflection, and the first
// RV's near field, skipped, would distort the first peak).
TimeDomainResult analyse_layers(const LayerVelocityRecorder& layers, double sample_interval,
                                int axis, double layer_width, double column_length,
                                double rv_length);

// ---- dynamic probes of a state ------------------------------------------------------------

// The runs of one dynamic probe: time domain (held column) and/or frequency domain (the case's
// spectral_boundary), with lengths from the static speed estimates unless the case sets a
// duration.
struct PlannedRun {
  bool time_domain = true;
  ColumnBoundary boundary = ColumnBoundary::held;
  std::int64_t steps = 0;
};
std::vector<PlannedRun> planned_runs(const DynamicProbeCase& probe, double rv_height,
                                     double speed_p, double speed_s, double time_step);

// No-signal control (SCIENCE §6), one per column (N_RV, boundary, layer width) that a probe
// runs on, as long as the longest run on it.
using ControlKey = std::tuple<int, ColumnBoundary, double>;
struct ControlResult {
  std::int64_t steps = 0;
  std::size_t particles = 0;
  double max_speed = 0.0;    // highest free-particle speed at the samples [m/s]
  long contacts_changed = 0; // touching status changed between start and end [-]
  double wall_s = 0.0;       // [s]
};
using Controls = std::map<ControlKey, ControlResult>;

struct DynamicProbeOutcome {
  std::string name;
  int axis = 2; // 2: P (z), 0: S (x)
  std::size_t particles = 0;
  std::optional<TimeDomainResult> time_domain;
  std::optional<FrequencyDomainResult> frequency_domain;
  std::int64_t time_domain_steps = 0, frequency_domain_steps = 0;
  double rest_speed = 0.0;        // the control's max speed on this probe's columns [m/s]
  double rest_ratio = 0.0;        // rest_speed / the source's peak speed [-]
  long rest_contacts_changed = 0; // contacts the control opened or closed [-]
  long contacts_changed = 0;      // contacts the probe's runs opened or closed [-]
  std::size_t contacts = 0;       // touching in the column at the start [-]
  double dem_s = 0.0, recording_s = 0.0, analysis_s = 0.0, wall_s = 0.0; // [s]
};

// Everything a probe run needs besides the case: the static speed estimates that size the
// runs, the controls (none: the rest check is skipped, as for verification crystals that
// start exactly at rest), d̄ and the spectral analysis settings.
struct DynamicProbeContext {
  double speed_p = 0.0, speed_s = 0.0; // [m/s]; 0 where no probe needs it
  const Controls* controls = nullptr;
  double mean_diameter = 0.0; // d̄ [m]
  SpectralAnalysisSettings spectral;
};

// Runs the controls of every column that the probes of `probe_case` use.
Controls no_signal_controls(const ProbeCase& probe_case, const State& base, const Physics& physics,
                            const DynamicProbeContext& context, const std::string& tag,
                            const ProbeLog& log);

// One dynamic probe on the column of `probe.copies` copies of `base`. Throws
// std::runtime_error when the controls show a column not at rest (> 1e-2 × the source's peak
// speed).
// A probe with `snapshots` writes its XDMF movies into `picture_dir` (empty: no pictures):
// <probe>_time_domain_snapshots.h5/.xmf and <probe>_frequency_domain_snapshots.h5/.xmf.
DynamicProbeOutcome run_dynamic_probe(const State& base, const Physics& physics,
                                      const DynamicProbeCase& probe,
                                      const DynamicProbeContext& context, const std::string& tag,
                                      const ProbeLog& log,
                                      const std::filesystem::path& picture_dir = {});

// ---- the whole state -----------------------------------------------------------------------

struct StaticModeOutcome {
  DegradationCurve curve;
  double wall_s = 0.0;
};

struct StateProbeResult {
  Measures base; // of the relaxed base state
  RelaxOutcome base_relax;
  double base_relax_s = 0.0;  // [s]
  double bulk_density = 0.0;  // [kg/m³]
  double mean_diameter = 0.0; // [m]
  double rv_height = 0.0;     // h_zz [m]
  std::size_t particles = 0;
  double time_step = 0.0;              // [s]
  double speed_p = 0.0, speed_s = 0.0; // static estimates sizing the runs [m/s]
  std::vector<StaticModeOutcome> statics;
  Controls controls;
  double controls_s = 0.0; // [s]
  std::vector<DynamicProbeOutcome> dynamics;
  double wall_s = 0.0; // [s]
};

// Relaxes `base` (SCIENCE §5, §6: the case's base relaxation), starts it at rest and runs every
// probe of the case on it. `tag` prefixes the log lines.
// `picture_dir` (empty: none) receives the pictures the case asks for: force_chains.h5/.xmf of
// the relaxed base state and the probes' snapshot movies.
StateProbeResult probe_state(State base, const Physics& physics, const ProbeCase& probe_case,
                             const std::string& tag, const ProbeLog& log,
                             const SpectralAnalysisSettings& spectral = {},
                             const std::filesystem::path& picture_dir = {});

double mean_diameter(const State& state); // d̄ = ⟨2R⟩ [m]

} // namespace granwave::probes
