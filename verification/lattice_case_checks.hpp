// Checks of the lattice case files (cases/verification/lattices/) through the shipped path: each
// scene is run by `granwave run` (no stages: the built crystal as final.h5) and its probe case by
// `granwave probe`; the dispersion tables (<probe>_dispersion.csv) are compared with the Bloch
// reference of lattice_reference.hpp seen through velocity Verlet, and Bloch modes seeded on the
// probe's column of the checkpoint are measured by projection (lattice_checks.hpp).
#pragma once

#include "verification/check_report.hpp"
#include "verification/lattice_reference.hpp"

#include <string>
#include <vector>

namespace granwave::verification {

// One row of a dispersion table, and what it is against the reference.
struct RidgePoint {
  double wavenumber = 0.0; // k [1/m]
  double frequency = 0.0;  // reported ω [rad/s]
  double width = 0.0;      // reported γ [rad/s]
  double acoustic = 0.0;   // ω̃ of the acoustic branch polarised along the signal [rad/s]
  double nearest = 0.0; // ω̃ of the Bloch line of the record nearest to the reported ω [rad/s]
  double nearest_gap = 0.0; // |ω̃ of the nearest other line of the record − acoustic| [rad/s]
  bool on_acoustic = false; // the nearest line is the acoustic branch
  int branch = -1;          // the table's `branch` column when it has one (−1: none)
};

// Classifies the points of a dispersion table (k, ω, γ, optional branch) of a record of the
// components `components` (P: {2}, S: {0, 1}, the S_t of the probe) of a signal along `axis`,
// against the Bloch lines with a translation in those components, ω̃ = (2/Δt) arcsin(ωΔt/2).
std::vector<RidgePoint> classify_ridge(const SphereLattice& lattice, double time_step, int axis,
                                       const std::vector<int>& components,
                                       const std::vector<double>& wavenumber,
                                       const std::vector<double>& frequency,
                                       const std::vector<double>& width,
                                       const std::vector<int>& branch);

CheckResult lattice_cases_check(const CheckOptions& options);

} // namespace granwave::verification
