// `granwave run CASE.yaml`: builds the scene, runs its stages, writes the time series (CSV +
// HDF5), checkpoints, an XDMF snapshot and a PNG plot into the output folder. After every stage
// the state is checkpointed, so a killed run continues with --resume from the last finished
// stage.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "app/commands.hpp"
#include "granwave_version.hpp"
#include "src/build_state.hpp"
#include "src/checkpoint.hpp"
#include "src/protocol.hpp"
#include "src/results_writer.hpp"
#include "src/scene.hpp"

namespace granwave::app {
namespace {

namespace fs = std::filesystem;

const char* run_help =
    "usage: granwave run CASE.yaml [--out DIR] [--resume]\n\n"
    "Runs the stages of a case file. Output folder (default out/<scene name>):\n"
    "  timeseries.csv / .h5   one row per output interval and per finished stage (SI units)\n"
    "  <checkpoint>.h5/.xmf   full state at each checkpoint stage (restart, ParaView)\n"
    "  final.h5/.xmf          the state at the end\n"
    "  timeseries.png         p, q, porosity and coordination against the step\n"
    "  strain_path.png        p, q against e_a on a strain path (measured record overlaid)\n"
    "  resume/                state after the last finished stage (for --resume)\n";

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<Column> timeseries_columns() {
  return {{"step", "1"},        {"time", "s"},           {"stage_index", "1"},
          {"h_xx", "m"},        {"h_yy", "m"},           {"h_zz", "m"},
          {"sigma_xx", "Pa"},   {"sigma_yy", "Pa"},      {"sigma_zz", "Pa"},
          {"sigma_xy", "Pa"},   {"sigma_xz", "Pa"},      {"sigma_yz", "Pa"},
          {"p", "Pa"},          {"q", "Pa"},             {"q_signed", "Pa"},
          {"K0", "1"},          {"porosity", "1"},       {"coordination", "1"},
          {"coordination_no_rattlers", "1"},             {"mean_overlap", "m"},
          {"unbalanced_force_ratio", "1"},               {"kinetic_energy", "J"},
          {"axial_strain", "1"},                          {"branch", "1"},
          {"stress_skew", "Pa"},                          {"torque_identity_residual", "Pa"}};
}

std::vector<double> timeseries_row(const State& s, std::size_t stage, const Measures& m,
                                   const PathPoint& at) {
  const Mat3& h = s.cell.h;
  const Mat3& g = m.stress;
  return {static_cast<double>(s.step), s.time, static_cast<double>(stage), h(0, 0), h(1, 1), h(2, 2),
          g(0, 0), g(1, 1), g(2, 2), g(0, 1), g(0, 2), g(1, 2), m.mean_stress, m.deviatoric_stress,
          m.signed_deviatoric_stress, m.lateral_to_axial, m.porosity, m.coordination,
          m.coordination_without_rattlers, m.mean_overlap, m.unbalanced_force_ratio, m.kinetic_energy,
          at.axial_strain, static_cast<double>(at.branch),
          // |ε:σ| and |ε:σ − (1/V) Σ_i τ_i|: the skew part of σ is the torque density (SCIENCE §3).
          skew_axial(g).norm(), (skew_axial(g) - torque_density(s)).norm()};
}

// The measured record to overlay on the strain-path plot: the last strain_path stage's.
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

std::string quoted(const fs::path& p) {
  std::string s = "'";
  s += p.string();
  s += '\'';
  return s;
}

void plot(const fs::path& out, const Scene& scene) {
  // Plots are a convenience: Debian's python3 with matplotlib; a missing one only warns.
  const auto run_script = [&](const std::string& name, const std::vector<fs::path>& args) {
    std::string cmd = "/usr/bin/python3 ";
    cmd += quoted(fs::path(GRANWAVE_SOURCE_DIR) / "app" / name);
    for (const fs::path& a : args) {
      cmd += ' ';
      cmd += quoted(a);
    }
    cmd += " > /dev/null 2>&1";
    if (std::system(cmd.c_str()) != 0)
      std::cerr << "granwave run: warning: could not plot with " << name
                << " (needs /usr/bin/python3 with matplotlib)\n";
  };
  run_script("plot_timeseries.py", {out / "timeseries.csv", out / "timeseries.png"});
  // p and q against e_a on the strain path, with the measured record when the scene names one.
  fs::path record = compare_file(scene);
  if (!record.empty() && record != "-" && !fs::is_regular_file(record)) {
    std::cout << "measured record " << record.string() << " is absent: strain_path.png without it\n";
    record = "-";
  }
  if (!record.empty())
    run_script("plot_strain_path.py", {out / "timeseries.csv", out / "strain_path.png", record});
}

}  // namespace

int run_command(const std::vector<std::string>& args) {
  const Options o = parse_options("run", args, {"--out"}, {"--resume", "--help"});
  if (o.has("--help")) {
    std::cout << run_help;
    return 0;
  }
  if (o.positional.size() != 1) throw InputError("granwave run: expected one case file (see --help)");
  const Scene scene = load_scene(o.positional[0]);
  const fs::path out = o.value("--out", (fs::path("out") / scene.name).string());
  const fs::path resume_dir = out / "resume";

  Simulation sim;
  std::size_t first_stage = 0;
  const bool resume = o.has("--resume") && fs::exists(resume_dir / "stage.txt");
  if (resume) {
    std::ifstream in(resume_dir / "stage.txt");
    in >> first_stage;
    sim.physics = physics_of(scene);
    sim.state = read_checkpoint(resume_dir / "state.h5");
    sim.time_step = choose_time_step(scene, sim.state, sim.physics);
    std::cout << "resuming " << scene.name << " at stage " << first_stage << " (step "
              << sim.state.step << ")\n";
  } else {
    if (const auto* c = std::get_if<CheckpointPacking>(&scene.packing)) {
      // Start from the state a previous run checkpointed (e.g. the glass-bead RV).
      std::cout << "starting from checkpoint " << c->file.string() << "\n";
      sim = simulation_from_state(scene, read_checkpoint(c->file), std::cout);
    } else {
      sim = build_simulation(scene, std::cout);  // throws InputError before anything is written
    }
  }
  fs::create_directories(resume_dir);

  CheckpointMeta meta{scene.name, read_text(scene.file), git_hash,
                      std::string("granwave ") + version_string};
  ResultsTable table(out, "timeseries", timeseries_columns(),
                     {{"scene_name", scene.name}, {"scene", meta.scene_text}, {"git_hash", git_hash},
                      {"created_by", meta.created_by}},
                     resume ? TableMode::append : TableMode::create);
  // The killed run may have written rows of the stage it did not finish (and, killed between a
  // stage's last row and its resume checkpoint, of that stage too): those stages run again.
  if (resume) {
    const std::size_t dropped = table.drop_rows_from("stage_index", static_cast<double>(first_stage));
    if (dropped > 0)
      std::cout << "dropped " << dropped << " rows of stages >= " << first_stage
                << " from the interrupted run\n";
  }
  std::size_t current_stage = first_stage;
  ProtocolObserver observer;
  observer.on_row = [&](const std::string&, const State& s, const Measures& m, const PathPoint& at) {
    table.append(timeseries_row(s, current_stage, m, at));
  };
  observer.on_checkpoint = [&](const std::string& name, const State& s) {
    write_checkpoint(out / (name + ".h5"), s, meta);
    write_xdmf_snapshot(out / (name + ".h5"), s);
    std::cout << "checkpoint " << (out / (name + ".h5")).string() << "\n";
  };
  observer.on_stage_done = [&](std::size_t k, const State& s) {
    write_checkpoint(resume_dir / "state.h5", s, meta);
    write_text_atomic(resume_dir / "stage.txt", std::to_string(k + 1) + "\n");
    current_stage = k + 1;
  };

  std::cout << scene.name << ": " << sim.state.particles.size() << " particles, "
            << scene.stages.size() << " stages, output in " << out.string() << "\n";
  run_protocol(scene, sim, first_stage, observer, std::cout);
  table.close();
  write_checkpoint(out / "final.h5", sim.state, meta);
  write_xdmf_snapshot(out / "final.h5", sim.state);
  plot(out, scene);
  std::cout << "wrote " << (out / "timeseries.csv").string() << ", final.h5, timeseries.png"
            << (compare_file(scene).empty() ? "" : ", strain_path.png") << "\n";
  return 0;
}

}  // namespace granwave::app
