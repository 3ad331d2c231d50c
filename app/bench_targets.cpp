// The speed issue's targets (bench_targets.hpp).
#include "app/bench_targets.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace granwave::app {
namespace {

// NaN for none; the mean of the middle two for an even count.
double median(std::vector<double> values) {
  if (values.empty()) return std::nan("");
  std::sort(values.begin(), values.end());
  const std::size_t m = values.size() / 2;
  return values.size() % 2 ? values[m] : 0.5 * (values[m - 1] + values[m]);
}

} // namespace

// The speed issue's targets, each as {"value", "target", "met"} (null where its runs are not in
// this bench, e.g. --quick has no 1,024,000): one thread ≥ 1.4e7 particle-steps/s at 2,000 and
// 16,000 (native build); 2 threads ≥ 1.6× one at 16,000, 128,000 and 1,024,000 (quiet
// machine); default threads at most 1.2× the wall time of one at each size (busy machine);
// 1,024,000 at most 1.3× the cost per particle-step of 16,000; ≤ 650 bytes per particle; each stage
// kind ≥ 0.8× `run`; the relaxation ≥ 2× less CPU with p and q within 1e-3 (the relaxation's time
// step against the scene's, on the same state).
std::string targets_json(const std::vector<BenchRun>& runs, const RelaxationTiming& relaxation) {
  // The median over the rounds of a setting (the 1-thread, default and 2-thread rows alternate,
  // so a load that comes and goes shifts all three alike).
  const auto rate = [&](const std::string& what, std::size_t n, const std::string& threads,
                        const std::string& cell) {
    std::vector<double> rates;
    for (const BenchRun& r : runs)
      if (r.what == what && r.n_particles == n && r.threads == threads && r.cell == cell)
        rates.push_back(r.particle_steps_per_s);
    return median(rates);
  };
  std::ostringstream js;
  js.precision(6);
  bool first = true;
  const auto entry = [&](const std::string& name, double value, double target, bool at_most) {
    js << (first ? "" : ", ") << "\"" << name << "\": {\"value\": ";
    first = false;
    if (std::isfinite(value))
      js << value << ", \"target\": " << target
         << ", \"met\": " << ((at_most ? value <= target : value >= target) ? "true" : "false")
         << "}";
    else
      js << "null, \"target\": " << target << ", \"met\": null}";
  };
  entry("one_thread_2000", rate("step", 2000, "1", "fixed"), 1.4e7, false);
  entry("one_thread_16000", rate("step", 16000, "1", "fixed"), 1.4e7, false);
  for (const std::size_t n : {16000, 128000, 1024000})
    entry(std::string("two_threads_speedup_").append(std::to_string(n)),
          rate("step", n, "2", "fixed") / rate("step", n, "1", "fixed"), 1.6, false);
  for (const std::size_t n : {2000, 16000, 128000, 1024000})
    entry(std::string("default_wall_over_one_thread_").append(std::to_string(n)),
          rate("step", n, "1", "fixed") / rate("step", n, "default", "fixed"), 1.2, true);
  entry("cost_1024000_over_16000",
        rate("step", 16000, "1", "fixed") / rate("step", 1024000, "1", "fixed"), 1.3, true);
  entry("bytes_per_particle", runs.empty() ? std::nan("") : runs.front().bytes_per_particle, 650.0,
        true);
  const auto stage_rate = [&](const std::string& kind) {
    for (const BenchRun& r : runs)
      if (r.what == kind) return r.particle_steps_per_s;
    return std::nan("");
  };
  for (const char* kind : {"compress", "relax", "strain_path"})
    entry(std::string(kind).append("_over_run"), stage_rate(kind) / stage_rate("run"), 0.8, false);
  entry("relaxation_cpu_cut", relaxation.cpu_scene_s / relaxation.cpu_larger_s, 2.0, false);
  entry("relaxation_stress_change",
        relaxation.converged ? std::max(relaxation.p_change, relaxation.q_change) : std::nan(""),
        1e-3, true);
  std::string out(1, '{'); // (not "{" + …: GCC 12 -Wrestrict false positive)
  out += js.str();
  out += '}';
  return out;
}

} // namespace granwave::app
