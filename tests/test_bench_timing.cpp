// The bench's core-to-core round trip (app/bench_timing.hpp): it ends, and reports a time only
// when it had a partner.
#include "app/bench_timing.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <omp.h>

namespace {

using granwave::app::core_to_core_round_trip_ns;

// A deadline that is not honoured hangs the test (ctest's timeout ends it): no clock here.
TEST(CoreToCoreRoundTrip, EndsWithAPositiveTime) {
  const double ns = core_to_core_round_trip_ns(0.01);
  ASSERT_TRUE(std::isfinite(ns));
  // One trip is at least two stores, each seen by the other thread: far above 1 ns. A partner
  // that is descheduled (ctest runs tests side by side) makes it long, never zero.
  EXPECT_GT(ns, 1.0);
}

TEST(CoreToCoreRoundTrip, WithoutASecondThreadItIsNaN) {
  // Inside an active region the inner one gets one thread: no partner.
  omp_set_max_active_levels(1);
  double ns = 0.0;
#pragma omp parallel num_threads(2)
#pragma omp single
  ns = core_to_core_round_trip_ns(0.01);
  EXPECT_TRUE(std::isnan(ns));
}

} // namespace
