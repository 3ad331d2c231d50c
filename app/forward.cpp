// `granwave forward CASE.yaml TABLE [--out DIR] [--resume] [--iteration K]`: the forward model of
// a calibration case run for every row of a parameter table (granwave's `#` table or
// GrainLearning's smcTable / _Samples.txt), observables written in granwave's offline layout and
// in GrainLearning's, so that GrainLearning can call granwave as its external model.
#include "app/commands.hpp"
#include "calibration/calibration_case.hpp"
#include "calibration/dem_oedometer_model.hpp"
#include "calibration/offline_calibration.hpp"
#include "src/results_writer.hpp"
#include "src/scene.hpp"

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <omp.h>

namespace granwave::app {
namespace {

namespace fs = std::filesystem;

const char* forward_help =
    "usage: granwave forward CASE.yaml TABLE [--out DIR] [--resume] [--iteration K]\n\n"
    "Runs the forward model of the calibration case (model dem_oedometer, offline with "
    "model.scene,\n"
    "or linear) for every row of TABLE, a parameter table in granwave's layout (`#` header) or\n"
    "GrainLearning's (smcTable{k}.txt, {sim}_Iter{k}_Samples.txt). Columns are the parameters'\n"
    "`column` (default: name), values × `table_factor` give SI. Output folder (default\n"
    "out/<case name>_forward):\n"
    "  run_{index}.txt                granwave's offline layout (model.observables: "
    "\"DIR/run_{index}.txt\"):\n"
    "                                 control and observables per data point, in the data's units\n"
    "  grainlearning/iter{K}/         GrainLearning's layout: <name>_Iter{K}_Samples.txt, per run\n"
    "                                 <name>_Iter{K}_Sample{j}_sim.txt + _param.txt, "
    "<name>_Iter{K}_sim.npy\n"
    "  runs/run_NNNNN.txt             every finished run in hex floats (for --resume)\n"
    "A failed run gets no observables file; its reason is printed and kept in runs/.\n";

double unit_scale(const std::string& unit) {
  return unit == "MPa" ? 1e6 : unit == "kPa" ? 1e3 : 1.0;
}

std::string run_name(std::size_t i) {
  char name[32];
  std::snprintf(name, sizeof name, "run_%05zu.txt", i);
  return name;
}

} // namespace

int forward_command(const std::vector<std::string>& args) {
  const Options o =
      parse_options("forward", args, {"--out", "--iteration"}, {"--resume", "--help"});
  if (o.has("--help")) {
    std::cout << forward_help;
    return 0;
  }
  if (o.positional.size() != 2)
    throw InputError("granwave forward: expected CASE.yaml and TABLE (see --help)");
  const calibration::CalibrationCase c = calibration::load_calibration_case(o.positional[0]);
  const fs::path table_file = o.positional[1];
  const fs::path out = o.value("--out", (fs::path("out") / (c.name + "_forward")).string());
  const std::string iteration_text = o.value("--iteration", "0");
  if (iteration_text.empty() || iteration_text.find_first_not_of("0123456789") != std::string::npos)
    throw InputError("granwave forward: --iteration: expected an integer >= 0, got '" +
                     iteration_text + "'");
  const auto iteration = static_cast<std::size_t>(std::stoul(iteration_text));
  if (!fs::exists(c.data.file))
    throw InputError(c.file.string() + ": key 'data.file': '" + c.data.file.string() +
                     "' does not exist");
  const calibration::Observations data = calibration::load_observations(c.data);
  const calibration::ParameterTable table =
      calibration::read_parameter_table(c.parameters, table_file);
  calibration::ForwardModel model;
  if (c.model.type == "linear") {
    model = calibration::make_linear_model(c, data);
  } else {
    if (c.model.scene.empty())
      throw InputError(c.file.string() +
                       ": key 'model.scene': the forward command needs the DEM scene");
    model = calibration::make_dem_oedometer_model(c.model.scene, c.parameters, data);
  }
  if (fs::exists(out / "runs") && !o.has("--resume"))
    throw InputError("granwave forward: " + (out / "runs").string() +
                     " holds earlier runs: pass --resume or choose another --out");
  std::size_t outside = 0;
  for (Eigen::Index i = 0; i < table.samples.rows(); ++i)
    for (std::size_t j = 0; j < c.parameters.size(); ++j) {
      const double v = table.samples(i, static_cast<Eigen::Index>(j));
      if (v < c.parameters[j].lower || v > c.parameters[j].upper) {
        ++outside;
        break;
      }
    }
  if (outside > 0)
    std::cerr << "granwave forward: warning: " << outside
              << " rows lie outside the case's box (run anyway)\n";

  const auto n = static_cast<std::size_t>(table.samples.rows());
  std::vector<calibration::RunRecord> runs(n);
  std::vector<std::size_t> todo; // finished runs are read back first (no throw inside OpenMP)
  for (std::size_t i = 0; i < n; ++i) {
    const fs::path file = out / "runs" / run_name(i);
    if (!fs::exists(file)) {
      todo.push_back(i);
      continue;
    }
    runs[i] = calibration::read_run(file);
    const Eigen::VectorXd theta = table.samples.row(static_cast<Eigen::Index>(i)).transpose();
    if (runs[i].parameters.size() != theta.size() || runs[i].parameters != theta)
      throw InputError(file.string() + " was made with other parameters than row " +
                       std::to_string(i) + " of " + table_file.string());
  }
  const int threads = c.filter.threads;
#pragma omp parallel for schedule(dynamic, 1)                                                      \
    num_threads(threads > 0 ? threads : omp_get_max_threads())
  for (std::size_t j = 0; j < todo.size(); ++j) {
    const std::size_t i = todo[j];
    calibration::RunRecord run;
    run.parameters = table.samples.row(static_cast<Eigen::Index>(i)).transpose();
    try {
      run.observables = model(run.parameters);
      run.ok = run.observables.allFinite();
      if (!run.ok) run.reason = "non-finite observable";
    } catch (const std::exception& e) {
      run.reason = std::string("forward model threw: ") + e.what();
    }
    calibration::write_run(out / "runs" / run_name(i), run);
    runs[i] = std::move(run);
  }

  std::size_t failed = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const calibration::RunRecord& run = runs[i];
    if (!run.ok) {
      ++failed;
      std::cerr << "granwave forward: row " << i << " failed: " << run.reason << "\n";
      continue;
    }
    std::string text = "# " + c.data.control;
    for (const auto& name : c.data.observables)
      text += " " + name;
    text += "\n";
    char value[40];
    for (Eigen::Index t = 0; t < data.values.rows(); ++t) {
      std::snprintf(value, sizeof value, "%.17g", data.control(t));
      text += value;
      for (std::size_t k = 0; k < c.data.observables.size(); ++k) {
        std::snprintf(value, sizeof value, " %.17g",
                      run.observables(t, static_cast<Eigen::Index>(k)) /
                          unit_scale(c.data.units[k]));
        text += value;
      }
      text += "\n";
    }
    write_text_atomic(out / ("run_" + std::to_string(i) + ".txt"), text);
  }
  calibration::IterationResult it;
  it.iteration = iteration;
  it.parameters = table.samples;
  it.runs = runs;
  calibration::export_grainlearning(c, data, {it}, out);
  std::cout << "forward " << c.name << ": " << n << " rows of " << table_file.string() << ", "
            << todo.size() << " run, " << n - todo.size() << " read back, " << failed
            << " failed; outputs in " << out.string() << "\n";
  return failed == n ? 1 : 0;
}

} // namespace granwave::app
