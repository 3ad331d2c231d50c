// Verification checks of the pressure–contact identities behind Hertzian EMT
// (verification_formulas §2): P = (1/3V) Σ_c F_c·ℓ_c on a packing run through the core.
#pragma once

#include "verification/check_report.hpp"

#include <vector>

namespace granwave::verification {

std::vector<CheckRow> emt_pressure_identity_check(const CheckOptions& options);

} // namespace granwave::verification
