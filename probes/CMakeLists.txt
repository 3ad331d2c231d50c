# granwave_probes: static and dynamic probes and their spectral analyses. Depends on
# granwave_core; links FFTW (pkg-config) and NLopt.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
find_package(NLopt REQUIRED)

add_library(granwave_probes
  analysis.cpp
  branches.cpp
  recorders.cpp
  static_probe.cpp
  dynamic_probe.cpp
  progress.cpp
)
target_link_libraries(granwave_probes PUBLIC granwave_core PRIVATE PkgConfig::FFTW3 NLopt::nlopt)

# granwave_probe_pipeline: the probe pipeline of a state (probe_state) and its files
# (probe_output: ResultsTable of granwave_io), called by `granwave probe`, propagation and
# verification alike.
add_library(granwave_probe_pipeline probe_state.cpp probe_output.cpp)
target_link_libraries(granwave_probe_pipeline PUBLIC granwave_probe_case granwave_io granwave_pictures)

# granwave_pictures: XDMF pictures for ParaView (xdmf_pictures.hpp): snapshot movies of a probe
# and force chains of a state; the HDF5 heavy data through granwave_results' HDF5 helpers.
add_library(granwave_pictures xdmf_pictures.cpp)
target_include_directories(granwave_pictures PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(granwave_pictures PUBLIC granwave_core PRIVATE granwave_results ${HDF5_C_LIBRARIES})

# granwave_probe_case: the PROBES.yaml of `granwave probe` (read with granwave_scene's YamlReader).
add_library(granwave_probe_case probe_case.cpp)
target_link_libraries(granwave_probe_case PUBLIC granwave_probes PRIVATE granwave_scene)

# End-to-end `granwave probe` (test_probe_cli.sh): a 120-sphere RV made in the test; the no-signal
# control, the nonlinear-amplitude warning and four bad inputs (exit 2, one line, no output).
add_test(NAME probe_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_probe_cli.sh $<TARGET_FILE:granwave>)
set_tests_properties(probe_cli PROPERTIES LABELS unit ENVIRONMENT OMP_NUM_THREADS=1)

# The probe pipeline's numbers against committed reference tables (test_probe_golden.sh): a
# change not meant to change results (a move, a refactoring) must leave them equal. Label
# `golden`, not `unit`: the references are of the generic Release build.
add_test(NAME probe_golden COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_probe_golden.sh
         $<TARGET_FILE:granwave> ${CMAKE_CURRENT_SOURCE_DIR}/golden)
set_tests_properties(probe_golden PROPERTIES LABELS golden ENVIRONMENT OMP_NUM_THREADS=1)

# Pictures end to end (test_pictures.sh): `granwave probe` with pictures on writes the force chains
# and a snapshot movie of the asked frames, and nothing without; pictures_paraview opens both in
# headless ParaView (pvbatch under xvfb-run) and skips (exit 77) where it is not installed.
add_test(NAME pictures_files COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_pictures.sh $<TARGET_FILE:granwave> files)
set_tests_properties(pictures_files PROPERTIES LABELS unit ENVIRONMENT OMP_NUM_THREADS=1)
add_test(NAME pictures_paraview COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_pictures.sh $<TARGET_FILE:granwave> paraview)
set_tests_properties(pictures_paraview PROPERTIES LABELS unit SKIP_RETURN_CODE 77 ENVIRONMENT OMP_NUM_THREADS=1)
