// granwave-mpi: `mpirun -np K granwave-mpi calibrate CASE.yaml [--out DIR] [--resume]`, the
// calibrate command with the forward runs of each iteration shared out over the MPI ranks
// (calibration/README.md). A program of its own so that granwave itself needs no MPI runtime.
// Exit codes as granwave's; an error on any rank aborts all ranks (MPI_Abort with its code), so
// that no rank is left waiting at a barrier.
#include "app/commands.hpp"
#include "src/integrator.hpp"
#include "src/scene.hpp"

#include <exception>
#include <iostream>
#include <mpi.h>
#include <string>
#include <vector>

namespace {

int fail(int rank, const std::string& message, int code) {
  std::cerr << "granwave-mpi (rank " << rank << "): " << message << "\n";
  MPI_Abort(MPI_COMM_WORLD, code);
  return code;
}

} // namespace

int main(int argc, char** argv) {
  int provided = 0;
  // Only the main thread calls MPI; the sample threads (OpenMP) only run forward models.
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  granwave::app::ProcessGroup group;
  MPI_Comm_rank(MPI_COMM_WORLD, &group.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &group.ranks);
  group.barrier = [] { MPI_Barrier(MPI_COMM_WORLD); };
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] != "calibrate") {
    if (group.rank == 0)
      std::cerr
          << "usage: mpirun -np K granwave-mpi calibrate CASE.yaml [--out DIR] [--resume]\n"
          << "(granwave-mpi runs only the calibrate command; see granwave calibrate --help)\n";
    MPI_Finalize();
    return 2;
  }
  int code = 0;
  try {
    code = granwave::app::calibrate_command(std::vector<std::string>(args.begin() + 1, args.end()),
                                            group);
  } catch (const granwave::InputError& e) {
    return fail(group.rank, std::string("error: ") + e.what(), 2);
  } catch (const granwave::StabilityError& e) {
    return fail(group.rank, e.what(), 3);
  } catch (const std::exception& e) {
    return fail(group.rank, std::string("error: ") + e.what(), 1);
  }
  MPI_Finalize();
  return code;
}
