// `granwave run CASE.yaml`: builds the scene, runs its stages, writes the time series (CSV +
// HDF5), checkpoints, an XDMF snapshot and a PNG plot into the output folder. After every stage
// the state is checkpointed, so a killed run continues with --resume from the last finished
// stage.
#include <atomic>
#include <charconv>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "app/child_process.hpp"
#include "app/commands.hpp"
#include "app/output_folder.hpp"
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

// The stage to resume from. resume/stage.txt is one line: the stage number k (0..stages: stage k
// starts afresh from resume/state.h5) or, after SIGINT/SIGTERM inside a stage,
// "k steps S pass P pass_start Q converged C" (StageProgress). Anything else is a damaged marker,
// not stage 0.
struct ResumeMarker {
  std::size_t stage = 0;
  bool mid_stage = false;
  StageProgress progress;
};

ResumeMarker read_resume_marker(const fs::path& file, std::size_t stages) {
  const std::string text = read_text(file);
  std::istringstream in(text);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  const auto damaged = [&](const std::string& why) {
    std::string shown = text.substr(0, 60);
    for (char& ch : shown)
      if (ch == '\n' || ch == '\r') ch = ' ';
    while (!shown.empty() && shown.back() == ' ') shown.pop_back();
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
  if (words.size() != 1 && words.size() != 9) throw damaged("expected 'k' or 'k steps S pass P pass_start Q converged C'");
  ResumeMarker m;
  m.stage = static_cast<std::size_t>(number(words[0]));
  if (m.stage > stages)
    throw damaged("stage " + words[0] + " is beyond the " + std::to_string(stages) + " stages of the scene");
  if (words.size() == 9) {
    if (words[1] != "steps" || words[3] != "pass" || words[5] != "pass_start" || words[7] != "converged")
      throw damaged("expected 'k steps S pass P pass_start Q converged C'");
    if (m.stage >= stages) throw damaged("a stage in progress must be below " + std::to_string(stages));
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

// SIGINT / SIGTERM: the number of the signal received, 0 before. A signal handler can only
// reach static storage (the one piece of process-wide state here); the run polls it between
// blocks of steps. SA_RESETHAND: a second signal ends the process at once.
std::atomic<int> received_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void on_stop_signal(int signal) { received_signal.store(signal); }

void install_stop_handlers() {
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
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

void plot(const fs::path& out, const Scene& scene) {
  // Plots are a convenience: Debian's python3 with matplotlib; a missing one only warns.
  const auto run_script = [&](const std::string& name, const std::vector<fs::path>& args) {
    std::vector<std::string> argv{"/usr/bin/python3", (fs::path(GRANWAVE_SOURCE_DIR) / "app" / name).string()};
    for (const fs::path& a : args) argv.push_back(a.string());
    if (run_child(argv) != 0)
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
  const std::string scene_text = read_text(scene.file);
  const std::string fingerprint = scene_fingerprint(scene_text);

  Simulation sim;
  std::size_t first_stage = 0;
  ResumeMarker marker;
  const bool resume = o.has("--resume") && fs::exists(resume_dir / "stage.txt");
  if (o.has("--resume") && !resume)
    std::cout << "nothing to resume in " << resume_dir.string() << " (no stage.txt): starting afresh\n";
  if (!resume) {
    // Every input is read and checked before the output folder is touched.
    if (const auto* c = std::get_if<CheckpointPacking>(&scene.packing)) {
      // Start from the state a previous run checkpointed (e.g. the glass-bead RV).
      std::cout << "starting from checkpoint " << c->file.string() << "\n";
      sim = simulation_from_state(scene, read_valid_checkpoint(c->file), std::cout);
    } else {
      sim = build_simulation(scene, std::cout);  // throws InputError before anything is written
    }
  }

  // The folder is ours from here (lock) and holds no stale temporaries of a killed run.
  const OutputFolder folder(out, "run", {"resume"});
  if (folder.stale_removed() > 0)
    std::cout << "removed " << folder.stale_removed() << " stale temporary files of an interrupted run\n";
  if (resume) {
    marker = read_resume_marker(resume_dir / "stage.txt", scene.stages.size());
    first_stage = marker.stage;
    CheckpointMeta stored;
    sim.state = read_valid_checkpoint(resume_dir / "state.h5", &stored);
    if (stored.scene_fingerprint.empty()) {
      std::cerr << "granwave run: warning: " << (resume_dir / "state.h5").string()
                << " has no scene fingerprint (written before fingerprints): resuming on the scene name '"
                << stored.scene_name << "' only\n";
      if (stored.scene_name != scene.name)
        throw InputError((resume_dir / "state.h5").string() + ": key 'scene_name': state of scene '" +
                         stored.scene_name + "', not of '" + scene.name + "' (" + scene.file.string() + ")");
    } else if (stored.scene_fingerprint != fingerprint) {
      throw InputError((resume_dir / "state.h5").string() + ": key 'scene_fingerprint': " + stored.scene_fingerprint +
                       " (scene '" + stored.scene_name + "') differs from " + fingerprint + " of " +
                       scene.file.string() + ": the state was written by another scene; use another --out or "
                       "run without --resume");
    }
    sim.physics = physics_of(scene);
    sim.time_step = choose_time_step(scene, sim.state, sim.physics);
    std::cout << "resuming " << scene.name << " at stage " << first_stage
              << (marker.mid_stage ? " after " + std::to_string(marker.progress.steps) + " of its steps" : "")
              << " (step " << sim.state.step << ")\n";
  }
  fs::create_directories(resume_dir);

  CheckpointMeta meta{scene.name, scene_text, git_hash, std::string("granwave ") + version_string, fingerprint};
  ResultsTable table(out, "timeseries", timeseries_columns(),
                     {{"scene_name", scene.name}, {"scene", meta.scene_text}, {"git_hash", git_hash},
                      {"created_by", meta.created_by}},
                     resume ? TableMode::append : TableMode::create);
  // The killed run may have written rows of the stage it did not finish (and, killed between a
  // stage's last row and its resume checkpoint, of that stage too): those stages run again.
  if (resume) {
    // Stopped inside a stage: its rows up to the saved step are the uninterrupted run's.
    const std::size_t dropped =
        marker.mid_stage ? table.drop_rows_from("step", static_cast<double>(sim.state.step) + 0.5)
                         : table.drop_rows_from("stage_index", static_cast<double>(first_stage));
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
  observer.stop_requested = [] { return received_signal.load() != 0; };
  install_stop_handlers();
  try {
    run_protocol(scene, sim, first_stage, observer, std::cout, marker.mid_stage ? marker.progress : StageProgress{});
  } catch (const Interrupted& stop) {
    // A consistent state at a block boundary: rows so far are flushed; the state and marker go
    // to resume/ (a stage that cannot continue mid-way restarts from its saved start state).
    table.close();
    const int signal = received_signal.load();
    if (stop.resumable) {
      write_checkpoint(resume_dir / "state.h5", sim.state, meta);
      const StageProgress& q = stop.progress;
      write_text_atomic(resume_dir / "stage.txt",
                        std::to_string(stop.stage_index) + " steps " + std::to_string(q.steps) + " pass " +
                            std::to_string(q.pass) + " pass_start " + std::to_string(q.pass_start) +
                            " converged " + (q.converged ? "1" : "0") + "\n");
      std::cout << "stopped by signal " << signal << " in stage " << stop.stage_index << " at step "
                << sim.state.step << ": state saved, continue with --resume\n";
    } else {
      std::cout << "stopped by signal " << signal << " in stage " << stop.stage_index
                << ": --resume restarts this stage from its start (a " << stage_name(scene.stages[stop.stage_index])
                << " stage cannot continue mid-way)\n";
    }
    return 128 + signal;
  }
  table.close();
  write_checkpoint(out / "final.h5", sim.state, meta);
  write_xdmf_snapshot(out / "final.h5", sim.state);
  plot(out, scene);
  std::cout << "wrote " << (out / "timeseries.csv").string() << ", final.h5, timeseries.png"
            << (compare_file(scene).empty() ? "" : ", strain_path.png") << "\n";
  return 0;
}

}  // namespace granwave::app
