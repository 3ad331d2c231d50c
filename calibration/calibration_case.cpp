// Calibration case loader, text tables and offline mode.
#include "calibration/calibration_case.hpp"

#include "src/input_error.hpp"
#include "src/yaml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

namespace granwave::calibration {
namespace fs = std::filesystem;
namespace {

std::vector<std::string> split(std::string line) {
  for (char& c : line)
    if (c == ',' || c == '\t' || c == '\r') c = ' ';
  std::istringstream in(line);
  std::vector<std::string> out;
  std::string w;
  while (in >> w)
    out.push_back(w);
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

// A list of names, each once.
std::vector<std::string> names(const YamlReader& r, const YAML::Node& n, const std::string& key) {
  if (!n.IsSequence() || n.size() == 0)
    r.fail(key, "expected a non-empty list of names, got " + describe(n));
  std::vector<std::string> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string item = key + "[" + std::to_string(i) + "]";
    out.push_back(r.string(n[i], item));
    if (std::count(out.begin(), out.end(), out.back()) > 1)
      r.fail(item, "duplicate name '" + out.back() + "'");
  }
  return out;
}

bool boolean(const YamlReader& r, const YAML::Node& n, const std::string& key) {
  return r.choice(n, key, {"true", "false"}) == "true";
}

std::size_t positive_count(const YamlReader& r, const YAML::Node& n, const std::string& key) {
  return static_cast<std::size_t>(r.positive_integer(n, key));
}

} // namespace

Eigen::Index TextTable::column(const std::string& name) const {
  for (std::size_t j = 0; j < names.size(); ++j)
    if (names[j] == name) return static_cast<Eigen::Index>(j);
  return -1;
}

// The checks of the strain_file reader (read_measured_record): `file:line: ...` InputError for a
// row of the wrong width, a value that is not a whole finite number, or no rows at all.
TextTable read_text_table(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot be read (no such file)");
  TextTable t;
  std::string line;
  std::vector<std::vector<double>> rows;
  for (int line_no = 1; std::getline(in, line); ++line_no) {
    const std::string where = file.string() + ":" + std::to_string(line_no) + ": ";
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
      throw InputError(where + "row " + std::to_string(rows.size() + 1) + " has " +
                       std::to_string(words.size()) + " values, header has " +
                       std::to_string(t.names.size()));
    std::vector<double> row;
    for (std::size_t k = 0; k < words.size(); ++k) {
      const std::string& w = words[k];
      char* end = nullptr;
      const double v = std::strtod(w.c_str(), &end);
      if (end == w.c_str() || *end != '\0' || !std::isfinite(v))
        throw InputError(where + "column " + std::to_string(k + 1) + " (" + t.names[k] +
                         "): not a finite number: '" + w + "'");
      row.push_back(v);
    }
    rows.push_back(row);
  }
  if (in.bad()) throw InputError(file.string() + ": read error");
  if (rows.empty()) throw InputError(file.string() + ": no data rows");
  t.values.resize(static_cast<Eigen::Index>(rows.size()),
                  static_cast<Eigen::Index>(t.names.size()));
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
  if (c < 0)
    throw InputError(spec.file.string() + ": key 'data.control': no column '" + spec.control +
                     "' in the header");
  o.control = t.values.col(c);
  o.values.resize(t.values.rows(), static_cast<Eigen::Index>(spec.observables.size()));
  o.covariance_factors.resize(static_cast<Eigen::Index>(spec.observables.size()));
  for (std::size_t k = 0; k < spec.observables.size(); ++k) {
    const Eigen::Index j = t.column(spec.observables[k]);
    if (j < 0)
      throw InputError(spec.file.string() + ": key 'data.observables': no column '" +
                       spec.observables[k] + "' in the header");
    o.values.col(static_cast<Eigen::Index>(k)) = t.values.col(j) * unit_scale(spec.units[k]);
    o.names.push_back(spec.observables[k]);
    o.units.push_back(si_unit(spec.units[k]));
    o.covariance_factors(static_cast<Eigen::Index>(k)) = spec.covariance_factors[k];
  }
  if (spec.relative_to == "maximum") {
    o.scale.resize(o.values.rows(), o.values.cols());
    for (Eigen::Index k = 0; k < o.values.cols(); ++k)
      o.scale.col(k).setConstant(o.values.rows() ? o.values.col(k).cwiseAbs().maxCoeff() : 0.0);
  }
  return o;
}

CalibrationCase load_calibration_case(const fs::path& file) {
  const std::string name = file.string();
  const YAML::Node root = load_yaml_map(name, "calibration case");
  const YamlReader r(name);
  CalibrationCase c;
  c.file = file;
  r.check_keys(root, "", {"name", "seed", "threads", "data", "parameters", "filter", "model"});
  c.name = root["name"] ? r.string(root["name"], "name") : file.stem().string();
  if (const YAML::Node n = root["seed"]) c.filter.seed = r.unsigned_integer(n, "seed");
  if (const YAML::Node n = root["threads"]) {
    const std::int64_t t = r.integer(n, "threads");
    if (t < 0 || t > 4096)
      r.fail("threads", "must lie in [0, 4096] (0: the OpenMP default), got '" + n.Scalar() + "'");
    c.filter.threads = static_cast<int>(t);
  }

  if (const YAML::Node d = root["data"]) {
    r.check_keys(d, "data",
                 {"file", "control", "observables", "units", "covariance_factors", "optional",
                  "relative_to"});
    if (d["optional"])
      c.data.optional = r.choice(d["optional"], "data.optional", {"true", "false"}) == "true";
    if (d["relative_to"])
      c.data.relative_to = r.choice(d["relative_to"], "data.relative_to", {"point", "maximum"});
    if (d["file"]) c.data.file = r.string(d["file"], "data.file");
    if (d["control"]) c.data.control = r.string(d["control"], "data.control");
    if (d["observables"]) {
      const auto observables = names(r, d["observables"], "data.observables");
      if (observables != c.data.observables) { // other observables: no published defaults
        c.data.units.assign(observables.size(), "1");
        c.data.covariance_factors.assign(observables.size(), 1.0);
        c.data.observables = observables;
      }
    }
    if (const YAML::Node m = d["units"]) {
      r.check_keys(m, "data.units", c.data.observables, " (one per data.observables)");
      for (std::size_t k = 0; k < c.data.observables.size(); ++k)
        if (const YAML::Node u = m[c.data.observables[k]])
          c.data.units[k] =
              r.choice(u, "data.units." + c.data.observables[k], {"MPa", "kPa", "Pa", "1"});
    }
    if (const YAML::Node m = d["covariance_factors"]) {
      r.check_keys(m, "data.covariance_factors", c.data.observables, " (one per data.observables)");
      for (std::size_t k = 0; k < c.data.observables.size(); ++k)
        if (const YAML::Node f = m[c.data.observables[k]])
          c.data.covariance_factors[k] =
              r.positive(f, "data.covariance_factors." + c.data.observables[k]);
    }
  }

  const YAML::Node ps = r.required(root, "", "parameters");
  if (!ps.IsSequence() || ps.size() == 0)
    r.fail("parameters",
           "expected a non-empty list of {name, lower, upper, unit}, got " + describe(ps));
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const std::string key = "parameters[" + std::to_string(i) + "]";
    const YAML::Node p = ps[i];
    r.check_keys(p, key, {"name", "lower", "upper", "unit", "column", "table_factor"});
    Parameter q;
    q.name = r.string(r.required(p, key, "name"), key + ".name");
    for (const Parameter& earlier : c.parameters)
      if (earlier.name == q.name) r.fail(key + ".name", "duplicate parameter '" + q.name + "'");
    const YAML::Node lower = r.required(p, key, "lower"), upper = r.required(p, key, "upper");
    q.lower = r.number(lower, key + ".lower");
    q.upper = r.number(upper, key + ".upper");
    if (!(q.lower < q.upper))
      r.fail(key, "needs lower < upper, got lower '" + lower.Scalar() + "', upper '" +
                      upper.Scalar() + "'");
    if (p["unit"]) q.unit = r.string(p["unit"], key + ".unit");
    q.column = p["column"] ? r.string(p["column"], key + ".column") : q.name;
    if (p["table_factor"]) q.table_factor = r.positive(p["table_factor"], key + ".table_factor");
    c.parameters.push_back(q);
  }

  if (const YAML::Node f = root["filter"]) {
    r.check_keys(f, "filter",
                 {"samples", "target_ess", "sigma_min", "max_iterations", "max_runs",
                  "max_components", "em_regularisation", "proposal_inflation",
                  "proposal_correction", "correction_guard", "mean_tolerance", "cov_tolerance",
                  "halton_skip", "initial_design", "fixed_sigma"});
    SisSettings& s = c.filter;
    const auto set = [&](const char* key, auto read) {
      if (const YAML::Node n = f[key]) read(n, std::string("filter.") + key);
    };
    set("samples", [&](const YAML::Node& n, const std::string& k) {
      s.samples = positive_count(r, n, k);
      if (s.samples < 2) r.fail(k, "must be >= 2, got '" + n.Scalar() + "'");
    });
    set("target_ess", [&](const YAML::Node& n, const std::string& k) {
      s.target_ess = r.in_range(n, k, 0.0, 1.0, false, "(0, 1)");
    });
    set("fixed_sigma",
        [&](const YAML::Node& n, const std::string& k) { s.fixed_sigma = r.positive(n, k); });
    set("sigma_min",
        [&](const YAML::Node& n, const std::string& k) { s.sigma_min = r.non_negative(n, k); });
    set("max_iterations", [&](const YAML::Node& n, const std::string& k) {
      s.max_iterations = positive_count(r, n, k);
    });
    set("max_runs",
        [&](const YAML::Node& n, const std::string& k) { s.max_runs = positive_count(r, n, k); });
    set("max_components", [&](const YAML::Node& n, const std::string& k) {
      s.max_components = positive_count(r, n, k);
    });
    set("em_regularisation", [&](const YAML::Node& n, const std::string& k) {
      s.em_regularisation = r.non_negative(n, k);
    });
    set("proposal_inflation", [&](const YAML::Node& n, const std::string& k) {
      s.proposal_inflation = r.positive(n, k);
    });
    set("proposal_correction", [&](const YAML::Node& n, const std::string& k) {
      s.proposal_correction = boolean(r, n, k);
    });
    set("correction_guard",
        [&](const YAML::Node& n, const std::string& k) { s.correction_guard = r.positive(n, k); });
    set("mean_tolerance", [&](const YAML::Node& n, const std::string& k) {
      s.mean_tolerance = r.non_negative(n, k);
    });
    set("cov_tolerance",
        [&](const YAML::Node& n, const std::string& k) { s.cov_tolerance = r.non_negative(n, k); });
    set("halton_skip", [&](const YAML::Node& n, const std::string& k) {
      s.halton_skip = r.unsigned_integer(n, k);
    });
    set("initial_design", [&](const YAML::Node& n, const std::string& k) {
      s.initial_design = initial_design_from_name(r.choice(n, k, initial_design_names()));
    });
    if (s.max_runs < s.samples)
      r.fail("filter.max_runs", "must be >= filter.samples (" + std::to_string(s.samples) +
                                    ", one iteration), got " + std::to_string(s.max_runs));
  }

  const YAML::Node m =
      r.required(root, "", "model", " (valid types: offline, dem_oedometer, linear)");
  r.expect_map(m, "model");
  c.model.type = r.choice(r.required(m, "model", "type"), "model.type",
                          {"offline", "dem_oedometer", "linear"});
  const std::string of_type = " of model type '" + c.model.type + "'";
  if (c.model.type == "offline") {
    r.check_keys(m, "model",
                 {"type", "parameter_table", "observables", "run_parameters", "iterations",
                  "outside_box", "scene", "continue", "matrix"},
                 of_type);
    if (m["continue"])
      c.model.continue_with =
          r.choice(m["continue"], "model.continue", {"none", "dem_oedometer", "linear"});
    if (c.model.continue_with == "dem_oedometer" && !m["scene"])
      r.fail("model.continue", "dem_oedometer needs model.scene, the forward scene");
    if ((c.model.continue_with == "linear") != static_cast<bool>(m["matrix"]))
      r.fail("model.matrix", "is the linear model of model.continue: linear, and only that");
    if (m["outside_box"])
      c.model.outside_box =
          r.choice(m["outside_box"], "model.outside_box", {"error", "zero_weight"});
    // The forward scene is optional offline: `granwave propagate` reruns it on the posterior.
    if (m["scene"]) c.model.scene = r.string(m["scene"], "model.scene");
    const auto iteration = [&](const YAML::Node& n, const std::string& key, bool single) {
      OfflineIteration it;
      it.parameter_table =
          r.string(r.required(n, key, "parameter_table", of_type), key + ".parameter_table");
      it.observables = r.string(r.required(n, key, "observables", of_type), key + ".observables");
      if (n["run_parameters"])
        it.run_parameters = r.string(n["run_parameters"], key + ".run_parameters");
      if (single) return it;
      r.check_keys(n, key,
                   {"parameter_table", "observables", "run_parameters", "sigma", "proposal"});
      if (n["sigma"]) it.sigma = r.positive(n["sigma"], key + ".sigma");
      if (const YAML::Node q = n["proposal"]) {
        const std::string qk = key + ".proposal";
        if (q.IsMap()) {
          r.check_keys(q, qk, {"column", "mixture"});
          if (q.size() != 1)
            r.fail(qk, "expected one of {column: NAME} or {mixture: FILE}, got " + describe(q));
          if (q["column"]) {
            it.proposal = "column";
            it.proposal_column = r.string(q["column"], qk + ".column");
          } else {
            it.proposal = "mixture";
            it.proposal_mixture = r.string(q["mixture"], qk + ".mixture");
          }
        } else {
          it.proposal = r.choice(q, qk, {"none", "previous"});
        }
      }
      return it;
    };
    if (const YAML::Node list = m["iterations"]) {
      if (m["parameter_table"] || m["observables"] || m["run_parameters"])
        r.fail(
            "model.iterations",
            "give either model.iterations or model.parameter_table + model.observables, not both");
      if (!list.IsSequence() || list.size() == 0)
        r.fail("model.iterations",
               "expected a non-empty list of {parameter_table, observables, ...}, got " +
                   describe(list));
      for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string key = "model.iterations[" + std::to_string(i) + "]";
        r.expect_map(list[i], key);
        c.model.iterations.push_back(iteration(list[i], key, false));
        if (i == 0 && c.model.iterations[0].proposal == "previous")
          r.fail(key + ".proposal", "iteration 0 has no previous iteration");
      }
    } else {
      c.model.iterations.push_back(iteration(m, "model", true));
    }
    c.model.parameter_table = c.model.iterations[0].parameter_table;
    c.model.observables = c.model.iterations[0].observables;
  } else if (c.model.type == "dem_oedometer") {
    r.check_keys(m, "model", {"type", "scene"}, of_type);
    c.model.scene = r.string(r.required(m, "model", "scene", of_type), "model.scene");
  } else {
    r.check_keys(m, "model", {"type", "matrix"}, of_type);
  }
  if (c.model.type == "linear" || c.model.continue_with == "linear") {
    const YAML::Node rows = r.required(m, "model", "matrix", of_type);
    if (!rows.IsSequence() || rows.size() == 0)
      r.fail("model.matrix", "expected a list of rows (one per data value), got " + describe(rows));
    const auto d = static_cast<Eigen::Index>(c.parameters.size());
    c.model.matrix.resize(static_cast<Eigen::Index>(rows.size()), d);
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const std::string key = "model.matrix[" + std::to_string(i) + "]";
      const std::vector<double> row = r.numbers(rows[i], key);
      if (row.size() != c.parameters.size())
        r.fail(key, "has " + std::to_string(row.size()) + " entries, expected one per parameter (" +
                        std::to_string(c.parameters.size()) + ")");
      for (Eigen::Index j = 0; j < d; ++j)
        c.model.matrix(static_cast<Eigen::Index>(i), j) = row[static_cast<std::size_t>(j)];
    }
  }
  return c;
}

ForwardModel make_linear_model(const CalibrationCase& c, const Observations& data) {
  const Eigen::Index t = data.values.rows();
  const Eigen::Index k = data.values.cols();
  if (c.model.matrix.rows() != t * k ||
      c.model.matrix.cols() != static_cast<Eigen::Index>(c.parameters.size()))
    YamlReader(c.file.string())
        .fail("model.matrix", "has " + std::to_string(c.model.matrix.rows()) + " rows, the data " +
                                  c.data.file.string() + " has " + std::to_string(t) +
                                  " points × " + std::to_string(k) +
                                  " observables = " + std::to_string(t * k));
  const Eigen::MatrixXd a = c.model.matrix;
  return [a, t, k](const Eigen::VectorXd& theta) {
    const Eigen::VectorXd y = a * theta;
    Eigen::MatrixXd out(t, k);
    for (Eigen::Index i = 0; i < t; ++i)
      for (Eigen::Index j = 0; j < k; ++j)
        out(i, j) = y(i * k + j);
    return out;
  };
}

IterationResult run_offline(const std::vector<Parameter>& parameters, const Observations& data,
                            const OfflineRuns& runs, const SisSettings& settings,
                            const fs::path& out) {
  std::vector<IterationResult> its;
  its.push_back(reweight(parameters, data, runs.samples, runs.runs, Eigen::VectorXd(),
                         std::numeric_limits<double>::infinity(), settings));
  write_iteration_outputs(parameters, data, its, out);
  return its.back();
}

} // namespace granwave::calibration
