#include "probes/progress.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <utility>

namespace granwave::probes {
namespace {

// "42 s", "6.5 min", "2.3 h": the unit a reader takes in at a glance.
std::string duration(double s) {
  char buf[32];
  if (s < 120.0)
    std::snprintf(buf, sizeof buf, "%.0f s", s);
  else if (s < 7200.0)
    std::snprintf(buf, sizeof buf, "%.1f min", s / 60.0);
  else
    std::snprintf(buf, sizeof buf, "%.1f h", s / 3600.0);
  return buf;
}

double steady_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

} // namespace

std::string progress_line(const std::string& name, std::int64_t step, std::int64_t total,
                          double time_step, double elapsed_s) {
  const double frac = total > 0 ? static_cast<double>(step) / static_cast<double>(total) : 1.0;
  // Mean wall time per step so far times the steps left (the cost per step is constant in an
  // undamped probe: same particles, same contacts).
  const double eta =
      step > 0 ? elapsed_s * static_cast<double>(total - step) / static_cast<double>(step) : 0.0;
  char buf[160];
  std::snprintf(buf, sizeof buf, "step %lld/%lld (%.1f %%), t %.4g of %.4g s, ",
                static_cast<long long>(step), static_cast<long long>(total), 100.0 * frac,
                static_cast<double>(step) * time_step, static_cast<double>(total) * time_step);
  return name + ": " + buf + duration(elapsed_s) + " elapsed, ETA " + duration(eta);
}

std::int64_t progress_check_every(std::size_t particles) {
  return std::max<std::int64_t>(
      1, 1'000'000 / static_cast<std::int64_t>(std::max<std::size_t>(1, particles)));
}

ProgressMeter::ProgressMeter(std::string name, std::int64_t total_steps, double time_step,
                             Sink sink, std::int64_t check_every, double interval_s, Clock clock)
    : name_(std::move(name)), total_(total_steps), time_step_(time_step), sink_(std::move(sink)),
      check_every_(std::max<std::int64_t>(1, check_every)), interval_(interval_s),
      clock_(clock ? std::move(clock) : Clock(steady_seconds)) {
  if (sink_) start_ = last_ = clock_();
}

void ProgressMeter::poll(std::int64_t steps_done) {
  if (steps_done <= 0 || steps_done >= total_) return; // the run's own line reports the end
  const double now = clock_();
  if (now - last_ < interval_) return;
  last_ = now;
  ++lines_;
  sink_(progress_line(name_, steps_done, total_, time_step_, now - start_));
}

} // namespace granwave::probes
