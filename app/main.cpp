// granwave: one executable, subcommands run | verify | bench. Exit codes: 0 success, 1 a check
// failed (or an unexpected error), 2 bad input or a filesystem problem, 3 the stability guard
// stopped a run, 130 / 143 interrupted by SIGINT / SIGTERM (state saved for --resume).
#include "app/commands.hpp"
#include "granwave_version.hpp"
#include "src/integrator.hpp"
#include "src/scene.hpp"

#include <cstring>
#include <exception>
#include <filesystem>
#include <iostream>
#include <new>
#include <string>
#include <vector>

namespace {

void print_usage(std::ostream& out) {
  out << "granwave " << granwave::version_string << " — DEM for elastic waves in granular media\n\n"
      << "usage: granwave <command> [options]\n\n"
      << "commands:\n"
      << "  run CASE.yaml [--out DIR] [--resume]   run the stages of a case file\n"
      << "  verify [--quick] [--only NAME] [--json FILE] [--out DIR]\n"
      << "                                          check the code against analytical references\n"
      << "  bench [--json FILE] [--quick]           time the DEM step (particle-steps per second)\n"
      << "  calibrate CASE.yaml [--out DIR] [--resume]\n"
      << "                                          Bayesian calibration (iterated SIS)\n"
      << "  probe PROBES.yaml [--out DIR] [--resume]  static and dynamic probes at checkpoints\n"
      << "  propagate CALIBRATION_DIR PROBES.yaml [--out DIR] [--resume] [--samples N]\n"
      << "                                          posterior samples through the probes\n"
      << "  forward CASE.yaml TABLE [--out DIR] [--resume] [--iteration K]\n"
      << "                                          the case's forward model for every row of a\n"
      << "                                          parameter table (granwave's or "
         "GrainLearning's)\n"
      << "  --version                               version and git hash\n\n"
      << "`granwave <command> --help` describes each command.\n"
      << "exit codes: 0 ok, 1 a check failed, 2 bad input, 3 stopped by the stability guard\n";
}

} // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    print_usage(args.empty() ? std::cerr : std::cout);
    return args.empty() ? 2 : 0;
  }
  if (args[0] == "--version") {
    std::cout << "granwave " << granwave::version_string << " (git " << granwave::git_hash << ")\n";
    return 0;
  }
  const std::string command = args[0];
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  try {
    if (command == "run") return granwave::app::run_command(rest);
    if (command == "verify") return granwave::app::verify_command(rest);
    if (command == "bench") return granwave::app::bench_command(rest);
    if (command == "calibrate") return granwave::app::calibrate_command(rest);
    if (command == "probe") return granwave::app::probe_command(rest);
    if (command == "propagate") return granwave::app::propagate_command(rest);
    if (command == "forward") return granwave::app::forward_command(rest);
    std::cerr << "granwave: error: unknown command '" << command
              << "' (valid: run, verify, bench, calibrate, probe, propagate, forward, --version)\n";
    return 2;
  } catch (const granwave::InputError& e) {
    std::cerr << "granwave: error: " << e.what() << "\n";
    return 2;
  } catch (const granwave::FileSystemError& e) {
    std::cerr << "granwave: error: " << e.what() << "\n";
    return 2;
  } catch (const std::filesystem::filesystem_error& e) {
    // Paths the command could not create, read or write: the environment's problem, exit 2.
    std::cerr << "granwave: error: " << e.code().message() << ": '" << e.path1().string() << "'"
              << (e.path2().empty() ? "" : " -> '" + e.path2().string() + "'") << "\n";
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr
        << "granwave: error: out of memory (a case too large for this machine? the packing's count "
           "is checked against the memory; other sizes are not)\n";
    return 2;
  } catch (const granwave::StabilityError& e) {
    std::cerr << "granwave: " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "granwave: error: " << e.what() << "\n";
    return 1;
  }
}
