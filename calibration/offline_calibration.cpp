// Chained offline calibration of foreign ensembles, with its input checks (SCIENCE §8).
#include "calibration/offline_calibration.hpp"

#include "calibration/grainlearning_format.hpp"
#include "src/input_error.hpp"
#include "src/results_writer.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

namespace granwave::calibration {
namespace fs = std::filesystem;
namespace {

// The parameter's column in offline tables: `column:`, or its name.
const std::string& table_column(const Parameter& p) {
  return p.column.empty() ? p.name : p.column;
}

double observable_scale(const std::string& unit) { // as load_observations: file value × this = SI
  return unit == "MPa" ? 1e6 : unit == "kPa" ? 1e3 : 1.0;
}

std::string number(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.10g", v);
  return buffer;
}

std::string substitute(std::string pattern, const std::string& key, const std::string& value) {
  for (auto at = pattern.find(key); at != std::string::npos;
       at = pattern.find(key, at + value.size()))
    pattern.replace(at, key.size(), value);
  return pattern;
}

std::string padded(std::size_t i, int digits) {
  std::string number = std::to_string(i);
  if (static_cast<int>(number.size()) < digits)
    number.insert(0, static_cast<std::size_t>(digits) - number.size(), '0');
  return number;
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// GrainLearning checks a run's own parameters against its table row with rtol 1e-5
// (dynamic_systems.load_sim_data): the same test here, so that what it accepts is accepted.
bool same_parameter(double run, double table) {
  return std::abs(run - table) <= 1e-5 * std::abs(table);
}

// A run's own parameter table (`#` header, first row) against row i of the parameter table.
void check_run_parameters(const fs::path& file, const TextTable& own, Eigen::Index row,
                          const std::vector<Parameter>& parameters,
                          const Eigen::MatrixXd& table_values, std::size_t sample,
                          const fs::path& table) {
  for (std::size_t j = 0; j < parameters.size(); ++j) {
    const Eigen::Index c = own.column(table_column(parameters[j]));
    if (c < 0) continue;
    const double run = own.values(row, c);
    const double tab =
        table_values(static_cast<Eigen::Index>(sample), static_cast<Eigen::Index>(j));
    if (!same_parameter(run, tab))
      throw InputError(file.string() + ": " + table_column(parameters[j]) + " = " + number(run) +
                       " differs from row " + std::to_string(sample) + " of " + table.string() +
                       " (" + number(tab) + "): the run does not belong to that row");
  }
}

Eigen::MatrixXd to_unit(const Eigen::MatrixXd& theta, const std::vector<Parameter>& p) {
  Eigen::MatrixXd u = theta;
  for (Eigen::Index i = 0; i < u.rows(); ++i)
    for (std::size_t j = 0; j < p.size(); ++j) {
      const auto jj = static_cast<Eigen::Index>(j);
      u(i, jj) = (theta(i, jj) - p[j].lower) / (p[j].upper - p[j].lower);
    }
  return u;
}

} // namespace

ParameterTable read_parameter_table(const std::vector<Parameter>& parameters,
                                    const fs::path& table_file) {
  const std::string tname = table_file.string();
  ParameterTable t;
  try {
    if (is_grainlearning_table(table_file)) {
      GrainLearningTable g = read_grainlearning_table(table_file);
      t.columns = g.names;
      t.descriptions = g.descriptions;
      t.values = g.values;
    } else {
      TextTable g = read_text_table(table_file);
      t.columns = g.names;
      t.values = g.values;
    }
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(e.what());
  }
  const Eigen::Index n = t.values.rows();
  if (n == 0) throw InputError(tname + ": no rows");
  const auto d = static_cast<Eigen::Index>(parameters.size());
  t.table_units.resize(n, d);
  for (Eigen::Index j = 0; j < d; ++j) {
    const Parameter& p = parameters[static_cast<std::size_t>(j)];
    Eigen::Index c = -1;
    for (std::size_t k = 0; k < t.columns.size(); ++k)
      if (t.columns[k] == table_column(p)) c = static_cast<Eigen::Index>(k);
    if (c < 0) {
      std::string valid;
      for (const auto& name : t.columns)
        valid += (valid.empty() ? "" : ", ") + name;
      throw InputError(tname + ": no column '" + table_column(p) + "' for parameter " + p.name +
                       " (columns: " + valid + ")");
    }
    t.table_units.col(j) = t.values.col(c);
  }
  t.samples = t.table_units;
  for (Eigen::Index j = 0; j < d; ++j)
    t.samples.col(j) *= parameters[static_cast<std::size_t>(j)].table_factor;
  for (std::size_t i = 0; i < t.descriptions.size(); ++i) {
    const long s = sample_number(t.descriptions[i]);
    if (s >= 0 && s != static_cast<long>(i))
      throw InputError(tname + ": row " + std::to_string(i) + " is described as '" +
                       t.descriptions[i] + "' (sample " + std::to_string(s) +
                       "): rows and runs do not correspond");
  }
  return t;
}

OfflineRuns load_offline_iteration(const std::vector<Parameter>& parameters, const DataSpec& data,
                                   const OfflineIteration& spec, std::size_t iteration,
                                   const std::string& outside_box) {
  const fs::path& table_file = spec.parameter_table;
  const std::string tname = table_file.string();
  const ParameterTable table = read_parameter_table(parameters, table_file);
  const std::vector<std::string>& descriptions = table.descriptions;
  const Eigen::MatrixXd& values = table.values;
  const auto column = [&](const std::string& name) -> Eigen::Index {
    for (std::size_t j = 0; j < table.columns.size(); ++j)
      if (table.columns[j] == name) return static_cast<Eigen::Index>(j);
    return -1;
  };
  const Eigen::Index n = values.rows();
  const auto d = static_cast<Eigen::Index>(parameters.size());
  OfflineRuns r;
  r.inputs.push_back(table_file);
  const Eigen::MatrixXd& table_units =
      table.table_units; // as in the table (checked against the runs' own values)
  r.samples = table.samples;
  if (spec.proposal == "column") {
    const Eigen::Index c = column(spec.proposal_column);
    if (c < 0)
      throw InputError(tname + ": no column '" + spec.proposal_column + "' (the proposal density)");
    r.log_proposal.resize(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      if (!(values(i, c) > 0.0) || !std::isfinite(values(i, c)))
        throw InputError(tname + ": row " + std::to_string(i) + ", column " + spec.proposal_column +
                         ": the proposal density must be finite and > 0, got '" +
                         number(values(i, c)) + "'");
      r.log_proposal(i) = std::log(values(i, c));
    }
  }

  Observations record;
  try {
    record = load_observations(data);
  } catch (const std::exception& e) {
    throw InputError(e.what());
  }
  const Eigen::Index t_count = record.values.rows();
  const auto k_count = static_cast<Eigen::Index>(data.observables.size());
  const double control_tolerance = 1e-6 * std::max(record.control.cwiseAbs().maxCoeff(), 1e-300);

  TextTable own; // the runs' own parameters (run_parameters:), row i for run i
  if (!spec.run_parameters.empty()) {
    try {
      own = read_text_table(spec.run_parameters);
    } catch (const std::exception& e) {
      throw InputError(e.what());
    }
    r.inputs.push_back(spec.run_parameters);
    if (own.values.rows() != n)
      throw InputError(spec.run_parameters.string() + ": " + std::to_string(own.values.rows()) +
                       " rows, " + tname + " has " + std::to_string(n) +
                       ": rows and runs do not correspond");
    for (Eigen::Index i = 0; i < n; ++i)
      check_run_parameters(spec.run_parameters, own, i, parameters, table_units,
                           static_cast<std::size_t>(i), table_file);
  }

  const bool one_array = spec.observables.find('{') == std::string::npos;
  NpyArray ensemble;
  if (one_array) {
    try {
      ensemble = read_npy(spec.observables);
    } catch (const std::exception& e) {
      throw InputError(e.what());
    }
    r.inputs.push_back(spec.observables);
    const auto& s = ensemble.shape;
    const bool shape_ok =
        (s.size() == 3 && s[0] == static_cast<std::size_t>(n) &&
         s[1] == static_cast<std::size_t>(k_count) && s[2] == static_cast<std::size_t>(t_count)) ||
        (s.size() == 2 && k_count == 1 && s[0] == static_cast<std::size_t>(n) &&
         s[1] == static_cast<std::size_t>(t_count));
    if (!shape_ok) {
      std::string shape;
      for (const auto v : s)
        shape += (shape.empty() ? "" : " × ") + std::to_string(v);
      throw InputError(spec.observables + ": shape " + shape +
                       ", expected runs × observables × points = " + std::to_string(n) + " × " +
                       std::to_string(k_count) + " × " + std::to_string(t_count));
    }
  }
  const int digits = sample_digits(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    RunRecord run;
    run.parameters = r.samples.row(i).transpose();
    for (Eigen::Index j = 0; j < d && run.reason.empty(); ++j) {
      const Parameter& p = parameters[static_cast<std::size_t>(j)];
      const double v = run.parameters(j);
      if (v >= p.lower && v <= p.upper) continue;
      const std::string what = "row " + std::to_string(i) + ": " + p.name + " = " + number(v) +
                               " " + p.unit + " outside the box [" + number(p.lower) + ", " +
                               number(p.upper) + "]";
      if (outside_box == "error")
        throw InputError(tname + ": " + what +
                         " (model.outside_box: zero_weight gives it weight 0 instead)");
      run.reason = what;
    }
    if (!run.reason.empty()) {
      r.runs.push_back(std::move(run));
      continue;
    }
    if (one_array) {
      run.observables.resize(t_count, k_count);
      for (Eigen::Index k = 0; k < k_count; ++k)
        for (Eigen::Index t = 0; t < t_count; ++t)
          run.observables(t, k) =
              ensemble.values[static_cast<std::size_t>((i * k_count + k) * t_count + t)] *
              observable_scale(data.units[static_cast<std::size_t>(k)]);
      run.ok = run.observables.allFinite();
      if (!run.ok) run.reason = "non-finite observable in " + spec.observables;
      r.runs.push_back(std::move(run));
      continue;
    }
    std::string name = substitute(spec.observables, "{index}", std::to_string(i));
    name = substitute(name, "{sample}", padded(static_cast<std::size_t>(i), digits));
    name = substitute(name, "{iteration}", std::to_string(iteration));
    if (name.find("{description}") != std::string::npos) {
      if (descriptions.empty())
        throw InputError(tname + ": no description column for the {description} of '" +
                         spec.observables + "'");
      name = substitute(name, "{description}", descriptions[static_cast<std::size_t>(i)]);
    }
    if (!fs::exists(name)) {
      run.reason = name + ": missing";
      r.runs.push_back(std::move(run));
      continue;
    }
    r.inputs.push_back(name);
    try {
      if (ends_with(name, ".npy")) {
        const NpyArray a = read_npy(name);
        const bool shape_ok =
            (a.shape.size() == 2 && a.shape[0] == static_cast<std::size_t>(k_count) &&
             a.shape[1] == static_cast<std::size_t>(t_count)) ||
            (a.shape.size() == 1 && k_count == 1 &&
             a.shape[0] == static_cast<std::size_t>(t_count));
        if (!shape_ok)
          throw std::runtime_error(name + ": expected observables × points = " +
                                   std::to_string(k_count) + " × " + std::to_string(t_count));
        run.observables.resize(t_count, k_count);
        for (Eigen::Index k = 0; k < k_count; ++k)
          for (Eigen::Index t = 0; t < t_count; ++t)
            run.observables(t, k) = a.values[static_cast<std::size_t>(k * t_count + t)] *
                                    observable_scale(data.units[static_cast<std::size_t>(k)]);
      } else {
        const TextTable t = read_text_table(name);
        if (t.values.rows() != t_count)
          throw std::runtime_error(name + ": " + std::to_string(t.values.rows()) +
                                   " rows, the data has " + std::to_string(t_count));
        const Eigen::Index c = t.column(data.control);
        if (c >= 0)
          for (Eigen::Index p = 0; p < t_count; ++p)
            if (!(std::abs(t.values(p, c) - record.control(p)) <= control_tolerance))
              throw InputError(name + ": row " + std::to_string(p + 1) + ": " + data.control +
                               " = " + number(t.values(p, c)) + ", the data has " +
                               number(record.control(p)) + " (" + data.file.string() +
                               "): the run is not at the data's control points");
        run.observables.resize(t_count, k_count);
        for (Eigen::Index k = 0; k < k_count; ++k) {
          const Eigen::Index j = t.column(data.observables[static_cast<std::size_t>(k)]);
          if (j < 0)
            throw std::runtime_error(name + ": no column " +
                                     data.observables[static_cast<std::size_t>(k)]);
          run.observables.col(k) =
              t.values.col(j) * observable_scale(data.units[static_cast<std::size_t>(k)]);
        }
        if (ends_with(name, "_sim.txt")) { // GrainLearning's text layout: its _param.txt twin
          const fs::path twin = name.substr(0, name.size() - 8) + "_param.txt";
          if (fs::exists(twin)) {
            check_run_parameters(twin, read_text_table(twin), 0, parameters, table_units,
                                 static_cast<std::size_t>(i), table_file);
            r.inputs.push_back(twin);
          }
        }
      }
      run.ok = run.observables.allFinite();
      if (!run.ok) run.reason = "non-finite observable in " + name;
    } catch (const InputError&) {
      throw;
    } catch (const std::exception& e) {
      run.ok = false;
      run.reason = e.what();
    }
    r.runs.push_back(std::move(run));
  }
  return r;
}

OfflineRuns load_offline_runs(const std::vector<Parameter>& parameters, const DataSpec& data,
                              const fs::path& parameter_table, const std::string& pattern) {
  OfflineIteration spec;
  spec.parameter_table = parameter_table;
  spec.observables = pattern;
  return load_offline_iteration(parameters, data, spec, 0, "error");
}

ScaledMixture read_mixture_text(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot be read");
  ScaledMixture m;
  std::string line, word;
  std::size_t components = 0;
  std::vector<double> weights;
  const auto fail = [&](const std::string& what) {
    return InputError(file.string() + ": " + what);
  };
  const auto numbers = [&](std::istringstream& s, std::size_t count, const std::string& key) {
    std::vector<double> v;
    for (double x; s >> x;)
      v.push_back(x);
    if (v.size() != count)
      throw fail("'" + key + "' has " + std::to_string(v.size()) + " values, expected " +
                 std::to_string(count));
    return v;
  };
  std::size_t d = 0;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    if (!(s >> word) || word[0] == '#') continue;
    if (word == "parameters") {
      for (std::string name; s >> name;)
        m.parameters.push_back(name);
      d = m.parameters.size();
    } else if (word == "offset" || word == "scale") {
      const auto v = numbers(s, d, word);
      (word == "offset" ? m.offset : m.scale) =
          Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(d));
    } else if (word == "components") {
      s >> components;
    } else if (word == "weight") {
      weights.push_back(numbers(s, 1, word)[0]);
    } else if (word == "mean") {
      const auto v = numbers(s, d, word);
      m.mixture.means.emplace_back(
          Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(d)));
    } else if (word == "covariance") {
      const auto v = numbers(s, d * d, word);
      Eigen::MatrixXd c(static_cast<Eigen::Index>(d), static_cast<Eigen::Index>(d));
      for (std::size_t a = 0; a < d; ++a)
        for (std::size_t b = 0; b < d; ++b)
          c(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) = v[a * d + b];
      if (Eigen::LLT<Eigen::MatrixXd>(c).info() != Eigen::Success)
        throw fail("a covariance is not positive definite");
      m.mixture.covariances.push_back(c);
    } else {
      throw fail("unknown line '" + word +
                 "' (valid: parameters, offset, scale, components, weight, mean, covariance)");
    }
  }
  if (d == 0 || m.offset.size() == 0 || m.scale.size() == 0 || components == 0 ||
      weights.size() != components || m.mixture.means.size() != components ||
      m.mixture.covariances.size() != components)
    throw fail("incomplete mixture (parameters, offset, scale, components, then weight, mean, "
               "covariance per component)");
  m.mixture.weights =
      Eigen::Map<const Eigen::VectorXd>(weights.data(), static_cast<Eigen::Index>(components));
  m.mixture.weights /= m.mixture.weights.sum();
  return m;
}

void write_mixture_text(const fs::path& file, const ScaledMixture& m, const std::string& comment) {
  std::ostringstream s;
  const auto put = [&](const char* key, const Eigen::VectorXd& v) {
    s << key;
    char b[40];
    for (Eigen::Index i = 0; i < v.size(); ++i) {
      std::snprintf(b, sizeof b, " %.17g", v(i));
      s << b;
    }
    s << '\n';
  };
  s << "# " << comment << ": u = (theta - offset) / scale, theta in the table's units\nparameters";
  for (const auto& p : m.parameters)
    s << ' ' << p;
  s << '\n';
  put("offset", m.offset);
  put("scale", m.scale);
  s << "components " << m.mixture.means.size() << '\n';
  for (std::size_t c = 0; c < m.mixture.means.size(); ++c) {
    put("weight", Eigen::VectorXd::Constant(1, m.mixture.weights(static_cast<Eigen::Index>(c))));
    put("mean", m.mixture.means[c]);
    put("covariance", m.mixture.covariances[c].reshaped<Eigen::RowMajor>());
  }
  fs::create_directories(file.parent_path());
  write_text_atomic(file, s.str());
}

Eigen::VectorXd mixture_log_density(const ScaledMixture& m,
                                    const std::vector<Parameter>& parameters,
                                    const Eigen::MatrixXd& samples) {
  std::vector<Eigen::Index> order;
  for (const auto& name : m.parameters) {
    Eigen::Index j = -1;
    for (std::size_t p = 0; p < parameters.size(); ++p)
      if (table_column(parameters[p]) == name || parameters[p].name == name)
        j = static_cast<Eigen::Index>(p);
    if (j < 0)
      throw InputError("proposal mixture: parameter '" + name + "' is not a parameter of the case");
    order.push_back(j);
  }
  if (order.size() != parameters.size())
    throw InputError("proposal mixture: it has other parameters than the case");
  Eigen::VectorXd out(samples.rows());
  Eigen::VectorXd u(static_cast<Eigen::Index>(order.size()));
  for (Eigen::Index i = 0; i < samples.rows(); ++i) {
    for (std::size_t a = 0; a < order.size(); ++a) {
      const auto aa = static_cast<Eigen::Index>(a);
      u(aa) = (samples(i, order[a]) / parameters[static_cast<std::size_t>(order[a])].table_factor -
               m.offset(aa)) /
              m.scale(aa);
    }
    out(i) = log_density(m.mixture, u);
  }
  return out;
}

OfflineChainResult run_offline_chain(const CalibrationCase& c, const Observations& data,
                                     const fs::path& out) {
  OfflineChainResult result;
  double sigma_max = std::numeric_limits<double>::infinity();
  GaussianMixture previous;
  std::vector<std::string> columns;
  std::vector<double> factors;
  for (const auto& p : c.parameters) {
    columns.push_back(table_column(p));
    factors.push_back(p.table_factor);
  }
  for (std::size_t k = 0; k < c.model.iterations.size(); ++k) {
    const OfflineIteration& spec = c.model.iterations[k];
    OfflineRuns runs = load_offline_iteration(c.parameters, c.data, spec, k, c.model.outside_box);
    result.inputs.insert(result.inputs.end(), runs.inputs.begin(), runs.inputs.end());
    Eigen::VectorXd log_q;
    if (spec.proposal == "column") {
      log_q = runs.log_proposal;
    } else if (spec.proposal == "mixture") {
      log_q =
          mixture_log_density(read_mixture_text(spec.proposal_mixture), c.parameters, runs.samples);
      result.inputs.push_back(spec.proposal_mixture);
    } else if (spec.proposal == "previous") {
      const Eigen::MatrixXd u = to_unit(runs.samples, c.parameters);
      log_q.resize(u.rows());
      for (Eigen::Index i = 0; i < u.rows(); ++i)
        log_q(i) = log_density(previous, u.row(i).transpose());
    }
    SisSettings s = c.filter;
    s.proposal_correction = log_q.size() > 0;
    if (spec.sigma > 0.0) s.fixed_sigma = spec.sigma;
    result.iterations.push_back(
        reweight(c.parameters, data, runs.samples, std::move(runs.runs), log_q, sigma_max, s));
    IterationResult& it = result.iterations.back();
    it.iteration = k;
    sigma_max = it.sigma; // σ never increases (the search is capped by it)
    result.proposals.push_back(spec.proposal);
    write_iteration_outputs(c.parameters, data, result.iterations, out);

    // The next proposal and its samples: what the foreign code runs to continue.
    previous = fit_next_proposal(c.parameters, it, c.filter);
    ScaledMixture next;
    next.parameters = columns;
    next.offset.resize(static_cast<Eigen::Index>(columns.size()));
    next.scale.resize(static_cast<Eigen::Index>(columns.size()));
    for (std::size_t j = 0; j < columns.size(); ++j) {
      const Parameter& p = c.parameters[j];
      next.offset(static_cast<Eigen::Index>(j)) = p.lower / p.table_factor;
      next.scale(static_cast<Eigen::Index>(j)) = (p.upper - p.lower) / p.table_factor;
    }
    next.mixture = previous;
    char dir[32];
    std::snprintf(dir, sizeof dir, "iter_%03zu", k);
    write_mixture_text(out / dir / "next_proposal.txt", next,
                       "granwave proposal fitted to the posterior of iteration " +
                           std::to_string(k));
    const auto n = static_cast<std::size_t>(it.parameters.rows());
    const Eigen::MatrixXd samples =
        draw_proposal_samples(c.parameters, previous, n, k + 1, c.filter, nullptr);
    write_grainlearning_table(out / dir / "next_samples" /
                                  (c.name + "_Iter" + std::to_string(k + 1) + "_Samples.txt"),
                              c.name, k + 1, columns, factors, samples);
    std::vector<Column> cols{{"sample", "1"}};
    for (const auto& p : c.parameters)
      cols.push_back({p.name, p.unit});
    ResultsTable table(out / dir, "next_samples", cols,
                       {{"program", "granwave calibrate (offline)"}});
    for (Eigen::Index i = 0; i < samples.rows(); ++i) {
      std::vector<double> row{static_cast<double>(i)};
      for (Eigen::Index j = 0; j < samples.cols(); ++j)
        row.push_back(samples(i, j));
      table.append(row);
    }
    table.close();
  }
  return result;
}

void export_grainlearning(const CalibrationCase& c, const Observations& data,
                          const std::vector<IterationResult>& iterations, const fs::path& out) {
  for (const auto& it : iterations) {
    GrainLearningEnsemble e;
    e.sim_name = c.name;
    e.iteration = it.iteration;
    for (const auto& p : c.parameters) {
      e.parameter_names.push_back(table_column(p));
      e.parameter_factors.push_back(p.table_factor);
    }
    e.parameters = it.parameters;
    e.control_name = data.control_name;
    e.control = data.control;
    e.observable_names = data.names;
    for (const auto& u : c.data.units)
      e.observable_scales.push_back(observable_scale(u));
    for (const auto& run : it.runs)
      e.observables.push_back(run.ok ? run.observables : Eigen::MatrixXd());
    write_grainlearning_ensemble(out / "grainlearning" / ("iter" + std::to_string(it.iteration)),
                                 e);
  }
}

} // namespace granwave::calibration
