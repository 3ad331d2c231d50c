# granwave_verification: analytical references (pure functions) and verification checks that
# run the core against them. Depends on granwave_core (and granwave_io for restart checks).
add_library(granwave_verification
  check_report.cpp
  references.cpp
  collision_checks.cpp
  lattice.cpp
  lattice_checks.cpp
  emt.cpp
  emt_checks.cpp
)
target_link_libraries(granwave_verification PUBLIC granwave_core granwave_io)
