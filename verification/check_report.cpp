// Verification report: row constructors, the registry of checks, the console table and the
// JSON report (hand-written, %.17g numbers, NaN/inf → null, written via <file>.tmp + rename).
#include "verification/check_report.hpp"

#include "granwave_version.hpp"
#include "verification/collision_checks.hpp"
#include "verification/emt_checks.hpp"
#include "verification/lattice_checks.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <omp.h>
#include <sstream>
#include <stdexcept>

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
  if (r.kind == "band") {
    // snprintf rather than "[" + std::string: GCC 12 -Wrestrict false positive (PR 105651).
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "[%.4g, %.4g]", r.lower, r.upper);
    return buffer;
  }
  if (r.kind == "caught") return "caught";
  return format("%.7e", r.reference);
}

void print_header() {
  std::printf("%-22s %-26s %-8s %15s %24s %10s %9s %8s  %s\n", "check", "quantity", "unit",
              "simulated", "reference", "rel_error", "tolerance", "wall_s", "result");
}

void print_row(const CheckRow& r) {
  const std::string rel = std::isfinite(r.rel_error) ? format("%.2e", r.rel_error) : "-";
  const std::string tol =
      (r.kind == "compare" && std::isfinite(r.tolerance)) ? format("%.1e", r.tolerance) : "-";
  std::printf("%-22s %-26s %-8s %15.8e %24s %10s %9s %8.3f  %s\n", r.name.c_str(),
              r.quantity.c_str(), r.unit.c_str(), r.simulated, reference_text(r).c_str(),
              rel.c_str(), tol.c_str(), r.wall_s, r.pass ? "PASS" : "FAIL");
  if (!r.pass && !r.note.empty()) std::printf("    note: %s\n", r.note.c_str());
  std::fflush(stdout);
}

} // namespace

CheckRow compare_row(std::string name, std::string quantity, std::string unit, double simulated,
                     double reference, double tolerance, double wall_s) {
  CheckRow r;
  r.name = std::move(name);
  r.kind = "compare";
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
  r.kind = "band";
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
  r.kind = "caught";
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

const std::vector<Check>& all_checks() {
  static const std::vector<Check> checks = {
      {"hertz_collision",
       "binary Hertz impact (Chung-Ooi test 1, glass and limestone): delta_max, F_max, t_c, e, "
       "dt^2 convergence",
       hertz_collision_check},
      {"oblique_gross_sliding",
       "oblique Hertz-Mindlin impacts in gross sliding (two spheres, sphere-wall) vs rigid-body "
       "impulse results",
       oblique_gross_sliding_check},
      {"energy_conservation",
       "undamped frictionless Hertz packing: total energy bounded at 0.05 x critical dt, O(dt^2)",
       energy_conservation_check},
      {"stability_guard",
       "dt = 1.5 x stiffness critical value stopped by the guard, 0.5 x runs; 1D Hertz chain: "
       "2/omega_max estimators exact, guard at 1.01 x and 0.99 x",
       stability_guard_check},
      {"lattice_mode_projection",
       "seeded Bloch eigenmodes of periodic FCC (k_n; k_n, k_t, k_r, k_tw) and SC crystals with "
       "linear springs at overlap 1e-6 R: Verlet-corrected omega vs the 6x6 Bloch matrix",
       lattice_mode_projection_check},
      {"lattice_stability",
       "FCC crystal with rotations: dt = 0.99 / 1.01 x 2/omega_max (Bloch, rotational optical "
       "branch) bounded / stopped by the guard",
       lattice_stability_check},
      {"emt_pressure_identity",
       "jittered monodisperse Hertz packing: P = (1/3V) sum F_c.l_c vs Love-Weber (1e-10) and "
       "vs phi_s Z <F_n>/(4 pi R^2) (delta/2R)",
       emt_pressure_identity_check},
  };
  return checks;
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
    std::vector<CheckRow> rows;
    try {
      rows = c.run(options);
    } catch (const std::exception& e) {
      // A check that throws fails visibly instead of taking the whole report down.
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - check_start).count();
      rows.push_back(caught_row(c.name, "unexpected_exception", false, e.what(), wall));
    }
    for (const CheckRow& r : rows) {
      print_row(r);
      report.rows.push_back(r);
    }
  }
  report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

void write_report_json(const std::filesystem::path& file, const Report& report) {
  std::ostringstream o;
  o << "{\n  \"git\": " << json_string(report.git) << ",\n  \"mode\": " << json_string(report.mode)
    << ",\n  \"threads\": " << report.threads << ",\n  \"wall_s\": " << json_number(report.wall_s)
    << ",\n  \"all_pass\": " << (report.all_pass() ? "true" : "false") << ",\n  \"rows\": [";
  for (std::size_t k = 0; k < report.rows.size(); ++k) {
    const CheckRow& r = report.rows[k];
    o << (k ? ",\n    " : "\n    ") << "{\"name\": " << json_string(r.name)
      << ", \"kind\": " << json_string(r.kind) << ", \"quantity\": " << json_string(r.quantity)
      << ", \"unit\": " << json_string(r.unit) << ", \"simulated\": " << json_number(r.simulated)
      << ", \"reference\": " << json_number(r.reference)
      << ", \"rel_error\": " << json_number(r.rel_error)
      << ", \"tolerance\": " << json_number(r.tolerance) << ", \"lower\": " << json_number(r.lower)
      << ", \"upper\": " << json_number(r.upper) << ", \"wall_s\": " << json_number(r.wall_s)
      << ", \"pass\": " << (r.pass ? "true" : "false") << ", \"note\": " << json_string(r.note)
      << "}";
  }
  o << (report.rows.empty() ? "]\n}\n" : "\n  ]\n}\n");

  std::filesystem::path tmp = file;
  tmp += ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << o.str();
    out.close();
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  std::filesystem::rename(tmp, file);
}

void print_summary(const Report& report) {
  struct Counts {
    int rows = 0, passed = 0;
    double wall_s = 0.0;
  };
  std::vector<std::string> order;
  std::map<std::string, Counts> by_check;
  for (const CheckRow& r : report.rows) {
    if (!by_check.count(r.name)) order.push_back(r.name);
    Counts& c = by_check[r.name];
    ++c.rows;
    c.passed += r.pass;
    // Rows of one run share its wall time, so the per-check figure is the longest run.
    c.wall_s = std::max(c.wall_s, r.wall_s);
  }
  int rows = 0, passed = 0;
  std::printf("\nverification summary (%s mode, %d threads, git %s)\n", report.mode.c_str(),
              report.threads, report.git.c_str());
  std::printf("%-24s %6s %6s %6s %14s  %s\n", "check", "rows", "pass", "fail", "max_run_wall_s",
              "result");
  for (const std::string& name : order) {
    const Counts& c = by_check[name];
    rows += c.rows;
    passed += c.passed;
    std::printf("%-24s %6d %6d %6d %14.3f  %s\n", name.c_str(), c.rows, c.passed, c.rows - c.passed,
                c.wall_s, c.passed == c.rows ? "PASS" : "FAIL");
  }
  std::printf("%-24s %6d %6d %6d %14.3f  %s\n", "total (wall_s)", rows, passed, rows - passed,
              report.wall_s, report.all_pass() ? "PASS" : "FAIL");
  std::fflush(stdout);
}

} // namespace granwave::verification
