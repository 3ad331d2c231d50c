// Rows of the verification report and the registry of checks run by `granwave verify`.
#pragma once

#include "probes/probe_state.hpp"

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace granwave::verification {

// How a row passes: compare (|simulated − reference| ≤ tolerance·|reference|), band
// (lower ≤ simulated ≤ upper), caught (the run was stopped with the expected message).
enum class CheckKind { compare, band, caught };
const char* kind_name(CheckKind kind); // "compare" | "band" | "caught" (report files)

// What a check's reference is, and so how much a passing row says.
enum class CheckClass {
  closed_form,           // (a) DEM time integration against a closed-form theory
  independent_numerical, // (b) DEM against an independent numerical reference (eigen-solve, another
                         // code)
  invariance,            // (c) a symmetry or invariance of the DEM result
  bookkeeping,           // (d) an identity between two sums of the code (belongs in unit tests)
};
const char* class_name(CheckClass check_class);   // "closed_form" | ... (report files)
const char* class_letter(CheckClass check_class); // "a" | "b" | "c" | "d"

// One compared quantity.
struct CheckRow {
  std::string name; // check name, e.g. hertz_collision
  CheckKind kind = CheckKind::compare;
  std::string quantity; // e.g. delta_max
  std::string unit;     // SI unit of simulated / reference
  double simulated = 0.0;
  double reference = 0.0;
  double rel_error = 0.0;
  double tolerance = 0.0;
  double lower = 0.0;
  double upper = 0.0;
  double wall_s = 0.0; // wall time of the run behind the row [s]
  bool pass = false;
  std::string note; // e.g. the guard's message for caught rows
  // The class and source of the row's reference. Empty source: run_checks fills both from the
  // row's Check; a row whose reference differs from its check's sets them (with_reference).
  CheckClass check_class = CheckClass::closed_form;
  std::string reference_source;
};

// Fills rel_error and pass of a compare row.
CheckRow compare_row(std::string name, std::string quantity, std::string unit, double simulated,
                     double reference, double tolerance, double wall_s);
CheckRow band_row(std::string name, std::string quantity, std::string unit, double simulated,
                  double lower, double upper, double wall_s);
CheckRow caught_row(std::string name, std::string quantity, bool caught, std::string message,
                    double wall_s);

// The row with its own reference class and source (see CheckRow::reference_source).
CheckRow with_reference(CheckRow row, CheckClass check_class, std::string reference_source);
// One row for a quantity measured at many points (modes, scales, cases): the worst of `rows`
// (a failing row first, else the largest share of its tolerance or band used), renamed to
// `quantity`, its note naming the worst point and the count. Throws on an empty list.
CheckRow worst_row(std::string name, std::string quantity, const std::vector<CheckRow>& rows);

struct CheckOptions {
  bool quick = false;               // smaller sizes / fewer Δt levels
  std::filesystem::path output_dir; // where convergence.csv and plots go (may be empty)
  // The probe analysis under test: what every probe case gets unless a test breaks it on
  // purpose (test_verification_checks: a verify run must then fail).
  probes::SpectralAnalysisSettings spectral;
  // The granwave commands (argument vector → exit code) for checks that run case files the way
  // a user does (`granwave run`, `granwave probe`); set by `granwave verify`. Unset, such a
  // check reports a failing row saying so.
  std::function<int(const std::vector<std::string>&)> run_command, probe_command;
};

// One level of a convergence study: the error of a quantity at one resolution and what that
// level cost (a point of the work–precision diagram).
struct ConvergencePoint {
  double parameter = 0.0; // the resolution parameter (Δt [s], particle count [-], ...)
  double error = 0.0;     // relative error of the quantity [-] (its magnitude enters the order)
  double wall_s = 0.0;    // [s]
  // CPU seconds of the level (all threads of the process), the minimum over `repetitions`
  // runs (time_level); 0 where a level is not timed that way [s].
  double cpu_s = 0.0;
  int repetitions = 0; // [-]
};

// The cost of one level, measured so that the work–precision diagram cannot fold back by timer
// noise: `run` is repeated 5 times, or twice if both took ≥ 2 s of CPU, and the minimum
// process CPU time of a run is kept (twice at least: a first run also pays one-off set-up, e.g.
// FFTW planning for a new record length: 4.1 s against 0.7 s for the wave study's first level) (a
// level of a few ms, timed once, scatters by more than the factor 2 between neighbouring levels on
// a loaded machine; the minimum of 5 is the run least disturbed by other processes). The issue's
// "or one run ≥ 0.1 s" was not enough: on the shared 2-core machine (load 3.5) single runs of the
// wave record-length levels (0.4–1.4 s CPU, OpenMP threads spinning for a core) came out 0.87 s at
// 4 periods and 0.67 s at 6, a fold. wall_s is the minimum wall time of the same runs.
struct LevelCost {
  double cpu_s = 0.0;  // [s]
  double wall_s = 0.0; // [s]
  int repetitions = 0; // [-]
};
LevelCost time_level(const std::function<void()>& run);

// error ∝ parameter^expected_order in the asymptotic range (2 for Δt under velocity Verlet).
struct ConvergenceStudy {
  std::string name;      // check.quantity, e.g. hertz_collision.glass.delta_max
  std::string parameter; // name and unit of the parameter, e.g. dt_s
  double expected_order = 0.0;
  std::vector<ConvergencePoint> points;
  // Least-squares slope of log|error| against log parameter [-].
  double observed_order() const;
  // Least-squares slope of log|error| against log CPU seconds [-] (0 without CPU times): the
  // work–precision order, expected_order / (the cost's order in the parameter).
  double work_precision_order() const;
  // The CPU cost grows strictly from the coarsest to the finest level (the diagram does not
  // fold back); true when the levels carry no CPU times.
  bool cost_monotone() const;
  // Least-squares slope of log CPU seconds against log parameter [-] (−1 for a Δt study whose
  // cost is the step count; flatter where a fixed set-up cost dominates the coarse levels).
  double cost_order() const;
};

struct CheckResult {
  std::vector<CheckRow> rows;
  std::vector<ConvergenceStudy> studies;
};

struct Check {
  std::string name;
  std::string description;
  std::function<CheckResult(const CheckOptions&)> run;
  CheckClass check_class = CheckClass::bookkeeping;
  // Where the reference comes from and why the code under test did not produce it, e.g.
  // "Hertz (1882) closed form via Johnson (1985) eq. 11.24; no granwave code involved".
  std::string reference_source;
};

// Every check, in report order.
const std::vector<Check>& all_checks();

// A check as run: its name, class and reference source (Report::checks).
struct CheckSummary {
  std::string name;
  CheckClass check_class = CheckClass::closed_form;
  std::string reference_source;
};

// Checks (by their declared class) and rows (by their own class) per class, in the order a–d.
struct ClassCount {
  CheckClass check_class;
  int checks = 0, rows = 0;
};

struct Report {
  std::string git;
  std::string mode; // quick | full
  int threads = 1;
  double wall_s = 0.0;
  std::vector<CheckSummary> checks; // the checks run, in report order
  std::vector<CheckRow> rows;
  std::vector<ConvergenceStudy> studies;
  bool all_pass() const;
  std::vector<ClassCount> class_counts() const; // all four classes, zeros included
};

// Runs the checks whose name equals `only` (all when empty), printing one line per row.
Report run_checks(const CheckOptions& options, const std::string& only);
// {"git", "mode", "threads", "wall_s", "all_pass", "classes": [...], "checks": [...],
// "rows": [...], "convergence": [...]},
// written atomically (temporary file and rename).
void write_report_json(const std::filesystem::path& file, const Report& report);
// The same content as a Markdown document: summary per check, convergence orders, every row.
void write_report_markdown(const std::filesystem::path& file, const Report& report);
// Columns study, parameter, parameter_value, rel_error, wall_s, cpu_s, repetitions,
// expected_order, observed_order, work_precision_order (one line per level), written atomically.
void write_convergence_csv(const std::filesystem::path& file, const Report& report);
// Summary table per check, then the convergence studies (observed next to expected order).
void print_summary(const Report& report);

} // namespace granwave::verification
