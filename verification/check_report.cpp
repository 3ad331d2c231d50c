// Verification report: row constructors, the registry of checks, the console table, the JSON
// and Markdown reports and convergence.csv (hand-written, %.17g numbers, NaN/inf → null, each
// written via <file>.tmp + rename).
#include "verification/check_report.hpp"

#include "granwave_version.hpp"
#include "src/results_writer.hpp"
#include "verification/chain_checks.hpp"
#include "verification/collision_checks.hpp"
#include "verification/emt_checks.hpp"
#include "verification/extreme_checks.hpp"
#include "verification/impact_checks.hpp"
#include "verification/lattice_case_checks.hpp"
#include "verification/lattice_checks.hpp"
#include "verification/partial_slip.hpp"
#include "verification/time_step_checks.hpp"
#include "verification/wave_checks.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <omp.h>
#include <sstream>
#include <stdexcept>
#include <time.h>

namespace granwave::verification {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

std::string format(const char* fmt, double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, fmt, v);
  return buffer;
}

std::string json_number(double v) {
  return std::isfinite(v) ? format("%.17g", v) : "null";
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    switch (ch) {
    case '"':
      out += "\\\"";
      break;
    case '\\':
      out += "\\\\";
      break;
    case '\n':
      out += "\\n";
      break;
    case '\r':
      out += "\\r";
      break;
    case '\t':
      out += "\\t";
      break;
    case '\b':
      out += "\\b";
      break;
    case '\f':
      out += "\\f";
      break;
    default:
      if (c < 0x20) {
        char buffer[8];
        std::snprintf(buffer, sizeof buffer, "\\u%04x", c);
        out += buffer;
      } else {
        out += ch; // UTF-8 bytes pass through unchanged
      }
    }
  }
  return out + "\"";
}

std::string reference_text(const CheckRow& r) {
  if (r.kind == CheckKind::band) {
    // snprintf rather than "[" + std::string: GCC 12 -Wrestrict false positive (PR 105651).
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "[%.4g, %.4g]", r.lower, r.upper);
    return buffer;
  }
  if (r.kind == CheckKind::caught) return "caught";
  return format("%.7e", r.reference);
}

void print_header() {
  std::printf("%-22s %2s %-26s %-8s %15s %24s %10s %9s %8s  %s\n", "check", "cl", "quantity",
              "unit", "simulated", "reference", "rel_error", "tolerance", "wall_s", "result");
}

void print_row(const CheckRow& r) {
  const std::string rel = std::isfinite(r.rel_error) ? format("%.2e", r.rel_error) : "-";
  const std::string tol = (r.kind == CheckKind::compare && std::isfinite(r.tolerance))
                              ? format("%.1e", r.tolerance)
                              : "-";
  std::printf("%-22s %2s %-26s %-8s %15.8e %24s %10s %9s %8.3f  %s\n", r.name.c_str(),
              class_letter(r.check_class), r.quantity.c_str(), r.unit.c_str(), r.simulated,
              reference_text(r).c_str(), rel.c_str(), tol.c_str(), r.wall_s,
              r.pass ? "PASS" : "FAIL");
  if (!r.pass && !r.note.empty()) std::printf("    note: %s\n", r.note.c_str());
  std::fflush(stdout);
}

} // namespace

const char* kind_name(CheckKind kind) {
  switch (kind) {
  case CheckKind::compare:
    return "compare";
  case CheckKind::band:
    return "band";
  case CheckKind::caught:
    return "caught";
  }
  return "compare";
}

CheckRow compare_row(std::string name, std::string quantity, std::string unit, double simulated,
                     double reference, double tolerance, double wall_s) {
  CheckRow r;
  r.name = std::move(name);
  r.kind = CheckKind::compare;
  r.quantity = std::move(quantity);
  r.unit = std::move(unit);
  r.simulated = simulated;
  r.reference = reference;
  r.tolerance = tolerance;
  r.lower = nan;
  r.upper = nan;
  r.wall_s = wall_s;
  const double difference = std::abs(simulated - reference);
  // A zero reference makes the relative error meaningless: the tolerance is then absolute.
  r.rel_error = reference != 0.0 ? difference / std::abs(reference) : difference;
  r.pass = std::isfinite(simulated) && std::isfinite(r.rel_error) && r.rel_error <= tolerance;
  return r;
}

CheckRow band_row(std::string name, std::string quantity, std::string unit, double simulated,
                  double lower, double upper, double wall_s) {
  CheckRow r;
  r.name = std::move(name);
  r.kind = CheckKind::band;
  r.quantity = std::move(quantity);
  r.unit = std::move(unit);
  r.simulated = simulated;
  r.reference = nan;
  r.rel_error = nan;
  r.tolerance = nan;
  r.lower = lower;
  r.upper = upper;
  r.wall_s = wall_s;
  r.pass = simulated >= lower && simulated <= upper; // false for NaN
  return r;
}

CheckRow caught_row(std::string name, std::string quantity, bool caught, std::string message,
                    double wall_s) {
  CheckRow r;
  r.name = std::move(name);
  r.kind = CheckKind::caught;
  r.quantity = std::move(quantity);
  r.unit.assign(1, '-'); // not operator=(const char*): GCC 12 -Wrestrict false positive
  r.simulated = caught ? 1.0 : 0.0;
  r.reference = 1.0;
  r.rel_error = caught ? 0.0 : 1.0;
  r.tolerance = 0.0;
  r.lower = nan;
  r.upper = nan;
  r.wall_s = wall_s;
  r.pass = caught;
  r.note = std::move(message);
  return r;
}

namespace {
// A check that has rows only.
std::function<CheckResult(const CheckOptions&)>
rows_only(std::vector<CheckRow> (*check)(const CheckOptions&)) {
  return [check](const CheckOptions& o) { return CheckResult{check(o), {}}; };
}
} // namespace

double ConvergenceStudy::observed_order() const {
  double sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0;
  for (const ConvergencePoint& p : points) {
    const double x = std::log(p.parameter);
    const double y = std::log(std::abs(p.error));
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  const double n = static_cast<double>(points.size());
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

namespace {

// Slope of log|y| against log x by least squares over the points with x > 0 [-].
double log_log_slope(const std::vector<std::pair<double, double>>& xy) {
  double sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0, n = 0.0;
  for (const auto& [xv, yv] : xy) {
    if (!(xv > 0.0) || yv == 0.0) continue;
    const double x = std::log(xv), y = std::log(std::abs(yv));
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
    n += 1.0;
  }
  return n < 2.0 ? 0.0 : (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

} // namespace

LevelCost time_level(const std::function<void()>& run) {
  LevelCost cost{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                 0};
  while (cost.repetitions < 5) {
    const double cpu0 = process_cpu_seconds();
    const auto wall0 = std::chrono::steady_clock::now();
    run();
    const double cpu = process_cpu_seconds() - cpu0;
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    cost.cpu_s = std::min(cost.cpu_s, cpu);
    cost.wall_s = std::min(cost.wall_s, wall);
    ++cost.repetitions;
    if (cost.repetitions == 2 && cost.cpu_s >= 2.0) break;
  }
  return cost;
}

double ConvergenceStudy::work_precision_order() const {
  std::vector<std::pair<double, double>> xy;
  for (const ConvergencePoint& p : points)
    xy.emplace_back(p.cpu_s, p.error);
  return log_log_slope(xy);
}

double ConvergenceStudy::cost_order() const {
  std::vector<std::pair<double, double>> xy;
  for (const ConvergencePoint& p : points)
    if (p.cpu_s > 0.0) xy.emplace_back(p.parameter, p.cpu_s);
  return log_log_slope(xy);
}

bool ConvergenceStudy::cost_monotone() const {
  // Levels in any order: sort by cost direction of the parameter (finer = more expensive).
  std::vector<ConvergencePoint> sorted = points;
  if (sorted.size() < 2 || sorted.front().cpu_s <= 0.0) return true;
  std::sort(sorted.begin(), sorted.end(), [](const ConvergencePoint& a, const ConvergencePoint& b) {
    return a.parameter < b.parameter;
  });
  const bool rising = cost_order() > 0.0;
  for (std::size_t k = 1; k < sorted.size(); ++k)
    if (rising ? !(sorted[k].cpu_s > sorted[k - 1].cpu_s)
               : !(sorted[k].cpu_s < sorted[k - 1].cpu_s))
      return false;
  return true;
}

const char* class_name(CheckClass check_class) {
  switch (check_class) {
  case CheckClass::closed_form:
    return "closed_form";
  case CheckClass::independent_numerical:
    return "independent_numerical";
  case CheckClass::invariance:
    return "invariance";
  case CheckClass::bookkeeping:
    return "bookkeeping";
  }
  return "unknown";
}

const char* class_letter(CheckClass check_class) {
  switch (check_class) {
  case CheckClass::closed_form:
    return "a";
  case CheckClass::independent_numerical:
    return "b";
  case CheckClass::invariance:
    return "c";
  case CheckClass::bookkeeping:
    return "d";
  }
  return "?";
}

CheckRow with_reference(CheckRow row, CheckClass check_class, std::string reference_source) {
  row.check_class = check_class;
  row.reference_source = std::move(reference_source);
  return row;
}

namespace {
// The share of its tolerance (compare) or of its half band (band) a passing row uses [-];
// a failing row counts as infinite.
double tolerance_used(const CheckRow& r) {
  if (!r.pass) return std::numeric_limits<double>::infinity();
  if (r.kind == CheckKind::compare) return r.tolerance > 0.0 ? r.rel_error / r.tolerance : 0.0;
  if (r.kind == CheckKind::band) {
    if (!std::isfinite(r.upper)) return r.lower / r.simulated; // one-sided: how close to lower
    const double half = 0.5 * (r.upper - r.lower);
    return half > 0.0 ? 1.0 - std::min(r.simulated - r.lower, r.upper - r.simulated) / half : 0.0;
  }
  return 0.0;
}
} // namespace

CheckRow worst_row(std::string name, std::string quantity, const std::vector<CheckRow>& rows) {
  if (rows.empty()) throw std::invalid_argument("worst_row: no rows for " + quantity);
  const auto worst = std::max_element(rows.begin(), rows.end(), [](const auto& a, const auto& b) {
    return tolerance_used(a) < tolerance_used(b);
  });
  CheckRow r = *worst;
  double wall = 0.0;
  for (const CheckRow& x : rows)
    wall = std::max(wall, x.wall_s);
  r.wall_s = wall;
  r.note = "worst of " + std::to_string(rows.size()) + ": " + worst->quantity +
           (worst->note.empty() ? "" : " (" + worst->note + ")");
  r.name = std::move(name);
  r.quantity = std::move(quantity);
  return r;
}

const std::vector<Check>& all_checks() {
  static const std::vector<Check> checks = {
      {"hertz_collision",
       "binary Hertz impact (Chung-Ooi test 1, glass and limestone): delta_max, F_max, t_c, e, "
       "dt^2 convergence",
       hertz_collision_check, CheckClass::closed_form,
       "Hertz (1882) closed forms of delta_max, F_max, t_c for a binary impact (Johnson 1985 "
       "§11.4, verification/references.cpp); e = 1 of an elastic impact: written from the "
       "material and impact speed, no granwave code involved"},
      {"oblique_gross_sliding",
       "oblique Hertz-Mindlin impacts in gross sliding (two spheres, sphere-wall) vs rigid-body "
       "impulse results",
       rows_only(oblique_gross_sliding_check), CheckClass::closed_form,
       "rigid-body impulse theory of a sliding impact (Maw, Barber & Fawcett 1976; Chung & Ooi "
       "2011 gross-sliding results): closed forms of the initial velocities and mu"},
      {"restitution",
       "Chung-Ooi test 3: binary Hertz impacts (alumina; cast iron in full) with the restitution "
       "damping part at e = 0.2..0.95: measured -v'_n/v_n vs the requested e; dt convergence",
       restitution_check, CheckClass::closed_form,
       "the requested e, exact for the damped Hertz law by the closed-form e(alpha) of Antypov & "
       "Elliott (2011, EPL 94, 50004) for the Tsuji et al. (1992) form; the DEM integration is the "
       "code under test, the map is also checked by an RK4 integration in verification/"},
      {"sphere_wall",
       "Chung-Ooi test 2: sphere on a rigid plane (the core's kinematic wall, R* = R, m* = m; "
       "aluminium and magnesium alloys): delta_max, F_max, t_c, e; damped e = 0.5; dt^2 "
       "convergence",
       sphere_wall_check, CheckClass::closed_form,
       "Hertz (1882) impact closed forms with R* = R, m* = m, E* = E/(1 - nu^2) "
       "(verification_formulas §3; "
       "Johnson 1985 §11.4), computed in verification/references.cpp; e = 1 for an elastic impact"},
      {"partial_slip",
       "Chung-Ooi tests 4, 6, 8 in partial slip (elastic): beta = -u_c'/u_c of Hertz-Mindlin "
       "impacts on the rigid wall and between unequal spheres vs Mindlin-Deresiewicz (10 %)",
       partial_slip_check, CheckClass::independent_numerical,
       "Mindlin-Deresiewicz partial slip with local Coulomb friction (the problem of Maw, Barber & "
       "Fawcett 1976) solved by the method of dimensionality reduction (Popov & Hess 2015), "
       "integrated in verification/partial_slip.cpp without src/"},
      {"chain_mode_projection",
       "seeded closed-form modes of a bonded 16-sphere ring (longitudinal, transverse-rotational "
       "pair, twisting): Verlet-corrected omega vs the chain dispersion; uncorrected omega vs dt",
       chain_mode_projection_check, CheckClass::closed_form,
       "closed-form 1D chain dispersion (verification_formulas §1a, §1b: textbook monatomic chain; "
       "the 2x2 transverse-rotational Bloch block) and the Verlet dispersion (2/dt) asin(omega "
       "dt/2)"},
      {"energy_conservation",
       "undamped frictionless Hertz packing: total energy bounded at 0.05 x critical dt, O(dt^2)",
       energy_conservation_check, CheckClass::invariance,
       "conservation of the total energy of an undamped frictionless Hamiltonian system and the "
       "dt^2 error order of velocity Verlet; no reference value"},
      {"stability_guard",
       "1D Hertz chain: 2/omega_max estimators exact, guarded runs (Δt pre-check off) at 1.01 x "
       "stopped at step s > 0, 0.99 x completed; packing: unguarded growth at 1.5 x, 0.5 x bounded",
       rows_only(stability_guard_check), CheckClass::closed_form,
       "2/omega_max = sqrt(m/k) of the periodic 1D chain (closed-form eigenvalues 4k/m sin^2) and "
       "the velocity-Verlet stability limit omega dt = 2 (linear stability of the recurrence)"},
      {"stability_past_limit",
       "guarded runs of the real integrator at 1.01 x and 1.5 x the critical step with the Δt "
       "pre-check off (bonded FCC lattice with rotations; bidisperse 1:5 Hertz-Mindlin packing "
       "with rotations): the energy criterion stops at step s > 0, all values finite",
       rows_only(stability_past_limit_check), CheckClass::independent_numerical,
       "2/omega_max of a dense eigen-solve (Eigen) of the stiffness assembled from closed-form "
       "springs of the overlaps, not from the core's per-contact stiffnesses "
       "(verification/time_step_checks.cpp)"},
      {"time_step_threshold",
       "stability threshold measured by bisection on dt (energy x10 within 1e4 steps from a "
       "1e-3 mean-overlap perturbation) on binary crystals of size ratio 1:2, 1:5, 1:10 and a "
       "zero-overlap bonded FCC crystal: estimate / measured in [0.9, 1.0]",
       time_step_threshold_check, CheckClass::independent_numerical,
       "the threshold measured by running the integrator (bisection), independent of the "
       "estimators under test; cross-checked against a dense eigen-solve of closed-form springs"},
      {"lattice_mode_projection",
       "seeded Bloch eigenmodes of periodic FCC (k_n; k_n, k_t, k_r, k_tw) and SC crystals with "
       "linear springs at overlap 1e-6 R and bonded at zero overlap: Verlet-corrected omega vs "
       "the 6x6 Bloch matrix (worst mode per crystal)",
       rows_only(lattice_mode_projection_check), CheckClass::independent_numerical,
       "6x6 Bloch dynamical matrix eigen-solved with Eigen (verification/lattice.cpp) from the "
       "crystal spec's spring constants, lever R - delta0/2 and pre-force k_n delta0, not from "
       "the core's contacts"},
      {"lattice_stability",
       "FCC crystals with rotations (linear springs with rolling and twisting; Hertz-Mindlin): "
       "dt = 0.99 / 1.01 x 2/omega_max (Bloch eigen-solve): bounded / stopped by the guard's "
       "energy criterion at step s > 0 (Δt pre-check off)",
       rows_only(lattice_stability_check), CheckClass::independent_numerical,
       "2/omega_max from the Bloch eigen-solve of the crystal's spec springs "
       "(verification/lattice.cpp)"},
      {"lattice_spectrum",
       "impulse on periodic Hertz-Mindlin crystal columns (FCC [001], [110]; SC [001]): FFT + "
       "Lorentzian ridge of S(k, omega) vs the Bloch branches within one bin; record-length and "
       "held-column-length convergence",
       lattice_spectrum_check, CheckClass::independent_numerical,
       "Bloch branches of the eigen-solve (verification/lattice.cpp) with closed-form "
       "Hertz-Mindlin springs k_n = 2E*a, k_t = 8G*a, F0 of the column's overlap"},
      {"lattice_cases",
       "the lattice case files (cases/verification/lattices/) through granwave run and granwave "
       "probe: dispersion tables vs the Bloch reference from the case's material (0.1 bin or "
       "1e-3), mode projection on the probe column; quick: SC [001], BCC [110], FCC [111]",
       lattice_cases_check, CheckClass::independent_numerical,
       "Bloch branches built from the case file's material with the closed-form Hertz-Mindlin "
       "stiffnesses (verification/lattice_reference.cpp)"},
      {"fcc_elastic_constants",
       "static probes on a Hertz-Mindlin FCC crystal: relaxed C11, C12, C44 vs the closed forms "
       "(9P pre-stress bound) and vs the contact sums with pre-stress",
       rows_only(fcc_elastic_constants_check), CheckClass::closed_form,
       "closed-form FCC elastic constants of central + tangential springs (verification/"
       "lattice.cpp) with closed-form Hertz-Mindlin springs of the overlap"},
      {"time_of_flight",
       "cosine P and S pulses along [001] in a held 162-plane Hertz-Mindlin FCC bar: "
       "peak-to-peak c_L, c_T vs the Bloch long-wavelength speeds (1 %)",
       rows_only(time_of_flight_check), CheckClass::independent_numerical,
       "long-wavelength speeds of the Bloch eigen-solve with closed-form Hertz-Mindlin springs "
       "(verification/lattice.cpp)"},
      {"emt_packings",
       "random isotropic Hertz-Mindlin packings at 0.1, 1, 10 MPa: affine moduli from the core vs "
       "contact sums with pre-stress terms, Born term (delta/R), relaxed K, G vs Walton EMT, "
       "pressure exponent",
       emt_packing_check, CheckClass::independent_numerical,
       "affine moduli as contact sums derived in verification/affine_moduli.md (evaluated from "
       "the packing geometry and closed-form Hertz-Mindlin springs); Walton (1987) EMT for the "
       "relaxed moduli and the 1/3 pressure exponent"},
      {"scale_invariance",
       "oblique Hertz-Mindlin impact in partial slip at E = 1e6..1e12 Pa, R = 1 um..10 mm: the "
       "same dimensionless results (worst scale per quantity)",
       rows_only(scale_invariance_check), CheckClass::invariance,
       "dimensional analysis: Hertz-Mindlin results depend only on dimensionless groups; the "
       "reference is the same run at E = 1e9 Pa, R = 1 mm"},
      {"extreme_contacts",
       "size ratio 1:10 (head-on and gross sliding), friction angle 0 and 1.5 rad, overlap of "
       "10 % of the radius against Hertz and rigid-body theory",
       rows_only(extreme_contacts_check), CheckClass::closed_form,
       "Hertz closed forms (Johnson 1985 §11.4) and rigid-body impulse theory at extreme size "
       "ratio, friction and overlap"},
      {"unstable_lattice",
       "frictionless simple cubic crystal: Bloch screen stops it (omega^2 < 0), DEM growth rate "
       "of the unstable mode vs theory",
       rows_only(unstable_lattice_check), CheckClass::independent_numerical,
       "growth rate sqrt(-omega^2) of the unstable mode from the Bloch eigen-solve and its "
       "closed form -8F0/(r m) (verification/lattice.cpp)"},
  };
  return checks;
}

std::vector<ClassCount> Report::class_counts() const {
  std::vector<ClassCount> out;
  for (const CheckClass k : {CheckClass::closed_form, CheckClass::independent_numerical,
                             CheckClass::invariance, CheckClass::bookkeeping}) {
    ClassCount n{k};
    for (const CheckSummary& c : checks)
      n.checks += c.check_class == k;
    for (const CheckRow& r : rows)
      n.rows += r.check_class == k;
    out.push_back(n);
  }
  return out;
}

bool Report::all_pass() const {
  for (const CheckRow& r : rows)
    if (!r.pass) return false;
  return !rows.empty();
}

Report run_checks(const CheckOptions& options, const std::string& only) {
  const auto& checks = all_checks();
  if (!only.empty()) {
    bool known = false;
    std::string names;
    for (const Check& c : checks) {
      known = known || c.name == only;
      names += (names.empty() ? "" : ", ") + c.name;
    }
    if (!known) throw std::invalid_argument("unknown check '" + only + "' (valid: " + names + ")");
  }
  Report report;
  report.git = git_hash;
  report.mode = options.quick ? "quick" : "full";
  report.threads = omp_get_max_threads();
  const auto start = std::chrono::steady_clock::now();
  print_header();
  for (const Check& c : checks) {
    if (!only.empty() && c.name != only) continue;
    const auto check_start = std::chrono::steady_clock::now();
    CheckResult result;
    try {
      result = c.run(options);
    } catch (const std::exception& e) {
      // A check that throws fails visibly instead of taking the whole report down.
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - check_start).count();
      result.rows.push_back(caught_row(c.name, "unexpected_exception", false, e.what(), wall));
    }
    for (CheckRow& r : result.rows) {
      if (r.reference_source.empty()) {
        r.check_class = c.check_class;
        r.reference_source = c.reference_source;
      }
      print_row(r);
      report.rows.push_back(r);
    }
    report.checks.push_back({c.name, c.check_class, c.reference_source});
    for (ConvergenceStudy& study : result.studies)
      report.studies.push_back(std::move(study));
  }
  report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

void write_report_json(const std::filesystem::path& file, const Report& report) {
  std::ostringstream o;
  o << "{\n  \"git\": " << json_string(report.git) << ",\n  \"mode\": " << json_string(report.mode)
    << ",\n  \"threads\": " << report.threads << ",\n  \"wall_s\": " << json_number(report.wall_s)
    << ",\n  \"all_pass\": " << (report.all_pass() ? "true" : "false") << ",\n  \"classes\": [";
  const std::vector<ClassCount> classes = report.class_counts();
  for (std::size_t k = 0; k < classes.size(); ++k)
    o << (k ? ",\n    " : "\n    ")
      << "{\"class\": " << json_string(class_name(classes[k].check_class))
      << ", \"letter\": " << json_string(class_letter(classes[k].check_class))
      << ", \"checks\": " << classes[k].checks << ", \"rows\": " << classes[k].rows << "}";
  o << "\n  ],\n  \"checks\": [";
  for (std::size_t k = 0; k < report.checks.size(); ++k)
    o << (k ? ",\n    " : "\n    ") << "{\"name\": " << json_string(report.checks[k].name)
      << ", \"class\": " << json_string(class_name(report.checks[k].check_class))
      << ", \"reference_source\": " << json_string(report.checks[k].reference_source) << "}";
  o << (report.checks.empty() ? "]" : "\n  ]") << ",\n  \"rows\": [";
  for (std::size_t k = 0; k < report.rows.size(); ++k) {
    const CheckRow& r = report.rows[k];
    o << (k ? ",\n    " : "\n    ") << "{\"name\": " << json_string(r.name)
      << ", \"kind\": " << json_string(kind_name(r.kind))
      << ", \"quantity\": " << json_string(r.quantity) << ", \"unit\": " << json_string(r.unit)
      << ", \"simulated\": " << json_number(r.simulated)
      << ", \"reference\": " << json_number(r.reference)
      << ", \"rel_error\": " << json_number(r.rel_error)
      << ", \"tolerance\": " << json_number(r.tolerance) << ", \"lower\": " << json_number(r.lower)
      << ", \"upper\": " << json_number(r.upper) << ", \"wall_s\": " << json_number(r.wall_s)
      << ", \"pass\": " << (r.pass ? "true" : "false") << ", \"note\": " << json_string(r.note)
      << ", \"class\": " << json_string(class_name(r.check_class))
      << ", \"reference_source\": " << json_string(r.reference_source) << "}";
  }
  o << (report.rows.empty() ? "]" : "\n  ]") << ",\n  \"convergence\": [";
  for (std::size_t k = 0; k < report.studies.size(); ++k) {
    const ConvergenceStudy& c = report.studies[k];
    o << (k ? ",\n    " : "\n    ") << "{\"study\": " << json_string(c.name)
      << ", \"parameter\": " << json_string(c.parameter)
      << ", \"expected_order\": " << json_number(c.expected_order)
      << ", \"observed_order\": " << json_number(c.observed_order())
      << ", \"cost_order\": " << json_number(c.cost_order())
      << ", \"work_precision_order\": " << json_number(c.work_precision_order())
      << ", \"cost_monotone\": " << (c.cost_monotone() ? "true" : "false") << ", \"points\": [";
    for (std::size_t q = 0; q < c.points.size(); ++q)
      o << (q ? ", " : "") << "{\"parameter_value\": " << json_number(c.points[q].parameter)
        << ", \"rel_error\": " << json_number(c.points[q].error)
        << ", \"wall_s\": " << json_number(c.points[q].wall_s)
        << ", \"cpu_s\": " << json_number(c.points[q].cpu_s)
        << ", \"repetitions\": " << c.points[q].repetitions << "}";
    o << "]}";
  }
  o << (report.studies.empty() ? "]\n}\n" : "\n  ]\n}\n");
  write_text_atomic(file, o.str());
}

void write_convergence_csv(const std::filesystem::path& file, const Report& report) {
  std::string text = "study,parameter,parameter_value,rel_error,wall_s,cpu_s,repetitions,"
                     "expected_order,observed_order,cost_order,work_precision_order\n";
  char line[640];
  for (const ConvergenceStudy& c : report.studies)
    for (const ConvergencePoint& p : c.points) {
      std::snprintf(line, sizeof line, "%s,%s,%.17g,%.17g,%.17g,%.17g,%d,%.17g,%.17g,%.17g,%.17g\n",
                    c.name.c_str(), c.parameter.c_str(), p.parameter, p.error, p.wall_s, p.cpu_s,
                    p.repetitions, c.expected_order, c.observed_order(), c.cost_order(),
                    c.work_precision_order());
      text += line;
    }
  write_text_atomic(file, text);
}

namespace {

struct CheckCounts {
  int rows = 0, passed = 0;
  double wall_s = 0.0; // longest run behind a row of the check [s]
};

// Per-check counts in report order.
std::vector<std::pair<std::string, CheckCounts>> counts_by_check(const Report& report) {
  std::vector<std::pair<std::string, CheckCounts>> out;
  for (const CheckRow& r : report.rows) {
    auto it =
        std::find_if(out.begin(), out.end(), [&](const auto& e) { return e.first == r.name; });
    if (it == out.end()) it = out.insert(out.end(), {r.name, CheckCounts{}});
    ++it->second.rows;
    it->second.passed += r.pass;
    // Rows of one run share its wall time, so the per-check figure is the longest run.
    it->second.wall_s = std::max(it->second.wall_s, r.wall_s);
  }
  return out;
}

} // namespace

void write_report_markdown(const std::filesystem::path& file, const Report& report) {
  std::ostringstream o;
  char line[512];
  o << "# granwave verification report\n\n";
  std::snprintf(line, sizeof line,
                "%s mode, %d threads, git %s, wall time %.1f s: **%s** (%zu rows)\n\n",
                report.mode.c_str(), report.threads, report.git.c_str(), report.wall_s,
                report.all_pass() ? "all rows pass" : "some rows FAIL", report.rows.size());
  o << line;
  o << "## Classes\n\n(a) DEM time integration against a closed-form theory, (b) against an "
       "independent numerical reference, (c) an invariance, (d) a bookkeeping identity (ctest "
       "unit tests, not here)\n\n| class | checks | rows |\n|---|---|---|\n";
  for (const ClassCount& n : report.class_counts()) {
    std::snprintf(line, sizeof line, "| (%s) %s | %d | %d |\n", class_letter(n.check_class),
                  class_name(n.check_class), n.checks, n.rows);
    o << line;
  }
  o << "\n## Summary\n\n| check | class | rows | pass | fail | longest run [s] | result | "
       "reference source |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& [name, c] : counts_by_check(report)) {
    const auto info = std::find_if(report.checks.begin(), report.checks.end(),
                                   [&](const CheckSummary& k) { return k.name == name; });
    std::string source = info == report.checks.end() ? "" : info->reference_source;
    std::replace(source.begin(), source.end(), '|', '/');
    std::snprintf(line, sizeof line, "| %s | %s | %d | %d | %d | %.3f | %s | ", name.c_str(),
                  info == report.checks.end() ? "?" : class_letter(info->check_class), c.rows,
                  c.passed, c.rows - c.passed, c.wall_s, c.passed == c.rows ? "PASS" : "FAIL");
    o << line << source << " |\n";
  }
  if (!report.studies.empty()) {
    o << "\n## Convergence and work–precision (error ∝ parameter^order ∝ CPU^wp; data in "
         "convergence.csv, plot convergence.png)\n\n"
         "Each level's CPU time is the minimum over its repetitions (5, or 2 runs of ≥ 2 s). "
         "Expected work–precision order = expected order / measured cost order.\n\n"
         "| study | parameter | levels | expected order | observed order | cost order | "
         "expected wp order | observed wp order | cost monotone | smallest error | its CPU "
         "[s] |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const ConvergenceStudy& c : report.studies) {
      const auto best = std::min_element(c.points.begin(), c.points.end(), [](auto& a, auto& b) {
        return std::abs(a.error) < std::abs(b.error);
      });
      const double cost = c.cost_order();
      std::snprintf(line, sizeof line,
                    "| %s | %s | %zu | %.2f | %.3f | %.3f | %.2f | %.3f | %s | %.2e | %.3g |\n",
                    c.name.c_str(), c.parameter.c_str(), c.points.size(), c.expected_order,
                    c.observed_order(), cost, cost != 0.0 ? c.expected_order / cost : 0.0,
                    c.work_precision_order(), c.cost_monotone() ? "yes" : "NO",
                    best == c.points.end() ? 0.0 : std::abs(best->error),
                    best == c.points.end() ? 0.0 : best->cpu_s);
      o << line;
    }
  }
  o << "\n## Rows\n\n| check | class | quantity | unit | simulated | reference | rel. error | "
       "tolerance | wall [s] | result | note | reference source |\n"
       "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const CheckRow& r : report.rows) {
    const std::string rel = std::isfinite(r.rel_error) ? format("%.2e", r.rel_error) : "-";
    const std::string tol = (r.kind == CheckKind::compare && std::isfinite(r.tolerance))
                                ? format("%.1e", r.tolerance)
                                : "-";
    std::string note = r.note;
    std::replace(note.begin(), note.end(), '|', '/');
    std::replace(note.begin(), note.end(), '\n', ' ');
    std::string source = r.reference_source;
    std::replace(source.begin(), source.end(), '|', '/');
    o << "| " << r.name << " | " << class_letter(r.check_class) << " | " << r.quantity << " | "
      << r.unit << " | " << format("%.8e", r.simulated) << " | " << reference_text(r) << " | "
      << rel << " | " << tol << " | " << format("%.3f", r.wall_s) << " | "
      << (r.pass ? "PASS" : "FAIL") << " | " << note << " | " << source << " |\n";
  }
  write_text_atomic(file, o.str());
}

void print_summary(const Report& report) {
  int rows = 0, passed = 0;
  std::printf("\nverification summary (%s mode, %d threads, git %s)\n", report.mode.c_str(),
              report.threads, report.git.c_str());
  std::printf("%-24s %5s %6s %6s %6s %14s  %-6s %s\n", "check", "class", "rows", "pass", "fail",
              "max_run_wall_s", "result", "reference source");
  for (const auto& [name, c] : counts_by_check(report)) {
    rows += c.rows;
    passed += c.passed;
    const auto info = std::find_if(report.checks.begin(), report.checks.end(),
                                   [&](const CheckSummary& k) { return k.name == name; });
    std::printf("%-24s %5s %6d %6d %6d %14.3f  %-6s %s\n", name.c_str(),
                info == report.checks.end() ? "?" : class_letter(info->check_class), c.rows,
                c.passed, c.rows - c.passed, c.wall_s, c.passed == c.rows ? "PASS" : "FAIL",
                info == report.checks.end() ? "" : info->reference_source.c_str());
  }
  std::printf("%-24s %5s %6d %6d %6d %14.3f  %s\n", "total (wall_s)", "", rows, passed,
              rows - passed, report.wall_s, report.all_pass() ? "PASS" : "FAIL");
  std::printf("\nper class: checks (declared class) / rows (each row's reference)\n");
  for (const ClassCount& n : report.class_counts())
    std::printf("  (%s) %-22s %3d checks %5d rows\n", class_letter(n.check_class),
                class_name(n.check_class), n.checks, n.rows);
  if (!report.studies.empty()) {
    std::printf("\nconvergence and work-precision (error ∝ parameter^order ∝ cpu^wp; expected "
                "wp = expected / cost order)\n%-48s %-16s %6s %9s %9s %7s %8s %8s %9s %12s\n",
                "study", "parameter", "levels", "expected", "observed", "cost", "exp_wp", "obs_wp",
                "monotone", "total_cpu_s");
    for (const ConvergenceStudy& c : report.studies) {
      double cpu = 0.0;
      for (const ConvergencePoint& p : c.points)
        cpu += p.cpu_s * p.repetitions;
      const double cost = c.cost_order();
      std::printf("%-48s %-16s %6zu %9.2f %9.3f %7.3f %8.2f %8.3f %9s %12.3f\n", c.name.c_str(),
                  c.parameter.c_str(), c.points.size(), c.expected_order, c.observed_order(), cost,
                  cost != 0.0 ? c.expected_order / cost : 0.0, c.work_precision_order(),
                  c.cost_monotone() ? "yes" : "NO", cpu);
    }
  }
  std::fflush(stdout);
}

} // namespace granwave::verification
