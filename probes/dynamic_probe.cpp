// Dynamic probes (SCIENCE §6): column building, signals, the driven run with recorders.
#include "probes/dynamic_probe.hpp"

#include "probes/progress.hpp"
#include "src/integrator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>
#include <tuple>

namespace granwave::probes {

namespace {

constexpr double pi = std::numbers::pi;

int floor_div(int a, int b) {
  return a >= 0 ? a / b : -((-a + b - 1) / b);
}

} // namespace

State build_column(const State& rv, const Physics& physics, int copies) {
  if (copies < 1) throw std::invalid_argument("column: the number of RV copies must be ≥ 1");
  const std::size_t n = rv.particles.size();
  if (n == 0) throw std::invalid_argument("column: the RV has no particles");
  State col;
  col.cell = rv.cell;
  col.cell.velocity_gradient.setZero();
  col.cell.h.col(2) *= static_cast<double>(copies);
  col.neighbors.skin = rv.neighbors.skin;
  col.time = rv.time;
  col.step = rv.step;
  const Vec3 c3 = rv.cell.h.col(2);
  Particles& p = col.particles;
  p.resize(n * static_cast<std::size_t>(copies));
  for (int c = 0; c < copies; ++c)
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t q = static_cast<std::size_t>(c) * n + k;
      p.position[q] = rv.particles.position[k] + static_cast<double>(c) * c3;
      p.velocity[q] = rv.particles.velocity[k];
      p.angular_velocity[q] = rv.particles.angular_velocity[k];
      p.force[q] = rv.particles.force[k];
      p.torque[q] = rv.particles.torque[k];
      p.radius[q] = rv.particles.radius[k];
      p.mass[q] = rv.particles.mass[k];
      p.inertia[q] = rv.particles.inertia[k];
      p.motion[q] = rv.particles.motion[k];
      p.id[q] = static_cast<std::int32_t>(static_cast<std::size_t>(c) * n) + rv.particles.id[k];
    }
  const ContactList& in = rv.contacts;
  ContactList& out = col.contacts;
  for (int c = 0; c < copies; ++c)
    for (std::size_t k = 0; k < in.size(); ++k) {
      if (!in.touching(k)) continue; // the rebuild below finds the untouched candidates
      const int target = c + in.shift[k].z();
      const int copy_j = ((target % copies) + copies) % copies;
      auto i = static_cast<std::int32_t>(static_cast<std::size_t>(c) * n +
                                         static_cast<std::size_t>(in.i[k]));
      auto j = static_cast<std::int32_t>(static_cast<std::size_t>(copy_j) * n +
                                         static_cast<std::size_t>(in.j[k]));
      IVec3 s(in.shift[k].x(), in.shift[k].y(), floor_div(target, copies));
      out.push_back_key(i, j, s);
      const std::size_t o = out.size() - 1;
      out.copy_state(o, in, k);
      if (!canonical_pair(i, j, s)) out.flip(o);
    }
  // One build in a spatial order (the copies interleave along the column), then the order is
  // kept: the probe's layers, source and receivers are index lists.
  col.neighbors.spatial_order = true;
  rebuild(col.neighbors, col.particles, col.cell, col.contacts);
  col.neighbors.spatial_order = false;
  // A bonded RV (fixed list of its nearest pairs) gives a bonded column: the rebuild found the
  // same pairs between the copies (its skin stops short of the second neighbours).
  col.neighbors.fixed = rv.neighbors.fixed;
  prepare(col, physics);
  return col;
}

double signal_displacement(const Signal& signal, double t, double time_step) {
  const double a = signal.amplitude;
  if (signal.shape == SignalShape::impulse)
    return (t > 0.0 && t <= time_step * (1.0 + 1e-9)) ? a : 0.0;
  const double w = 2.0 * pi * signal.frequency;
  if (t < 0.0 || t > 1.0 / signal.frequency) return 0.0;
  return signal.shape == SignalShape::cosine ? a * (1.0 - std::cos(w * t)) : a * std::sin(w * t);
}

double peak_source_speed(const Signal& signal, double time_step) {
  const double end =
      signal.shape == SignalShape::impulse ? 2.0 * time_step : 1.0 / signal.frequency;
  double peak = 0.0;
  for (std::int64_t n = 0; static_cast<double>(n) * time_step < end * (1.0 - 1e-12); ++n) {
    const double t = static_cast<double>(n) * time_step;
    peak = std::max(peak, std::abs(signal_displacement(signal, t + time_step, time_step) -
                                   signal_displacement(signal, t, time_step)) /
                              time_step);
  }
  return peak;
}

double amplitude_scale(const State& state) {
  const double overlap = mean_overlap(state);
  if (!state.neighbors.fixed || state.particles.size() == 0) return overlap;
  // Touching bonds hold overlaps of rounding size (±1e-19 m) either way: not a scale.
  double radius = 0.0;
  for (double r : state.particles.radius)
    radius += r;
  return std::max(overlap, 1e-4 * radius / static_cast<double>(state.particles.size()));
}

double mean_overlap(const State& state) {
  double sum = 0.0;
  long count = 0;
  for (std::size_t c = 0; c < state.contacts.size(); ++c)
    if (state.contacts.touching(c) && state.contacts.overlap[c] > 0.0) {
      sum += state.contacts.overlap[c];
      ++count;
    }
  return count ? sum / static_cast<double>(count) : 0.0;
}

namespace {

using Key = std::tuple<std::int32_t, std::int32_t, int, int, int>;

// Keys of touching contacts that survive re-wrapping of particles by a rebuild: (i, j) and which
// image of j, the lattice vector h⁻¹(d − (x⁰_j − x⁰_i)) from the positions x⁰ at the start
// (rounding the branch d in cell units alone is ambiguous where it is half a cell, as between
// neighbours in a cell one lattice period wide). Bonds of a fixed list always touch (their
// overlaps at zero pre-force are rounding, ±1e-19 m).
std::map<Key, bool> touching_keys(const State& s, const std::vector<Vec3>& start) {
  std::map<Key, bool> keys;
  const Mat3 h_inv = s.cell.h.inverse();
  for (std::size_t c = 0; c < s.contacts.size(); ++c) {
    if (!(s.contacts.overlap[c] > 0.0) && !s.neighbors.fixed) continue;
    const Vec3 f =
        h_inv * (contact_branch(s, c) - (start[s.contacts.j[c]] - start[s.contacts.i[c]]));
    keys[{s.contacts.i[c], s.contacts.j[c], static_cast<int>(std::lround(f.x())),
          static_cast<int>(std::lround(f.y())), static_cast<int>(std::lround(f.z()))}] = true;
  }
  return keys;
}

} // namespace

DynamicProbeResult dynamic_probe(const State& column, const Physics& physics,
                                 const DynamicProbeSettings& settings) {
  const double dt = physics.time_step;
  if (!(dt > 0.0)) throw std::invalid_argument("dynamic probe: Δt must be > 0");
  if (!(settings.layer_width > 0.0))
    throw std::invalid_argument("dynamic probe: the layer width must be > 0");
  const Signal& sig = settings.signal;
  if (sig.shape != SignalShape::impulse && sig.frequency > 0.5 / dt)
    throw std::invalid_argument("dynamic probe: signal frequency above the Nyquist of Δt");
  if (sig.shape != SignalShape::impulse && !(sig.frequency > 0.0))
    throw std::invalid_argument("dynamic probe: signal frequency must be > 0");
  State s = column;
  Physics undamped = physics;
  undamped.damping = 0.0;
  s.cell.velocity_gradient.setZero();
  Particles& p = s.particles;
  const double height = s.cell.h(2, 2);
  const double w = settings.layer_width;
  std::vector<std::size_t> source, fixed;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const double z = p.position[k].z();
    if (z < w)
      source.push_back(k);
    else if (z >= height - w)
      fixed.push_back(k);
  }
  const bool held = settings.boundary == ColumnBoundary::held;
  if (source.empty() || (held && fixed.empty()))
    throw std::invalid_argument("dynamic probe: empty source or fixed layer");
  const std::vector<Motion> motion = p.motion;
  for (std::size_t k : source)
    p.motion[k] = Motion::kinematic;
  if (held)
    for (std::size_t k : fixed) {
      p.motion[k] = Motion::kinematic;
      p.velocity[k].setZero();
      p.angular_velocity[k].setZero();
    }
  DynamicProbeResult r;
  r.particles = p.size();
  const double f_max = settings.max_frequency > 0.0 ? settings.max_frequency : 0.25 / dt;
  r.sample_every = sampling_interval_steps(f_max, dt);
  r.sample_interval = static_cast<double>(r.sample_every) * dt;
  const auto layers = static_cast<std::size_t>(std::floor(height / w));
  if (settings.record_layers) r.layers = LayerVelocityRecorder(p, 0.0, w, layers);
  if (settings.max_mode > 0) r.modes.emplace(p, height, settings.max_mode);
  const std::vector<Vec3> start = s.particles.position.to_vector();
  const auto before = touching_keys(s, start);
  const Vec3 dir = sig.direction.normalized();
  // The source is back at r0 with zero velocity from this time on (impulse: up one step, back
  // the next).
  const double signal_end = sig.shape == SignalShape::impulse ? 2.0 * dt : 1.0 / sig.frequency;
  bool driving = true;
  using clock = std::chrono::steady_clock;
  const auto run_start = clock::now();
  clock::duration recording{};
  ProgressMeter progress(settings.progress_name, settings.steps, dt, settings.progress,
                         settings.progress_check_steps > 0 ? settings.progress_check_steps
                                                           : progress_check_every(p.size()),
                         settings.progress_interval);
  for (std::int64_t step = 0; step < settings.steps; ++step) {
    const double t = static_cast<double>(step) * dt;
    if (driving && !held && t >= signal_end * (1.0 - 1e-12)) {
      for (std::size_t k : source) {
        p.motion[k] = motion[k];
        p.velocity[k].setZero();
      }
      driving = false;
    }
    if (driving) {
      // Velocity that moves the source from u(t) to u(t + Δt) exactly in this step's drift.
      const double v =
          (signal_displacement(sig, t + dt, dt) - signal_displacement(sig, t, dt)) / dt;
      r.max_source_speed = std::max(r.max_source_speed, std::abs(v));
      for (std::size_t k : source) {
        p.velocity[k] = v * dir;
        p.angular_velocity[k].setZero();
      }
    }
    if (step % r.sample_every == 0) {
      const auto t0 = clock::now();
      if (settings.record_layers) r.layers.record(s);
      if (r.modes) r.modes->record(s);
      if (settings.track_max_speed)
        for (std::size_t k = 0; k < p.size(); ++k)
          if (p.motion[k] != Motion::kinematic)
            r.max_particle_speed = std::max(r.max_particle_speed, p.velocity[k].norm());
      recording += clock::now() - t0;
    }
    if (settings.on_snapshot && settings.snapshot_every > 0 && step % settings.snapshot_every == 0)
      settings.on_snapshot(t, s);
    advance(s, undamped);
    progress.update(step + 1);
  }
  r.run_seconds = std::chrono::duration<double>(clock::now() - run_start).count();
  r.recording_seconds = std::chrono::duration<double>(recording).count();
  r.contacts_touching = before.size();
  const auto after = touching_keys(s, start);
  for (const auto& [k, v] : before)
    if (!after.count(k)) ++r.contacts_opened;
  for (const auto& [k, v] : after)
    if (!before.count(k)) ++r.contacts_closed;
  return r;
}

} // namespace granwave::probes
