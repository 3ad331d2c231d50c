// Progress lines of long runs (progress.hpp): when they are printed, what they say, and that
// the clock is read only every N steps. A fake clock makes every number exact (no timing).
#include "probes/progress.hpp"

#include <gtest/gtest.h>
#include <string>
#include <vector>

namespace granwave::probes {
namespace {

struct FakeClock {
  double now = 0.0, tick = 1.0; // each read advances the clock by `tick` seconds
  int reads = 0;
  ProgressMeter::Clock fn() {
    return [this] {
      ++reads;
      const double t = now;
      now += tick;
      return t;
    };
  }
};

TEST(Progress, LineCarriesStepTimePercentAndEta) {
  // 1,000 of 10,000 steps of 1e-9 s in 10 s: 10 %, t 1e-6 of 1e-5 s, 9,000 steps at 10 ms left.
  EXPECT_EQ(progress_line("s: p_impulse_11 time domain", 1000, 10000, 1e-9, 10.0),
            "s: p_impulse_11 time domain: step 1000/10000 (10.0 %), t 1e-06 of 1e-05 s, 10 s "
            "elapsed, ETA 90 s");
  EXPECT_EQ(progress_line("x", 1, 4, 1.0, 300.0),
            "x: step 1/4 (25.0 %), t 1 of 4 s, 5.0 min elapsed, ETA 15.0 min");
  EXPECT_EQ(progress_line("x", 1, 2, 1.0, 9000.0),
            "x: step 1/2 (50.0 %), t 1 of 2 s, 2.5 h elapsed, ETA 2.5 h");
}

TEST(Progress, AtMostOneLinePerIntervalAndClockEveryNSteps) {
  FakeClock c;
  std::vector<std::string> lines;
  ProgressMeter m(
      "run", 10000, 1e-9, [&](const std::string& l) { lines.push_back(l); }, 100, 10.0, c.fn());
  for (std::int64_t s = 1; s <= 10000; ++s)
    m.update(s);
  // One read at the start, one per multiple of 100 below the total (99): the clock reads
  // 1, 2, …, 99 s there, so a line at 10, 20, …, 90 s, i.e. at steps 1000, 2000, …, 9000.
  EXPECT_EQ(c.reads, 100);
  ASSERT_EQ(lines.size(), 9u);
  EXPECT_EQ(m.lines(), 9);
  EXPECT_EQ(lines.front(), progress_line("run", 1000, 10000, 1e-9, 10.0));
  EXPECT_EQ(lines.back(), progress_line("run", 9000, 10000, 1e-9, 90.0));
}

TEST(Progress, ShortRunPrintsNothingAndNoSinkReadsNoClock) {
  FakeClock c;
  int lines = 0;
  ProgressMeter shortrun(
      "run", 500, 1e-9, [&](const std::string&) { ++lines; }, 100, 10.0, c.fn());
  for (std::int64_t s = 1; s <= 500; ++s)
    shortrun.update(s);
  EXPECT_EQ(lines, 0); // 4 polls at 1–4 s: below the 10 s interval
  FakeClock quiet;
  ProgressMeter off("run", 100000, 1e-9, {}, 1, 0.0, quiet.fn());
  for (std::int64_t s = 1; s <= 100000; ++s)
    off.update(s);
  EXPECT_EQ(quiet.reads, 0);
}

TEST(Progress, CheckIntervalScalesWithParticles) {
  // ~1e6 particle-steps between clock reads, at least every step.
  EXPECT_EQ(progress_check_every(1000), 1000);
  EXPECT_EQ(progress_check_every(220000), 4);
  EXPECT_EQ(progress_check_every(5'000'000), 1);
  EXPECT_EQ(progress_check_every(0), 1'000'000);
}

} // namespace
} // namespace granwave::probes
