// Team size per step, and the split of the update, by measurement (see parallel.hpp).
#include "parallel.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <omp.h>

namespace granwave {

bool thread_count_requested() {
  return std::getenv("OMP_NUM_THREADS") != nullptr;
}

// Below this many particles the step has no loop long enough for a team (parallel_threshold
// counts contacts, about 3 per particle in a dense packing).
constexpr std::size_t tuner_min_particles = parallel_threshold / 4;

void ThreadTuner::next_phase(Phase p) {
  phase_ = p;
  phase_seconds_ = 0.0;
  phase_steps_ = 0;
}

int ThreadTuner::begin_step(int max_threads, std::size_t particles) {
  timing_ = adaptive && max_threads > 1 && particles >= tuner_min_particles;
  if (!timing_) {
    team_ = max_threads;
  } else {
    if (max_threads != max_threads_) { // a new maximum: measure again
      max_threads_ = max_threads;
      next_phase(Phase::try_single);
    }
    if (phase_ == Phase::try_single) team_ = 1;
    if (phase_ == Phase::try_team) team_ = max_threads;
    step_start_ = Clock::now();
  }
  (team_ > 1 ? steps_team : steps_single) += 1;
  return team_;
}

// A team step this many times slower than one thread's ends the team's trial or run: it
// stalls at barriers (the other core is busy), and every further step would cost as much.
constexpr double team_stall_factor = 3.0;
// After the team lost by r×, one thread runs for r × run_seconds before the next trial, at most
// this many times: a trial's first team step costs r single steps, so its share stays small.
constexpr double max_backoff = 30.0;

// After a trial skipped on a busy machine, one thread for this many run_seconds.
constexpr double busy_backoff = 5.0;

// The other jobs occupy more than all cores but ours and half of ours: the 1-minute load
// average (which counts this process's running thread) is ≥ cores + 0.5. On 2 cores with
// `stress -c 2` it is ≈ 3. It lags a rising load by tens of seconds: the timing covers that.
bool machine_busy() {
  double load = 0.0;
  return getloadavg(&load, 1) == 1 && load >= static_cast<double>(omp_get_num_procs()) + 0.5;
}

void ThreadTuner::end_step(bool rebuilt) {
  if (!timing_) return;
  record_step(rebuilt, std::chrono::duration<double>(Clock::now() - step_start_).count());
}

void ThreadTuner::record_step(bool rebuilt, double seconds) {
  if (!timing_) return;
  const bool stalled = team_ > 1 && !rebuilt && single_seconds_per_step_ > 0.0 &&
                       seconds > team_stall_factor * single_seconds_per_step_;
  if (phase_ == Phase::run_chosen) {
    phase_seconds_ -= seconds; // the time left of the run
    if (phase_seconds_ <= 0.0 || stalled) next_phase(Phase::try_single);
    return;
  }
  if (rebuilt) return;
  phase_seconds_ += seconds;
  ++phase_steps_;
  if (!stalled && (phase_seconds_ < trial_seconds || phase_steps_ < trial_min_steps)) return;
  const double per_step = phase_seconds_ / static_cast<double>(phase_steps_);
  if (phase_ == Phase::try_single) {
    single_seconds_per_step_ = per_step;
    trial_seconds_spent_ = phase_seconds_;
    if (consult_load && machine_busy()) { // no team trial: its first step alone would cost several
      next_phase(Phase::run_chosen);
      phase_seconds_ = std::max(busy_backoff * run_seconds, run_over_trial * trial_seconds_spent_);
      return;
    }
    next_phase(Phase::try_team);
    return;
  }
  trial_seconds_spent_ += phase_seconds_;
  const bool team_wins = !stalled && required_speedup * per_step < single_seconds_per_step_;
  team_ = team_wins ? max_threads_ : 1;
  const double backoff = std::clamp(per_step / single_seconds_per_step_, 1.0, max_backoff);
  // The trial's time includes a stalled team step's, so the backoff is not applied on top.
  next_phase(Phase::run_chosen);
  phase_seconds_ = std::max(team_wins ? run_seconds : backoff * run_seconds,
                            run_over_trial * trial_seconds_spent_);
}

void UpdateBalance::resize(int threads) {
  if (static_cast<int>(shift_.size()) != threads)
    shift_.assign(static_cast<std::size_t>(threads), 0.0);
}

void UpdateBalance::set_shift(int threads, int t, double spheres) {
  adaptive = false;
  resize(threads);
  shift_[static_cast<std::size_t>(t)] = spheres;
}

std::ptrdiff_t UpdateBalance::share_begin(int t, std::span<const std::ptrdiff_t> first) const {
  const int threads = static_cast<int>(first.size()) - 1;
  if (t <= 0 || t >= threads || static_cast<int>(shift_.size()) != threads) return first[t];
  // Within half of either neighbouring range: consecutive boundaries cannot cross.
  const std::size_t k = static_cast<std::size_t>(t);
  const double below = 0.5 * static_cast<double>(first[k] - first[k - 1]);
  const double above = 0.5 * static_cast<double>(first[k + 1] - first[k]);
  const double shift = std::clamp(shift_[k], -std::floor(above), std::floor(below));
  return first[k] - static_cast<std::ptrdiff_t>(std::lround(shift));
}

void UpdateBalance::record(std::span<const double> finish_s, std::span<const double> update_s,
                           std::span<const std::ptrdiff_t> first) {
  const int threads = static_cast<int>(first.size()) - 1;
  if (!adaptive || threads < 2) return;
  resize(threads);
  // Seconds per sphere of each share's update (its deferred adds included).
  std::vector<double> per_sphere(static_cast<std::size_t>(threads), 0.0);
  for (int t = 0; t < threads; ++t) {
    const std::ptrdiff_t count = share_begin(t + 1, first) - share_begin(t, first);
    per_sphere[static_cast<std::size_t>(t)] =
        count > 0 ? update_s[static_cast<std::size_t>(t)] / static_cast<double>(count) : 0.0;
  }
  for (int t = 1; t < threads; ++t) {
    const std::size_t k = static_cast<std::size_t>(t);
    // A sphere moved from t − 1 to t makes t − 1 finish earlier by its cost there and t later
    // by its cost in t's share.
    const double cost = per_sphere[k - 1] + per_sphere[k];
    if (!(cost > 0.0) || !std::isfinite(finish_s[k - 1] - finish_s[k])) continue;
    const double limit = max_move_fraction * static_cast<double>(std::min(first[k] - first[k - 1],
                                                                          first[k + 1] - first[k]));
    const double move = std::clamp(gain * (finish_s[k - 1] - finish_s[k]) / cost, -limit, limit);
    const double below = std::floor(0.5 * static_cast<double>(first[k] - first[k - 1]));
    const double above = std::floor(0.5 * static_cast<double>(first[k + 1] - first[k]));
    shift_[k] = std::clamp(shift_[k] + move, -above, below);
  }
}

} // namespace granwave
