// Verification on extreme and unstable cases (issue "stability on stiff and extreme cases",
// verification_formulas §1c, §3, §5): scale invariance over E = 1e6…1e12 Pa and R = 1 µm…10 mm,
// a 1:10 size ratio, friction angles 0 and 1.5 rad, an overlap of 10 % of the radius, and the
// frictionless simple cubic crystal, which is mechanically unstable and must be reported so.
#pragma once

#include "verification/check_report.hpp"
#include "verification/lattice.hpp"

#include <optional>
#include <string>
#include <vector>

namespace granwave::verification {

// The most negative ω² of the Bloch matrices (pre-force and lever arm included) over the given
// wavevectors, and a message naming the instability when it is negative beyond rounding
// (|ω²| > 1e-9 ω_max²): such a crystal has no stable equilibrium and no run on it means anything.
struct MechanicalStability {
  double min_squared_frequency = 0.0; // ω² [rad²/s²]
  Vec3 wavevector = Vec3::Zero();     // where it occurs [1/m]
  int branch = 0;
  std::optional<std::string> instability; // set when unstable
};
MechanicalStability mechanical_stability(const SphereLattice& lattice,
                                         const std::vector<Vec3>& wavevectors);

std::vector<CheckRow> scale_invariance_check(const CheckOptions& options);
std::vector<CheckRow> extreme_contacts_check(const CheckOptions& options);
std::vector<CheckRow> unstable_lattice_check(const CheckOptions& options);

} // namespace granwave::verification
