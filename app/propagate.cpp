// `granwave propagate CALIBRATION_DIR PROBES.yaml`: the posterior of a calibration carried
// through the probes (calibration/propagation.hpp); this file parses the options, prints the
// bands and starts the plot.
#include "app/child_process.hpp"
#include "app/commands.hpp"
#include "calibration/propagation.hpp"
#include "src/input_error.hpp"

#include <filesystem>
#include <iostream>

namespace granwave::app {
namespace {

namespace fs = std::filesystem;

const char* propagate_help =
    "usage: granwave propagate CALIBRATION_DIR PROBES.yaml [--out DIR] [--resume] [--samples N]\n\n"
    "Carries the posterior of a finished calibration (`granwave calibrate --out CALIBRATION_DIR`)\n"
    "through a probe case: the N highest-weight successful samples of the final iteration\n"
    "(default 10; their weights renormalised) each run the calibration's forward scene with\n"
    "checkpoints at the probe states (the stems state_b<branch>_e<e_a> of the checkpoints listed\n"
    "in PROBES.yaml), then the static and dynamic probes of PROBES.yaml at those states.\n"
    "Output folder (default CALIBRATION_DIR/propagate_<probe case name>):\n"
    "  propagation.csv / .h5   per state: weighted mean, 5 % and 95 % quantiles and the weight\n"
    "                          with a finite value of p, q, porosity, moduli, velocities\n"
    "  values.csv / .h5        the same quantities per sample and state\n"
    "  samples.csv / .h5       the samples: calibration index, weights, parameters, times\n"
    "  dispersion_<state>_<probe>.csv / .h5   ω(k), v(k): weighted mean and 90 % band\n"
    "  bands.png, dispersion_band.png         v_p, v_s (and M_z, G_xz) vs p'; v(k) bands\n"
    "  samples/sample_NNNNN/   each sample's checkpoints (run/), probe outputs (probes/) and\n"
    "                          record (done.txt: parameters, times, the probe case)\n"
    "--resume keeps the finished samples (marked by samples/sample_NNNNN/done.txt); when only the\n"
    "probe case changed, it reruns the probes on the kept stress paths.\n";

} // namespace

int propagate_command(const std::vector<std::string>& args) {
  const Options o =
      parse_options("propagate", args, {"--out", "--samples"}, {"--resume", "--help"});
  if (o.has("--help")) {
    std::cout << propagate_help;
    return 0;
  }
  if (o.positional.size() != 2)
    throw InputError("granwave propagate: expected CALIBRATION_DIR PROBES.yaml (see --help)");
  calibration::PropagationSettings settings;
  settings.calibration_dir = o.positional[0];
  settings.probe_case = o.positional[1];
  settings.out = o.value("--out");
  settings.resume = o.has("--resume");
  settings.progress = &std::cout;
  if (const std::string v = o.value("--samples"); !v.empty()) {
    std::size_t used = 0;
    try {
      settings.samples = std::stoll(v, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != v.size())
      throw InputError("granwave propagate: --samples: expected an integer >= 1, got '" + v + "'");
  }
  const probes::ProbeLog log{
      [](const std::string& line) { std::cout << line << std::endl; },
      [](const std::string& line) {
        std::cerr << "granwave propagate: warning: " << line << std::endl;
      },
      [](const std::string& line) { std::cerr << "granwave propagate: " << line << std::endl; }};
  const calibration::PropagationReport r = calibration::propagate(settings, log);

  if (run_child(
          {"/usr/bin/python3",
           (std::filesystem::path(GRANWAVE_SOURCE_DIR) / "calibration" / "plot_propagation.py")
               .string(),
           r.out.string()}) != 0)
    std::cerr << "granwave propagate: warning: could not plot with calibration/plot_propagation.py "
                 "(needs "
                 "/usr/bin/python3 with matplotlib)\n";

  std::cout << "propagate: " << r.fresh << " new samples, " << r.reprobed << " probed again, "
            << r.read_back << " read back; wrote " << (r.out / "propagation.csv").string()
            << std::endl;
  for (const auto& l : r.lines)
    std::cout << "  " << l.state << ": " << l.quantity << " " << l.stats.mean << " [" << l.stats.q05
              << ", " << l.stats.q95 << "] " << l.unit << "\n";
  return 0;
}

} // namespace granwave::app
