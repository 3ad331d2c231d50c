// The tests' check that an atomic write (write to `<file>.<pid>-<tid>.tmp`, rename) left no
// temporary behind.
#pragma once

#include <filesystem>
#include <string>

namespace granwave {

// True when `directory` holds a temporary of an atomic write (`<file>.<pid>-<tid>.tmp`) of a
// file whose name starts with `stem`.
inline bool has_temporary(const std::filesystem::path& directory, const std::string& stem) {
  for (const auto& entry : std::filesystem::directory_iterator(directory)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(stem, 0) == 0 && name.size() > 4 &&
        name.compare(name.size() - 4, 4, ".tmp") == 0)
      return true;
  }
  return false;
}

} // namespace granwave
