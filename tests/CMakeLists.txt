# Unit tests (label unit) mirror src/; verification tests (label verification) live in
# verification/ sources and are registered here.
include(GoogleTest)
function(granwave_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE granwave_core granwave_scene granwave_io granwave_verification GTest::gtest_main)
  # One OpenMP thread per test: ctest runs tests side by side, and oversubscribed OpenMP
  # barriers are slower by 10-100x. Thread-count tests set their own counts.
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} ENVIRONMENT OMP_NUM_THREADS=1
                       DISCOVERY_TIMEOUT 60 WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
endfunction()
granwave_test(test_checkpoint unit test_checkpoint.cpp)
granwave_test(test_checkpoint_validation unit test_checkpoint_validation.cpp)
# test_checkpoint writes an older checkpoint layout with the HDF5 C API.
target_include_directories(test_checkpoint PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(test_checkpoint PRIVATE ${HDF5_C_LIBRARIES})
granwave_test(test_results_writer unit test_results_writer.cpp)
# test_results_writer reads the HDF5 file back with the HDF5 C API.
target_include_directories(test_results_writer PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(test_results_writer PRIVATE ${HDF5_C_LIBRARIES})
granwave_test(test_neighbor_list unit test_neighbor_list.cpp)
granwave_test(test_restart unit test_restart.cpp)
granwave_test(test_scene_loader unit test_scene_loader.cpp)
granwave_test(test_packing unit test_packing.cpp)
granwave_test(test_references unit ${CMAKE_SOURCE_DIR}/verification/test_references.cpp)
granwave_test(test_restitution unit ${CMAKE_SOURCE_DIR}/verification/test_restitution.cpp)
granwave_test(test_verification_checks verification ${CMAKE_SOURCE_DIR}/verification/test_verification_checks.cpp)
granwave_test(test_contact_law unit test_contact_law.cpp)
granwave_test(test_bonded unit test_bonded.cpp)
granwave_test(test_walls unit test_walls.cpp)
granwave_test(test_torque_identity unit test_torque_identity.cpp)
granwave_test(test_probe_analysis unit ${CMAKE_SOURCE_DIR}/probes/test_analysis.cpp)
target_link_libraries(test_probe_analysis PRIVATE granwave_probes)
granwave_test(test_lattice unit ${CMAKE_SOURCE_DIR}/verification/test_lattice.cpp)
granwave_test(test_lattice_reference unit ${CMAKE_SOURCE_DIR}/verification/test_lattice_reference.cpp)
granwave_test(test_calibration unit ${CMAKE_SOURCE_DIR}/calibration/test_calibration.cpp)
target_link_libraries(test_calibration PRIVATE granwave_calibration)
granwave_test(test_grainlearning unit ${CMAKE_SOURCE_DIR}/calibration/test_grainlearning.cpp)
target_link_libraries(test_grainlearning PRIVATE granwave_calibration granwave_app_child_process)
granwave_test(test_probe_recorders unit ${CMAKE_SOURCE_DIR}/probes/test_recorders.cpp)
target_link_libraries(test_probe_recorders PRIVATE granwave_probes)
granwave_test(test_static_probe unit ${CMAKE_SOURCE_DIR}/probes/test_static_probe.cpp)
target_link_libraries(test_static_probe PRIVATE granwave_probes)
granwave_test(test_lattice_checks verification ${CMAKE_SOURCE_DIR}/verification/test_lattice_checks.cpp)
granwave_test(test_protocol unit test_protocol.cpp)
granwave_test(test_emt unit ${CMAKE_SOURCE_DIR}/verification/test_emt.cpp)
granwave_test(test_dynamic_probe unit ${CMAKE_SOURCE_DIR}/probes/test_dynamic_probe.cpp)
target_link_libraries(test_dynamic_probe PRIVATE granwave_probes)
granwave_test(test_progress unit ${CMAKE_SOURCE_DIR}/probes/test_progress.cpp)
target_link_libraries(test_progress PRIVATE granwave_probes)
granwave_test(test_probe_case unit ${CMAKE_SOURCE_DIR}/probes/test_probe_case.cpp)
target_link_libraries(test_probe_case PRIVATE granwave_probe_case)
granwave_test(test_xdmf_pictures unit ${CMAKE_SOURCE_DIR}/probes/test_xdmf_pictures.cpp)
# test_xdmf_pictures reads the heavy data back with the HDF5 C API.
target_include_directories(test_xdmf_pictures PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(test_xdmf_pictures PRIVATE granwave_pictures ${HDF5_C_LIBRARIES})
granwave_test(test_threads unit test_threads.cpp)
granwave_test(test_fused_step unit test_fused_step.cpp)
granwave_test(test_kernel_reference unit test_kernel_reference.cpp)
granwave_test(test_child_process unit test_child_process.cpp)
target_link_libraries(test_child_process PRIVATE granwave_app_child_process)
granwave_test(test_bench_timing unit test_bench_timing.cpp)
target_link_libraries(test_bench_timing PRIVATE granwave_app_bench_packing)
granwave_test(test_stress unit test_stress.cpp)
granwave_test(test_integrator unit test_integrator.cpp)
granwave_test(test_timestep unit test_timestep.cpp)
# End-to-end `granwave calibrate` on the linear model (calibration/test_cli.sh): SIGKILL
# mid-iteration and --resume; 2 MPI ranks (granwave-mpi) against 1 process. Exit 77: skipped.
if(TARGET granwave-mpi)
  set(granwave_mpi_file $<TARGET_FILE:granwave-mpi>)
else()
  set(granwave_mpi_file granwave-mpi-not-built)
endif()
add_test(NAME calibration_cli_kill_resume
         COMMAND bash ${CMAKE_SOURCE_DIR}/calibration/test_cli.sh kill $<TARGET_FILE:granwave>)
add_test(NAME calibration_cli_mpi
         COMMAND bash ${CMAKE_SOURCE_DIR}/calibration/test_cli.sh mpi $<TARGET_FILE:granwave> ${granwave_mpi_file})
set_tests_properties(calibration_cli_kill_resume calibration_cli_mpi PROPERTIES
                     LABELS unit ENVIRONMENT OMP_NUM_THREADS=1 SKIP_RETURN_CODE 77)
# The bad-input corpus (tests/bad_inputs/run_corpus.sh: exit code, one-line message, no file
# left per malformed input) and the folder lock + SIGTERM + bit-identical --resume test. Exit 77:
# skipped (no /usr/bin/python3 with h5py to damage checkpoints).
add_test(NAME bad_inputs_corpus
         COMMAND bash ${CMAKE_SOURCE_DIR}/tests/bad_inputs/run_corpus.sh $<TARGET_FILE:granwave> ${CMAKE_SOURCE_DIR})
add_test(NAME bad_inputs_interrupt_resume
         COMMAND bash ${CMAKE_SOURCE_DIR}/tests/bad_inputs/interrupt_resume.sh $<TARGET_FILE:granwave> ${CMAKE_SOURCE_DIR})
set_tests_properties(bad_inputs_corpus bad_inputs_interrupt_resume PROPERTIES
                     LABELS unit ENVIRONMENT OMP_NUM_THREADS=1 SKIP_RETURN_CODE 77)

# `granwave run --stability-screen` on an unstable (exit 3) and a stable 8-sphere crystal (< 2 s).
add_test(NAME stability_screen_cli
         COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_stability_screen_cli.sh $<TARGET_FILE:granwave>
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(stability_screen_cli PROPERTIES LABELS unit ENVIRONMENT OMP_NUM_THREADS=1)
# The paper study's driver and findings generator without DEM (cases/paper/test_paper_scripts.py):
# a bad plan exits 2 with one line, the quick plan's units, verdicts on a synthetic output tree.
add_test(NAME paper_scripts COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/cases/paper/test_paper_scripts.py)
set_tests_properties(paper_scripts PROPERTIES LABELS unit)
