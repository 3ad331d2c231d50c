// Calibration case loader, text tables and offline mode.
#include "calibration/calibration_case.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "src/scene.hpp"

namespace granwave::calibration {
namespace fs = std::filesystem;
namespace {

std::vector<std::string> split(std::string line) {
  for (char& c : line)
    if (c == ',' || c == '\t' || c == '\r') c = ' ';
  std::istringstream in(line);
  std::vector<std::string> out;
  std::string w;
  while (in >> w) out.push_back(w);
  return out;
}

double unit_scale(const std::string& unit) {
  if (unit == "MPa") return 1e6;
  if (unit == "kPa") return 1e3;
  return 1.0;
}
std::string si_unit(const std::string& unit) {
  return unit == "MPa" || unit == "kPa" || unit == "Pa" ? "Pa" : unit;
}

[[noreturn]] void bad(const fs::path& file, const std::string& key, const std::string& what) {
  throw InputError(file.string() + ": " + key + ": " + what);
}

void check_keys(const YAML::Node& node, const fs::path& file, const std::string& where,
                const std::vector<std::string>& valid) {
  if (!node.IsMap()) bad(file, where, "expected a mapping");
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    bool found = false;
    for (const auto& v : valid) found = found || v == key;
    if (!found) {
      std::string list;
      for (const auto& v : valid) list += (list.empty() ? "" : ", ") + v;
      bad(file, (where.empty() ? "" : where + ".") + key, "unknown key (valid: " + list + ")");
    }
  }
}

// node[key] as T, or fallback when absent; `where` is the node's own key path ("filter", ...),
// for the error message.
template <class T>
T get(const YAML::Node& node, const fs::path& file, const std::string& key, T fallback,
      const std::string& where = "") {
  if (!node[key]) return fallback;
  try {
    return node[key].as<T>();
  } catch (const YAML::Exception&) {
    bad(file, (where.empty() ? "" : where + ".") + key, "bad value '" + YAML::Dump(node[key]) + "'");
  }
}

}  // namespace

Eigen::Index TextTable::column(const std::string& name) const {
  for (std::size_t j = 0; j < names.size(); ++j)
    if (names[j] == name) return static_cast<Eigen::Index>(j);
  return -1;
}

TextTable read_text_table(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot be read");
  TextTable t;
  std::string line;
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    if (t.names.empty()) {
      const auto first = line.find_first_not_of(" \t");
      if (first == std::string::npos) continue;
      if (line[first] == '#') line = line.substr(first + 1);
      t.names = split(line);
      continue;
    }
    const auto words = split(line);
    if (words.empty() || words[0][0] == '#') continue;
    if (words.size() != t.names.size())
      throw std::runtime_error(file.string() + ": row " + std::to_string(rows.size() + 1) + " has " +
                               std::to_string(words.size()) + " values, header has " +
                               std::to_string(t.names.size()));
    std::vector<double> row;
    for (const auto& w : words) {
      char* end = nullptr;
      const double v = std::strtod(w.c_str(), &end);
      if (end == w.c_str() || *end != '\0')
        throw std::runtime_error(file.string() + ": non-numeric value '" + w + "'");
      row.push_back(v);
    }
    rows.push_back(row);
  }
  t.values.resize(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(t.names.size()));
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t j = 0; j < t.names.size(); ++j)
      t.values(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = rows[i][j];
  return t;
}

Observations load_observations(const DataSpec& spec) {
  const TextTable t = read_text_table(spec.file);
  Observations o;
  o.control_name = spec.control;
  const Eigen::Index c = t.column(spec.control);
  if (c < 0) throw std::runtime_error(spec.file.string() + ": no column " + spec.control);
  o.control = t.values.col(c);
  o.values.resize(t.values.rows(), static_cast<Eigen::Index>(spec.observables.size()));
  o.covariance_factors.resize(static_cast<Eigen::Index>(spec.observables.size()));
  for (std::size_t k = 0; k < spec.observables.size(); ++k) {
    const Eigen::Index j = t.column(spec.observables[k]);
    if (j < 0) throw std::runtime_error(spec.file.string() + ": no column " + spec.observables[k]);
    o.values.col(static_cast<Eigen::Index>(k)) = t.values.col(j) * unit_scale(spec.units[k]);
    o.names.push_back(spec.observables[k]);
    o.units.push_back(si_unit(spec.units[k]));
    o.covariance_factors(static_cast<Eigen::Index>(k)) = spec.covariance_factors[k];
  }
  return o;
}

CalibrationCase load_calibration_case(const fs::path& file) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::BadFile&) {
    throw InputError(file.string() + ": cannot be read");
  } catch (const YAML::Exception& e) {
    throw InputError(file.string() + ": malformed YAML: " + e.what());
  }
  CalibrationCase c;
  c.file = file;
  check_keys(root, file, "", {"name", "seed", "threads", "data", "parameters", "filter", "model"});
  c.name = get<std::string>(root, file, "name", file.stem().string());
  c.filter.seed = get<std::uint64_t>(root, file, "seed", 1);
  c.filter.threads = get<int>(root, file, "threads", 0);
  if (c.filter.threads < 0) bad(file, "threads", "must be ≥ 0 (0: the OpenMP default)");

  if (const YAML::Node d = root["data"]) {
    check_keys(d, file, "data", {"file", "control", "observables", "units", "covariance_factors"});
    c.data.file = get<std::string>(d, file, "file", c.data.file.string(), "data");
    c.data.control = get<std::string>(d, file, "control", c.data.control, "data");
    const auto observables = get<std::vector<std::string>>(d, file, "observables", c.data.observables, "data");
    if (observables != c.data.observables) {
      c.data.units.assign(observables.size(), "1");
      c.data.covariance_factors.assign(observables.size(), 1.0);
      c.data.observables = observables;
    }
    for (const char* what : {"units", "covariance_factors"}) {
      const YAML::Node m = d[what];
      if (!m) continue;
      check_keys(m, file, std::string("data.") + what, c.data.observables);
      for (std::size_t k = 0; k < c.data.observables.size(); ++k) {
        if (!m[c.data.observables[k]]) continue;
        const std::string key = std::string("data.") + what + "." + c.data.observables[k];
        if (std::string(what) == "units") {
          const std::string u = m[c.data.observables[k]].as<std::string>();
          if (u != "MPa" && u != "kPa" && u != "Pa" && u != "1")
            bad(file, key, "unknown unit '" + u + "' (valid: MPa, kPa, Pa, 1)");
          c.data.units[k] = u;
        } else {
          const double f = get<double>(m, file, c.data.observables[k], 1.0, std::string("data.") + what);
          if (!(f > 0.0) || !std::isfinite(f)) bad(file, key, "must be > 0");
          c.data.covariance_factors[k] = f;
        }
      }
    }
  }

  const YAML::Node ps = root["parameters"];
  if (!ps || !ps.IsSequence() || ps.size() == 0) bad(file, "parameters", "expected a list of {name, lower, upper}");
  std::set<std::string> seen;
  for (const auto& p : ps) {
    check_keys(p, file, "parameters[]", {"name", "lower", "upper", "unit"});
    Parameter q;
    q.name = get<std::string>(p, file, "name", "");
    if (q.name.empty()) bad(file, "parameters[].name", "missing");
    if (!seen.insert(q.name).second) bad(file, "parameters[].name", "duplicate '" + q.name + "'");
    if (!p["lower"] || !p["upper"]) bad(file, "parameters." + q.name, "needs lower and upper");
    q.lower = get<double>(p, file, "lower", 0.0, "parameters." + q.name);
    q.upper = get<double>(p, file, "upper", 0.0, "parameters." + q.name);
    q.unit = get<std::string>(p, file, "unit", "1");
    if (!(q.lower < q.upper)) bad(file, "parameters." + q.name, "needs lower < upper");
    c.parameters.push_back(q);
  }

  if (const YAML::Node f = root["filter"]) {
    check_keys(f, file, "filter",
               {"samples", "target_ess", "sigma_min", "max_iterations", "max_runs", "max_components",
                "em_regularisation", "proposal_inflation", "proposal_correction", "correction_guard", "mean_tolerance",
                "cov_tolerance", "halton_skip"});
    SisSettings& s = c.filter;
    s.samples = get<std::size_t>(f, file, "samples", s.samples, "filter");
    s.target_ess = get<double>(f, file, "target_ess", s.target_ess, "filter");
    s.sigma_min = get<double>(f, file, "sigma_min", s.sigma_min, "filter");
    s.max_iterations = get<std::size_t>(f, file, "max_iterations", s.max_iterations, "filter");
    s.max_runs = get<std::size_t>(f, file, "max_runs", s.max_runs, "filter");
    s.max_components = get<std::size_t>(f, file, "max_components", s.max_components, "filter");
    s.em_regularisation = get<double>(f, file, "em_regularisation", s.em_regularisation, "filter");
    s.proposal_inflation = get<double>(f, file, "proposal_inflation", s.proposal_inflation, "filter");
    s.proposal_correction = get<bool>(f, file, "proposal_correction", s.proposal_correction, "filter");
    s.correction_guard = get<double>(f, file, "correction_guard", s.correction_guard, "filter");
    s.mean_tolerance = get<double>(f, file, "mean_tolerance", s.mean_tolerance, "filter");
    s.cov_tolerance = get<double>(f, file, "cov_tolerance", s.cov_tolerance, "filter");
    s.halton_skip = get<std::uint64_t>(f, file, "halton_skip", s.halton_skip, "filter");
    if (!(s.target_ess > 0.0 && s.target_ess < 1.0)) bad(file, "filter.target_ess", "must be in (0, 1)");
    if (s.samples < 2) bad(file, "filter.samples", "must be ≥ 2");
    const auto at_least = [&](const char* key, double value, int lowest, bool strict) {
      if (!std::isfinite(value) || value < lowest || (strict && value == lowest))
        bad(file, std::string("filter.") + key,
            "'" + YAML::Dump(f[key]) + "' must be " + (strict ? "> " : "≥ ") + std::to_string(lowest));
    };
    at_least("sigma_min", s.sigma_min, 0, false);
    at_least("em_regularisation", s.em_regularisation, 0, false);
    at_least("proposal_inflation", s.proposal_inflation, 0, true);
    at_least("correction_guard", s.correction_guard, 0, true);
    at_least("mean_tolerance", s.mean_tolerance, 0, false);
    at_least("cov_tolerance", s.cov_tolerance, 0, false);
    at_least("max_iterations", static_cast<double>(s.max_iterations), 1, false);
    at_least("max_components", static_cast<double>(s.max_components), 1, false);
    if (s.max_runs < s.samples) bad(file, "filter.max_runs", "must be ≥ filter.samples (one iteration)");
  }

  const YAML::Node m = root["model"];
  if (!m) bad(file, "model", "missing (valid types: offline, dem_oedometer, linear)");
  check_keys(m, file, "model", {"type", "parameter_table", "observables", "scene", "matrix"});
  c.model.type = get<std::string>(m, file, "type", "", "model");
  if (c.model.type == "offline") {
    if (!m["parameter_table"] || !m["observables"])
      bad(file, "model", "offline needs parameter_table and observables");
    c.model.parameter_table = get<std::string>(m, file, "parameter_table", "", "model");
    c.model.observables = get<std::string>(m, file, "observables", "", "model");
  } else if (c.model.type == "dem_oedometer") {
    c.model.scene = get<std::string>(m, file, "scene", "", "model");
  } else if (c.model.type == "linear") {
    const auto rows = get<std::vector<std::vector<double>>>(m, file, "matrix", {}, "model");
    if (rows.empty()) bad(file, "model.matrix", "linear needs a matrix (one row per data value)");
    c.model.matrix.resize(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(c.parameters.size()));
    for (std::size_t i = 0; i < rows.size(); ++i) {
      if (rows[i].size() != c.parameters.size())
        bad(file, "model.matrix[" + std::to_string(i) + "]",
            "has " + std::to_string(rows[i].size()) + " entries, expected one per parameter (" +
                std::to_string(c.parameters.size()) + ")");
      for (std::size_t j = 0; j < rows[i].size(); ++j) {
        if (!std::isfinite(rows[i][j]))
          bad(file, "model.matrix[" + std::to_string(i) + "][" + std::to_string(j) + "]", "must be finite");
        c.model.matrix(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = rows[i][j];
      }
    }
  } else {
    bad(file, "model.type", "unknown '" + c.model.type + "' (valid: offline, dem_oedometer, linear)");
  }
  return c;
}

ForwardModel make_linear_model(const CalibrationCase& c, const Observations& data) {
  const Eigen::Index t = data.values.rows();
  const Eigen::Index k = data.values.cols();
  if (c.model.matrix.rows() != t * k || c.model.matrix.cols() != static_cast<Eigen::Index>(c.parameters.size()))
    bad(c.file, "model.matrix",
        "has " + std::to_string(c.model.matrix.rows()) + " rows, the data " + c.data.file.string() + " has " +
            std::to_string(t) + " points × " + std::to_string(k) + " observables = " + std::to_string(t * k));
  const Eigen::MatrixXd a = c.model.matrix;
  return [a, t, k](const Eigen::VectorXd& theta) {
    const Eigen::VectorXd y = a * theta;
    Eigen::MatrixXd out(t, k);
    for (Eigen::Index i = 0; i < t; ++i)
      for (Eigen::Index j = 0; j < k; ++j) out(i, j) = y(i * k + j);
    return out;
  };
}

OfflineRuns load_offline_runs(const std::vector<Parameter>& parameters, const DataSpec& data,
                              const fs::path& parameter_table, const std::string& pattern) {
  const TextTable table = read_text_table(parameter_table);
  OfflineRuns r;
  r.samples.resize(table.values.rows(), static_cast<Eigen::Index>(parameters.size()));
  for (std::size_t j = 0; j < parameters.size(); ++j) {
    const Eigen::Index c = table.column(parameters[j].name);
    if (c < 0) throw InputError(parameter_table.string() + ": no column " + parameters[j].name);
    r.samples.col(static_cast<Eigen::Index>(j)) = table.values.col(c);
  }
  for (Eigen::Index i = 0; i < table.values.rows(); ++i) {
    RunRecord run;
    run.parameters = r.samples.row(i).transpose();
    std::string name = pattern;
    const auto at = name.find("{index}");
    if (at != std::string::npos) name.replace(at, 7, std::to_string(i));
    try {
      DataSpec spec = data;
      spec.file = name;
      run.observables = load_observations(spec).values;
      run.ok = true;
    } catch (const std::exception& e) {
      run.reason = e.what();
    }
    r.runs.push_back(std::move(run));
  }
  return r;
}

IterationResult run_offline(const std::vector<Parameter>& parameters, const Observations& data,
                            const OfflineRuns& runs, const SisSettings& settings, const fs::path& out) {
  std::vector<IterationResult> its;
  its.push_back(reweight(parameters, data, runs.samples, runs.runs, Eigen::VectorXd(),
                         std::numeric_limits<double>::infinity(), settings));
  write_iteration_outputs(parameters, data, its, out);
  return its.back();
}

}  // namespace granwave::calibration
