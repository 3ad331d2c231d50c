// When the step runs on several OpenMP threads: per loop, a work-size threshold; per step, a
// team size chosen by measurement (ThreadTuner).
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>

namespace granwave {

// Loops shorter than this run on one thread: below it, thread start-up and barriers cost more
// than the work (and much more when the machine's other core is busy).
inline constexpr std::ptrdiff_t parallel_threshold = 1024;

// True when the environment sets OMP_NUM_THREADS.
bool thread_count_requested();

// Chooses the team size of each step, 1 or the OpenMP maximum (omp_get_max_threads()), by
// timing both on the running simulation: ~trial_seconds (and at least trial_min_steps steps) on
// one thread, then the team (cut short when it stalls), then the faster (the team only if
// ≥ required_speedup faster) for run_seconds, or, when the team lost by r×, one thread for
// r × run_seconds (r ≤ 30; parallel.cpp), each at least run_over_trial times the trial's
// time; a team step 3× slower than one thread ends a team phase at once. The run's
// length scales with the trial so that the trials cost a bounded share of a long run at any
// size: at 1,024,000 spheres the four one-thread steps of a trial took 0.4 s, and with runs
// of 1 s a sixth of all steps ran on one thread. Results do not depend on the team
// size (forces are gathered in a fixed order), so switching changes no bit. On a busy machine a
// team whose threads wait for each other at every barrier while the other core runs someone
// else's job is many times slower than one thread (measured: 50× at load 17, 2,000 spheres).
// Steps that rebuild the neighbour list are left out of the trials (they cost several steps).
class ThreadTuner {
public:
  // Off: every step uses the OpenMP maximum (tests of thread-count independence, benchmarks).
  // Off by default when the environment sets OMP_NUM_THREADS: a count asked for is used.
  bool adaptive = !thread_count_requested();
  // Off: the load average is not consulted (tests drive the tuner with made-up step times).
  bool consult_load = true;

  // The team size for the next step, given the OpenMP maximum and the number of particles.
  int begin_step(int max_threads, std::size_t particles);
  // After the step; `rebuilt`: the step rebuilt the neighbour list.
  void end_step(bool rebuilt);
  // end_step with the step's wall time given [s] (tests drive the choice with made-up times).
  void record_step(bool rebuilt, double seconds);
  // The first trial is over: the team size is the tuner's choice, not a trial's.
  bool chosen() const { return phase_ == Phase::run_chosen; }

  // Steps taken on one thread and on the full team (since the tuner was made) [-].
  std::int64_t steps_single = 0;
  std::int64_t steps_team = 0;

private:
  using Clock = std::chrono::steady_clock;
  static constexpr double trial_seconds = 0.02;
  static constexpr std::int64_t trial_min_steps = 4;
  static constexpr double run_seconds = 1.0;
  static constexpr double run_over_trial = 30.0;
  static constexpr double required_speedup = 1.1;
  enum class Phase { try_single, try_team, run_chosen };
  Phase phase_ = Phase::try_single;
  int max_threads_ = 1;
  int team_ = 1;
  bool timing_ = false;
  Clock::time_point step_start_{};
  double phase_seconds_ = 0.0;
  std::int64_t phase_steps_ = 0;
  double single_seconds_per_step_ = 0.0;
  double trial_seconds_spent_ = 0.0; // the current trial's one-thread and team phases [s]
  void next_phase(Phase p);
};

} // namespace granwave
