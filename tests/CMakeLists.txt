# Unit tests (label unit) mirror src/; verification tests (label verification) live in
# verification/ sources and are registered here.
include(GoogleTest)
function(granwave_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE granwave_core granwave_scene granwave_io granwave_verification GTest::gtest_main)
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60
                       WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
endfunction()
granwave_test(test_checkpoint unit test_checkpoint.cpp)
granwave_test(test_results_writer unit test_results_writer.cpp)
# test_results_writer reads the HDF5 file back with the HDF5 C API.
target_include_directories(test_results_writer PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(test_results_writer PRIVATE ${HDF5_C_LIBRARIES})
granwave_test(test_neighbor_list unit test_neighbor_list.cpp)
granwave_test(test_restart unit test_restart.cpp)
granwave_test(test_scene_loader unit test_scene_loader.cpp)
granwave_test(test_packing unit test_packing.cpp)
granwave_test(test_references unit ${CMAKE_SOURCE_DIR}/verification/test_references.cpp)
granwave_test(test_verification_checks verification ${CMAKE_SOURCE_DIR}/verification/test_verification_checks.cpp)
granwave_test(test_contact_law unit test_contact_law.cpp)
granwave_test(test_torque_identity unit test_torque_identity.cpp)
