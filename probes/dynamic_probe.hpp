// Dynamic probes (SCIENCE §6): a column of N copies of an RV along its third cell vector with
// every contact kept (those across the RV's z boundary become internal pairs between
// neighbouring copies, copy N ↔ copy 1 through the column's periodic image), a source layer
// driven by a signal (kinematic, rotations held, back at r0 after one period), and the
// recorders of recorders.hpp sampling every M steps.
//
// Two boundary treatments, one per kind of analysis:
// - held (SCIENCE §6, time domain): the source layer stays held at r0 after the signal and the
//   last layer is held, which blocks the wrap-around path. The free part is then a fixed–fixed
//   column whose standing modes sin(jπz/L') (L' = L − d̄) do not coincide with the probed plane
//   waves e^{−ikz}, k = 2πn/L: each v_k(t) mixes several of them (shifted by ≈ π/L), which
//   biases a Lorentzian fit of S(k, ω) by ~1 % on a 160-plane crystal column.
// - periodic (frequency domain): the source layer is released after the signal and no layer is
//   held, so the column evolves as the periodic ring of length L, whose normal modes are
//   exactly the plane waves of k = 2πn/L: one line per k in S(k, ω).
#pragma once

#include "probes/recorders.hpp"
#include "src/physics.hpp"
#include "src/state.hpp"

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

namespace granwave::probes {

// N copies of `rv` stacked along h.col(2); contact keys (i, j, shift) and their history map to
// (i + c n, j + ((c + s_z) mod N) n, (s_x, s_y, ⌊(c + s_z)/N⌋)), so every branch vector and
// force is unchanged. The neighbour list is rebuilt (histories carried) and forces evaluated.
State build_column(const State& rv, const Physics& physics, int copies);

enum class SignalShape { impulse, cosine, sine };

struct Signal {
  SignalShape shape = SignalShape::cosine;
  double amplitude = 0.0;         // A [m]
  double frequency = 0.0;         // f = ω/2π [Hz] (unused by the impulse)
  Vec3 direction = Vec3::UnitZ(); // z: P wave, x: S wave
};

// Source displacement u(t) [m]: impulse A for 0 < t ≤ Δt; cosine A(1 − cos ωt) and sine
// A sin ωt for 0 ≤ t ≤ 2π/ω; zero otherwise (held at r0 after the signal).
double signal_displacement(const Signal& signal, double t, double time_step);

// Highest source speed |u(t + Δt) − u(t)|/Δt over the steps of the signal [m/s]: the scale of
// the no-signal control's tolerance (SCIENCE §6).
double peak_source_speed(const Signal& signal, double time_step);

enum class ColumnBoundary { held, periodic };

struct DynamicProbeSettings {
  Signal signal;
  ColumnBoundary boundary = ColumnBoundary::held;
  std::int64_t steps = 0;       // run length
  double max_frequency = 0.0;   // highest frequency of interest [Hz] → sampling interval
  double layer_width = 0.0;     // receiver layer width, also source/fixed layer width (d̄) [m]
  int max_mode = 0;             // n_max of the spatial modes (0: no mode recorder)
  bool record_layers = true;    // per-layer velocities (time-domain analyses)
  bool track_max_speed = false; // max |v_i| of the free particles at the samples (controls)
  // Pictures: on_snapshot(t, column) every snapshot_every steps (from step 0) when set; unset,
  // the run does nothing for it.
  std::int64_t snapshot_every = 0;
  std::function<void(double, const State&)> on_snapshot;
  // Progress of a long run (progress.hpp): at most one line per progress_interval seconds of
  // wall time to `progress`, named `progress_name`; unset, nothing is printed or timed.
  std::function<void(const std::string&)> progress;
  std::string progress_name = "dynamic probe";
  double progress_interval = 10.0;       // [s]
  std::int64_t progress_check_steps = 0; // clock read every N steps (0: from the particle count)
};

struct DynamicProbeResult {
  LayerVelocityRecorder layers; // layer 0 is the source
  std::optional<SpatialModeRecorder> modes;
  std::int64_t sample_every = 1;   // M [steps]
  double sample_interval = 0.0;    // M Δt [s]
  double max_source_speed = 0.0;   // [m/s]
  double max_particle_speed = 0.0; // max |v_i| of the free particles over the samples [m/s]
  long contacts_opened = 0, contacts_closed = 0; // touching status changed, start vs end
  std::size_t contacts_touching = 0;             // touching at the start
  std::size_t particles = 0;
  double run_seconds = 0.0;       // wall time of the whole run [s]
  double recording_seconds = 0.0; // of which in the recorders [s]
};

// Runs the probe on a copy of `column` (undamped: physics.damping is ignored). Throws
// std::invalid_argument for a frequency above the Nyquist of Δt or a non-positive layer width.
DynamicProbeResult dynamic_probe(const State& column, const Physics& physics,
                                 const DynamicProbeSettings& settings);

double mean_overlap(const State& state); // ⟨δ⟩ over touching contacts [m]
// The unit of signal amplitudes [m]: mean_overlap; on a bonded list at least 1e-4 ⟨R⟩ (a
// lattice at zero pre-force has no overlap to scale with, and its linear springs make any
// amplitude linear). 1e-6 ⟨R⟩ was too small: the rest state's rounding noise (free speeds of
// 2e-11 m/s on the bonded SC [001] column) broadened the line at k s = π/2 and moved its fit
// by 1.2e-3; 100 × the amplitude moved it back to 6e-6 of the Bloch line.
double amplitude_scale(const State& state);

} // namespace granwave::probes
