// The error of bad input, header-only so that any library (the YAML reader, calibration/) can
// throw it without depending on the DEM core.
#pragma once

#include <stdexcept>

namespace granwave {

// Bad input: one line naming file, key and value. The CLI maps it to exit code 2.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A file or folder that cannot be written or read back (read-only, full, a file where a folder
// should be, a foreign CSV to append to): a problem of the environment, not of the code. The
// message names the file; the CLI maps it to exit code 2 like bad input.
struct FileSystemError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

} // namespace granwave
