// Lattice case files through `granwave run` and `granwave probe` against their Bloch reference.
#include "verification/lattice_case_checks.hpp"

#include "probes/dynamic_probe.hpp"
#include "probes/probe_case.hpp"
#include "src/build_state.hpp"
#include "src/checkpoint.hpp"
#include "verification/lattice_checks.hpp"
#include "verification/references.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace granwave::verification {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double pi = std::numbers::pi;
constexpr double inf = std::numeric_limits<double>::infinity();

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Columns of a results table `<file>.csv` by name (the header cells are `name [unit]`).
std::vector<std::vector<double>> read_columns(const std::filesystem::path& file,
                                              const std::vector<std::string>& names,
                                              std::vector<bool>& present) {
  std::ifstream in(file);
  std::string header;
  if (!std::getline(in, header)) throw std::runtime_error(file.string() + ": no header");
  std::vector<std::string> cells;
  std::stringstream hs(header);
  for (std::string cell; std::getline(hs, cell, ',');)
    cells.push_back(cell.substr(0, cell.find(" [")));
  std::vector<int> index;
  present.clear();
  for (const std::string& n : names) {
    const auto it = std::find(cells.begin(), cells.end(), n);
    index.push_back(it == cells.end() ? -1 : static_cast<int>(it - cells.begin()));
    present.push_back(it != cells.end());
  }
  std::vector<std::vector<double>> out(names.size());
  for (std::string row; std::getline(in, row);) {
    std::vector<double> v;
    std::stringstream rs(row);
    for (std::string cell; std::getline(rs, cell, ',');)
      v.push_back(std::stod(cell));
    for (std::size_t c = 0; c < names.size(); ++c)
      if (index[c] >= 0) out[c].push_back(v.at(static_cast<std::size_t>(index[c])));
  }
  return out;
}

std::string fmt(const char* format, double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, v);
  return buffer;
}

struct LatticeCase {
  const char* type;
  const char* orientation;
  const char* variant;
  std::string name() const { return std::string(type) + "_" + orientation + "_" + variant; }
};

} // namespace

std::vector<RidgePoint> classify_ridge(const SphereLattice& lattice, double time_step, int axis,
                                       const std::vector<int>& components,
                                       const std::vector<double>& wavenumber,
                                       const std::vector<double>& frequency,
                                       const std::vector<double>& width,
                                       const std::vector<int>& branch) {
  std::vector<RidgePoint> out;
  for (std::size_t n = 0; n < wavenumber.size(); ++n) {
    RidgePoint p;
    p.wavenumber = wavenumber[n];
    p.frequency = frequency[n];
    p.width = n < width.size() ? width[n] : 0.0;
    p.branch = n < branch.size() ? branch[n] : -1;
    const double acoustic = acoustic_frequency(lattice, p.wavenumber, axis);
    p.acoustic = verlet_observed_frequency(acoustic, time_step);
    double best = inf;
    p.nearest_gap = inf;
    for (const ColumnMode& m : column_modes(lattice, p.wavenumber)) {
      double weight = 0.0;
      for (const int c : components)
        weight += m.translation[c];
      if (weight <= polarisation_threshold || m.frequency <= 0.0) continue;
      const double line = verlet_observed_frequency(m.frequency, time_step);
      if (std::abs(line - p.frequency) < best) {
        best = std::abs(line - p.frequency);
        p.nearest = line;
      }
      // The other lines of the record (degenerate partners of the acoustic line excluded).
      if (std::abs(m.frequency - acoustic) > 1e-9 * acoustic)
        p.nearest_gap = std::min(p.nearest_gap, std::abs(line - p.acoustic));
    }
    p.on_acoustic = std::abs(p.nearest - p.acoustic) <= 1e-9 * p.acoustic;
    out.push_back(p);
  }
  return out;
}

CheckResult lattice_cases_check(const CheckOptions& options) {
  const std::string name = "lattice_cases";
  CheckResult result;
  const std::vector<LatticeCase> cases = options.quick
                                             ? std::vector<LatticeCase>{{"sc", "001", "hertz"},
                                                                        {"bcc", "110", "bonded"},
                                                                        {"fcc", "111", "hertz"}}
                                             : [] {
                                                 std::vector<LatticeCase> all;
                                                 for (const char* t : {"sc", "bcc", "fcc"})
                                                   for (const char* o : {"001", "110", "111"})
                                                     for (const char* v : {"bonded", "hertz"})
                                                       all.push_back({t, o, v});
                                                 return all;
                                               }();
  if (!options.run_command || !options.probe_command) {
    result.rows.push_back(caught_row(name, "commands", false,
                                     "run by `granwave verify`: the check runs `granwave run` and "
                                     "`granwave probe` on the case files",
                                     0.0));
    return result;
  }
  const std::filesystem::path out =
      (options.output_dir.empty() ? std::filesystem::path("out/verify") : options.output_dir) /
      "lattice_cases";
  for (const LatticeCase& lc : cases) {
    const auto start = Clock::now();
    const std::string q = lc.name() + ".";
    // The case files as a user runs them: paths relative to the repository root.
    const std::filesystem::path dir = "cases/verification/lattices";
    const std::filesystem::path scene_file = dir / ("lattice_" + lc.name() + ".yaml");
    const std::filesystem::path probe_file = dir / ("lattice_" + lc.name() + "_probes.yaml");
    Scene scene;
    probes::ProbeCase pc;
    std::string failure;
    std::filesystem::path probe_out;
    try {
      scene = load_scene(scene_file);
      pc = probes::load_probe_case(probe_file);
      probe_out = out / pc.name;
      const std::filesystem::path checkpoint = pc.checkpoints.at(0);
      if (options.run_command({scene_file.string(), "--out", checkpoint.parent_path().string()}) !=
          0)
        failure = "granwave run " + scene_file.string() + " failed";
      else if (options.probe_command({probe_file.string(), "--out", probe_out.string()}) != 0)
        failure = "granwave probe " + probe_file.string() + " failed";
    } catch (const std::exception& e) {
      failure = e.what();
    }
    if (!failure.empty()) {
      result.rows.push_back(
          caught_row(name, q + "run_and_probe", false, failure, seconds_since(start)));
      continue;
    }
    const double run_wall = seconds_since(start);
    const LatticeReference ref = lattice_reference(scene);
    const std::filesystem::path state_dir = probe_out / pc.checkpoints.at(0).stem();
    std::vector<bool> present;
    const double dt = read_columns(state_dir / "summary.csv", {"time_step"}, present)[0].at(0);

    for (const probes::DynamicProbeCase& dp : pc.dynamic_probes) {
      const bool p_wave = dp.polarisation == probes::Polarisation::P;
      const int axis = p_wave ? 2 : 0;
      const auto cols = read_columns(state_dir / (dp.name + "_dispersion.csv"),
                                     {"k", "omega", "gamma", "r_squared", "branch"}, present);
      std::vector<int> branch;
      for (const double b : cols[4])
        branch.push_back(static_cast<int>(b));
      const std::vector<RidgePoint> points = classify_ridge(
          ref.lattice, dt, axis, p_wave ? std::vector<int>{2} : std::vector<int>{0, 1}, cols[0],
          cols[1], cols[2], branch);
      // The record lasts ⌊duration/Δt⌋ steps (probe.cpp): one frequency bin is 2π/T.
      const double record = std::floor(dp.duration.value_or(0.0) / dt) * dt;
      const double bin = 2 * pi / record;
      double worst = 0.0, worst_rel = 0.0;
      int acoustic = 0, optical = 0;
      // Per k (a table with a branch column has a row per branch and k): whether the acoustic
      // line is resolved from the record's other lines (> 3γ), and whether a point covers it.
      std::map<double, std::pair<bool, bool>> coverage;
      std::string optical_list;
      for (const RidgePoint& p : points) {
        // The tolerance of the issue: 0.1 bin or 1e-3 relative, whichever is larger.
        const double tolerance = std::max(0.1 * bin, 1e-3 * p.acoustic);
        auto& [separated, covered] = coverage[p.wavenumber];
        separated = separated || p.nearest_gap > 3.0 * p.width;
        if (p.on_acoustic) {
          ++acoustic;
          worst = std::max(worst, std::abs(p.frequency - p.acoustic) / tolerance);
          worst_rel = std::max(worst_rel, std::abs(p.frequency / p.acoustic - 1.0));
          covered = covered || std::abs(p.frequency - p.acoustic) <= tolerance;
        } else {
          ++optical;
          optical_list += (optical_list.empty() ? "" : " ") + fmt("%.4g", p.wavenumber) + ":" +
                          fmt("%+.0f%%", 100.0 * (p.frequency / p.acoustic - 1.0));
        }
      }
      const std::string pq = q + dp.name + ".";
      // Every reported point on the acoustic branch within the tolerance (row fails on
      // a table without any).
      CheckRow row = band_row(name, pq + "max_acoustic_ridge_error_in_tolerances", "-",
                              acoustic > 0 ? worst : inf, 0.0, 1.0, run_wall);
      char note[400];
      std::snprintf(note, sizeof note,
                    "%zu k, %d on the acoustic branch (max relative error %.3g), %d on optical "
                    "lines (k [1/m]: ω/ω_acoustic − 1) %s; bin %.4g rad/s",
                    points.size(), acoustic, worst_rel, optical, optical_list.c_str(), bin);
      row.note = note;
      result.rows.push_back(row);
      // With the analysis's branch column: the acoustic branch covers ≥ 80 % of the k where the
      // acoustic line is more than 3γ from every other line of the record.
      int resolved = 0, covered = 0;
      for (const auto& [k, c] : coverage)
        if (c.first) {
          ++resolved;
          covered += c.second ? 1 : 0;
        }
      if (present[4] && resolved > 0)
        result.rows.push_back(band_row(name, pq + "acoustic_coverage_where_resolved", "-",
                                       static_cast<double>(covered) / resolved, 0.8, 1.0,
                                       run_wall));
    }

    // Mode projection on the column the probes ran on (the checkpoint, N copies of the cell),
    // at the case's Δt: k₁, k at a quarter and at half of the recorded range, all six branches.
    const auto mode_start = Clock::now();
    const probes::DynamicProbeCase& dp = pc.dynamic_probes.front();
    std::ostringstream log;
    const Simulation sim = simulation_from_state(scene, read_checkpoint(pc.checkpoints.at(0)), log);
    const State column = probes::build_column(sim.state, sim.physics, dp.copies);
    SphereLattice ideal = ref.lattice;
    ideal.springs.lever_arm = ref.radius;
    ideal.springs.normal_force = 0.0;
    const double length = column.cell.h(2, 2);
    const int planes = static_cast<int>(std::lround(length / ref.nearest)); // ≥ the modes recorded
    double worst = 0.0, worst_residual = 0.0;
    int modes = 0;
    for (const int n : {1, std::max(2, planes / 8), std::max(3, planes / 4)}) {
      const double k = 2 * pi * n / length;
      const BlochModes bm = bloch_modes(ref.lattice, k * Vec3::UnitZ());
      for (int b = 0; b < 6; ++b) {
        if (bm.frequency[b] <= 0.0) continue;
        // Hertz: 1e-3 of F₀/k_n keeps the amplitude dependence of ω ∝ (A/δ₀)² below 1e-6;
        // bonded linear springs: any amplitude (1e-2 × 1e-6 R).
        const double amplitude = sim.state.neighbors.fixed ? 1e-2 : 1e-3;
        const ModeMeasurement m =
            measure_bloch_mode(column, sim.physics, ref.lattice, ideal, k * Vec3::UnitZ(), b,
                               sim.physics.time_step, 4.0, amplitude);
        worst = std::max(worst, std::abs(m.frequency / m.bloch - 1.0));
        worst_residual = std::max(worst_residual, m.residual);
        ++modes;
      }
    }
    const double mode_wall = seconds_since(mode_start);
    // The core's linear dynamics about the crystal are the Bloch matrix with the closed-form
    // springs, ℓ = R − δ₀/2 and F₀ (lattice_mode_projection): 1e-5 (the issue).
    CheckRow mode = band_row(name, q + "mode_projection_max_rel_error", "-",
                             modes > 0 ? worst : inf, 0.0, 1e-5, mode_wall);
    mode.note = std::to_string(modes) + " modes on the " + std::to_string(column.particles.size()) +
                "-sphere column, Δt " + fmt("%.4g", sim.physics.time_step) + " s";
    result.rows.push_back(mode);
    result.rows.push_back(band_row(name, q + "mode_projection_recurrence_residual", "-",
                                   worst_residual, 0.0, 1e-5, mode_wall));
  }
  return result;
}

} // namespace granwave::verification
