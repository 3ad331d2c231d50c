// OutputFolder: create and check, flock, sweep stale temporaries (output_folder.hpp).
#include "app/output_folder.hpp"

#include "src/input_error.hpp"

#include <cerrno>
#include <cstring>
#include <ctime>
#include <fcntl.h>
#include <sys/file.h>
#include <system_error>
#include <unistd.h>
#include <vector>

namespace granwave::app {
namespace {

namespace fs = std::filesystem;

std::string quoted(const fs::path& p) {
  std::string s = "'"; // built by appends: g++ 12 warns falsely (-Wrestrict) on "'" + string
  s += p.string();
  s += '\'';
  return s;
}

// The first existing ancestor of `p` that is not a directory, if any (`--out a/file.txt/x`).
fs::path file_in_the_way(const fs::path& p) {
  std::error_code ec;
  for (fs::path q = p; !q.empty(); q = q.parent_path()) {
    const fs::file_status st = fs::status(q, ec);
    if (fs::exists(st) && !fs::is_directory(st)) return q;
    if (q == q.parent_path()) break;
  }
  return {};
}

std::string holder_text(int fd) {
  char buffer[512] = {};
  const ssize_t n = ::pread(fd, buffer, sizeof buffer - 1, 0);
  std::string text =
      n > 0 ? std::string(buffer, static_cast<std::size_t>(n)) : std::string("unknown holder");
  while (!text.empty() && (text.back() == '\n' || text.back() == ' '))
    text.pop_back();
  return text;
}

} // namespace

OutputFolder::OutputFolder(fs::path directory, const std::string& command,
                           const std::vector<std::string>& sweep)
    : directory_(std::move(directory)) {
  const std::string what = "granwave " + command + ": --out " + quoted(directory_);
  if (const fs::path blocker = file_in_the_way(directory_); !blocker.empty())
    throw InputError(what + ": " + quoted(blocker) + " is a file, not a folder");
  std::error_code ec;
  fs::create_directories(directory_, ec);
  if (ec) throw InputError(what + ": cannot create the folder (" + ec.message() + ")");
  if (::access(directory_.c_str(), W_OK | X_OK) != 0)
    throw InputError(what + ": the folder is not writable (" + std::strerror(errno) + ")");

  const fs::path lock_file = directory_ / ".granwave.lock";
  lock_fd_ = ::open(lock_file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0)
    throw InputError(what + ": cannot open the lock file " + quoted(lock_file) + " (" +
                     std::strerror(errno) + ")");
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    const std::string holder = holder_text(lock_fd_);
    ::close(lock_fd_);
    lock_fd_ = -1;
    if (error == EWOULDBLOCK)
      throw InputError(what + ": the folder is in use by another run (" + holder +
                       "); wait for it or choose another --out");
    throw InputError(what + ": cannot lock " + quoted(lock_file) + " (" + std::strerror(error) +
                     ")");
  }
  // Who holds the lock, for the message of the run that is refused.
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  const std::time_t now = std::time(nullptr);
  char when[32] = {};
  std::strftime(when, sizeof when, "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&now));
  const std::string holder = "pid " + std::to_string(::getpid()) + " on " + host + ", granwave " +
                             command + ", since " + when + "\n";
  if (::ftruncate(lock_fd_, 0) != 0 || ::pwrite(lock_fd_, holder.data(), holder.size(), 0) < 0) {
    // The lock is held all the same; only the holder's description is missing.
  }

  // Under the lock no other run writes here: every *.tmp is a leftover of a killed one.
  std::vector<fs::path> folders{directory_};
  for (const std::string& s : sweep)
    folders.push_back(directory_ / s);
  for (const fs::path& folder : folders) {
    if (!fs::is_directory(folder, ec)) continue;
    for (const auto& entry : fs::directory_iterator(folder, ec)) {
      const std::string name = entry.path().filename().string();
      if (name.size() > 4 && name.compare(name.size() - 4, 4, ".tmp") == 0 &&
          !entry.is_directory(ec)) {
        fs::remove(entry.path(), ec);
        if (!ec) ++stale_removed_;
      }
    }
  }
}

OutputFolder::~OutputFolder() {
  if (lock_fd_ >= 0) ::close(lock_fd_); // closing the descriptor releases the flock
}

} // namespace granwave::app
