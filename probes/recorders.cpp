// Recorders for dynamic probes (SCIENCE §6): layer velocities and spatial modes.
#include "probes/recorders.hpp"

#include <cmath>
#include <fftw3.h>
#include <numbers>
#include <stdexcept>
#include <string>

namespace granwave::probes {

constexpr double pi = std::numbers::pi;

std::int64_t sampling_interval_steps(double max_frequency, double time_step,
                                     double samples_per_period) {
  if (!(max_frequency > 0.0) || !(time_step > 0.0))
    throw std::invalid_argument("sampling interval: frequency and time step must be positive");
  if (max_frequency > 0.5 / time_step)
    throw std::invalid_argument("sampling interval: frequency " + std::to_string(max_frequency) +
                                " Hz is above the Nyquist frequency " +
                                std::to_string(0.5 / time_step) + " Hz of the time step");
  const double m =
      std::floor(1.0 / (std::max(samples_per_period, 2.0) * max_frequency * time_step));
  return std::max<std::int64_t>(1, static_cast<std::int64_t>(m));
}

// ---- layers --------------------------------------------------------------------------------

LayerVelocityRecorder::LayerVelocityRecorder(const Particles& particles, double origin,
                                             double layer_width, std::size_t layers)
    : layer_of(particles.size(), -1), layer_mass(layers, 0.0) {
  if (!(layer_width > 0.0)) throw std::invalid_argument("layer recorder: layer width must be > 0");
  for (std::size_t i = 0; i < particles.size(); ++i) {
    const double s = std::floor((particles.position[i].z() - origin) / layer_width);
    if (s < 0.0 || s >= static_cast<double>(layers)) continue;
    layer_of[i] = static_cast<std::int32_t>(s);
    layer_mass[static_cast<std::size_t>(s)] += particles.mass[i];
  }
}

void LayerVelocityRecorder::record(const State& state) {
  const Particles& p = state.particles;
  std::vector<Vec3> momentum(layer_mass.size(), Vec3::Zero());
  for (std::size_t i = 0; i < layer_of.size(); ++i)
    if (layer_of[i] >= 0)
      momentum[static_cast<std::size_t>(layer_of[i])] += p.mass[i] * p.velocity[i];
  for (std::size_t l = 0; l < momentum.size(); ++l)
    if (layer_mass[l] > 0.0) momentum[l] /= layer_mass[l];
  samples.push_back(std::move(momentum));
  time.push_back(state.time);
}

std::vector<double> LayerVelocityRecorder::series(std::size_t layer, int axis) const {
  std::vector<double> s(samples.size());
  for (std::size_t t = 0; t < samples.size(); ++t)
    s[t] = samples[t][layer][axis];
  return s;
}

// ---- modes: direct sum ---------------------------------------------------------------------

std::vector<ModeVector> spatial_modes_direct(const std::vector<double>& z,
                                             const std::vector<Vec3>& velocity, double length,
                                             int max_mode) {
  std::vector<ModeVector> modes(static_cast<std::size_t>(max_mode), ModeVector{});
  for (std::size_t i = 0; i < z.size(); ++i) {
    const std::complex<double> base = std::polar(1.0, -2.0 * pi * z[i] / length);
    std::complex<double> phase = base;
    for (int n = 0; n < max_mode; ++n) {
      for (int a = 0; a < 3; ++a)
        modes[static_cast<std::size_t>(n)][a] += velocity[i][a] * phase;
      phase *= base;
    }
  }
  return modes;
}

// ---- modes: non-uniform FFT ----------------------------------------------------------------

namespace {

int nice_size(int n) { // smallest 2^a 3^b 5^c ≥ n, even: fast FFTW sizes
  for (int m = std::max(n, 2);; ++m) {
    if (m % 2) continue;
    int r = m;
    for (int f : {2, 3, 5})
      while (r % f == 0)
        r /= f;
    if (r == 1) return m;
  }
}

} // namespace

SpatialModeTransform::SpatialModeTransform(const std::vector<double>& z, double length,
                                           int max_mode, int spread)
    : max_mode_(max_mode), spread_(spread) {
  if (max_mode < 1 || !(length > 0.0) || spread < 1)
    throw std::invalid_argument("spatial modes: need n_max ≥ 1, a positive length and spread ≥ 1");
  constexpr double R = 2.0;
  grid_ = nice_size(std::max(static_cast<int>(R) * (2 * max_mode + 1), 4 * spread));
  const double M = grid_ / R;
  tau_ = pi * spread / (M * M * R * (R - 0.5));
  const double h = 2.0 * pi / grid_;
  const int width = 2 * spread;
  first_.resize(z.size());
  weight_.resize(z.size() * static_cast<std::size_t>(width));
  for (std::size_t i = 0; i < z.size(); ++i) {
    double x = 2.0 * pi * z[i] / length;
    x -= 2.0 * pi * std::floor(x / (2.0 * pi)); // in [0, 2π)
    const int m = std::min(static_cast<int>(std::floor(x / h)), grid_ - 1);
    const int start = m - spread + 1; // ≥ −spread + 1: stored shifted by one period if < 0
    first_[i] = start < 0 ? start + grid_ : start;
    for (int q = 0; q < width; ++q) {
      const double d = x - h * (start + q);
      weight_[i * static_cast<std::size_t>(width) + static_cast<std::size_t>(q)] =
          std::exp(-d * d / (4.0 * tau_));
    }
  }
  deconvolution_.resize(static_cast<std::size_t>(max_mode) + 1);
  for (int n = 0; n <= max_mode; ++n)
    deconvolution_[n] = std::sqrt(pi / tau_) * std::exp(n * n * tau_) / grid_;
  // Three interleaved components per grid point, `width` points past the period that are
  // folded back before the transform (no wrap test in the spreading loop).
  real_ = fftw_alloc_real(3 * static_cast<std::size_t>(grid_ + width));
  complex_ = fftw_alloc_complex(3 * static_cast<std::size_t>(grid_ / 2 + 1));
  const int n[] = {grid_};
  plan_ =
      fftw_plan_many_dft_r2c(1, n, 3, real_, nullptr, 3, 1, static_cast<fftw_complex*>(complex_),
                             nullptr, 3, 1, FFTW_ESTIMATE);
}

SpatialModeTransform::~SpatialModeTransform() {
  fftw_destroy_plan(static_cast<fftw_plan>(plan_));
  fftw_free(real_);
  fftw_free(complex_);
}

std::vector<ModeVector> SpatialModeTransform::operator()(const std::vector<Vec3>& velocity) {
  std::vector<ModeVector> modes(static_cast<std::size_t>(max_mode_), ModeVector{});
  auto* out = static_cast<fftw_complex*>(complex_);
  const std::size_t width = 2 * static_cast<std::size_t>(spread_);
  std::fill(real_, real_ + 3 * (static_cast<std::size_t>(grid_) + width), 0.0);
  // One pass over the particles for the three components: each kernel weight is read once.
  for (std::size_t i = 0; i < first_.size(); ++i) {
    const double cx = velocity[i].x(), cy = velocity[i].y(), cz = velocity[i].z();
    const double* w = &weight_[i * width];
    double* g = real_ + 3 * static_cast<std::size_t>(first_[i]);
    for (std::size_t q = 0; q < width; ++q, g += 3) {
      g[0] += cx * w[q];
      g[1] += cy * w[q];
      g[2] += cz * w[q];
    }
  }
  for (std::size_t j = 0; j < 3 * width; ++j)
    real_[j] += real_[3 * static_cast<std::size_t>(grid_) + j];
  fftw_execute(static_cast<fftw_plan>(plan_)); // per component: Σ_j f_j e^{−2πi jn/M_r}
  for (int n = 1; n <= max_mode_; ++n)
    for (int a = 0; a < 3; ++a) {
      const fftw_complex& c = out[3 * n + a];
      modes[static_cast<std::size_t>(n - 1)][a] =
          deconvolution_[n] * std::complex<double>(c[0], c[1]);
    }
  return modes;
}

SpatialModeRecorder::SpatialModeRecorder(const Particles& particles, double length, int max_mode)
    : length_(length) {
  z_.reserve(particles.size());
  for (const Vec3& x : particles.position)
    z_.push_back(x.z());
  radius_ = particles.radius.to_vector();
  surface_speed_.resize(particles.size());
  for (int n = 1; n <= max_mode; ++n)
    wavenumber.push_back(2.0 * pi * n / length);
  transform_ = std::make_shared<SpatialModeTransform>(z_, length, max_mode);
}

void SpatialModeRecorder::record(const State& state) {
  samples.push_back((*transform_)(state.particles.velocity.to_vector()));
  const auto& spin = state.particles.angular_velocity;
  for (std::size_t i = 0; i < spin.size(); ++i)
    surface_speed_[i] = radius_[i] * spin[i];
  spin_samples.push_back((*transform_)(surface_speed_));
  time.push_back(state.time);
}

std::vector<std::complex<double>> SpatialModeRecorder::series(std::size_t mode, int axis) const {
  std::vector<std::complex<double>> s(samples.size());
  for (std::size_t t = 0; t < samples.size(); ++t)
    s[t] = samples[t][mode][axis];
  return s;
}

std::vector<std::vector<std::complex<double>>>
SpatialModeRecorder::component_records(int axis) const {
  std::vector<std::vector<std::complex<double>>> r;
  for (std::size_t n = 0; n < wavenumber.size(); ++n)
    r.push_back(series(n, axis));
  return r;
}

std::vector<std::vector<std::complex<double>>> SpatialModeRecorder::spin_records(int axis) const {
  std::vector<std::vector<std::complex<double>>> r(wavenumber.size());
  for (std::size_t n = 0; n < wavenumber.size(); ++n) {
    r[n].resize(spin_samples.size());
    for (std::size_t t = 0; t < spin_samples.size(); ++t)
      r[n][t] = spin_samples[t][n][axis];
  }
  return r;
}

} // namespace granwave::probes
