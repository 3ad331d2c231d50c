// Every registered verification check passes in quick mode (label verification): one test per
// check, each row reported on failure with its numbers.
#include "verification/check_report.hpp"

#include <algorithm>
#include <gtest/gtest.h>
#include <omp.h>
#include <stdexcept>

namespace granwave::verification {
namespace {

void expect_check_passes(const std::string& name) {
  // One thread: the checks are small (≤ 32 particles) and their results do not depend on the
  // thread count (bit-identical, test_torque_identity), while OpenMP barriers on an
  // oversubscribed machine (ctest -j) make them up to 100× slower.
  omp_set_num_threads(1);
  CheckOptions options;
  options.quick = true;
  const Report report = run_checks(options, name);
  ASSERT_FALSE(report.rows.empty()) << name << " produced no rows";
  for (const CheckRow& r : report.rows)
    EXPECT_TRUE(r.pass) << r.name << " " << r.quantity << ": simulated " << r.simulated
                        << ", reference " << r.reference << " [" << r.lower << ", " << r.upper
                        << "], rel_error " << r.rel_error << ", tolerance " << r.tolerance << " "
                        << r.note;
}

TEST(VerificationChecks, RegistryHasTheCollisionChecks) {
  std::vector<std::string> names;
  for (const Check& c : all_checks())
    names.push_back(c.name);
  for (const char* expected :
       {"hertz_collision", "oblique_gross_sliding", "energy_conservation", "stability_guard"})
    EXPECT_NE(std::find(names.begin(), names.end(), expected), names.end()) << expected;
  EXPECT_THROW(run_checks(CheckOptions{}, "no_such_check"), std::invalid_argument);
}

TEST(VerificationChecks, HertzCollision) {
  expect_check_passes("hertz_collision");
}
TEST(VerificationChecks, ObliqueGrossSliding) {
  expect_check_passes("oblique_gross_sliding");
}
TEST(VerificationChecks, EnergyConservation) {
  expect_check_passes("energy_conservation");
}
TEST(VerificationChecks, StabilityGuard) {
  expect_check_passes("stability_guard");
}

} // namespace
} // namespace granwave::verification
