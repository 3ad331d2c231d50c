// Subcommands of the granwave program; each parses its own options and returns an exit code.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace granwave::app {

int run_command(const std::vector<std::string>& args);
int verify_command(const std::vector<std::string>& args);
int bench_command(const std::vector<std::string>& args);
int probe_command(const std::vector<std::string>& args);
int propagate_command(const std::vector<std::string>& args);
int forward_command(const std::vector<std::string>& args);
// The processes sharing one calibration: MPI ranks under granwave-mpi, one process otherwise.
struct ProcessGroup {
  int rank = 0;
  int ranks = 1;
  std::function<void()> barrier; // returns once every rank has called it (MPI_Barrier)
};
int calibrate_command(const std::vector<std::string>& args, const ProcessGroup& group = {});

// Small option parser shared by the commands: throws InputError on unknown options.
struct Options {
  std::vector<std::string> positional;
  std::vector<std::pair<std::string, std::string>> values; // --key value
  std::vector<std::string> flags;                          // --flag
  bool has(const std::string& flag) const;
  std::string value(const std::string& key, const std::string& fallback = "") const;
  // The value of --key as a whole decimal integer >= minimum (fallback when absent); InputError
  // "granwave <command>: option '--key': expected an integer >= minimum, got 'abc'" otherwise.
  std::int64_t integer(const std::string& key, std::int64_t fallback, std::int64_t minimum) const;
  std::string command; // for messages
};
Options parse_options(const std::string& command, const std::vector<std::string>& args,
                      const std::vector<std::string>& value_keys,
                      const std::vector<std::string>& flag_keys);

} // namespace granwave::app
