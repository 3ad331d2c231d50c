// Recorders for dynamic probes (SCIENCE §6): computed while the run goes, they keep only what
// the analyses need — per-layer mass-weighted velocities (time domain) and the spatial modes
// v_k(t) = Σ_i v_i(t) e^{−i k z_i⁰}, k = 2πn/L, n = 1…n_max (frequency domain).
#pragma once

#include "src/state.hpp"

#include <array>
#include <complex>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace granwave::probes {

using ModeVector = std::array<std::complex<double>, 3>; // (v_k,x, v_k,y, v_k,z) [m/s]

// Steps between samples for a highest frequency of interest f_max [Hz] at time step Δt [s]:
// M = max(1, ⌊1/(r f_max Δt)⌋), r = `samples_per_period` ≥ 2 (Nyquist). Throws
// std::invalid_argument when f_max is above the Nyquist frequency 1/(2Δt) of the time step.
std::int64_t sampling_interval_steps(double max_frequency, double time_step,
                                     double samples_per_period = 2.5);

// Per-layer mass-weighted velocity Σ m_i v_i / Σ m_i; layer ℓ holds the particles with
// z_i⁰ in [origin + ℓ w, origin + (ℓ+1) w); particles outside every layer are ignored.
struct LayerVelocityRecorder {
  std::vector<std::int32_t> layer_of;     // per particle, −1 outside
  std::vector<double> layer_mass;         // Σ m_i per layer [kg]
  std::vector<double> time;               // sample times [s]
  std::vector<std::vector<Vec3>> samples; // per sample, per layer [m/s]

  LayerVelocityRecorder() = default;
  LayerVelocityRecorder(const Particles& particles, double origin, double layer_width,
                        std::size_t layers);
  void record(const State& state);
  // One velocity component of one layer over the samples.
  std::vector<double> series(std::size_t layer, int axis) const;
};

// Direct sum Σ_i v_i e^{−i k_n z_i}, n = 1…n_max, k_n = 2πn/L: O(N n_max), phases by the
// recurrence e^{−ik_n z} = e^{−ik_{n−1} z} e^{−ik_1 z} (one complex product per term, exact to
// a few n_max ε).
std::vector<ModeVector> spatial_modes_direct(const std::vector<double>& z,
                                             const std::vector<Vec3>& velocity, double length,
                                             int max_mode);

// The same sums as a type-1 non-uniform FFT (Greengard & Lee, SIAM Rev. 46 (2004) 443):
// Gaussian spreading of each v_i onto a periodic grid of M_r = 2·M points (M ≥ 2 n_max + 1,
// oversampling R = 2, kernel exp(−x²/4τ) over 2·`spread` points, τ = π·spread/(M² R(R−½))),
// an FFTW real-to-complex transform per component, deconvolution by √(π/τ) e^{n²τ}/M_r.
// O(N·spread + M_r log M_r) per sample, the three components spread in one pass. Error
// relative to Σ|v_i| (measured, 11,000 particles, 52 modes): spread 6: 2e-8, 8: 3e-10,
// 12: 5e-14. The default 8 is, for 11,000 particles, 3e-8 of an incoherent mode's amplitude
// √N|v| (and less of a coherent one), far below any feature of S(k, ω), at 0.6 of the cost of 12.
// The kernel weights depend only on z⁰ (SCIENCE §6) and are computed once.
class SpatialModeTransform {
public:
  SpatialModeTransform(const std::vector<double>& z, double length, int max_mode, int spread = 8);
  ~SpatialModeTransform();
  SpatialModeTransform(const SpatialModeTransform&) = delete;
  SpatialModeTransform& operator=(const SpatialModeTransform&) = delete;
  std::vector<ModeVector> operator()(const std::vector<Vec3>& velocity);
  int grid_size() const { return grid_; }

private:
  int max_mode_, spread_, grid_;
  double tau_;
  std::vector<std::int32_t> first_;   // per particle: first grid index of its kernel
  std::vector<double> weight_;        // per particle, 2·spread kernel values
  std::vector<double> deconvolution_; // per mode n
  double* real_ = nullptr;
  void* complex_ = nullptr;
  void* plan_ = nullptr;
};

// Records v_k(t) on the fly with the fast transform; the phases use z_i⁰ at construction.
struct SpatialModeRecorder {
  std::vector<double> wavenumber;               // k_n [1/m]
  std::vector<double> time;                     // [s]
  std::vector<std::vector<ModeVector>> samples; // per sample, per mode
  // The same sums of the particles' surface speeds R_i ω_i (rotational kinetic energy
  // ½ I ω² = ½ β m |R ω|², β = I/(m R²)): the polarisation of a line in S(k, ω) [m/s].
  std::vector<std::vector<ModeVector>> spin_samples;

  SpatialModeRecorder(const Particles& particles, double length, int max_mode);
  void record(const State& state);
  // Component `axis` of mode n over the samples (a record for power_spectrum).
  std::vector<std::complex<double>> series(std::size_t mode, int axis) const;
  std::vector<std::vector<std::complex<double>>> component_records(int axis) const;
  std::vector<std::vector<std::complex<double>>> spin_records(int axis) const;

private:
  std::vector<double> radius_;
  std::vector<Vec3> surface_speed_; // R_i ω_i of the current sample [m/s]
  std::vector<double> z_;
  double length_;
  std::shared_ptr<SpatialModeTransform> transform_;
};

} // namespace granwave::probes
