// Analyses of dynamic-probe records (SCIENCE §6, verification_formulas §4).
#include "probes/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <fftw3.h>
#include <nlopt.hpp>
#include <numbers>
#include <stdexcept>

namespace granwave::probes {

// ---- time domain -------------------------------------------------------------------------

double first_peak_time(const std::vector<double>& signal, double interval, double polarity,
                       double fraction) {
  const std::size_t n = signal.size();
  if (n < 3) return -1.0;
  double top = 0.0;
  for (double v : signal)
    top = std::max(top, polarity * v);
  if (!(top > 0.0)) return -1.0;
  const double level = fraction * top;
  if (polarity * signal[0] >= level && polarity * signal[0] > polarity * signal[1]) return 0.0;
  for (std::size_t j = 1; j + 1 < n; ++j) {
    const double a = polarity * signal[j - 1], b = polarity * signal[j],
                 c = polarity * signal[j + 1];
    if (b >= level && b >= a && b > c) {
      const double curvature = a - 2.0 * b + c;
      const double offset = curvature < 0.0 ? 0.5 * (a - c) / curvature : 0.0; // in (−½, ½)
      return (static_cast<double>(j) + offset) * interval;
    }
  }
  return -1.0;
}

std::vector<TravelPoint> travel_velocities(const std::vector<double>& source,
                                           const std::vector<std::vector<double>>& receivers,
                                           const std::vector<double>& distances, double interval,
                                           double skip_distance, double fraction) {
  if (receivers.size() != distances.size())
    throw std::invalid_argument("travel_velocities: one distance per receiver record is needed");
  double hi = 0.0, lo = 0.0;
  for (double v : source)
    hi = std::max(hi, v), lo = std::min(lo, v);
  const double polarity = hi >= -lo ? 1.0 : -1.0;
  const double t0 = first_peak_time(source, interval, polarity, fraction);
  std::vector<TravelPoint> out;
  if (t0 < 0.0) return out;
  for (std::size_t r = 0; r < receivers.size(); ++r) {
    if (distances[r] < skip_distance) continue;
    const double t = first_peak_time(receivers[r], interval, polarity, fraction);
    if (t <= t0) continue;
    out.push_back({distances[r], t - t0, distances[r] / (t - t0)});
  }
  return out;
}

// ---- frequency domain --------------------------------------------------------------------

namespace {

std::size_t padded(std::size_t length, std::size_t padded_length) {
  return std::max(length, padded_length);
}

} // namespace

std::vector<double> spectrum_frequencies(std::size_t length, double interval,
                                         std::size_t padded_length) {
  const std::size_t n = padded(length, padded_length);
  std::vector<double> w(n / 2 + 1);
  for (std::size_t m = 0; m < w.size(); ++m)
    w[m] = 2.0 * std::numbers::pi * static_cast<double>(m) / (static_cast<double>(n) * interval);
  return w;
}

std::vector<double> power_spectrum(const std::vector<std::complex<double>>& record, double interval,
                                   Window window, std::size_t padded_length) {
  const std::size_t len = record.size();
  const std::size_t n = padded(len, padded_length);
  if (len < 2) throw std::invalid_argument("power_spectrum: a record needs at least 2 samples");
  fftw_complex* buf = fftw_alloc_complex(n);
  // FFTW_BACKWARD computes Σ_j x_j e^{+2πi jm/n}: ṽ(ω_m) with the e^{+iωt} convention.
  fftw_plan plan = fftw_plan_dft_1d(static_cast<int>(n), buf, buf, FFTW_BACKWARD, FFTW_ESTIMATE);
  for (std::size_t j = 0; j < n; ++j) {
    double w = 0.0;
    if (j < len) {
      w = 1.0;
      if (window == Window::hann) {
        const double s =
            std::sin(std::numbers::pi * static_cast<double>(j) / static_cast<double>(len - 1));
        w = s * s;
      }
    }
    const std::complex<double> v = j < len ? w * record[j] : 0.0;
    buf[j][0] = v.real();
    buf[j][1] = v.imag();
  }
  fftw_execute(plan);
  std::vector<double> s(n / 2 + 1);
  const double dt2 = interval * interval;
  for (std::size_t m = 0; m < s.size(); ++m) {
    const std::size_t neg = (n - m) % n;
    double p = buf[m][0] * buf[m][0] + buf[m][1] * buf[m][1];
    if (neg != m) p += buf[neg][0] * buf[neg][0] + buf[neg][1] * buf[neg][1];
    s[m] = dt2 * p;
  }
  fftw_destroy_plan(plan);
  fftw_free(buf);
  return s;
}

Spectrum spectrum(const std::vector<double>& wavenumbers,
                  const std::vector<std::vector<std::complex<double>>>& records, double interval,
                  Window window, std::size_t padded_length) {
  if (wavenumbers.size() != records.size())
    throw std::invalid_argument("spectrum: one record per wavenumber is needed");
  Spectrum s;
  s.wavenumber = wavenumbers;
  if (records.empty()) return s;
  s.frequency = spectrum_frequencies(records[0].size(), interval, padded_length);
  for (const auto& r : records) {
    if (r.size() != records[0].size())
      throw std::invalid_argument("spectrum: records of different lengths");
    s.power.push_back(power_spectrum(r, interval, window, padded_length));
  }
  return s;
}

Spectrum add_spectra(const Spectrum& a, const Spectrum& b) {
  if (a.power.size() != b.power.size() || a.frequency.size() != b.frequency.size())
    throw std::invalid_argument("add_spectra: spectra on different grids");
  Spectrum s = a;
  for (std::size_t n = 0; n < s.power.size(); ++n)
    for (std::size_t m = 0; m < s.power[n].size(); ++m)
      s.power[n][m] += b.power[n][m];
  return s;
}

// ---- Lorentzian fit ----------------------------------------------------------------------

double lorentzian(double omega, double amplitude, double center, double width) {
  const double d = omega - center;
  return amplitude * width / (d * d + width * width);
}

namespace {

struct FitData {
  const double* w;
  const double* s;
  std::size_t n;
  double scale_s; // peak value: residuals are fitted in units of the peak
};

// Parameters x = (ω0, γ, h) with h = S0/γ the peak height (better conditioned than S0).
double fit_objective(const std::vector<double>& x, std::vector<double>& /*grad*/, void* data) {
  const auto* d = static_cast<const FitData*>(data);
  double sum = 0.0;
  for (std::size_t i = 0; i < d->n; ++i) {
    const double r = (lorentzian(d->w[i], x[2] * x[1], x[0], x[1]) - d->s[i]) / d->scale_s;
    sum += r * r;
  }
  return sum;
}

// Half width at half maximum of the line at `peak` from the first bins below half the peak
// within lo … hi, linearly interpolated (the distance to lo or hi where it stays above).
double half_width(const std::vector<double>& frequency, const std::vector<double>& power,
                  std::size_t peak, std::size_t lo, std::size_t hi) {
  const double dw = frequency[1] - frequency[0];
  const double half = 0.5 * power[peak];
  auto crossing = [&](int dir) {
    std::ptrdiff_t m = static_cast<std::ptrdiff_t>(peak);
    const auto first = static_cast<std::ptrdiff_t>(lo), last = static_cast<std::ptrdiff_t>(hi);
    while (m + dir >= first && m + dir <= last && power[m + dir] > half)
      m += dir;
    if (m + dir < first || m + dir > last) return std::abs(frequency[m] - frequency[peak]);
    const double a = power[m], b = power[m + dir];
    const double f = (a - half) / (a - b);
    return std::abs(frequency[m] + dir * f * dw - frequency[peak]);
  };
  return std::max(0.5 * (crossing(-1) + crossing(+1)), 0.5 * dw);
}

} // namespace

LorentzianFit fit_lorentzian(const std::vector<double>& frequency, const std::vector<double>& power,
                             double min_frequency, double window_widths) {
  const std::size_t n = std::min(frequency.size(), power.size());
  if (n < 5) return {};
  std::size_t peak = n;
  for (std::size_t m = 0; m < n; ++m)
    if (frequency[m] >= min_frequency && (peak == n || power[m] > power[peak])) peak = m;
  if (peak == n || !(power[peak] > 0.0)) return {};
  const double dw = frequency[1] - frequency[0];
  const double hwhm = half_width(frequency, power, peak, 0, n - 1);
  const auto reach =
      static_cast<std::ptrdiff_t>(std::max(3.0, std::ceil(window_widths * hwhm / dw)));
  const std::size_t lo = static_cast<std::size_t>(
      std::max<std::ptrdiff_t>(0, static_cast<std::ptrdiff_t>(peak) - reach));
  const std::size_t hi = std::min(n - 1, peak + static_cast<std::size_t>(reach));
  return fit_lorentzian_at(frequency, power, peak, lo, hi);
}

LorentzianFit fit_lorentzian_at(const std::vector<double>& frequency,
                                const std::vector<double>& power, std::size_t peak, std::size_t lo,
                                std::size_t hi) {
  LorentzianFit fit;
  const std::size_t n = std::min(frequency.size(), power.size());
  if (n < 5 || peak >= n || lo > peak || hi < peak || hi >= n || !(power[peak] > 0.0)) return fit;
  const double dw = frequency[1] - frequency[0];
  const double hwhm = half_width(frequency, power, peak, lo, hi);
  FitData data{&frequency[lo], &power[lo], hi - lo + 1, power[peak]};

  nlopt::opt opt(nlopt::LN_BOBYQA, 3);
  const double range = frequency[hi] - frequency[lo];
  opt.set_lower_bounds({frequency[lo], 0.01 * dw, 0.0});
  opt.set_upper_bounds({frequency[hi], std::max(range, 0.02 * dw), 10.0 * power[peak]});
  opt.set_min_objective(fit_objective, &data);
  opt.set_xtol_rel(1e-12);
  opt.set_ftol_rel(1e-15);
  opt.set_maxeval(4000);
  opt.set_initial_step({0.25 * dw, 0.25 * hwhm, 0.1 * power[peak]});
  std::vector<double> x = {frequency[peak], hwhm, power[peak]};
  double value = 0.0;
  try {
    const nlopt::result r = opt.optimize(x, value);
    fit.converged = r > 0;
  } catch (const std::exception&) {
    fit.converged = false;
    value = fit_objective(x, x, &data);
  }
  fit.center = x[0];
  fit.width = x[1];
  fit.amplitude = x[2] * x[1];
  fit.bins = static_cast<int>(data.n);
  double mean = 0.0;
  for (std::size_t i = 0; i < data.n; ++i)
    mean += data.s[i];
  mean /= static_cast<double>(data.n);
  double total = 0.0;
  for (std::size_t i = 0; i < data.n; ++i)
    total += (data.s[i] - mean) * (data.s[i] - mean);
  const double residual = value * data.scale_s * data.scale_s;
  fit.r_squared = total > 0.0 ? 1.0 - residual / total : 0.0;
  fit.rms_residual = std::sqrt(value / static_cast<double>(data.n));
  return fit;
}

std::vector<double> phase_velocity(const std::vector<double>& k, const std::vector<double>& omega) {
  std::vector<double> c(k.size());
  for (std::size_t n = 0; n < k.size(); ++n)
    c[n] = omega[n] / k[n];
  return c;
}

std::vector<double> group_velocity(const std::vector<double>& k, const std::vector<double>& omega) {
  const std::size_t n = k.size();
  std::vector<double> g(n, 0.0);
  if (n < 2) return g;
  if (n == 2) {
    g[0] = g[1] = (omega[1] - omega[0]) / (k[1] - k[0]);
    return g;
  }
  // Derivative of the parabola through three neighbouring points, at the requested one.
  auto derivative = [&](std::size_t a, std::size_t b, std::size_t c, std::size_t at) {
    const double x = k[at];
    const double la = (2 * x - k[b] - k[c]) / ((k[a] - k[b]) * (k[a] - k[c]));
    const double lb = (2 * x - k[a] - k[c]) / ((k[b] - k[a]) * (k[b] - k[c]));
    const double lc = (2 * x - k[a] - k[b]) / ((k[c] - k[a]) * (k[c] - k[b]));
    return la * omega[a] + lb * omega[b] + lc * omega[c];
  };
  g[0] = derivative(0, 1, 2, 0);
  for (std::size_t i = 1; i + 1 < n; ++i)
    g[i] = derivative(i - 1, i, i + 1, i);
  g[n - 1] = derivative(n - 3, n - 2, n - 1, n - 1);
  return g;
}

Dispersion dispersion(const Spectrum& s, double min_frequency) {
  Dispersion d;
  d.wavenumber = s.wavenumber;
  for (const auto& p : s.power) {
    const LorentzianFit f = fit_lorentzian(s.frequency, p, min_frequency);
    d.mode.push_back(d.frequency.size());
    d.frequency.push_back(f.center);
    d.attenuation.push_back(f.width);
    d.r_squared.push_back(f.r_squared);
  }
  d.phase_velocity = phase_velocity(d.wavenumber, d.frequency);
  d.group_velocity = group_velocity(d.wavenumber, d.frequency);
  return d;
}

double long_wavelength_velocity(const std::vector<double>& k, const std::vector<double>& omega,
                                std::size_t points) {
  const std::size_t n = std::min({points, k.size(), omega.size()});
  if (n == 0) throw std::invalid_argument("long_wavelength_velocity: no points");
  if (n == 1) return omega[0] / k[0];
  // Normal equations of c = v0 + b x, x = k².
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = k[i] * k[i], y = omega[i] / k[i];
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  const double m = static_cast<double>(n);
  const double det = m * sxx - sx * sx;
  return (sxx * sy - sx * sxy) / det;
}

std::vector<double> vibrational_density_of_states(const Spectrum& longitudinal,
                                                  const Spectrum& transverse, bool normalise) {
  const Spectrum total = add_spectra(longitudinal, transverse);
  const std::size_t nw = total.frequency.size();
  std::vector<double> d(nw, 0.0);
  const double dk = total.wavenumber.size() > 1
                        ? total.wavenumber[1] - total.wavenumber[0]
                        : (total.wavenumber.empty() ? 0.0 : total.wavenumber[0]);
  for (const auto& p : total.power)
    for (std::size_t m = 0; m < nw; ++m)
      d[m] += p[m] * dk;
  if (normalise && nw > 1) {
    const double dw = total.frequency[1] - total.frequency[0];
    double area = 0.0;
    for (double v : d)
      area += v * dw;
    if (area > 0.0)
      for (double& v : d)
        v /= area;
  }
  return d;
}

} // namespace granwave::probes
