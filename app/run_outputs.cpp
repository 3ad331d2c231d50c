// The time series, resume marker and plots of `granwave run` (run_outputs.hpp).
#include "app/run_outputs.hpp"

#include "app/child_process.hpp"
#include "src/input_error.hpp"

#include <charconv>
#include <fstream>
#include <iostream>
#include <sstream>
#include <type_traits>
#include <variant>

namespace granwave::app {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

} // namespace

std::vector<Column> timeseries_columns() {
  return {{"step", "1"},
          {"time", "s"},
          {"stage_index", "1"},
          {"h_xx", "m"},
          {"h_yy", "m"},
          {"h_zz", "m"},
          {"sigma_xx", "Pa"},
          {"sigma_yy", "Pa"},
          {"sigma_zz", "Pa"},
          {"sigma_xy", "Pa"},
          {"sigma_xz", "Pa"},
          {"sigma_yz", "Pa"},
          {"p", "Pa"},
          {"q", "Pa"},
          {"q_signed", "Pa"},
          {"K0", "1"},
          {"porosity", "1"},
          {"coordination", "1"},
          {"coordination_no_rattlers", "1"},
          {"mean_overlap", "m"},
          {"unbalanced_force_ratio", "1"},
          {"kinetic_energy", "J"},
          {"axial_strain", "1"},
          {"branch", "1"},
          {"stress_skew", "Pa"},
          {"torque_identity_residual", "Pa"}};
}

std::vector<double> timeseries_row(const State& s, std::size_t stage, const Measures& m,
                                   const PathPoint& at) {
  const Mat3& h = s.cell.h;
  const Mat3& g = m.stress;
  return {static_cast<double>(s.step), s.time, static_cast<double>(stage), h(0, 0), h(1, 1),
          h(2, 2), g(0, 0), g(1, 1), g(2, 2), g(0, 1), g(0, 2), g(1, 2), m.mean_stress,
          m.deviatoric_stress, m.signed_deviatoric_stress, m.lateral_to_axial, m.porosity,
          m.coordination, m.coordination_without_rattlers, m.mean_overlap, m.unbalanced_force_ratio,
          m.kinetic_energy, at.axial_strain, static_cast<double>(at.branch),
          // |ε:σ| and |ε:σ − (1/V) Σ_i τ_i|: the skew part of σ is the torque density (SCIENCE §3).
          skew_axial(g).norm(), (skew_axial(g) - torque_density(s)).norm()};
}

ResumeMarker read_resume_marker(const fs::path& file, std::size_t stages) {
  const std::string text = read_text(file);
  std::istringstream in(text);
  std::vector<std::string> words;
  for (std::string w; in >> w;)
    words.push_back(w);
  const auto damaged = [&](const std::string& why) {
    std::string shown = text.substr(0, 60);
    for (char& ch : shown)
      if (ch == '\n' || ch == '\r') ch = ' ';
    while (!shown.empty() && shown.back() == ' ')
      shown.pop_back();
    return InputError(file.string() + ": line 1: value '" + shown + "': " + why +
                      " (the resume marker is damaged; run without --resume)");
  };
  const auto number = [&](const std::string& w) {
    std::int64_t v = 0;
    const auto [end, ec] = std::from_chars(w.data(), w.data() + w.size(), v);
    if (w.empty() || ec != std::errc{} || end != w.data() + w.size() || v < 0)
      throw damaged("'" + w + "' is not a count");
    return v;
  };
  if (words.size() != 1 && words.size() != 9)
    throw damaged("expected 'k' or 'k steps S pass P pass_start Q converged C'");
  ResumeMarker m;
  m.stage = static_cast<std::size_t>(number(words[0]));
  if (m.stage > stages)
    throw damaged("stage " + words[0] + " is beyond the " + std::to_string(stages) +
                  " stages of the scene");
  if (words.size() == 9) {
    if (words[1] != "steps" || words[3] != "pass" || words[5] != "pass_start" ||
        words[7] != "converged")
      throw damaged("expected 'k steps S pass P pass_start Q converged C'");
    if (m.stage >= stages)
      throw damaged("a stage in progress must be below " + std::to_string(stages));
    m.mid_stage = true;
    m.progress.steps = number(words[2]);
    m.progress.pass = number(words[4]);
    m.progress.pass_start = number(words[6]);
    const std::int64_t c = number(words[8]);
    if (c > 1) throw damaged("converged must be 0 or 1");
    m.progress.converged = c == 1;
    if (m.progress.pass_start > m.progress.steps) throw damaged("pass_start beyond steps");
  }
  return m;
}

fs::path compare_file(const Scene& scene) {
  fs::path file;
  bool has_path = false;
  for (const Stage& st : scene.stages)
    if (const auto* sp = std::get_if<StrainPathStage>(&st)) {
      has_path = true;
      file = sp->compare_file;
    }
  return has_path ? (file.empty() ? fs::path("-") : file) : fs::path();
}

void plot(const fs::path& out, const Scene& scene) {
  // Plots are a convenience: Debian's python3 with matplotlib; a missing one only warns.
  const auto run_script = [&](const std::string& name, const std::vector<fs::path>& args) {
    std::vector<std::string> argv{"/usr/bin/python3",
                                  (fs::path(GRANWAVE_SOURCE_DIR) / "app" / name).string()};
    for (const fs::path& a : args)
      argv.push_back(a.string());
    if (run_child(argv) != 0)
      std::cerr << "granwave run: warning: could not plot with " << name
                << " (needs /usr/bin/python3 with matplotlib)\n";
  };
  run_script("plot_timeseries.py", {out / "timeseries.csv", out / "timeseries.png"});
  // p and q against e_a on the strain path, with the measured record when the scene names one.
  fs::path record = compare_file(scene);
  if (!record.empty() && record != "-" && !fs::is_regular_file(record)) {
    std::cout << "measured record " << record.string()
              << " is absent: strain_path.png without it\n";
    record = "-";
  }
  if (!record.empty())
    run_script("plot_strain_path.py", {out / "timeseries.csv", out / "strain_path.png", record});
}

const char* stage_keyword(const Stage& stage) {
  return std::visit(
      [](const auto& st) -> const char* {
        using T = std::decay_t<decltype(st)>;
        if constexpr (std::is_same_v<T, CompressStage>)
          return "compress";
        else if constexpr (std::is_same_v<T, RelaxStage>)
          return "relax";
        else if constexpr (std::is_same_v<T, RunStage>)
          return "run";
        else if constexpr (std::is_same_v<T, CheckpointStage>)
          return "checkpoint";
        else
          return "strain_path";
      },
      stage);
}

} // namespace granwave::app
