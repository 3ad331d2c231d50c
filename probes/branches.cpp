// Branch following on S(k, ω).
#include "probes/branches.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace granwave::probes {
namespace {

// A line of one k's spectrum: a local maximum, the bins of its own hump (down to the minima on
// either side) and its half width at half maximum.
struct Line {
  std::size_t peak = 0, lo = 0, hi = 0; // bins
  double frequency = 0.0;               // ω at the peak bin [rad/s]
  double half_width = 0.0;              // [rad/s]
  double share = 1.0;                   // polarisation share at the peak [-]
  double relative = 1.0;                // peak / the k's highest peak [-]
  double prominence = 1.0;              // peak / the higher of the hump's two minima [-]
  bool claimed = false;
};

std::vector<Line> lines_of(const std::vector<double>& w, const std::vector<double>& s,
                           const std::vector<const std::vector<double>*>& others,
                           const BranchSettings& set) {
  const std::size_t n = std::min(w.size(), s.size());
  std::vector<Line> lines;
  if (n < 5) return lines;
  std::size_t first = 1;
  while (first < n - 1 && w[first] < set.min_frequency)
    ++first;
  double top = 0.0;
  for (std::size_t m = first; m < n; ++m)
    top = std::max(top, s[m]);
  if (!(top > 0.0)) return lines;
  const double dw = w[1] - w[0];
  for (std::size_t m = first; m + 1 < n; ++m) {
    if (!(s[m] > s[m - 1] && s[m] >= s[m + 1] && s[m] >= set.peak_fraction * top)) continue;
    Line l;
    l.peak = m;
    l.frequency = w[m];
    l.lo = m;
    while (l.lo > 0 && s[l.lo - 1] < s[l.lo])
      --l.lo;
    l.hi = m;
    while (l.hi + 1 < n && s[l.hi + 1] <= s[l.hi])
      ++l.hi;
    // Half width from the half-maximum crossings inside the hump (its edge where it ends first).
    const double half = 0.5 * s[m];
    const auto crossing = [&](int dir) {
      std::size_t j = m;
      const std::size_t end = dir < 0 ? l.lo : l.hi;
      while (j != end && s[dir < 0 ? j - 1 : j + 1] > half)
        j = dir < 0 ? j - 1 : j + 1;
      if (j == end) return std::abs(w[j] - w[m]);
      const std::size_t k = dir < 0 ? j - 1 : j + 1;
      const double f = (s[j] - half) / (s[j] - s[k]);
      return std::abs(w[j] - w[m]) + f * dw;
    };
    l.half_width = std::max(0.5 * (crossing(-1) + crossing(+1)), 0.5 * dw);
    l.relative = s[m] / top;
    l.prominence = s[m] / std::max({s[l.lo], s[l.hi], 1e-300 * top});
    double other = 0.0;
    for (const std::vector<double>* o : others)
      other += (*o)[m];
    l.share = s[m] / (s[m] + other);
    lines.push_back(l);
  }
  return lines;
}

// Lorentzian over the line's own hump, at most window_widths half widths each side (≥ 3 bins).
LorentzianFit fit_line(const std::vector<double>& w, const std::vector<double>& s, const Line& l,
                       const BranchSettings& set) {
  const double dw = w[1] - w[0];
  const auto reach =
      static_cast<std::size_t>(std::max(3.0, std::ceil(set.window_widths * l.half_width / dw)));
  const std::size_t lo = std::max(l.lo, l.peak >= reach ? l.peak - reach : 0);
  const std::size_t hi = std::min(l.hi, l.peak + reach);
  return fit_lorentzian_at(w, s, l.peak, lo, hi);
}

// Where a branch's next point should lie at wavenumber k: the line through its last two points,
// or the ray through the origin from a single one (acoustic) or its level (optical).
double predicted(const Branch& b, double k) {
  const auto& p = b.points;
  const std::size_t n = p.size();
  if (n >= 2) {
    const double k0 = p[n - 2].wavenumber, k1 = p[n - 1].wavenumber;
    const double w0 = p[n - 2].fit.center, w1 = p[n - 1].fit.center;
    return w1 + (w1 - w0) / (k1 - k0) * (k - k1);
  }
  return b.acoustic ? p[0].fit.center * k / p[0].wavenumber : p[0].fit.center;
}

// The unclaimed line nearest to the prediction within the continuity tolerance; npos if none.
std::size_t continuation(const Branch& b, std::vector<Line>& lines, double k, double bin,
                         const BranchSettings& set) {
  const double target = predicted(b, k);
  const double last_width = b.points.back().fit.width;
  // The extrapolation is exact for a straight branch; its curvature moves the next line by a
  // fraction of the step, whatever the line widths (sharp crystal lines).
  const double step = std::abs(target - b.points.back().fit.center);
  std::size_t best = std::numeric_limits<std::size_t>::max();
  double best_distance = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const Line& l = lines[i];
    if (l.claimed) continue;
    if (b.acoustic && l.share < set.acoustic_share) continue;
    const double tolerance = std::max({set.continuity_widths * std::max(last_width, l.half_width),
                                       2.0 * bin, set.slope_change * step});
    const double distance = std::abs(l.frequency - target);
    if (distance <= tolerance && distance < best_distance) {
      best = i;
      best_distance = distance;
    }
  }
  return best;
}

} // namespace

std::vector<Branch> follow_branches(const Spectrum& polarised,
                                    const std::vector<const Spectrum*>& others,
                                    const std::vector<bool>& skipped, const BranchSettings& set) {
  const std::size_t modes = polarised.wavenumber.size();
  std::vector<std::vector<Line>> lines(modes);
  const std::vector<double>& w = polarised.frequency;
  if (w.size() < 5) return {};
  const double bin = w[1] - w[0];
  const auto skip = [&](std::size_t n) { return n < skipped.size() && skipped[n]; };
  for (std::size_t n = 0; n < modes; ++n) {
    if (skip(n)) continue;
    std::vector<const std::vector<double>*> o;
    for (const Spectrum* s : others)
      if (s && n < s->power.size()) o.push_back(&s->power[n]);
    lines[n] = lines_of(w, polarised.power[n], o, set);
  }
  // Acoustic points are fitted as they are found (the fitted centres steer the tracking);
  // optical ones are tracked on their peak bins and fitted once their track is long enough.
  const auto point = [&](std::size_t n, Line& l, bool fit) {
    l.claimed = true;
    LorentzianFit f;
    if (fit) {
      f = fit_line(w, polarised.power[n], l, set);
    } else {
      f.center = l.frequency;
      f.width = l.half_width;
    }
    return BranchPoint{n, polarised.wavenumber[n], f, l.share};
  };

  std::vector<Branch> branches;
  // The acoustic branch: from the strongest polarised line of the first k that has one.
  for (std::size_t n = 0; n < std::min(modes, set.acoustic_start_modes); ++n) {
    Line* start = nullptr;
    for (Line& l : lines[n])
      if (l.share >= set.acoustic_share &&
          (!start || polarised.power[n][l.peak] > polarised.power[n][start->peak]))
        start = &l;
    if (!start) continue;
    Branch b;
    b.acoustic = true;
    b.points.push_back(point(n, *start, true));
    for (std::size_t m = n + 1; m < modes; ++m) {
      if (skip(m)) continue;
      const std::size_t next = continuation(b, lines[m], polarised.wavenumber[m], bin, set);
      if (next == std::numeric_limits<std::size_t>::max()) break; // lost: the branch ends here
      b.points.push_back(point(m, lines[m][next], true));
    }
    branches.push_back(std::move(b));
    break;
  }
  // Optical branches: the remaining lines, linked in increasing k; each line continues the open
  // branch it fits best or starts a new one.
  std::vector<Branch> optical;
  std::vector<std::size_t> open; // indices into optical of branches that reached the previous k
  for (std::size_t n = 0; n < modes; ++n) {
    if (skip(n)) continue;
    std::vector<std::size_t> still_open;
    for (std::size_t i : open) {
      const std::size_t next =
          continuation(optical[i], lines[n], polarised.wavenumber[n], bin, set);
      if (next == std::numeric_limits<std::size_t>::max()) continue;
      optical[i].points.push_back(point(n, lines[n][next], false));
      still_open.push_back(i);
    }
    for (Line& l : lines[n])
      if (!l.claimed && l.relative >= set.optical_fraction &&
          l.prominence >= set.optical_prominence) {
        Branch b;
        b.points.push_back(point(n, l, false));
        optical.push_back(std::move(b));
        still_open.push_back(optical.size() - 1);
      }
    open = std::move(still_open);
  }
  for (Branch& b : optical) {
    if (b.points.size() < set.min_optical_points) continue;
    for (BranchPoint& p : b.points) {
      const auto& ls = lines[p.mode];
      const auto l = std::find_if(ls.begin(), ls.end(),
                                  [&](const Line& x) { return x.frequency == p.fit.center; });
      p.fit = fit_line(w, polarised.power[p.mode], *l, set);
    }
    branches.push_back(std::move(b));
  }
  return branches;
}

Dispersion acoustic_dispersion(const std::vector<Branch>& branches) {
  Dispersion d;
  if (branches.empty() || !branches.front().acoustic) return d;
  for (const BranchPoint& p : branches.front().points) {
    d.mode.push_back(p.mode);
    d.wavenumber.push_back(p.wavenumber);
    d.frequency.push_back(p.fit.center);
    d.attenuation.push_back(p.fit.width);
    d.r_squared.push_back(p.fit.r_squared);
  }
  d.phase_velocity = phase_velocity(d.wavenumber, d.frequency);
  d.group_velocity = group_velocity(d.wavenumber, d.frequency);
  return d;
}

} // namespace granwave::probes
