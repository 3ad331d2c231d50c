// Runs the lattice and EMT verification checks (lattice_checks.hpp, emt_checks.hpp) in quick
// mode: every row passes.
#include "verification/emt_checks.hpp"
#include "verification/lattice_checks.hpp"

#include <gtest/gtest.h>

namespace granwave::verification {
namespace {

void expect_all_pass(const std::vector<CheckRow>& rows) {
  ASSERT_FALSE(rows.empty());
  for (const CheckRow& r : rows)
    EXPECT_TRUE(r.pass) << r.name << " " << r.quantity << ": simulated " << r.simulated
                        << ", reference " << r.reference << ", rel_error " << r.rel_error
                        << ", tolerance " << r.tolerance << " [" << r.lower << ", " << r.upper
                        << "] " << r.note;
}

TEST(LatticeChecks, ModeProjectionQuick) {
  CheckOptions options;
  options.quick = true;
  expect_all_pass(lattice_mode_projection_check(options));
}

TEST(LatticeChecks, StabilityQuick) {
  CheckOptions options;
  options.quick = true;
  expect_all_pass(lattice_stability_check(options));
}

TEST(EmtChecks, PressureIdentityQuick) {
  CheckOptions options;
  options.quick = true;
  expect_all_pass(emt_pressure_identity_check(options));
}

} // namespace
} // namespace granwave::verification
