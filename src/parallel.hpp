// When the step runs on several OpenMP threads: per loop, a work-size threshold; per step, a
// team size chosen by measurement (ThreadTuner).
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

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

// Where the team's threads split the spheres' update after the sweep (forces.cpp). Each thread
// sweeps an equal share of the contacts and owns a range of spheres; after the barrier it adds
// the contributions other threads deferred and runs the integrator's update on a share of the
// spheres. That share starts at its range's first sphere moved by a shift, which follows the
// threads' finishing times: a thread that ends its update later than the next one hands it
// spheres at the end of its share. The owner of the spheres other threads read pays for getting
// their lines back (on this 2-core machine, 16,000 spheres: thread 0's update took 11.5 ns per
// sphere, thread 1's 8.7), so equal ranges finish unequally. Any split gives the same bits: a
// sphere's sums and update are the same operations whichever thread runs them.
class UpdateBalance {
public:
  // Off: the shares are the sweep's ranges, or what set_shift fixed (tests).
  bool adaptive = true;

  // Thread t's update share [begin, end) of `threads`, given the first sphere of each sweep
  // range (`first[0..threads]`, first[threads] the sphere count). Shares are contiguous, in
  // thread order, and cover every sphere once; each boundary stays within half of either
  // neighbouring range.
  std::ptrdiff_t share_begin(int t, std::span<const std::ptrdiff_t> first) const;

  // After a team step with an update: thread t's finishing time and how long its update share
  // took [s], and the sweep ranges' first spheres (the shares follow from them and the shifts).
  // Moves each boundary by a part of the spheres whose update would even out its two threads'
  // finishing times (at most max_move_fraction of the smaller range per step, so one late
  // thread, an interrupt, moves it only a little).
  void record(std::span<const double> finish_s, std::span<const double> update_s,
              std::span<const std::ptrdiff_t> first);

  // Fixes boundary t (1 ≤ t < threads) at `spheres` places below the sweep's (tests).
  void set_shift(int threads, int t, double spheres);

private:
  static constexpr double gain = 0.3;
  static constexpr double max_move_fraction = 1.0 / 64.0;
  // Per boundary between thread t − 1 and t (index t; 0 unused), spheres moved to thread t.
  std::vector<double> shift_;
  void resize(int threads);
};

} // namespace granwave
