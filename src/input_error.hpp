// The error of bad input, header-only so that any library (the YAML reader, calibration/) can
// throw it without depending on the DEM core.
#pragma once

#include <stdexcept>

namespace granwave {

// Bad input: one line naming file, key and value. The CLI maps it to exit code 2.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace granwave
