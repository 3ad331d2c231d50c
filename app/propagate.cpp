// `granwave propagate CALIBRATION_DIR PROBES.yaml`: the posterior of a calibration carried
// through the probes (SCIENCE §5, §6, §8). For each of the N highest-weight samples of the final
// iteration, the calibration's forward scene runs with the sample's parameters (`granwave run`,
// checkpoints at the probe states), then the probe case at those checkpoints (`granwave probe`);
// the results are combined with the samples' posterior weights into weighted means and 90 %
// intervals per state. Each finished stress path and probe run is marked on disk at once, so
// --resume skips it; a changed probe case reruns only the probes on the kept stress paths.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <numeric>
#include <regex>
#include <sstream>
#include <stdexcept>

#include <unistd.h>

#include <yaml-cpp/yaml.h>

#include "app/commands.hpp"
#include "calibration/calibration_case.hpp"
#include "calibration/importance_weights.hpp"
#include "granwave_version.hpp"
#include "probes/probe_case.hpp"
#include "src/results_writer.hpp"
#include "src/scene.hpp"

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
    "  samples/sample_NNNNN/   each sample's scene, run, probe case and probe outputs\n"
    "--resume keeps the finished samples (marked by samples/sample_NNNNN/done.txt); when only the\n"
    "probe case changed, it reruns the probes on the kept stress paths.\n";

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string read_file_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string exact(double v) {  // shortest text that reads back to the same double
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string hex(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%a", v);
  return buf;
}

// A CSV of ResultsTable: header `name [unit],...`, numeric rows.
struct Csv {
  std::vector<Column> columns;
  std::vector<std::vector<double>> rows;
  std::ptrdiff_t index(const std::string& name) const {
    for (std::size_t i = 0; i < columns.size(); ++i)
      if (columns[i].name == name) return static_cast<std::ptrdiff_t>(i);
    return -1;
  }
};

Csv read_csv(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot be read");
  Csv c;
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(file.string() + ": empty");
  std::stringstream hs(line);
  for (std::string cell; std::getline(hs, cell, ',');) {
    const auto open = cell.rfind(" [");
    if (open == std::string::npos || cell.back() != ']')
      throw std::runtime_error(file.string() + ": header cell '" + cell + "' is not 'name [unit]'");
    c.columns.push_back({cell.substr(0, open), cell.substr(open + 2, cell.size() - open - 3)});
  }
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<double> row;
    std::stringstream rs(line);
    for (std::string cell; std::getline(rs, cell, ',');) {
      try {
        row.push_back(std::stod(cell));
      } catch (const std::exception&) {
        throw std::runtime_error(file.string() + ": '" + cell + "' is not a number");
      }
    }
    if (row.size() != c.columns.size())
      throw std::runtime_error(file.string() + ": a row has " + std::to_string(row.size()) + " of " +
                               std::to_string(c.columns.size()) + " values");
    c.rows.push_back(std::move(row));
  }
  return c;
}

// A probe state named by its checkpoint stem state_b<branch>_e<e_a>.
struct ProbeState {
  std::string name;
  int branch = 0;
  std::string axial_strain;  // as written in the name [-]
};

struct Sample {
  std::size_t index = 0;         // in the calibration's final iteration
  double weight = 0.0;           // posterior weight there (normalised over the ensemble)
  std::vector<double> parameters;
  std::string folder() const {
    char name[32];
    std::snprintf(name, sizeof name, "sample_%05zu", index);
    return name;
  }
};

struct Inputs {
  fs::path calibration_dir;
  calibration::CalibrationCase calibration;
  std::size_t iteration = 0;
  probes::ProbeCase probe_case;
  std::vector<ProbeState> states;
  std::vector<Sample> samples;
  double captured_weight = 0.0;  // Σ of the selected samples' weights
};

// The calibration's forward scene with one sample's parameters and checkpoints at the probe
// states (inserted as exact points of their branches by the scene loader), as YAML text.
std::string sample_scene(const Inputs& in, const Sample& s) {
  const fs::path& file = in.calibration.model.scene;
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::Exception& e) {
    throw InputError(file.string() + ": not readable YAML: " + e.what());
  }
  const auto map_at = [&](YAML::Node parent, const std::string& key, const std::string& path) {
    YAML::Node n = parent[key];
    if (!n.IsMap()) throw InputError(file.string() + ": key '" + path + "': expected a map (set by propagate)");
    return n;
  };
  YAML::Node contact = map_at(root, "contact", "contact");
  for (std::size_t j = 0; j < in.calibration.parameters.size(); ++j) {
    const std::string& name = in.calibration.parameters[j].name;
    const std::string v = exact(s.parameters[j]);
    if (name == "young_modulus") {
      map_at(root, "material", "material")["young_modulus"] = v;
    } else if (name == "friction_angle") {
      map_at(contact, "tangential", "contact.tangential")["friction_angle"] = v;
    } else if (name == "rolling_stiffness") {
      map_at(contact, "rolling", "contact.rolling")["rolling_stiffness"] = v;
      if (contact["twisting"].IsMap()) contact["twisting"]["twisting_stiffness"] = v;  // k_tw = k_m
    } else if (name == "rolling_friction") {
      map_at(contact, "rolling", "contact.rolling")["rolling_friction"] = v;
    } else {
      throw InputError(in.calibration.file.string() + ": parameters." + name +
                       ": not a DEM parameter (valid: young_modulus, friction_angle, rolling_stiffness, "
                       "rolling_friction)");
    }
  }
  YAML::Node stages = root["stages"];
  std::size_t path = 0, paths = 0;
  for (std::size_t i = 0; stages.IsSequence() && i < stages.size(); ++i)
    if (stages[i].IsMap() && stages[i]["stage"].IsScalar() && stages[i]["stage"].Scalar() == "strain_path") {
      path = i;
      ++paths;
    }
  if (paths != 1)
    throw InputError(file.string() + ": key 'stages': propagate needs exactly one strain_path stage, found " +
                     std::to_string(paths));
  YAML::Node checkpoints(YAML::NodeType::Sequence);
  for (const ProbeState& st : in.states) {
    YAML::Node c;
    c["branch"] = st.branch;
    c["axial_strain"] = st.axial_strain;
    c["name"] = st.name;
    checkpoints.push_back(c);
  }
  stages[path]["checkpoints"] = checkpoints;
  YAML::Emitter e;
  e << root;
  return "# " + file.string() + " with sample " + std::to_string(s.index) + " of iteration " +
         std::to_string(in.iteration) + " of " + in.calibration_dir.string() +
         " (granwave propagate)\n" + e.c_str() + "\n";
}

// The probe case of one sample: PROBES.yaml with the sample's scene and checkpoints.
std::string sample_probes(const Inputs& in, const Sample& s, const fs::path& scene, const fs::path& run) {
  YAML::Node root = YAML::LoadFile(in.probe_case.file.string());
  root["name"] = in.probe_case.name + "_" + s.folder();
  root["scene"] = scene.string();
  YAML::Node checkpoints(YAML::NodeType::Sequence);
  for (const ProbeState& st : in.states) checkpoints.push_back((run / (st.name + ".h5")).string());
  root["checkpoints"] = checkpoints;
  YAML::Emitter e;
  e << root;
  return "# " + in.probe_case.file.string() + " at the checkpoints of " + s.folder() + " (granwave propagate)\n" +
         e.c_str() + "\n";
}

// The record of a sample (its parameters in hex: a resumed call checks them bit for bit).
std::string done_text(const Inputs& in, const Sample& s) {
  std::string t = "calibration " + in.calibration_dir.string() + "\niteration " + std::to_string(in.iteration) +
                  "\nsample " + std::to_string(s.index) + "\nweight " + hex(s.weight) + "\n";
  for (std::size_t j = 0; j < s.parameters.size(); ++j)
    t += in.calibration.parameters[j].name + " " + hex(s.parameters[j]) + "\n";
  return t;
}

// samples/sample_NNNNN/done.txt: the sample's record, then `key value` times of the finished
// parts, then (once the probes finished) a line `probe_case` followed by the text of the
// sample's probes.yaml that made them. Written atomically when the stress path ends (no
// probe_case part yet) and when the probes end.
const std::string probe_case_mark = "probe_case\n";

struct DoneRecord {
  double run_wall = std::numeric_limits<double>::quiet_NaN();  // [s]; NaN: not recorded
  double run_cpu = std::numeric_limits<double>::quiet_NaN();
  double probe_wall = std::numeric_limits<double>::quiet_NaN();
  double probe_cpu = std::numeric_limits<double>::quiet_NaN();
  std::string probe_case;  // the probes.yaml text that made probes/; empty: probes not finished
};

std::string done_file_text(const std::string& record, const DoneRecord& d) {
  std::string t = record + "run_wall_s " + exact(d.run_wall) + "\nrun_cpu_s " + exact(d.run_cpu) + "\n";
  if (d.probe_case.empty()) return t;
  return t + "probe_wall_s " + exact(d.probe_wall) + "\nprobe_cpu_s " + exact(d.probe_cpu) + "\n" +
         probe_case_mark + d.probe_case;
}

// The times and probe case of a done.txt whose record part is `record`'s (checked by the caller).
// Unknown or missing times stay NaN (a record of an older granwave holds only a total cpu_s).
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
    double* slot = key == "run_wall_s" ? &d.run_wall : key == "run_cpu_s" ? &d.run_cpu
                   : key == "probe_wall_s" ? &d.probe_wall : key == "probe_cpu_s" ? &d.probe_cpu : nullptr;
    if (slot) *slot = std::strtod(value.c_str(), nullptr);
  }
  return d;
}

Inputs load_inputs(const fs::path& dir, const fs::path& probes_file, long long count) {
  Inputs in;
  in.calibration_dir = dir;
  const std::string me = "granwave propagate: ";
  if (!fs::is_directory(dir)) throw InputError(me + "calibration folder '" + dir.string() + "' does not exist");
  const fs::path case_file = dir / "case.yaml";
  if (!fs::is_regular_file(case_file))
    throw InputError(me + (case_file).string() + " is missing (written by granwave calibrate)");
  Csv iterations;
  try {
    iterations = read_csv(dir / "iterations.csv");
  } catch (const std::exception&) {
    iterations = {};
  }
  if (iterations.rows.empty() || iterations.index("iteration") < 0)
    throw InputError(me + (dir / "iterations.csv").string() + ": no finished iteration");
  in.iteration = static_cast<std::size_t>(iterations.rows.back()[static_cast<std::size_t>(iterations.index("iteration"))]);
  if (count < 1) throw InputError(me + "--samples: expected an integer >= 1, got " + std::to_string(count));
  in.calibration = calibration::load_calibration_case(case_file);
  // An offline calibration (e.g. of a GrainLearning ensemble) propagates through the forward
  // scene it names (model.scene), with its parameters named as the DEM adapter's.
  if (in.calibration.model.type == "linear" || in.calibration.model.scene.empty())
    throw InputError(case_file.string() + ": key 'model.scene': propagate needs the DEM forward scene (model type " +
                     "dem_oedometer, or offline with model.scene), model type '" + in.calibration.model.type + "' has none");
  if (!fs::is_regular_file(in.calibration.model.scene))
    throw InputError(case_file.string() + ": key 'model.scene': '" + in.calibration.model.scene.string() +
                     "' does not exist");
  in.probe_case = probes::load_probe_case(probes_file);
  static const std::regex stem(R"(state_b(\d+)_e([0-9.eE+-]+))");
  for (std::size_t i = 0; i < in.probe_case.checkpoints.size(); ++i) {
    std::smatch m;
    const std::string name = in.probe_case.checkpoints[i].stem().string();
    if (!std::regex_match(name, m, stem))
      throw InputError(probes_file.string() + ": key 'checkpoints[" + std::to_string(i) + "]': '" + name +
                       "' does not name a probe state state_b<branch>_e<e_a>");
    in.states.push_back({name, std::stoi(m[1]), m[2]});
  }
  char iter_name[32];
  std::snprintf(iter_name, sizeof iter_name, "iter_%03zu", in.iteration);
  const fs::path samples_file = dir / iter_name / "samples.csv";
  Csv table;
  try {
    table = read_csv(samples_file);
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
  for (const auto& p : in.calibration.parameters) c_par.push_back(column(p.name));
  std::vector<Sample> ok;
  for (const auto& row : table.rows) {
    if (row[c_ok] != 1.0) continue;
    Sample s;
    s.index = static_cast<std::size_t>(row[c_index]);
    s.weight = row[c_weight];
    for (std::size_t c : c_par) s.parameters.push_back(row[c]);
    ok.push_back(s);
  }
  // Highest weight first; equal weights in sample order (stable).
  std::stable_sort(ok.begin(), ok.end(), [](const Sample& a, const Sample& b) { return a.weight > b.weight; });
  if (static_cast<long long>(ok.size()) < count)
    throw InputError(me + "--samples " + std::to_string(count) + ": iteration " + std::to_string(in.iteration) +
                     " of " + dir.string() + " has " + std::to_string(ok.size()) + " successful samples");
  in.samples.assign(ok.begin(), ok.begin() + count);
  for (const Sample& s : in.samples) in.captured_weight += s.weight;
  if (!(in.captured_weight > 0.0))
    throw InputError(me + "the " + std::to_string(count) + " selected samples carry no posterior weight");
  return in;
}

// The probe results that are physics (not cost): state measures, moduli and velocities.
bool is_quantity(const std::string& name) {
  static const std::vector<std::string> names{"p", "q", "sigma_zz", "porosity", "bulk_density", "mean_overlap"};
  static const std::vector<std::string> suffixes{"_modulus", "_velocity", "_v0", "_v_far", "_v_slope"};
  if (std::find(names.begin(), names.end(), name) != names.end()) return true;
  for (const std::string& s : suffixes)
    if (name.size() > s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0) return true;
  return false;
}

// Weighted mean, 5 % and 95 % quantiles over the finite values, and the weight they carry.
struct Stats {
  double mean, q05, q95, weight;
};
Stats weighted_stats(const std::vector<double>& values, const std::vector<double>& weights) {
  std::vector<double> v, w;
  for (std::size_t i = 0; i < values.size(); ++i)
    if (std::isfinite(values[i])) v.push_back(values[i]), w.push_back(weights[i]);
  const double total = std::accumulate(w.begin(), w.end(), 0.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!(total > 0.0)) return {nan, nan, nan, 0.0};
  Eigen::VectorXd ve = Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
  Eigen::VectorXd we = Eigen::Map<const Eigen::VectorXd>(w.data(), static_cast<Eigen::Index>(w.size())) / total;
  return {ve.dot(we), calibration::weighted_quantile(ve, we, 0.05), calibration::weighted_quantile(ve, we, 0.95),
          total};
}

std::string quoted(const fs::path& p) {
  std::string s = "'";
  s += p.string();
  s += '\'';
  return s;
}

}  // namespace

int propagate_command(const std::vector<std::string>& args) {
  const Options o = parse_options("propagate", args, {"--out", "--samples"}, {"--resume", "--help"});
  if (o.has("--help")) {
    std::cout << propagate_help;
    return 0;
  }
  if (o.positional.size() != 2)
    throw InputError("granwave propagate: expected CALIBRATION_DIR PROBES.yaml (see --help)");
  long long count = 10;
  if (const std::string v = o.value("--samples"); !v.empty()) {
    std::size_t used = 0;
    try {
      count = std::stoll(v, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != v.size()) throw InputError("granwave propagate: --samples: expected an integer >= 1, got '" + v + "'");
  }
  const Inputs in = load_inputs(o.positional[0], o.positional[1], count);
  const fs::path out = o.value("--out", (in.calibration_dir / ("propagate_" + in.probe_case.name)).string());
  const bool resume = o.has("--resume");
  if (fs::exists(out / "samples") && !resume)
    throw InputError("granwave propagate: " + (out / "samples").string() +
                     " holds samples of an earlier call: pass --resume or choose another --out");
  {
    // The first sample's scene is generated and loaded before anything is written: a bad scene
    // or a probe state off the path fails here.
    const fs::path check = fs::temp_directory_path() / ("granwave_propagate_check_" + std::to_string(::getpid()) + ".yaml");
    write_text_atomic(check, sample_scene(in, in.samples.front()));
    try {
      (void)load_scene(check);
    } catch (const InputError& e) {
      fs::remove(check);
      throw InputError(in.calibration.model.scene.string() + " with the probe states of " +
                       in.probe_case.file.string() + ": " + e.what());
    }
    fs::remove(check);
  }

  // What each sample needs, decided for all before any work so that a refused resume changes
  // nothing: everything, the probes only (done.txt holds a finished stress path of the same
  // scene, but no probes or those of another probe case), or nothing.
  enum class Todo { all, probes, none };
  std::vector<Todo> todo(in.samples.size(), Todo::all);
  std::vector<DoneRecord> done(in.samples.size());
  std::vector<std::string> scenes, probe_cases;
  for (std::size_t i = 0; i < in.samples.size(); ++i) {
    const Sample& s = in.samples[i];
    const fs::path dir = out / "samples" / s.folder();
    scenes.push_back(sample_scene(in, s));
    probe_cases.push_back(sample_probes(in, s, dir / "scene.yaml", dir / "run"));
    if (!resume || !fs::is_regular_file(dir / "done.txt")) continue;
    const std::string record = done_text(in, s);
    const std::string text = read_file_text(dir / "done.txt");
    if (text.compare(0, record.size(), record) != 0)
      throw InputError("granwave propagate: " + (dir / "done.txt").string() +
                       " was made from another calibration sample: choose another --out");
    if (read_file_text(dir / "scene.yaml") != scenes[i]) continue;  // another scene: start over
    done[i] = parse_done(text, record);
    todo[i] = done[i].probe_case == probe_cases[i] ? Todo::none : Todo::probes;
  }

  std::cout << "propagate: " << in.samples.size() << " samples of iteration " << in.iteration << " of "
            << in.calibration_dir.string() << " (posterior weight " << in.captured_weight << "), "
            << in.states.size() << " probe states, output in " << out.string() << std::endl;
  fs::create_directories(out / "samples");
  std::size_t fresh = 0, reprobed = 0, read_back = 0;
  for (std::size_t i = 0; i < in.samples.size(); ++i) {
    const Sample& s = in.samples[i];
    const fs::path dir = out / "samples" / s.folder();
    const std::string record = done_text(in, s);
    DoneRecord& d = done[i];
    if (todo[i] == Todo::none) {
      std::cout << s.folder() << ": finished earlier, read back (--resume)" << std::endl;
      ++read_back;
      continue;
    }
    if (todo[i] == Todo::all) {
      fs::remove_all(dir);  // an unfinished sample starts over
      fs::create_directories(dir);
      const std::clock_t c0 = std::clock();
      const auto t0 = std::chrono::steady_clock::now();
      write_text_atomic(dir / "scene.yaml", scenes[i]);
      std::cout << s.folder() << ": weight " << s.weight << ", stress path" << std::endl;
      if (const int rc = run_command({(dir / "scene.yaml").string(), "--out", (dir / "run").string()}); rc != 0)
        throw std::runtime_error(s.folder() + ": granwave run exited with " + std::to_string(rc));
      d = DoneRecord{};
      d.run_wall = seconds_since(t0);
      d.run_cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
      ++fresh;
    } else {
      std::cout << s.folder() << ": stress path kept, probe case changed: probes only (--resume)" << std::endl;
      ++reprobed;
    }
    d.probe_case.clear();  // stress path finished, probes not (yet)
    write_text_atomic(dir / "done.txt", done_file_text(record, d));
    fs::remove_all(dir / "probes");
    const std::clock_t c1 = std::clock();
    const auto t1 = std::chrono::steady_clock::now();
    write_text_atomic(dir / "probes.yaml", probe_cases[i]);
    if (const int rc = probe_command({(dir / "probes.yaml").string(), "--out", (dir / "probes").string()}); rc != 0)
      throw std::runtime_error(s.folder() + ": granwave probe exited with " + std::to_string(rc));
    d.probe_wall = seconds_since(t1);
    d.probe_cpu = static_cast<double>(std::clock() - c1) / CLOCKS_PER_SEC;
    d.probe_case = probe_cases[i];
    write_text_atomic(dir / "done.txt", done_file_text(record, d));
    std::cout << s.folder() << ": done, stress path " << d.run_wall << " s wall, " << d.run_cpu << " s CPU; probes "
              << d.probe_wall << " s wall, " << d.probe_cpu << " s CPU" << std::endl;
  }

  // Combine: per state, every physical column of the probes' summary, weighted.
  std::vector<double> weights;
  for (const Sample& s : in.samples) weights.push_back(s.weight / in.captured_weight);
  std::vector<Csv> summaries;
  for (const Sample& s : in.samples) summaries.push_back(read_csv(out / "samples" / s.folder() / "probes" / "summary.csv"));
  std::vector<Column> quantities;
  for (const Column& c : summaries.front().columns)
    if (is_quantity(c.name)) quantities.push_back(c);
  for (std::size_t i = 0; i < summaries.size(); ++i)
    if (summaries[i].rows.size() != in.states.size())
      throw std::runtime_error(in.samples[i].folder() + ": probes/summary.csv has " +
                               std::to_string(summaries[i].rows.size()) + " states, expected " +
                               std::to_string(in.states.size()));
  const auto value = [&](std::size_t sample, std::size_t state, const std::string& name) {
    const std::ptrdiff_t c = summaries[sample].index(name);
    if (c < 0) throw std::runtime_error(in.samples[sample].folder() + ": probes/summary.csv has no column " + name);
    return summaries[sample].rows[state][static_cast<std::size_t>(c)];
  };

  // Tables go to a scratch folder first and are renamed into `out` once all are complete.
  const fs::path scratch = out / "tables.partial";
  fs::remove_all(scratch);
  std::map<std::string, std::string> attrs{
      {"git_hash", git_hash},
      {"created_by", std::string("granwave ") + version_string + " propagate"},
      {"calibration_dir", in.calibration_dir.string()},
      {"calibration_case", read_file_text(in.calibration_dir / "case.yaml")},
      {"calibration_scene", in.calibration.model.scene.string()},
      {"iteration", std::to_string(in.iteration)},
      {"probe_case", in.probe_case.file.string()},
      {"probe_case_text", read_file_text(in.probe_case.file)},
      {"selection", "the " + std::to_string(in.samples.size()) +
                        " highest-weight successful samples of the final iteration, weights renormalised"},
      {"captured_weight", exact(in.captured_weight)}};
  {
    std::vector<Column> cols{{"state_index", "1"}, {"branch", "1"}, {"axial_strain", "1"}};
    for (const Column& q : quantities)
      for (const char* s : {"_mean", "_q05", "_q95"}) cols.push_back({q.name + s, q.unit});
    for (const Column& q : quantities) cols.push_back({q.name + "_weight", "1"});
    ResultsTable t(scratch, "propagation", cols, attrs);
    for (std::size_t k = 0; k < in.states.size(); ++k) {
      std::vector<double> row{static_cast<double>(k), static_cast<double>(in.states[k].branch),
                              std::stod(in.states[k].axial_strain)};
      std::vector<double> tail;
      for (const Column& q : quantities) {
        std::vector<double> v;
        for (std::size_t i = 0; i < in.samples.size(); ++i) v.push_back(value(i, k, q.name));
        const Stats st = weighted_stats(v, weights);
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
        std::vector<double> row{static_cast<double>(in.samples[i].index), static_cast<double>(k), weights[i]};
        for (const Column& q : quantities) row.push_back(value(i, k, q.name));
        t.append(row);
      }
    t.close();
  }
  {
    std::vector<Column> cols{{"sample", "1"}, {"calibration_weight", "1"}, {"weight", "1"}};
    for (const auto& p : in.calibration.parameters) cols.push_back({p.name, p.unit.empty() ? "1" : p.unit});
    cols.insert(cols.end(), {{"run_wall_s", "s"}, {"run_cpu_s", "s"}, {"probe_wall_s", "s"}, {"probe_cpu_s", "s"}});
    ResultsTable t(scratch, "samples", cols, attrs);
    for (std::size_t i = 0; i < in.samples.size(); ++i) {
      std::vector<double> row{static_cast<double>(in.samples[i].index), in.samples[i].weight, weights[i]};
      row.insert(row.end(), in.samples[i].parameters.begin(), in.samples[i].parameters.end());
      row.insert(row.end(), {done[i].run_wall, done[i].run_cpu, done[i].probe_wall, done[i].probe_cpu});
      t.append(row);
    }
    t.close();
  }
  // Dispersion curves, mode by mode: row n of each sample's table is its mode k_n = 2πn/L. The
  // column length L at a state differs between samples only by the spread of the servoed start
  // of the path (≈ 1e-4 relative), far below the mode spacing k_1/k_n = 1/n: a k_n more than
  // 1e-3 off the first sample's means another mode (a mode missing from a table) and is refused.
  for (std::size_t k = 0; k < in.states.size(); ++k)
    for (const probes::DynamicProbeCase& dp : in.probe_case.dynamic_probes) {
      if (!dp.wants(probes::Analysis::dispersion)) continue;
      std::vector<Csv> curves;
      for (const Sample& s : in.samples)
        curves.push_back(read_csv(out / "samples" / s.folder() / "probes" / in.states[k].name /
                                  (dp.name + "_dispersion.csv")));
      std::size_t modes = curves.front().rows.size();
      for (const Csv& c : curves) modes = std::min(modes, c.rows.size());
      const std::size_t ck = static_cast<std::size_t>(curves.front().index("k"));
      const std::vector<Column> fields{
          {"k", "1/m"}, {"omega", "rad/s"}, {"phase_velocity", "m/s"}, {"group_velocity", "m/s"}};
      std::vector<Column> cols{{"mode", "1"}};
      for (const Column& f : fields)
        for (const char* s : {"_mean", "_q05", "_q95"}) cols.push_back({f.name + s, f.unit});
      // The plot keeps the acoustic branch by the same rule as a single probe's (plot_probes.py):
      // every sample's Lorentzian fit usable, reciprocal vectors 2πm/L_RV of the stack skipped.
      cols.push_back({"r_squared_min", "1"});
      cols.push_back({"rv_reciprocal", "1"});
      const std::size_t cr = static_cast<std::size_t>(curves.front().index("r_squared"));
      ResultsTable t(scratch, "dispersion_" + in.states[k].name + "_" + dp.name, cols, attrs);
      for (std::size_t n = 0; n < modes; ++n) {
        const double kn = curves.front().rows[n][ck];
        for (std::size_t i = 0; i < curves.size(); ++i)
          if (std::abs(curves[i].rows[n][ck] - kn) > 1e-3 * kn)
            throw std::runtime_error(in.samples[i].folder() + ": " + in.states[k].name + "/" + dp.name +
                                     "_dispersion.csv: row " + std::to_string(n) + " at k " + exact(curves[i].rows[n][ck]) +
                                     " 1/m, not within 1e-3 of " + exact(kn) + " as for the first sample (another mode)");
        std::vector<double> row{static_cast<double>(n + 1)};
        for (const Column& f : fields) {
          std::vector<double> v;
          for (const Csv& c : curves) v.push_back(c.rows[n][static_cast<std::size_t>(c.index(f.name))]);
          const Stats st = weighted_stats(v, weights);
          row.insert(row.end(), {st.mean, st.q05, st.q95});
        }
        double r_squared_min = 1.0;
        for (const Csv& c : curves) r_squared_min = std::min(r_squared_min, c.rows[n][cr]);
        row.push_back(r_squared_min);
        row.push_back((n + 1) % static_cast<std::size_t>(dp.copies) == 0 ? 1.0 : 0.0);
        t.append(row);
      }
      t.close();
    }
  for (const auto& entry : fs::directory_iterator(scratch)) fs::rename(entry.path(), out / entry.path().filename());
  fs::remove_all(scratch);

  const std::string cmd = "/usr/bin/python3 " +
                          quoted(fs::path(GRANWAVE_SOURCE_DIR) / "calibration" / "plot_propagation.py") + " " +
                          quoted(out) + " > /dev/null 2>&1";
  if (std::system(cmd.c_str()) != 0)
    std::cerr << "granwave propagate: warning: could not plot with calibration/plot_propagation.py (needs "
                 "/usr/bin/python3 with matplotlib)\n";

  std::cout << "propagate: " << fresh << " new samples, " << reprobed << " probed again, " << read_back
            << " read back; wrote "
            << (out / "propagation.csv").string() << std::endl;
  const auto show = [&](const std::string& name, const std::string& label) {
    const std::ptrdiff_t c = [&] {
      for (std::size_t j = 0; j < quantities.size(); ++j)
        if (quantities[j].name == name) return static_cast<std::ptrdiff_t>(j);
      return std::ptrdiff_t{-1};
    }();
    if (c < 0) return;
    for (std::size_t k = 0; k < in.states.size(); ++k) {
      std::vector<double> v;
      for (std::size_t i = 0; i < in.samples.size(); ++i) v.push_back(value(i, k, name));
      const Stats st = weighted_stats(v, weights);
      std::cout << "  " << in.states[k].name << ": " << label << " " << st.mean << " [" << st.q05 << ", " << st.q95
                << "] " << quantities[static_cast<std::size_t>(c)].unit << "\n";
    }
  };
  show("axial_zz_velocity", "v_p (static)");
  show("shear_xz_velocity", "v_s (static)");
  for (const probes::DynamicProbeCase& dp : in.probe_case.dynamic_probes)
    show(dp.name + "_v0", dp.name + " v0");
  return 0;
}

}  // namespace granwave::app
