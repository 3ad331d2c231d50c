// run_child: posix_spawnp with an argument vector and waitpid (child_process.hpp).
#include "app/child_process.hpp"

#include <cerrno>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

extern char** environ;

namespace granwave::app {

int run_child(const std::vector<std::string>& argv, const ChildOptions& options) {
  if (argv.empty()) return -1;
  std::vector<char*> pointers;
  pointers.reserve(argv.size() + 1);
  for (const std::string& a : argv)
    pointers.push_back(const_cast<char*>(a.c_str()));
  pointers.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  if (posix_spawn_file_actions_init(&actions) != 0) return -1;
  bool ok = true;
  if (!options.output.empty()) {
    ok = posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, options.output.c_str(),
                                          O_WRONLY | O_CREAT | O_APPEND, 0644) == 0 &&
         posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO) == 0;
  }
  pid_t pid = -1;
  const int spawned =
      ok ? posix_spawnp(&pid, pointers[0], &actions, nullptr, pointers.data(), environ) : -1;
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return -1;

  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  if (WIFEXITED(status)) {
    // glibc's posix_spawnp reports a missing program as exit status 127 of the child.
    return WEXITSTATUS(status);
  }
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

} // namespace granwave::app
