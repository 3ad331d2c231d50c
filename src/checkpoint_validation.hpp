// The one validator of a decoded checkpoint state (run, probe, resume and calibration read
// through it): every index, offset and count, every float finite, positive radii and masses, a
// finite invertible cell of positive volume, and velocities within a stated physical limit. It
// sees only the decoded arrays, so it is fuzzed without HDF5 (tests/fuzz/).
#pragma once

#include "state.hpp"

#include <string>

namespace granwave {

struct StateLimits {
  // |v| and |ω| R above this [m/s] are rejected: far above the P-wave speed of any solid the
  // code models (glass ≈ 5.8e3 m/s, steel ≈ 5.9e3 m/s): no granular state reaches it, while
  // 1e200 m/s (a damaged file) would make the kinetic energy infinite.
  double max_speed = 1.0e5;
  // Positions and reference positions within this many cell lengths of the cell (fractional
  // coordinates, |s| ≤ bound, as for imported packings): beyond, the wrap loses more than
  // 1e-13 of a cell.
  double max_fractional_coordinate = 1.0e3;
  // The cell's perpendicular widths must be at least this fraction of the largest radius: a
  // thinner cell makes a particle overlap its own images by more than a radius.
  double min_width_over_max_radius = 1.0;
};

// Throws InputError "<source>: dataset '<path>' index <k>: value <v> <unit>: <rule>" for the
// first violation. `source` names the file. Checks, in order: array lengths agree (N ≥ 1
// particles, C ≥ 0 contacts); ids a permutation of 0 … N − 1; per particle finite x, v, ω, F, τ, R
// > 0, m > 0, I > 0, |v| and |ω| R ≤ max_speed, |fractional x| ≤ bound; the cell h and L finite,
// det h > 0, widths ≥ min_width × R_max; per contact 0 ≤ i ≤ j < N (i == j only for a self-image,
// shift ≠ 0), |shift_a| ≤ 2 (⌈(2 R_max + skin)/w_a⌉ + 1) + 2 (what a Verlet build and the wraps
// after it can produce), every float finite; the neighbour list's skin, R_max, reference h and
// positions finite, offset of length N + 1, offset[0] = 0, monotone, offset[N] = 2C = |contact_of|,
// and every entry 2c + side names a contact c < C whose side is the particle listing it.
void validate_state(const State& state, const std::string& source, const StateLimits& limits = {});

} // namespace granwave
