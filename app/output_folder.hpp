// The output folder of a command: created and checked (a directory, writable) with exit-2
// errors instead of raw filesystem errors, locked for the run (flock on <out>/.granwave.lock,
// so a second run into the same folder refuses and names the holder), and swept of temporary
// files that a killed run left (`*.tmp`: every atomic write goes through one).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace granwave::app {

class OutputFolder {
public:
  // Creates `directory` (and its parents), takes the lock, removes stale *.tmp files in it and
  // in its subfolders `sweep` (relative names, e.g. "resume"). `command` names the command in
  // messages and in the lock file. Throws InputError when `directory` or a parent is a file,
  // cannot be created or written, or another process holds the lock (pid, host, command and
  // start time of the holder in the message).
  OutputFolder(std::filesystem::path directory, const std::string& command,
               const std::vector<std::string>& sweep = {});
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;
  ~OutputFolder(); // releases the lock (the lock file stays: removing it would race)

  const std::filesystem::path& path() const { return directory_; }
  std::size_t stale_removed() const { return stale_removed_; }

private:
  std::filesystem::path directory_;
  int lock_fd_ = -1;
  std::size_t stale_removed_ = 0;
};

} // namespace granwave::app
