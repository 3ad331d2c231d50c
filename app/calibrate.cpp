// `granwave calibrate CASE.yaml [--resume] [--out DIR]`: Bayesian calibration by iterated SIS
// (calibration/, SCIENCE §8). Model dem_oedometer runs the oedometric DEM scene per sample;
// offline re-weights runs made earlier or by another code.
#include "app/child_process.hpp"
#include "app/commands.hpp"
#include "app/output_folder.hpp"
#include "calibration/calibration_case.hpp"
#include "calibration/dem_oedometer_model.hpp"
#include "calibration/offline_calibration.hpp"
#include "calibration/sha256.hpp"
#include "granwave_version.hpp"
#include "src/results_writer.hpp"
#include "src/scene.hpp"

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

namespace granwave::app {
namespace {

namespace fs = std::filesystem;

const char* calibrate_help =
    "usage: granwave calibrate CASE.yaml [--out DIR] [--resume]\n\n"
    "Calibrates the case's parameters against a measured record (iterated sequential importance\n"
    "sampling). Output folder (default out/<case name>):\n"
    "  iterations.csv / .h5         per iteration: σ, ESS, posterior mean, CoV, best sample\n"
    "  iter_KKK/samples.csv / .h5   parameters, misfit, relative RMS errors, weights\n"
    "  iter_KKK/observables.csv/.h5 per-sample observables at the data points\n"
    "  iter_KKK/*.png               pair plot coloured by weight, ensemble band over the data\n"
    "  runs/iter_KKK/run_NNNNN.txt  every finished forward run (for --resume)\n"
    "  case.yaml                    the case file (for granwave propagate)\n"
    "  provenance.yaml              version, git hash, SHA-256 of every input, σ and ESS per "
    "iteration\n"
    "  grainlearning/iter{k}/       each iteration's ensemble in GrainLearning's layout\n"
    "  iter_KKK/next_proposal.txt, iter_KKK/next_samples*  (offline) the next proposal and "
    "samples\n"
    "Model types: dem_oedometer (scene: a checkpoint packing + servo + strain_path through the\n"
    "data points); offline (iterations: parameter tables + run files, granwave's or "
    "GrainLearning's\n"
    "layout, re-weighted in order); linear (matrix:\n"
    "y = A θ, closed-form posterior, for checking the filter).\n"
    "Across processes: mpirun -np K granwave-mpi calibrate CASE.yaml (same options; --out on a\n"
    "file system every rank sees).\n";

void plot(const fs::path& iter_dir, const calibration::DataSpec& data) {
  const fs::path script = fs::path(GRANWAVE_SOURCE_DIR) / "calibration" / "plot_calibration.py";
  std::string obs, scales;
  for (std::size_t k = 0; k < data.observables.size(); ++k) {
    obs += (k ? "," : "") + data.observables[k];
    const std::string& u = data.units[k];
    scales += std::string(k ? "," : "") + (u == "MPa" ? "1e6" : u == "kPa" ? "1e3" : "1");
  }
  if (run_child({"/usr/bin/python3", script.string(), iter_dir.string(), data.file.string(),
                 data.control, obs, scales}) != 0)
    std::cerr
        << "granwave calibrate: warning: could not plot (needs /usr/bin/python3 with matplotlib)\n";
}

std::string file_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// provenance.yaml: what made the calibration and from which inputs (SHA-256 of each file).
void write_provenance(const fs::path& out, const calibration::CalibrationCase& c,
                      std::vector<fs::path> inputs,
                      const std::vector<calibration::IterationResult>& iterations,
                      const std::vector<std::string>& proposals) {
  inputs.insert(inputs.begin(), {c.file, c.data.file});
  if (!c.model.scene.empty() && fs::exists(c.model.scene)) inputs.push_back(c.model.scene);
  std::ostringstream y;
  y << "program: granwave calibrate\nversion: " << version_string << "\ngit: " << git_hash
    << "\ncase: " << c.file.string() << "\nmodel: " << c.model.type << "\ninputs:\n";
  for (const auto& f : inputs)
    y << "  - {file: '" << f.string() << "', sha256: " << calibration::sha256_file(f) << "}\n";
  y << "iterations:\n";
  char line[256];
  for (std::size_t k = 0; k < iterations.size(); ++k) {
    const auto& it = iterations[k];
    std::snprintf(line, sizeof line,
                  "  - {iteration: %zu, samples: %zu, failed: %zu, sigma: %.17g, ess_fraction: "
                  "%.17g, proposal: %s, "
                  "correction_used: %s}\n",
                  it.iteration, it.runs.size(), it.failed, it.sigma, it.ess_fraction,
                  k < proposals.size() ? proposals[k].c_str()
                                       : (it.iteration == 0 ? "none" : "previous"),
                  it.correction_used ? "true" : "false");
    y << line;
  }
  write_text_atomic(out / "provenance.yaml", y.str());
}

} // namespace

int calibrate_command(const std::vector<std::string>& args, const ProcessGroup& group) {
  const Options o = parse_options("calibrate", args, {"--out"}, {"--resume", "--help"});
  const bool lead = group.rank == 0; // the rank that prints, plots and writes the outputs
  if (o.has("--help")) {
    if (lead) std::cout << calibrate_help;
    return 0;
  }
  if (o.positional.size() != 1)
    throw InputError("granwave calibrate: expected one case file (see --help)");
  const calibration::CalibrationCase c = calibration::load_calibration_case(o.positional[0]);
  const fs::path out = o.value("--out", (fs::path("out") / c.name).string());
  if (!fs::exists(c.data.file)) {
    if (!c.data.optional)
      throw InputError(
          c.file.string() + ": key 'data.file': no such file '" + c.data.file.string() +
          "' (set data.optional: true to skip the calibration when the data is absent)");
    if (lead)
      std::cerr << "granwave calibrate: skipped: measured record " << c.data.file
                << " is absent (data.optional in " << c.file.string() << ")\n";
    return 0;
  }
  const calibration::Observations data = calibration::load_observations(c.data);
  const bool mixed = c.model.type == "offline" && c.model.continue_with != "none";
  if (c.model.type == "offline" && !mixed) {
    if (!lead) return 0; // no forward runs to share out
    const OutputFolder folder(out, "calibrate");
    write_text_atomic(out / "case.yaml", file_text(c.file));
    const calibration::OfflineChainResult r = calibration::run_offline_chain(c, data, out);
    calibration::export_grainlearning(c, data, r.iterations, out);
    write_provenance(out, c, r.inputs, r.iterations, r.proposals);
    for (const auto& it : r.iterations) {
      std::cout << "offline iteration " << it.iteration << ": " << it.runs.size() << " runs ("
                << it.failed << " failed), sigma " << it.sigma << ", ESS/N " << it.ess_fraction
                << (it.correction_used ? ", proposal-corrected" : "") << "\n";
      for (std::size_t j = 0; j < c.parameters.size(); ++j)
        std::cout << "  " << c.parameters[j].name << ": mean "
                  << it.mean(static_cast<Eigen::Index>(j)) << ", CoV "
                  << it.cov(static_cast<Eigen::Index>(j)) << "\n";
    }
    char name[32];
    std::snprintf(name, sizeof name, "iter_%03zu", r.iterations.back().iteration);
    plot(out / name, c.data);
    return 0;
  }
  if (mixed && group.ranks > 1)
    throw InputError(c.file.string() +
                     ": key 'model.continue': mixed mode runs in one process (granwave calibrate)");
  if (fs::exists(out / "runs") && !o.has("--resume"))
    throw InputError(
        "granwave calibrate: " + (out / "runs").string() +
        " holds runs of an earlier calibration: pass --resume or choose another --out");
  calibration::ForwardModel model;
  if (c.model.type == "linear" || c.model.continue_with == "linear") {
    model = calibration::make_linear_model(c, data);
  } else {
    if (c.model.scene.empty())
      throw InputError(c.file.string() + ": model.scene: missing (the oedometric scene)");
    model = calibration::make_dem_oedometer_model(c.model.scene, c.parameters, data);
  }
  if (const char* kill_after = std::getenv("GRANWAVE_CALIBRATE_KILL_AFTER_RUNS")) {
    // Crash test: the process kills itself (SIGKILL: no unwinding, no flushing) when it starts
    // forward run n + 1, so that a resume can be checked against a real mid-iteration kill.
    const auto n = std::strtoull(kill_after, nullptr, 10);
    auto calls = std::make_shared<std::atomic<unsigned long long>>(0);
    model = [model, n, calls](const Eigen::VectorXd& theta) {
      if (calls->fetch_add(1) >= n) std::raise(SIGKILL);
      return model(theta);
    };
  }
  calibration::SisSettings settings = c.filter;
  settings.rank = group.rank;
  settings.ranks = group.ranks;
  settings.barrier = group.barrier;
  // The lead rank holds the folder's lock for the whole calibration (a second calibration into
  // it refuses, exit 2), taken before any rank may write.
  std::optional<OutputFolder> folder;
  if (lead) folder.emplace(out, "calibrate");
  // No rank may create out/runs before every rank has made the check above.
  if (group.ranks > 1) group.barrier();
  if (lead) {
    // The case itself, for `granwave propagate` (which reruns its forward scene).
    write_text_atomic(out / "case.yaml", file_text(c.file));
  }
  // Mixed mode: the foreign iterations first (re-weighted, written), then own iterations.
  calibration::OfflineChainResult offline;
  if (mixed) offline = calibration::run_offline_chain(c, data, out);
  const calibration::SisResult r =
      calibration::continue_sis(c.parameters, data, model, settings, out, offline.iterations);
  if (!lead) return 0;
  if (r.stop_reason != "interrupted") {
    calibration::export_grainlearning(c, data, r.iterations, out);
    write_provenance(out, c, offline.inputs, r.iterations, offline.proposals);
  }
  std::cout << "calibration " << c.name << ": " << r.iterations.size() << " iterations, "
            << r.new_runs << " new runs" << (group.ranks > 1 ? " on rank 0" : "") << ", "
            << r.loaded_runs << " read back, stopped: " << r.stop_reason << "\n";
  if (!r.iterations.empty()) {
    const auto& last = r.iterations.back();
    for (std::size_t j = 0; j < c.parameters.size(); ++j) {
      const auto jj = static_cast<Eigen::Index>(j);
      std::cout << "  " << c.parameters[j].name << ": mean " << last.mean(jj) << ", CoV "
                << last.cov(jj) << ", 90 % [" << last.lower90(jj) << ", " << last.upper90(jj)
                << "] " << c.parameters[j].unit << "\n";
    }
    char name[32];
    std::snprintf(name, sizeof name, "iter_%03zu", last.iteration);
    plot(out / name, c.data);
  }
  return 0;
}

} // namespace granwave::app
