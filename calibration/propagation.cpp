// Posterior propagation through the probes (SCIENCE §8).
#include "calibration/propagation.hpp"

#include "calibration/calibration_case.hpp"
#include "calibration/dem_parameters.hpp"
#include "calibration/importance_weights.hpp"
#include "granwave_version.hpp"
#include "probes/probe_output.hpp"
#include "src/build_state.hpp"
#include "src/checkpoint.hpp"
#include "src/input_error.hpp"
#include "src/protocol.hpp"
#include "src/results_writer.hpp"
#include "src/scene.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <limits>
#include <map>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace granwave::calibration {
namespace {

namespace fs = std::filesystem;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string read_file_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string exact(double v) { // shortest text that reads back to the same double
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string hex(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%a", v);
  return buf;
}

struct Sample {
  std::size_t index = 0; // in the calibration's final iteration
  double weight = 0.0;   // posterior weight there (normalised over the ensemble)
  Eigen::VectorXd parameters;
  std::string folder() const {
    char name[32];
    std::snprintf(name, sizeof name, "sample_%05zu", index);
    return name;
  }
};

struct Inputs {
  fs::path calibration_dir;
  CalibrationCase calibration;
  std::vector<std::string> names; // parameter names
  std::size_t iteration = 0;
  Scene scene; // the forward scene as the case file gives it
  probes::ProbeCase probe_case;
  std::string probe_case_text;
  std::vector<probes::StateLabel> states;
  std::vector<Sample> samples;
  double captured_weight = 0.0;
};

// The forward scene with a sample's parameters and checkpoints exactly at the probe states
// (replacing the strain path's own; their strain points stay points of the path).
Scene sample_scene(const Inputs& in, const Sample& s) {
  Scene scene = in.scene;
  apply_parameters(scene, in.names, s.parameters);
  StrainPathStage* path = nullptr;
  for (Stage& st : scene.stages)
    if (auto* p = std::get_if<StrainPathStage>(&st)) path = p;
  path->checkpoints.clear();
  for (const probes::StateLabel& l : in.states)
    if (!insert_strain_checkpoint(*path, {l.branch, l.axial_strain, l.name}))
      throw InputError(in.probe_case.file.string() + ": checkpoint '" + l.name + "': e_a " +
                       exact(l.axial_strain) + " is not on branch " + std::to_string(l.branch) +
                       " of the strain path of " + in.calibration.model.scene.string());
  return scene;
}

// What identifies a sample's stress path: the forward scene's text and the probe states.
std::string stress_path_text(const Inputs& in) {
  std::string t = "scene " + in.calibration.model.scene.string() + "\nstates";
  for (const probes::StateLabel& l : in.states)
    t += " " + l.name;
  return t + "\n" + read_file_text(in.calibration.model.scene);
}

// The record of a sample (its parameters in hex: a resumed call checks them bit for bit).
std::string done_record(const Inputs& in, const Sample& s) {
  std::string t = "calibration " + in.calibration_dir.string() + "\niteration " +
                  std::to_string(in.iteration) + "\nsample " + std::to_string(s.index) +
                  "\nweight " + hex(s.weight) + "\n";
  for (std::size_t j = 0; j < in.names.size(); ++j)
    t += in.names[j] + " " + hex(s.parameters(static_cast<Eigen::Index>(j))) + "\n";
  return t;
}

// samples/sample_NNNNN/done.txt: the sample's record, then `key value` times of the finished
// parts, then (once the probes finished) a line `probe_case` followed by the text of the probe
// case that made them. Written atomically when the stress path ends (no probe_case part yet)
// and when the probes end.
const std::string probe_case_mark = "probe_case\n";

struct DoneRecord {
  double run_wall = std::numeric_limits<double>::quiet_NaN(); // [s]; NaN: not recorded
  double run_cpu = std::numeric_limits<double>::quiet_NaN();
  double probe_wall = std::numeric_limits<double>::quiet_NaN();
  double probe_cpu = std::numeric_limits<double>::quiet_NaN();
  std::string probe_case; // the probe case text that made probes/; empty: probes not finished
};

std::string done_file_text(const std::string& record, const DoneRecord& d) {
  std::string t =
      record + "run_wall_s " + exact(d.run_wall) + "\nrun_cpu_s " + exact(d.run_cpu) + "\n";
  if (d.probe_case.empty()) return t;
  return t + "probe_wall_s " + exact(d.probe_wall) + "\nprobe_cpu_s " + exact(d.probe_cpu) + "\n" +
         probe_case_mark + d.probe_case;
}

DoneRecord parse_done(const std::string& text, const std::string& record) {
  DoneRecord d;
  std::string times = text.substr(record.size());
  if (const auto at = times.find(probe_case_mark); at != std::string::npos) {
    d.probe_case = times.substr(at + probe_case_mark.size());
    times.resize(at);
  }
  std::istringstream lines(times);
  std::string key, value;
  while (lines >> key >> value) {
    double* slot = key == "run_wall_s"     ? &d.run_wall
                   : key == "run_cpu_s"    ? &d.run_cpu
                   : key == "probe_wall_s" ? &d.probe_wall
                   : key == "probe_cpu_s"  ? &d.probe_cpu
                                           : nullptr;
    if (slot) *slot = std::strtod(value.c_str(), nullptr);
  }
  return d;
}

Inputs load_inputs(const PropagationSettings& settings) {
  Inputs in;
  const fs::path& dir = settings.calibration_dir;
  in.calibration_dir = dir;
  const std::string me = "granwave propagate: ";
  if (!fs::is_directory(dir))
    throw InputError(me + "calibration folder '" + dir.string() + "' does not exist");
  const fs::path case_file = dir / "case.yaml";
  if (!fs::is_regular_file(case_file))
    throw InputError(me + case_file.string() + " is missing (written by granwave calibrate)");
  ResultsData iterations;
  try {
    iterations = read_results_csv(dir / "iterations.csv");
  } catch (const std::exception&) {
    iterations = {};
  }
  if (iterations.rows.empty() || iterations.index("iteration") < 0)
    throw InputError(me + (dir / "iterations.csv").string() + ": no finished iteration");
  in.iteration = static_cast<std::size_t>(
      iterations.rows.back()[static_cast<std::size_t>(iterations.index("iteration"))]);
  if (settings.samples < 1)
    throw InputError(me + "--samples: expected an integer >= 1, got " +
                     std::to_string(settings.samples));
  in.calibration = load_calibration_case(case_file);
  // An offline calibration (e.g. of a GrainLearning ensemble) propagates through the forward
  // scene it names (model.scene), with its parameters named as the DEM adapter's.
  if (in.calibration.model.type == "linear" || in.calibration.model.scene.empty())
    throw InputError(case_file.string() +
                     ": key 'model.scene': propagate needs the DEM forward scene (model type " +
                     "dem_oedometer, or offline with model.scene), model type '" +
                     in.calibration.model.type + "' has none");
  if (!fs::is_regular_file(in.calibration.model.scene))
    throw InputError(case_file.string() + ": key 'model.scene': '" +
                     in.calibration.model.scene.string() + "' does not exist");
  for (const Parameter& p : in.calibration.parameters)
    in.names.push_back(p.name);
  check_dem_parameter_names(in.names, in.calibration.file.string() + ": ");
  in.scene = load_scene(in.calibration.model.scene);
  std::size_t paths = 0;
  for (const Stage& st : in.scene.stages)
    paths += std::holds_alternative<StrainPathStage>(st) ? 1 : 0;
  if (paths != 1)
    throw InputError(in.calibration.model.scene.string() +
                     ": key 'stages': propagate needs exactly one strain_path stage, found " +
                     std::to_string(paths));
  in.probe_case = probes::load_probe_case(settings.probe_case);
  in.probe_case_text = read_file_text(settings.probe_case);
  for (std::size_t i = 0; i < in.probe_case.checkpoints.size(); ++i) {
    const probes::StateLabel l = probes::state_label(in.probe_case.checkpoints[i], i);
    if (l.branch == 0)
      throw InputError(settings.probe_case.string() + ": key 'checkpoints[" + std::to_string(i) +
                       "]': '" + l.name + "' does not name a probe state state_b<branch>_e<e_a>");
    in.states.push_back(l);
  }
  char iter_name[32];
  std::snprintf(iter_name, sizeof iter_name, "iter_%03zu", in.iteration);
  const fs::path samples_file = dir / iter_name / "samples.csv";
  ResultsData table;
  try {
    table = read_results_csv(samples_file);
  } catch (const std::exception& e) {
    throw InputError(me + "final iteration: " + e.what());
  }
  const auto column = [&](const std::string& name) {
    const std::ptrdiff_t c = table.index(name);
    if (c < 0) throw InputError(samples_file.string() + ": no column '" + name + "'");
    return static_cast<std::size_t>(c);
  };
  const std::size_t c_index = column("sample"), c_ok = column("ok"), c_weight = column("weight");
  std::vector<std::size_t> c_par;
  for (const std::string& n : in.names)
    c_par.push_back(column(n));
  std::vector<Sample> ok;
  for (const auto& row : table.rows) {
    if (row[c_ok] != 1.0) continue;
    Sample s;
    s.index = static_cast<std::size_t>(row[c_index]);
    s.weight = row[c_weight];
    s.parameters.resize(static_cast<Eigen::Index>(c_par.size()));
    for (std::size_t j = 0; j < c_par.size(); ++j)
      s.parameters(static_cast<Eigen::Index>(j)) = row[c_par[j]];
    ok.push_back(s);
  }
  // Highest weight first; equal weights in sample order (stable).
  std::stable_sort(ok.begin(), ok.end(),
                   [](const Sample& a, const Sample& b) { return a.weight > b.weight; });
  if (static_cast<long long>(ok.size()) < settings.samples)
    throw InputError(me + "--samples " + std::to_string(settings.samples) + ": iteration " +
                     std::to_string(in.iteration) + " of " + dir.string() + " has " +
                     std::to_string(ok.size()) + " successful samples");
  in.samples.assign(ok.begin(), ok.begin() + settings.samples);
  for (const Sample& s : in.samples)
    in.captured_weight += s.weight;
  if (!(in.captured_weight > 0.0))
    throw InputError(me + "the " + std::to_string(settings.samples) +
                     " selected samples carry no posterior weight");
  return in;
}

// The results of one sample that the combination needs: the summary row per state and the
// dispersion per (state, dynamic probe with dispersion).
struct SampleResults {
  std::vector<probes::SummaryRow> summaries;                             // per state
  std::map<std::pair<std::size_t, std::string>, ResultsData> dispersion; // (state, probe)
};

// The acoustic branch of a sample at a state: per mode n of k_n = 2πn/L, these fields.
const std::vector<Column> dispersion_fields{{"mode", "1"},
                                            {"k", "1/m"},
                                            {"omega", "rad/s"},
                                            {"phase_velocity", "m/s"},
                                            {"group_velocity", "m/s"},
                                            {"r_squared", "1"}};

ResultsData dispersion_data(const probes::Dispersion& d) {
  ResultsData r;
  r.columns = dispersion_fields;
  for (std::size_t n = 0; n < d.wavenumber.size(); ++n)
    r.rows.push_back({static_cast<double>(d.mode[n] + 1), d.wavenumber[n], d.frequency[n],
                      d.phase_velocity[n], d.group_velocity[n], d.r_squared[n]});
  return r;
}

// The acoustic rows (branch 0) of a dispersion table written by write_state_tables.
ResultsData acoustic_rows(const ResultsData& table, const fs::path& file) {
  ResultsData r;
  r.columns = dispersion_fields;
  std::vector<std::size_t> at;
  for (const Column& f : dispersion_fields) {
    const std::ptrdiff_t i = table.index(f.name);
    if (i < 0) throw std::runtime_error(file.string() + ": no column '" + f.name + "'");
    at.push_back(static_cast<std::size_t>(i));
  }
  const std::ptrdiff_t branch = table.index("branch");
  if (branch < 0) throw std::runtime_error(file.string() + ": no column 'branch'");
  for (const auto& row : table.rows) {
    if (row[static_cast<std::size_t>(branch)] != 0.0) continue;
    std::vector<double> v;
    for (std::size_t i : at)
      v.push_back(row[i]);
    r.rows.push_back(std::move(v));
  }
  return r;
}

// A finished sample's results, read back from its probes/ folder (--resume).
SampleResults read_back(const Inputs& in, const fs::path& probes_dir) {
  SampleResults r;
  const ResultsData summary = read_results_csv(probes_dir / "summary.csv");
  if (summary.rows.size() != in.states.size())
    throw std::runtime_error((probes_dir / "summary.csv").string() + " has " +
                             std::to_string(summary.rows.size()) + " states, expected " +
                             std::to_string(in.states.size()));
  for (const auto& row : summary.rows)
    r.summaries.push_back({summary.columns, row});
  for (std::size_t k = 0; k < in.states.size(); ++k)
    for (const probes::DynamicProbeCase& dp : in.probe_case.dynamic_probes)
      if (dp.wants(probes::Analysis::dispersion))
        r.dispersion[{k, dp.name}] = acoustic_rows(
            read_results_csv(probes_dir / in.states[k].name / (dp.name + "_dispersion.csv")),
            probes_dir / in.states[k].name / (dp.name + "_dispersion.csv"));
  return r;
}

// Probes every state of a sample from its checkpoints in `run_dir`, writing probes/ as
// `granwave probe` does.
SampleResults probe_sample(const Inputs& in, const Scene& scene, const Sample& s,
                           const fs::path& run_dir, const fs::path& probes_dir,
                           const probes::ProbeLog& log) {
  SampleResults r;
  const fs::path partial = probes_dir.string() + ".partial";
  fs::remove_all(partial);
  std::vector<probes::SummaryRow> rows;
  for (std::size_t k = 0; k < in.states.size(); ++k) {
    const fs::path file = run_dir / (in.states[k].name + ".h5");
    std::ostringstream quiet;
    Simulation sim = simulation_from_state(scene, read_valid_checkpoint(file), quiet);
    probes::check_frequencies(in.probe_case, sim.physics.time_step, file);
    const std::string tag = s.folder() + "/" + in.states[k].name;
    const probes::StateProbeResult res =
        probes::probe_state(sim.state, sim.physics, in.probe_case, tag, log);
    r.summaries.push_back(probes::summary_row(res, in.states[k]));
    const std::map<std::string, std::string> attributes{
        {"probe_case", in.probe_case.file.string()},
        {"scene", in.calibration.model.scene.string()},
        {"sample", std::to_string(s.index)},
        {"checkpoint", file.string()},
        {"git_hash", git_hash},
        {"created_by", std::string("granwave ") + version_string}};
    probes::write_state_tables(partial / in.states[k].name, in.probe_case, res, r.summaries.back(),
                               attributes);
    for (std::size_t i = 0; i < res.dynamics.size(); ++i)
      if (in.probe_case.dynamic_probes[i].wants(probes::Analysis::dispersion))
        r.dispersion[{k, res.dynamics[i].name}] =
            dispersion_data(res.dynamics[i].frequency_domain->dispersion);
  }
  std::map<std::string, std::string> attributes{{"probe_case", in.probe_case.file.string()},
                                                {"sample", std::to_string(s.index)},
                                                {"git_hash", git_hash},
                                                {"affine_modulus", probes::affine_modulus_meaning}};
  ResultsTable summary(partial, "summary", r.summaries.front().columns, attributes);
  for (const probes::SummaryRow& row : r.summaries)
    summary.append(row.values);
  summary.close();
  fs::remove_all(probes_dir);
  fs::rename(partial, probes_dir);
  return r;
}

} // namespace

WeightedStats weighted_stats(const std::vector<double>& values,
                             const std::vector<double>& weights) {
  std::vector<double> v, w;
  for (std::size_t i = 0; i < values.size(); ++i)
    if (std::isfinite(values[i])) v.push_back(values[i]), w.push_back(weights[i]);
  const double total = std::accumulate(w.begin(), w.end(), 0.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!(total > 0.0)) return {nan, nan, nan, 0.0};
  Eigen::VectorXd ve =
      Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
  Eigen::VectorXd we =
      Eigen::Map<const Eigen::VectorXd>(w.data(), static_cast<Eigen::Index>(w.size())) / total;
  return {ve.dot(we), weighted_quantile(ve, we, 0.05), weighted_quantile(ve, we, 0.95), total};
}

PropagationReport propagate(const PropagationSettings& settings, const probes::ProbeLog& log) {
  const Inputs in = load_inputs(settings);
  PropagationReport report;
  report.iteration = in.iteration;
  report.captured_weight = in.captured_weight;
  for (const probes::StateLabel& l : in.states)
    report.states.push_back(l.name);
  const fs::path out = settings.out.empty()
                           ? in.calibration_dir / ("propagate_" + in.probe_case.name)
                           : settings.out;
  report.out = out;
  if (fs::exists(out / "samples") && !settings.resume)
    throw InputError("granwave propagate: " + (out / "samples").string() +
                     " holds samples of an earlier call: pass --resume or choose another --out");
  // Every sample's scene is built before anything is written: a probe state off the path fails
  // here.
  std::vector<Scene> scenes;
  for (const Sample& s : in.samples)
    scenes.push_back(sample_scene(in, s));
  const std::string path_text = stress_path_text(in);

  // What each sample needs, decided for all before any work so that a refused resume changes
  // nothing: everything, the probes only (done.txt holds a finished stress path of the same
  // scene, but no probes or those of another probe case), or nothing.
  enum class Todo { all, probes, none };
  std::vector<Todo> todo(in.samples.size(), Todo::all);
  std::vector<DoneRecord> done(in.samples.size());
  for (std::size_t i = 0; i < in.samples.size(); ++i) {
    const fs::path dir = out / "samples" / in.samples[i].folder();
    if (!settings.resume || !fs::is_regular_file(dir / "done.txt")) continue;
    const std::string record = done_record(in, in.samples[i]);
    const std::string text = read_file_text(dir / "done.txt");
    if (text.compare(0, record.size(), record) != 0)
      throw InputError("granwave propagate: " + (dir / "done.txt").string() +
                       " was made from another calibration sample: choose another --out");
    if (read_file_text(dir / "stress_path.txt") != path_text) continue; // another scene: start over
    done[i] = parse_done(text, record);
    todo[i] = done[i].probe_case == in.probe_case_text ? Todo::none : Todo::probes;
  }

  std::ostringstream head;
  head << "propagate: " << in.samples.size() << " samples of iteration " << in.iteration << " of "
       << in.calibration_dir.string() << " (posterior weight " << in.captured_weight << "), "
       << in.states.size() << " probe states, output in " << out.string();
  log.say(head.str());
  fs::create_directories(out / "samples");
  std::vector<SampleResults> results(in.samples.size());
  for (std::size_t i = 0; i < in.samples.size(); ++i) {
    const Sample& s = in.samples[i];
    const fs::path dir = out / "samples" / s.folder();
    const std::string record = done_record(in, s);
    DoneRecord& d = done[i];
    if (todo[i] == Todo::none) {
      log.say(s.folder() + ": finished earlier, read back (--resume)");
      results[i] = read_back(in, dir / "probes");
      ++report.read_back;
      continue;
    }
    if (todo[i] == Todo::all) {
      fs::remove_all(dir); // an unfinished sample starts over
      fs::create_directories(dir / "run");
      const std::clock_t c0 = std::clock();
      const auto t0 = std::chrono::steady_clock::now();
      std::ostringstream weight;
      weight << s.weight;
      log.say(s.folder() + ": weight " + weight.str() + ", stress path");
      const Scene& scene = scenes[i];
      const std::string scene_text = read_file_text(scene.file);
      const CheckpointMeta meta{scene.name, scene_text, git_hash,
                                std::string("granwave ") + version_string + " propagate",
                                scene_fingerprint(scene_text)};
      std::ostringstream quiet;
      Simulation sim =
          std::holds_alternative<CheckpointPacking>(scene.packing)
              ? simulation_from_state(
                    scene, read_valid_checkpoint(std::get<CheckpointPacking>(scene.packing).file),
                    quiet)
              : build_simulation(scene, quiet);
      ProtocolObserver observer;
      observer.on_checkpoint = [&](const std::string& name, const State& st) {
        write_checkpoint(dir / "run" / (name + ".h5"), st, meta);
      };
      run_protocol(scene, sim, 0, observer, settings.progress ? *settings.progress : quiet);
      d = DoneRecord{};
      d.run_wall = seconds_since(t0);
      d.run_cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
      write_text_atomic(dir / "stress_path.txt", path_text);
      ++report.fresh;
    } else {
      log.say(s.folder() + ": stress path kept, probe case changed: probes only (--resume)");
      ++report.reprobed;
    }
    d.probe_case.clear(); // stress path finished, probes not (yet)
    write_text_atomic(dir / "done.txt", done_file_text(record, d));
    const std::clock_t c1 = std::clock();
    const auto t1 = std::chrono::steady_clock::now();
    results[i] = probe_sample(in, scenes[i], s, dir / "run", dir / "probes", log);
    d.probe_wall = seconds_since(t1);
    d.probe_cpu = static_cast<double>(std::clock() - c1) / CLOCKS_PER_SEC;
    d.probe_case = in.probe_case_text;
    write_text_atomic(dir / "done.txt", done_file_text(record, d));
    std::ostringstream line;
    line << s.folder() << ": done, stress path " << d.run_wall << " s wall, " << d.run_cpu
         << " s CPU; probes " << d.probe_wall << " s wall, " << d.probe_cpu << " s CPU";
    log.say(line.str());
  }

  // Combine: per state, every physical column of the probes' summary, weighted.
  std::vector<double> weights;
  for (const Sample& s : in.samples)
    weights.push_back(s.weight / in.captured_weight);
  std::vector<Column> quantities;
  for (const Column& c : results.front().summaries.front().columns)
    if (probes::is_physical_quantity(c.name)) quantities.push_back(c);
  const auto value = [&](std::size_t sample, std::size_t state, const std::string& name) {
    return results[sample].summaries[state].value(name);
  };
  const auto stats_of = [&](std::size_t state, const std::string& name) {
    std::vector<double> v;
    for (std::size_t i = 0; i < in.samples.size(); ++i)
      v.push_back(value(i, state, name));
    return weighted_stats(v, weights);
  };

  // Tables go to a scratch folder first and are renamed into `out` once all are complete.
  const fs::path scratch = out / "tables.partial";
  fs::remove_all(scratch);
  const std::map<std::string, std::string> attrs{
      {"git_hash", git_hash},
      {"created_by", std::string("granwave ") + version_string + " propagate"},
      {"calibration_dir", in.calibration_dir.string()},
      {"calibration_case", read_file_text(in.calibration_dir / "case.yaml")},
      {"calibration_scene", in.calibration.model.scene.string()},
      {"iteration", std::to_string(in.iteration)},
      {"probe_case", in.probe_case.file.string()},
      {"probe_case_text", in.probe_case_text},
      {"selection",
       "the " + std::to_string(in.samples.size()) +
           " highest-weight successful samples of the final iteration, weights renormalised"},
      {"captured_weight", exact(in.captured_weight)}};
  {
    std::vector<Column> cols{{"state_index", "1"}, {"branch", "1"}, {"axial_strain", "1"}};
    for (const Column& q : quantities)
      for (const char* s : {"_mean", "_q05", "_q95"})
        cols.push_back({q.name + s, q.unit});
    for (const Column& q : quantities)
      cols.push_back({q.name + "_weight", "1"});
    ResultsTable t(scratch, "propagation", cols, attrs);
    for (std::size_t k = 0; k < in.states.size(); ++k) {
      std::vector<double> row{static_cast<double>(k), static_cast<double>(in.states[k].branch),
                              in.states[k].axial_strain};
      std::vector<double> tail;
      for (const Column& q : quantities) {
        const WeightedStats st = stats_of(k, q.name);
        row.insert(row.end(), {st.mean, st.q05, st.q95});
        tail.push_back(st.weight);
      }
      row.insert(row.end(), tail.begin(), tail.end());
      t.append(row);
    }
    t.close();
  }
  {
    std::vector<Column> cols{{"sample", "1"}, {"state_index", "1"}, {"weight", "1"}};
    cols.insert(cols.end(), quantities.begin(), quantities.end());
    ResultsTable t(scratch, "values", cols, attrs);
    for (std::size_t i = 0; i < in.samples.size(); ++i)
      for (std::size_t k = 0; k < in.states.size(); ++k) {
        std::vector<double> row{static_cast<double>(in.samples[i].index), static_cast<double>(k),
                                weights[i]};
        for (const Column& q : quantities)
          row.push_back(value(i, k, q.name));
        t.append(row);
      }
    t.close();
  }
  {
    std::vector<Column> cols{{"sample", "1"}, {"calibration_weight", "1"}, {"weight", "1"}};
    for (const auto& p : in.calibration.parameters)
      cols.push_back({p.name, p.unit.empty() ? "1" : p.unit});
    cols.insert(
        cols.end(),
        {{"run_wall_s", "s"}, {"run_cpu_s", "s"}, {"probe_wall_s", "s"}, {"probe_cpu_s", "s"}});
    ResultsTable t(scratch, "samples", cols, attrs);
    for (std::size_t i = 0; i < in.samples.size(); ++i) {
      std::vector<double> row{static_cast<double>(in.samples[i].index), in.samples[i].weight,
                              weights[i]};
      row.insert(row.end(), in.samples[i].parameters.begin(), in.samples[i].parameters.end());
      row.insert(row.end(),
                 {done[i].run_wall, done[i].run_cpu, done[i].probe_wall, done[i].probe_cpu});
      t.append(row);
    }
    t.close();
  }
  // Dispersion bands of the acoustic branch, mode by mode: the modes n (k_n = 2πn/L) where every
  // sample's acoustic branch has a point. The column length L at a state differs between
  // samples only by the spread of the servoed start of the path (≈ 1e-4 relative), far below
  // the mode spacing k_1/k_n = 1/n: a k_n more than 1e-3 off the first sample's is refused.
  for (std::size_t k = 0; k < in.states.size(); ++k)
    for (const probes::DynamicProbeCase& dp : in.probe_case.dynamic_probes) {
      if (!dp.wants(probes::Analysis::dispersion)) continue;
      std::vector<std::map<long, const std::vector<double>*>> by_mode;
      for (const SampleResults& r : results) {
        std::map<long, const std::vector<double>*> m;
        for (const auto& row : r.dispersion.at({k, dp.name}).rows)
          m[std::lround(row[0])] = &row;
        by_mode.push_back(std::move(m));
      }
      std::vector<long> common;
      for (const auto& [n, row] : by_mode.front()) {
        bool everywhere = true;
        for (const auto& m : by_mode)
          everywhere = everywhere && m.count(n) > 0;
        if (everywhere) common.push_back(n);
      }
      const std::vector<Column> fields(dispersion_fields.begin() + 2, dispersion_fields.end() - 1);
      std::vector<Column> cols{{"mode", "1"}};
      for (const Column& f : {Column{"k", "1/m"}})
        for (const char* s : {"_mean", "_q05", "_q95"})
          cols.push_back({f.name + s, f.unit});
      for (const Column& f : fields)
        for (const char* s : {"_mean", "_q05", "_q95"})
          cols.push_back({f.name + s, f.unit});
      cols.push_back({"r_squared_min", "1"});
      ResultsTable t(scratch, "dispersion_" + in.states[k].name + "_" + dp.name, cols, attrs);
      for (const long n : common) {
        const double kn = (*by_mode.front().at(n))[1];
        for (std::size_t i = 0; i < by_mode.size(); ++i)
          if (std::abs((*by_mode[i].at(n))[1] - kn) > 1e-3 * kn)
            throw std::runtime_error(in.samples[i].folder() + ": " + in.states[k].name + "/" +
                                     dp.name + "_dispersion: mode " + std::to_string(n) + " at k " +
                                     exact((*by_mode[i].at(n))[1]) + " 1/m, not within 1e-3 of " +
                                     exact(kn) + " as for the first sample");
        std::vector<double> row{static_cast<double>(n)};
        for (std::size_t field = 1; field + 1 < dispersion_fields.size(); ++field) {
          std::vector<double> v;
          for (const auto& m : by_mode)
            v.push_back((*m.at(n))[field]);
          const WeightedStats st = weighted_stats(v, weights);
          row.insert(row.end(), {st.mean, st.q05, st.q95});
        }
        double r_squared_min = 1.0;
        for (const auto& m : by_mode)
          r_squared_min = std::min(r_squared_min, (*m.at(n))[dispersion_fields.size() - 1]);
        row.push_back(r_squared_min);
        t.append(row);
      }
      t.close();
    }
  for (const auto& entry : fs::directory_iterator(scratch))
    fs::rename(entry.path(), out / entry.path().filename());
  fs::remove_all(scratch);

  std::vector<std::pair<std::string, std::string>> shown{{"axial_zz_velocity", "v_p (static)"},
                                                         {"shear_xz_velocity", "v_s (static)"}};
  for (const probes::DynamicProbeCase& dp : in.probe_case.dynamic_probes)
    shown.push_back({dp.name + "_v0", dp.name + " v0"});
  for (const auto& [name, label] : shown) {
    const auto q = std::find_if(quantities.begin(), quantities.end(),
                                [&](const Column& c) { return c.name == name; });
    if (q == quantities.end()) continue;
    for (std::size_t k = 0; k < in.states.size(); ++k)
      report.lines.push_back({in.states[k].name, label, q->unit, stats_of(k, name)});
  }
  return report;
}

} // namespace granwave::calibration
