// Progress lines of a long stepping loop (a dynamic probe's run): at most one line per
// `interval` seconds of wall time with the run's name, step / total, simulated time, % done and
// an ETA from the mean wall time per step so far. The clock is read only every `check_every`
// steps, so a step costs one integer test; a run shorter than the interval prints nothing.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

namespace granwave::probes {

// "<name>: step <s>/<total> (<%>), t <t> of <T> s, <elapsed> elapsed, ETA <eta>" (no newline).
std::string progress_line(const std::string& name, std::int64_t step, std::int64_t total,
                          double time_step, double elapsed_s);

// Clock reads every ~1e6 particle-steps (≈ 0.1 s at the ~100 ns per particle-step of the
// contact loop), so the interval is met within ~0.1 s whatever the column's size.
std::int64_t progress_check_every(std::size_t particles);

class ProgressMeter {
public:
  using Sink = std::function<void(const std::string&)>;
  using Clock = std::function<double()>; // wall seconds, monotonic

  // An empty sink makes every call a no-op. An empty clock uses std::chrono::steady_clock.
  ProgressMeter(std::string name, std::int64_t total_steps, double time_step, Sink sink,
                std::int64_t check_every, double interval_s = 10.0, Clock clock = {});

  // Called once per step with the number of steps done; prints when due.
  void update(std::int64_t steps_done) {
    if (!sink_ || steps_done % check_every_ != 0) return;
    poll(steps_done);
  }

  int lines() const { return lines_; }

private:
  void poll(std::int64_t steps_done);

  std::string name_;
  std::int64_t total_;
  double time_step_;
  Sink sink_;
  std::int64_t check_every_;
  double interval_;
  Clock clock_;
  double start_ = 0.0, last_ = 0.0;
  int lines_ = 0;
};

} // namespace granwave::probes
