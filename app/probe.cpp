// `granwave probe PROBES.yaml`: static and dynamic probes (SCIENCE §5, §6) at every checkpoint of
// a probe case. States are probed in parallel (std::threads, one OpenMP thread each); each
// finished state's folder appears at once (written as <stem>.partial/ and renamed), so --resume
// skips the finished ones. Every input is checked before anything is written.
#include "app/child_process.hpp"
#include "app/commands.hpp"
#include "app/output_folder.hpp"
#include "granwave_version.hpp"
#include "probes/probe_output.hpp"
#include "probes/probe_state.hpp"
#include "src/build_state.hpp"
#include "src/checkpoint.hpp"
#include "src/results_writer.hpp"
#include "src/stability_screen.hpp"

#include <atomic>
#include <filesystem>
#include <iostream>
#include <map>
#include <mutex>
#include <omp.h>
#include <sstream>
#include <thread>

namespace granwave::app {
namespace {

namespace fs = std::filesystem;
using namespace granwave::probes;

const char* probe_help =
    "usage: granwave probe PROBES.yaml [--out DIR] [--resume] [--stability-screen]\n\n"
    "Static and dynamic probes at the checkpoints listed in a probe case (keys: cases/README.md).\n"
    "Output folder (default out/<name>):\n"
    "  summary.csv / .h5          one row per state: p', ρ_b, moduli, v_p, v_s (static), v⁰\n"
    "                             and time-domain speeds per dynamic probe, the no-signal\n"
    "                             control (<probe>_rest_ratio), cost and wall times\n"
    "  <state>/static_<mode>.*    degradation curve: modulus vs ξ (relaxed, affine, ±ξ)\n"
    "  <state>/<probe>_travel.*   time domain: travel time and v = L/t_a vs distance\n"
    "  <state>/<probe>_dispersion.*  ω(k), γ(k), phase and group velocity, fit quality\n"
    "  <state>/<probe>_spectrum.* S_l(k, ω), S_t(k, ω) (long form)\n"
    "  <state>/<probe>_vdos.*     D(ω), normalised\n"
    "  <state>/force_chains.xmf   contact network (pictures.force_chains: true), ParaView\n"
    "  <state>/<probe>_*_snapshots.xmf  particle-velocity movie (dynamic[].snapshots)\n"
    "  *.png                      spectra, v(L), v(k), normalised dispersion, vDOS, v vs p'\n"
    "Before the dynamic probes of a state, each column runs without signal for its longest probe;\n"
    "a probe stops with an error when that control exceeds 1e-2 × its source's peak speed.\n"
    "Affine moduli: see the 'affine_modulus' attribute of static_<mode>.h5 and probes/README.md.\n"
    "--resume skips the states whose folder is complete.\n"
    "--stability-screen: before any probe, each state's mechanical-instability screen (dense\n"
    "eigen-solve of the tangent stiffness with the pre-stress term, <= 600 spheres) prints the\n"
    "smallest eigenvalue omega^2 [rad^2/s^2] and its mode; an unstable state (below -1e-9 x the\n"
    "largest) stops the command with exit 3 before anything is written.\n";

std::mutex log_mutex;
void say(const std::string& line) {
  const std::lock_guard<std::mutex> lock(log_mutex);
  std::cout << line << std::endl;
}
void warn(const std::string& line) {
  const std::lock_guard<std::mutex> lock(log_mutex);
  std::cerr << "granwave probe: warning: " << line << std::endl;
}
// Progress of the long dynamic runs: stderr, so that stdout (the record of what was run and
// found) stays as it was.
void progress(const std::string& line) {
  const std::lock_guard<std::mutex> lock(log_mutex);
  std::cerr << "granwave probe: " << line << std::endl;
}

std::string fmt(double v, int digits = 4) {
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}

// A checkpoint read and prepared with the scene's physics and time step.
struct LoadedState {
  fs::path file;
  Simulation sim;
  StateLabel label; // branch and e_a from a strain-path checkpoint name state_b<branch>_e<e_a>
};

LoadedState load_state(const fs::path& file, std::size_t index, const Scene& scene,
                       const ProbeCase& pc) {
  CheckpointMeta meta;
  State state;
  try {
    state = read_valid_checkpoint(file, &meta);
  } catch (const InputError& e) { // missing, not HDF5, not a checkpoint
    throw InputError(pc.file.string() + ": key 'checkpoints[" + std::to_string(index) +
                     "]': " + e.what());
  }
  if (meta.scene_name != scene.name)
    throw InputError(file.string() + ": checkpoint of scene '" + meta.scene_name + "', not of '" +
                     scene.name + "' (" + pc.scene.string() + ", key 'scene' of " +
                     pc.file.string() + ")");
  LoadedState l;
  l.file = file;
  std::ostringstream log; // Δt estimates: Δt itself is printed and goes to the summary
  l.sim = simulation_from_state(scene, std::move(state), log);
  check_frequencies(pc, l.sim.physics.time_step, file);
  l.label = state_label(file, index);
  return l;
}

std::map<std::string, std::string> attributes(const ProbeCase& pc, const fs::path& state) {
  return {{"probe_case", pc.file.string()},
          {"scene", pc.scene.string()},
          {"checkpoint", state.string()},
          {"git_hash", git_hash},
          {"created_by", std::string("granwave ") + version_string}};
}

// The summary row of a finished state folder (its summary.csv: header, one row).
bool read_summary(const fs::path& dir, SummaryRow& sum) {
  if (!fs::is_regular_file(dir / "summary.csv")) return false;
  try {
    const ResultsData d = read_results_csv(dir / "summary.csv");
    if (d.rows.size() != 1) return false;
    sum.columns = d.columns;
    sum.values = d.rows.front();
    return true;
  } catch (const std::exception&) {
    return false; // unreadable: probed again
  }
}

} // namespace

int probe_command(const std::vector<std::string>& args) {
  const Options o =
      parse_options("probe", args, {"--out"}, {"--resume", "--help", "--stability-screen"});
  if (o.has("--help")) {
    std::cout << probe_help;
    return 0;
  }
  if (o.positional.size() != 1)
    throw InputError("granwave probe: expected one probe case file (see --help)");
  const ProbeCase pc = load_probe_case(o.positional[0]);
  const Scene scene = [&] {
    try {
      return load_scene(pc.scene);
    } catch (const InputError& e) {
      throw InputError(pc.file.string() + ": key 'scene': " + e.what());
    }
  }();
  const fs::path out = o.value("--out", (fs::path("out") / pc.name).string());
  const bool resume = o.has("--resume");

  // Every checkpoint is read and checked (scene, Nyquist) before any output is written.
  std::vector<LoadedState> states;
  for (std::size_t i = 0; i < pc.checkpoints.size(); ++i)
    states.push_back(load_state(pc.checkpoints[i], i, scene, pc));

  if (o.has("--stability-screen"))
    for (const LoadedState& s : states) {
      const StabilityScreenResult screen =
          require_mechanical_stability(s.sim.state, s.sim.physics.law, s.file.string());
      say(s.file.stem().string() + ": stability screen: stable; " + screen.describe());
    }

  std::vector<SummaryRow> rows(states.size());
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < states.size(); ++i) {
    const fs::path dir = out / states[i].file.stem();
    if (resume && read_summary(dir, rows[i])) {
      say(states[i].file.stem().string() + ": finished earlier, skipped (--resume)");
      continue;
    }
    rows[i] = {};
    todo.push_back(i);
  }
  // The folder is ours from here: a second probe into it refuses (exit 2, naming the holder).
  const OutputFolder folder(out, "probe");
  say(pc.name + ": " + std::to_string(states.size()) + " states (" + std::to_string(todo.size()) +
      " to probe), Δt " + fmt(states.front().sim.physics.time_step) + " s, output in " +
      out.string());

  const int workers =
      static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(pc.threads), todo.size()));
  std::atomic<std::size_t> next{0};
  std::mutex error_mutex;
  std::exception_ptr error;
  auto work = [&] {
    if (workers > 1) omp_set_num_threads(1); // states in parallel, each on one core
    while (true) {
      const std::size_t k = next.fetch_add(1);
      if (k >= todo.size()) return;
      {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (error) return;
      }
      const std::size_t i = todo[k];
      const fs::path final_dir = out / states[i].file.stem();
      const fs::path partial = out / (states[i].file.stem().string() + ".partial");
      try {
        fs::remove_all(partial);
        fs::create_directories(partial);
        // Pictures go into the state's folder (relative HDF5 references survive the rename).
        const StateProbeResult r =
            probe_state(states[i].sim.state, states[i].sim.physics, pc,
                        states[i].file.stem().string(), {say, warn, progress}, {}, partial);
        rows[i] = summary_row(r, states[i].label);
        write_state_tables(partial, pc, r, rows[i], attributes(pc, states[i].file));
        fs::remove_all(final_dir);
        fs::rename(partial, final_dir);
        say(states[i].file.stem().string() + ": done → " + final_dir.string());
      } catch (...) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w)
    pool.emplace_back(work);
  if (workers > 0) work();
  for (std::thread& t : pool)
    t.join();
  if (error) std::rethrow_exception(error);

  std::string list;
  for (const LoadedState& s : states)
    list += s.file.string() + "\n";
  std::map<std::string, std::string> attrs = attributes(pc, "");
  attrs["affine_modulus"] = affine_modulus_meaning;
  attrs["checkpoints"] = list;
  ResultsTable summary(out, "summary", rows.front().columns, attrs);
  for (const SummaryRow& r : rows)
    summary.append(r.values);
  summary.close();
  if (run_child({"/usr/bin/python3",
                 (fs::path(GRANWAVE_SOURCE_DIR) / "probes" / "plot_probes.py").string(),
                 out.string()}) != 0)
    warn("could not plot with probes/plot_probes.py (needs /usr/bin/python3 with matplotlib)");
  say("wrote " + (out / "summary.csv").string() + ", per-state folders and PNG plots");
  return 0;
}

} // namespace granwave::app
