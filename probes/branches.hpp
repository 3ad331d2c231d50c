// Dispersion branches of S(k, ω) (SCIENCE §6): the lines of the spectrum followed in k from the
// long-wavelength limit by continuity of ω and slope, with a polarisation weight from the
// recorded translational and angular velocity components, instead of the strongest peak at
// each k (which, where an optical line is stronger, jumps to it).
#pragma once

#include "probes/analysis.hpp"

#include <cstddef>
#include <vector>

namespace granwave::probes {

struct BranchSettings {
  double min_frequency = 0.0;  // lines below are the window's DC leakage [rad/s]
  double peak_fraction = 1e-2; // a line is a local maximum ≥ this × the k's highest
                               // (above the Hann window's −31 dB side lobes) [-]
  // Acoustic: at its peak the probed polarisation carries at least this share of the kinetic
  // energy spectrum (probed translation / (all translations + β|Rω|²)) [-].
  double acoustic_share = 0.5;
  // Continuity: a line continues a branch when its ω lies within this many half widths (of
  // the line or the branch's last point, whichever is wider, at least 2 padded bins) of the
  // branch's extrapolation from its last two points [-].
  double continuity_widths = 3.0;
  // … or within this fraction of the step from the branch's last point to the extrapolation
  // (the branch's curvature, for lines sharper than its change over one Δk) [-].
  double slope_change = 0.5;
  std::size_t acoustic_start_modes = 3; // the acoustic branch starts at one of the first k [-]
  // Optical lines: at least this fraction of the k's highest peak and this many times above the
  // higher minimum of their hump (the continuum of a disordered packing has many small humps),
  // in tracks of at least min_optical_points consecutive k [-].
  double optical_fraction = 0.05;
  double optical_prominence = 2.0;
  std::size_t min_optical_points = 5;
  double window_widths = 4.0; // Lorentzian fit window in half widths [-]
};

// One point of a branch: mode index into the spectrum's wavenumbers, the Lorentzian fit, and the
// polarisation share at the peak.
struct BranchPoint {
  std::size_t mode = 0;
  double wavenumber = 0.0; // k [1/m]
  LorentzianFit fit;       // centre ω(k), width γ(k) [rad/s], r²
  double share = 0.0;      // polarisation share at the peak [-]
};

struct Branch {
  bool acoustic = false;
  std::vector<BranchPoint> points; // ascending k, consecutive modes but the skipped ones
};

// Branches of `polarised` (S_l for P, S_t for S); `others` (the other translational and the
// rotational kinetic-energy spectra, same grid; may be empty) set the polarisation share. The
// k marked in `skipped` (empty: none) hold no line of a branch and are passed over. The
// acoustic branch comes first when found; optical branches follow in order of their first k.
std::vector<Branch> follow_branches(const Spectrum& polarised,
                                    const std::vector<const Spectrum*>& others,
                                    const std::vector<bool>& skipped,
                                    const BranchSettings& settings);

// The acoustic branch as a Dispersion (ω(k), γ(k), ω/k, dω/dk, r²); empty without one.
Dispersion acoustic_dispersion(const std::vector<Branch>& branches);

} // namespace granwave::probes
