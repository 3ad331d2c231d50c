# The granwave command-line program: subcommands run, verify, bench.
add_library(granwave_app_bench_packing STATIC bench_packing.cpp bench_timing.cpp bench_targets.cpp)
target_link_libraries(granwave_app_bench_packing PUBLIC granwave_core granwave_results)

# Child processes by argument vector (no shell): the plots of every command; the output folder
# lock and checks.
add_library(granwave_app_child_process STATIC child_process.cpp output_folder.cpp)
target_include_directories(granwave_app_child_process PUBLIC ${CMAKE_SOURCE_DIR})

add_executable(granwave
  main.cpp
  options.cpp
  run.cpp
  run_outputs.cpp
  verify.cpp
  bench.cpp
  calibrate.cpp
  probe.cpp
  propagate.cpp
  forward.cpp
)
target_compile_definitions(granwave PRIVATE GRANWAVE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(granwave PRIVATE granwave_core granwave_scene granwave_io granwave_verification
                      granwave_calibration granwave_calibration_dem granwave_app_bench_packing
                      granwave_app_child_process granwave_probe_pipeline granwave_propagation)

# Google Benchmark of the contact kernel alone (compute_forces on the bench packing).
add_executable(granwave_bench_kernel bench_kernel.cpp)
target_link_libraries(granwave_bench_kernel PRIVATE granwave_core granwave_app_bench_packing benchmark::benchmark)

# granwave-mpi: the calibrate command across MPI ranks (calibrate_mpi.cpp); granwave needs no MPI.
if(MPI_C_FOUND)
  add_executable(granwave-mpi calibrate_mpi.cpp calibrate.cpp options.cpp)
  # The C API only: without these, mpi.h pulls in the deprecated C++ bindings (libmpi_cxx).
  target_compile_definitions(granwave-mpi PRIVATE GRANWAVE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                             OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
  target_link_libraries(granwave-mpi PRIVATE granwave_core granwave_scene granwave_io granwave_calibration
                        granwave_calibration_dem granwave_app_child_process MPI::MPI_C)
endif()
