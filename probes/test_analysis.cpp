// Analyses of probe records on synthetic signals with known answers: delayed pulses (travel
// time), damped oscillations (exact Lorentzian line), a monatomic chain's dispersion
// ω = 2√(K/m)|sin(ka/2)| (verification_formulas §1a) for ω/k, dω/dk and v⁰.
#include "probes/analysis.hpp"
#include "probes/branches.hpp"

#include <cmath>
#include <complex>
#include <gtest/gtest.h>
#include <numbers>
#include <vector>

namespace granwave::probes {
namespace {

constexpr double pi = std::numbers::pi;

std::vector<double> gaussian_pulse(std::size_t n, double dt, double t0, double width,
                                   double amplitude) {
  std::vector<double> v(n);
  for (std::size_t j = 0; j < n; ++j) {
    const double t = static_cast<double>(j) * dt - t0;
    v[j] = amplitude * std::exp(-t * t / (2 * width * width));
  }
  return v;
}

TEST(TravelTime, PeakOfSampledGaussianWithinParabolaError) {
  const double dt = 1e-8, width = 2e-7;
  const auto v = gaussian_pulse(2000, dt, 3.3337e-6, width, 1.0);
  // Parabolic refinement of a Gaussian sampled at width/20: error ≪ dt.
  EXPECT_NEAR(first_peak_time(v, dt), 3.3337e-6, 1e-3 * dt);
  EXPECT_LT(first_peak_time(std::vector<double>(10, 0.0), dt), 0.0);
}

TEST(TravelTime, FirstMajorPeakNotTheLargest) {
  const double dt = 1e-8, width = 1e-7;
  auto v = gaussian_pulse(3000, dt, 5e-6, width, 0.6);
  const auto late = gaussian_pulse(3000, dt, 2e-5, width, 1.0);
  const auto tiny = gaussian_pulse(3000, dt, 1e-6, width, 0.1); // below half the maximum
  for (std::size_t j = 0; j < v.size(); ++j)
    v[j] += late[j] + tiny[j];
  EXPECT_NEAR(first_peak_time(v, dt), 5e-6, 1e-2 * dt);
}

TEST(TravelTime, RecordStartingAtItsPeak) {
  // The sampled source velocity of an impulse: A/Δt in the first sample, −A/Δt in the next.
  EXPECT_EQ(first_peak_time({5.0, -5.0, 0.0, 0.0}, 1e-9), 0.0);
  EXPECT_EQ(first_peak_time({-5.0, 5.0, 0.0, 0.0}, 1e-9, -1.0), 0.0);
  // A start below the major peak is not taken for it.
  const double dt = 1e-8;
  auto v = gaussian_pulse(3000, dt, 5e-6, 1e-7, 1.0);
  v[0] = 0.4;
  EXPECT_NEAR(first_peak_time(v, dt), 5e-6, 1e-2 * dt);
}

TEST(TravelTime, VelocitiesOfDelayedPulsesSkipTheFirstRV) {
  const double dt = 2e-9, c = 1500.0, width = 5e-8; // 1500 m/s, a 20 MHz-ish pulse
  const std::size_t n = 6000;
  const auto source = gaussian_pulse(n, dt, 1e-7, width, -2.0); // negative polarity
  std::vector<std::vector<double>> receivers;
  std::vector<double> distances;
  for (int r = 1; r <= 10; ++r) {
    const double L = 1e-3 * r;
    distances.push_back(L);
    // attenuated and delayed copies
    receivers.push_back(gaussian_pulse(n, dt, 1e-7 + L / c, width * (1 + 0.05 * r), -2.0 / r));
  }
  const auto points = travel_velocities(source, receivers, distances, dt, 2.5e-3);
  ASSERT_EQ(points.size(), 8u); // 1 mm and 2 mm skipped
  EXPECT_DOUBLE_EQ(points.front().distance, 3e-3);
  for (const auto& p : points) {
    EXPECT_NEAR(p.travel_time, p.distance / c, 1e-3 * dt);
    EXPECT_NEAR(p.velocity, c, 1e-4 * c);
  }
}

// v(t) = e^{−iω0 t − γt}: ṽ(ω) = Δt/(1 − e^{(i(ω−ω0)−γ)Δt}) → 1/((ω−ω0)² + γ²) as Δt → 0:
// an exact Lorentzian with S0 = 1/γ.
std::vector<std::complex<double>> damped(double omega0, double gamma, double dt, std::size_t n,
                                         double phase = 0.0) {
  std::vector<std::complex<double>> v(n);
  for (std::size_t j = 0; j < n; ++j) {
    const double t = static_cast<double>(j) * dt;
    v[j] = std::exp(std::complex<double>(-gamma * t, -omega0 * t + phase));
  }
  return v;
}

TEST(Spectrum, DampedOscillationIsALorentzian) {
  const double omega0 = 2 * pi * 3.1e5, gamma = 2.0e4, dt = 5e-8;      // γΔt = 1e-3
  const std::size_t n = static_cast<std::size_t>(40.0 / (gamma * dt)); // e^{−40} truncation
  const auto record = damped(omega0, gamma, dt, n);
  const auto s = power_spectrum(record, dt, Window::none);
  const auto w = spectrum_frequencies(n, dt);
  ASSERT_EQ(s.size(), w.size());
  const LorentzianFit fit = fit_lorentzian(w, s);
  EXPECT_TRUE(fit.converged);
  // Discretisation corrections are O((γΔt)², (ω0Δt)²) ≈ 1e-8 … 1e-4 of the line.
  EXPECT_NEAR(fit.center / omega0, 1.0, 1e-5);
  EXPECT_NEAR(fit.width / gamma, 1.0, 2e-3);
  EXPECT_NEAR(fit.amplitude * gamma, 1.0, 2e-3);
  EXPECT_GT(fit.r_squared, 0.9999);
}

TEST(Spectrum, RealRecordFoldsOntoPositiveFrequency) {
  // cos(ω0 t) e^{−γt} = ½(e^{−iω0t} + e^{iω0t}) e^{−γt}: the fold sums both halves.
  const double omega0 = 2 * pi * 2e5, gamma = 1.0e4, dt = 1e-7;
  const std::size_t n = static_cast<std::size_t>(30.0 / (gamma * dt));
  std::vector<std::complex<double>> record(n);
  for (std::size_t j = 0; j < n; ++j) {
    const double t = static_cast<double>(j) * dt;
    record[j] = std::cos(omega0 * t) * std::exp(-gamma * t);
  }
  const auto fit =
      fit_lorentzian(spectrum_frequencies(n, dt), power_spectrum(record, dt, Window::none));
  EXPECT_NEAR(fit.center / omega0, 1.0, 1e-4);
  EXPECT_NEAR(fit.width / gamma, 1.0, 1e-2);
  EXPECT_NEAR(fit.amplitude * gamma, 0.5, 1e-2); // ¼ + ¼ of |½|² each side
}

TEST(Spectrum, HannWindowedToneAtBinCentre) {
  const double dt = 1e-7;
  const std::size_t n = 1024;
  const std::size_t bin = 100;
  const double omega0 = 2 * pi * bin / (n * dt);
  const auto s = power_spectrum(damped(omega0, 0.0, dt, n), dt, Window::hann, 4 * n);
  std::size_t best = 0;
  for (std::size_t m = 0; m < s.size(); ++m)
    if (s[m] > s[best]) best = m;
  EXPECT_NEAR(static_cast<double>(best), 4.0 * bin, 1.0); // zero padding ×4
  // Leakage two main-lobe widths away is small with Hann (side lobes −31 dB and falling).
  EXPECT_LT(s[4 * bin + 16], 1e-3 * s[best]);
}

TEST(Velocities, MonatomicChainDispersion) {
  // Chain of spacing a, K/m; modes k_n = 2πn/(N a); exact ω(k), c(k) = ω/k, v_g = a√(K/m)cos(ka/2).
  const double a = 1e-4, K_over_m = 1e14; // c0 = a√(K/m) = 1000 m/s
  const int N = 64;
  std::vector<double> k, w;
  for (int n = 1; n <= N / 2; ++n) {
    k.push_back(2 * pi * n / (N * a));
    w.push_back(2 * std::sqrt(K_over_m) * std::sin(k.back() * a / 2));
  }
  const double c0 = a * std::sqrt(K_over_m);
  const auto c = phase_velocity(k, w);
  const auto g = group_velocity(k, w);
  for (std::size_t i = 0; i < k.size(); ++i) {
    EXPECT_NEAR(c[i], 2 * std::sqrt(K_over_m) * std::sin(k[i] * a / 2) / k[i], 1e-9 * c0);
    // 2nd-order differences with Δk a = 2π/64: error ≲ (Δk a)²/6 · c0 inside, 2× at the ends.
    EXPECT_NEAR(g[i], c0 * std::cos(k[i] * a / 2), 3e-3 * c0) << i;
  }
  // c(k) = c0(1 − (ka)²/24 + (ka)⁴/1920 …): the k² fit over the first 6 points leaves the k⁴
  // term, (6·2π/64)⁴/1920 ≈ 6e-5 at most.
  EXPECT_NEAR(long_wavelength_velocity(k, w, 6) / c0, 1.0, 5e-5);
}

TEST(Velocities, DispersionFromSyntheticSpectra) {
  // Damped modes at the chain frequencies → Lorentzian fits recover ω(k) and γ(k).
  const double a = 1e-4, K_over_m = 1e14;
  const int N = 32;
  const double dt = 0.5 / (2 * std::sqrt(K_over_m)); // ω_max Δt = 0.5, ω Δt ≤ 0.28 here
  std::vector<double> k;
  std::vector<std::vector<std::complex<double>>> records;
  std::vector<double> exact;
  for (int n = 1; n <= 6; ++n) {
    k.push_back(2 * pi * n / (N * a));
    exact.push_back(2 * std::sqrt(K_over_m) * std::sin(k.back() * a / 2));
    const double gamma = 0.02 * exact.back();
    records.push_back(
        damped(exact.back(), gamma, dt, static_cast<std::size_t>(30.0 / (gamma * dt)) + 1));
    records.back().resize(records.front().size()); // common length (the first, longest)
  }
  const Spectrum s = spectrum(k, records, dt, Window::none);
  const Dispersion d = dispersion(s, 0.0);
  for (std::size_t i = 0; i < k.size(); ++i) {
    EXPECT_NEAR(d.frequency[i] / exact[i], 1.0, 1e-4) << i;
    EXPECT_NEAR(d.attenuation[i] / (0.02 * exact[i]), 1.0, 2e-2) << i;
    EXPECT_GT(d.r_squared[i], 0.999);
  }
  const double c0 = a * std::sqrt(K_over_m);
  EXPECT_NEAR(long_wavelength_velocity(d.wavenumber, d.frequency, 4) / c0, 1.0, 2e-4);
}

// An acoustic chain branch and a flat optical line that becomes the stronger line of the
// polarised spectrum above k a ≈ 1.2, while carrying most of its energy in rotation (as the
// rotational optical branch of a crystal with rolling springs does in S_t). Peak heights go as
// (amplitude/γ)²: the optical line is the stronger from mode 8 on, so the strongest peak per k
// jumps to it; the branch analysis must stay on the acoustic branch at
// every k, within the fit's own error on the chain (1e-4 as above), and report the optical
// line as a branch of its own.
TEST(Branches, AcousticBranchIsFollowedPastAStrongerOpticalLine) {
  const double a = 1e-4, K_over_m = 1e14;
  const int N = 32, modes = 12;
  const double omega_max = 2 * std::sqrt(K_over_m);
  const double dt = 0.5 / omega_max;
  const double optical = 1.3 * omega_max; // above the acoustic ω(k) ≤ ω_max
  std::vector<double> k, exact;
  std::vector<std::vector<std::complex<double>>> translation, rotation;
  // Widths γ = 2e-3 ω: the Lorentzian tail of one line moves the other's fitted centre by
  // O((γ/Δω)²) ≲ 1e-5 here (at γ = 2e-2 ω it was 2e-3 at the highest k).
  const double width = 2e-3;
  const std::size_t length =
      static_cast<std::size_t>(30.0 / (width * omega_max * std::sin(pi / N) * dt)) + 1;
  for (int n = 1; n <= modes; ++n) {
    k.push_back(2 * pi * n / (N * a));
    exact.push_back(omega_max * std::sin(k.back() * a / 2));
    const auto acoustic = damped(exact.back(), width * exact.back(), dt, length);
    const auto line = damped(optical, width * optical, dt, length);
    const double weight = 0.25 * n; // the optical line's amplitude grows with k
    std::vector<std::complex<double>> t(length), r(length);
    for (std::size_t j = 0; j < length; ++j) {
      t[j] = acoustic[j] + weight * line[j];
      r[j] = 3.0 * weight * line[j]; // the optical mode is mostly rotation
    }
    translation.push_back(t);
    rotation.push_back(r);
  }
  // Records long enough to decay (no window, as above): exact Lorentzians of height ∝ 1/γ².
  const Spectrum s = spectrum(k, translation, dt, Window::none);
  const Spectrum rot = spectrum(k, rotation, dt, Window::none);
  // The strongest peak leaves the acoustic branch (so this test can fail).
  const Dispersion peaks = dispersion(s, 0.0);
  int jumps = 0;
  for (std::size_t i = 0; i < k.size(); ++i)
    jumps += std::abs(peaks.frequency[i] / exact[i] - 1.0) > 0.1;
  EXPECT_GT(jumps, 3);

  BranchSettings settings;
  const std::vector<Branch> branches = follow_branches(s, {&rot}, {}, settings);
  ASSERT_FALSE(branches.empty());
  ASSERT_TRUE(branches.front().acoustic);
  const Dispersion d = acoustic_dispersion(branches);
  ASSERT_EQ(d.wavenumber.size(), k.size());
  for (std::size_t i = 0; i < k.size(); ++i) {
    EXPECT_EQ(d.mode[i], i);
    EXPECT_NEAR(d.frequency[i] / exact[i], 1.0, 1e-4) << i;
  }
  ASSERT_GE(branches.size(), 2u);
  const Branch& o = branches[1];
  EXPECT_FALSE(o.acoustic);
  for (const BranchPoint& p : o.points) {
    EXPECT_NEAR(p.fit.center / optical, 1.0, 1e-3);
    EXPECT_NEAR(p.share, 0.1, 0.01); // 1/(1 + 3²): translation over translation + rotation
  }
  // A mode marked as skipped (a reciprocal vector of a stacked RV) is passed over, not a loss.
  std::vector<bool> skipped(k.size(), false);
  skipped[5] = true;
  const Dispersion gap = acoustic_dispersion(follow_branches(s, {&rot}, skipped, settings));
  ASSERT_EQ(gap.wavenumber.size(), k.size() - 1);
  EXPECT_EQ(gap.mode[5], 6u);
}

TEST(Vdos, SumOverWavenumbersTimesSpacing) {
  Spectrum l, t;
  l.wavenumber = t.wavenumber = {1.0, 2.0, 3.0};
  l.frequency = t.frequency = {0.0, 0.5, 1.0, 1.5};
  l.power = {{0, 1, 0, 0}, {0, 0, 2, 0}, {0, 0, 0, 3}};
  t.power = {{0, 0, 1, 0}, {0, 0, 0, 0}, {1, 0, 0, 0}};
  const auto d = vibrational_density_of_states(l, t, false);
  ASSERT_EQ(d.size(), 4u);
  EXPECT_DOUBLE_EQ(d[0], 1.0);
  EXPECT_DOUBLE_EQ(d[1], 1.0);
  EXPECT_DOUBLE_EQ(d[2], 3.0);
  EXPECT_DOUBLE_EQ(d[3], 3.0);
  const auto dn = vibrational_density_of_states(l, t, true);
  double area = 0.0;
  for (double v : dn)
    area += 0.5 * v;
  EXPECT_NEAR(area, 1.0, 1e-15);
}

} // namespace
} // namespace granwave::probes
