// Child processes by argument vector (posix_spawnp): no shell ever sees a path or a name, so
// quotes, `$(...)`, `;`, spaces, newlines and non-ASCII bytes in them are plain characters.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace granwave::app {

struct ChildOptions {
  // Where the child's stdout and stderr go; empty keeps the parent's. Plots send both to
  // /dev/null so that a missing matplotlib does not clutter the run's output.
  std::filesystem::path output = "/dev/null";
};

// Runs argv[0] (a path, or a name looked up in PATH) with the arguments argv[1..] and waits for
// it. Returns its exit status (0..255), 128 + the signal number if a signal ended it, or -1 if it
// could not be started (argv empty, program missing, spawn failed).
int run_child(const std::vector<std::string>& argv, const ChildOptions& options = {});

} // namespace granwave::app
