# granwave_calibration: iterated sequential importance sampling over a named, bounded
# parameter vector; knows nothing about DEM except in its one adapter file.
# Links granwave_yaml (the checked YAML reader: yaml-cpp + Eigen) for the case file and
# granwave_results for ResultsTable / write_text_atomic (file output only); no DEM library, and
# no calibration/ file but the adapter below includes a DEM header.
add_library(granwave_calibration
  halton.cpp
  importance_weights.cpp
  gaussian_mixture.cpp
  sis.cpp
  calibration_case.cpp
)
target_include_directories(granwave_calibration PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(granwave_calibration PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX granwave_results
                      PRIVATE granwave_yaml)

# The DEM adapter: the only file of calibration/ that includes src/ DEM headers. A target of its
# own, so that the filter and its tests do not depend on the DEM core's API.
add_library(granwave_calibration_dem dem_oedometer_model.cpp)
target_link_libraries(granwave_calibration_dem PUBLIC granwave_calibration granwave_core granwave_scene granwave_io)

# End-to-end `granwave propagate` (test_propagate.sh): a 120-sphere RV made in the test, 3
# posterior samples, static probes at 2 states; interval collapse vs `granwave probe`, resume.
add_test(NAME calibration_propagate
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_propagate.sh $<TARGET_FILE:granwave>)
set_tests_properties(calibration_propagate PROPERTIES LABELS unit ENVIRONMENT OMP_NUM_THREADS=1)
