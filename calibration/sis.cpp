// Iterated SIS driver, run files and per-iteration outputs (SCIENCE §8).
#include "calibration/sis.hpp"

#include "calibration/gaussian_mixture.hpp"
#include "calibration/halton.hpp"
#include "calibration/importance_weights.hpp"
#include "src/results_writer.hpp"

#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <omp.h>
#include <random>
#include <sstream>
#include <stdexcept>

namespace granwave::calibration {
namespace fs = std::filesystem;
namespace {

std::string hex(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%a", v);
  return buffer;
}

std::string numbered(const std::string& prefix, std::size_t i, int width) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%s%0*zu", prefix.c_str(), width, i);
  return buffer;
}

fs::path run_file(const fs::path& out, std::size_t iteration, std::size_t sample) {
  return out / "runs" / numbered("iter_", iteration, 3) / (numbered("run_", sample, 5) + ".txt");
}

Eigen::VectorXd lower_bounds(const std::vector<Parameter>& p) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(p.size()));
  for (std::size_t j = 0; j < p.size(); ++j)
    v(static_cast<Eigen::Index>(j)) = p[j].lower;
  return v;
}
Eigen::VectorXd upper_bounds(const std::vector<Parameter>& p) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(p.size()));
  for (std::size_t j = 0; j < p.size(); ++j)
    v(static_cast<Eigen::Index>(j)) = p[j].upper;
  return v;
}

// Unit-cube coordinates u = (θ − lower)/(upper − lower), row by row.
Eigen::MatrixXd to_unit(const Eigen::MatrixXd& theta, const Eigen::VectorXd& lo,
                        const Eigen::VectorXd& hi) {
  Eigen::MatrixXd u = theta;
  for (Eigen::Index i = 0; i < u.rows(); ++i)
    u.row(i) = ((theta.row(i).transpose() - lo).array() / (hi - lo).array()).matrix().transpose();
  return u;
}
Eigen::MatrixXd from_unit(const Eigen::MatrixXd& u, const Eigen::VectorXd& lo,
                          const Eigen::VectorXd& hi) {
  Eigen::MatrixXd theta = u;
  for (Eigen::Index i = 0; i < u.rows(); ++i)
    theta.row(i) =
        (lo.array() + u.row(i).transpose().array() * (hi - lo).array()).matrix().transpose();
  return theta;
}

void validate(const std::vector<Parameter>& parameters, const Observations& data,
              const SisSettings& s) {
  if (parameters.empty()) throw std::invalid_argument("calibration: no parameters");
  for (const auto& p : parameters)
    if (!(p.lower < p.upper))
      throw std::invalid_argument("calibration: parameter " + p.name + " needs lower < upper");
  if (data.values.cols() != static_cast<Eigen::Index>(data.names.size()) ||
      data.covariance_factors.size() != data.values.cols())
    throw std::invalid_argument("calibration: observables, names and covariance factors disagree");
  if (s.samples < 2) throw std::invalid_argument("calibration: need at least 2 samples");
}

} // namespace

void write_run(const fs::path& file, const RunRecord& run) {
  std::ostringstream s;
  s << "# granwave calibration run (hex floats)\n";
  s << "status " << (run.ok ? "ok" : "failed") << "\n";
  std::string reason = run.reason;
  for (char& c : reason)
    if (c == '\n' || c == '\r') c = ' ';
  s << "reason " << reason << "\n";
  s << "parameters " << run.parameters.size();
  for (Eigen::Index j = 0; j < run.parameters.size(); ++j)
    s << ' ' << hex(run.parameters(j));
  s << "\nobservables " << run.observables.rows() << ' ' << run.observables.cols() << "\n";
  for (Eigen::Index t = 0; t < run.observables.rows(); ++t) {
    for (Eigen::Index k = 0; k < run.observables.cols(); ++k)
      s << (k ? " " : "") << hex(run.observables(t, k));
    s << "\n";
  }
  s << "end\n";
  fs::create_directories(file.parent_path());
  write_text_atomic(file, s.str());
}

RunRecord read_run(const fs::path& file) {
  std::ifstream in(file);
  auto fail = [&](const std::string& what) {
    return std::runtime_error("calibration run file " + file.string() + ": " + what);
  };
  if (!in) throw fail("cannot be read");
  std::string line, word;
  RunRecord r;
  std::getline(in, line); // comment
  in >> word;
  if (word != "status") throw fail("no status");
  in >> word;
  r.ok = word == "ok";
  in >> word;
  if (word != "reason") throw fail("no reason");
  std::getline(in, line);
  r.reason = line.empty() ? line : line.substr(1);
  auto number = [&] {
    std::string token;
    if (!(in >> token)) throw fail("truncated");
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (end == token.c_str() || *end != '\0') throw fail("bad number '" + token + "'");
    return v;
  };
  in >> word;
  if (word != "parameters") throw fail("no parameters");
  std::size_t d = 0;
  in >> d;
  r.parameters.resize(static_cast<Eigen::Index>(d));
  for (std::size_t j = 0; j < d; ++j)
    r.parameters(static_cast<Eigen::Index>(j)) = number();
  in >> word;
  if (word != "observables") throw fail("no observables");
  Eigen::Index rows = 0, cols = 0;
  in >> rows >> cols;
  r.observables.resize(rows, cols);
  for (Eigen::Index t = 0; t < rows; ++t)
    for (Eigen::Index k = 0; k < cols; ++k)
      r.observables(t, k) = number();
  in >> word;
  if (word != "end") throw fail("truncated");
  return r;
}

IterationResult reweight(const std::vector<Parameter>& parameters, const Observations& data,
                         const Eigen::MatrixXd& samples, std::vector<RunRecord> runs,
                         const Eigen::VectorXd& log_proposal, double sigma_max,
                         const SisSettings& settings) {
  const Eigen::Index n = samples.rows();
  const Eigen::Index d = samples.cols();
  if (static_cast<Eigen::Index>(runs.size()) != n ||
      d != static_cast<Eigen::Index>(parameters.size()))
    throw std::invalid_argument("reweight: samples, runs and parameters disagree");
  IterationResult r;
  r.parameters = samples;
  const Eigen::VectorXd factors = normalised_factors(data.covariance_factors);
  r.misfits.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    RunRecord& run = runs[static_cast<std::size_t>(i)];
    double e = std::numeric_limits<double>::quiet_NaN();
    if (run.ok) {
      e = weighted_misfit(run.observables, data.values, factors,
                          data.scale.size() ? data.scale : data.values);
      if (std::isnan(e)) {
        run.ok = false;
        run.reason = run.observables.rows() == data.values.rows() &&
                             run.observables.cols() == data.values.cols()
                         ? "non-finite observable"
                         : "wrong observable shape";
      }
    }
    if (!run.ok) ++r.failed;
    r.misfits(i) = e;
  }
  if (r.failed == static_cast<std::size_t>(n))
    throw std::runtime_error("calibration: every run failed");
  r.runs = std::move(runs);

  auto choose = [&](const Eigen::VectorXd& correction) {
    if (settings.fixed_sigma > 0.0) {
      const Eigen::VectorXd w =
          normalise_log_weights(log_weights(r.misfits, settings.fixed_sigma, correction));
      return SigmaSearch{settings.fixed_sigma, effective_sample_fraction(w), false};
    }
    return search_sigma(r.misfits, settings.target_ess, sigma_max, correction);
  };
  const Eigen::VectorXd none = Eigen::VectorXd::Zero(n);
  SigmaSearch search = choose(none);
  r.log_correction = none;
  if (settings.proposal_correction && log_proposal.size() == n) {
    // Prior uniform on the box: the correction is prior/q ∝ 1/q. Guarded: a proposal much
    // narrower than the posterior makes the corrected weights degenerate.
    const Eigen::VectorXd correction = -log_proposal;
    const SigmaSearch corrected = choose(correction);
    if (corrected.ess_fraction >= settings.correction_guard * settings.target_ess) {
      search = corrected;
      r.log_correction = correction;
      r.correction_used = true;
    }
  }
  r.sigma = search.sigma;
  r.weights = normalise_log_weights(log_weights(r.misfits, r.sigma, r.log_correction));
  r.ess_fraction = effective_sample_fraction(r.weights);
  r.mean = Eigen::VectorXd::Zero(d);
  for (Eigen::Index i = 0; i < n; ++i)
    r.mean += r.weights(i) * samples.row(i).transpose();
  Eigen::VectorXd var = Eigen::VectorXd::Zero(d);
  for (Eigen::Index i = 0; i < n; ++i)
    var += r.weights(i) * (samples.row(i).transpose() - r.mean).array().square().matrix();
  r.cov = (var.array().sqrt() / r.mean.array().abs()).matrix();
  r.lower90.resize(d);
  r.upper90.resize(d);
  for (Eigen::Index j = 0; j < d; ++j) {
    r.lower90(j) = weighted_quantile(samples.col(j), r.weights, 0.05);
    r.upper90(j) = weighted_quantile(samples.col(j), r.weights, 0.95);
  }
  r.weights.maxCoeff(&r.best);
  return r;
}

SisResult run_sis(const std::vector<Parameter>& parameters, const Observations& data,
                  const ForwardModel& model, const SisSettings& settings, const fs::path& out) {
  return continue_sis(parameters, data, model, settings, out, {});
}

SisResult continue_sis(const std::vector<Parameter>& parameters, const Observations& data,
                       const ForwardModel& model, const SisSettings& settings, const fs::path& out,
                       std::vector<IterationResult> earlier) {
  validate(parameters, data, settings);
  const Eigen::VectorXd lo = lower_bounds(parameters);
  const Eigen::VectorXd hi = upper_bounds(parameters);
  const std::size_t n = settings.samples;
  const std::size_t d = parameters.size();
  SisResult result;
  std::size_t total_runs = 0;
  double sigma_max = std::numeric_limits<double>::infinity();
  GaussianMixture proposal;
  std::atomic<std::size_t> started{0};
  const std::size_t first = earlier.size();
  result.iterations = std::move(earlier);
  if (first > 0) { // continue after iterations made elsewhere: their σ cap, their proposal
    for (const auto& it : result.iterations)
      total_runs += it.runs.size();
    sigma_max = result.iterations.back().sigma;
    if (sigma_max < settings.sigma_min) {
      result.stop_reason = "sigma";
      return result;
    }
    if (first >= settings.max_iterations || total_runs + n > settings.max_runs) {
      result.stop_reason = first >= settings.max_iterations ? "iterations" : "budget";
      return result;
    }
    proposal = fit_next_proposal(parameters, result.iterations.back(), settings);
  }

  for (std::size_t k = first;; ++k) {
    Eigen::MatrixXd theta;
    Eigen::VectorXd log_q;
    if (k == 0)
      theta = from_unit(
          initial_design_points(settings.initial_design, n, d, settings.seed, settings.halton_skip),
          lo, hi);
    else
      theta = draw_proposal_samples(parameters, proposal, n, k, settings, &log_q);

    // Read back finished runs, then run the rest in parallel; each run is written at once.
    auto barrier = [&] {
      if (settings.ranks > 1 && settings.barrier) settings.barrier();
    };
    barrier(); // every rank has finished with the previous iteration's files
    std::vector<RunRecord> runs(n);
    std::vector<std::size_t> todo;
    for (std::size_t i = 0; i < n; ++i) {
      const fs::path file = run_file(out, k, i);
      const Eigen::VectorXd t = theta.row(static_cast<Eigen::Index>(i)).transpose();
      if (fs::exists(file)) {
        runs[i] = read_run(file);
        if (runs[i].parameters.size() != t.size() || runs[i].parameters != t)
          throw std::runtime_error("calibration: " + file.string() +
                                   " was made with other parameters (different case or seed?)");
        ++result.loaded_runs;
      } else {
        todo.push_back(i);
      }
    }
    barrier(); // every rank has the same list of missing runs before any writes one
    std::vector<std::size_t> mine;
    for (std::size_t j = 0; j < todo.size(); ++j)
      if (static_cast<int>(j % static_cast<std::size_t>(settings.ranks)) == settings.rank)
        mine.push_back(todo[j]);
    std::atomic<bool> interrupted{false};
    std::atomic<std::size_t> made{0};
    const int threads = settings.threads;
#pragma omp parallel for schedule(dynamic, 1)                                                      \
    num_threads(threads > 0 ? threads : omp_get_max_threads())
    for (std::size_t j = 0; j < mine.size(); ++j) {
      if (started.fetch_add(1) >= settings.max_new_runs) {
        interrupted = true;
        continue;
      }
      const std::size_t i = mine[j];
      RunRecord run;
      run.parameters = theta.row(static_cast<Eigen::Index>(i)).transpose();
      try {
        run.observables = model(run.parameters);
        run.ok = run.observables.allFinite();
        if (!run.ok) run.reason = "non-finite observable";
      } catch (const std::exception& e) {
        run.reason = std::string("forward model threw: ") + e.what();
      } catch (...) {
        run.reason = "forward model threw an unknown exception";
      }
      write_run(run_file(out, k, i), run);
      runs[i] = std::move(run);
      ++made;
    }
    result.new_runs += made.load();
    if (settings.ranks > 1) {
      barrier(); // the other ranks' runs are on disk (or were interrupted)
      for (const std::size_t i : todo) {
        if (runs[i].parameters.size() > 0) continue;
        if (fs::exists(run_file(out, k, i)))
          runs[i] = read_run(run_file(out, k, i));
        else
          interrupted = true; // the same decision on every rank: all see the same files
      }
    }
    if (interrupted) {
      result.stop_reason = "interrupted";
      return result;
    }
    total_runs += n;

    result.iterations.push_back(
        reweight(parameters, data, theta, std::move(runs), log_q, sigma_max, settings));
    IterationResult& it = result.iterations.back();
    it.iteration = k;
    sigma_max = it.sigma;
    if (settings.rank == 0) write_iteration_outputs(parameters, data, result.iterations, out);

    if (it.sigma < settings.sigma_min) {
      result.stop_reason = "sigma";
      break;
    }
    if (k > 0) {
      const IterationResult& prev = result.iterations[k - 1];
      const double dmean =
          ((it.mean - prev.mean).array() / prev.mean.array().abs()).abs().maxCoeff();
      const double dcov = (it.cov - prev.cov).array().abs().maxCoeff();
      if (dmean < settings.mean_tolerance && dcov < settings.cov_tolerance) {
        result.stop_reason = "converged";
        break;
      }
    }
    const bool last_iteration = k + 1 >= settings.max_iterations;
    const bool over_budget = total_runs + n > settings.max_runs;
    if (last_iteration || over_budget) { // both named when both hold
      result.stop_reason = last_iteration && over_budget ? "iterations and budget"
                           : last_iteration              ? "iterations"
                                                         : "budget";
      break;
    }
    proposal = fit_next_proposal(parameters, it, settings);
  }
  return result;
}

GaussianMixture fit_next_proposal(const std::vector<Parameter>& parameters,
                                  const IterationResult& it, const SisSettings& settings) {
  const std::size_t n = static_cast<std::size_t>(it.parameters.rows());
  EmSettings em;
  // ≤ N/10 components (SCIENCE §8) and ≥ 10 effective samples per component: with fewer,
  // EM shrinks components onto single samples and the next proposal degenerates.
  const auto effective = static_cast<std::size_t>(it.ess_fraction * static_cast<double>(n));
  em.components =
      std::max<std::size_t>(1, std::min({settings.max_components, n / 10, effective / 10}));
  em.regularisation = settings.em_regularisation;
  GaussianMixture proposal = fit_gaussian_mixture(
      to_unit(it.parameters, lower_bounds(parameters), upper_bounds(parameters)), it.weights, em);
  for (auto& c : proposal.covariances)
    c *= settings.proposal_inflation;
  return proposal;
}

Eigen::MatrixXd draw_proposal_samples(const std::vector<Parameter>& parameters,
                                      const GaussianMixture& proposal, std::size_t n, std::size_t k,
                                      const SisSettings& settings, Eigen::VectorXd* log_q) {
  const auto d = static_cast<Eigen::Index>(parameters.size());
  std::seed_seq seq{settings.seed, static_cast<std::uint64_t>(k)};
  std::mt19937_64 engine(seq);
  const Eigen::MatrixXd unit =
      sample_in_box(proposal, n, Eigen::VectorXd::Zero(d), Eigen::VectorXd::Ones(d), engine);
  if (log_q) {
    log_q->resize(static_cast<Eigen::Index>(n));
    for (std::size_t i = 0; i < n; ++i)
      (*log_q)(static_cast<Eigen::Index>(i)) =
          log_density(proposal, unit.row(static_cast<Eigen::Index>(i)).transpose());
  }
  return from_unit(unit, lower_bounds(parameters), upper_bounds(parameters));
}

void write_iteration_outputs(const std::vector<Parameter>& parameters, const Observations& data,
                             const std::vector<IterationResult>& iterations, const fs::path& out) {
  const std::map<std::string, std::string> attributes{{"program", "granwave calibrate"}};
  const IterationResult& it = iterations.back();
  const fs::path dir = out / numbered("iter_", it.iteration, 3);
  const std::size_t d = parameters.size();
  const std::size_t kobs = data.names.size();
  {
    std::vector<Column> columns{{"sample", "1"}};
    for (const auto& p : parameters)
      columns.push_back({p.name, p.unit});
    columns.push_back({"ok", "1"});
    columns.push_back({"misfit", "1"});
    for (const auto& name : data.names)
      columns.push_back({"rms_relative_error_" + name, "1"});
    columns.push_back({"log_weight", "1"});
    columns.push_back({"weight", "1"});
    ResultsTable table(dir, "samples", columns, attributes);
    const Eigen::VectorXd lw = log_weights(it.misfits, it.sigma, it.log_correction);
    for (std::size_t i = 0; i < it.runs.size(); ++i) {
      const auto ii = static_cast<Eigen::Index>(i);
      std::vector<double> row{static_cast<double>(i)};
      for (std::size_t j = 0; j < d; ++j)
        row.push_back(it.parameters(ii, static_cast<Eigen::Index>(j)));
      row.push_back(it.runs[i].ok ? 1.0 : 0.0);
      row.push_back(it.misfits(ii));
      for (std::size_t k = 0; k < kobs; ++k) {
        double rms = std::numeric_limits<double>::quiet_NaN();
        if (it.runs[i].ok) {
          const auto kk = static_cast<Eigen::Index>(k);
          const Eigen::ArrayXd rel =
              (it.runs[i].observables.col(kk) - data.values.col(kk)).array() /
              data.values.col(kk).array();
          rms = std::sqrt(rel.square().mean());
        }
        row.push_back(rms);
      }
      row.push_back(lw(ii));
      row.push_back(it.weights(ii));
      table.append(row);
    }
    table.close();
    // Why each failed sample failed, next to samples.csv (whose columns are numbers): one line
    // `sample<TAB>reason` per sample with ok = 0, the reason on one line.
    std::string failures = "# sample\treason (samples.csv rows with ok = 0)\n";
    for (std::size_t i = 0; i < it.runs.size(); ++i) {
      if (it.runs[i].ok) continue;
      std::string reason =
          it.runs[i].reason.empty() ? std::string("no reason recorded") : it.runs[i].reason;
      for (char& c : reason)
        if (c == '\n' || c == '\r' || c == '\t') c = ' ';
      failures += std::to_string(i) + "\t" + reason + "\n";
    }
    write_text_atomic(dir / "failures.txt", failures);
  }
  {
    std::vector<Column> columns{{"sample", "1"}, {"data_point", "1"}, {data.control_name, "1"}};
    for (std::size_t k = 0; k < kobs; ++k)
      columns.push_back({data.names[k], data.units[k]});
    ResultsTable table(dir, "observables", columns, attributes);
    for (std::size_t i = 0; i < it.runs.size(); ++i) {
      const Eigen::MatrixXd& y = it.runs[i].observables;
      for (Eigen::Index t = 0; t < data.values.rows(); ++t) {
        std::vector<double> row{static_cast<double>(i), static_cast<double>(t), data.control(t)};
        for (std::size_t k = 0; k < kobs; ++k)
          row.push_back(y.rows() == data.values.rows() && y.cols() == data.values.cols()
                            ? y(t, static_cast<Eigen::Index>(k))
                            : std::numeric_limits<double>::quiet_NaN());
        table.append(row);
      }
    }
    table.close();
  }
  {
    std::vector<Column> columns{{"iteration", "1"},    {"samples", "1"},
                                {"failed", "1"},       {"sigma", "1"},
                                {"ess_fraction", "1"}, {"correction_used", "1"}};
    for (const char* what : {"mean_", "cov_", "best_", "q05_", "q95_"})
      for (const auto& p : parameters)
        columns.push_back({what + p.name, std::string(what) == "cov_" ? "1" : p.unit});
    ResultsTable table(out, "iterations", columns, attributes);
    for (const auto& r : iterations) {
      std::vector<double> row{static_cast<double>(r.iteration),
                              static_cast<double>(r.runs.size()),
                              static_cast<double>(r.failed),
                              r.sigma,
                              r.ess_fraction,
                              r.correction_used ? 1.0 : 0.0};
      for (std::size_t j = 0; j < d; ++j)
        row.push_back(r.mean(static_cast<Eigen::Index>(j)));
      for (std::size_t j = 0; j < d; ++j)
        row.push_back(r.cov(static_cast<Eigen::Index>(j)));
      for (std::size_t j = 0; j < d; ++j)
        row.push_back(r.parameters(r.best, static_cast<Eigen::Index>(j)));
      for (std::size_t j = 0; j < d; ++j)
        row.push_back(r.lower90(static_cast<Eigen::Index>(j)));
      for (std::size_t j = 0; j < d; ++j)
        row.push_back(r.upper90(static_cast<Eigen::Index>(j)));
      table.append(row);
    }
    table.close();
  }
}

} // namespace granwave::calibration
