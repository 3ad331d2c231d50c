cmake_minimum_required(VERSION 3.25)
project(granwave VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GRANWAVE_WERROR "Treat compiler warnings as errors" OFF)
option(GRANWAVE_NATIVE "Tune for the build machine (-march=native)" OFF)
option(GRANWAVE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
if(GRANWAVE_WERROR)
  add_compile_options(-Werror)
endif()
# Release: the contact loop vectorises only when sqrt sets no errno and when the compiler may
# evaluate a division or sqrt whose result a select discards (no trapping FP exceptions: the
# code never enables traps). Neither changes a result; no fast-math (results stay IEEE-exact).
add_compile_options($<$<CONFIG:Release>:-fno-math-errno> $<$<CONFIG:Release>:-fno-trapping-math>)
# No fused multiply-add contraction: a + b·c rounds the same in vector and scalar code and in
# the generic and the -march=native build, so a contact's force has the same bits on any path.
add_compile_options(-ffp-contract=off)
if(GRANWAVE_NATIVE)
  # GCC 12 raises false -Wmaybe-uninitialized (GCC bug 105593, in its own AVX-512 intrinsic
  # headers) and -Warray-bounds (Eigen's guarded 8-wide packet loads) wherever Eigen uses AVX-512.
  add_compile_options(-march=native -Wno-maybe-uninitialized -Wno-array-bounds)
endif()
if(GRANWAVE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(Git QUIET)
# OpenMPI (optional): granwave-mpi, the calibration with its runs shared over MPI ranks.
option(GRANWAVE_MPI "Build granwave-mpi when MPI is found" ON)
if(GRANWAVE_MPI)
  find_package(MPI COMPONENTS C)
  if(NOT MPI_C_FOUND)
    message(STATUS "MPI not found: granwave-mpi is not built (Debian: libopenmpi-dev)")
  endif()
endif()

# Version and git hash for provenance (granwave --version, output attributes): written at
# configure time and again at every build (cmake/write_version.cmake), so the hash follows HEAD.
set(GRANWAVE_VERSION_ARGS
    -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DINPUT=${CMAKE_SOURCE_DIR}/src/version.hpp.in
    -DOUTPUT=${CMAKE_BINARY_DIR}/generated/granwave_version.hpp
    -DPROJECT_VERSION=${PROJECT_VERSION} -DGIT_EXECUTABLE=${GIT_EXECUTABLE})
execute_process(COMMAND ${CMAKE_COMMAND} ${GRANWAVE_VERSION_ARGS} -P
                        ${CMAKE_SOURCE_DIR}/cmake/write_version.cmake)
add_custom_target(granwave_version
                  COMMAND ${CMAKE_COMMAND} ${GRANWAVE_VERSION_ARGS} -P
                          ${CMAKE_SOURCE_DIR}/cmake/write_version.cmake
                  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/granwave_version.hpp
                  COMMENT "provenance header (git commit)" VERBATIM)

enable_testing()

add_subdirectory(src)
add_subdirectory(probes)
add_subdirectory(calibration)
add_subdirectory(verification)
add_subdirectory(app)
add_subdirectory(tests)

# The targets whose sources include granwave_version.hpp.
foreach(target granwave granwave-mpi granwave_app_bench_packing granwave_propagation
               granwave_verification)
  if(TARGET ${target})
    add_dependencies(${target} granwave_version)
  endif()
endforeach()
