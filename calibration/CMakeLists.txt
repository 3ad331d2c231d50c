# granwave_calibration: iterated sequential importance sampling over a named, bounded
# parameter vector; knows nothing about DEM except in its one adapter file.
# Links granwave_yaml (the checked YAML reader: yaml-cpp + Eigen) for the case file and
# granwave_results for ResultsTable / write_text_atomic (file output only); no DEM library, and
# no calibration/ file but the adapter below includes a DEM header.
# Boost.Random: the Sobol' sequence of the iteration-0 design (initial_design.cpp only).
find_package(Boost 1.74 REQUIRED COMPONENTS random)
add_library(granwave_calibration
  halton.cpp
  initial_design.cpp
  importance_weights.cpp
  gaussian_mixture.cpp
  sis.cpp
  calibration_case.cpp
  grainlearning_format.cpp
  offline_calibration.cpp
  sha256.cpp
)
target_include_directories(granwave_calibration PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(granwave_calibration PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX granwave_results
                      PRIVATE granwave_yaml Boost::random)

# The DEM adapter: the only file of calibration/ that includes src/ DEM headers. A target of its
# own, so that the filter and its tests do not depend on the DEM core's API.
add_library(granwave_calibration_dem dem_oedometer_model.cpp dem_parameters.cpp)
target_link_libraries(granwave_calibration_dem PUBLIC granwave_calibration granwave_core granwave_scene granwave_io)

# Posterior propagation: the DEM forward scene per sample (dem_parameters), the protocol and the
# probe pipeline, combined with the posterior weights.
add_library(granwave_propagation propagation.cpp)
target_link_libraries(granwave_propagation PUBLIC granwave_calibration_dem granwave_probe_pipeline
                      PRIVATE granwave_scene)

# End-to-end `granwave propagate` (test_propagate.sh): a 120-sphere RV made in the test, 3
# posterior samples, static probes at 2 states; interval collapse vs `granwave probe`, resume.
add_test(NAME calibration_propagate
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_propagate.sh $<TARGET_FILE:granwave>)
set_tests_properties(calibration_propagate PROPERTIES LABELS unit ENVIRONMENT OMP_NUM_THREADS=1)

# granwave_designs: the iteration-0 designs as CSV, for plot_designs.py.
add_executable(granwave_designs write_designs.cpp)
target_link_libraries(granwave_designs PRIVATE granwave_calibration)

# End-to-end `granwave forward` on the linear model from a GrainLearning table (test_forward.sh).
add_test(NAME calibration_forward
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_forward.sh $<TARGET_FILE:granwave>)
set_tests_properties(calibration_forward PROPERTIES LABELS unit ENVIRONMENT OMP_NUM_THREADS=1)

# Mixed mode (calibration/test_cli.sh mixed): offline iteration 0, own linear iterations 1–3.
add_test(NAME calibration_cli_mixed
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.sh mixed $<TARGET_FILE:granwave>)
set_tests_properties(calibration_cli_mixed PROPERTIES LABELS unit ENVIRONMENT OMP_NUM_THREADS=1)
