// Analyses of dynamic-probe records as pure functions (SCIENCE §6, verification_formulas §4):
// peak-to-peak travel time and v(L), spectra S(k,ω) from FFTW time transforms, a Lorentzian fit
// per k (NLopt) → ω(k), γ(k), phase and group velocity, the long-wavelength limit v⁰, and vDOS.
#pragma once

#include <complex>
#include <cstddef>
#include <vector>

namespace granwave::probes {

// ---- time domain -------------------------------------------------------------------------

// Time of the first major peak of `signal` sampled at `interval` [s]: the first local maximum
// of s·signal (s = `polarity`, ±1) that reaches `fraction` × max(s·signal), refined by a
// parabola through the three samples around it. A record that starts at its major peak (the
// source record of an impulse, which lasts one step) has it at t = 0. Returns a negative value
// when there is none.
double first_peak_time(const std::vector<double>& signal, double interval, double polarity = 1.0,
                       double fraction = 0.5);

struct TravelPoint {
  double distance = 0.0;    // L [m], receiver − source
  double travel_time = 0.0; // t_a [s], peak to peak
  double velocity = 0.0;    // v = L / t_a [m/s]
};

// Peak-to-peak travel times from the source record to each receiver record (same sampling),
// receivers at `distances` [m] from the source. Receivers closer than `skip_distance` (the
// first RV) or without a peak are left out. The polarity of the source's largest excursion
// selects which peaks count.
std::vector<TravelPoint> travel_velocities(const std::vector<double>& source,
                                           const std::vector<std::vector<double>>& receivers,
                                           const std::vector<double>& distances, double interval,
                                           double skip_distance, double fraction = 0.5);

// ---- frequency domain --------------------------------------------------------------------

enum class Window { none, hann };

// A power spectrum S(k, ω) on a regular grid: power[n][m] at k = wavenumber[n], ω = frequency[m].
struct Spectrum {
  std::vector<double> wavenumber;         // k [1/m]
  std::vector<double> frequency;          // ω [rad/s], 0 … π/Δt_sample
  std::vector<std::vector<double>> power; // S [(m/s)² s²], per k then per ω
};

// |ṽ(ω)|² of a complex record v(t) (sampled at `interval` [s], length T): the record is
// multiplied by the window (Hann: w_j = sin²(πj/(N−1)), which trades resolution for leakage and
// widens a line by ≈ 2/T), zero-padded to `padded_length` (≥ N; 0 → N), transformed with FFTW
// (ṽ(ω) = Δt Σ_j w_j v_j e^{+iωt_j}, so a wave e^{−iω₀t} peaks at ω = ω₀) and folded onto
// ω ≥ 0: S(ω) = |ṽ(ω)|² + |ṽ(−ω)|² (a mode of a real field travels both ways).
std::vector<double> power_spectrum(const std::vector<std::complex<double>>& record, double interval,
                                   Window window = Window::hann, std::size_t padded_length = 0);
// ω of the bins of power_spectrum for a record of `length` samples [rad/s].
std::vector<double> spectrum_frequencies(std::size_t length, double interval,
                                         std::size_t padded_length = 0);

// S(k, ω) from one complex record per wavenumber (all of the same length).
Spectrum spectrum(const std::vector<double>& wavenumbers,
                  const std::vector<std::vector<std::complex<double>>>& records, double interval,
                  Window window = Window::hann, std::size_t padded_length = 0);

// Adds b into a (S_l + S_t), same grids.
Spectrum add_spectra(const Spectrum& a, const Spectrum& b);

// ---- Lorentzian fit ----------------------------------------------------------------------

struct LorentzianFit {
  double amplitude = 0.0;    // S0 [S·rad/s]
  double center = 0.0;       // ω0 [rad/s]
  double width = 0.0;        // γ [rad/s] (half width at half maximum)
  double r_squared = 0.0;    // 1 − SS_res/SS_tot over the fitted bins [-]
  double rms_residual = 0.0; // √(SS_res/n) / peak [-]
  int bins = 0;              // bins used
  bool converged = false;
};

// S(ω) = S0 γ / ((ω − ω0)² + γ²).
double lorentzian(double omega, double amplitude, double center, double width);

// Fits a Lorentzian to (ω, S) around the highest bin with `min_frequency` ≤ ω (skips the DC
// leakage): initial guess from the peak and its half-maximum width; the bins within
// `window_widths` half widths of the peak (at least 3 each side) are fitted by bounded
// least squares (NLopt LN_BOBYQA; ω0 within the fitted range, γ in [Δω/100, range],
// S0 > 0).
LorentzianFit fit_lorentzian(const std::vector<double>& frequency, const std::vector<double>& power,
                             double min_frequency = 0.0, double window_widths = 4.0);

// Fits a Lorentzian to the bins lo … hi (inclusive) of (ω, S) from the initial guess at bin
// `peak`: its height and the half width from the half-maximum crossings within lo … hi.
LorentzianFit fit_lorentzian_at(const std::vector<double>& frequency,
                                const std::vector<double>& power, std::size_t peak, std::size_t lo,
                                std::size_t hi);

struct Dispersion {
  std::vector<std::size_t> mode;      // index of k in the spectrum's wavenumbers [-]
  std::vector<double> wavenumber;     // k [1/m]
  std::vector<double> frequency;      // ω(k) [rad/s]
  std::vector<double> attenuation;    // γ(k) [rad/s]
  std::vector<double> phase_velocity; // ω/k [m/s]
  std::vector<double> group_velocity; // dω/dk [m/s], finite differences on the k grid
  std::vector<double> r_squared;      // fit quality per k
};

// A Lorentzian fit to the strongest line at every k of `s` → ω(k), γ(k), ω/k, dω/dk: right for a
// spectrum with one line per k (tests on single-branch records). The probes follow branches
// instead (branches.hpp): where another line is stronger, this jumps to it.
Dispersion dispersion(const Spectrum& s, double min_frequency = 0.0);

// Phase velocity ω/k and group velocity dω/dk (second-order finite differences on a
// possibly non-uniform grid; one-sided at the ends).
std::vector<double> phase_velocity(const std::vector<double>& k, const std::vector<double>& omega);
std::vector<double> group_velocity(const std::vector<double>& k, const std::vector<double>& omega);

// Long-wavelength limit v⁰ = lim_{k→0} ω/k from a least-squares fit c(k) = v⁰ + b k² over the
// first `points` wavenumbers (a lattice's c(k) is even in k: c₀(1 − (ka)²/24 + …)).
double long_wavelength_velocity(const std::vector<double>& k, const std::vector<double>& omega,
                                std::size_t points);

// vDOS D(ω) = Σ_k (S_l + S_t)(k, ω) Δk, Δk = 2π/L the wavenumber spacing; normalised so that
// Σ_ω D Δω = 1 when `normalise`.
std::vector<double> vibrational_density_of_states(const Spectrum& longitudinal,
                                                  const Spectrum& transverse, bool normalise);

} // namespace granwave::probes
